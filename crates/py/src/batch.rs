//! Batched calls of `orbhls.Model`: one algorithm over many states at once.
//!
//! Every argument is converted and checked while the GIL is held, as in the single-state
//! calls (shape, dtype, finite entries, rigid base poses), and copied into Rust buffers. The
//! loop over the states then runs with the GIL released on the model's one workspace,
//! appending each result to one output buffer allocated for the whole batch, which becomes the
//! returned array without a copy. Nothing in the loop allocates.
//!
//! The input buffers are kept by the calling thread for its next batch (up to [`KEEP_BYTES`]):
//! memory freshly obtained from the operating system costs a page fault on the first write of
//! every 4 KiB page, many times the cost of copying the page (about 2 µs a fault on a virtual
//! machine), which for a batch of fast calls (RNEA, about half a microsecond per state) added
//! up to a fifth to the call. With the inputs in reused memory the result is the only large
//! allocation of a call, which the allocator serves from the memory that earlier, freed
//! results returned. While a state is computed, the processor is asked to fetch the part of
//! the output that its result goes to ([`prefetch`]).
//!
//! Row `k` of every input is state `k`; an algorithm failing at state `k` (an inertia that is
//! not positive definite, say) raises `OrbhlsError` with the core's message prefixed by
//! `state k`.

use std::cell::Cell;
use std::mem::MaybeUninit;
use std::ops::Range;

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

/// The copied inputs of one batch: every batched argument's numbers one after the other in
/// `x`, the per-state base poses in `poses`.
#[derive(Default)]
struct Inputs {
    x: Vec<f64>,
    poses: Vec<Se3>,
}

/// The most memory (bytes) a thread keeps in its input buffers between two batches; larger
/// buffers are freed at the end of their call.
const KEEP_BYTES: usize = 16 << 20;

thread_local! {
    /// The input buffers of this thread's last batch, for its next one.
    static SPARE: Cell<Inputs> = const {
        Cell::new(Inputs {
            x: Vec::new(),
            poses: Vec::new(),
        })
    };
}

/// The input buffers of one call: this thread's spare ones (emptied) or new ones; handed back
/// as the spare ones when dropped, on every return path, if they are not too large.
struct Scratch(Inputs);

impl Scratch {
    fn take() -> Self {
        // `try_with` fails only while the thread is being torn down: then new buffers.
        let mut inputs = SPARE.try_with(Cell::take).unwrap_or_default();
        inputs.x.clear();
        inputs.poses.clear();
        Self(inputs)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let bytes =
            self.0.x.capacity() * size_of::<f64>() + self.0.poses.capacity() * size_of::<Se3>();
        if bytes <= KEEP_BYTES {
            let inputs = std::mem::take(&mut self.0);
            // Fails only during thread teardown, where the buffers are simply freed.
            let _ = SPARE.try_with(|spare| spare.set(inputs));
        }
    }
}

/// A batch of states: `n` rows of `cols` numbers, row-major, at `at` in [`Inputs::x`].
struct Rows {
    n: usize,
    cols: usize,
    at: usize,
}

impl Rows {
    /// The rows in `x` (the buffer they were copied into).
    fn of<'a>(&self, x: &'a [f64]) -> RowsRef<'a> {
        RowsRef {
            cols: self.cols,
            data: &x[self.at..self.at + self.n * self.cols],
        }
    }
}

/// The numbers of [`Rows`], borrowed from the input buffer.
#[derive(Clone, Copy)]
struct RowsRef<'a> {
    cols: usize,
    data: &'a [f64],
}

impl<'a> RowsRef<'a> {
    /// Row `k` (`k < n`).
    fn row(self, k: usize) -> &'a [f64] {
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

/// Whether every entry of `x` is finite: `v * 0` is zero for a finite `v` and NaN for an
/// infinite or NaN one, and a sum of zeros is zero. Eight independent sums, so that the test
/// is vectorized (a plain `position` looks at one number at a time, about five times slower).
fn all_finite(x: &[f64]) -> bool {
    let mut acc = [0.0f64; 8];
    let blocks = x.chunks_exact(8);
    let rest = blocks.remainder();
    for b in blocks {
        for (a, v) in acc.iter_mut().zip(b) {
            *a += v * 0.0;
        }
    }
    for (a, v) in acc.iter_mut().zip(rest) {
        *a += v * 0.0;
    }
    acc.iter().sum::<f64>() == 0.0
}

/// The first non-finite entry of `x`, reported with its multi-index in `shape`.
fn non_finite(name: &str, x: &[f64], shape: &[usize]) -> PyResult<()> {
    if all_finite(x) {
        return Ok(());
    }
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

/// Appends the elements of an array to `out` in row-major (logical) order, copied while the
/// GIL is held, and returns where they are; an array too large for memory (a broadcast view,
/// say) raises `MemoryError`.
fn append_elements(
    a: &Bound<'_, PyArrayDyn<f64>>,
    name: &str,
    out: &mut Vec<f64>,
) -> PyResult<Range<usize>> {
    let len = a.len();
    out.try_reserve(len).map_err(|_| {
        PyMemoryError::new_err(format!("{name}: cannot copy an array of {len} numbers"))
    })?;
    let start = out.len();
    let view = a
        .try_readonly()
        .map_err(|e| PyValueError::new_err(format!("{name}: {e}")))?;
    // `as_slice` gives the memory order, row-major only for a C-contiguous array.
    match view.as_slice() {
        Ok(x) if a.is_c_contiguous() => out.extend_from_slice(x),
        _ => out.extend(view.as_array().iter()),
    }
    Ok(start..out.len())
}

/// A 2-D argument of shape `(n, cols)`, copied out of Python into `x`; `n = None` takes the
/// number of rows from the argument itself (the first batched argument).
fn rows_arg(
    obj: &Bound<'_, PyAny>,
    name: &str,
    n: Option<usize>,
    cols: usize,
    x: &mut Vec<f64>,
) -> PyResult<Rows> {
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
    let at = x.len();
    let range = append_elements(&a, name, x)?;
    non_finite(name, &x[range], shape)?;
    Ok(Rows { n: rows, cols, at })
}

/// The base poses of a batch: one for every state, or one per state (in [`Inputs::poses`]).
enum BasePoses {
    /// The same pose for every state.
    One(Se3),
    /// Pose `k` for state `k`.
    PerState,
}

/// The base pose of every state, borrowed from [`BasePoses`] and the input buffer.
#[derive(Clone, Copy)]
enum BaseRef<'a> {
    One(&'a Se3),
    PerState(&'a [Se3]),
}

impl<'a> BaseRef<'a> {
    fn new(base: &'a BasePoses, poses: &'a [Se3]) -> Self {
        match base {
            BasePoses::One(g) => BaseRef::One(g),
            BasePoses::PerState => BaseRef::PerState(poses),
        }
    }

    /// The pose of state `k` (`k < n`).
    fn get(self, k: usize) -> &'a Se3 {
        match self {
            BaseRef::One(g) => g,
            BaseRef::PerState(g) => &g[k],
        }
    }
}

/// `base_pose`: `None` (identity), one 4x4 pose for the whole batch, or `(n, 4, 4)` poses
/// (appended to `inputs.poses`; their numbers pass through `inputs.x`, which is left as it
/// was).
fn base_poses_arg(
    obj: Option<&Bound<'_, PyAny>>,
    name: &str,
    n: usize,
    inputs: &mut Inputs,
) -> PyResult<BasePoses> {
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
    let x = &mut inputs.x;
    let at = x.len();
    let range = append_elements(&a, name, x)?;
    let m = &x[range];
    let result = non_finite(name, m, &shape).and_then(|()| {
        if shape.len() == 2 {
            return Ok(BasePoses::One(rigid_pose(m, name)?));
        }
        inputs
            .poses
            .try_reserve_exact(n)
            .map_err(|_| PyMemoryError::new_err(format!("{name}: cannot copy {n} poses")))?;
        for (k, g) in m.chunks_exact(16).enumerate() {
            inputs.poses.push(rigid_pose(g, &format!("{name}[{k}]"))?);
        }
        Ok(BasePoses::PerState)
    });
    x.truncate(at);
    result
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
    let a = m.as_slice(); // column-major: column c is a[c rows..(c + 1) rows]
    match m.nrows() {
        6 => push_six_rows(a, out),
        0 => {}
        rows => {
            for r in 0..rows {
                out.extend(a.chunks_exact(rows).map(|col| col[r]));
            }
        }
    }
}

/// [`push_rows`] of a matrix of six rows (a frame Jacobian), column-major in `a`: each column
/// is spread over the six rows of the output, which the compiler turns into two columns per
/// step of vector loads and stores (a row at a time gathers numbers six apart, one by one).
fn push_six_rows(a: &[f64], out: &mut Vec<f64>) {
    let cols = a.len() / 6;
    let at = out.len();
    // Zeros first (within the capacity reserved for the batch), then every one overwritten.
    out.resize(at + 6 * cols, 0.0);
    let (r0, rest) = out[at..].split_at_mut(cols);
    let (r1, rest) = rest.split_at_mut(cols);
    let (r2, rest) = rest.split_at_mut(cols);
    let (r3, rest) = rest.split_at_mut(cols);
    let (r4, r5) = rest.split_at_mut(cols);
    let rows = r0.iter_mut().zip(r1).zip(r2).zip(r3).zip(r4).zip(r5);
    for (col, (((((x0, x1), x2), x3), x4), x5)) in a.chunks_exact(6).zip(rows) {
        if let [c0, c1, c2, c3, c4, c5] = *col {
            (*x0, *x1, *x2, *x3, *x4, *x5) = (c0, c1, c2, c3, c4, c5);
        }
    }
}

/// Appends the symmetric joint-space inertia to `out`: its column-major storage is its
/// row-major one. (The core fills both triangles; the tests compare with `Model.crba`.)
fn push_symmetric(m: &DMatrix<f64>, out: &mut Vec<f64>) {
    out.extend_from_slice(m.as_slice());
}

/// Asks the processor to bring the memory of `slot` (the next state's part of the output, not
/// written yet) into the cache, so that it arrives while the state is computed. Without it the
/// result's stores wait for the memory afterwards: storing the 13 x 13 floating-base inertia
/// (1352 bytes a state) adds about 15 % to the CRBA, and the prefetch takes back about half.
#[inline]
fn prefetch(slot: &[MaybeUninit<f64>]) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        const LINE: usize = 64;
        let (start, bytes) = (slot.as_ptr().cast::<i8>(), size_of_val(slot));
        // One address in every cache line of the slot: every 64th byte, and the last one
        // (in a line of its own when the slot does not start on a line).
        let mut offset = 0;
        while offset < bytes {
            // SAFETY: `_mm_prefetch` needs SSE, which every x86_64 processor has (the target's
            // baseline). A prefetch is only a hint to the cache: it neither reads nor writes
            // memory as far as the program is concerned and cannot fault, whatever the
            // address; this one is in `slot` anyway (`offset < bytes`).
            unsafe { _mm_prefetch::<_MM_HINT_T0>(start.wrapping_add(offset)) };
            offset += LINE;
        }
        if let Some(last) = bytes.checked_sub(1) {
            // SAFETY: as above (`last < bytes`).
            unsafe { _mm_prefetch::<_MM_HINT_T0>(start.wrapping_add(last)) };
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = slot;
}

/// Runs `step` on every state with the GIL released, appending `result(data)` (`len` numbers)
/// to the output after each one (whose memory is prefetched before the state is computed).
/// The output is allocated once, for all `n` states, and never grows.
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
                prefetch(out.spare_capacity_mut().get(..len).unwrap_or_default());
                step(m, data, k).map_err(|e| (k, e))?;
                result(data, &mut out);
            }
            Ok(())
        })
        .map_err(state_err)?;
    Ok(out)
}

/// A dynamics algorithm of signature `(model, data, base, q, v, x)` writing `nv` numbers.
type Dynamics = fn(&Model, &mut Data, &Se3, &[f64], &[f64], &[f64]) -> orbhls_core::Result<()>;

/// `Model.rnea_batch` and `Model.aba_batch`: `algorithm` at every state from `q` (N, nq), `v`
/// and `x` (N, nv) (`x` named `x_name`: the acceleration or the force), and the base poses;
/// `result` picks its `nv` numbers out of the workspace. Shape `(N, nv)`.
#[allow(clippy::too_many_arguments)]
fn dynamics_batch<'py>(
    model: &PyModel,
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    (x, x_name): (&Bound<'py, PyAny>, &str),
    base_pose: Option<&Bound<'py, PyAny>>,
    algorithm: Dynamics,
    result: fn(&Data) -> &[f64],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (nq, nv) = (model.model.nq(), model.model.nv());
    let mut s = Scratch::take();
    let inputs = &mut s.0;
    let q = rows_arg(q, "q", None, nq, &mut inputs.x)?;
    let v = rows_arg(v, "v", Some(q.n), nv, &mut inputs.x)?;
    let x = rows_arg(x, x_name, Some(q.n), nv, &mut inputs.x)?;
    let base = base_poses_arg(base_pose, "base_pose", q.n, inputs)?;
    let n = q.n;
    let (buf, base) = (&inputs.x[..], BaseRef::new(&base, &inputs.poses));
    let (q, v, x) = (q.of(buf), v.of(buf), x.of(buf));
    let out = run_batch(
        model,
        py,
        n,
        nv,
        |m, data, k| algorithm(m, data, base.get(k), q.row(k), v.row(k), x.row(k)),
        |data, out| out.extend_from_slice(result(data)),
    )?;
    out2(py, n, nv, out)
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
    let tau: fn(&Data) -> &[f64] = |d| d.tau.as_slice();
    dynamics_batch(model, py, q, v, (a, "a"), base_pose, alg::rnea, tau)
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
    let ddq: fn(&Data) -> &[f64] = |d| d.ddq.as_slice();
    dynamics_batch(model, py, q, v, (tau, "tau"), base_pose, alg::aba, ddq)
}

/// `Model.crba_batch`: the joint-space inertia at every state, shape `(N, nv, nv)`.
pub(crate) fn crba<'py>(
    model: &PyModel,
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let (nq, nv) = (model.model.nq(), model.model.nv());
    let mut s = Scratch::take();
    let q = rows_arg(q, "q", None, nq, &mut s.0.x)?;
    let n = q.n;
    let q = q.of(&s.0.x);
    let out = run_batch(
        model,
        py,
        n,
        nv * nv,
        |m, data, k| alg::crba(m, data, q.row(k)),
        |data, out| push_symmetric(&data.m, out),
    )?;
    out3(py, n, nv, nv, out)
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
    let mut s = Scratch::take();
    let q = rows_arg(q, "q", None, nq, &mut s.0.x)?;
    let fid: FrameId = model.frame(frame)?;
    let n = q.n;
    let q = q.of(&s.0.x);
    let out = run_batch(
        model,
        py,
        n,
        6 * nv,
        |m, data, k| alg::frame_jacobian(m, data, q.row(k), fid),
        |data, out| push_rows(&data.j, out),
    )?;
    out3(py, n, 6, nv, out)
}
