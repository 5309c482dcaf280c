//! The indices of Sec. IV-C and IV-D at a pose (LCI, the error Jacobian, LECI/LEC/LEP/LER) and
//! the general error model of eqs. 28–34 for any mechanism's matrices.

use super::args::{local_configuration, pose};
use super::design::PyDesign;
use crate::error::Error;
use crate::indices::{condition_index, error_jacobian, lci, lec, lep, ErrorIndices, ErrorModel, Norm};
use nalgebra::DMatrix;
use numpy::{IntoPyArray, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// LCI = ‖J‖_F ‖J⁻¹‖_F (eq. 23) at a point.
#[pyfunction]
pub(crate) fn local_condition_index(design: &PyDesign, x_P: f64, y_P: f64) -> PyResult<f64> {
    let d = &design.inner;
    let v = lci(d, &local_configuration(d, x_P, y_P)?);
    if !v.is_finite() {
        return Err(Error::Singular { what: pose(x_P, y_P), why: "singular: LCI is infinite".into() }.into());
    }
    Ok(v)
}

/// Eq. 24: LCI from y_P, L2, L4 alone (the closed form, an oracle).
#[pyfunction]
pub(crate) fn lci_closed_form(L2: f64, L4: f64, y_P: f64) -> PyResult<f64> {
    Ok(crate::indices::lci_closed_form(L2, L4, y_P)?)
}

/// The error Jacobian J_E of eq. 38 (2×7) at a point.
#[pyfunction]
pub(crate) fn error_jacobian_at<'py>(
    py: Python<'py>,
    design: &PyDesign,
    x_P: f64,
    y_P: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let d = &design.inner;
    let m = error_jacobian(d, &local_configuration(d, x_P, y_P)?);
    if m.iter().flatten().any(|v| !v.is_finite()) {
        let why = "a type-II singularity: J_XE is singular".into();
        return Err(Error::Singular { what: pose(x_P, y_P), why }.into());
    }
    Ok(m.concat().into_pyarray(py).reshape([2, 7]).expect("14 = 2 x 7"))
}

/// (LECI, LEC, LEP, LER) with the per-DOF pairs as [Tx, Ty] (LER: [Tx/Ty, Ty/Tx]).
type LocalErrorIndices = (f64, [f64; 2], [f64; 2], [f64; 2]);

/// LECI, LEC, LEP, LER of the 2-PPa at a point (eqs. 31–34).
#[pyfunction]
#[pyo3(signature = (design, x_P, y_P, norm="spectral"))]
pub(crate) fn error_indices_at(design: &PyDesign, x_P: f64, y_P: f64, norm: &str) -> PyResult<LocalErrorIndices> {
    let d = &design.inner;
    let e = ErrorIndices::at(d, &local_configuration(d, x_P, y_P)?, norm.parse::<Norm>()?);
    if !e.leci.is_finite() {
        return Err(Error::Singular { what: pose(x_P, y_P), why: "singular: LECI is infinite".into() }.into());
    }
    Ok((e.leci, e.lec, e.lep, e.ler))
}

/// A non-empty 2-D float64 array of any shape and memory order, copied into a matrix: the
/// operand of the general error model, not rows of points (see `args::rows`).
fn matrix(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<DMatrix<f64>> {
    let arr =
        obj.cast::<PyArray2<f64>>().map_err(|_| Error::WrongType(format!("{name} must be a 2-D float64 ndarray")))?;
    let ro = arr.readonly();
    let a = ro.as_array();
    let (r, c) = a.dim();
    if r == 0 || c == 0 {
        return Err(Error::BadArgument(format!("{name} is empty: shape ({r}, {c})")).into());
    }
    Ok(DMatrix::from_fn(r, c, |i, j| a[[i, j]]))
}

/// A matrix as a fresh (rows, cols) array.
fn dm<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    let v: Vec<f64> = (0..m.nrows()).flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)])).collect();
    v.into_pyarray(py).reshape([m.nrows(), m.ncols()]).expect("rows x cols")
}

/// The general error model of eqs. 28–34 for any mechanism: a dict with J_E, J_LE, J_AE,
/// LECI, LLECI, LAECI (None without angular sources), LEC, LEP (per DOF row).
#[pyfunction]
#[pyo3(signature = (J_XE, J_LES, J_AES=None, norm="spectral"))]
pub(crate) fn error_model<'py>(
    py: Python<'py>,
    J_XE: &Bound<'py, PyAny>,
    J_LES: &Bound<'py, PyAny>,
    J_AES: Option<&Bound<'py, PyAny>>,
    norm: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let n = norm.parse::<Norm>()?;
    let jxe = matrix("J_XE", J_XE)?;
    let jles = matrix("J_LES", J_LES)?;
    let jaes = J_AES.map(|a| matrix("J_AES", a)).transpose()?;
    let m = ErrorModel::new(&jxe, &jles, jaes.as_ref())?;
    let out = PyDict::new(py);
    out.set_item("J_E", dm(py, &m.j_e))?;
    out.set_item("J_LE", dm(py, &m.j_le))?;
    out.set_item("J_AE", m.j_ae.as_ref().map(|a| dm(py, a)))?;
    // A rank-deficient J_E has an unbounded index: an error, as at a singular pose.
    let index = |name: &str, what: &str, m: &DMatrix<f64>| -> PyResult<f64> {
        let v = condition_index(m, n);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(Error::invalid(what, "a rank-deficient matrix", format!("{name} is unbounded (the pose is singular)"))
                .into())
        }
    };
    out.set_item("LECI", index("LECI", "J_E", &m.j_e)?)?;
    out.set_item("LLECI", index("LLECI", "J_LE", &m.j_le)?)?;
    out.set_item("LAECI", m.j_ae.as_ref().map(|a| index("LAECI", "J_AE", a)).transpose()?)?;
    out.set_item("LEC", lec(&m.j_e).into_pyarray(py))?;
    out.set_item("LEP", lep(&m.j_e).into_pyarray(py))?;
    Ok(out)
}

/// Adds the names of the error sources to `_core`.
pub(super) fn constants(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ERROR_SOURCES", crate::indices::ERROR_SOURCES.to_vec())
}
