//! Batch forms of the per-pose functions (J_Q/J_X/J, LCI, J_E, the error indices, the
//! singularity class, the rod clearance) over an (N, 2) array of (x_P, y_P), mm.
//!
//! Each row is the scalar binding's computation, by the same core calls in the same order, so a
//! batch row equals the scalar call to the bit. Where the scalar call raises, the row is NaN with
//! a reason code instead: the reach bits of `REASON_BITS` where a limb cannot reach (joint limits
//! do not apply, as in the scalar calls), [`Reason::SINGULAR`] where the quantity is undefined.
//! Long batches release the GIL and run on rayon; Ctrl-C interrupts them.

use super::args::{contiguous, empty, rows_array};
use super::design::PyDesign;
use super::interrupt::{interruptible, PARALLEL_THRESHOLD};
use crate::batch::CHUNK;
use crate::cancel::Cancel;
use crate::constraints::{eq22_distance, interference_distance, rods};
use crate::error::{coordinate_rows, Error};
use crate::indices::{error_jacobian, lci, ErrorIndices, Norm};
use crate::kinematics::{jacobian, jq_jx, local, solve_ik};
use crate::reason::Reason;
use crate::singularity::{classify, SingularityType};
use numpy::{PyArrayDyn, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use rayon::prelude::*;

/// The kinds of `singularity_batch`'s kind codes, by code.
const KINDS: [SingularityType; 4] =
    [SingularityType::None, SingularityType::TypeI, SingularityType::TypeII, SingularityType::Combined];

/// Err(SINGULAR) unless every value is finite.
fn defined<const K: usize>(v: [f64; K]) -> Result<[f64; K], Reason> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(v)
    } else {
        Err(Reason::SINGULAR)
    }
}

/// Fills fresh output arrays, one per entry of `shapes` (the per-point shape of a field; their
/// sizes add up to K), and a uint32 reason column, row by row from `f(x_P, y_P)`: its K values
/// in field order, or the reason the row is NaN. Returns (field_0, …, reason).
///
/// The input is read in place, as in `fill_columns`: borrowed read-only for the whole call, each
/// element read once; another thread's Python code writing into it meanwhile gets no guarantee
/// about the result (rust-numpy issue 497).
fn per_pose<'py, const K: usize>(
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    shapes: &[&[usize]],
    f: impl Fn(f64, f64) -> Result<[f64; K], Reason> + Sync,
) -> PyResult<Bound<'py, PyTuple>> {
    let widths: Vec<usize> = shapes.iter().map(|s| s.iter().product()).collect();
    assert_eq!(widths.iter().sum::<usize>(), K, "the fields' sizes add up to K");
    let arr = rows_array("points", points, 2, false)?;
    let ro = arr.try_readonly().map_err(|e| Error::BadArgument(format!("points: {e}")))?;
    let flat = ro.as_slice().map_err(|_| contiguous("points"))?;
    // Checked before any work, as the scalar calls check their point first.
    coordinate_rows("points", flat, 2)?;
    let n = flat.len() / 2;
    let (what, bytes) = (format!("the outputs of a batch of {n} points"), n as u64 * (8 * K as u64 + 4));
    let fields: Vec<Bound<'py, PyArrayDyn<f64>>> = shapes
        .iter()
        .map(|s| empty::<f64>(py, &[&[n][..], s].concat(), what.clone(), bytes))
        .collect::<PyResult<_>>()?;
    let reason = empty::<u32>(py, &[n], what, bytes)?;
    {
        let mut w: Vec<_> = fields.iter().map(|a| a.readwrite()).collect();
        let mut columns: Vec<&mut [f64]> = w.iter_mut().map(|a| a.as_slice_mut().expect("a fresh array")).collect();
        let mut r = reason.readwrite();
        let codes = r.as_slice_mut().expect("a fresh array");
        if n >= PARALLEL_THRESHOLD {
            interruptible(py, |cancel| fill(flat, &mut columns, &widths, codes, &f, true, cancel))?;
        } else {
            fill(flat, &mut columns, &widths, codes, &f, false, &crate::cancel::NEVER);
        }
    }
    let mut items: Vec<Bound<'py, PyAny>> = fields.into_iter().map(Bound::into_any).collect();
    items.push(reason.into_any());
    PyTuple::new(py, items)
}

/// One worker's rows: its points (x_P, y_P interleaved), its rows of every column, its codes.
type Task<'a> = (&'a [f64], Vec<&'a mut [f64]>, &'a mut [u32]);

/// The rows of [`per_pose`], in chunks of [`CHUNK`] points that own their rows of every column
/// (so the workers write in place, each output once); on rayon when `parallel`. Once `cancel` is
/// set the chunks not yet begun are skipped (the caller then raises, never returns them).
fn fill<const K: usize>(
    points: &[f64],
    columns: &mut [&mut [f64]],
    widths: &[usize],
    codes: &mut [u32],
    f: &(impl Fn(f64, f64) -> Result<[f64; K], Reason> + Sync),
    parallel: bool,
    cancel: &Cancel,
) {
    let mut split: Vec<_> = columns.iter_mut().zip(widths).map(|(c, &w)| c.chunks_mut(CHUNK * w)).collect();
    let tasks: Vec<Task> = points
        .chunks(2 * CHUNK)
        .zip(codes.chunks_mut(CHUNK))
        .map(|(p, r)| (p, split.iter_mut().map(|c| c.next().expect("one chunk per column")).collect(), r))
        .collect();
    let work = |(p, mut cols, r): Task| {
        if cancel.is_cancelled() {
            return;
        }
        for (i, (xy, code)) in p.chunks_exact(2).zip(r.iter_mut()).enumerate() {
            let (values, c) = match f(xy[0], xy[1]) {
                Ok(v) => (v, Reason::OK),
                Err(c) => ([f64::NAN; K], c),
            };
            *code = c.0;
            let mut k = 0;
            for (col, &w) in cols.iter_mut().zip(widths) {
                col[i * w..(i + 1) * w].copy_from_slice(&values[k..k + w]);
                k += w;
            }
        }
    };
    if parallel {
        tasks.into_par_iter().for_each(work);
    } else {
        tasks.into_iter().for_each(work);
    }
}

/// (J_Q, J_X, J), each (N, 2, 2), and the reason (N,) uint32; SINGULAR where J is undefined
/// (type I), as `jacobians` raises there.
#[pyfunction]
pub(crate) fn jacobians_batch<'py>(
    py: Python<'py>,
    design: &PyDesign,
    points: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyTuple>> {
    let d = design.inner;
    per_pose(py, points, &[&[2, 2], &[2, 2], &[2, 2]], |_, y| {
        let q = local(&d, y)?;
        let (jq, jx) = jq_jx(&d, &q);
        let j = defined::<4>(jacobian(&d, &q).concat().try_into().expect("2 x 2"))?;
        let mut v = [0.0; 12];
        v[..4].copy_from_slice(&jq.concat());
        v[4..8].copy_from_slice(&jx.concat());
        v[8..].copy_from_slice(&j);
        Ok(v)
    })
}

/// (LCI (N,), reason (N,)); SINGULAR where LCI is infinite, as `local_condition_index` raises.
#[pyfunction]
pub(crate) fn lci_batch<'py>(
    py: Python<'py>,
    design: &PyDesign,
    points: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyTuple>> {
    let d = design.inner;
    per_pose(py, points, &[&[]], |_, y| defined([lci(&d, &local(&d, y)?)]))
}

/// (J_E (N, 2, 7), reason (N,)); SINGULAR at a type-II singularity, as `error_jacobian_at` raises.
#[pyfunction]
pub(crate) fn error_jacobian_batch<'py>(
    py: Python<'py>,
    design: &PyDesign,
    points: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyTuple>> {
    let d = design.inner;
    per_pose(py, points, &[&[2, 7]], |_, y| {
        defined::<14>(error_jacobian(&d, &local(&d, y)?).concat().try_into().expect("2 x 7"))
    })
}

/// (LECI, LEC_Tx, LEC_Ty, LEP_Tx, LEP_Ty, LER_Tx/Ty, LER_Ty/Tx, reason), each (N,); SINGULAR
/// where LECI is infinite, as `error_indices_at` raises.
#[pyfunction]
#[pyo3(signature = (design, points, norm="spectral"))]
pub(crate) fn error_indices_batch<'py>(
    py: Python<'py>,
    design: &PyDesign,
    points: &Bound<'py, PyAny>,
    norm: &str,
) -> PyResult<Bound<'py, PyTuple>> {
    let (d, n) = (design.inner, norm.parse::<Norm>()?);
    per_pose(py, points, &[&[] as &[usize]; 7], |_, y| {
        let e = ErrorIndices::at(&d, &local(&d, y)?, n);
        if !e.leci.is_finite() {
            return Err(Reason::SINGULAR);
        }
        Ok([e.leci, e.lec[0], e.lec[1], e.lep[0], e.lep[1], e.ler[0], e.ler[1]])
    })
}

/// (kind code, cases mask, det_JQ, det_JX, margin, reason), each (N,). The kind code indexes
/// `SINGULARITY_KINDS`; bit k of the cases mask is Fig. 9's letter 'a' + k. Both are small
/// integers, exact in float64, so that every column goes through the one filler; the Python
/// wrapper turns them into strings. A singular pose is a value here, not a failure.
#[pyfunction]
#[pyo3(signature = (design, points, tol=1e-9))]
pub(crate) fn singularity_batch<'py>(
    py: Python<'py>,
    design: &PyDesign,
    points: &Bound<'py, PyAny>,
    tol: f64,
) -> PyResult<Bound<'py, PyTuple>> {
    let tol = crate::singularity::check_tol(tol)?;
    let d = design.inner;
    per_pose(py, points, &[&[] as &[usize]; 5], |_, y| {
        let q = local(&d, y)?;
        let s = classify(d.l2, d.l4, q.theta1, q.theta2, tol);
        let kind = KINDS.iter().position(|k| *k == s.kind).expect("every kind is listed");
        let cases = s.cases.iter().fold(0u32, |m, c| m | 1 << (*c as u32 - 'a' as u32));
        Ok([kind as f64, f64::from(cases), s.det_jq, s.det_jx, s.margin])
    })
}

/// (distance, eq22, reason), each (N,), and the rods (N, 2, 3, 2, 2) before the reason, mm:
/// the distances at (0, y_P) as `interference`, the rods at (x_P, y_P) as `rod_segments`.
#[pyfunction]
pub(crate) fn rod_clearance_batch<'py>(
    py: Python<'py>,
    design: &PyDesign,
    points: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyTuple>> {
    let d = design.inner;
    per_pose(py, points, &[&[], &[], &[2, 3, 2, 2]], |x, y| {
        let q = local(&d, y)?;
        let (at, _) = solve_ik(&d, x, y);
        let mut v = [0.0; 26];
        v[0] = interference_distance(&d, &q);
        v[1] = eq22_distance(&d, &q);
        for (out, s) in v[2..].chunks_exact_mut(4).zip(rods(&d, &at).iter().flatten()) {
            out.copy_from_slice(&[s.a[0], s.a[1], s.b[0], s.b[1]]);
        }
        Ok(v)
    })
}

/// Adds `SINGULARITY_KINDS` to `_core` (`SINGULAR_BIT` is a constant of the module itself).
pub(super) fn constants(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("SINGULARITY_KINDS", KINDS.map(SingularityType::name).to_vec())
}
