//! Python bindings of orbhls: the extension module `orbhls._orbhls`, re-exported by the
//! `orbhls` package (see `python/orbhls`).
//!
//! - [`model::PyModel`] (`orbhls.Model`): URDF models and the rigid-body algorithms.
//! - [`hls`] (`orbhls.M1`, `M2`, `M3`, `P0`, `P1`): the HLS modalities.
//! - `orbhls.OrbhlsError` (a `ValueError`): errors of the core, with its message.
//!
//! Arguments are converted and checked (shape, dtype, finiteness) before any Rust call; the
//! computations run with the GIL released.
#![warn(missing_docs)]

use pyo3::prelude::*;

mod convert;
pub mod hls;
pub mod model;

pyo3::create_exception!(
    orbhls,
    OrbhlsError,
    pyo3::exceptions::PyValueError,
    "An error reported by the orbhls core (URDF loading, model checks, dynamics, HLS); a \
     subclass of ValueError whose message is the core's."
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

    // ---------------------------------------------------------------------------------------
    // Scenario runner: `orbhls.Scenario` will wrap the scenario runner of crates/sim and be
    // registered here. It does not exist yet.
    // ---------------------------------------------------------------------------------------
    Ok(())
}
