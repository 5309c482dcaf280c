//! Kinematics: the solution classes, IK and FK (scalar and batch, the batch filling NumPy
//! columns in place), the Jacobians and the singularity classification of a pose.

use super::args::{empty, local_configuration, point, pose, rows_array, unreachable};
use super::design::PyDesign;
use super::interrupt::{interruptible, PARALLEL_THRESHOLD};
use crate::batch as columns;
use crate::cancel::Cancel;
use crate::constraints::{check, check_ik};
use crate::design::Design;
use crate::error::{bad_coordinate, finite, num, Error};
use crate::kinematics::{jacobian, jq_jx, solve_fk, solve_ik, AssemblyMode, Configuration};
use crate::reason::Reason;
use crate::singularity::classify_checked;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

type Columns<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<u32>>,
);

/// The output columns of an n-point batch: fresh arrays, or the caller's `out` (a tuple of four
/// float64 and one uint32 array of length n, C-contiguous and writeable).
fn output_columns<'py>(py: Python<'py>, n: usize, out: Option<&Bound<'py, PyAny>>) -> PyResult<Columns<'py>> {
    let Some(out) = out else {
        // One block for the five columns, which are views of it: one allocation of 36 n bytes is
        // backed by huge pages end to end (NumPy advises them from 4 MiB on), where five separate
        // ones each lose a page at either end; the fresh-page faults of a batch are its largest
        // cost after the memory traffic itself.
        let block = empty::<u8>(py, &[36 * n], format!("the outputs of a batch of {n} points"), 36 * n as u64)?;
        let (f64s, u32s) = (numpy::dtype::<f64>(py), numpy::dtype::<u32>(py));
        let slice = |a: usize, b: usize| block.get_item(pyo3::types::PySlice::new(py, a as isize, b as isize, 1));
        let column = |k: usize| -> PyResult<Bound<'py, PyArray1<f64>>> {
            Ok(slice(8 * k * n, 8 * (k + 1) * n)?.call_method1("view", (&f64s,))?.cast_into::<PyArray1<f64>>()?)
        };
        let reason = slice(32 * n, 36 * n)?.call_method1("view", (&u32s,))?.cast_into::<PyArray1<u32>>()?;
        return Ok((column(0)?, column(1)?, column(2)?, column(3)?, reason));
    };
    let bad = |what: String| -> PyErr { Error::BadArgument(format!("out: {what}")).into() };
    let items: Vec<Bound<'py, PyAny>> = out.try_iter()?.collect::<PyResult<_>>()?;
    if items.len() != 5 {
        return Err(bad(format!("must hold 5 arrays (4 float64 columns and the uint32 reason), got {}", items.len())));
    }
    let column = |k: usize| -> PyResult<Bound<'py, PyArray1<f64>>> {
        let a = items[k].cast::<PyArray1<f64>>().map_err(|_| bad(format!("item {k} must be a 1-D float64 array")))?;
        Ok(a.clone())
    };
    let reason = items[4].cast::<PyArray1<u32>>().map_err(|_| bad("item 4 must be a 1-D uint32 array".into()))?.clone();
    let cols = (column(0)?, column(1)?, column(2)?, column(3)?, reason);
    let lens = [cols.0.len(), cols.1.len(), cols.2.len(), cols.3.len(), cols.4.len()];
    if lens.iter().any(|&l| l != n) {
        return Err(bad(format!("arrays of lengths {lens:?} for a batch of {n} points")));
    }
    Ok(cols)
}

/// Validates `input` as (N, 2) points, takes the output columns (fresh, or the caller's `out`)
/// and fills them by `fill`, with the GIL released when the batch is long.
///
/// The input is read in place, not copied: it is borrowed read-only (rust-numpy's borrow flags
/// refuse an `out` column that is, or overlaps, the input) and each element is read once. As
/// for NumPy's own ufuncs, which release the GIL too, Python code of another thread that writes
/// into the input meanwhile gets no guarantee about the result (rust-numpy issue 497).
fn fill_columns<'py>(
    py: Python<'py>,
    name: &str,
    input: &Bound<'py, PyAny>,
    out: Option<&Bound<'py, PyAny>>,
    fill: impl FnOnce(&[f64], columns::Columns<'_>, bool, &Cancel) -> Result<(), usize> + Send,
) -> PyResult<Columns<'py>> {
    let arr = rows_array(name, input, 2, false)?;
    let cols = output_columns(py, arr.len() / 2, out)?;
    let ro = arr.try_readonly().map_err(|e| Error::BadArgument(format!("{name}: {e}")))?;
    let flat = ro.as_slice().map_err(|_| super::args::contiguous(name))?;
    let borrow = |e: numpy::BorrowError| {
        Error::BadArgument(format!("out: {e} (the arrays must be writeable, distinct and not {name})"))
    };
    let not_c = || Error::BadArgument("out: arrays must be C-contiguous".into());
    let mut w = Vec::with_capacity(4);
    for c in [&cols.0, &cols.1, &cols.2, &cols.3] {
        w.push(c.try_readwrite().map_err(borrow)?);
    }
    let mut r = cols.4.try_readwrite().map_err(borrow)?;
    let mut slices = Vec::with_capacity(4);
    for a in w.iter_mut() {
        slices.push(a.as_slice_mut().map_err(|_| not_c())?);
    }
    let reason = r.as_slice_mut().map_err(|_| not_c())?;
    let [a, b, c, e]: [&mut [f64]; 4] = slices.try_into().expect("four columns");
    let out = columns::Columns { values: [a, b, c, e], reason };
    let parallel = flat.len() / 2 >= PARALLEL_THRESHOLD;
    let res = if parallel {
        interruptible(py, |cancel| fill(flat, out, true, cancel))?
    } else {
        fill(flat, out, false, &crate::cancel::NEVER)
    };
    res.map_err(|k| bad_coordinate(name, flat, 2, k))?;
    drop((w, r));
    Ok(cols)
}

/// The reason of a pose: its reach, then its joint limits when asked and it is reachable.
fn limits(d: &Design, q: &Configuration, reach: Reason, check_limits: bool) -> Reason {
    if !reach.is_ok() || !check_limits {
        reach
    } else {
        check(d, q)
    }
}

// ---------------------------------------------------------------------------------------------
// Kinematics

/// Joint values for a platform point: sliders x_A5, x_B5 (mm), passive angles theta1, theta2 (rad).
#[pyclass(name = "IKSolution", module = "planar2t", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct IKSolution {
    #[pyo3(get)]
    x_A5: f64,
    #[pyo3(get)]
    x_B5: f64,
    #[pyo3(get)]
    theta1: f64,
    #[pyo3(get)]
    theta2: f64,
}

/// The platform point x_P, y_P (mm) for given sliders, and the passive angles theta1, theta2 (rad).
#[pyclass(name = "FKSolution", module = "planar2t", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct FKSolution {
    #[pyo3(get)]
    x_P: f64,
    #[pyo3(get)]
    y_P: f64,
    #[pyo3(get)]
    theta1: f64,
    #[pyo3(get)]
    theta2: f64,
}

/// The members every solution class shares: construction by keyword, `to_dict`, a dataclass-like
/// repr, a hash over the values, pickling.
macro_rules! solution_methods {
    ($ty:ident, $name:literal, $a:ident, $b:ident) => {
        #[pymethods]
        impl $ty {
            #[new]
            fn new($a: f64, $b: f64, theta1: f64, theta2: f64) -> Self {
                $ty { $a, $b, theta1, theta2 }
            }
            /// The fields by name.
            fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
                let d = PyDict::new(py);
                d.set_item(stringify!($a), self.$a)?;
                d.set_item(stringify!($b), self.$b)?;
                d.set_item("theta1", self.theta1)?;
                d.set_item("theta2", self.theta2)?;
                Ok(d)
            }
            fn __repr__(&self) -> String {
                format!(
                    concat!($name, "(", stringify!($a), "={:?}, ", stringify!($b), "={:?}, theta1={:?}, theta2={:?})"),
                    self.$a, self.$b, self.theta1, self.theta2
                )
            }
            fn __hash__(&self, py: Python<'_>) -> PyResult<isize> {
                PyTuple::new(py, [self.$a, self.$b, self.theta1, self.theta2])?.hash()
            }
            fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (f64, f64, f64, f64))> {
                let s = slf.get();
                Ok((slf.get_type().into_any(), (s.$a, s.$b, s.theta1, s.theta2)))
            }
        }
    };
}
solution_methods!(IKSolution, "IKSolution", x_A5, x_B5);
solution_methods!(FKSolution, "FKSolution", x_P, y_P);

/// Inverse kinematics (eqs. 10, 13, theta2 obtuse: ERRATA 1) of one platform point (mm).
///
/// Raises UnreachableError naming the violated constraints; `check_limits=False` gives the bare
/// geometry (only a limb too short is refused).
#[pyfunction]
#[pyo3(signature = (design, x_P, y_P, *, check_limits=true))]
pub(crate) fn ik(design: &PyDesign, x_P: f64, y_P: f64, check_limits: bool) -> PyResult<IKSolution> {
    let d = &design.inner;
    let (x, y) = point(x_P, y_P)?;
    let (q, reach) = solve_ik(d, x, y);
    let r = if check_limits && reach.is_ok() { check_ik(d, &q) } else { reach };
    if !r.is_ok() {
        return Err(unreachable(pose(x, y), r));
    }
    Ok(IKSolution { x_A5: q.x_a5, x_B5: q.x_b5, theta1: q.theta1, theta2: q.theta2 })
}

/// Batch inverse kinematics of an (N, 2) float64 array; NaN and a reason code where infeasible.
/// `out`: five arrays of length N (4 float64, 1 uint32) to fill instead of fresh ones.
#[pyfunction]
#[pyo3(signature = (design, points, check_limits=true, out=None))]
pub(crate) fn ik_batch<'py>(
    py: Python<'py>,
    design: &PyDesign,
    points: &Bound<'py, PyAny>,
    check_limits: bool,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Columns<'py>> {
    let d = design.inner;
    fill_columns(py, "points", points, out, move |p, c, par, stop| columns::ik(&d, p, check_limits, c, par, stop))
}

/// Forward kinematics (eqs. 17–18) of one slider pair (mm) in assembly mode "up" or "down".
#[pyfunction]
#[pyo3(signature = (design, x_A5, x_B5, *, mode="up", check_limits=true))]
pub(crate) fn fk(design: &PyDesign, x_A5: f64, x_B5: f64, mode: &str, check_limits: bool) -> PyResult<FKSolution> {
    let d = &design.inner;
    let (xa, xb) = (finite("x_A5", x_A5)?, finite("x_B5", x_B5)?);
    let (q, reach) = solve_fk(d, xa, xb, mode.parse::<AssemblyMode>()?);
    let r = limits(d, &q, reach, check_limits);
    if !r.is_ok() {
        return Err(unreachable(format!("(x_A5, x_B5) = ({}, {})", num(xa), num(xb)), r));
    }
    Ok(FKSolution { x_P: q.x_p, y_P: q.y_p, theta1: q.theta1, theta2: q.theta2 })
}

/// Batch forward kinematics of an (N, 2) float64 array of (x_A5, x_B5); `out` as for ik_batch.
#[pyfunction]
#[pyo3(signature = (design, joints, mode="up", check_limits=true, out=None))]
pub(crate) fn fk_batch<'py>(
    py: Python<'py>,
    design: &PyDesign,
    joints: &Bound<'py, PyAny>,
    mode: &str,
    check_limits: bool,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Columns<'py>> {
    let d = design.inner;
    let m = mode.parse::<AssemblyMode>()?;
    fill_columns(py, "joints", joints, out, move |p, c, par, stop| columns::fk(&d, p, m, check_limits, c, par, stop))
}

fn mat2<'py>(py: Python<'py>, m: [[f64; 2]; 2]) -> Bound<'py, PyArray2<f64>> {
    let v = vec![m[0][0], m[0][1], m[1][0], m[1][1]];
    v.into_pyarray(py).reshape([2, 2]).expect("4 = 2 x 2")
}

type Matrices3<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);

/// J_Q, J_X (eq. 19 as printed) and J with q̇ = J ẋ; raises at a type-I singularity.
#[pyfunction]
pub(crate) fn jacobians<'py>(py: Python<'py>, design: &PyDesign, x_P: f64, y_P: f64) -> PyResult<Matrices3<'py>> {
    let d = &design.inner;
    let q = local_configuration(d, x_P, y_P)?;
    let (jq, jx) = jq_jx(d, &q);
    let j = jacobian(d, &q);
    if j.iter().flatten().any(|v| !v.is_finite()) {
        let why = "a type-I singularity (det J_Q = 0): J is undefined".into();
        return Err(Error::Singular { what: pose(x_P, y_P), why }.into());
    }
    Ok((mat2(py, jq), mat2(py, jx), mat2(py, j)))
}

/// Fig. 9 classification of the pose at (x_P, y_P): (kind, cases, det_JQ, det_JX, margin).
#[pyfunction]
#[pyo3(signature = (design, x_P, y_P, tol=1e-9))]
pub(crate) fn singularity(
    design: &PyDesign,
    x_P: f64,
    y_P: f64,
    tol: f64,
) -> PyResult<(String, String, f64, f64, f64)> {
    let d = &design.inner;
    let q = local_configuration(d, x_P, y_P)?;
    classify_singularity(d.l2, d.l4, q.theta1, q.theta2, tol)
}

/// Fig. 9 classification from rod lengths (0 allowed, for Fig. 9(f–h)) and angles.
#[pyfunction]
#[pyo3(signature = (L2, L4, theta1, theta2, tol=1e-9))]
pub(crate) fn classify_singularity(
    L2: f64,
    L4: f64,
    theta1: f64,
    theta2: f64,
    tol: f64,
) -> PyResult<(String, String, f64, f64, f64)> {
    let s = classify_checked(L2, L4, theta1, theta2, tol)?;
    Ok((s.kind.name().to_string(), s.cases.iter().collect(), s.det_jq, s.det_jx, s.margin))
}
