//! numpy in, numpy out: checked reads of 1-D arrays into fixed-size vectors (shape and
//! finiteness, the error naming the argument), and nalgebra matrices out as C-ordered arrays.

use nalgebra::{SMatrix, SVector};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// `obj` as an N-vector: a float64 array of shape (N,) is read in place; anything else numpy
/// can make one of (a list, an int array) is converted first. Exactly N entries, every one
/// finite.
pub fn vector<const N: usize>(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<SVector<f64, N>> {
    let out = match obj.extract::<PyReadonlyArray1<'_, f64>>() {
        Ok(a) => any_vector::<N>(name, &a)?,
        Err(_) => {
            let np = obj.py().import("numpy")?;
            let kwargs = pyo3::types::PyDict::new(obj.py());
            kwargs.set_item("dtype", "float64")?;
            let converted = np
                .call_method("asarray", (obj,), Some(&kwargs))
                .map_err(|e| {
                    PyValueError::new_err(format!("{name}: not an array of numbers ({e})"))
                })?;
            let a = converted
                .extract::<PyReadonlyArray1<'_, f64>>()
                .map_err(|_| {
                    let shape: Vec<usize> = converted
                        .getattr("shape")
                        .and_then(|s| s.extract())
                        .unwrap_or_default();
                    PyValueError::new_err(format!("{name}: expected shape ({N},), got {shape:?}"))
                })?;
            any_vector::<N>(name, &a)?
        }
    };
    if let Some((i, x)) = out.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{name}[{i}] = {x} is not finite"
        )));
    }
    Ok(out)
}

/// `a` as an N-vector: exactly shape (N,), entries as they are (NaN included).
pub fn any_vector<const N: usize>(
    name: &str,
    a: &PyReadonlyArray1<'_, f64>,
) -> PyResult<SVector<f64, N>> {
    if a.shape() != [N] {
        return Err(PyValueError::new_err(format!(
            "{name}: expected shape ({N},), got {:?}",
            a.shape()
        )));
    }
    let mut out = SVector::<f64, N>::zeros();
    // Contiguous arrays are read in place; a strided view is read element by element.
    match a.as_slice() {
        Ok(s) => out.copy_from_slice(s),
        Err(_) => {
            let view = a.as_array();
            for (o, x) in out.iter_mut().zip(view.iter()) {
                *o = *x;
            }
        }
    }
    Ok(out)
}

/// A vector as a new 1-D array.
pub fn array1<'py, const N: usize>(
    py: Python<'py>,
    v: &SVector<f64, N>,
) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

/// A matrix as a new 2-D array of shape (R, C), row-major (nalgebra stores columns).
pub fn array2<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    m: &SMatrix<f64, R, C>,
) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((R, C), |(r, c)| m[(r, c)]).into_pyarray(py)
}

/// The transpose of a matrix as a new array of shape (C, R): a 3 x 4 matrix of foot columns
/// becomes 4 rows of x, y, z, one per leg (LF, RF, LH, RH).
pub fn array2_t<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    m: &SMatrix<f64, R, C>,
) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((C, R), |(r, c)| m[(c, r)]).into_pyarray(py)
}
