//! Conversions between Python objects and the core's slices, poses, twists and wrenches.
//!
//! Inputs are any array-like that NumPy converts to `float64`: lists, tuples, integer or
//! `float32` arrays. A wrong shape, a non-real dtype or a NaN/infinite entry is reported as a
//! `ValueError` or `TypeError` that names the argument and the expected shape. Nothing here
//! panics on user input.

use std::path::PathBuf;

use nalgebra::{DMatrix, Matrix4};
use numpy::ndarray::Array2;
use numpy::{
    PyArray1, PyArray2, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyUntypedArray,
    PyUntypedArrayMethods,
};
use orbhls_core::spatial::{Force, Mat3, Mat6, Motion, Se3, Vec3};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyString, PyTuple};

use crate::OrbhlsError;

/// Converts a core error (of a step or of a model) into `OrbhlsError` carrying its text.
pub(crate) fn core_err(e: impl Into<orbhls_core::Error>) -> PyErr {
    OrbhlsError::new_err(e.into().to_string())
}

/// Formats a shape the way NumPy prints it: `()`, `(6,)`, `(4, 4)`.
pub(crate) fn shape_str(shape: &[usize]) -> String {
    match shape {
        [] => "()".to_string(),
        [n] => format!("({n},)"),
        _ => {
            let parts: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
            format!("({})", parts.join(", "))
        }
    }
}

fn shape_error(name: &str, expected: &[usize], got: &[usize]) -> PyErr {
    PyValueError::new_err(format!(
        "{name}: expected shape {}, got {}",
        shape_str(expected),
        shape_str(got)
    ))
}

/// A non-finite number as Python prints it.
pub(crate) fn py_float(x: f64) -> String {
    if x.is_nan() {
        "nan".to_string()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.to_string()
    } else {
        x.to_string()
    }
}

fn non_finite_1d(name: &str, x: &[f64]) -> PyResult<()> {
    match x.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(PyValueError::new_err(format!(
            "{name}: non-finite value {} at index {i}",
            py_float(x[i])
        ))),
    }
}

/// Re-raises a conversion failure with the argument's name and the expected shape, keeping
/// the exception class when it is a `ValueError` or `TypeError`.
fn conversion_error(py: Python<'_>, name: &str, expected: &str, err: PyErr) -> PyErr {
    let msg = format!(
        "{name}: expected an array of real numbers (float64) of shape {expected}: {}",
        err.value(py)
    );
    if err.is_instance_of::<PyValueError>(py) {
        PyValueError::new_err(msg)
    } else {
        PyTypeError::new_err(msg)
    }
}

/// Any array-like as a `float64` NumPy array (a view of the input when it already is one);
/// `expected` is the shape the caller wants, as the error messages print it.
pub(crate) fn as_f64_array<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
    expected: &str,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        return Ok(a.clone());
    }
    let py = obj.py();
    let np = py.import("numpy")?;
    let asarray = np.getattr("asarray")?;
    let untyped = match obj.cast::<PyUntypedArray>() {
        Ok(a) => a.clone(),
        Err(_) => asarray
            .call1((obj,))
            .map_err(|e| conversion_error(py, name, expected, e))?
            .cast_into::<PyUntypedArray>()
            .map_err(|e| conversion_error(py, name, expected, e.into()))?,
    };
    let dtype = untyped.dtype();
    // bool, signed and unsigned integers, floats, and object arrays (of numbers) convert;
    // complex, strings, dates and records do not.
    if !matches!(dtype.kind(), b'b' | b'i' | b'u' | b'f' | b'O') {
        return Err(PyTypeError::new_err(format!(
            "{name}: expected an array of real numbers (float64) of shape {expected}, got dtype {}",
            dtype.str()?
        )));
    }
    asarray
        .call1((untyped, np.getattr("float64")?))
        .map_err(|e| conversion_error(py, name, expected, e))?
        .cast_into::<PyArrayDyn<f64>>()
        .map_err(|e| conversion_error(py, name, expected, e.into()))
}

/// The Python type name of `obj`, for error messages.
fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".to_string())
}

/// A string argument.
pub(crate) fn str_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<String> {
    match obj.cast::<PyString>() {
        Ok(s) => Ok(s.to_str()?.to_owned()),
        Err(_) => Err(PyTypeError::new_err(format!(
            "{name}: expected a str, got {}",
            type_name(obj)
        ))),
    }
}

/// A boolean argument (`bool` or `numpy.bool_`).
pub(crate) fn bool_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<bool> {
    obj.extract::<bool>().map_err(|_| {
        PyTypeError::new_err(format!("{name}: expected a bool, got {}", type_name(obj)))
    })
}

/// A real scalar argument (any object with `__float__`).
pub(crate) fn f64_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<f64> {
    obj.extract::<f64>().map_err(|_| {
        PyTypeError::new_err(format!(
            "{name}: expected a real number, got {}",
            type_name(obj)
        ))
    })
}

/// A file-system path argument (`str` or `os.PathLike`).
pub(crate) fn path_arg(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<PathBuf> {
    obj.extract::<PathBuf>().map_err(|_| {
        PyTypeError::new_err(format!(
            "{name}: expected a str or os.PathLike, got {}",
            type_name(obj)
        ))
    })
}

/// The elements of an array in row-major (logical) order, copied while the GIL is held:
/// C-contiguous arrays in one copy, others (strided, Fortran-ordered) element by element.
fn copy_out(a: &Bound<'_, PyArrayDyn<f64>>) -> Vec<f64> {
    if a.is_c_contiguous() {
        if let Ok(v) = a.to_vec() {
            return v;
        }
    }
    a.to_owned_array().iter().copied().collect()
}

/// A vector argument of length `n`, copied out of Python.
pub(crate) fn vector(obj: &Bound<'_, PyAny>, name: &str, n: usize) -> PyResult<Vec<f64>> {
    if obj.is_none() {
        return Err(PyTypeError::new_err(format!(
            "{name}: expected an array of shape ({n},), got None"
        )));
    }
    // Plain lists and tuples of numbers: no NumPy round trip.
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        if let Ok(v) = obj.extract::<Vec<f64>>() {
            if v.len() != n {
                return Err(shape_error(name, &[n], &[v.len()]));
            }
            non_finite_1d(name, &v)?;
            return Ok(v);
        }
    }
    let a = as_f64_array(obj, name, &shape_str(&[n]))?;
    if a.shape() != [n] {
        return Err(shape_error(name, &[n], a.shape()));
    }
    let v = copy_out(&a);
    non_finite_1d(name, &v)?;
    Ok(v)
}

/// An optional vector: `None` gives zeros.
pub(crate) fn vector_or_zeros(
    obj: Option<&Bound<'_, PyAny>>,
    name: &str,
    n: usize,
) -> PyResult<Vec<f64>> {
    match obj {
        Some(o) if !o.is_none() => vector(o, name, n),
        _ => Ok(vec![0.0; n]),
    }
}

/// An `r x c` matrix argument, row-major.
pub(crate) fn matrix(obj: &Bound<'_, PyAny>, name: &str, r: usize, c: usize) -> PyResult<Vec<f64>> {
    if obj.is_none() {
        return Err(PyTypeError::new_err(format!(
            "{name}: expected an array of shape ({r}, {c}), got None"
        )));
    }
    let a = as_f64_array(obj, name, &shape_str(&[r, c]))?;
    if a.shape() != [r, c] {
        return Err(shape_error(name, &[r, c], a.shape()));
    }
    let v = copy_out(&a);
    if let Some(k) = v.iter().position(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{name}: non-finite value {} at index ({}, {})",
            py_float(v[k]),
            k / c,
            k % c
        )));
    }
    Ok(v)
}

/// A 6-vector as a twist `[v; ω]` (linear first); `None` gives zero.
pub(crate) fn motion_arg(obj: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<Motion> {
    Ok(Motion::from_slice(&vector_or_zeros(obj, name, 6)?))
}

/// A 6-vector as a wrench `[f; n]` (force first); `None` gives zero.
pub(crate) fn force_arg(obj: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<Force> {
    Ok(Force::from_slice(&vector_or_zeros(obj, name, 6)?))
}

/// Tolerance on `RᵀR = I`, `det R = 1` and the last row `[0, 0, 0, 1]` of a pose.
const POSE_TOL: f64 = 1e-6;

/// A 4x4 homogeneous transform, checked to be a rigid motion.
pub(crate) fn pose(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Se3> {
    rigid_pose(&matrix(obj, name, 4, 4)?, name)
}

/// A 4x4 homogeneous transform given as 16 finite numbers, row-major, checked to be a rigid
/// motion.
pub(crate) fn rigid_pose(m: &[f64], name: &str) -> PyResult<Se3> {
    if m.len() != 16 {
        return Err(shape_error(name, &[4, 4], &[m.len()]));
    }
    let rot = Mat3::from_fn(|i, j| m[4 * i + j]);
    let trans = Vec3::new(m[3], m[7], m[11]);
    let last_row_ok = (m[12].abs() + m[13].abs() + m[14].abs() + (m[15] - 1.0).abs()) <= POSE_TOL;
    let orth = (rot.transpose() * rot - Mat3::identity()).amax();
    let det = rot.determinant();
    if !last_row_ok || orth > POSE_TOL || (det - 1.0).abs() > POSE_TOL {
        return Err(PyValueError::new_err(format!(
            "{name}: expected a 4x4 homogeneous transform [[R, p], [0, 0, 0, 1]] with R a \
             rotation (|RᵀR − I| = {orth:.1e}, det R = {det}, last row [{}, {}, {}, {}])",
            m[12], m[13], m[14], m[15]
        )));
    }
    Ok(Se3::new(rot, trans))
}

/// An optional pose: `None` gives the identity.
pub(crate) fn pose_or_identity(obj: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<Se3> {
    match obj {
        Some(o) if !o.is_none() => pose(o, name),
        _ => Ok(Se3::identity()),
    }
}

/// A slice as a 1-D array.
pub(crate) fn vec_out<'py>(py: Python<'py>, x: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, x)
}

/// A matrix given element-wise as a 2-D array (row-major).
fn mat_out_fn<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    f: impl Fn(usize, usize) -> f64,
) -> Bound<'py, PyArray2<f64>> {
    PyArray2::from_owned_array(py, Array2::from_shape_fn((rows, cols), |(i, j)| f(i, j)))
}

/// A nalgebra matrix as a 2-D array.
pub(crate) fn dmat_out<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    mat_out_fn(py, m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// A 6x6 matrix as a 2-D array.
pub(crate) fn mat6_out<'py>(py: Python<'py>, m: &Mat6) -> Bound<'py, PyArray2<f64>> {
    mat_out_fn(py, 6, 6, |i, j| m[(i, j)])
}

/// A pose as a 4x4 homogeneous matrix.
pub(crate) fn pose_out<'py>(py: Python<'py>, g: &Se3) -> Bound<'py, PyArray2<f64>> {
    let h: Matrix4<f64> = g.to_homogeneous();
    mat_out_fn(py, 4, 4, |i, j| h[(i, j)])
}

/// A twist as a 6-vector, linear first.
pub(crate) fn motion_out<'py>(py: Python<'py>, m: &Motion) -> Bound<'py, PyArray1<f64>> {
    vec_out(py, m.to_vec6().as_slice())
}

/// A wrench as a 6-vector, force first.
pub(crate) fn force_out<'py>(py: Python<'py>, f: &Force) -> Bound<'py, PyArray1<f64>> {
    vec_out(py, f.to_vec6().as_slice())
}
