//! `orbhls.loop_analysis`: the linearized fixed-base M1 loop of a scenario against the loop
//! delay.

use numpy::{Complex64, PyArray1};
use orbhls_sim::analysis::{analyze, AnalysisOptions, FrictionModel, Point};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::scenario::{sim_err, PyScenario};

/// The linearized fixed-base M1 loop of a scenario at rest, for every total loop delay
/// ``d`` (periods, measurement plus command delay) of ``delays`` (inclusive bounds).
#[pyfunction]
#[pyo3(signature = (scenario, delays = (0, 12), at = "start", friction = "viscous"))]
pub fn loop_analysis<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    delays: (usize, usize),
    at: &str,
    friction: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let at = match at {
        "start" => Point::Start,
        "goal" => Point::Goal,
        _ => {
            return Err(PyValueError::new_err(format!(
                "at: unknown point `{at}` (start, goal)"
            )))
        }
    };
    let friction = match friction {
        "viscous" => FrictionModel::Viscous,
        "tangent" => FrictionModel::Tangent,
        "none" => FrictionModel::None,
        _ => {
            return Err(PyValueError::new_err(format!(
                "friction: unknown model `{friction}` (viscous, tangent, none)"
            )))
        }
    };
    if delays.0 > delays.1 {
        return Err(PyValueError::new_err(format!(
            "delays: empty range {delays:?}"
        )));
    }
    let s = scenario.scenario();
    let opts = AnalysisOptions {
        delays: delays.0..=delays.1,
        at,
        friction,
    };
    let a = py.detach(|| analyze(&s, &opts)).map_err(sim_err)?;
    let d = PyDict::new(py);
    let column = |f: fn(&orbhls_sim::analysis::DelayRow) -> f64| {
        PyArray1::from_vec(py, a.rows.iter().map(f).collect())
    };
    d.set_item("scenario", &a.scenario)?;
    d.set_item("q", PyArray1::from_slice(py, &a.q))?;
    d.set_item("dt", a.dt)?;
    d.set_item("orbital_hz", PyArray1::from_slice(py, &a.orbital_hz))?;
    d.set_item(
        "orbital_damping_rates",
        PyArray1::from_slice(py, &a.orbital_damping_rates),
    )?;
    let delays: Vec<i64> = a.rows.iter().map(|r| r.total_delay as i64).collect();
    d.set_item("delays", PyArray1::from_vec(py, delays))?;
    d.set_item("spectral_radius", column(|r| r.spectral_radius))?;
    d.set_item("dominant_hz", column(|r| r.dominant_hz))?;
    d.set_item("fast_mode_modulus", column(|r| r.fast_mode_modulus))?;
    d.set_item("fast_mode_hz", column(|r| r.fast_mode_hz))?;
    let eig = PyList::empty(py);
    for r in &a.rows {
        let z: Vec<Complex64> = r
            .eigenvalues
            .iter()
            .map(|[re, im]| Complex64::new(*re, *im))
            .collect();
        eig.append(PyArray1::from_vec(py, z))?;
    }
    d.set_item("eigenvalues", eig)?;
    d.set_item("first_unstable_delay", a.first_unstable_delay)?;
    Ok(d)
}
