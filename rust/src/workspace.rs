//! The reachable workspace by grid search (Sec. IV-B) with the local indices on it, and the
//! global indices of eqs. 35–37 as streaming reductions.
//!
//! Two paths compute the same thing. The plain per-node path ([`Path::Nodes`]) solves and checks
//! every node on its own; it is the oracle in the tests. The row path ([`Path::Rows`]) uses the
//! mechanism's structure: at fixed y_P the 2-PPa moves rigidly with x_P (x_A5 = x_P − L3 − L6 − c₁,
//! x_B5 = x_P + L5 + L6 + c₂, every rod translates with it), so the angles, the base gap, the
//! order, the interference distance and every local index depend on y_P only, and only the two
//! stroke limits depend on x_P. A row is then one evaluation plus an interval of nodes.

use crate::cancel::Cancel;
use crate::constraints::{height_interference, height_placement, strokes};
use crate::design::Design;
use crate::error::{Error, Result};
use crate::grid::Grid;
use crate::indices::{lci, ErrorIndices, Norm};
use crate::kinematics::{rod_run, sliders, solve_ik};
use crate::reason::Reason;
use crate::simd::multiversion;
use crate::singularity::classify;
use rayon::prelude::*;

/// How a grid is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Path {
    /// One evaluation per row plus the stroke interval (uses the translation structure).
    #[default]
    Rows,
    /// Every node on its own (the oracle).
    Nodes,
}

impl std::str::FromStr for Path {
    type Err = Error;

    /// `"rows"` or `"nodes"`, as the `path` argument spells them.
    fn from_str(path: &str) -> Result<Self> {
        match path {
            "rows" => Ok(Path::Rows),
            "nodes" => Ok(Path::Nodes),
            _ => Err(Error::invalid("path", format!("{path:?}"), "must be \"rows\" or \"nodes\"")),
        }
    }
}

/// The names of the per-node map fields, in [`WorkspaceMap::fields`] order.
pub const MAP_FIELDS: [&str; 13] = [
    "x_A5", "x_B5", "theta1", "theta2", "LCI", "LECI", "LEC_Tx", "LEC_Ty", "LEP_Tx", "LEP_Ty", "LER_TxTy", "LER_TyTx",
    "margin",
];

/// Number of fields that are joint values (the rest are local indices).
pub const JOINT_FIELDS: usize = 4;

/// Per-node results of a grid search, row-major (ny × nx), NaN where a node is infeasible.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkspaceMap {
    /// The grid searched.
    pub grid: Grid,
    /// Reason bits per node (0 = in the workspace).
    pub reason: Vec<u32>,
    /// The names of the fields held, from [`MAP_FIELDS`].
    pub names: Vec<&'static str>,
    /// One array per name of `names`.
    pub fields: Vec<Vec<f64>>,
}

/// Everything of a row of the grid that does not depend on x_P.
#[derive(Debug, Clone, Copy)]
struct Row {
    c1: f64,
    c2: f64,
    theta1: f64,
    theta2: f64,
    /// Reason bits that hold for the whole row (all but the strokes).
    reason: Reason,
    /// LCI and the error indices at this height (NaN unless `reason` is OK and they were asked).
    lci: f64,
    err: ErrorIndices,
}

impl Row {
    /// The row at height y: the pose translated to x_P = 0 (any x would do), with the same
    /// constraint functions as every per-pose path (`constraints::check_ik`), so that all paths
    /// agree on every node, exact ties included. With `indices`, LCI and the error indices.
    fn at(d: &Design, y: f64, norm: Norm, indices: bool) -> Row {
        let mut row = Row::lane(d, y, norm, indices);
        row.add_interference(d, y);
        row
    }

    /// [`Row::at`] but the rod interference, as straight-line code: every value is computed and
    /// the NaN selected, so that a loop over rows runs on the vector units ([`rows_block`]).
    #[inline(always)]
    fn lane(d: &Design, y: f64, norm: Norm, indices: bool) -> Row {
        let (q, reach) = solve_ik(d, 0.0, y);
        // The same c₁, c₂ as solve_ik computes, so that `strokes` reproduces its sliders exactly.
        let (c1, c2) = (rod_run(d.l2, y), rod_run(d.l4, y));
        let reason = if reach.is_ok() { height_placement(d, c1, c2, q.theta1, q.theta2) } else { reach };
        let keep = reason.is_ok() && indices;
        let (l, e) = (lci(d, &q), ErrorIndices::at(d, &q, norm));
        Row {
            c1,
            c2,
            theta1: q.theta1,
            theta2: q.theta2,
            reason,
            lci: if keep { l } else { f64::NAN },
            err: if keep { e } else { NAN_ERR },
        }
    }

    /// Adds the rod interference of a design whose limbs share a plane (segment distances: not
    /// straight-line code, so kept out of [`Row::lane`]).
    fn add_interference(&mut self, d: &Design, y: f64) {
        if d.limbs_coplanar() && self.reachable() {
            let bits = height_interference(d, y);
            if !bits.is_ok() {
                self.reason |= bits;
                (self.lci, self.err) = (f64::NAN, NAN_ERR);
            }
        }
    }

    fn reachable(&self) -> bool {
        !(self.reason.contains(Reason::REACH_A) || self.reason.contains(Reason::REACH_B))
    }

    /// The stroke bits at x (the only x-dependent constraints).
    #[inline(always)]
    fn strokes(&self, d: &Design, x: f64) -> Reason {
        let (xa, xb) = sliders(d, x, self.c1, self.c2);
        strokes(d, xa, xb)
    }

    /// The value of map field `k` at this height (k ≥ 2; the sliders depend on x).
    fn value(&self, d: &Design, k: usize) -> f64 {
        let e = &self.err;
        match k {
            2 => self.theta1,
            3 => self.theta2,
            4 => self.lci,
            5 => e.leci,
            6 | 7 => e.lec[k - 6],
            8 | 9 => e.lep[k - 8],
            10 | 11 => e.ler[k - 10],
            _ => classify(d.l2, d.l4, self.theta1, self.theta2, 0.0).margin,
        }
    }

    /// The x_P interval [lo, hi] where both strokes hold, in closed form (empty when !(lo <= hi)):
    /// x_A5 ∈ [a0, a1] ⇔ x_P ∈ [a0 + L3 + L6 + c₁, a1 + …]; likewise for x_B5.
    #[inline(always)]
    fn x_span(&self, d: &Design) -> (f64, f64) {
        let ka = d.l3 + d.l6 + self.c1;
        let kb = d.l5 + d.l6 + self.c2;
        ((d.x_a5_range[0] + ka).max(d.x_b5_range[0] - kb), (d.x_a5_range[1] + ka).min(d.x_b5_range[1] - kb))
    }

    /// The grid columns [lo, hi) that [`Row::x_span`] covers, as floats: an estimate that the
    /// node predicate then settles (so a product by 1/step, not a division, is near enough).
    #[inline(always)]
    fn column_estimate(&self, d: &Design, g: &Grid) -> (f64, f64) {
        let (xlo, xhi) = self.x_span(d);
        let (x0, n, per_step) = (g.x_anchor + g.kx0 as f64 * g.step, g.nx as f64, 1.0 / g.step);
        let lo = ((xlo - x0) * per_step).ceil().clamp(0.0, n);
        (lo, (((xhi - x0) * per_step).floor() + 1.0).clamp(0.0, n).max(lo))
    }

    /// [`Row::stroke_columns`] as straight-line code for the vector loop of [`rows_block`]: the
    /// estimate of [`Row::column_estimate`] and whether the node predicate confirms it as it
    /// stands (lo and hi − 1 inside, lo − 1 and hi outside), in which case `stroke_columns` would
    /// return it unchanged. Rows it does not confirm go the scalar way.
    #[inline(always)]
    fn interval_lanes(&self, d: &Design, g: &Grid) -> (f64, f64, bool) {
        let (xlo, xhi) = self.x_span(d);
        let (lo, hi) = self.column_estimate(d, g);
        let (k0, n) = (g.kx0 as f64, g.nx as f64);
        // g.x(i) for a float index i (exact: kx0 + i < 2⁵³).
        let ok = |i: f64| self.strokes(d, g.x_anchor + (k0 + i) * g.step).is_ok();
        let left_out = lo == 0.0 || !ok(lo - 1.0);
        let right_out = hi == n || !ok(hi);
        let settled = if lo < hi { left_out & right_out & ok(lo) & ok(hi - 1.0) } else { left_out & right_out };
        if xlo <= xhi {
            (lo, hi, settled)
        } else {
            (0.0, 0.0, true)
        }
    }

    /// The columns [lo, hi) of the grid whose nodes satisfy both strokes: an interval, because
    /// both sliders move monotonically with x_P. Estimated in closed form ([`Row::column_estimate`]), then settled with the
    /// very predicate the per-node path uses, so that both paths count the same nodes.
    fn stroke_columns(&self, d: &Design, g: &Grid) -> (usize, usize) {
        let ok = |i: usize| self.strokes(d, g.x(i)).is_ok();
        let (xlo, xhi) = self.x_span(d);
        if !(xlo <= xhi) {
            return (0, 0);
        }
        let (lo_est, hi_est) = self.column_estimate(d, g);
        let (mut lo, mut hi) = (lo_est as usize, hi_est as usize);
        while lo > 0 && ok(lo - 1) {
            lo -= 1;
        }
        while lo < hi && !ok(lo) {
            lo += 1;
        }
        if lo == hi {
            // The estimate may have missed a one-node interval just past it.
            if lo < g.nx && ok(lo) {
                hi = lo + 1;
            } else {
                return (lo, lo);
            }
        }
        while hi < g.nx && ok(hi) {
            hi += 1;
        }
        while hi > lo && !ok(hi - 1) {
            hi -= 1;
        }
        (lo, hi)
    }
}

const NAN_ERR: ErrorIndices =
    ErrorIndices { leci: f64::NAN, lec: [f64::NAN; 2], lep: [f64::NAN; 2], ler: [f64::NAN; 2] };

multiversion! {
    /// The reason code of every node of a row: the row's bits, and the strokes where both limbs
    /// reach (strokes are undefined where a limb cannot reach). One straight-line loop.
    fn row_reasons(d: &Design, g: &Grid, row: &Row, out: &mut [u32]) {
        let strokes_apply = row.reachable();
        let base = (g.kx0 as f64, row.reason.0);
        for (i, r) in out.iter_mut().enumerate() {
            // g.x(i), written so that it vectorises: kx0 + i < 2⁵³ is exact in f64 either way.
            let x = g.x_anchor + (base.0 + i as f64) * g.step;
            let s = if strokes_apply { row.strokes(d, x).0 } else { 0 };
            *r = base.1 | s;
        }
    }
}

/// [`BLOCK_ROWS`] rows as a struct of arrays: what [`rows_block`] fills on the vector units.
/// `f` holds c₁, c₂, θ1, θ2, LCI, the seven error indices, then the stroke columns [lo, hi) as
/// estimated and checked by [`Row::interval_lanes`], which `settled` says hold.
struct RowBlock {
    f: [[f64; BLOCK_ROWS]; 14],
    reason: [u32; BLOCK_ROWS],
    settled: [u32; BLOCK_ROWS],
}

impl RowBlock {
    fn row(&self, k: usize) -> Row {
        let f = |i: usize| self.f[i][k];
        Row {
            c1: f(0),
            c2: f(1),
            theta1: f(2),
            theta2: f(3),
            reason: Reason(self.reason[k]),
            lci: f(4),
            err: ErrorIndices { leci: f(5), lec: [f(6), f(7)], lep: [f(8), f(9)], ler: [f(10), f(11)] },
        }
    }
}

multiversion! {
    /// Rows j0 … j0 + BLOCK_ROWS − 1 of the grid (some may lie past its last row) into `out`,
    /// one [`Row::lane`] each: the per-row work of the reductions (two square roots, two
    /// arctangents, the error Jacobian and its Gram matrix) across rows on the vector units.
    /// The rod interference is the caller's.
    fn rows_block(d: &Design, g: &Grid, j0: usize, norm: Norm, out: &mut RowBlock) {
        let k0 = (g.ky0 + j0 as i64) as f64;
        for k in 0..BLOCK_ROWS {
            // g.y(j0 + k), written so that it vectorises (exact: ky0 + j < 2⁵³).
            let r = Row::lane(d, g.y_anchor + (k0 + k as f64) * g.step, norm, true);
            let e = r.err;
            let (lo, hi, settled) = r.interval_lanes(d, g);
            let v = [r.c1, r.c2, r.theta1, r.theta2, r.lci, e.leci, e.lec[0], e.lec[1], e.lep[0], e.lep[1], e.ler[0], e.ler[1], lo, hi];
            for (f, x) in out.f.iter_mut().zip(v) {
                f[k] = x;
            }
            out.reason[k] = r.reason.0;
            out.settled[k] = settled as u32;
        }
    }
}

/// Columns per chunk of the per-node reduction: the chunk's slider offsets stay in L1 while
/// a block's rows run over them.
const CHUNK_COLS: usize = 1024;

multiversion! {
    /// The parts of the sliders that depend on x only, for columns i0, i0 + 1, …:
    /// a = x − L3 − L6 and b = x + L5 + L6, so that x_A5 = a − c₁ and x_B5 = b + c₂ round exactly
    /// as [`sliders`] does (same operations, same order).
    fn column_offsets(d: &Design, g: &Grid, i0: usize, a: &mut [f64], b: &mut [f64]) {
        let k0 = (g.kx0 + i0 as i64) as f64;
        for (i, (a, b)) in a.iter_mut().zip(b.iter_mut()).enumerate() {
            // g.x(i0 + i), written so that it vectorises (exact: kx0 + i < 2⁵³).
            let x = g.x_anchor + (k0 + i as f64) * g.step;
            (*a, *b) = (x - d.l3 - d.l6, x + d.l5 + d.l6);
        }
    }
}

/// Nodes per group of the per-node count: a row's first and last workspace nodes are found
/// inside the first and last groups that have any.
const GROUP: usize = 64;

multiversion! {
    /// The number of nodes with both strokes satisfied in each group of [`GROUP`] columns of one
    /// row's chunk (offsets `a`, `b` of [`column_offsets`]): a pure count, branch-free, so that the
    /// loop runs on the vector units.
    fn group_counts(d: &Design, a: &[f64], b: &[f64], c1: f64, c2: f64, out: &mut [u32]) {
        let [a0, a1] = d.x_a5_range;
        let [b0, b1] = d.x_b5_range;
        for (o, (ga, gb)) in out.iter_mut().zip(a.chunks(GROUP).zip(b.chunks(GROUP))) {
            let mut c = 0u32;
            for (a, b) in ga.iter().zip(gb.iter()) {
                let (xa, xb) = (a - c1, b + c2);
                c += ((xa >= a0) & (xa <= a1) & (xb >= b0) & (xb <= b1)) as u32;
            }
            *o = c;
        }
    }
}

/// One row of every output of [`search_into`]: its index, its reason codes and its field values.
type RowOut<'a> = (usize, &'a mut [u32], Vec<&'a mut [f64]>);

/// Every map field, in [`MAP_FIELDS`] order.
pub fn all_fields() -> Vec<usize> {
    (0..MAP_FIELDS.len()).collect()
}

/// The bytes a map of `fields` fields over `nodes` nodes takes (the float64 fields and the
/// uint32 reason codes).
pub fn map_bytes(nodes: u64, fields: usize) -> u64 {
    nodes * (8 * fields as u64 + 4)
}

/// What a map is, and what to do when it does not fit, for [`Error::OutOfMemory`].
pub fn map_what(g: &Grid, fields: usize) -> String {
    format!(
        "a workspace map of {} x {} nodes with {fields} field(s); use a coarser step, fewer fields, \
         or global_indices(), a streaming reduction that needs no per-node memory",
        g.ny, g.nx
    )
}

/// Searches the grid and fills the map fields `fields` (indices into [`MAP_FIELDS`], in any
/// order; the result holds them in that order). Refuses with [`Error::OutOfMemory`] a map the
/// allocator cannot hold, instead of aborting.
pub fn search(d: &Design, g: &Grid, fields: &[usize], norm: Norm, path: Path, cancel: &Cancel) -> Result<WorkspaceMap> {
    let n = g.len() as usize;
    let fields: Vec<usize> = fields.iter().copied().filter(|&k| k < MAP_FIELDS.len()).collect();
    let oom = || Error::OutOfMemory { what: map_what(g, fields.len()), bytes: map_bytes(g.len(), fields.len()) };
    let mut reason: Vec<u32> = Vec::new();
    reason.try_reserve_exact(n).map_err(|_| oom())?;
    // Zeroed allocations are fresh pages from the OS: the first write is the workers'.
    reason.resize(n, 0);
    let mut out = Vec::with_capacity(fields.len());
    for _ in &fields {
        let mut f: Vec<f64> = Vec::new();
        f.try_reserve_exact(n).map_err(|_| oom())?;
        f.resize(n, 0.0);
        out.push(f);
    }
    let mut views: Vec<&mut [f64]> = out.iter_mut().map(|f| f.as_mut_slice()).collect();
    search_into(d, g, &fields, norm, path, &mut reason, &mut views, cancel)?;
    Ok(WorkspaceMap { grid: *g, reason, names: fields.iter().map(|&k| MAP_FIELDS[k]).collect(), fields: out })
}

/// [`search`] into caller-provided outputs: `reason` and each of `out` (one per field of
/// `fields`) hold the grid's nodes row-major.
///
/// The maps are memory-bound (up to 13 float64 fields per node), so only the fields asked for are
/// written and every node is written once, inside the parallel loop over rows: the first touch
/// of each page happens on the rayon thread that fills it. The reason codes of both paths come
/// from one per-node loop over the row's stroke bits. The node path then writes every field node
/// by node; the row path writes a row's fields, constant but for the sliders, as slice fills over
/// the row's stroke interval.
///
/// Stops early with [`Error::Interrupted`] once `cancel` is set (read before each row).
///
/// # Panics
/// When an output's length is not the grid's node count, or `out` and `fields` differ in length.
#[allow(clippy::too_many_arguments)]
pub fn search_into(
    d: &Design,
    g: &Grid,
    fields: &[usize],
    norm: Norm,
    path: Path,
    reason: &mut [u32],
    out: &mut [&mut [f64]],
    cancel: &Cancel,
) -> Result<()> {
    let (nx, n) = (g.nx, g.len() as usize);
    assert!(reason.len() == n && out.len() == fields.len() && out.iter().all(|f| f.len() == n), "one value per node");
    let wants_local = fields.iter().any(|&k| k >= JOINT_FIELDS);
    // One row of every output, so that a row is filled in one fused pass.
    let mut field_rows: Vec<std::slice::ChunksMut<f64>> = out.iter_mut().map(|f| f.chunks_mut(nx)).collect();
    let rows: Vec<RowOut> = reason
        .chunks_mut(nx)
        .enumerate()
        .map(|(j, r)| (j, r, field_rows.iter_mut().map(|it| it.next().expect("one chunk per row")).collect()))
        .collect();
    rows.into_par_iter().for_each(|(j, rrow, mut frow)| {
        if cancel.is_cancelled() {
            return;
        }
        let row = Row::at(d, g.y(j), norm, wants_local);
        row_reasons(d, g, &row, rrow);
        let x = |i: usize| g.x(i);
        match path {
            Path::Rows => {
                let (lo, hi) = if row.reason.is_ok() { row.stroke_columns(d, g) } else { (0, 0) };
                debug_assert!((0..nx).all(|i| (rrow[i] == 0) == (lo <= i && i < hi)));
                for (f, &k) in frow.iter_mut().zip(fields.iter()) {
                    f[..lo].fill(f64::NAN);
                    f[hi..].fill(f64::NAN);
                    match k {
                        0 | 1 => {
                            for (i, v) in f[lo..hi].iter_mut().enumerate() {
                                let (xa, xb) = sliders(d, x(lo + i), row.c1, row.c2);
                                *v = if k == 0 { xa } else { xb };
                            }
                        }
                        _ => f[lo..hi].fill(row.value(d, k)),
                    }
                }
            }
            Path::Nodes => {
                for (f, &k) in frow.iter_mut().zip(fields.iter()) {
                    let value = if k >= 2 { row.value(d, k) } else { f64::NAN };
                    for (i, (v, r)) in f.iter_mut().zip(rrow.iter()).enumerate() {
                        let at = match k {
                            0 | 1 => {
                                let (xa, xb) = sliders(d, x(i), row.c1, row.c2);
                                if k == 0 {
                                    xa
                                } else {
                                    xb
                                }
                            }
                            _ => value,
                        };
                        *v = if *r == 0 { at } else { f64::NAN };
                    }
                }
            }
        }
    });
    cancel.check()
}

/// The global indices (eqs. 35–37) and the workspace figures of a grid, without per-node arrays.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlobalIndices {
    /// SODP: the number of workspace nodes.
    pub poses: u64,
    /// poses × step² (mm²).
    pub area: f64,
    /// Means over the workspace nodes: GEC(Tx), GEC(Ty).
    pub gec: [f64; 2],
    /// GEP(Tx), GEP(Ty).
    pub gep: [f64; 2],
    /// GER(Tx/Ty), GER(Ty/Tx).
    pub ger: [f64; 2],
    /// Mean LCI and mean LECI (global condition indices).
    pub mean_lci: f64,
    /// Mean LECI.
    pub mean_leci: f64,
    /// Smallest and largest LCI over the workspace nodes.
    pub lci_range: [f64; 2],
    /// Smallest and largest LECI.
    pub leci_range: [f64; 2],
    /// y_P of the best (smallest) LECI among the workspace nodes.
    pub leci_best_y: f64,
    /// Smallest and largest y_P of a workspace node.
    pub y_range: [f64; 2],
    /// Smallest and largest x_P of a workspace node.
    pub x_range: [f64; 2],
}

/// Partial sums of a reduction over some rows.
#[derive(Debug, Clone, Copy)]
struct Partial {
    count: u64,
    sums: [f64; 8],
    min: [f64; 2],
    max: [f64; 2],
    best_leci_y: f64,
    y: [f64; 2],
    x: [f64; 2],
}

impl Partial {
    const EMPTY: Partial = Partial {
        count: 0,
        sums: [0.0; 8],
        min: [f64::INFINITY; 2],
        max: [f64::NEG_INFINITY; 2],
        best_leci_y: f64::NAN,
        y: [f64::INFINITY, f64::NEG_INFINITY],
        x: [f64::INFINITY, f64::NEG_INFINITY],
    };

    /// Adds `count` workspace nodes of the row `row` at height y, spanning x ∈ `x`.
    fn add(&mut self, row: &Row, count: u64, x: [f64; 2], y: f64) {
        if count == 0 {
            return;
        }
        let e = &row.err;
        let vals = [e.lec[0], e.lec[1], e.lep[0], e.lep[1], e.ler[0], e.ler[1], row.lci, e.leci];
        let c = count as f64;
        for (s, v) in self.sums.iter_mut().zip(vals.iter()) {
            *s += c * v;
        }
        if e.leci < self.min[1] {
            self.best_leci_y = y;
        }
        self.min = [self.min[0].min(row.lci), self.min[1].min(e.leci)];
        self.max = [self.max[0].max(row.lci), self.max[1].max(e.leci)];
        self.count += count;
        self.y = [self.y[0].min(y), self.y[1].max(y)];
        self.x = [self.x[0].min(x[0]), self.x[1].max(x[1])];
    }

    fn merge(mut self, o: &Partial) -> Partial {
        if o.count == 0 {
            return self;
        }
        for (s, v) in self.sums.iter_mut().zip(o.sums.iter()) {
            *s += v;
        }
        if o.min[1] < self.min[1] {
            self.best_leci_y = o.best_leci_y;
        }
        self.min = [self.min[0].min(o.min[0]), self.min[1].min(o.min[1])];
        self.max = [self.max[0].max(o.max[0]), self.max[1].max(o.max[1])];
        self.count += o.count;
        self.y = [self.y[0].min(o.y[0]), self.y[1].max(o.y[1])];
        self.x = [self.x[0].min(o.x[0]), self.x[1].max(o.x[1])];
        self
    }
}

/// Rows per block of the reduction, and blocks per wave.
const BLOCK_ROWS: usize = 64;
const WAVE_BLOCKS: usize = 2048;

/// The global indices over the workspace nodes of a grid, as a streaming reduction: per row a
/// constant amount of work on the row path, a straight-line count over the row's nodes on the
/// node path; nothing allocated per node or per row.
///
/// Rows are summed in fixed blocks of 64, blocks in waves of 2048 run in parallel, and the
/// blocks' partial sums are merged in row order after each wave: memory stays constant however
/// many rows there are, and the result does not depend on the number of threads or on
/// scheduling (the blocks, not the threads, fix the order of the additions).
///
/// Refuses a node-path grid beyond [`crate::grid::MAX_REDUCTION_NODES`] up front, and stops
/// early with [`Error::Interrupted`] once `cancel` is set (read per block and per column chunk).
pub fn global_indices(d: &Design, g: &Grid, norm: Norm, path: Path, cancel: &Cancel) -> Result<GlobalIndices> {
    if path == Path::Nodes {
        g.check_reduction_size()?;
    }
    let block = |b: usize| {
        let mut p = Partial::EMPTY;
        if cancel.is_cancelled() {
            return p;
        }
        let j0 = b * BLOCK_ROWS;
        let n = BLOCK_ROWS.min(g.ny - j0);
        let mut block = RowBlock { f: [[0.0; BLOCK_ROWS]; 14], reason: [0; BLOCK_ROWS], settled: [0; BLOCK_ROWS] };
        rows_block(d, g, j0, norm, &mut block);
        // A row with its interference, if it is a row of the workspace at all.
        let row_at = |k: usize| {
            let mut row = block.row(k);
            row.add_interference(d, g.y(j0 + k));
            row.reason.is_ok().then_some(row)
        };
        match path {
            Path::Rows => {
                for k in (0..n).filter(|&k| block.reason[k] == 0) {
                    let Some(row) = row_at(k) else { continue };
                    let (lo, hi) = if block.settled[k] != 0 {
                        (block.f[12][k] as usize, block.f[13][k] as usize)
                    } else {
                        row.stroke_columns(d, g)
                    };
                    if hi > lo {
                        p.add(&row, (hi - lo) as u64, [g.x(lo), g.x(hi - 1)], g.y(j0 + k));
                    }
                }
            }
            Path::Nodes => {
                // Column chunks outside, the block's rows inside: each chunk's x-only slider
                // offsets are computed once for all the rows. Per row, the first and last groups
                // with workspace nodes, searched node by node afterwards for the x range.
                let rows: [Option<Row>; BLOCK_ROWS] = std::array::from_fn(|k| if k < n { row_at(k) } else { None });
                // (count, first, last) of each row's workspace nodes.
                let mut spans = [(0u64, u64::MAX, 0u64); BLOCK_ROWS];
                let (mut a, mut bb) = ([0.0; CHUNK_COLS], [0.0; CHUNK_COLS]);
                let mut counts = [0u32; CHUNK_COLS / GROUP];
                let mut groups = [(usize::MAX, 0usize); BLOCK_ROWS];
                for i0 in (0..g.nx).step_by(CHUNK_COLS) {
                    if cancel.is_cancelled() {
                        return Partial::EMPTY;
                    }
                    let m = CHUNK_COLS.min(g.nx - i0);
                    column_offsets(d, g, i0, &mut a[..m], &mut bb[..m]);
                    let used = m.div_ceil(GROUP);
                    for ((row, span), grp) in rows.iter().zip(spans.iter_mut()).zip(groups.iter_mut()) {
                        if let Some(row) = row {
                            group_counts(d, &a[..m], &bb[..m], row.c1, row.c2, &mut counts[..used]);
                            for (k, &c) in counts[..used].iter().enumerate().filter(|(_, c)| **c > 0) {
                                span.0 += c as u64;
                                let at = i0 / GROUP + k;
                                *grp = (grp.0.min(at), grp.1.max(at));
                            }
                        }
                    }
                }
                for ((row, span), &(first, last)) in rows.iter().zip(spans.iter_mut()).zip(groups.iter()) {
                    if let (Some(row), true) = (row, span.0 > 0) {
                        let ok = |i: &usize| row.strokes(d, g.x(*i)).is_ok();
                        let group = |k: usize| k * GROUP..((k + 1) * GROUP).min(g.nx);
                        span.1 = group(first).find(ok).expect("a node of the group") as u64;
                        span.2 = group(last).rev().find(ok).expect("a node of the group") as u64;
                    }
                }
                for (k, (row, &(count, lo, hi))) in rows.iter().zip(spans.iter()).enumerate() {
                    if let (Some(row), true) = (row, count > 0) {
                        p.add(row, count, [g.x(lo as usize), g.x(hi as usize)], g.y(j0 + k));
                    }
                }
            }
        }
        p
    };
    let blocks = g.ny.div_ceil(BLOCK_ROWS);
    let mut t = Partial::EMPTY;
    let mut wave = Vec::with_capacity(WAVE_BLOCKS);
    for first in (0..blocks).step_by(WAVE_BLOCKS) {
        (first..(first + WAVE_BLOCKS).min(blocks)).into_par_iter().map(block).collect_into_vec(&mut wave);
        cancel.check()?;
        t = wave.iter().fold(t, |acc, p| acc.merge(p));
    }
    let c = t.count as f64;
    let mean = |k: usize| if t.count > 0 { t.sums[k] / c } else { f64::NAN };
    Ok(GlobalIndices {
        poses: t.count,
        area: c * g.step * g.step,
        gec: [mean(0), mean(1)],
        gep: [mean(2), mean(3)],
        ger: [mean(4), mean(5)],
        mean_lci: mean(6),
        mean_leci: mean(7),
        lci_range: [t.min[0], t.max[0]],
        leci_range: [t.min[1], t.max[1]],
        leci_best_y: t.best_leci_y,
        y_range: t.y,
        x_range: t.x,
    })
}

/// The continuous workspace: its Y bounds and area, from the row structure (no grid).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactWorkspace {
    /// Lowest and highest y_P with a feasible x_P (mm).
    pub y_range: [f64; 2],
    /// ∫ width(y) dy (mm²).
    pub area: f64,
}

/// The feasible x_P interval of the row at height y, if any (strokes as an interval).
fn row_interval(d: &Design, y: f64) -> Option<(f64, f64)> {
    let row = Row::at(d, y, Norm::Spectral, false);
    if !row.reason.is_ok() {
        return None;
    }
    let (lo, hi) = row.x_span(d);
    (lo <= hi).then_some((lo, hi))
}

/// The exact workspace for y_P ∈ (0, y_max]: Y bounds by bisection on row feasibility, the area
/// by adaptive Simpson over the row widths. `None` when no row is feasible. Assumes the set of
/// feasible heights is one interval (true for the 2-PPa: every constraint is monotone or convex
/// in y on the working branch); checked on a 4096-row scan, and refused otherwise.
///
/// `y_max`, when given, must be a finite number > 0 mm.
pub fn exact_workspace(d: &Design, y_max: Option<f64>) -> Result<Option<ExactWorkspace>> {
    if let Some(y) = y_max {
        if !(crate::error::finite("y_max", y)? > 0.0) {
            return Err(Error::invalid("y_max", y, "must be > 0 mm"));
        }
    }
    Ok(exact_within(d, y_max))
}

/// [`exact_workspace`] once `y_max` is checked.
fn exact_within(d: &Design, y_max: Option<f64>) -> Option<ExactWorkspace> {
    let top = y_max.unwrap_or(f64::INFINITY).min(d.l2.min(d.l4));
    if !(top > 0.0) {
        return None;
    }
    let n = 4096;
    let ys: Vec<f64> = (1..=n).map(|k| top * k as f64 / n as f64).collect();
    let feas: Vec<bool> = ys.iter().map(|&y| row_interval(d, y).is_some()).collect();
    let first = feas.iter().position(|&f| f)?;
    let last = feas.iter().rposition(|&f| f)?;
    if feas[first..=last].iter().any(|f| !f) {
        return None;
    }
    let feasible = |y: f64| row_interval(d, y).is_some();
    let bisect = |mut good: f64, mut bad: f64| {
        for _ in 0..200 {
            let mid = 0.5 * (good + bad);
            if mid == good || mid == bad {
                break;
            }
            if feasible(mid) {
                good = mid;
            } else {
                bad = mid;
            }
        }
        good
    };
    let y_lo = if first == 0 { bisect(ys[0], 0.0) } else { bisect(ys[first], ys[first - 1]) };
    let y_hi = if last + 1 == n { top } else { bisect(ys[last], ys[last + 1]) };
    let width = |y: f64| row_interval(d, y).map_or(0.0, |(lo, hi)| hi - lo);
    let pieces = 256;
    let h = (y_hi - y_lo) / pieces as f64;
    // The tolerance scales with the piece's largest possible area, h·L1 (1e-11 mm² for the
    // prototype): an absolute one would recurse 2⁴⁰ times on a kilometre-sized design.
    let tol = 1e-13 * h * d.l1;
    let area = (0..pieces)
        .map(|k| {
            let (a, b) = (y_lo + k as f64 * h, y_lo + (k + 1) as f64 * h);
            adaptive_simpson(&width, a, b, tol, 40)
        })
        .sum();
    Some(ExactWorkspace { y_range: [y_lo, y_hi], area })
}

fn adaptive_simpson(f: &dyn Fn(f64) -> f64, a: f64, b: f64, tol: f64, depth: u32) -> f64 {
    let m = 0.5 * (a + b);
    let (fa, fm, fb) = (f(a), f(m), f(b));
    let whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
    simpson_step(f, a, b, fa, fm, fb, whole, tol, depth)
}

#[allow(clippy::too_many_arguments)]
fn simpson_step(
    f: &dyn Fn(f64) -> f64,
    a: f64,
    b: f64,
    fa: f64,
    fm: f64,
    fb: f64,
    whole: f64,
    tol: f64,
    depth: u32,
) -> f64 {
    let m = 0.5 * (a + b);
    let (lm, rm) = (0.5 * (a + m), 0.5 * (m + b));
    let (flm, frm) = (f(lm), f(rm));
    let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
    let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
    let delta = left + right - whole;
    if depth == 0 || delta.abs() <= 15.0 * tol {
        return left + right + delta / 15.0;
    }
    simpson_step(f, a, m, fa, flm, fm, left, 0.5 * tol, depth - 1)
        + simpson_step(f, m, b, fm, frm, fb, right, 0.5 * tol, depth - 1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cancel::NEVER;

    #[test]
    fn path_parses_its_two_names_only() {
        assert_eq!("rows".parse::<Path>(), Ok(Path::Rows));
        assert_eq!("nodes".parse::<Path>(), Ok(Path::Nodes));
        assert_eq!("cols".parse::<Path>().unwrap_err().to_string(), r#"path = "cols": must be "rows" or "nodes""#);
    }

    #[test]
    fn exact_workspace_refuses_a_bad_y_max() {
        let d = Design::paper();
        assert_eq!(exact_workspace(&d, Some(0.0)).unwrap_err().to_string(), "y_max = 0: must be > 0 mm");
        assert_eq!(
            exact_workspace(&d, Some(f64::NAN)).unwrap_err().to_string(),
            "y_max = NaN: must be a finite number"
        );
        assert!(exact_workspace(&d, Some(95.0)).unwrap().is_some());
    }

    fn designs() -> Vec<Design> {
        // Coplanar limbs with L6 = 3 mm: the inner rods come within 2·L6·y/L2 of each other, so
        // interference binds below y = D·L2/(2·L6) ≈ 66.7 mm.
        let coplanar = Design::with_lengths(300.0, 100.0, 20.0, 100.0, 20.0, 3.0, 4.0, [0, 0]).unwrap();
        vec![Design::paper(), Design::with_lengths(220.0, 90.0, 15.0, 120.0, 25.0, 7.0, 4.0, [0, 1]).unwrap(), coplanar]
    }

    #[test]
    fn paper_global_indices() {
        // ERRATA: the grid of the global indices gives 1059 poses and these six numbers.
        let gi = global_indices(&Design::paper(), &Grid::paper(), Norm::Spectral, Path::Rows, &NEVER).unwrap();
        assert_eq!(gi.poses, 1059);
        let expect = [
            (gi.gec[0], 1.856539),
            (gi.gep[0], 0.833624),
            (gi.ger[0], 1.709337),
            (gi.gec[1], 1.158540),
            (gi.gep[1], 0.530466),
            (gi.ger[1], 0.660614),
        ];
        for (got, want) in expect {
            assert!((got - want).abs() < 5e-7, "{got} vs {want}");
        }
        assert_eq!(gi.y_range, [67.0, 95.0]);
        assert_eq!(gi.x_range, [54.5, 140.5]);
        assert_eq!(gi.leci_best_y, 77.0);
    }

    #[test]
    fn row_path_equals_node_path() {
        for d in designs() {
            let g = Grid::new([0.0, d.l1], [0.0, d.l2.max(d.l4)], 0.7, [0.1, 0.0]).unwrap();
            let a = search(&d, &g, &all_fields(), Norm::Spectral, Path::Rows, &NEVER).unwrap();
            let b = search(&d, &g, &all_fields(), Norm::Spectral, Path::Nodes, &NEVER).unwrap();
            if let Some(k) = (0..a.reason.len()).find(|&k| a.reason[k] != b.reason[k]) {
                panic!(
                    "node {k} (x {}, y {}): rows {} vs nodes {} for {d:?}",
                    g.x(k % g.nx),
                    g.y(k / g.nx),
                    a.reason[k],
                    b.reason[k]
                );
            }
            for (fa, fb) in a.fields.iter().zip(b.fields.iter()) {
                for (u, v) in fa.iter().zip(fb.iter()) {
                    assert!((u.is_nan() && v.is_nan()) || (u - v).abs() <= 1e-9 * (1.0 + v.abs()), "{u} {v}");
                }
            }
            let ga = global_indices(&d, &g, Norm::Spectral, Path::Rows, &NEVER).unwrap();
            let gb = global_indices(&d, &g, Norm::Spectral, Path::Nodes, &NEVER).unwrap();
            assert_eq!(ga.poses, gb.poses);
            assert!(ga.poses > 0);
            assert!((ga.gec[0] - gb.gec[0]).abs() < 1e-9 && (ga.ger[1] - gb.ger[1]).abs() < 1e-9);
        }
    }

    #[test]
    fn paths_agree_on_exact_ties() {
        // Capsules exactly touching (2·L6 = D), a base gap of exactly L3 + L5 at y = 60
        // (c₁ + c₂ = −2·L6 = 160) and x_A5 = x_P there (L3 + L6 + c₁ = 0): every path computes
        // these x-invariant constraints from the same x-invariant quantities.
        let touch = Design::with_lengths(300.0, 100.0, 20.0, 100.0, 20.0, 2.0, 4.0, [0, 0]).unwrap();
        let wide = [0.0, std::f64::consts::PI];
        let gap = Design::with_ranges(
            340.0,
            100.0,
            20.0,
            100.0,
            20.0,
            -80.0,
            4.0,
            [0, 1],
            [None, None, Some(wide), Some(wide)],
        )
        .unwrap();
        let order = Design::with_ranges(
            340.0,
            100.0,
            20.0,
            100.0,
            20.0,
            -100.0,
            4.0,
            [0, 1],
            [None, None, Some(wide), Some(wide)],
        )
        .unwrap();
        for d in [touch, gap, order] {
            for g in [
                Grid::new([0.0, d.l1], [0.0, 100.0], 0.7, [0.1, 0.0]).unwrap(),
                Grid::new([0.0, d.l1], [0.0, 100.0], 1.0, [0.0, 0.0]).unwrap(),
            ] {
                let a = search(&d, &g, &[0, 4], Norm::Spectral, Path::Rows, &NEVER).unwrap();
                let b = search(&d, &g, &[0, 4], Norm::Spectral, Path::Nodes, &NEVER).unwrap();
                assert_eq!(a.reason, b.reason, "{d:?}");
                let per_pose = (0..g.len() as usize).map(|k| {
                    let (q, reach) = solve_ik(&d, g.x(k % g.nx), g.y(k / g.nx));
                    if reach.is_ok() {
                        crate::constraints::check_ik(&d, &q).0
                    } else {
                        reach.0
                    }
                });
                assert!(per_pose.zip(a.reason.iter()).all(|(p, r)| p == *r), "{d:?}");
                let (ga, gb) = (
                    global_indices(&d, &g, Norm::Spectral, Path::Rows, &NEVER).unwrap(),
                    global_indices(&d, &g, Norm::Spectral, Path::Nodes, &NEVER).unwrap(),
                );
                assert_eq!(ga.poses, a.reason.iter().filter(|r| **r == 0).count() as u64);
                assert_eq!(ga.poses, gb.poses);
            }
        }
    }

    #[test]
    fn reductions_do_not_depend_on_the_thread_count() {
        let d = Design::with_lengths(220.0, 90.0, 15.0, 120.0, 25.0, 7.0, 4.0, [0, 1]).unwrap();
        let g = Grid::new([0.0, 220.0], [0.0, 90.0], 0.011, [0.0, 0.0]).unwrap();
        let run = |threads: usize, path: Path| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| global_indices(&d, &g, Norm::Spectral, path, &NEVER).unwrap())
        };
        for path in [Path::Rows, Path::Nodes] {
            let one = run(1, path);
            assert!(one.poses > 0);
            assert_eq!(format!("{one:?}"), format!("{:?}", run(3, path)));
        }
    }

    #[test]
    fn interference_binds_for_coplanar_limbs() {
        // Within the other constraints the inner rods A3A4 and B1B2 are closest at their top
        // ends, |A4B2| = 2·L6 for L6 > 0, and cross for L6 < 0 (A4 right of B2, A3 left of B1).
        let g = Grid::new([0.0, 300.0], [0.0, 100.0], 1.0, [0.0, 0.0]).unwrap();
        let count = |d: &Design| {
            let m = search(d, &g, &[], Norm::Spectral, Path::Nodes, &NEVER).unwrap();
            let only = m.reason.iter().filter(|r| **r == Reason::INTERFERENCE.0).count();
            (m.reason.iter().filter(|r| **r == 0).count(), only)
        };
        let mut proto = Design::paper();
        let free = count(&proto);
        proto.limb_planes = [0, 0];
        assert_eq!(count(&proto), (0, free.0), "crossing rods: every node else feasible interferes");
        let wide = Design::with_lengths(300.0, 100.0, 20.0, 100.0, 20.0, 2.5, 4.0, [0, 0]).unwrap();
        let narrow = Design::with_lengths(300.0, 100.0, 20.0, 100.0, 20.0, 1.5, 4.0, [0, 0]).unwrap();
        let (ok_wide, hit_wide) = count(&wide);
        assert!(ok_wide > 0 && hit_wide == 0, "2·L6 = 5 mm > D: never binds");
        assert_eq!(count(&narrow).0, 0, "2·L6 = 3 mm < D: always binds");
        assert!(count(&narrow).1 > 0);
    }

    #[test]
    fn exact_prototype_workspace() {
        let d = Design::paper();
        let w = exact_workspace(&d, None).unwrap().unwrap();
        assert!((w.y_range[0] - 66.1438).abs() < 5e-5 && (w.y_range[1] - 97.4359).abs() < 5e-5, "{w:?}");
        assert!((w.area - 1251.10).abs() < 5e-3, "{}", w.area);
        let capped = exact_workspace(&d, Some(95.0)).unwrap().unwrap();
        assert!((capped.area - 1017.83).abs() < 5e-3, "{}", capped.area);
    }

    #[test]
    fn a_cancelled_map_or_reduction_is_an_error_not_a_partial_result() {
        let (d, g) = (Design::paper(), Grid::paper());
        let cancel = Cancel::new();
        cancel.cancel();
        for path in [Path::Rows, Path::Nodes] {
            assert_eq!(global_indices(&d, &g, Norm::Spectral, path, &cancel), Err(Error::Interrupted));
            assert_eq!(search(&d, &g, &[0, 4], Norm::Spectral, path, &cancel).map(|_| ()), Err(Error::Interrupted));
        }
    }

    #[test]
    fn an_absurd_node_reduction_is_refused_up_front() {
        let g = Grid::new([0.0, 195.0], [0.0, 100.0], 1e-5, [0.0, 0.0]).unwrap();
        let e = global_indices(&Design::paper(), &g, Norm::Spectral, Path::Nodes, &NEVER).unwrap_err();
        assert!(e.to_string().contains("path=\"rows\""), "{e}");
    }

    #[test]
    fn the_exact_area_of_a_kilometre_design_is_quick_and_finite() {
        // An absolute quadrature tolerance once made this recurse 2^40 times.
        let d = Design::with_lengths(9.9e8, 9.9e8, 1.5, 9.9e8, 1.5, -1.5, 280.0, [0, 1]).unwrap();
        let w = exact_workspace(&d, None).unwrap().unwrap();
        assert!(w.area.is_finite() && w.area > 0.0);
    }
}
