//! The HLS modalities `orbhls.M1`, `M2`, `M3`, `P0`, `P1`, on a common base class `Hls`.

use std::sync::{Arc, Mutex, MutexGuard};

use orbhls_core::hls::{
    Baseline, BaselineKind, Compensation, FacilityCommand, Hls, HlsConfig, Measurement, Method,
    ObswCommand, OrbitalState, VehicleMap, VehicleMeasurement, M1, M2, M3,
};
use orbhls_core::spatial::{Force, Motion, Se3};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::convert::{
    core_err, f64_arg, force_arg, force_out, motion_arg, motion_out, pose_or_identity, pose_out,
    str_arg, vec_out, vector,
};
use crate::model::PyModel;

/// A `Model` argument.
fn model_arg<'a>(obj: &'a Bound<'_, PyAny>, name: &str) -> PyResult<&'a PyModel> {
    obj.cast::<PyModel>().map(|m| m.get()).map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(format!(
            "{name}: expected an orbhls.Model, got {}",
            obj.get_type()
                .name()
                .map(|n| n.to_string())
                .unwrap_or_default()
        ))
    })
}

/// An owned copy of the orbital state, taken with the GIL released.
struct StateCopy {
    g_b: Se3,
    v_b: Motion,
    mu: Motion,
    momentum_map: Force,
    q: Vec<f64>,
    qd: Vec<f64>,
}

impl StateCopy {
    fn of(s: &OrbitalState) -> Self {
        Self {
            g_b: s.g_b,
            v_b: s.v_b,
            mu: s.mu,
            momentum_map: s.momentum_map,
            q: s.q.as_slice().to_vec(),
            qd: s.qd.as_slice().to_vec(),
        }
    }

    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("base_pose", pose_out(py, &self.g_b))?;
        d.set_item("base_twist", motion_out(py, &self.v_b))?;
        d.set_item("locked_velocity", motion_out(py, &self.mu))?;
        d.set_item("momentum", force_out(py, &self.momentum_map))?;
        d.set_item("q", vec_out(py, &self.q))?;
        d.set_item("qd", vec_out(py, &self.qd))?;
        Ok(d)
    }
}

/// An owned copy of the facility command.
struct CommandCopy {
    tau: Vec<f64>,
    vehicle_wrench: Force,
    vehicle_pose: Se3,
    vehicle_twist: Motion,
}

impl CommandCopy {
    fn of(c: &FacilityCommand) -> Self {
        Self {
            tau: c.tau.as_slice().to_vec(),
            vehicle_wrench: c.vehicle_wrench,
            vehicle_pose: c.vehicle_pose,
            vehicle_twist: c.vehicle_twist,
        }
    }
}

/// The measurements of one period, owned.
struct Inputs {
    q: Vec<f64>,
    qd: Vec<f64>,
    f_e: Force,
    vehicle: Option<VehicleMeasurement>,
}

impl Inputs {
    fn measurement(&self) -> Measurement<'_> {
        Measurement {
            q: &self.q,
            qd: &self.qd,
            f_e: self.f_e,
            vehicle: self.vehicle,
        }
    }
}

/// Base class of the HLS modalities (not constructible itself).
///
/// Each control period: ``observe`` gives the orbital robot's state for the on-board software
/// (OBSW); ``step`` takes the measurements and the OBSW command and returns the facility
/// command for the period starting now, then advances the simulated spacecraft by ``dt``.
#[pyclass(name = "Hls", module = "orbhls", subclass, frozen)]
pub struct PyHls {
    inner: Arc<Mutex<Box<dyn Hls + Send>>>,
    method: Method,
    nq: usize,
    vehicle: bool,
}

impl PyHls {
    fn new(hls: Box<dyn Hls + Send>) -> Self {
        Self {
            method: hls.method(),
            nq: hls.nq(),
            vehicle: hls.validator().needs_vehicle(),
            inner: Arc::new(Mutex::new(hls)),
        }
    }

    /// The wrapped modality, shared (the safety supervisor wraps it).
    pub(crate) fn shared(&self) -> Arc<Mutex<Box<dyn Hls + Send>>> {
        Arc::clone(&self.inner)
    }

    fn lock(&self) -> MutexGuard<'_, Box<dyn Hls + Send>> {
        self.inner.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn needs_vehicle(&self) -> bool {
        self.vehicle
    }

    fn inputs(
        &self,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        f_e: Option<&Bound<'_, PyAny>>,
        vehicle_pose: Option<&Bound<'_, PyAny>>,
        vehicle_twist: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Inputs> {
        let q = vector(q, "q", self.nq)?;
        let qd = vector(qd, "qd", self.nq)?;
        let f_e = force_arg(f_e, "f_e")?;
        let given = |o: Option<&Bound<'_, PyAny>>| o.is_some_and(|o| !o.is_none());
        let vehicle = match (given(vehicle_pose), given(vehicle_twist)) {
            (true, true) => Some(VehicleMeasurement {
                pose: pose_or_identity(vehicle_pose, "vehicle_pose")?,
                twist: motion_arg(vehicle_twist, "vehicle_twist")?,
            }),
            (false, false) if self.needs_vehicle() => {
                return Err(PyValueError::new_err(format!(
                    "{}: vehicle_pose (4x4) and vehicle_twist (6,) are required: the measured \
                     pose and body twist of the vehicle",
                    self.method.name().to_uppercase()
                )))
            }
            (false, false) => None,
            _ => {
                return Err(PyValueError::new_err(
                    "vehicle_pose and vehicle_twist must be given together",
                ))
            }
        };
        Ok(Inputs {
            q,
            qd,
            f_e,
            vehicle,
        })
    }

    fn state_copy(&self) -> StateCopy {
        StateCopy::of(self.lock().state())
    }
}

#[pymethods]
impl PyHls {
    /// Sets the orbital robot's state: joints ``(q, qd)``, spacecraft pose ``base_pose``
    /// (4x4 in the inertial frame, identity by default) and body twist ``base_twist``
    /// (``[v; w]`` in the base frame, zero by default).
    #[pyo3(signature = (q, qd, base_pose = None, base_twist = None))]
    fn reset(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        base_pose: Option<&Bound<'_, PyAny>>,
        base_twist: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let q = vector(q, "q", self.nq)?;
        let qd = vector(qd, "qd", self.nq)?;
        let g_b = pose_or_identity(base_pose, "base_pose")?;
        let v_b = motion_arg(base_twist, "base_twist")?;
        py.detach(|| self.lock().reset(&q, &qd, &g_b, &v_b))
            .map_err(core_err)
    }

    /// The orbital robot's state at these measurements, for the OBSW (does not advance):
    /// a dict with ``base_pose`` (4x4), ``base_twist`` (6,), ``locked_velocity`` (6,),
    /// ``momentum`` (6,), ``q`` and ``qd``.
    #[pyo3(signature = (q, qd, f_e = None, vehicle_pose = None, vehicle_twist = None))]
    fn observe<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        f_e: Option<&Bound<'py, PyAny>>,
        vehicle_pose: Option<&Bound<'py, PyAny>>,
        vehicle_twist: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let inputs = self.inputs(q, qd, f_e, vehicle_pose, vehicle_twist)?;
        let state = py
            .detach(|| {
                let mut h = self.lock();
                h.observe(&inputs.measurement()).map(StateCopy::of)
            })
            .map_err(core_err)?;
        state.to_dict(py)
    }

    /// The facility command for the period starting now, from the measurements and the
    /// simulated state now; then advances the simulated spacecraft by ``dt`` (s).
    ///
    /// Returns the joint torques (M1, P0, P1 on a fixed base), ``(tau, vehicle_wrench)`` (M2)
    /// or ``(tau, vehicle_pose, vehicle_twist)`` (M3, P1 on a vehicle).
    #[pyo3(
        signature = (
            q, qd, tau_hat, f_b_hat = None, f_e = None, dt = None, vehicle_pose = None,
            vehicle_twist = None
        ),
        text_signature = "($self, q, qd, tau_hat, f_b_hat=None, f_e=None, dt=0.001, \
                          vehicle_pose=None, vehicle_twist=None)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn step<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau_hat: &Bound<'py, PyAny>,
        f_b_hat: Option<&Bound<'py, PyAny>>,
        f_e: Option<&Bound<'py, PyAny>>,
        dt: Option<&Bound<'py, PyAny>>,
        vehicle_pose: Option<&Bound<'py, PyAny>>,
        vehicle_twist: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let inputs = self.inputs(q, qd, f_e, vehicle_pose, vehicle_twist)?;
        let tau_hat = vector(tau_hat, "tau_hat", self.nq)?;
        let dt = f64_or(dt, "dt", 1e-3)?;
        let f_b_hat = force_arg(f_b_hat, "f_b_hat")?;
        let cmd = py
            .detach(|| {
                let c = ObswCommand {
                    tau_hat: &tau_hat,
                    f_b_hat,
                };
                let mut h = self.lock();
                h.step(&inputs.measurement(), &c, dt).map(CommandCopy::of)
            })
            .map_err(core_err)?;
        let tau = vec_out(py, &cmd.tau).into_any();
        Ok(match (self.method, self.vehicle) {
            (_, false) => tau,
            (Method::M2, true) => {
                PyTuple::new(py, [tau, force_out(py, &cmd.vehicle_wrench).into_any()])?.into_any()
            }
            (_, true) => PyTuple::new(
                py,
                [
                    tau,
                    pose_out(py, &cmd.vehicle_pose).into_any(),
                    motion_out(py, &cmd.vehicle_twist).into_any(),
                ],
            )?
            .into_any(),
        })
    }

    /// The modality: ``"m1"``, ``"m2"``, ``"m3"``, ``"p0"`` or ``"p1"``.
    #[getter]
    fn method(&self) -> &'static str {
        self.method.name()
    }

    /// Number of arm joints.
    #[getter]
    fn nq(&self) -> usize {
        self.nq
    }

    /// True when the facility is a vehicle (M2, M3, P1 on a vehicle): ``observe`` and ``step``
    /// then need ``vehicle_pose`` and ``vehicle_twist``.
    #[getter]
    fn vehicle(&self) -> bool {
        self.vehicle
    }

    /// The passivity observer of the last step (M1, M3; ``None`` for the others): a dict of
    /// ``observed`` (J, the energy the loop has dissipated since the reset; negative when it
    /// created energy), ``kinetic_energy`` (J), ``port_work`` (J), ``damping`` (1/s, this
    /// period's), ``dissipation`` (J, this period's) and ``dissipated`` (J, in all); for M3 also
    /// ``port_observed`` (J, the port between the simulated spacecraft and the vehicle),
    /// ``port_damping`` (1/s, the locked-momentum damping) and ``port_dissipated`` (J).
    #[getter]
    fn passivity<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(p) = self.lock().passivity().copied() else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        d.set_item("observed", p.observed)?;
        d.set_item("kinetic_energy", p.kinetic_energy)?;
        d.set_item("port_work", p.port_work)?;
        d.set_item("damping", p.damping)?;
        d.set_item("dissipation", p.dissipation)?;
        d.set_item("dissipated", p.dissipated)?;
        d.set_item("port_observed", p.port_observed)?;
        d.set_item("port_damping", p.port_damping)?;
        d.set_item("port_dissipated", p.port_dissipated)?;
        Ok(Some(d))
    }

    /// Spacecraft pose ``g_b`` (4x4, inertial frame) of the latest observation.
    #[getter]
    fn base_pose<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        pose_out(py, &self.state_copy().g_b)
    }

    /// Spacecraft body twist ``V_b`` (6,), ``[v; w]`` in the base frame, of the latest
    /// observation.
    #[getter]
    fn base_twist<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        motion_out(py, &self.state_copy().v_b)
    }

    /// Locked velocity ``mu = V_b + A_l qdot`` (6,), linear first, of the latest observation.
    #[getter]
    fn locked_velocity<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        motion_out(py, &self.state_copy().mu)
    }

    /// Momentum map (6,), ``[linear; angular]`` in the inertial frame, of the latest
    /// observation.
    #[getter]
    fn momentum<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        force_out(py, &self.state_copy().momentum_map)
    }

    fn __repr__(&self) -> String {
        format!("{}(nq={})", self.method.name().to_uppercase(), self.nq)
    }
}

/// An optional real argument: `None` gives `default`.
fn f64_or(obj: Option<&Bound<'_, PyAny>>, name: &str, default: f64) -> PyResult<f64> {
    match obj {
        Some(o) if !o.is_none() => f64_arg(o, name),
        _ => Ok(default),
    }
}

fn config(limit_tolerance: Option<&Bound<'_, PyAny>>) -> PyResult<HlsConfig> {
    let limit_tolerance = f64_or(limit_tolerance, "limit_tolerance", 0.02)?;
    if !(limit_tolerance.is_finite() && limit_tolerance >= 0.0) {
        return Err(PyValueError::new_err(format!(
            "limit_tolerance: expected a finite value >= 0 (rad or m), got {limit_tolerance}"
        )));
    }
    Ok(HlsConfig {
        limit_tolerance,
        ..HlsConfig::default()
    })
}

/// The delay-compensation keywords of M1 and M3 on top of `cfg`.
fn with_compensation(
    cfg: HlsConfig,
    compensation: Option<&Bound<'_, PyAny>>,
    loop_delay: Option<&Bound<'_, PyAny>>,
    max_damping: Option<&Bound<'_, PyAny>>,
    vehicle_delay: Option<&Bound<'_, PyAny>>,
) -> PyResult<HlsConfig> {
    let compensation = match compensation {
        Some(c) if !c.is_none() => {
            let name = str_arg(c, "compensation")?;
            Compensation::parse(&name).ok_or_else(|| {
                PyValueError::new_err(format!(
                    "compensation: expected 'none', 'prediction', 'passivity' or 'both', got {name:?}"
                ))
            })?
        }
        _ => cfg.compensation,
    };
    let loop_delay = match loop_delay {
        Some(d) if !d.is_none() => {
            let bad = || {
                PyValueError::new_err(format!(
                    "loop_delay: expected an integer >= 0 (control periods), got {d}"
                ))
            };
            let n: i64 = d.extract().map_err(|_| bad())?;
            usize::try_from(n).map_err(|_| bad())?
        }
        _ => cfg.loop_delay,
    };
    let cfg = HlsConfig {
        compensation,
        loop_delay,
        max_damping: f64_or(max_damping, "max_damping", cfg.max_damping)?,
        vehicle_delay: f64_or(vehicle_delay, "vehicle_delay", cfg.vehicle_delay)?,
        ..cfg
    };
    cfg.check().map_err(core_err)?;
    Ok(cfg)
}

fn init<S: pyo3::PyClass<BaseType = PyHls>>(
    hls: orbhls_core::Result<impl Hls + Send + 'static>,
    sub: S,
) -> PyResult<PyClassInitializer<S>> {
    let hls = hls.map_err(core_err)?;
    Ok(PyClassInitializer::from(PyHls::new(Box::new(hls))).add_subclass(sub))
}

/// M1: a fixed-base facility manipulator (OGFM) executes the arm; the spacecraft
/// ``(g_b, momentum map)`` is integrated in software from the measured ``(q, qd)`` and
/// ``f_e``. ``step`` returns the OGFM joint torques (N m), shape (nq,).
///
/// Args: ``orbital`` (floating-base Model), ``ogfm`` (fixed-base Model with the same joints),
/// ``ee_frame`` (the F/T sensor frame, in both models), keyword ``limit_tolerance`` (rad or m
/// a measured ``q`` may lie outside its limits), and the delay compensation: ``compensation``
/// (``"none"``, ``"prediction"``, ``"passivity"`` or ``"both"``), ``loop_delay`` (the known
/// loop delay in control periods, measurement and command delays together, default 1) and
/// ``max_damping`` (the passivity controller's largest joint damping, 1/s, default 200).
#[pyclass(name = "M1", module = "orbhls", extends = PyHls, frozen)]
pub struct PyM1;

#[pymethods]
impl PyM1 {
    #[new]
    #[pyo3(
        signature = (orbital, ogfm, ee_frame, *, limit_tolerance = None, compensation = None,
                     loop_delay = None, max_damping = None),
        text_signature = "(orbital, ogfm, ee_frame, *, limit_tolerance=0.02, compensation='none', loop_delay=1, max_damping=200.0)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        orbital: &Bound<'_, PyAny>,
        ogfm: &Bound<'_, PyAny>,
        ee_frame: &Bound<'_, PyAny>,
        limit_tolerance: Option<&Bound<'_, PyAny>>,
        compensation: Option<&Bound<'_, PyAny>>,
        loop_delay: Option<&Bound<'_, PyAny>>,
        max_damping: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let cfg = with_compensation(
            config(limit_tolerance)?,
            compensation,
            loop_delay,
            max_damping,
            None,
        )?;
        let (o, f) = (
            &model_arg(orbital, "orbital")?.model,
            &model_arg(ogfm, "ogfm")?.model,
        );
        let ee_frame = str_arg(ee_frame, "ee_frame")?;
        let ee_frame = ee_frame.as_str();
        init(py.detach(|| M1::new(o, f, ee_frame, cfg)), PyM1)
    }
}

/// M2: a vehicle with a wrench (impedance) interface carries the arm; the spacecraft state
/// is read from the measured vehicle pose and twist (required by ``observe`` and ``step``).
/// ``step`` returns ``(tau, vehicle_wrench)``: joint torques (N m, shape (nq,)) and the
/// vehicle actuation wrench ``[f; n]`` in the vehicle flange frame (shape (6,)).
///
/// Args: ``orbital`` (floating-base Model), ``vm`` (floating-base vehicle-manipulator Model),
/// ``ee_frame``, ``vehicle_map`` (``"general"``: matches pose, twist and joints for any
/// vehicle; ``"paper"``: Theorem 2, matches the locked velocity), keyword ``limit_tolerance``.
#[pyclass(name = "M2", module = "orbhls", extends = PyHls, frozen)]
pub struct PyM2;

#[pymethods]
impl PyM2 {
    #[new]
    #[pyo3(
        signature = (orbital, vm, ee_frame, vehicle_map = None, *, limit_tolerance = None),
        text_signature = "(orbital, vm, ee_frame, vehicle_map='general', *, limit_tolerance=0.02)"
    )]
    fn new(
        py: Python<'_>,
        orbital: &Bound<'_, PyAny>,
        vm: &Bound<'_, PyAny>,
        ee_frame: &Bound<'_, PyAny>,
        vehicle_map: Option<&Bound<'_, PyAny>>,
        limit_tolerance: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let map_name = match vehicle_map {
            Some(v) if !v.is_none() => str_arg(v, "vehicle_map")?,
            _ => "general".to_string(),
        };
        let map = match map_name.as_str() {
            "general" => VehicleMap::General,
            "paper" => VehicleMap::Paper,
            other => {
                return Err(PyValueError::new_err(format!(
                    "vehicle_map: expected 'general' or 'paper', got {other:?}"
                )))
            }
        };
        let cfg = HlsConfig {
            vehicle_map: map,
            ..config(limit_tolerance)?
        };
        let (o, f) = (
            &model_arg(orbital, "orbital")?.model,
            &model_arg(vm, "vm")?.model,
        );
        let ee_frame = str_arg(ee_frame, "ee_frame")?;
        let ee_frame = ee_frame.as_str();
        init(py.detach(|| M2::new(o, f, ee_frame, cfg)), PyM2)
    }
}

/// M3: a position-controlled (admittance) vehicle carries the arm; the spacecraft is
/// integrated as in M1 and commanded to the vehicle. ``step`` (vehicle pose and twist
/// required) returns ``(tau, vehicle_pose, vehicle_twist)``: joint torques (N m, shape (nq,)),
/// and the vehicle set-points at the end of the period, a 4x4 pose (inertial frame) and a
/// body twist ``[v; w]`` (6,).
///
/// Args: ``orbital`` (floating-base Model), ``vm`` (floating-base vehicle-manipulator Model),
/// ``ee_frame``, keyword ``limit_tolerance``, and the delay compensation as for M1, with
/// ``vehicle_delay`` (s, default 0): the vehicle's known set-point delay, by which the
/// set-points are sent ahead under prediction.
#[pyclass(name = "M3", module = "orbhls", extends = PyHls, frozen)]
pub struct PyM3;

#[pymethods]
impl PyM3 {
    #[new]
    #[pyo3(
        signature = (orbital, vm, ee_frame, *, limit_tolerance = None, compensation = None,
                     loop_delay = None, max_damping = None, vehicle_delay = None),
        text_signature = "(orbital, vm, ee_frame, *, limit_tolerance=0.02, compensation='none', loop_delay=1, max_damping=200.0, vehicle_delay=0.0)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        orbital: &Bound<'_, PyAny>,
        vm: &Bound<'_, PyAny>,
        ee_frame: &Bound<'_, PyAny>,
        limit_tolerance: Option<&Bound<'_, PyAny>>,
        compensation: Option<&Bound<'_, PyAny>>,
        loop_delay: Option<&Bound<'_, PyAny>>,
        max_damping: Option<&Bound<'_, PyAny>>,
        vehicle_delay: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let cfg = with_compensation(
            config(limit_tolerance)?,
            compensation,
            loop_delay,
            max_damping,
            vehicle_delay,
        )?;
        let (o, f) = (
            &model_arg(orbital, "orbital")?.model,
            &model_arg(vm, "vm")?.model,
        );
        let ee_frame = str_arg(ee_frame, "ee_frame")?;
        let ee_frame = ee_frame.as_str();
        init(py.detach(|| M3::new(o, f, ee_frame, cfg)), PyM3)
    }
}

/// P0 (baseline): the arm as in M1; the spacecraft from the full Hamel equations with state
/// ``(g_b, V_b)`` and the OBSW torques (residual torques make it drift). ``step`` returns the
/// joint torques (N m), shape (nq,). Args as M1.
#[pyclass(name = "P0", module = "orbhls", extends = PyHls, frozen)]
pub struct PyP0;

#[pymethods]
impl PyP0 {
    #[new]
    #[pyo3(
        signature = (orbital, ogfm, ee_frame, *, limit_tolerance = None, compensation = None,
                     loop_delay = None, max_damping = None),
        text_signature = "(orbital, ogfm, ee_frame, *, limit_tolerance=0.02, compensation='none', loop_delay=1, max_damping=200.0)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        orbital: &Bound<'_, PyAny>,
        ogfm: &Bound<'_, PyAny>,
        ee_frame: &Bound<'_, PyAny>,
        limit_tolerance: Option<&Bound<'_, PyAny>>,
        compensation: Option<&Bound<'_, PyAny>>,
        loop_delay: Option<&Bound<'_, PyAny>>,
        max_damping: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let cfg = with_compensation(
            config(limit_tolerance)?,
            compensation,
            loop_delay,
            max_damping,
            None,
        )?;
        let (o, f) = (
            &model_arg(orbital, "orbital")?.model,
            &model_arg(ogfm, "ogfm")?.model,
        );
        let ee_frame = str_arg(ee_frame, "ee_frame")?;
        let ee_frame = ee_frame.as_str();
        init(
            py.detach(|| Baseline::new(BaselineKind::P0, o, f, ee_frame, cfg)),
            PyP0,
        )
    }
}

/// P1 (baseline): the arm as in M1; the spacecraft from the first row of the Hamel
/// equations, with the joint acceleration from differentiated ``qd`` low-pass filtered at
/// ``cutoff_hz`` (Hz, first order). On a fixed-base ``ogfm`` the arm is driven as in M1 and
/// ``step`` returns the joint torques (N m), shape (nq,); on a floating one (a
/// position-controlled vehicle carrying the arm) as in M3, and ``step`` returns
/// ``(tau, vehicle_pose, vehicle_twist)`` with the integrated spacecraft as the set-point.
/// Args as M1, plus ``cutoff_hz``.
#[pyclass(name = "P1", module = "orbhls", extends = PyHls, frozen)]
pub struct PyP1;

#[pymethods]
impl PyP1 {
    #[new]
    #[pyo3(
        signature = (orbital, ogfm, ee_frame, cutoff_hz = None, *, limit_tolerance = None),
        text_signature = "(orbital, ogfm, ee_frame, cutoff_hz=10.0, *, limit_tolerance=0.02)"
    )]
    fn new(
        py: Python<'_>,
        orbital: &Bound<'_, PyAny>,
        ogfm: &Bound<'_, PyAny>,
        ee_frame: &Bound<'_, PyAny>,
        cutoff_hz: Option<&Bound<'_, PyAny>>,
        limit_tolerance: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<PyClassInitializer<Self>> {
        let cfg = HlsConfig {
            p1_cutoff_hz: f64_or(cutoff_hz, "cutoff_hz", 10.0)?,
            ..config(limit_tolerance)?
        };
        let (o, f) = (
            &model_arg(orbital, "orbital")?.model,
            &model_arg(ogfm, "ogfm")?.model,
        );
        let ee_frame = str_arg(ee_frame, "ee_frame")?;
        let ee_frame = ee_frame.as_str();
        init(
            py.detach(|| {
                if f.is_floating() {
                    Baseline::on_vehicle(BaselineKind::P1, o, f, ee_frame, cfg)
                } else {
                    Baseline::new(BaselineKind::P1, o, f, ee_frame, cfg)
                }
            }),
            PyP1,
        )
    }
}
