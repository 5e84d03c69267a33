//! `orbhls.Scenario`: the TOML scenarios of `orbhls-sim` run on the simulated facility, with
//! the reference run, the summary, the time series and the optional MCAP log; the OBSW may be
//! a Python callable. A scenario is read from its file or built from a dict with the file's
//! keys.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use numpy::ndarray::{ArrayD, IxDyn};
use numpy::PyArrayDyn;
use orbhls_core::hls::{Method, OrbitalState};
use orbhls_core::{Force, Motion, Se3};
use orbhls_sim::log::StepRecord;
use orbhls_sim::obsw::{Obsw, ObswOutput};
use orbhls_sim::run::{RunOptions, Runner};
use orbhls_sim::scenario::{self, FacilityKind, Scenario, ScenarioConfig};
use orbhls_sim::SimError;
use pyo3::exceptions::{PyOSError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple, PyType};

use crate::convert::{force_out, motion_out, path_arg, pose_out, str_arg, vec_out, vector};
use crate::OrbhlsError;

/// `orbhls.ScenarioNotFoundError`, created when the module is initialised.
static NOT_FOUND: PyOnceLock<Py<PyType>> = PyOnceLock::new();

/// Creates `ScenarioNotFoundError(OrbhlsError, FileNotFoundError)` and adds it to `m`.
pub(crate) fn register_errors(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    let bases = PyTuple::new(
        py,
        [
            py.get_type::<OrbhlsError>(),
            py.get_type::<pyo3::exceptions::PyFileNotFoundError>(),
        ],
    )?;
    let ns = PyDict::new(py);
    ns.set_item("__module__", "orbhls")?;
    ns.set_item(
        "__doc__",
        "A scenario file that does not exist or cannot be read: both an OrbhlsError (a \
         ValueError) and a FileNotFoundError; the message names the file.",
    )?;
    let ty = py
        .get_type::<PyType>()
        .call1(("ScenarioNotFoundError", bases, ns))?
        .cast_into::<PyType>()?;
    m.add("ScenarioNotFoundError", &ty)?;
    let _ = NOT_FOUND.set(py, ty.unbind());
    Ok(())
}

/// A simulator error as a Python exception carrying its text: configuration errors and run
/// failures are `OrbhlsError`, a log that cannot be written is an `OSError`.
pub(crate) fn sim_err(e: SimError) -> PyErr {
    match e {
        SimError::Output { .. } => PyOSError::new_err(e.to_string()),
        _ => OrbhlsError::new_err(e.to_string()),
    }
}

/// The error of a scenario file that does not exist.
fn not_found(py: Python<'_>, msg: String) -> PyErr {
    match NOT_FOUND.get(py) {
        Some(ty) => PyErr::from_type(ty.bind(py).clone(), (msg,)),
        None => pyo3::exceptions::PyFileNotFoundError::new_err(msg),
    }
}

fn facility_name(kind: FacilityKind) -> &'static str {
    match kind {
        FacilityKind::FixedBase => "fixed_base",
        FacilityKind::AdmittanceVehicle => "admittance_vehicle",
        FacilityKind::ImpedanceVehicle => "impedance_vehicle",
    }
}

/// The first error raised in (or by the return value of) a Python OBSW callback, with the
/// time and the run it was called for.
type Slot = Arc<Mutex<Option<(PyErr, f64, &'static str)>>>;

/// A Python callable `(t, state) -> (f_b_hat, tau_hat)` as an OBSW of the simulator. It holds
/// the GIL only while it converts the state, calls the callable and reads its result.
struct PyObsw {
    callback: Py<PyAny>,
    run: &'static str,
    n: usize,
    error: Slot,
}

/// The state given to the callback.
fn state_dict<'py>(
    py: Python<'py>,
    s: &OrbitalState,
    run: &'static str,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("base_pose", pose_out(py, &s.g_b))?;
    d.set_item("base_twist", motion_out(py, &s.v_b))?;
    d.set_item("locked_velocity", motion_out(py, &s.mu))?;
    d.set_item("momentum", force_out(py, &s.momentum_map))?;
    d.set_item("q", vec_out(py, s.q.as_slice()))?;
    d.set_item("qd", vec_out(py, s.qd.as_slice()))?;
    d.set_item("run", run)?;
    Ok(d)
}

impl PyObsw {
    /// Re-raises a `ValueError` about one returned array with the expected pair of shapes.
    fn returned(&self, obj: &Bound<'_, PyAny>, what: &str, n: usize) -> PyResult<Vec<f64>> {
        let name = format!("obsw return value {what}");
        vector(obj, &name, n).map_err(|e| {
            let py = obj.py();
            if e.is_instance_of::<PyValueError>(py) {
                PyValueError::new_err(format!(
                    "{}; obsw must return (f_b_hat, tau_hat) of shapes (6,) and ({},)",
                    e.value(py),
                    self.n
                ))
            } else {
                e
            }
        })
    }

    fn call(&self, py: Python<'_>, t: f64, s: &OrbitalState, out: &mut ObswOutput) -> PyResult<()> {
        let state = state_dict(py, s, self.run)?;
        let ret = self.callback.bind(py).call1((t, state))?;
        let pair: Option<(Bound<'_, PyAny>, Bound<'_, PyAny>)> =
            if ret.is_instance_of::<PyTuple>() || ret.is_instance_of::<PyList>() {
                match ret.len()? {
                    2 => Some((ret.get_item(0)?, ret.get_item(1)?)),
                    _ => None,
                }
            } else {
                None
            };
        let Some((f_b, tau)) = pair else {
            let got = match ret.len() {
                Ok(k) if ret.is_instance_of::<PyTuple>() || ret.is_instance_of::<PyList>() => {
                    format!("a sequence of length {k}")
                }
                _ => ret
                    .get_type()
                    .name()
                    .map(|n| n.to_string())
                    .unwrap_or_else(|_| "?".to_string()),
            };
            return Err(PyValueError::new_err(format!(
                "obsw return value: expected a pair (f_b_hat, tau_hat) of shapes (6,) and \
                 ({},), got {got}",
                self.n
            )));
        };
        let f_b = self.returned(&f_b, "f_b_hat", 6)?;
        let tau = self.returned(&tau, "tau_hat", self.n)?;
        out.f_b_hat = Force::from_slice(&f_b);
        out.tau_hat.copy_from_slice(&tau);
        Ok(())
    }
}

impl Obsw for PyObsw {
    fn name(&self) -> &'static str {
        "python"
    }

    fn command(
        &mut self,
        t: f64,
        s: &OrbitalState,
        out: &mut ObswOutput,
    ) -> orbhls_core::Result<()> {
        match Python::attach(|py| self.call(py, t, s, out)) {
            Ok(()) => Ok(()),
            Err(e) => {
                let mut slot = self.error.lock().unwrap_or_else(|p| p.into_inner());
                if slot.is_none() {
                    *slot = Some((e, t, self.run));
                }
                Err(orbhls_core::Error::Missing(
                    "OBSW command (the Python callback failed)",
                ))
            }
        }
    }
}

/// The time series of a run, row-major, one row per control period.
struct Series {
    n: usize,
    steps: usize,
    t: Vec<f64>,
    q: Vec<f64>,
    qd: Vec<f64>,
    base_pose: Vec<f64>,
    base_twist: Vec<f64>,
    locked_velocity: Vec<f64>,
    momentum: Vec<f64>,
    tau_hat: Vec<f64>,
    f_b_hat: Vec<f64>,
    tau: Vec<f64>,
    vehicle_wrench: Vec<f64>,
    vehicle_pose: Vec<f64>,
    vehicle_twist: Vec<f64>,
    f_e: Vec<f64>,
    f_e_measured: Vec<f64>,
    contact: Vec<bool>,
    plant_q: Vec<f64>,
    plant_qd: Vec<f64>,
    facility_momentum: Vec<f64>,
    ref_q: Vec<f64>,
    ref_qd: Vec<f64>,
    ref_base_pose: Vec<f64>,
    ref_base_twist: Vec<f64>,
    ref_locked_velocity: Vec<f64>,
    ref_momentum: Vec<f64>,
    ref_f_e: Vec<f64>,
    ref_contact: Vec<bool>,
}

fn push_pose(v: &mut Vec<f64>, g: &Se3) {
    let h = g.to_homogeneous();
    for i in 0..4 {
        for j in 0..4 {
            v.push(h[(i, j)]);
        }
    }
}

fn push_motion(v: &mut Vec<f64>, m: &Motion) {
    v.extend_from_slice(m.to_vec6().as_slice());
}

fn push_force(v: &mut Vec<f64>, f: &Force) {
    v.extend_from_slice(f.to_vec6().as_slice());
}

impl Series {
    fn new(steps: usize, n: usize) -> Self {
        let v = |w: usize| Vec::with_capacity(steps * w);
        Self {
            n,
            steps: 0,
            t: v(1),
            q: v(n),
            qd: v(n),
            base_pose: v(16),
            base_twist: v(6),
            locked_velocity: v(6),
            momentum: v(6),
            tau_hat: v(n),
            f_b_hat: v(6),
            tau: v(n),
            vehicle_wrench: v(6),
            vehicle_pose: v(16),
            vehicle_twist: v(6),
            f_e: v(6),
            f_e_measured: v(6),
            contact: Vec::with_capacity(steps),
            plant_q: v(n),
            plant_qd: v(n),
            facility_momentum: v(6),
            ref_q: v(n),
            ref_qd: v(n),
            ref_base_pose: v(16),
            ref_base_twist: v(6),
            ref_locked_velocity: v(6),
            ref_momentum: v(6),
            ref_f_e: v(6),
            ref_contact: Vec::with_capacity(steps),
        }
    }

    fn push(&mut self, r: &StepRecord) {
        self.steps += 1;
        self.t.push(r.t);
        let h = r.hls;
        self.q.extend_from_slice(h.q.as_slice());
        self.qd.extend_from_slice(h.qd.as_slice());
        push_pose(&mut self.base_pose, &h.g_b);
        push_motion(&mut self.base_twist, &h.v_b);
        push_motion(&mut self.locked_velocity, &h.mu);
        push_force(&mut self.momentum, &h.momentum_map);
        self.tau_hat.extend_from_slice(&r.obsw.tau_hat);
        push_force(&mut self.f_b_hat, &r.obsw.f_b_hat);
        self.tau.extend_from_slice(&r.facility.tau);
        push_force(&mut self.vehicle_wrench, &r.facility.vehicle_wrench);
        push_pose(&mut self.vehicle_pose, &r.facility.vehicle_pose);
        push_motion(&mut self.vehicle_twist, &r.facility.vehicle_twist);
        push_force(&mut self.f_e, &r.contact.0);
        push_force(&mut self.f_e_measured, &r.measurement.f_e);
        self.contact.push(r.contact.1.active());
        self.plant_q.extend_from_slice(r.plant_q);
        self.plant_qd.extend_from_slice(r.plant_qd);
        match &r.facility_momentum {
            Some(j) => push_force(&mut self.facility_momentum, j),
            None => self.facility_momentum.extend_from_slice(&[f64::NAN; 6]),
        }
        let s = r.reference;
        self.ref_q.extend_from_slice(s.q.as_slice());
        self.ref_qd.extend_from_slice(s.qd.as_slice());
        push_pose(&mut self.ref_base_pose, &s.g_b);
        push_motion(&mut self.ref_base_twist, &s.v_b);
        push_motion(&mut self.ref_locked_velocity, &s.mu);
        push_force(&mut self.ref_momentum, &s.momentum_map);
        push_force(&mut self.ref_f_e, &r.ref_contact.0);
        self.ref_contact.push(r.ref_contact.1.active());
    }

    /// Adds every series to `d` as arrays of shape `(steps, ...)` (no copy).
    fn into_dict(self, d: &Bound<'_, PyDict>) -> PyResult<()> {
        let py = d.py();
        let (k, n) = (self.steps, self.n);
        let put = |name: &str, v: Vec<f64>, shape: &[usize]| -> PyResult<()> {
            let a = ArrayD::from_shape_vec(IxDyn(shape), v)
                .map_err(|e| PyValueError::new_err(format!("{name}: {e}")))?;
            d.set_item(name, PyArrayDyn::from_owned_array(py, a))
        };
        put("t", self.t, &[k])?;
        put("q", self.q, &[k, n])?;
        put("qd", self.qd, &[k, n])?;
        put("base_pose", self.base_pose, &[k, 4, 4])?;
        put("base_twist", self.base_twist, &[k, 6])?;
        put("locked_velocity", self.locked_velocity, &[k, 6])?;
        put("momentum", self.momentum, &[k, 6])?;
        put("tau_hat", self.tau_hat, &[k, n])?;
        put("f_b_hat", self.f_b_hat, &[k, 6])?;
        put("tau", self.tau, &[k, n])?;
        put("vehicle_wrench", self.vehicle_wrench, &[k, 6])?;
        put("vehicle_pose", self.vehicle_pose, &[k, 4, 4])?;
        put("vehicle_twist", self.vehicle_twist, &[k, 6])?;
        put("f_e", self.f_e, &[k, 6])?;
        put("f_e_measured", self.f_e_measured, &[k, 6])?;
        let contact = ArrayD::from_shape_vec(IxDyn(&[k]), self.contact)
            .map_err(|e| PyValueError::new_err(format!("contact: {e}")))?;
        d.set_item("contact", PyArrayDyn::from_owned_array(py, contact))?;
        put("plant_q", self.plant_q, &[k, n])?;
        put("plant_qd", self.plant_qd, &[k, n])?;
        put("facility_momentum", self.facility_momentum, &[k, 6])?;
        put("ref_q", self.ref_q, &[k, n])?;
        put("ref_qd", self.ref_qd, &[k, n])?;
        put("ref_base_pose", self.ref_base_pose, &[k, 4, 4])?;
        put("ref_base_twist", self.ref_base_twist, &[k, 6])?;
        put("ref_locked_velocity", self.ref_locked_velocity, &[k, 6])?;
        put("ref_momentum", self.ref_momentum, &[k, 6])?;
        put("ref_f_e", self.ref_f_e, &[k, 6])?;
        let ref_contact = ArrayD::from_shape_vec(IxDyn(&[k]), self.ref_contact)
            .map_err(|e| PyValueError::new_err(format!("ref_contact: {e}")))?;
        d.set_item("ref_contact", PyArrayDyn::from_owned_array(py, ref_contact))
    }
}

/// A scenario of the simulated facility, loaded from its TOML file and checked.
///
/// ``Scenario.from_toml(path)`` loads it; ``run(...)`` runs it on the simulated facility
/// together with its reference run (the orbital robot alone, in free fall, with the same
/// OBSW) and returns the summary and the time series.
#[pyclass(name = "Scenario", module = "orbhls", frozen)]
pub struct PyScenario {
    inner: Arc<Scenario>,
    /// Built by ``from_dict``: no file.
    from_dict: bool,
}

impl PyScenario {
    /// The loaded scenario.
    pub(crate) fn scenario(&self) -> Arc<Scenario> {
        Arc::clone(&self.inner)
    }
}

/// How errors of ``from_dict`` name the scenario (in place of a file).
const DICT_LABEL: &str = "scenario dict";

fn py_type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".to_string())
}

/// The dotted key of `child` in the table at `parent`.
fn key_path(parent: &str, child: &str) -> String {
    if parent.is_empty() {
        child.to_string()
    } else {
        format!("{parent}.{child}")
    }
}

/// A scenario dict as a TOML table: `str` keys; values `bool`, `int`, `float`, `str`,
/// `os.PathLike` (as a string), lists or tuples (arrays of values or of tables), NumPy
/// arrays and scalars (as lists and numbers) and dicts (tables). Errors name the key.
fn toml_table(d: &Bound<'_, PyDict>, at: &str) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let Ok(k) = k.cast::<PyString>() else {
            let place = if at.is_empty() {
                "the scenario dict".to_string()
            } else {
                format!("`{at}`")
            };
            return Err(PyTypeError::new_err(format!(
                "{place}: keys must be str, got {} {}",
                py_type_name(&k),
                k.repr().map(|r| r.to_string()).unwrap_or_default()
            )));
        };
        let k = k.to_str()?.to_owned();
        let key = key_path(at, &k);
        t.insert(k, toml_value(&v, &key)?);
    }
    Ok(t)
}

fn toml_value(v: &Bound<'_, PyAny>, key: &str) -> PyResult<toml::Value> {
    use toml::Value;
    let py = v.py();
    if v.is_none() {
        return Err(PyTypeError::new_err(format!(
            "`{key}`: None is not a scenario value (leave the key out for its default)"
        )));
    }
    if v.is_instance_of::<PyBool>() {
        return Ok(Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return v.extract::<i64>().map(Value::Integer).map_err(|_| {
            PyValueError::new_err(format!("`{key}`: integer {v} out of the 64-bit range"))
        });
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(Value::Float(v.extract()?));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(Value::String(s.to_str()?.to_owned()));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return toml_table(d, key).map(Value::Table);
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut a = Vec::with_capacity(v.len()?);
        for (i, x) in v.try_iter()?.enumerate() {
            a.push(toml_value(&x?, &format!("{key}[{i}]"))?);
        }
        return Ok(Value::Array(a));
    }
    let numpy = py.import("numpy")?;
    if v.is_instance(&numpy.getattr("ndarray")?)? || v.is_instance(&numpy.getattr("generic")?)? {
        // NumPy arrays and scalars: as the equivalent Python lists and numbers.
        return toml_value(&v.call_method0("tolist")?, key);
    }
    if v.is_instance(&py.import("os")?.getattr("PathLike")?)? {
        let p = py.import("os")?.call_method1("fspath", (v,))?;
        if let Ok(s) = p.cast::<PyString>() {
            return Ok(Value::String(s.to_str()?.to_owned()));
        }
    }
    Err(PyTypeError::new_err(format!(
        "`{key}`: expected a bool, int, float, str, list or dict, got {}",
        py_type_name(v)
    )))
}

/// A configuration error of a scenario built from a dict, named after the dict.
fn dict_err(e: SimError) -> PyErr {
    match e {
        SimError::Config { message, .. } => {
            OrbhlsError::new_err(format!("{DICT_LABEL}: {message}"))
        }
        e => sim_err(e),
    }
}

/// An optional method name: `None` gives the scenario's default.
fn method_arg(
    obj: Option<&Bound<'_, PyAny>>,
    s: &Scenario,
    err: fn(SimError) -> PyErr,
) -> PyResult<Method> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(s.default_method);
    };
    let name = str_arg(obj, "method")?;
    let m = Method::parse(&name).ok_or_else(|| {
        PyValueError::new_err(format!(
            "method: unknown method {name:?} (m1, m2, m3, p0, p1)"
        ))
    })?;
    s.check_method(m).map_err(err)?;
    Ok(m)
}

/// An optional non-negative integer seed.
fn seed_arg(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Option<u64>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(None);
    };
    if obj.is_instance_of::<pyo3::types::PyBool>() {
        return Err(PyTypeError::new_err("seed: expected an int, got bool"));
    }
    let v: i128 = obj.extract().map_err(|_| {
        PyTypeError::new_err(format!(
            "seed: expected an int, got {}",
            obj.get_type()
                .name()
                .map(|n| n.to_string())
                .unwrap_or_default()
        ))
    })?;
    u64::try_from(v).map(Some).map_err(|_| {
        PyValueError::new_err(format!("seed: expected an integer in [0, 2**64), got {v}"))
    })
}

#[pymethods]
impl PyScenario {
    /// Reads, parses and checks the scenario file at ``path`` (``str`` or ``os.PathLike``);
    /// model files are resolved relative to its folder.
    #[staticmethod]
    fn from_toml(py: Python<'_>, path: &Bound<'_, PyAny>) -> PyResult<Self> {
        let path: PathBuf = path_arg(path, "path")?;
        match py.detach(|| scenario::load(&path)) {
            Ok(s) => Ok(Self {
                inner: Arc::new(s),
                from_dict: false,
            }),
            Err(e) if !path.is_file() => Err(not_found(py, e.to_string())),
            Err(e) => Err(sim_err(e)),
        }
    }

    /// Builds a scenario from a dict with the keys of a scenario file (as ``tomllib.load``
    /// returns them), checked by the same rules; model paths are relative to ``base_dir``
    /// (default: the current folder).
    #[staticmethod]
    #[pyo3(signature = (config, base_dir = None))]
    fn from_dict(
        py: Python<'_>,
        config: &Bound<'_, PyAny>,
        base_dir: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let d = config.cast::<PyDict>().map_err(|_| {
            PyTypeError::new_err(format!(
                "config: expected a dict, got {}",
                py_type_name(config)
            ))
        })?;
        let dir = match base_dir {
            Some(b) if !b.is_none() => path_arg(b, "base_dir")?,
            _ => PathBuf::from("."),
        };
        if !dir.is_dir() {
            return Err(PyValueError::new_err(format!(
                "base_dir: {} is not a folder",
                dir.display()
            )));
        }
        let table = toml_table(d, "")?;
        let raw = table.clone();
        let mut parsed: ScenarioConfig = toml::Value::Table(table).try_into().map_err(|e| {
            let msg = e.to_string();
            OrbhlsError::new_err(format!(
                "{DICT_LABEL}: {}",
                msg.trim_end().replace('\n', " ")
            ))
        })?;
        orbhls_sim::scenario::config::known_delays(&mut parsed, &raw);
        // The models are found relative to `dir`; with no `name` key the scenario is
        // called "scenario".
        let path: &Path = &dir.join("scenario");
        match py.detach(|| scenario::from_config(path, parsed)) {
            Ok(s) => Ok(Self {
                inner: Arc::new(s),
                from_dict: true,
            }),
            Err(e) => Err(dict_err(e)),
        }
    }

    /// Runs the scenario; see the stub for the arguments and the result.
    #[pyo3(signature = (method = None, obsw = None, log = None, seed = None, series = true, deterministic = false))]
    #[allow(clippy::too_many_arguments)]
    fn run<'py>(
        &self,
        py: Python<'py>,
        method: Option<&Bound<'py, PyAny>>,
        obsw: Option<&Bound<'py, PyAny>>,
        log: Option<&Bound<'py, PyAny>>,
        seed: Option<&Bound<'py, PyAny>>,
        series: bool,
        deterministic: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let s = &*self.inner;
        let err = if self.from_dict { dict_err } else { sim_err };
        let method = method_arg(method, s, err)?;
        let seed = seed_arg(seed)?;
        let mcap = match log {
            Some(p) if !p.is_none() => Some(path_arg(p, "log")?),
            _ => None,
        };
        let n = s.orbital.nq();
        let slot: Slot = Arc::new(Mutex::new(None));
        let callbacks = match obsw {
            Some(f) if !f.is_none() => {
                if !f.is_callable() {
                    return Err(PyTypeError::new_err(format!(
                        "obsw: expected a callable (t, state) -> (f_b_hat, tau_hat) or None, \
                         got {}",
                        f.get_type()
                            .name()
                            .map(|n| n.to_string())
                            .unwrap_or_default()
                    )));
                }
                let make = |run| PyObsw {
                    callback: f.clone().unbind(),
                    run,
                    n,
                    error: slot.clone(),
                };
                Some((make("hls"), make("reference")))
            }
            _ => None,
        };
        let opts = RunOptions {
            method: Some(method),
            seed,
            mcap,
            deterministic,
        };
        let keep = series;
        let outcome = py.detach(|| {
            let runner = match callbacks {
                Some((a, b)) => Runner::with_obsw(s, &opts, Box::new(a), Box::new(b)),
                None => Runner::new(s, &opts),
            }?;
            let mut series = Series::new(if keep { runner.steps() } else { 0 }, n);
            let summary = runner.run_with(
                |_| {},
                |r| {
                    if keep {
                        series.push(r)
                    }
                },
            )?;
            let json = serde_json::to_string_pretty(&summary).map_err(|e| SimError::Output {
                path: "summary".to_string(),
                message: e.to_string(),
            })?;
            Ok::<_, SimError>((json + "\n", series))
        });
        let taken = slot.lock().unwrap_or_else(|p| p.into_inner()).take();
        if let Some((e, t, run)) = taken {
            let _ = e.add_note(
                py,
                format!("raised by the obsw callback at t = {t:.4} s ({run} run)"),
            );
            return Err(e);
        }
        let (json, series) = outcome.map_err(sim_err)?;
        let d = PyDict::new(py);
        let summary = py.import("json")?.call_method1("loads", (&json,))?;
        d.set_item("summary", summary)?;
        d.set_item("summary_json", json)?;
        if keep {
            series.into_dict(&d)?;
        }
        Ok(d)
    }

    /// The scenario's name (its ``name`` key, or the file stem).
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// The ``description`` key.
    #[getter]
    fn description(&self) -> &str {
        &self.inner.config.description
    }

    /// The scenario file, as given; ``None`` for a scenario built by ``from_dict``.
    #[getter]
    fn path(&self) -> Option<PathBuf> {
        (!self.from_dict).then(|| self.inner.path.clone())
    }

    /// The facility kind: ``"fixed_base"``, ``"admittance_vehicle"`` or
    /// ``"impedance_vehicle"``.
    #[getter]
    fn facility(&self) -> &'static str {
        facility_name(self.inner.config.facility.kind)
    }

    /// The methods valid on this scenario, in the order of its ``methods`` key (default:
    /// every method of the facility).
    #[getter]
    fn methods(&self) -> Vec<&'static str> {
        self.inner.methods.iter().map(|m| m.name()).collect()
    }

    /// The method run when none is given.
    #[getter]
    fn default_method(&self) -> &'static str {
        self.inner.default_method.name()
    }

    /// Control period (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.config.dt
    }

    /// Simulated duration (s).
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.config.duration
    }

    /// Number of control periods, ``round(duration / dt)``.
    #[getter]
    fn steps(&self) -> usize {
        self.inner.steps()
    }

    /// The scenario's seed (used when ``run`` gets none).
    #[getter]
    fn seed(&self) -> u64 {
        self.inner.config.seed
    }

    /// Number of arm joints.
    #[getter]
    fn nq(&self) -> usize {
        self.inner.orbital.nq()
    }

    /// The end-effector (F/T sensor) frame.
    #[getter]
    fn ee_frame(&self) -> &str {
        &self.inner.config.orbital.ee_frame
    }

    fn __repr__(&self) -> String {
        let s = &*self.inner;
        let methods: Vec<&str> = s.methods.iter().map(|m| m.name()).collect();
        format!(
            "Scenario({:?}, facility={:?}, methods={methods:?}, dt={}, steps={})",
            s.name,
            facility_name(s.config.facility.kind),
            s.config.dt,
            s.steps()
        )
    }
}
