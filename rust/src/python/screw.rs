//! Screw algebra (Sec. II): reciprocal products, spans, reciprocal systems, intersections and
//! unions of screw systems, their description and the mobility of a loop of limbs.

use super::args::{contiguous, rows_array};
use crate::screw::{Kind, Screw};
use numpy::{IntoPyArray, PyArray2, PyArrayMethods};
use pyo3::prelude::*;

/// An (N, 6) float64, C-contiguous array of screws [s; s₀] (N may be 0), read by the one
/// rows reader ([`rows_array`]) and copied into Rust; the core checks the values
/// (`crate::screw::check_screws`), a screw's coordinates having no bound in mm.
fn screw_rows(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<Screw>> {
    let ro = rows_array(name, obj, 6, true)?.readonly();
    let flat = ro.as_slice().map_err(|_| contiguous(name))?;
    let rows: Vec<Screw> = flat.chunks_exact(6).map(|c| c.try_into().expect("6 values a row")).collect();
    crate::screw::check_screws(name, &rows)?;
    Ok(rows)
}

/// A sequence of screw systems, each as [`screw_rows`], named `name[i]`.
fn screw_systems(name: &str, objs: &Bound<'_, PyAny>) -> PyResult<Vec<Vec<Screw>>> {
    objs.try_iter()?.enumerate().map(|(i, o)| screw_rows(&format!("{name}[{i}]"), &o?)).collect()
}

/// Screws as an (N, 6) array.
fn screw_array<'py>(py: Python<'py>, rows: &[Screw]) -> Bound<'py, PyArray2<f64>> {
    rows.concat().into_pyarray(py).reshape([rows.len(), 6]).expect("rows x 6")
}

/// The matrix of reciprocal products a_i ∘ b_j = s_a · s0_b + s_b · s0_a, shape (N, M).
#[pyfunction]
pub(crate) fn screw_reciprocal_products<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (a, b) = (screw_rows("a", a)?, screw_rows("b", b)?);
    let v: Vec<f64> = a.iter().flat_map(|x| b.iter().map(move |y| crate::screw::reciprocal_product(x, y))).collect();
    v.into_pyarray(py).reshape([a.len(), b.len()])
}

/// An orthonormal basis (r, 6) of the span of the screws.
#[pyfunction]
#[pyo3(signature = (screws, tol=crate::screw::DEFAULT_TOL))]
pub(crate) fn screw_span<'py>(
    py: Python<'py>,
    screws: &Bound<'py, PyAny>,
    tol: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let tol = crate::screw::check_tol(tol)?;
    Ok(screw_array(py, &crate::screw::span(&screw_rows("screws", screws)?, tol)))
}

/// The dimension of the span of the screws.
#[pyfunction]
#[pyo3(signature = (screws, tol=crate::screw::DEFAULT_TOL))]
pub(crate) fn screw_rank(screws: &Bound<'_, PyAny>, tol: f64) -> PyResult<usize> {
    let tol = crate::screw::check_tol(tol)?;
    Ok(crate::screw::rank(&screw_rows("screws", screws)?, tol))
}

/// An orthonormal basis (6 − r, 6) of the reciprocal system of the screws.
#[pyfunction]
#[pyo3(signature = (screws, tol=crate::screw::DEFAULT_TOL))]
pub(crate) fn screw_reciprocal<'py>(
    py: Python<'py>,
    screws: &Bound<'py, PyAny>,
    tol: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let tol = crate::screw::check_tol(tol)?;
    Ok(screw_array(py, &crate::screw::reciprocal(&screw_rows("screws", screws)?, tol)))
}

/// An orthonormal basis of the intersection of screw systems (a sequence of (N_i, 6) arrays).
#[pyfunction]
#[pyo3(signature = (systems, tol=crate::screw::DEFAULT_TOL))]
pub(crate) fn screw_intersection<'py>(
    py: Python<'py>,
    systems: &Bound<'py, PyAny>,
    tol: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let tol = crate::screw::check_tol(tol)?;
    Ok(screw_array(py, &crate::screw::intersection(&screw_systems("systems", systems)?, tol)?))
}

/// An orthonormal basis of the union (sum) of screw systems.
#[pyfunction]
#[pyo3(signature = (systems, tol=crate::screw::DEFAULT_TOL))]
pub(crate) fn screw_union<'py>(
    py: Python<'py>,
    systems: &Bound<'py, PyAny>,
    tol: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let tol = crate::screw::check_tol(tol)?;
    Ok(screw_array(py, &crate::screw::union(&screw_systems("systems", systems)?, tol)))
}

/// "3 couples + 1 force along Z" (kind "wrench") or "2 translations along X, Y" (kind "twist").
#[pyfunction]
#[pyo3(signature = (screws, kind, tol=crate::screw::DEFAULT_TOL))]
pub(crate) fn screw_describe(screws: &Bound<'_, PyAny>, kind: &str, tol: f64) -> PyResult<String> {
    let (tol, kind) = (crate::screw::check_tol(tol)?, kind.parse::<Kind>()?);
    Ok(crate::screw::describe(&screw_rows("screws", screws)?, kind, tol))
}

/// The motion type of a twist system: ["Tx", "Ty", "Rz"].
#[pyfunction]
#[pyo3(signature = (twists, tol=crate::screw::DEFAULT_TOL))]
pub(crate) fn screw_motion_labels(twists: &Bound<'_, PyAny>, tol: f64) -> PyResult<Vec<String>> {
    let tol = crate::screw::check_tol(tol)?;
    Ok(crate::screw::motion_labels(&screw_rows("twists", twists)?, tol))
}

/// The dimension of the joint-rate null space of the loop closure of limbs (one (g_i, 6) array
/// of joint twists per limb) between one base and one platform.
#[pyfunction]
#[pyo3(signature = (limbs, tol=crate::screw::DEFAULT_TOL))]
pub(crate) fn screw_loop_mobility(limbs: &Bound<'_, PyAny>, tol: f64) -> PyResult<usize> {
    let tol = crate::screw::check_tol(tol)?;
    Ok(crate::screw::loop_mobility(&screw_systems("limbs", limbs)?, tol))
}
