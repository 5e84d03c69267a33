//! Batched calls of `orbhls.Model`: one algorithm over many states at once.
//!
//! Every argument is converted and checked while the GIL is held, as in the single-state
//! calls (shape, dtype, finite entries, rigid base poses), and copied into one Rust buffer per
//! argument. The loop over the states then runs with the GIL released on the model's one
//! workspace, appending each result to one output buffer allocated for the whole batch, which
//! becomes the returned array without a copy. Nothing in the loop allocates.
//!
//! Row `k` of every input is state `k`; an algorithm failing at state `k` (an inertia that is
//! not positive definite, say) raises `OrbhlsError` with the core's message prefixed by
//! `state k`.

use nalgebra::DMatrix;
use numpy::ndarray::{Array2, Array3};
use numpy::{PyArray2, PyArray3, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use orbhls_core::algorithms as alg;
use orbhls_core::spatial::Se3;
use orbhls_core::{Data, FrameId, Model};
use pyo3::exceptions::{PyMemoryError, PyTypeError, PyValueError};
use pyo3::prelude::*;

use crate::convert::{as_f64_array, py_float, rigid_pose, shape_str};
use crate::model::PyModel;
use crate::OrbhlsError;

/// A batch of states: `n` rows of `cols` numbers, row-major.
struct Rows {
    n: usize,
    cols: usize,
    data: Vec<f64>,
}

impl Rows {
    /// Row `k` (`k < n`).
    fn row(&self, k: usize) -> &[f64] {
        &self.data[k * self.cols..(k + 1) * self.cols]
    }
}

/// A shape with a leading batch dimension, `(N, 7)` while `N` is not known yet.
fn batch_shape(n: Option<usize>, tail: &[usize]) -> String {
    let mut parts = vec![n.map_or_else(|| "N".to_string(), |n| n.to_string())];
    parts.extend(tail.iter().map(|d| d.to_string()));
    format!("({})", parts.join(", "))
}

fn batch_shape_error(name: &str, n: Option<usize>, tail: &[usize], got: &[usize]) -> PyErr {
    PyValueError::new_err(format!(
        "{name}: expected shape {}, got {}",
        batch_shape(n, tail),
        shape_str(got)
    ))
}

/// The first non-finite entry of `x`, reported with its multi-index in `shape`.
fn non_finite(name: &str, x: &[f64], shape: &[usize]) -> PyResult<()> {
    let Some(k) = x.iter().position(|v| !v.is_finite()) else {
        return Ok(());
    };
    let mut index = vec![0; shape.len()];
    let mut rest = k;
    for (i, d) in shape.iter().enumerate().rev() {
        index[i] = rest % d;
        rest /= d;
    }
    let index: Vec<String> = index.iter().map(|i| i.to_string()).collect();
    Err(PyValueError::new_err(format!(
        "{name}: non-finite value {} at index ({})",
        py_float(x[k]),
        index.join(", ")
    )))
}

/// The elements of an array in row-major (logical) order, copied while the GIL is held; an
/// array too large for memory (a broadcast view, say) raises `MemoryError`.
fn copy_elements(a: &Bound<'_, PyArrayDyn<f64>>, name: &str) -> PyResult<Vec<f64>> {
    let len = a.len();
    let mut out = Vec::new();
    out.try_reserve_exact(len).map_err(|_| {
        PyMemoryError::new_err(format!("{name}: cannot copy an array of {len} numbers"))
    })?;
    let view = a
        .try_readonly()
        .map_err(|e| PyValueError::new_err(format!("{name}: {e}")))?;
    // `as_slice` gives the memory order, row-major only for a C-contiguous array.
    match view.as_slice() {
        Ok(x) if a.is_c_contiguous() => out.extend_from_slice(x),
        _ => out.extend(view.as_array().iter()),
    }
    Ok(out)
}

/// A 2-D argument of shape `(n, cols)`, copied out of Python; `n = None` takes the number of
/// rows from the argument itself (the first batched argument).
fn rows_arg(obj: &Bound<'_, PyAny>, name: &str, n: Option<usize>, cols: usize) -> PyResult<Rows> {
    let expected = batch_shape(n, &[cols]);
    if obj.is_none() {
        return Err(PyTypeError::new_err(format!(
            "{name}: expected an array of shape {expected}, got None"
        )));
    }
    let a = as_f64_array(obj, name, &expected)?;
    let shape = a.shape();
    let rows = match shape {
        [r, c] if *c == cols && (n.is_none() || n == Some(*r)) => *r,
        _ => return Err(batch_shape_error(name, n, &[cols], shape)),
    };
    let data = copy_elements(&a, name)?;
    non_finite(name, &data, shape)?;
    Ok(Rows {
        n: rows,
        cols,
        data,
    })
}

/// The base poses of a batch: one for every state, or one per state.
enum BasePoses {
    /// The same pose for every state.
    One(Se3),
    /// Pose `k` for state `k`.
    PerState(Vec<Se3>),
}

impl BasePoses {
    /// The pose of state `k` (`k < n`).
    fn get(&self, k: usize) -> &Se3 {
        match self {
            BasePoses::One(g) => g,
            BasePoses::PerState(g) => &g[k],
        }
    }
}

/// `base_pose`: `None` (identity), one 4x4 pose for the whole batch, or `(n, 4, 4)` poses.
fn base_poses_arg(obj: Option<&Bound<'_, PyAny>>, name: &str, n: usize) -> PyResult<BasePoses> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(BasePoses::One(Se3::identity()));
    };
    let expected = format!("(4, 4) or {}", batch_shape(Some(n), &[4, 4]));
    let a = as_f64_array(obj, name, &expected)?;
    let shape = a.shape().to_vec();
    if shape != [4, 4] && shape != [n, 4, 4] {
        return Err(PyValueError::new_err(format!(
            "{name}: expected shape {expected}, got {}",
            shape_str(&shape)
        )));
    }
    let m = copy_elements(&a, name)?;
    non_finite(name, &m, &shape)?;
    if shape.len() == 2 {
        return Ok(BasePoses::One(rigid_pose(&m, name)?));
    }
    let poses = m
        .chunks_exact(16)
        .enumerate()
        .map(|(k, g)| rigid_pose(g, &format!("{name}[{k}]")))
        .collect::<PyResult<Vec<Se3>>>()?;
    Ok(BasePoses::PerState(poses))
}

/// The error of the algorithm at state `k`.
fn state_err((k, e): (usize, orbhls_core::Error)) -> PyErr {
    OrbhlsError::new_err(format!("state {k}: {e}"))
}

/// A result buffer of `n` states of shape `(r, c)` as an array of shape `(n, r, c)`.
fn out3(
    py: Python<'_>,
    n: usize,
    r: usize,
    c: usize,
    buf: Vec<f64>,
) -> PyResult<Bound<'_, PyArray3<f64>>> {
    let a =
        Array3::from_shape_vec((n, r, c), buf).map_err(|e| OrbhlsError::new_err(e.to_string()))?;
    Ok(PyArray3::from_owned_array(py, a))
}

/// A result buffer of `n` states of length `c` as an array of shape `(n, c)`.
fn out2(py: Python<'_>, n: usize, c: usize, buf: Vec<f64>) -> PyResult<Bound<'_, PyArray2<f64>>> {
    let a = Array2::from_shape_vec((n, c), buf).map_err(|e| OrbhlsError::new_err(e.to_string()))?;
    Ok(PyArray2::from_owned_array(py, a))
}

/// Appends a matrix to `out`, row-major.
fn push_rows(m: &DMatrix<f64>, out: &mut Vec<f64>) {
    let (rows, cols) = m.shape();
    let a = m.as_slice(); // column-major: m(r, c) = a[r + c rows]
    for r in 0..rows {
        out.extend(a.iter().skip(r).step_by(rows).take(cols));
    }
}

/// Appends the symmetric joint-space inertia to `out`: its column-major storage is its
/// row-major one. (The core fills both triangles; the tests compare with `Model.crba`.)
fn push_symmetric(m: &DMatrix<f64>, out: &mut Vec<f64>) {
    out.extend_from_slice(m.as_slice());
}

/// Runs `step` on every state with the GIL released, appending `result(data)` (`len` numbers)
/// to the output after each one. The output is allocated once, for all `n` states, and never
/// grows.
fn run_batch(
    model: &PyModel,
    py: Python<'_>,
    n: usize,
    len: usize,
    step: impl Fn(&Model, &mut Data, usize) -> orbhls_core::Result<()> + Send + Sync,
    result: impl Fn(&Data, &mut Vec<f64>) + Send + Sync,
) -> PyResult<Vec<f64>> {
    let mut out = Vec::new();
    n.checked_mul(len)
        .and_then(|total| out.try_reserve_exact(total).ok())
        .ok_or_else(|| {
            PyMemoryError::new_err(format!(
                "cannot allocate the results of {n} states ({len} numbers each)"
            ))
        })?;
    model
        .with_data(py, |m, data| {
            for k in 0..n {
                step(m, data, k).map_err(|e| (k, e))?;
                result(data, &mut out);
            }
            Ok(())
        })
        .map_err(state_err)?;
    Ok(out)
}

/// `Model.rnea_batch`: inverse dynamics at every state, shape `(N, nv)`.
pub(crate) fn rnea<'py>(
    model: &PyModel,
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    a: &Bound<'py, PyAny>,
    base_pose: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (nq, nv) = (model.model.nq(), model.model.nv());
    let q = rows_arg(q, "q", None, nq)?;
    let v = rows_arg(v, "v", Some(q.n), nv)?;
    let a = rows_arg(a, "a", Some(q.n), nv)?;
    let base = base_poses_arg(base_pose, "base_pose", q.n)?;
    let out = run_batch(
        model,
        py,
        q.n,
        nv,
        |m, data, k| alg::rnea(m, data, base.get(k), q.row(k), v.row(k), a.row(k)),
        |data, out| out.extend_from_slice(data.tau.as_slice()),
    )?;
    out2(py, q.n, nv, out)
}

/// `Model.aba_batch`: forward dynamics at every state, shape `(N, nv)`.
pub(crate) fn aba<'py>(
    model: &PyModel,
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    base_pose: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (nq, nv) = (model.model.nq(), model.model.nv());
    let q = rows_arg(q, "q", None, nq)?;
    let v = rows_arg(v, "v", Some(q.n), nv)?;
    let tau = rows_arg(tau, "tau", Some(q.n), nv)?;
    let base = base_poses_arg(base_pose, "base_pose", q.n)?;
    let out = run_batch(
        model,
        py,
        q.n,
        nv,
        |m, data, k| alg::aba(m, data, base.get(k), q.row(k), v.row(k), tau.row(k)),
        |data, out| out.extend_from_slice(data.ddq.as_slice()),
    )?;
    out2(py, q.n, nv, out)
}

/// `Model.crba_batch`: the joint-space inertia at every state, shape `(N, nv, nv)`.
pub(crate) fn crba<'py>(
    model: &PyModel,
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let (nq, nv) = (model.model.nq(), model.model.nv());
    let q = rows_arg(q, "q", None, nq)?;
    let out = run_batch(
        model,
        py,
        q.n,
        nv * nv,
        |m, data, k| alg::crba(m, data, q.row(k)),
        |data, out| push_symmetric(&data.m, out),
    )?;
    out3(py, q.n, nv, nv, out)
}

/// `Model.frame_jacobian_batch`: the body Jacobian of `frame` at every state, shape
/// `(N, 6, nv)`.
pub(crate) fn frame_jacobian<'py>(
    model: &PyModel,
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    frame: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let (nq, nv) = (model.model.nq(), model.model.nv());
    let q = rows_arg(q, "q", None, nq)?;
    let fid: FrameId = model.frame(frame)?;
    let out = run_batch(
        model,
        py,
        q.n,
        6 * nv,
        |m, data, k| alg::frame_jacobian(m, data, q.row(k), fid),
        |data, out| push_rows(&data.j, out),
    )?;
    out3(py, q.n, 6, nv, out)
}
