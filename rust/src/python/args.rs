//! Argument conversion shared by the area files: the number and plane-index extractors, the
//! point check, the one reader of (N, K) float64 array rows, fresh NumPy outputs, and the
//! errors of an unreachable pose.

use crate::design::Design;
use crate::error::{coordinate, coordinate_rows, num, Error};
use crate::kinematics::{local, Configuration};
use crate::reason::Reason;
use numpy::{PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyMemoryError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// A real-number argument: a float or an int, never a bool (`Design(L1=True)` is a slip, not
/// 1 mm).
#[derive(Clone, Copy)]
pub(crate) struct Real(pub(crate) f64);

impl<'py> FromPyObject<'_, 'py> for Real {
    type Error = PyErr;

    fn extract(obj: pyo3::Borrowed<'_, 'py, PyAny>) -> PyResult<Self> {
        if obj.is_instance_of::<pyo3::types::PyBool>() {
            let shown = obj.repr()?;
            return Err(Error::WrongType(format!("expected a number (mm or rad), got the bool {shown}")).into());
        }
        Ok(Real(obj.extract::<f64>()?))
    }
}

/// A limb's plane index: an int (not a bool) that fits in 32 bits.
#[derive(Clone, Copy)]
pub(crate) struct Plane(pub(crate) i32);

impl<'py> FromPyObject<'_, 'py> for Plane {
    type Error = PyErr;

    fn extract(obj: pyo3::Borrowed<'_, 'py, PyAny>) -> PyResult<Self> {
        let shown = obj.repr()?;
        if obj.is_instance_of::<pyo3::types::PyBool>() || !obj.is_instance_of::<pyo3::types::PyInt>() {
            return Err(Error::WrongType(format!("limb_planes: expected ints, got {shown}")).into());
        }
        let bad =
            || Error::BadArgument(format!("limb_planes: {shown} is not a plane index (an int in [-2**31, 2**31))"));
        Ok(obj.extract::<i64>().ok().and_then(|v| i32::try_from(v).ok()).map(Plane).ok_or_else(bad)?)
    }
}

/// A platform point (mm), refused unless both coordinates are finite and within ±1e12 mm.
pub(crate) fn point(x: f64, y: f64) -> PyResult<(f64, f64)> {
    Ok((coordinate("x_P", x)?, coordinate("y_P", y)?))
}

/// The pose as a message names it: `(x_P, y_P) = (x, y)`.
pub(crate) fn pose(x: f64, y: f64) -> String {
    format!("(x_P, y_P) = ({}, {})", num(x), num(y))
}

/// The error of a pose the mechanism cannot take.
pub(crate) fn unreachable(what: String, reason: Reason) -> PyErr {
    Error::Unreachable { what, reason, detail: String::new() }.into()
}

/// The configuration at (0, y_P) for what does not depend on x_P ([`local`]), the point checked
/// first; an unreachable height raises, naming the point as given.
pub(crate) fn local_configuration(d: &Design, x_P: f64, y_P: f64) -> PyResult<Configuration> {
    let (x, y) = point(x_P, y_P)?;
    local(d, y).map_err(|r| unreachable(pose(x, y), r))
}

/// `obj` as a float64, C-contiguous 2-D array of `k` columns, without a copy: the checks of
/// every (N, K) array argument (K = 2 for points and joints, 6 for screws, 7 for perturbations).
/// N = 0 is refused unless `empty_ok`. The values are not read here: see [`rows`].
pub(crate) fn rows_array<'py>(
    name: &str,
    obj: &Bound<'py, PyAny>,
    k: usize,
    empty_ok: bool,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let arr = obj.cast::<PyArray2<f64>>().map_err(|_| {
        let what = match obj.getattr("dtype").and_then(|d| d.str().map(|s| s.to_string())) {
            Ok(dt) => format!(
                "an array of dtype {dt} and {} dimension(s)",
                obj.getattr("ndim").map(|n| n.to_string()).unwrap_or_default()
            ),
            Err(_) => format!("a {}", obj.get_type().name().map(|n| n.to_string()).unwrap_or_default()),
        };
        Error::WrongType(format!("{name} must be a float64 ndarray of shape (N, {k}), got {what}"))
    })?;
    let shape = arr.shape();
    if shape[1] != k {
        return Err(Error::BadArgument(format!("{name} must have shape (N, {k}), got {shape:?}")).into());
    }
    if shape[0] == 0 && !empty_ok {
        let one = if k == 2 { "point" } else { "row" };
        return Err(Error::BadArgument(format!("{name} is empty: shape {shape:?}; give at least one {one}")).into());
    }
    // as_slice accepts Fortran order too; the rows need C order.
    if !arr.is_c_contiguous() {
        return Err(contiguous(name).into());
    }
    Ok(arr.clone())
}

/// The error of an array argument that is not C-contiguous.
pub(crate) fn contiguous(name: &str) -> Error {
    Error::WrongType(format!("{name} must be C-contiguous"))
}

/// The values of a [`rows_array`] (N ≥ 1), copied row-major into Rust (a copy, so that they
/// cannot change while the GIL is released: rust-numpy issue 497) and refused unless every one
/// is finite and within ±1e12 mm (`crate::error::coordinate_rows`), as the batch fillers refuse
/// them.
pub(crate) fn rows_flat(name: &str, obj: &Bound<'_, PyAny>, k: usize) -> PyResult<Vec<f64>> {
    let ro = rows_array(name, obj, k, false)?.readonly();
    let flat = ro.as_slice().map_err(|_| contiguous(name))?;
    coordinate_rows(name, flat, k)?;
    Ok(flat.to_vec())
}

/// [`rows_flat`] as fixed-size rows: the one reader of (N, K) float64 arrays of points,
/// joints and perturbations.
pub(crate) fn rows<const K: usize>(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<[f64; K]>> {
    let flat = rows_flat(name, obj, K)?;
    Ok(flat.chunks_exact(K).map(|c| c.try_into().expect("K values a row")).collect())
}

/// A fresh, uninitialised NumPy array (`numpy.empty`) of `shape`, allocated through NumPy's
/// Python API so that a refused allocation is a `MemoryError` naming `what` and `bytes` (the
/// constructors of rust-numpy panic on one). NumPy backs large arrays with huge pages.
pub(crate) fn empty<'py, T: numpy::Element>(
    py: Python<'py>,
    shape: &[usize],
    what: String,
    bytes: u64,
) -> PyResult<Bound<'py, numpy::PyArrayDyn<T>>> {
    let np = py.import("numpy")?;
    let shape = PyTuple::new(py, shape)?;
    match np.getattr("empty")?.call1((shape, T::get_dtype(py))) {
        Ok(a) => Ok(a.cast_into::<numpy::PyArrayDyn<T>>()?),
        Err(e) if e.is_instance_of::<PyMemoryError>(py) => Err(Error::OutOfMemory { what, bytes }.into()),
        Err(e) => Err(e),
    }
}
