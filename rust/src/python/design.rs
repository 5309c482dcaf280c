//! The `Design` and `Grid` classes: frozen wrappers of the core's validated types.

use super::args::{Plane, Real};
use crate::design::Design;
use crate::error::Error;
use crate::grid::Grid;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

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
                    return Err(Error::WrongType(format!("Design has no parameter {key:?}")).into());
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
pub(crate) fn _design_from_dict<'py>(cls: &Bound<'py, PyAny>, d: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyAny>> {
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
