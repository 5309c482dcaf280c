//! Bindings of the general mechanism engine (`crate::mechanism`): a frozen `Mechanism` class
//! built from plain tuples (the Python module `planar2t.mechanism` turns its description into
//! them) and thin functions that convert, release the GIL for grids and batches, and return.

use super::args::{point, pose, rows, rows_flat};
use super::design::{PyDesign, PyGrid};
use super::interrupt::interruptible_result;
use crate::error::{coordinate, Error};
use crate::indices::Norm;
use crate::mechanism::analysis::{
    actuators, check, describe, error_jacobian, jacobians, perturbed, set_error_sources, source_names, sources,
    MAX_SOURCES, REASONS,
};
use crate::mechanism::solve::{fk_all, fk_newton, ik, State};
use crate::mechanism::workspace::{global_indices, search, FIELDS};
use crate::mechanism::{Joint, JointKind, Limb, Mechanism};
use crate::reason::Reason;
use crate::workspace::Path;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

/// A joint as Python passes it: (type "P" | "R" | "Pa", angle or rod, half_bar, offset, range).
type JointArgs = (String, f64, f64, (f64, f64), (f64, f64));
/// A limb: (base, joints, attach, actuated, locked, branch, plane, carriage).
type LimbArgs = ((f64, f64), Vec<JointArgs>, (f64, f64), usize, Option<(usize, f64)>, i8, i32, f64);
/// Named error sources: (name, [(uniform source index, weight)]).
type SourceArgs = Vec<(String, Vec<(usize, f64)>)>;
/// A state as Python gets it: ((x_P, y_P), joints of A, joints of B).
type StateTuple = ((f64, f64), Vec<f64>, Vec<f64>);
/// Actuated joints (N, 2) and a reason code per row.
type PointsAndCodes<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<u32>>);
/// Points (N, 2) and a flag per row.
type PointsAndFlags<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<bool>>);

fn joint(who: &str, k: usize, j: JointArgs) -> PyResult<Joint> {
    let (kind, a, b, offset, range) = j;
    let kind = match kind.as_str() {
        "P" => JointKind::P { angle: a },
        "R" => JointKind::R,
        "Pa" => JointKind::Pa { rod: a, half_bar: b },
        other => {
            let rule = "must be \"P\", \"R\" or \"Pa\"";
            return Err(Error::invalid(format!("{who}.joints[{k}].type"), format!("{other:?}"), rule).into());
        }
    };
    Ok(Joint { kind, offset: [offset.0, offset.1], range: [range.0, range.1] })
}

fn limb(i: usize, l: LimbArgs) -> PyResult<Limb> {
    let who = ["limb A", "limb B"][i];
    let (base, joints, attach, actuated, locked, branch, plane, carriage) = l;
    let joints = joints.into_iter().enumerate().map(|(k, j)| joint(who, k, j)).collect::<PyResult<Vec<_>>>()?;
    Ok(Limb { base: [base.0, base.1], joints, attach: [attach.0, attach.1], actuated, locked, branch, plane, carriage })
}

/// A two-limb planar mechanism of P, R and Pa joints, validated on construction (mm, rad).
#[pyclass(name = "Mechanism", module = "planar2t._core", frozen)]
#[derive(Clone)]
pub struct PyMechanism {
    pub(crate) inner: Mechanism,
}

#[pymethods]
impl PyMechanism {
    #[new]
    #[pyo3(signature = (name, limbs, rod_diameter=4.0, error_sources=None))]
    fn new(name: String, limbs: Vec<LimbArgs>, rod_diameter: f64, error_sources: Option<SourceArgs>) -> PyResult<Self> {
        if limbs.len() != 2 {
            let n = limbs.len();
            return Err(Error::BadArgument(format!("limbs: {n} given, a mechanism has two limbs (A and B)")).into());
        }
        let mut it = limbs.into_iter();
        let a = limb(0, it.next().expect("two limbs"))?;
        let b = limb(1, it.next().expect("two limbs"))?;
        let mut m = Mechanism::new(name, [a, b], rod_diameter)?;
        if let Some(es) = error_sources {
            set_error_sources(&mut m, es)?;
        }
        Ok(PyMechanism { inner: m })
    }

    /// The 2-PPa of a Design in the general description, with the paper's seven error sources.
    #[staticmethod]
    fn from_design(design: &PyDesign) -> Self {
        PyMechanism { inner: Mechanism::from_design(&design.inner) }
    }

    /// The description as the constructor takes it: (name, limbs, rod_diameter, error_sources).
    fn to_args(&self) -> (String, Vec<LimbArgs>, f64, SourceArgs) {
        let m = &self.inner;
        let limbs = m
            .limbs
            .iter()
            .map(|l| {
                let joints = l
                    .joints
                    .iter()
                    .map(|j| {
                        let (kind, a, b) = match j.kind {
                            JointKind::P { angle } => ("P", angle, 0.0),
                            JointKind::R => ("R", 0.0, 0.0),
                            JointKind::Pa { rod, half_bar } => ("Pa", rod, half_bar),
                        };
                        (kind.to_string(), a, b, (j.offset[0], j.offset[1]), (j.range[0], j.range[1]))
                    })
                    .collect();
                let (base, attach) = ((l.base[0], l.base[1]), (l.attach[0], l.attach[1]));
                (base, joints, attach, l.actuated, l.locked, l.branch, l.plane, l.carriage)
            })
            .collect();
        (m.name.clone(), limbs, m.rod_diameter, m.error_sources.clone())
    }

    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// The names of the error sources (the columns of the error Jacobian).
    #[getter]
    fn error_source_names(&self) -> Vec<String> {
        source_names(&self.inner)
    }

    /// The names of the uniform error sources, whatever `error_sources` names.
    #[getter]
    fn uniform_source_names(&self) -> Vec<String> {
        let mut m = self.inner.clone();
        m.error_sources.clear();
        source_names(&m)
    }

    /// True when the row path applies (both limbs actuated by sliders on the rail).
    #[getter]
    fn has_rows(&self) -> bool {
        crate::mechanism::workspace::has_rows(&self.inner)
    }

    fn __repr__(&self) -> String {
        format!("Mechanism({:?})", self.inner.name)
    }
}

fn state_tuple(m: &Mechanism, s: &State) -> StateTuple {
    let n = |i: usize| m.limbs[i].joints.len();
    ((s.x[0], s.x[1]), s.q[0][..n(0)].to_vec(), s.q[1][..n(1)].to_vec())
}

fn solved(m: &Mechanism, x: f64, y: f64) -> PyResult<State> {
    let (x, y) = point(x, y)?;
    Ok(ik(m, [x, y], None).map_err(|reason| Error::MechanismUnreachable { what: pose(x, y), reason })?)
}

/// Inverse kinematics on the working branches: (joints of A, joints of B, reason). Raises
/// UnreachableError when a limb has no root; `reason` holds the limits the pose violates.
#[pyfunction]
pub(crate) fn mechanism_ik(mech: &PyMechanism, x_P: f64, y_P: f64) -> PyResult<(Vec<f64>, Vec<f64>, u32)> {
    let m = &mech.inner;
    let s = solved(m, x_P, y_P)?;
    let (_, a, b) = state_tuple(m, &s);
    Ok((a, b, check(m, &s).0))
}

/// Every assembly for the actuated joints (q_A, q_B), highest y_P first: a list of
/// ((x_P, y_P), joints of A, joints of B); empty when none.
#[pyfunction]
pub(crate) fn mechanism_fk(mech: &PyMechanism, q_A: f64, q_B: f64) -> PyResult<Vec<StateTuple>> {
    let m = &mech.inner;
    let act = [coordinate("q_A", q_A)?, coordinate("q_B", q_B)?];
    Ok(fk_all(m, act).iter().map(|s| state_tuple(m, s)).collect())
}

/// The Jacobians at a platform point (working branches): a dict of J_Q (diagonal), J_X, J,
/// LCI and the singularity margins.
#[pyfunction]
pub(crate) fn mechanism_jacobians<'py>(
    py: Python<'py>,
    mech: &PyMechanism,
    x_P: f64,
    y_P: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let m = &mech.inner;
    let s = solved(m, x_P, y_P)?;
    let j = jacobians(m, &s);
    let d = PyDict::new(py);
    d.set_item("J_Q", j.j_q)?;
    d.set_item("J_X", j.j_x)?;
    d.set_item("J", j.j)?;
    d.set_item("LCI", j.lci())?;
    d.set_item("margin", j.margin())?;
    d.set_item("limb_margin", j.limb_margin)?;
    d.set_item("J_X_margin", j.jx_margin)?;
    Ok(d)
}

/// The error Jacobian J_E (2 × sources, rows Tx, Ty) at a platform point.
#[pyfunction]
pub(crate) fn mechanism_error_jacobian<'py>(
    py: Python<'py>,
    mech: &PyMechanism,
    x_P: f64,
    y_P: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let m = &mech.inner;
    let s = solved(m, x_P, y_P)?;
    let mut je = [[0.0; MAX_SOURCES]; 2];
    let n = error_jacobian(m, &s, &mut je).ok_or_else(|| Error::Singular {
        what: pose(x_P, y_P),
        why: "a type-II singularity: the error model has no inverse there".into(),
    })?;
    let flat: Vec<f64> = je.iter().flat_map(|r| r[..n].iter().copied()).collect();
    flat.into_pyarray(py).reshape([2, n])
}

/// Platform points of the perturbed mechanism for each row of `deltas` (N × uniform sources,
/// mm): FK by Newton from the nominal state at (x_P, y_P), the actuators shifted by their
/// sources. Returns (points (N, 2), ok (N,)); NaN where Newton fails. Releases the GIL.
#[pyfunction]
pub(crate) fn mechanism_fk_perturbed<'py>(
    py: Python<'py>,
    mech: &PyMechanism,
    x_P: f64,
    y_P: f64,
    deltas: &Bound<'py, PyAny>,
) -> PyResult<PointsAndFlags<'py>> {
    let m = &mech.inner;
    let s = solved(m, x_P, y_P)?;
    let k = sources(m).len();
    // Copied once: the array must not change while the GIL is released (rust-numpy #497).
    let flat = rows_flat("deltas", deltas, k)?;
    let out: Vec<Option<[f64; 2]>> = py.detach(|| {
        flat.par_chunks_exact(k)
            .map(|d| {
                let (pm, act) = perturbed(m, d);
                let mut start = s;
                for (i, a) in act.iter().enumerate() {
                    start.q[i][m.limbs[i].actuated] += a;
                }
                fk_newton(&pm, &start).map(|r| r.x)
            })
            .collect()
    });
    let ok: Vec<bool> = out.iter().map(|o| o.is_some()).collect();
    let flat: Vec<f64> = out.iter().flat_map(|o| o.unwrap_or([f64::NAN; 2])).collect();
    Ok((flat.into_pyarray(py).reshape([out.len(), 2])?, ok.into_pyarray(py)))
}

/// Batch IK on an (N, 2) array: actuated joints (N, 2) and reason codes (N,); NaN where a
/// limb has no root or a limit fails. Releases the GIL.
#[pyfunction]
pub(crate) fn mechanism_ik_batch<'py>(
    py: Python<'py>,
    mech: &PyMechanism,
    points: &Bound<'py, PyAny>,
) -> PyResult<PointsAndCodes<'py>> {
    let m = &mech.inner;
    let pts = rows::<2>("points", points)?;
    let out: Vec<([f64; 2], u32)> = py.detach(|| {
        pts.par_iter()
            .map(|p| match ik(m, *p, None) {
                Ok(s) => {
                    let r = check(m, &s);
                    (if r.is_ok() { actuators(m, &s) } else { [f64::NAN; 2] }, r.0)
                }
                Err(r) => ([f64::NAN; 2], r.0),
            })
            .collect()
    });
    let flat: Vec<f64> = out.iter().flat_map(|o| o.0).collect();
    let reason: Vec<u32> = out.iter().map(|o| o.1).collect();
    Ok((flat.into_pyarray(py).reshape([out.len(), 2])?, reason.into_pyarray(py)))
}

/// Grid search: (reason (ny, nx), {field: (ny, nx)}) with the fields of MECHANISM_FIELDS.
#[pyfunction]
#[pyo3(signature = (mech, grid, norm="spectral", path="nodes"))]
pub(crate) fn mechanism_workspace_map<'py>(
    py: Python<'py>,
    mech: &PyMechanism,
    grid: &PyGrid,
    norm: &str,
    path: &str,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyDict>)> {
    let (m, g) = (&mech.inner, grid.inner);
    let (n, p) = (norm.parse::<Norm>()?, path.parse::<Path>()?);
    g.check_map_size()?;
    let map = interruptible_result(py, |cancel| search(m, &g, n, p, cancel))?;
    let shape = [g.ny, g.nx];
    let out = PyDict::new(py);
    for (name, f) in FIELDS.iter().zip(map.fields) {
        out.set_item(*name, f.into_pyarray(py).reshape(shape)?)?;
    }
    Ok((map.reason.into_pyarray(py).reshape(shape)?.into_any(), out))
}

/// The global indices over the workspace nodes of a grid, as a dict; the means over the nodes
/// whose singularity margin is at least `min_margin`.
#[pyfunction]
#[pyo3(signature = (mech, grid, norm="spectral", path="nodes", min_margin=0.0))]
pub(crate) fn mechanism_global_indices<'py>(
    py: Python<'py>,
    mech: &PyMechanism,
    grid: &PyGrid,
    norm: &str,
    path: &str,
    min_margin: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let (m, g) = (&mech.inner, grid.inner);
    let (n, p) = (norm.parse::<Norm>()?, path.parse::<Path>()?);
    let gi = interruptible_result(py, |cancel| global_indices(m, &g, n, p, min_margin, cancel))?;
    let out = PyDict::new(py);
    out.set_item("poses", gi.poses)?;
    out.set_item("area_mm2", gi.area)?;
    out.set_item("conditioned", gi.conditioned)?;
    out.set_item("GEC", gi.gec)?;
    out.set_item("GEP", gi.gep)?;
    out.set_item("GER", gi.ger)?;
    out.set_item("mean_LCI", gi.mean_lci)?;
    out.set_item("mean_LECI", gi.mean_leci)?;
    out.set_item("LCI_range", gi.lci_range)?;
    out.set_item("min_margin", gi.min_margin)?;
    out.set_item("x_range", gi.x_range)?;
    out.set_item("y_range", gi.y_range)?;
    Ok(out)
}

/// The sentences of a general-engine reason code.
#[pyfunction]
pub(crate) fn mechanism_reason_text(code: u32) -> String {
    describe(Reason(code))
}

/// Adds the general engine's map fields and reason bits to `_core` (its margin and limit
/// tolerance are constants of the module itself).
pub(super) fn constants(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("MECHANISM_FIELDS", FIELDS.to_vec())?;
    let bits = PyDict::new(m.py());
    for (r, name, _) in REASONS {
        bits.set_item(name, r.0)?;
    }
    m.add("MECHANISM_REASON_BITS", bits)
}
