//! Python bindings of orbhls: the extension module `orbhls._orbhls`, re-exported by the
//! `orbhls` package (see `python/orbhls`).
//!
//! - [`model::PyModel`] (`orbhls.Model`): URDF models and the rigid-body algorithms, one state
//!   at a time or batched over many (`rnea_batch`, `aba_batch`, `crba_batch`,
//!   `frame_jacobian_batch`).
//! - [`hls`] (`orbhls.M1`, `M2`, `M3`, `P0`, `P1`): the HLS modalities.
//! - [`safety::PySupervisor`] (`orbhls.Supervisor`): the safety supervisor around a modality.
//! - [`scenario::PyScenario`] (`orbhls.Scenario`): the TOML scenarios of `orbhls-sim` run on
//!   the simulated facility, with the reference run, the summary, the time series, the MCAP
//!   log, and optionally a Python OBSW.
//! - `orbhls.OrbhlsError` (a `ValueError`): errors of the core and of the scenarios, with
//!   their message; `orbhls.ScenarioNotFoundError` (also a `FileNotFoundError`): a scenario
//!   file that cannot be read.
//!
//! Arguments are converted and checked (shape, dtype, finiteness) before any Rust call; the
//! computations run with the GIL released.
#![warn(missing_docs)]

use pyo3::prelude::*;

mod analysis;
mod batch;
mod convert;
pub mod hls;
pub mod model;
pub mod safety;
pub mod scenario;

pyo3::create_exception!(
    orbhls,
    OrbhlsError,
    pyo3::exceptions::PyValueError,
    "An error reported by the orbhls core (URDF loading, model checks, dynamics, HLS) or by \
     the scenario runner (scenario files, run failures); a subclass of ValueError whose \
     message is the Rust error's."
);

/// The extension module.
#[pymodule]
fn _orbhls(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("OrbhlsError", m.py().get_type::<OrbhlsError>())?;
    m.add_class::<model::PyModel>()?;
    m.add_class::<hls::PyHls>()?;
    m.add_class::<hls::PyM1>()?;
    m.add_class::<hls::PyM2>()?;
    m.add_class::<hls::PyM3>()?;
    m.add_class::<hls::PyP0>()?;
    m.add_class::<hls::PyP1>()?;
    m.add_class::<safety::PySupervisor>()?;

    m.add_class::<scenario::PyScenario>()?;
    m.add_function(wrap_pyfunction!(analysis::loop_analysis, m)?)?;
    scenario::register_errors(m)?;
    Ok(())
}
