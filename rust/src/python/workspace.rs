//! The workspace: maps of a grid, the global indices, the exact workspace, and the rods'
//! interference at a pose.

use super::args::{empty, local_configuration, point, pose, unreachable};
use super::design::{PyDesign, PyGrid};
use super::interrupt::interruptible_result;
use crate::constraints::{eq22_distance, interference_distance, rods};
use crate::error::Error;
use crate::indices::Norm;
use crate::kinematics::solve_ik;
use crate::workspace::{
    all_fields, exact_workspace, global_indices, map_bytes, map_what, search_into, Path, MAP_FIELDS,
};
use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The rods that can interfere, as an array (2 limbs, 3 rods, 2 ends, xy) at a point.
#[pyfunction]
pub(crate) fn rod_segments<'py>(py: Python<'py>, design: &PyDesign, x_P: f64, y_P: f64) -> PyResult<Bound<'py, PyAny>> {
    let d = &design.inner;
    // At the point itself, not at (0, y_P): the rods' coordinates depend on x_P. Joint limits do
    // not apply; only a height a limb cannot reach is refused.
    let (x, y) = point(x_P, y_P)?;
    let (q, reach) = solve_ik(d, x, y);
    if !reach.is_ok() {
        return Err(unreachable(pose(x, y), reach));
    }
    let r = rods(d, &q);
    let v: Vec<f64> = r.iter().flatten().flat_map(|s| [s.a[0], s.a[1], s.b[0], s.b[1]]).collect();
    Ok(v.into_pyarray(py).reshape([2, 3, 2, 2])?.into_any())
}

/// (capsule axis distance between the limbs' rods in one plane — inf when the limbs lie in
/// different planes —, the paper's eq. 22 measure |A4B2|) at a point, mm.
#[pyfunction]
pub(crate) fn interference(design: &PyDesign, x_P: f64, y_P: f64) -> PyResult<(f64, f64)> {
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
pub(crate) fn workspace_map<'py>(
    py: Python<'py>,
    design: &PyDesign,
    grid: &PyGrid,
    fields: Option<Vec<String>>,
    norm: &str,
    path: &str,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyDict>)> {
    let (d, g) = (design.inner, grid.inner);
    g.check_map_size()?;
    let (n, p) = (norm.parse::<Norm>()?, path.parse::<Path>()?);
    let wanted: Vec<usize> = match fields {
        None => all_fields(),
        Some(names) => {
            let mut ks = Vec::with_capacity(names.len());
            for name in &names {
                let k = MAP_FIELDS.iter().position(|f| f == name).ok_or_else(|| {
                    Error::BadArgument(format!(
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
pub(crate) fn global_indices_of<'py>(
    py: Python<'py>,
    design: &PyDesign,
    grid: &PyGrid,
    norm: &str,
    path: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let (d, g) = (design.inner, grid.inner);
    let (n, p) = (norm.parse::<Norm>()?, path.parse::<Path>()?);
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
pub(crate) fn exact_workspace_of(
    py: Python<'_>,
    design: &PyDesign,
    y_max: Option<f64>,
) -> PyResult<Option<((f64, f64), f64)>> {
    let d = design.inner;
    Ok(py.detach(|| exact_workspace(&d, y_max))?.map(|w| ((w.y_range[0], w.y_range[1]), w.area)))
}

/// Adds the names of the map fields to `_core`.
pub(super) fn constants(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("MAP_FIELDS", MAP_FIELDS.to_vec())
}
