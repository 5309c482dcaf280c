//! The Python bindings: thin wrappers that convert arguments, release the GIL for batch work
//! and move results into NumPy without a copy. No kinematics lives here.
//!
//! Errors map to Python in one place (`impl From<Error> for PyErr`): invalid parameters become
//! `ValueError`, unreachable poses `planar2t.UnreachableError` (a `ValueError` defined in Python).

#![allow(non_snake_case)]

use crate::batch as columns;
use crate::cancel::Cancel;
use crate::constraints::{check, check_ik, eq22_distance, interference_distance, rods};
use crate::design::Design;
use crate::error::{coordinate, finite, num, sci, Error, MAX_LENGTH};
use crate::grid::Grid;
use crate::indices::{condition_index, error_jacobian, lci, lci_eq24, lec, lep, ErrorIndices, ErrorModel, Norm};
use crate::kinematics::{jacobian, jq_jx, solve_fk, solve_ik, AssemblyMode, Configuration};
use crate::reason::Reason;
use crate::singularity::classify;
use crate::workspace::{
    all_fields, exact_workspace, global_indices, map_bytes, map_what, search_into, Path, MAP_FIELDS,
};
use nalgebra::DMatrix;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyKeyboardInterrupt, PyMemoryError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

pyo3::import_exception!(planar2t.errors, UnreachableError);

mod batch;
mod mechanism;

impl From<Error> for PyErr {
    fn from(e: Error) -> PyErr {
        match &e {
            Error::Unreachable { reason, .. } => UnreachableError::new_err((e.to_string(), reason.0)),
            Error::OutOfMemory { .. } => PyMemoryError::new_err(e.to_string()),
            Error::Interrupted => PyKeyboardInterrupt::new_err(e.to_string()),
            _ => PyValueError::new_err(e.to_string()),
        }
    }
}

/// Batches at least this long release the GIL and run on rayon.
const PARALLEL_THRESHOLD: usize = 4096;

/// How often a long call without the GIL looks at Python's signal handlers (Ctrl-C).
const SIGNAL_POLL: std::time::Duration = std::time::Duration::from_millis(20);

/// Runs `work` on the rayon pool without the GIL while this thread runs Python's signal
/// handlers every [`SIGNAL_POLL`] (`PyErr_CheckSignals`, a no-op outside the main thread). When a
/// handler raises (Ctrl-C's `KeyboardInterrupt`, a CLI's SIGTERM handler), the work is cancelled
/// through its [`Cancel`] flag, awaited (the loops read it per row or chunk, so within a few
/// milliseconds), and the handler's exception is returned: a long call stops as Python code
/// does, instead of deferring Ctrl-C until it returns.
pub(crate) fn interruptible<T: Send>(py: Python<'_>, work: impl FnOnce(&Cancel) -> T + Send) -> PyResult<T> {
    use std::sync::mpsc::{sync_channel, RecvTimeoutError};
    let cancel = Cancel::new();
    let mut raised: Option<PyErr> = None;
    let done = py.detach(|| {
        let (tx, rx) = sync_channel(1);
        rayon::in_place_scope(|s| {
            let cancel = &cancel;
            s.spawn(move |_| {
                let _ = tx.send(work(cancel));
            });
            loop {
                match rx.recv_timeout(SIGNAL_POLL) {
                    Ok(v) => return Some(v),
                    // The worker panicked; the scope re-raises its panic on exit.
                    Err(RecvTimeoutError::Disconnected) => return None,
                    Err(RecvTimeoutError::Timeout) if raised.is_none() => {
                        if let Err(e) = Python::attach(|py| py.check_signals()) {
                            raised = Some(e);
                            cancel.cancel();
                        }
                    }
                    Err(RecvTimeoutError::Timeout) => {}
                }
            }
        })
    });
    match (raised, done) {
        (Some(e), _) => Err(e),
        (None, Some(v)) => Ok(v),
        (None, None) => Err(PyRuntimeError::new_err("planar2t: a worker thread failed")),
    }
}

/// [`interruptible`] for core calls that return the crate's `Result`.
pub(crate) fn interruptible_result<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(&Cancel) -> crate::error::Result<T> + Send,
) -> PyResult<T> {
    Ok(interruptible(py, work)??)
}

// ---------------------------------------------------------------------------------------------
// Design and Grid

/// A real-number argument: a float or an int, never a bool (`Design(L1=True)` is a slip, not
/// 1 mm).
#[derive(Clone, Copy)]
struct Real(f64);

impl<'py> FromPyObject<'_, 'py> for Real {
    type Error = PyErr;

    fn extract(obj: pyo3::Borrowed<'_, 'py, PyAny>) -> PyResult<Self> {
        if obj.is_instance_of::<pyo3::types::PyBool>() {
            return Err(PyTypeError::new_err(format!("expected a number (mm or rad), got the bool {}", obj.repr()?)));
        }
        Ok(Real(obj.extract::<f64>()?))
    }
}

/// A limb's plane index: an int (not a bool) that fits in 32 bits.
#[derive(Clone, Copy)]
struct Plane(i32);

impl<'py> FromPyObject<'_, 'py> for Plane {
    type Error = PyErr;

    fn extract(obj: pyo3::Borrowed<'_, 'py, PyAny>) -> PyResult<Self> {
        let shown = obj.repr()?;
        let bad =
            || PyValueError::new_err(format!("limb_planes: {shown} is not a plane index (an int in [-2**31, 2**31))"));
        if obj.is_instance_of::<pyo3::types::PyBool>() || !obj.is_instance_of::<pyo3::types::PyInt>() {
            return Err(PyTypeError::new_err(format!("limb_planes: expected ints, got {}", obj.repr()?)));
        }
        obj.extract::<i64>().ok().and_then(|v| i32::try_from(v).ok()).map(Plane).ok_or_else(bad)
    }
}

/// A 2-PPa design (mm, rad); ``Design()`` is the paper's prototype.
#[pyclass(name = "Design", module = "planar2t._core", frozen, eq, subclass)]
#[derive(Clone, PartialEq)]
pub struct PyDesign {
    pub(crate) inner: Design,
}

#[pymethods]
impl PyDesign {
    #[new]
    #[pyo3(signature = (L1=Real(195.0), L2=Real(100.0), L3=Real(22.5), L4=None, L5=None, L6=None, rod_diameter=Real(4.0),
        x_A5_range=None, x_B5_range=None, theta1_range=None, theta2_range=None, limb_planes=(Plane(0), Plane(1))),
        text_signature = "(L1=195.0, L2=100.0, L3=22.5, L4=None, L5=None, L6=None, rod_diameter=4.0, x_A5_range=None, \
        x_B5_range=None, theta1_range=None, theta2_range=None, limb_planes=(0, 1))")]
    #[allow(clippy::too_many_arguments)]
    fn new(
        L1: Real,
        L2: Real,
        L3: Real,
        L4: Option<Real>,
        L5: Option<Real>,
        L6: Option<Real>,
        rod_diameter: Real,
        x_A5_range: Option<(Real, Real)>,
        x_B5_range: Option<(Real, Real)>,
        theta1_range: Option<(Real, Real)>,
        theta2_range: Option<(Real, Real)>,
        limb_planes: (Plane, Plane),
    ) -> PyResult<Self> {
        let (l2, l3) = (L2.0, L3.0);
        let (l4, l5) = (L4.map_or(l2, |v| v.0), L5.map_or(l3, |v| v.0));
        let l6 = L6.map_or(-l3, |v| v.0);
        let ranges = [x_A5_range, x_B5_range, theta1_range, theta2_range].map(|r| r.map(|(a, b)| [a.0, b.0]));
        let planes = [limb_planes.0 .0, limb_planes.1 .0];
        let d = Design::with_ranges(L1.0, l2, l3, l4, l5, l6, rod_diameter.0, planes, ranges)?;
        Ok(PyDesign { inner: d })
    }

    /// The prototype of Sec. IV-B.
    #[staticmethod]
    fn paper() -> Self {
        PyDesign { inner: Design::paper() }
    }

    #[getter]
    fn L1(&self) -> f64 {
        self.inner.l1
    }
    #[getter]
    fn L2(&self) -> f64 {
        self.inner.l2
    }
    #[getter]
    fn L3(&self) -> f64 {
        self.inner.l3
    }
    #[getter]
    fn L4(&self) -> f64 {
        self.inner.l4
    }
    #[getter]
    fn L5(&self) -> f64 {
        self.inner.l5
    }
    #[getter]
    fn L6(&self) -> f64 {
        self.inner.l6
    }
    #[getter]
    fn rod_diameter(&self) -> f64 {
        self.inner.rod_diameter
    }
    #[getter]
    fn x_A5_range(&self) -> (f64, f64) {
        (self.inner.x_a5_range[0], self.inner.x_a5_range[1])
    }
    #[getter]
    fn x_B5_range(&self) -> (f64, f64) {
        (self.inner.x_b5_range[0], self.inner.x_b5_range[1])
    }
    #[getter]
    fn theta1_range(&self) -> (f64, f64) {
        (self.inner.theta1_range[0], self.inner.theta1_range[1])
    }
    #[getter]
    fn theta2_range(&self) -> (f64, f64) {
        (self.inner.theta2_range[0], self.inner.theta2_range[1])
    }
    #[getter]
    fn limb_planes(&self) -> (i32, i32) {
        (self.inner.limb_planes[0], self.inner.limb_planes[1])
    }

    /// True when L2 = L4 and L3 = L5.
    fn is_symmetric(&self) -> bool {
        self.inner.is_symmetric()
    }

    /// True when both limbs lie in one plane (their rods can interfere).
    fn limbs_coplanar(&self) -> bool {
        self.inner.limbs_coplanar()
    }

    /// Every parameter by name, as the constructor takes them.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let i = &self.inner;
        d.set_item("L1", i.l1)?;
        d.set_item("L2", i.l2)?;
        d.set_item("L3", i.l3)?;
        d.set_item("L4", i.l4)?;
        d.set_item("L5", i.l5)?;
        d.set_item("L6", i.l6)?;
        d.set_item("rod_diameter", i.rod_diameter)?;
        d.set_item("x_A5_range", self.x_A5_range())?;
        d.set_item("x_B5_range", self.x_B5_range())?;
        d.set_item("theta1_range", self.theta1_range())?;
        d.set_item("theta2_range", self.theta2_range())?;
        d.set_item("limb_planes", self.limb_planes())?;
        Ok(d)
    }

    /// A copy with some parameters changed; the joint ranges are kept unless given.
    #[pyo3(signature = (**changes))]
    fn replace<'py>(slf: &Bound<'py, Self>, changes: Option<&Bound<'py, PyDict>>) -> PyResult<Bound<'py, PyAny>> {
        let d = slf.get().to_dict(slf.py())?;
        if let Some(c) = changes {
            for (k, v) in c.iter() {
                let key: String = k.extract()?;
                if !d.contains(&key)? {
                    return Err(PyTypeError::new_err(format!("Design has no parameter {key:?}")));
                }
                d.set_item(key, v)?;
            }
        }
        slf.get_type().call((), Some(&d))
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        // The constructor takes keywords only in practice; rebuild through a helper that calls
        // the (sub)class with the parameters' dict.
        let builder = slf.py().import("planar2t._core")?.getattr("_design_from_dict")?;
        let d = slf.get().to_dict(slf.py())?;
        let args = PyTuple::new(slf.py(), [slf.get_type().into_any(), d.into_any()])?;
        Ok((builder, args))
    }

    fn __repr__(&self) -> String {
        let i = &self.inner;
        format!(
            "Design(L1={:?}, L2={:?}, L3={:?}, L4={:?}, L5={:?}, L6={:?}, rod_diameter={:?}, x_A5_range=({:?}, {:?}), x_B5_range=({:?}, {:?}), theta1_range=({:?}, {:?}), theta2_range=({:?}, {:?}), limb_planes=({}, {}))",
            i.l1, i.l2, i.l3, i.l4, i.l5, i.l6, i.rod_diameter, i.x_a5_range[0], i.x_a5_range[1], i.x_b5_range[0],
            i.x_b5_range[1], i.theta1_range[0], i.theta1_range[1], i.theta2_range[0], i.theta2_range[1],
            i.limb_planes[0], i.limb_planes[1]
        )
    }
}

/// Rebuilds a design (or a subclass) from its dict: the target of `Design.__reduce__`.
#[pyfunction]
fn _design_from_dict<'py>(cls: &Bound<'py, PyAny>, d: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyAny>> {
    cls.call((), Some(d))
}

/// A grid of platform positions (mm): nodes at anchor + k·step inside closed bounds.
#[pyclass(name = "Grid", module = "planar2t._core", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyGrid {
    pub(crate) inner: Grid,
}

#[pymethods]
impl PyGrid {
    #[new]
    #[pyo3(signature = (x_range, y_range, step=Real(1.0), x_anchor=Real(0.0), y_anchor=Real(0.0)),
        text_signature = "(x_range, y_range, step=1.0, x_anchor=0.0, y_anchor=0.0)")]
    fn new(x_range: (Real, Real), y_range: (Real, Real), step: Real, x_anchor: Real, y_anchor: Real) -> PyResult<Self> {
        let (xr, yr) = ([x_range.0 .0, x_range.1 .0], [y_range.0 .0, y_range.1 .0]);
        Ok(PyGrid { inner: Grid::new(xr, yr, step.0, [x_anchor.0, y_anchor.0])? })
    }

    /// The grid of the paper's global indices (ERRATA): 1 mm, x_P ∈ {22.5, …, 172.5},
    /// y_P ∈ {0, …, 95}.
    #[staticmethod]
    fn paper() -> Self {
        PyGrid { inner: Grid::paper() }
    }

    #[getter]
    fn step(&self) -> f64 {
        self.inner.step
    }
    #[getter]
    fn nx(&self) -> usize {
        self.inner.nx
    }
    #[getter]
    fn ny(&self) -> usize {
        self.inner.ny
    }
    #[getter]
    fn shape(&self) -> (usize, usize) {
        (self.inner.ny, self.inner.nx)
    }
    #[getter]
    fn x_anchor(&self) -> f64 {
        self.inner.x_anchor
    }
    #[getter]
    fn y_anchor(&self) -> f64 {
        self.inner.y_anchor
    }
    /// The X of the node columns, shape (nx,).
    #[getter]
    fn x<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        (0..self.inner.nx).map(|i| self.inner.x(i)).collect::<Vec<_>>().into_pyarray(py)
    }
    /// The Y of the node rows, shape (ny,).
    #[getter]
    fn y<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        (0..self.inner.ny).map(|j| self.inner.y(j)).collect::<Vec<_>>().into_pyarray(py)
    }
    fn __len__(&self) -> usize {
        self.inner.len() as usize
    }
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let g = &slf.get().inner;
        let x = (g.x(0), g.x(g.nx - 1));
        let y = (g.y(0), g.y(g.ny - 1));
        let args = (x, y, g.step, g.x_anchor, g.y_anchor).into_pyobject(slf.py())?;
        Ok((slf.get_type().into_any(), args))
    }
    fn __repr__(&self) -> String {
        let g = &self.inner;
        format!(
            "Grid(x_range=({}, {}), y_range=({}, {}), step={}, x_anchor={}, y_anchor={})",
            g.x(0),
            g.x(g.nx - 1),
            g.y(0),
            g.y(g.ny - 1),
            g.step,
            g.x_anchor,
            g.y_anchor
        )
    }
}

// ---------------------------------------------------------------------------------------------
// Arguments

fn point(x: f64, y: f64) -> PyResult<(f64, f64)> {
    Ok((coordinate("x_P", x)?, coordinate("y_P", y)?))
}

/// The configuration at (0, y_P) for what does not depend on x_P (J_Q, J_X, J, the indices,
/// the singularity class, the rod distance: the mechanism translates along the rail). Taken there,
/// they are the workspace rows' values to the bit, and a large x_P cannot round them away.
fn local_configuration(d: &Design, x_P: f64, y_P: f64) -> PyResult<Configuration> {
    let (_, y) = point(x_P, y_P)?;
    configuration(d, 0.0, y)
}

fn mode_arg(mode: &str) -> PyResult<AssemblyMode> {
    match mode {
        "up" => Ok(AssemblyMode::Up),
        "down" => Ok(AssemblyMode::Down),
        _ => Err(PyValueError::new_err(format!("mode = {mode:?}: must be \"up\" or \"down\""))),
    }
}

fn norm_arg(norm: &str) -> PyResult<Norm> {
    match norm {
        "spectral" | "2" => Ok(Norm::Spectral),
        "frobenius" | "fro" => Ok(Norm::Frobenius),
        _ => Err(PyValueError::new_err(format!("norm = {norm:?}: must be \"spectral\" or \"frobenius\""))),
    }
}

fn path_arg(path: &str) -> PyResult<Path> {
    match path {
        "rows" => Ok(Path::Rows),
        "nodes" => Ok(Path::Nodes),
        _ => Err(PyValueError::new_err(format!("path = {path:?}: must be \"rows\" or \"nodes\""))),
    }
}

/// `obj` as a float64, C-contiguous (N, 2) array with N ≥ 1 (not yet checked for finiteness).
fn pairs_array<'py>(name: &str, obj: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let arr = obj.cast::<PyArray2<f64>>().map_err(|_| {
        let what = match obj.getattr("dtype").and_then(|d| d.str().map(|s| s.to_string())) {
            Ok(dt) => format!(
                "an array of dtype {dt} and {} dimension(s)",
                obj.getattr("ndim").map(|n| n.to_string()).unwrap_or_default()
            ),
            Err(_) => format!("a {}", obj.get_type().name().map(|n| n.to_string()).unwrap_or_default()),
        };
        PyTypeError::new_err(format!("{name} must be a float64 ndarray of shape (N, 2), got {what}"))
    })?;
    let shape = arr.shape();
    if shape[1] != 2 {
        return Err(PyValueError::new_err(format!("{name} must have shape (N, 2), got {shape:?}")));
    }
    if shape[0] == 0 {
        return Err(PyValueError::new_err(format!("{name} is empty: shape {shape:?}; give at least one point")));
    }
    // as_slice accepts Fortran order too; the pairs need C order.
    if !arr.is_c_contiguous() {
        return Err(PyTypeError::new_err(format!("{name} must be C-contiguous")));
    }
    Ok(arr.clone())
}

/// A float64, C-contiguous (N, 2) array of finite numbers, copied into Rust.
fn pairs(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<[f64; 2]>> {
    let ro = pairs_array(name, obj)?.readonly();
    let flat = ro.as_slice().map_err(|_| PyTypeError::new_err(format!("{name} must be C-contiguous")))?;
    if let Some(k) = flat.iter().position(|v| !v.is_finite()) {
        return Err(PyValueError::new_err(format!("{name}[{}, {}] = {}: must be finite", k / 2, k % 2, flat[k])));
    }
    Ok(flat.chunks_exact(2).map(|c| [c[0], c[1]]).collect())
}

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
    let bad = |what: String| PyValueError::new_err(format!("out: {what}"));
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

/// A fresh, uninitialised NumPy array (`numpy.empty`) of `shape`, allocated through NumPy's
/// Python API so that a refused allocation is a `MemoryError` naming `what` and `bytes` (the
/// constructors of rust-numpy panic on one). NumPy backs large arrays with huge pages.
fn empty<'py, T: numpy::Element>(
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
    let arr = pairs_array(name, input)?;
    let cols = output_columns(py, arr.len() / 2, out)?;
    let ro = arr.try_readonly().map_err(|e| PyValueError::new_err(format!("{name}: {e}")))?;
    let flat = ro.as_slice().map_err(|_| PyTypeError::new_err(format!("{name} must be C-contiguous")))?;
    let borrow = |e: numpy::BorrowError| {
        PyValueError::new_err(format!("out: {e} (the arrays must be writeable, distinct and not {name})"))
    };
    let mut w = Vec::with_capacity(4);
    for c in [&cols.0, &cols.1, &cols.2, &cols.3] {
        w.push(c.try_readwrite().map_err(borrow)?);
    }
    let mut r = cols.4.try_readwrite().map_err(borrow)?;
    let mut slices = Vec::with_capacity(4);
    for a in w.iter_mut() {
        slices.push(a.as_slice_mut().map_err(|_| PyValueError::new_err("out: arrays must be C-contiguous"))?);
    }
    let reason = r.as_slice_mut().map_err(|_| PyValueError::new_err("out: arrays must be C-contiguous"))?;
    let [a, b, c, e]: [&mut [f64]; 4] = slices.try_into().expect("four columns");
    let out = columns::Columns { values: [a, b, c, e], reason };
    let parallel = flat.len() / 2 >= PARALLEL_THRESHOLD;
    let res = if parallel {
        interruptible(py, |cancel| fill(flat, out, true, cancel))?
    } else {
        fill(flat, out, false, &crate::cancel::NEVER)
    };
    res.map_err(|k| {
        let rule = format!("must be a finite number within ±{} mm", crate::error::sci(crate::error::MAX_COORDINATE));
        Error::invalid(format!("{name}[{}, {}]", k / 2, k % 2), flat[k], rule)
    })?;
    drop((w, r));
    Ok(cols)
}

fn limits(d: &Design, q: &Configuration, reach: Reason, check_limits: bool) -> Reason {
    if !reach.is_ok() || !check_limits {
        reach
    } else {
        check(d, q)
    }
}

fn unreachable(what: String, reason: Reason) -> PyErr {
    Error::Unreachable { what, reason, detail: String::new() }.into()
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
fn ik(design: &PyDesign, x_P: f64, y_P: f64, check_limits: bool) -> PyResult<IKSolution> {
    let d = &design.inner;
    let (x, y) = point(x_P, y_P)?;
    let (q, reach) = solve_ik(d, x, y);
    let r = if check_limits && reach.is_ok() { check_ik(d, &q) } else { reach };
    if !r.is_ok() {
        return Err(unreachable(format!("(x_P, y_P) = ({}, {})", num(x), num(y)), r));
    }
    Ok(IKSolution { x_A5: q.x_a5, x_B5: q.x_b5, theta1: q.theta1, theta2: q.theta2 })
}

/// Batch inverse kinematics of an (N, 2) float64 array; NaN and a reason code where infeasible.
/// `out`: five arrays of length N (4 float64, 1 uint32) to fill instead of fresh ones.
#[pyfunction]
#[pyo3(signature = (design, points, check_limits=true, out=None))]
fn ik_batch<'py>(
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
fn fk(design: &PyDesign, x_A5: f64, x_B5: f64, mode: &str, check_limits: bool) -> PyResult<FKSolution> {
    let d = &design.inner;
    let (xa, xb) = (finite("x_A5", x_A5)?, finite("x_B5", x_B5)?);
    let (q, reach) = solve_fk(d, xa, xb, mode_arg(mode)?);
    let r = limits(d, &q, reach, check_limits);
    if !r.is_ok() {
        return Err(unreachable(format!("(x_A5, x_B5) = ({}, {})", num(xa), num(xb)), r));
    }
    Ok(FKSolution { x_P: q.x_p, y_P: q.y_p, theta1: q.theta1, theta2: q.theta2 })
}

/// Batch forward kinematics of an (N, 2) float64 array of (x_A5, x_B5); `out` as for ik_batch.
#[pyfunction]
#[pyo3(signature = (design, joints, mode="up", check_limits=true, out=None))]
fn fk_batch<'py>(
    py: Python<'py>,
    design: &PyDesign,
    joints: &Bound<'py, PyAny>,
    mode: &str,
    check_limits: bool,
    out: Option<&Bound<'py, PyAny>>,
) -> PyResult<Columns<'py>> {
    let d = design.inner;
    let m = mode_arg(mode)?;
    fill_columns(py, "joints", joints, out, move |p, c, par, stop| columns::fk(&d, p, m, check_limits, c, par, stop))
}

/// The configuration at a point, without joint limits (a singular or out-of-range pose is
/// allowed), refusing only a point a limb cannot reach.
fn configuration(d: &Design, x_P: f64, y_P: f64) -> PyResult<Configuration> {
    let (x, y) = point(x_P, y_P)?;
    let (q, reach) = solve_ik(d, x, y);
    if !reach.is_ok() {
        return Err(unreachable(format!("(x_P, y_P) = ({}, {})", num(x), num(y)), reach));
    }
    Ok(q)
}

fn mat2<'py>(py: Python<'py>, m: [[f64; 2]; 2]) -> Bound<'py, PyArray2<f64>> {
    let v = vec![m[0][0], m[0][1], m[1][0], m[1][1]];
    v.into_pyarray(py).reshape([2, 2]).expect("4 = 2 x 2")
}

type Matrices3<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);

/// J_Q, J_X (eq. 19 as printed) and J with q̇ = J ẋ; raises at a type-I singularity.
#[pyfunction]
fn jacobians<'py>(py: Python<'py>, design: &PyDesign, x_P: f64, y_P: f64) -> PyResult<Matrices3<'py>> {
    let d = &design.inner;
    let q = local_configuration(d, x_P, y_P)?;
    let (jq, jx) = jq_jx(d, &q);
    let j = jacobian(d, &q);
    if j.iter().flatten().any(|v| !v.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "(x_P, y_P) = ({}, {}) is a type-I singularity (det J_Q = 0): J is undefined",
            num(x_P),
            num(y_P)
        )));
    }
    Ok((mat2(py, jq), mat2(py, jx), mat2(py, j)))
}

/// Fig. 9 classification of the pose at (x_P, y_P): (kind, cases, det_JQ, det_JX, margin).
#[pyfunction]
#[pyo3(signature = (design, x_P, y_P, tol=1e-9))]
fn singularity(design: &PyDesign, x_P: f64, y_P: f64, tol: f64) -> PyResult<(String, String, f64, f64, f64)> {
    let d = &design.inner;
    let q = local_configuration(d, x_P, y_P)?;
    classify_singularity(d.l2, d.l4, q.theta1, q.theta2, tol)
}

/// Fig. 9 classification from rod lengths (0 allowed, for Fig. 9(f–h)) and angles.
#[pyfunction]
#[pyo3(signature = (L2, L4, theta1, theta2, tol=1e-9))]
fn classify_singularity(
    L2: f64,
    L4: f64,
    theta1: f64,
    theta2: f64,
    tol: f64,
) -> PyResult<(String, String, f64, f64, f64)> {
    for (n, v) in [("L2", L2), ("L4", L4)] {
        if !(finite(n, v)? >= 0.0 && v <= MAX_LENGTH) {
            return Err(Error::invalid(n, v, format!("must be between 0 and {} mm", sci(MAX_LENGTH))).into());
        }
    }
    finite("theta1", theta1)?;
    finite("theta2", theta2)?;
    if !(finite("tol", tol)? >= 0.0) {
        return Err(Error::invalid("tol", tol, "must be >= 0").into());
    }
    let s = classify(L2, L4, theta1, theta2, tol);
    Ok((s.kind.name().to_string(), s.cases.iter().collect(), s.det_jq, s.det_jx, s.margin))
}

/// LCI = ‖J‖_F ‖J⁻¹‖_F (eq. 23) at a point.
#[pyfunction]
fn local_condition_index(design: &PyDesign, x_P: f64, y_P: f64) -> PyResult<f64> {
    let d = &design.inner;
    let v = lci(d, &local_configuration(d, x_P, y_P)?);
    if !v.is_finite() {
        return Err(PyValueError::new_err(format!(
            "(x_P, y_P) = ({}, {}) is singular: LCI is infinite",
            num(x_P),
            num(y_P)
        )));
    }
    Ok(v)
}

/// Eq. 24: LCI from y_P, L2, L4 alone (the closed form, an oracle).
#[pyfunction]
fn lci_closed_form(L2: f64, L4: f64, y_P: f64) -> PyResult<f64> {
    for (n, v) in [("L2", L2), ("L4", L4)] {
        if !(finite(n, v)? > 0.0 && v <= MAX_LENGTH) {
            return Err(Error::invalid(n, v, format!("must be > 0 and at most {} mm", sci(MAX_LENGTH))).into());
        }
    }
    let y = finite("y_P", y_P)?;
    if !(y != 0.0 && y.abs() < L2.min(L4)) {
        return Err(Error::invalid("y_P", y, "must satisfy 0 < |y_P| < min(L2, L4)").into());
    }
    let v = lci_eq24(L2, L4, y);
    if !v.is_finite() {
        // Only where y_P is so close to 0 (the singularity) that LCI ~ 1/|y_P| overflows.
        return Err(Error::invalid("y_P", y, "is too close to the singularity at y_P = 0: LCI overflows").into());
    }
    Ok(v)
}

/// The error Jacobian J_E of eq. 38 (2×7) at a point.
#[pyfunction]
fn error_jacobian_at<'py>(
    py: Python<'py>,
    design: &PyDesign,
    x_P: f64,
    y_P: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let d = &design.inner;
    let m = error_jacobian(d, &local_configuration(d, x_P, y_P)?);
    if m.iter().flatten().any(|v| !v.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "(x_P, y_P) = ({}, {}) is a type-II singularity: J_XE is singular",
            num(x_P),
            num(y_P)
        )));
    }
    Ok(m.concat().into_pyarray(py).reshape([2, 7]).expect("14 = 2 x 7"))
}

/// (LECI, LEC, LEP, LER) with the per-DOF pairs as [Tx, Ty] (LER: [Tx/Ty, Ty/Tx]).
type LocalErrorIndices = (f64, [f64; 2], [f64; 2], [f64; 2]);

/// LECI, LEC, LEP, LER of the 2-PPa at a point (eqs. 31–34).
#[pyfunction]
#[pyo3(signature = (design, x_P, y_P, norm="spectral"))]
fn error_indices_at(design: &PyDesign, x_P: f64, y_P: f64, norm: &str) -> PyResult<LocalErrorIndices> {
    let d = &design.inner;
    let e = ErrorIndices::at(d, &local_configuration(d, x_P, y_P)?, norm_arg(norm)?);
    if !e.leci.is_finite() {
        return Err(PyValueError::new_err(format!(
            "(x_P, y_P) = ({}, {}) is singular: LECI is infinite",
            num(x_P),
            num(y_P)
        )));
    }
    Ok((e.leci, e.lec, e.lep, e.ler))
}

fn matrix(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<DMatrix<f64>> {
    let arr = obj
        .cast::<PyArray2<f64>>()
        .map_err(|_| PyTypeError::new_err(format!("{name} must be a 2-D float64 ndarray")))?;
    let ro = arr.readonly();
    let a = ro.as_array();
    let (r, c) = a.dim();
    if r == 0 || c == 0 {
        return Err(PyValueError::new_err(format!("{name} is empty: shape ({r}, {c})")));
    }
    Ok(DMatrix::from_fn(r, c, |i, j| a[[i, j]]))
}

fn dm<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    let v: Vec<f64> = (0..m.nrows()).flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)])).collect();
    v.into_pyarray(py).reshape([m.nrows(), m.ncols()]).expect("rows x cols")
}

/// The general error model of eqs. 28–34 for any mechanism: a dict with J_E, J_LE, J_AE,
/// LECI, LLECI, LAECI (None without angular sources), LEC, LEP (per DOF row).
#[pyfunction]
#[pyo3(signature = (J_XE, J_LES, J_AES=None, norm="spectral"))]
fn error_model<'py>(
    py: Python<'py>,
    J_XE: &Bound<'py, PyAny>,
    J_LES: &Bound<'py, PyAny>,
    J_AES: Option<&Bound<'py, PyAny>>,
    norm: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let n = norm_arg(norm)?;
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

/// The rods that can interfere, as an array (2 limbs, 3 rods, 2 ends, xy) at a point.
#[pyfunction]
fn rod_segments<'py>(py: Python<'py>, design: &PyDesign, x_P: f64, y_P: f64) -> PyResult<Bound<'py, PyAny>> {
    let d = &design.inner;
    let r = rods(d, &configuration(d, x_P, y_P)?);
    let v: Vec<f64> = r.iter().flatten().flat_map(|s| [s.a[0], s.a[1], s.b[0], s.b[1]]).collect();
    Ok(v.into_pyarray(py).reshape([2, 3, 2, 2])?.into_any())
}

/// (capsule axis distance between the limbs' rods in one plane — inf when the limbs lie in
/// different planes —, the paper's eq. 22 measure |A4B2|) at a point, mm.
#[pyfunction]
fn interference(design: &PyDesign, x_P: f64, y_P: f64) -> PyResult<(f64, f64)> {
    let d = &design.inner;
    let q = local_configuration(d, x_P, y_P)?;
    Ok((interference_distance(d, &q), eq22_distance(d, &q)))
}

// ---------------------------------------------------------------------------------------------
// Workspace and global indices

/// Grid search: (reason (ny, nx) uint32, {field: (ny, nx) float64}) with the map fields named
/// in `fields` (names of `MAP_FIELDS`; None: all of them); NaN where a node is infeasible.
#[pyfunction]
#[pyo3(signature = (design, grid, fields=None, norm="spectral", path="rows"))]
fn workspace_map<'py>(
    py: Python<'py>,
    design: &PyDesign,
    grid: &PyGrid,
    fields: Option<Vec<String>>,
    norm: &str,
    path: &str,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyDict>)> {
    let (d, g) = (design.inner, grid.inner);
    g.check_map_size()?;
    let (n, p) = (norm_arg(norm)?, path_arg(path)?);
    let wanted: Vec<usize> = match fields {
        None => all_fields(),
        Some(names) => {
            let mut ks = Vec::with_capacity(names.len());
            for name in &names {
                let k = MAP_FIELDS.iter().position(|f| f == name).ok_or_else(|| {
                    PyValueError::new_err(format!(
                        "fields: unknown field {name:?}; the fields are {}",
                        MAP_FIELDS.join(", ")
                    ))
                })?;
                if !ks.contains(&k) {
                    ks.push(k);
                }
            }
            ks
        }
    };
    // Every output allocated once, by NumPy (a refused allocation is a MemoryError), and filled
    // in place by the workers.
    let shape = [g.ny, g.nx];
    let bytes = map_bytes(g.len(), wanted.len());
    let reason = empty::<u32>(py, &shape, map_what(&g, wanted.len()), bytes)?;
    let maps: Vec<_> =
        wanted.iter().map(|_| empty::<f64>(py, &shape, map_what(&g, wanted.len()), bytes)).collect::<PyResult<_>>()?;
    {
        let mut r = reason.readwrite();
        let mut w: Vec<_> = maps.iter().map(|m| m.readwrite()).collect();
        let mut views: Vec<&mut [f64]> =
            w.iter_mut().map(|m| m.as_slice_mut().expect("a fresh C-contiguous array")).collect();
        let rs = r.as_slice_mut().expect("a fresh C-contiguous array");
        interruptible_result(py, |cancel| search_into(&d, &g, &wanted, n, p, rs, &mut views, cancel))?;
    }
    let out = PyDict::new(py);
    for (&k, m) in wanted.iter().zip(maps) {
        out.set_item(MAP_FIELDS[k], m)?;
    }
    Ok((reason.into_any(), out))
}

/// The global indices (eqs. 35–37) and workspace figures of a grid, as a dict.
#[pyfunction]
#[pyo3(signature = (design, grid, norm="spectral", path="rows"))]
fn global_indices_of<'py>(
    py: Python<'py>,
    design: &PyDesign,
    grid: &PyGrid,
    norm: &str,
    path: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let (d, g) = (design.inner, grid.inner);
    let (n, p) = (norm_arg(norm)?, path_arg(path)?);
    let gi = interruptible_result(py, |cancel| global_indices(&d, &g, n, p, cancel))?;
    let out = PyDict::new(py);
    out.set_item("poses", gi.poses)?;
    out.set_item("area_mm2", gi.area)?;
    out.set_item("GEC", gi.gec)?;
    out.set_item("GEP", gi.gep)?;
    out.set_item("GER", gi.ger)?;
    out.set_item("mean_LCI", gi.mean_lci)?;
    out.set_item("mean_LECI", gi.mean_leci)?;
    out.set_item("LCI_range", gi.lci_range)?;
    out.set_item("LECI_range", gi.leci_range)?;
    out.set_item("LECI_best_y", gi.leci_best_y)?;
    out.set_item("y_range", gi.y_range)?;
    out.set_item("x_range", gi.x_range)?;
    Ok(out)
}

/// The continuous workspace for 0 < y_P ≤ y_max: ((y_min, y_max), area mm²), or None.
#[pyfunction]
#[pyo3(signature = (design, y_max=None))]
fn exact_workspace_of(py: Python<'_>, design: &PyDesign, y_max: Option<f64>) -> PyResult<Option<((f64, f64), f64)>> {
    if let Some(y) = y_max {
        if !(finite("y_max", y)? > 0.0) {
            return Err(Error::invalid("y_max", y, "must be > 0 mm").into());
        }
    }
    let d = design.inner;
    Ok(py.detach(|| exact_workspace(&d, y_max))?.map(|w| ((w.y_range[0], w.y_range[1]), w.area)))
}

/// The names of the bits set in a reason code.
#[pyfunction]
fn reason_names(code: u32) -> Vec<&'static str> {
    Reason(code).names()
}

/// A sentence per bit set in a reason code.
#[pyfunction]
fn reason_text(code: u32) -> String {
    Reason(code).describe()
}

/// The bits of the reason codes by name.
fn reason_bits<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (r, n) in Reason::ALL {
        d.set_item(n, r.0)?;
    }
    Ok(d)
}

// ---------------------------------------------------------------------------------------------
// Screw algebra

/// An (N, 6) float64 array of screws [s; s₀] (N may be 0), copied into Rust.
fn screw_rows(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<crate::screw::Screw>> {
    let arr = obj
        .cast::<PyArray2<f64>>()
        .map_err(|_| PyTypeError::new_err(format!("{name} must be a float64 ndarray of shape (N, 6)")))?;
    let ro = arr.readonly();
    let shape = ro.shape();
    if shape[1] != 6 {
        return Err(PyValueError::new_err(format!("{name} must have shape (N, 6), got {shape:?}")));
    }
    let a = ro.as_array();
    let rows: Vec<crate::screw::Screw> = (0..shape[0]).map(|i| std::array::from_fn(|j| a[[i, j]])).collect();
    crate::screw::check_screws(name, &rows)?;
    Ok(rows)
}

fn screw_systems(name: &str, objs: &Bound<'_, PyAny>) -> PyResult<Vec<Vec<crate::screw::Screw>>> {
    objs.try_iter()?.enumerate().map(|(i, o)| screw_rows(&format!("{name}[{i}]"), &o?)).collect()
}

fn screw_array<'py>(py: Python<'py>, rows: &[crate::screw::Screw]) -> Bound<'py, PyArray2<f64>> {
    rows.concat().into_pyarray(py).reshape([rows.len(), 6]).expect("rows x 6")
}

fn kind_arg(kind: &str) -> PyResult<crate::screw::Kind> {
    match kind {
        "twist" => Ok(crate::screw::Kind::Twist),
        "wrench" => Ok(crate::screw::Kind::Wrench),
        _ => Err(PyValueError::new_err(format!("kind = {kind:?}: must be \"twist\" or \"wrench\""))),
    }
}

/// The matrix of reciprocal products a_i ∘ b_j = s_a · s0_b + s_b · s0_a, shape (N, M).
#[pyfunction]
fn screw_reciprocal_products<'py>(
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
fn screw_span<'py>(py: Python<'py>, screws: &Bound<'py, PyAny>, tol: f64) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let tol = crate::screw::check_tol(tol)?;
    Ok(screw_array(py, &crate::screw::span(&screw_rows("screws", screws)?, tol)))
}

/// The dimension of the span of the screws.
#[pyfunction]
#[pyo3(signature = (screws, tol=crate::screw::DEFAULT_TOL))]
fn screw_rank(screws: &Bound<'_, PyAny>, tol: f64) -> PyResult<usize> {
    let tol = crate::screw::check_tol(tol)?;
    Ok(crate::screw::rank(&screw_rows("screws", screws)?, tol))
}

/// An orthonormal basis (6 − r, 6) of the reciprocal system of the screws.
#[pyfunction]
#[pyo3(signature = (screws, tol=crate::screw::DEFAULT_TOL))]
fn screw_reciprocal<'py>(py: Python<'py>, screws: &Bound<'py, PyAny>, tol: f64) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let tol = crate::screw::check_tol(tol)?;
    Ok(screw_array(py, &crate::screw::reciprocal(&screw_rows("screws", screws)?, tol)))
}

/// An orthonormal basis of the intersection of screw systems (a sequence of (N_i, 6) arrays).
#[pyfunction]
#[pyo3(signature = (systems, tol=crate::screw::DEFAULT_TOL))]
fn screw_intersection<'py>(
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
fn screw_union<'py>(py: Python<'py>, systems: &Bound<'py, PyAny>, tol: f64) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let tol = crate::screw::check_tol(tol)?;
    Ok(screw_array(py, &crate::screw::union(&screw_systems("systems", systems)?, tol)))
}

/// "3 couples + 1 force along Z" (kind "wrench") or "2 translations along X, Y" (kind "twist").
#[pyfunction]
#[pyo3(signature = (screws, kind, tol=crate::screw::DEFAULT_TOL))]
fn screw_describe(screws: &Bound<'_, PyAny>, kind: &str, tol: f64) -> PyResult<String> {
    let (tol, kind) = (crate::screw::check_tol(tol)?, kind_arg(kind)?);
    Ok(crate::screw::describe(&screw_rows("screws", screws)?, kind, tol))
}

/// The motion type of a twist system: ["Tx", "Ty", "Rz"].
#[pyfunction]
#[pyo3(signature = (twists, tol=crate::screw::DEFAULT_TOL))]
fn screw_motion_labels(twists: &Bound<'_, PyAny>, tol: f64) -> PyResult<Vec<String>> {
    let tol = crate::screw::check_tol(tol)?;
    Ok(crate::screw::motion_labels(&screw_rows("twists", twists)?, tol))
}

/// The dimension of the joint-rate null space of the loop closure of limbs (one (g_i, 6) array
/// of joint twists per limb) between one base and one platform.
#[pyfunction]
#[pyo3(signature = (limbs, tol=crate::screw::DEFAULT_TOL))]
fn screw_loop_mobility(limbs: &Bound<'_, PyAny>, tol: f64) -> PyResult<usize> {
    let tol = crate::screw::check_tol(tol)?;
    Ok(crate::screw::loop_mobility(&screw_systems("limbs", limbs)?, tol))
}

// ---------------------------------------------------------------------------------------------
// Monte-Carlo

/// A float64, C-contiguous (N, 7) array of finite numbers, copied into Rust (rust-numpy #497).
fn sevens(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vec<[f64; 7]>> {
    let arr = obj
        .cast::<PyArray2<f64>>()
        .map_err(|_| PyTypeError::new_err(format!("{name} must be a float64 ndarray of shape (N, 7)")))?;
    let ro = arr.readonly();
    let shape = ro.shape();
    if shape[1] != 7 {
        return Err(PyValueError::new_err(format!("{name} must have shape (N, 7), got {shape:?}")));
    }
    if !ro.is_c_contiguous() {
        return Err(PyTypeError::new_err(format!("{name} must be C-contiguous")));
    }
    let flat = ro.as_slice().map_err(|_| PyTypeError::new_err(format!("{name} must be C-contiguous")))?;
    if let Some(k) = flat.iter().position(|v| !v.is_finite()) {
        return Err(PyValueError::new_err(format!("{name}[{}, {}] = {}: must be finite", k / 7, k % 7, flat[k])));
    }
    Ok(flat.chunks_exact(7).map(|c| std::array::from_fn(|j| c[j])).collect())
}

/// (x_P, y_P, reason) per sample of [`fk_perturbed`].
type PerturbedPoses<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<u32>>);

/// The exact FK (eqs. 17–18) of perturbed mechanisms: row k moves the sliders to
/// joints[k] + perturbations[k, 0:2] and the lengths L2..L6 by perturbations[k, 2:7] (the
/// sources of eq. 39). Returns (x_P, y_P, reason); NaN and NO_ASSEMBLY where a sample does not
/// assemble. Joint limits do not apply. Releases the GIL.
#[pyfunction]
#[pyo3(signature = (design, joints, perturbations, mode="up"))]
fn fk_perturbed<'py>(
    py: Python<'py>,
    design: &PyDesign,
    joints: &Bound<'py, PyAny>,
    perturbations: &Bound<'py, PyAny>,
    mode: &str,
) -> PyResult<PerturbedPoses<'py>> {
    let d = design.inner;
    let m = mode_arg(mode)?;
    let q = pairs("joints", joints)?;
    let e = sevens("perturbations", perturbations)?;
    if e.len() != q.len() {
        return Err(PyValueError::new_err(format!(
            "perturbations has {} rows but joints has {}: give one perturbation per joint pair",
            e.len(),
            q.len()
        )));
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

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // rust-numpy loads NumPy's C API and its borrow checker on first use and panics if that
    // fails; the first use could be a call that a pending Ctrl-C interrupts. Load both now.
    numpy::PyArray1::<f64>::zeros(m.py(), 1, false).readwrite();
    m.add_class::<PyDesign>()?;
    m.add_class::<PyGrid>()?;
    m.add_function(wrap_pyfunction!(_design_from_dict, m)?)?;
    m.add_function(wrap_pyfunction!(ik, m)?)?;
    m.add_class::<IKSolution>()?;
    m.add_class::<FKSolution>()?;
    m.add_function(wrap_pyfunction!(ik_batch, m)?)?;
    m.add_function(wrap_pyfunction!(fk, m)?)?;
    m.add_function(wrap_pyfunction!(fk_batch, m)?)?;
    m.add_function(wrap_pyfunction!(jacobians, m)?)?;
    m.add_function(wrap_pyfunction!(singularity, m)?)?;
    m.add_function(wrap_pyfunction!(classify_singularity, m)?)?;
    m.add_function(wrap_pyfunction!(local_condition_index, m)?)?;
    m.add_function(wrap_pyfunction!(lci_closed_form, m)?)?;
    m.add_function(wrap_pyfunction!(error_jacobian_at, m)?)?;
    m.add_function(wrap_pyfunction!(error_indices_at, m)?)?;
    m.add_function(wrap_pyfunction!(error_model, m)?)?;
    m.add_function(wrap_pyfunction!(rod_segments, m)?)?;
    m.add_function(wrap_pyfunction!(interference, m)?)?;
    m.add_function(wrap_pyfunction!(workspace_map, m)?)?;
    m.add_function(wrap_pyfunction!(global_indices_of, m)?)?;
    m.add_function(wrap_pyfunction!(exact_workspace_of, m)?)?;
    m.add_function(wrap_pyfunction!(reason_names, m)?)?;
    m.add_function(wrap_pyfunction!(reason_text, m)?)?;
    // Monte-Carlo
    m.add_function(wrap_pyfunction!(fk_perturbed, m)?)?;
    m.add("REASON_BITS", reason_bits(m.py())?)?;
    m.add("MAP_FIELDS", MAP_FIELDS.to_vec())?;
    m.add("ERROR_SOURCES", crate::indices::ERROR_SOURCES.to_vec())?;
    // Screw algebra
    m.add_function(wrap_pyfunction!(screw_reciprocal_products, m)?)?;
    m.add_function(wrap_pyfunction!(screw_span, m)?)?;
    m.add_function(wrap_pyfunction!(screw_rank, m)?)?;
    m.add_function(wrap_pyfunction!(screw_reciprocal, m)?)?;
    m.add_function(wrap_pyfunction!(screw_intersection, m)?)?;
    m.add_function(wrap_pyfunction!(screw_union, m)?)?;
    m.add_function(wrap_pyfunction!(screw_describe, m)?)?;
    m.add_function(wrap_pyfunction!(screw_motion_labels, m)?)?;
    m.add_function(wrap_pyfunction!(screw_loop_mobility, m)?)?;
    m.add("SCREW_TOL", crate::screw::DEFAULT_TOL)?;
    mechanism::register(m)?;
    batch::register(m)?;
    Ok(())
}
