//! `orbhls.Supervisor`: the safety supervisor of `orbhls_core::safety` around a modality.

use std::sync::{Arc, Mutex};

use orbhls_core::hls::{
    CheckedMeasurement, CheckedPeriod, CheckedReset, FacilityCommand, Hls, Measurement, Method,
    ObswCommand, OrbitalState, Validator, VehicleMeasurement,
};
use orbhls_core::safety::{Fault, SafetyConfig, Supervisor};
use orbhls_core::spatial::{Force, Motion, Se3};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::convert::{
    core_err, f64_arg, force_arg, force_out, motion_arg, motion_out, pose_or_identity, pose_out,
    str_arg, vec_out, vector,
};
use crate::hls::PyHls;
use crate::model::PyModel;

/// A modality shared with its Python object, with copies of its state and command (so that
/// references can be handed out without holding its lock).
struct Shared {
    hls: Arc<Mutex<Box<dyn Hls + Send>>>,
    method: Method,
    validator: Validator,
    state: OrbitalState,
    cmd: FacilityCommand,
}

fn copy_state(dst: &mut OrbitalState, src: &OrbitalState) {
    dst.g_b = src.g_b;
    dst.v_b = src.v_b;
    dst.mu = src.mu;
    dst.momentum_map = src.momentum_map;
    dst.q.copy_from(&src.q);
    dst.qd.copy_from(&src.qd);
}

fn copy_command(dst: &mut FacilityCommand, src: &FacilityCommand) {
    dst.tau.copy_from(&src.tau);
    dst.vehicle_wrench = src.vehicle_wrench;
    dst.vehicle_pose = src.vehicle_pose;
    dst.vehicle_twist = src.vehicle_twist;
}

impl Hls for Shared {
    fn method(&self) -> Method {
        self.method
    }
    fn validator(&self) -> &Validator {
        &self.validator
    }
    fn state(&self) -> &OrbitalState {
        &self.state
    }
    fn reset_checked(&mut self, r: CheckedReset<'_>) -> orbhls_core::Result<()> {
        let hls = Arc::clone(&self.hls);
        let mut h = hls.lock().unwrap_or_else(|e| e.into_inner());
        h.reset_checked(r)?;
        copy_state(&mut self.state, h.state());
        Ok(())
    }
    fn observe_checked(&mut self, m: CheckedMeasurement<'_>) -> orbhls_core::Result<&OrbitalState> {
        let hls = Arc::clone(&self.hls);
        let mut h = hls.lock().unwrap_or_else(|e| e.into_inner());
        let s = h.observe_checked(m)?;
        copy_state(&mut self.state, s);
        Ok(&self.state)
    }
    fn step_checked(&mut self, p: CheckedPeriod<'_>) -> orbhls_core::Result<&FacilityCommand> {
        let hls = Arc::clone(&self.hls);
        let mut h = hls.lock().unwrap_or_else(|e| e.into_inner());
        let cmd = h.step_checked(p)?;
        copy_command(&mut self.cmd, cmd);
        copy_state(&mut self.state, h.state());
        Ok(&self.cmd)
    }
}

/// The fault as a dict: ``quantity``, ``description``, ``index``, ``value``, ``limit``,
/// ``message``.
fn fault_dict<'py>(py: Python<'py>, f: &Fault) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("quantity", f.quantity().name())?;
    d.set_item("description", f.quantity().description())?;
    d.set_item("index", f.index())?;
    d.set_item("value", f.value())?;
    d.set_item("limit", f.limit())?;
    d.set_item("message", f.to_string())?;
    Ok(d)
}

fn opt_f64(obj: Option<&Bound<'_, PyAny>>, name: &str, default: f64) -> PyResult<f64> {
    match obj {
        Some(o) if !o.is_none() => f64_arg(o, name),
        _ => Ok(default),
    }
}

fn opt_vec(obj: Option<&Bound<'_, PyAny>>, name: &str, n: usize) -> PyResult<Option<Vec<f64>>> {
    match obj {
        Some(o) if !o.is_none() => vector(o, name, n).map(Some),
        _ => Ok(None),
    }
}

/// The safety supervisor around a modality (see ``orbhls_core::safety``): it checks every
/// period's inputs (timestamps, the period, NaN, measured joint positions and velocities
/// against the URDF limits with margins, the vehicle's workspace and speed) and the wrapped
/// modality's command (NaN, torque limits and rate, vehicle set-points, the momentum-map
/// jump beyond the applied wrench). On a fault it latches and returns a safe command in the
/// same period: the arm holds against gravity with damping, ``g(q) - D qd``, clamped to the
/// torque limits (zero torque when ``q`` is not finite); a vehicle holds its last valid
/// measured pose with zero twist. ``fault`` is then a dict; ``clear_fault`` or ``reset``
/// clear it once the condition has gone.
///
/// Args: ``hls`` (an ``orbhls.Hls``: M1, M2, M3, P0, P1; it should not be stepped directly
/// afterwards), ``orbital`` (floating-base Model), ``facility`` (the facility's Model: the
/// fixed-base arm, or the floating vehicle-manipulator), ``ee_frame``; keywords: the limits
/// of ``SafetyConfig`` (``position_margin``, ``velocity_scale``, ``torque_scale``,
/// ``torque_rate_limit``, ``workspace_min``, ``workspace_max``, ``vehicle_speed_limit``,
/// ``vehicle_angular_speed_limit``, ``vehicle_setpoint_rate_limit``,
/// ``vehicle_setpoint_angular_rate_limit``, ``momentum_jump_tol``, ``max_period``, ``damping``
/// (nq,), ``vehicle_damping`` (2,)).
#[pyclass(name = "Supervisor", module = "orbhls", frozen)]
pub struct PySupervisor {
    inner: Mutex<Supervisor<Shared>>,
    method: Method,
    nq: usize,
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

impl PySupervisor {
    fn lock(&self) -> std::sync::MutexGuard<'_, Supervisor<Shared>> {
        self.inner.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Joint vectors of the wrong length or with NaN are passed on (the supervisor checks
    /// them and latches a fault); only non-numeric arguments raise.
    fn inputs(
        &self,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        f_e: Option<&Bound<'_, PyAny>>,
        vehicle_pose: Option<&Bound<'_, PyAny>>,
        vehicle_twist: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Inputs> {
        let q = raw_vector(q, "q")?;
        let qd = raw_vector(qd, "qd")?;
        let f_e = match f_e {
            Some(o) if !o.is_none() => {
                let v = raw_vector(o, "f_e")?;
                if v.len() != 6 {
                    return Err(PyValueError::new_err("f_e: expected shape (6,)"));
                }
                Force::from_slice(&v)
            }
            _ => Force::zero(),
        };
        let given = |o: Option<&Bound<'_, PyAny>>| o.is_some_and(|o| !o.is_none());
        let vehicle = match (given(vehicle_pose), given(vehicle_twist)) {
            (true, true) => Some(VehicleMeasurement {
                pose: pose_or_identity(vehicle_pose, "vehicle_pose")?,
                twist: motion_arg(vehicle_twist, "vehicle_twist")?,
            }),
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

    fn fault_of<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let f = self.lock().fault().cloned();
        f.map(|f| fault_dict(py, &f)).transpose()
    }
}

/// A 1-D float vector of any length, NaN allowed.
fn raw_vector(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    let np = obj.py().import("numpy")?;
    let a = np
        .call_method1("asarray", (obj, "float64"))
        .map_err(|e| PyTypeError::new_err(format!("{name}: expected a real vector ({e})")))?;
    let a = a.call_method0("ravel")?;
    a.call_method0("tolist")?
        .extract::<Vec<f64>>()
        .map_err(|e| PyTypeError::new_err(format!("{name}: expected a real vector ({e})")))
}

#[pymethods]
impl PySupervisor {
    #[new]
    #[pyo3(signature = (
        hls, orbital, facility, ee_frame, *, position_margin = None, velocity_scale = None,
        torque_scale = None, torque_rate_limit = None, workspace_min = None,
        workspace_max = None, vehicle_speed_limit = None, vehicle_angular_speed_limit = None,
        vehicle_setpoint_rate_limit = None, vehicle_setpoint_angular_rate_limit = None,
        momentum_jump_tol = None, max_period = None, damping = None, vehicle_damping = None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        hls: &Bound<'_, PyAny>,
        orbital: &Bound<'_, PyAny>,
        facility: &Bound<'_, PyAny>,
        ee_frame: &Bound<'_, PyAny>,
        position_margin: Option<&Bound<'_, PyAny>>,
        velocity_scale: Option<&Bound<'_, PyAny>>,
        torque_scale: Option<&Bound<'_, PyAny>>,
        torque_rate_limit: Option<&Bound<'_, PyAny>>,
        workspace_min: Option<&Bound<'_, PyAny>>,
        workspace_max: Option<&Bound<'_, PyAny>>,
        vehicle_speed_limit: Option<&Bound<'_, PyAny>>,
        vehicle_angular_speed_limit: Option<&Bound<'_, PyAny>>,
        vehicle_setpoint_rate_limit: Option<&Bound<'_, PyAny>>,
        vehicle_setpoint_angular_rate_limit: Option<&Bound<'_, PyAny>>,
        momentum_jump_tol: Option<&Bound<'_, PyAny>>,
        max_period: Option<&Bound<'_, PyAny>>,
        damping: Option<&Bound<'_, PyAny>>,
        vehicle_damping: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let h = hls
            .cast::<PyHls>()
            .map_err(|_| PyTypeError::new_err("hls: expected an orbhls.Hls (M1, M2, M3, P0, P1)"))?
            .get();
        let model = |o: &Bound<'_, PyAny>, name: &str| -> PyResult<orbhls_core::Model> {
            o.cast::<PyModel>()
                .map(|m| m.get().model.clone())
                .map_err(|_| PyTypeError::new_err(format!("{name}: expected an orbhls.Model")))
        };
        let (orbital, facility) = (model(orbital, "orbital")?, model(facility, "facility")?);
        let ee_frame = str_arg(ee_frame, "ee_frame")?;
        let d = SafetyConfig::default();
        let n = facility.nq();
        let corner = |o: Option<&Bound<'_, PyAny>>, name: &str, default: [f64; 3]| {
            opt_vec(o, name, 3).map(|v| v.map_or(default, |v| [v[0], v[1], v[2]]))
        };
        let config = SafetyConfig {
            position_margin: opt_f64(position_margin, "position_margin", d.position_margin)?,
            velocity_scale: opt_f64(velocity_scale, "velocity_scale", d.velocity_scale)?,
            torque_scale: opt_f64(torque_scale, "torque_scale", d.torque_scale)?,
            torque_rate_limit: opt_f64(
                torque_rate_limit,
                "torque_rate_limit",
                d.torque_rate_limit,
            )?,
            workspace_min: corner(workspace_min, "workspace_min", d.workspace_min)?,
            workspace_max: corner(workspace_max, "workspace_max", d.workspace_max)?,
            vehicle_speed_limit: opt_f64(
                vehicle_speed_limit,
                "vehicle_speed_limit",
                d.vehicle_speed_limit,
            )?,
            vehicle_angular_speed_limit: opt_f64(
                vehicle_angular_speed_limit,
                "vehicle_angular_speed_limit",
                d.vehicle_angular_speed_limit,
            )?,
            vehicle_setpoint_rate_limit: opt_f64(
                vehicle_setpoint_rate_limit,
                "vehicle_setpoint_rate_limit",
                d.vehicle_setpoint_rate_limit,
            )?,
            vehicle_setpoint_angular_rate_limit: opt_f64(
                vehicle_setpoint_angular_rate_limit,
                "vehicle_setpoint_angular_rate_limit",
                d.vehicle_setpoint_angular_rate_limit,
            )?,
            momentum_jump_tol: opt_f64(
                momentum_jump_tol,
                "momentum_jump_tol",
                d.momentum_jump_tol,
            )?,
            max_period: opt_f64(max_period, "max_period", d.max_period)?,
            damping: opt_vec(damping, "damping", n)?.unwrap_or_default(),
            vehicle_damping: opt_vec(vehicle_damping, "vehicle_damping", 2)?
                .map_or(d.vehicle_damping, |v| [v[0], v[1]]),
        };
        let shared = h.shared();
        let (method, validator, state) = {
            let g = shared.lock().unwrap_or_else(|e| e.into_inner());
            (g.method(), g.validator().clone(), g.state().clone())
        };
        let nq = validator.nq();
        let inner = Shared {
            hls: shared,
            method,
            validator,
            state,
            cmd: FacilityCommand {
                tau: nalgebra::DVector::zeros(nq),
                vehicle_wrench: Force::zero(),
                vehicle_pose: Se3::identity(),
                vehicle_twist: Motion::zero(),
            },
        };
        let sup = py
            .detach(|| Supervisor::new(inner, &orbital, &facility, &ee_frame, config))
            .map_err(core_err)?;
        Ok(Self {
            inner: Mutex::new(sup),
            method,
            nq,
        })
    }

    /// Resets the wrapped modality and clears the fault, if the state passes the joint (and
    /// workspace) checks; raises ``OrbhlsError`` naming the condition otherwise.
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

    /// The wrapped modality's observation after the input checks (a dict as ``Hls.observe``);
    /// raises ``OrbhlsError`` when a check fails (the fault is then latched) or while a fault
    /// is latched.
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
        let s = py
            .detach(|| {
                let mut sup = self.lock();
                sup.observe(&inputs.measurement()).cloned()
            })
            .map_err(core_err)?;
        let d = PyDict::new(py);
        d.set_item("base_pose", pose_out(py, &s.g_b))?;
        d.set_item("base_twist", motion_out(py, &s.v_b))?;
        d.set_item("locked_velocity", motion_out(py, &s.mu))?;
        d.set_item("momentum", force_out(py, &s.momentum_map))?;
        d.set_item("q", vec_out(py, s.q.as_slice()))?;
        d.set_item("qd", vec_out(py, s.qd.as_slice()))?;
        Ok(d)
    }

    /// One supervised period: returns the command as ``Hls.step`` does (the safe command
    /// while a fault is latched; check ``fault``). ``t`` is the measurement timestamp (s):
    /// when given, stale and out-of-order timestamps are faults. Never raises on a fault.
    #[pyo3(signature = (
        q, qd, tau_hat, f_b_hat = None, f_e = None, dt = None, vehicle_pose = None,
        vehicle_twist = None, t = None
    ))]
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
        t: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let inputs = self.inputs(q, qd, f_e, vehicle_pose, vehicle_twist)?;
        let tau_hat = raw_vector(tau_hat, "tau_hat")?;
        let dt = opt_f64(dt, "dt", 1e-3)?;
        let t = match t {
            Some(o) if !o.is_none() => Some(f64_arg(o, "t")?),
            _ => None,
        };
        let f_b_hat = force_arg(f_b_hat, "f_b_hat")?;
        let cmd = py.detach(|| {
            let c = ObswCommand {
                tau_hat: &tau_hat,
                f_b_hat,
            };
            let m = inputs.measurement();
            let mut sup = self.lock();
            match t {
                Some(t) => sup.step_at(t, &m, &c, dt).command.clone(),
                None => {
                    let _ = sup.step(&m, &c, dt);
                    sup.command().clone()
                }
            }
        });
        let tau = vec_out(py, cmd.tau.as_slice()).into_any();
        Ok(match self.method {
            Method::M1 | Method::P0 | Method::P1 => tau,
            Method::M2 => {
                PyTuple::new(py, [tau, force_out(py, &cmd.vehicle_wrench).into_any()])?.into_any()
            }
            Method::M3 => PyTuple::new(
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

    /// Clears the latched fault if the measurement passes every input check (and ``t``, when
    /// given, advances past the last valid timestamp); raises ``OrbhlsError`` naming the
    /// condition that persists otherwise.
    #[pyo3(signature = (q, qd, f_e = None, vehicle_pose = None, vehicle_twist = None, t = None))]
    #[allow(clippy::too_many_arguments)]
    fn clear_fault(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        f_e: Option<&Bound<'_, PyAny>>,
        vehicle_pose: Option<&Bound<'_, PyAny>>,
        vehicle_twist: Option<&Bound<'_, PyAny>>,
        t: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let inputs = self.inputs(q, qd, f_e, vehicle_pose, vehicle_twist)?;
        let t = match t {
            Some(o) if !o.is_none() => Some(f64_arg(o, "t")?),
            _ => None,
        };
        py.detach(|| {
            let mut sup = self.lock();
            match t {
                Some(t) => sup.clear_fault_at(t, &inputs.measurement()),
                None => sup.clear_fault(&inputs.measurement()),
            }
        })
        .map_err(core_err)
    }

    /// The latched fault: ``None``, or a dict with ``quantity`` (short name: ``"q"``,
    /// ``"qd"``, ``"tau"``, ``"tau_rate"``, ``"momentum_jump"``, ``"period"``,
    /// ``"timestamp"``, …), ``description``, ``index`` (or ``None``), ``value``, ``limit``
    /// (NaN where none) and ``message`` (a sentence).
    #[getter]
    fn fault<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.fault_of(py)
    }

    /// The joint damping ``D`` of the safe hold (N m s/rad).
    #[getter]
    fn damping<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        let d = self.lock().damping().to_vec();
        vec_out(py, &d)
    }

    /// The wrapped modality: ``"m1"``, …
    #[getter]
    fn method(&self) -> &'static str {
        self.method.name()
    }

    /// Number of arm joints.
    #[getter]
    fn nq(&self) -> usize {
        self.nq
    }

    fn __repr__(&self) -> String {
        format!(
            "Supervisor({}, nq={}, fault={})",
            self.method.name().to_uppercase(),
            self.nq,
            self.lock()
                .fault()
                .map_or("None".to_string(), |f| format!("{f:?}"))
        )
    }
}
