//! Monte-Carlo: the exact forward kinematics of perturbed 2-PPa mechanisms (eq. 39's sources).

use super::args::rows;
use super::design::PyDesign;
use super::interrupt::interruptible_result;
use crate::error::Error;
use crate::kinematics::AssemblyMode;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;

/// (x_P, y_P, reason) per sample of [`fk_perturbed`].
type PerturbedPoses<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<u32>>);

/// The exact FK (eqs. 17–18) of perturbed mechanisms: row k moves the sliders to
/// joints[k] + perturbations[k, 0:2] and the lengths L2..L6 by perturbations[k, 2:7] (the
/// sources of eq. 39). Returns (x_P, y_P, reason); NaN and NO_ASSEMBLY where a sample does not
/// assemble. Joint limits do not apply. Releases the GIL.
#[pyfunction]
#[pyo3(signature = (design, joints, perturbations, mode="up"))]
pub(crate) fn fk_perturbed<'py>(
    py: Python<'py>,
    design: &PyDesign,
    joints: &Bound<'py, PyAny>,
    perturbations: &Bound<'py, PyAny>,
    mode: &str,
) -> PyResult<PerturbedPoses<'py>> {
    let d = design.inner;
    let m = mode.parse::<AssemblyMode>()?;
    let q = rows::<2>("joints", joints)?;
    let e = rows::<7>("perturbations", perturbations)?;
    if e.len() != q.len() {
        return Err(Error::BadArgument(format!(
            "perturbations has {} rows but joints has {}: give one perturbation per joint pair",
            e.len(),
            q.len()
        ))
        .into());
    }
    let rows = interruptible_result(py, |cancel| crate::montecarlo::fk_perturbed(&d, &q, &e, m, cancel))?;
    let (mut x, mut y, mut r) =
        (Vec::with_capacity(rows.len()), Vec::with_capacity(rows.len()), Vec::with_capacity(rows.len()));
    for (p, reason) in rows {
        x.push(p[0]);
        y.push(p[1]);
        r.push(reason.0);
    }
    Ok((x.into_pyarray(py), y.into_pyarray(py), r.into_pyarray(py)))
}
