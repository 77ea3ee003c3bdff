//! numpy arrays in from Python, checked (their dtype, length and finiteness, with errors
//! that name the argument), and matrices out without a copy.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// `values` as `n` finite numbers: a Python number (every instance) or a 1-D float32 or
/// float64 array of length `n`. `what` names the argument in errors.
pub fn finite_values(what: &str, values: &Bound<'_, PyAny>, n: usize) -> PyResult<Vec<f64>> {
    let v: Vec<f64> = if let Ok(x) = values.extract::<f64>() {
        vec![x; n]
    } else if let Ok(a) = values.extract::<PyReadonlyArray1<'_, f64>>() {
        a.as_array().to_vec()
    } else if let Ok(a) = values.extract::<PyReadonlyArray1<'_, f32>>() {
        a.as_array().iter().map(|&x| x as f64).collect()
    } else {
        return Err(PyTypeError::new_err(format!(
            "{what}: values must be a number or a 1-D float32/float64 array, not {}",
            values.get_type().name()?
        )));
    };
    if v.len() != n {
        return Err(PyValueError::new_err(format!("{what}: {} values for {n} instances", v.len())));
    }
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(format!("{what}: value {} of instance {i} is not finite", v[i])));
    }
    Ok(v)
}

/// `a` as `n` integers: a 1-D integer array (any width) of length `n`.
pub fn integers(what: &str, a: &Bound<'_, PyAny>, n: usize) -> PyResult<Vec<i64>> {
    let v: Vec<i64> = if let Ok(x) = a.extract::<PyReadonlyArray1<'_, i64>>() {
        x.as_array().to_vec()
    } else if let Ok(x) = a.extract::<PyReadonlyArray1<'_, i32>>() {
        x.as_array().iter().map(|&v| v as i64).collect()
    } else if let Ok(x) = a.extract::<PyReadonlyArray1<'_, u32>>() {
        x.as_array().iter().map(|&v| v as i64).collect()
    } else if let Ok(x) = a.extract::<PyReadonlyArray1<'_, u8>>() {
        x.as_array().iter().map(|&v| v as i64).collect()
    } else if let Ok(x) = a.extract::<PyReadonlyArray1<'_, i8>>() {
        x.as_array().iter().map(|&v| v as i64).collect()
    } else if let Ok(x) = a.extract::<PyReadonlyArray1<'_, i16>>() {
        x.as_array().iter().map(|&v| v as i64).collect()
    } else if let Ok(x) = a.extract::<PyReadonlyArray1<'_, u64>>() {
        x.as_array().iter().map(|&v| v.min(i64::MAX as u64) as i64).collect()
    } else {
        return Err(PyTypeError::new_err(format!("{what}: expected a 1-D integer array, not {}", describe(a)?)));
    };
    if v.len() != n {
        return Err(PyValueError::new_err(format!("{what}: {} values for {n} environments", v.len())));
    }
    Ok(v)
}

/// `a` as `n` rows of `cols` finite float32 numbers: an `(n, cols)` float32 or float64
/// array.
pub fn finite_rows(what: &str, a: &Bound<'_, PyAny>, n: usize, cols: usize) -> PyResult<Vec<f32>> {
    let (shape, v): (Vec<usize>, Vec<f32>) = if let Ok(x) = a.extract::<PyReadonlyArray2<'_, f32>>() {
        (x.as_array().shape().to_vec(), x.as_array().iter().copied().collect())
    } else if let Ok(x) = a.extract::<PyReadonlyArray2<'_, f64>>() {
        (x.as_array().shape().to_vec(), x.as_array().iter().map(|&v| v as f32).collect())
    } else {
        return Err(PyTypeError::new_err(format!(
            "{what}: expected a 2-D float32/float64 array of shape ({n}, {cols}), not {}",
            describe(a)?
        )));
    };
    if shape != [n, cols] {
        return Err(PyValueError::new_err(format!("{what}: shape {shape:?}, expected ({n}, {cols})")));
    }
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(format!("{what}: value {} at row {}, column {} is not finite", v[i], i / cols, i % cols)));
    }
    Ok(v)
}

/// A value's type, and a numpy array's dtype and dimensions, for an error.
fn describe(a: &Bound<'_, PyAny>) -> PyResult<String> {
    let ty = a.get_type().name()?.to_string();
    match (a.getattr("dtype"), a.getattr("ndim")) {
        (Ok(d), Ok(nd)) => Ok(format!("a {}-D {} array", nd, d.str()?)),
        _ => Ok(ty),
    }
}

/// `flat` (row-major, `rows` × `cols`) as a `(rows, cols)` numpy array that owns the vector
/// (moved, not copied).
pub fn matrix<'py, T: numpy::Element>(py: Python<'py>, flat: Vec<T>, rows: usize, cols: usize) -> PyResult<Bound<'py, PyArray2<T>>> {
    PyArray1::from_vec(py, flat).reshape([rows, cols])
}
