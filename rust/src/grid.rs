//! A rectangular grid of platform positions: nodes at anchor + k·step inside closed bounds.
//!
//! The anchor makes half-integer grids expressible: the paper's global indices use x_P on
//! 22.5, 23.5, …, 172.5 (anchor 0.5) and y_P on integers (ERRATA, grid of the global indices).

use crate::design::fmt_range;
use crate::error::{coordinate, finite, num, sci, Error, Result};

/// The largest grid a map call accepts (nodes).
pub const MAX_MAP_NODES: u64 = 200_000_000;

/// The most nodes a reduction over every node (the node path) accepts: 10¹², some ten minutes of
/// work on a few cores. The row path, one evaluation per row, has only the per-axis cap.
pub const MAX_REDUCTION_NODES: u64 = 1_000_000_000_000;

/// The most nodes along one axis.
pub const MAX_AXIS_NODES: u64 = 100_000_000;

/// A grid of nodes (x_i, y_j), i < nx, j < ny, stored row-major by y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Node spacing along X and Y (mm).
    pub step: f64,
    /// Anchor of the X nodes: every x is `x_anchor + k·step` for an integer k.
    pub x_anchor: f64,
    /// Anchor of the Y nodes.
    pub y_anchor: f64,
    /// Index k of the first X node.
    pub kx0: i64,
    /// Index k of the first Y node.
    pub ky0: i64,
    /// Number of X nodes.
    pub nx: usize,
    /// Number of Y nodes.
    pub ny: usize,
}

impl Grid {
    /// The nodes anchored at `anchor` with spacing `step` inside `x_range` × `y_range`
    /// (inclusive; a node within 1e-9 step of a bound counts as on it).
    pub fn new(x_range: [f64; 2], y_range: [f64; 2], step: f64, anchor: [f64; 2]) -> Result<Grid> {
        if !(finite("step", step)? > 0.0) {
            return Err(Error::invalid("step", step, "must be > 0 mm"));
        }
        coordinate("x_anchor", anchor[0])?;
        coordinate("y_anchor", anchor[1])?;
        let (kx0, nx) = axis("x_range", x_range, step, finite("x_anchor", anchor[0])?)?;
        let (ky0, ny) = axis("y_range", y_range, step, finite("y_anchor", anchor[1])?)?;
        Ok(Grid { step, x_anchor: anchor[0], y_anchor: anchor[1], kx0, ky0, nx, ny })
    }

    /// The grid of the paper's global indices: 1 mm, x_P ∈ {22.5, …, 172.5}, y_P ∈ {0, …, 95}.
    pub fn paper() -> Grid {
        Grid::new([22.5, 172.5], [0.0, 95.0], 1.0, [0.5, 0.0]).expect("the paper's grid is valid")
    }

    /// X of node column i.
    #[inline]
    pub fn x(&self, i: usize) -> f64 {
        self.x_anchor + (self.kx0 + i as i64) as f64 * self.step
    }

    /// Y of node row j.
    #[inline]
    pub fn y(&self, j: usize) -> f64 {
        self.y_anchor + (self.ky0 + j as i64) as f64 * self.step
    }

    /// Number of nodes.
    pub fn len(&self) -> u64 {
        self.nx as u64 * self.ny as u64
    }

    /// Never true: a grid has at least one node.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Refuses grids too large to hold as maps.
    pub fn check_map_size(&self) -> Result<()> {
        if self.len() > MAX_MAP_NODES {
            return Err(Error::invalid(
                "grid",
                format!("{} x {} nodes", self.nx, self.ny),
                format!("a map holds at most {MAX_MAP_NODES} nodes; use a coarser step or the global reduction"),
            ));
        }
        Ok(())
    }

    /// Refuses grids whose every-node reduction would run for hours.
    pub fn check_reduction_size(&self) -> Result<()> {
        if self.len() > MAX_REDUCTION_NODES {
            return Err(Error::invalid(
                "grid",
                format!("{} x {} nodes", self.nx, self.ny),
                format!(
                    "{} nodes: a reduction over every node takes at most {} (hours of work beyond); use a \
                     coarser step, or path=\"rows\", which evaluates each row once",
                    num(self.len() as f64),
                    num(MAX_REDUCTION_NODES as f64)
                ),
            ));
        }
        Ok(())
    }
}

fn axis(name: &str, r: [f64; 2], step: f64, anchor: f64) -> Result<(i64, usize)> {
    let shown = fmt_range(r);
    if !(r[0].is_finite() && r[1].is_finite()) {
        return Err(Error::invalid(name, shown, "ends must be finite numbers"));
    }
    coordinate(name, r[0]).and(coordinate(name, r[1]))?;
    if r[0] > r[1] {
        return Err(Error::invalid(name, shown, "must be ordered (low <= high)"));
    }
    let too_many = |n: f64| {
        let rule = format!(
            "has {} nodes of step {} mm; at most {} per axis: use a coarser step",
            num(n),
            num(step),
            sci(MAX_AXIS_NODES as f64)
        );
        Error::invalid(name, &shown, rule)
    };
    let span = (r[1] - r[0]) / step;
    if !(span < MAX_AXIS_NODES as f64) {
        return Err(too_many(span.floor() + 1.0));
    }
    let k0 = ((r[0] - anchor) / step - 1e-9).ceil();
    let k1 = ((r[1] - anchor) / step + 1e-9).floor();
    // Node k sits at anchor + k·step; beyond 2^53 steps from the anchor k is no longer exact.
    if !(k0.abs().max(k1.abs()) <= 1e15) {
        let rule = format!(
            "lies {} steps of {} mm from the anchor {}; the nodes must lie within 1e15 steps of it: an anchor near the range",
            num(k0.abs().max(k1.abs())),
            num(step),
            num(anchor)
        );
        return Err(Error::invalid(name, shown, rule));
    }
    let n = k1 - k0 + 1.0;
    if !(n >= 1.0) {
        return Err(Error::invalid(
            name,
            shown,
            format!("holds no node of step {} mm anchored at {} (empty grid)", num(step), num(anchor)),
        ));
    }
    if n > MAX_AXIS_NODES as f64 {
        return Err(too_many(n));
    }
    Ok((k0 as i64, n as usize))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_grid_nodes() {
        let g = Grid::paper();
        assert_eq!((g.nx, g.ny), (151, 96));
        assert_eq!((g.x(0), g.x(150), g.y(95)), (22.5, 172.5, 95.0));
    }

    #[test]
    fn empty_and_bad_grids_are_refused() {
        assert!(Grid::new([0.2, 0.3], [0.0, 1.0], 1.0, [0.0, 0.0]).unwrap_err().to_string().contains("empty"));
        assert!(Grid::new([0.0, 1.0], [0.0, 1.0], 0.0, [0.0, 0.0]).unwrap_err().to_string().starts_with("step"));
        assert!(Grid::new([1.0, 0.0], [0.0, 1.0], 1.0, [0.0, 0.0]).is_err());
    }
}
