//! The workspace of any mechanism of the family by grid search, with its local index maps, and
//! the global indices (eqs. 35–37) as a streaming reduction: the 2-PPa's `workspace.rs` for the
//! general engine, with the same two paths.
//!
//! The node path solves every node, seeding Newton with the previous node of its row (a row is
//! one rayon task, so the seeds, and the results, do not depend on scheduling; each root is the
//! unique one of its branch, `solve.rs`). The row path applies when both limbs are actuated by
//! sliders on the rail along X: the whole mechanism then translates with x_P, so one solve per
//! row gives every passive joint, every shape constraint and every local index, and the
//! actuators are the row's values plus ±(x_P − 0).

use super::analysis::{actuator_limits, actuators, check, error_indices, jacobians, shape};
use super::model::Mechanism;
use super::solve::{ik, State};
use crate::cancel::Cancel;
use crate::error::Result;
use crate::grid::Grid;
use crate::indices::Norm;
use crate::reason::Reason;
use crate::workspace::Path;
use rayon::prelude::*;

/// The per-node map fields, in order: the actuated joints, then the local indices.
pub const FIELDS: [&str; 11] =
    ["q_A", "q_B", "LCI", "LECI", "LEC_Tx", "LEC_Ty", "LEP_Tx", "LEP_Ty", "LER_TxTy", "LER_TyTx", "margin"];

/// The comparison's threshold of a singularity-free node: a singularity margin
/// (`Jacobians::margin`, a |sine|) of at least 0.1, about 5.7° from a rank drop.
pub const SINGULARITY_MARGIN: f64 = 0.1;

/// The result of one node.
#[derive(Debug, Clone, Copy)]
struct Node {
    reason: Reason,
    act: [f64; 2],
    /// LCI, LECI, LEC×2, LEP×2, LER×2, margin (NaN off the workspace or when not asked).
    local: [f64; 9],
}

fn local(m: &Mechanism, s: &State, norm: Norm) -> [f64; 9] {
    let jac = jacobians(m, s);
    let e = error_indices(m, s, norm);
    let nan = f64::NAN;
    let e = e.map(|e| [e.leci, e.lec[0], e.lec[1], e.lep[0], e.lep[1], e.ler[0], e.ler[1]]).unwrap_or([nan; 7]);
    [jac.lci(), e[0], e[1], e[2], e[3], e[4], e[5], e[6], jac.margin()]
}

/// True when the row path applies: both limbs actuated by sliders on the rail.
pub fn has_rows(m: &Mechanism) -> bool {
    m.limbs.iter().all(|l| l.slides_on_rail())
}

/// Evaluates row j of the grid, calling `f(i, node)` for each column in order; the local
/// indices are evaluated at workspace nodes only.
fn row(m: &Mechanism, g: &Grid, j: usize, norm: Norm, path: Path, mut f: impl FnMut(usize, &Node)) {
    let y = g.y(j);
    let nan = [f64::NAN; 9];
    if path == Path::Rows && has_rows(m) {
        let dir = [0, 1].map(|i| m.limbs[i].rail_direction().unwrap_or(1.0));
        match ik(m, [0.0, y], None) {
            Err(reason) => {
                let n = Node { reason, act: [f64::NAN; 2], local: nan };
                (0..g.nx).for_each(|i| f(i, &n));
            }
            Ok(s) => {
                let base = shape(m, &s);
                let a0 = actuators(m, &s);
                let loc = if base.is_ok() { local(m, &s, norm) } else { nan };
                for i in 0..g.nx {
                    let x = g.x(i);
                    let act = [a0[0] + dir[0] * x, a0[1] + dir[1] * x];
                    let reason = base | actuator_limits(m, act);
                    f(i, &Node { reason, act, local: if reason.is_ok() { loc } else { nan } });
                }
            }
        }
        return;
    }
    let mut seed: Option<State> = None;
    for i in 0..g.nx {
        let x = g.x(i);
        let n = match ik(m, [x, y], seed.as_ref()) {
            Err(reason) => Node { reason, act: [f64::NAN; 2], local: nan },
            Ok(s) => {
                seed = Some(s);
                let reason = check(m, &s);
                Node { reason, act: actuators(m, &s), local: if reason.is_ok() { local(m, &s, norm) } else { nan } }
            }
        };
        f(i, &n);
    }
}

/// Per-node results of a grid search, row-major (ny × nx), NaN where a node is infeasible.
#[derive(Debug, Clone, PartialEq)]
pub struct MechanismMap {
    /// Reason bits per node (0 = in the workspace).
    pub reason: Vec<u32>,
    /// One array per name of [`FIELDS`].
    pub fields: Vec<Vec<f64>>,
}

/// One row of every output of [`search`]: its index, its reason codes and its field values.
type RowOut<'a> = (usize, &'a mut [u32], Vec<&'a mut [f64]>);

/// Searches the grid: reasons and every field of [`FIELDS`] per node, rows in parallel. Stops
/// early with [`crate::Error::Interrupted`] once `cancel` is set (read before each row).
pub fn search(m: &Mechanism, g: &Grid, norm: Norm, path: Path, cancel: &Cancel) -> Result<MechanismMap> {
    let (nx, n) = (g.nx, g.len() as usize);
    let mut reason = vec![0u32; n];
    let mut fields: Vec<Vec<f64>> = FIELDS.iter().map(|_| vec![f64::NAN; n]).collect();
    // Row j of every output, handed to one rayon task.
    let mut field_rows: Vec<std::slice::ChunksMut<f64>> = fields.iter_mut().map(|f| f.chunks_mut(nx)).collect();
    let rows: Vec<RowOut> = reason
        .chunks_mut(nx)
        .enumerate()
        .map(|(j, r)| (j, r, field_rows.iter_mut().map(|it| it.next().expect("one chunk per row")).collect()))
        .collect();
    rows.into_par_iter().for_each(|(j, rrow, mut frow)| {
        if cancel.is_cancelled() {
            return;
        }
        row(m, g, j, norm, path, |i, node| {
            rrow[i] = node.reason.0;
            if node.reason.is_ok() {
                frow[0][i] = node.act[0];
                frow[1][i] = node.act[1];
                for (k, v) in node.local.iter().enumerate() {
                    frow[2 + k][i] = *v;
                }
            }
        });
    });
    cancel.check().map(|_| MechanismMap { reason, fields })
}

/// The global indices of a mechanism over the workspace nodes of a grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MechanismGlobal {
    /// SODP: the number of workspace nodes.
    pub poses: u64,
    /// poses × step² (mm²).
    pub area: f64,
    /// Workspace nodes whose singularity margin is at least the reduction's `min_margin`: the
    /// nodes the means below are taken over (all of them for `min_margin` = 0, the paper's).
    pub conditioned: u64,
    /// GEC(Tx), GEC(Ty).
    pub gec: [f64; 2],
    /// GEP(Tx), GEP(Ty).
    pub gep: [f64; 2],
    /// GER(Tx/Ty), GER(Ty/Tx).
    pub ger: [f64; 2],
    /// Mean LCI.
    pub mean_lci: f64,
    /// Mean LECI.
    pub mean_leci: f64,
    /// Smallest and largest LCI.
    pub lci_range: [f64; 2],
    /// Smallest singularity margin over the workspace.
    pub min_margin: f64,
    /// Smallest and largest x_P of a workspace node.
    pub x_range: [f64; 2],
    /// Smallest and largest y_P of a workspace node.
    pub y_range: [f64; 2],
}

#[derive(Debug, Clone, Copy)]
struct Partial {
    poses: u64,
    count: u64,
    sums: [f64; 8],
    lci: [f64; 2],
    min_margin: f64,
    x: [f64; 2],
    y: [f64; 2],
}

impl Partial {
    const EMPTY: Partial = Partial {
        poses: 0,
        count: 0,
        sums: [0.0; 8],
        lci: [f64::INFINITY, f64::NEG_INFINITY],
        min_margin: f64::INFINITY,
        x: [f64::INFINITY, f64::NEG_INFINITY],
        y: [f64::INFINITY, f64::NEG_INFINITY],
    };

    fn merge(mut self, o: &Partial) -> Partial {
        self.poses += o.poses;
        self.count += o.count;
        for (s, v) in self.sums.iter_mut().zip(o.sums.iter()) {
            *s += v;
        }
        self.lci = [self.lci[0].min(o.lci[0]), self.lci[1].max(o.lci[1])];
        self.min_margin = self.min_margin.min(o.min_margin);
        self.x = [self.x[0].min(o.x[0]), self.x[1].max(o.x[1])];
        self.y = [self.y[0].min(o.y[0]), self.y[1].max(o.y[1])];
        self
    }
}

/// The global indices as a streaming reduction (rows in parallel, combined in row order). The
/// means are taken over the workspace nodes whose singularity margin is at least `min_margin`
/// (0: every workspace node, as the paper's eqs. 35–37; a workspace that contains a
/// singularity then has unbounded means, which is the truth about it). Stops early with
/// [`crate::Error::Interrupted`] once `cancel` is set; refuses a `min_margin` outside [0, 1].
pub fn global_indices(
    m: &Mechanism,
    g: &Grid,
    norm: Norm,
    path: Path,
    min_margin: f64,
    cancel: &Cancel,
) -> Result<MechanismGlobal> {
    if !(crate::error::finite("min_margin", min_margin)? >= 0.0 && min_margin <= 1.0) {
        return Err(crate::error::Error::invalid("min_margin", min_margin, "must lie in [0, 1]"));
    }
    let partials: Vec<Partial> = (0..g.ny)
        .into_par_iter()
        .map(|j| {
            let mut p = Partial::EMPTY;
            if cancel.is_cancelled() {
                return p;
            }
            let y = g.y(j);
            row(m, g, j, norm, path, |i, n| {
                if !n.reason.is_ok() {
                    return;
                }
                let l = &n.local;
                p.poses += 1;
                p.min_margin = p.min_margin.min(l[8]);
                let x = g.x(i);
                p.x = [p.x[0].min(x), p.x[1].max(x)];
                p.y = [p.y[0].min(y), p.y[1].max(y)];
                if !(l[8] >= min_margin) {
                    return;
                }
                p.count += 1;
                // GEC, GEP, GER (Tx then Ty), mean LCI, mean LECI (eqs. 35–37).
                let vals = [l[2], l[3], l[4], l[5], l[6], l[7], l[0], l[1]];
                for (s, v) in p.sums.iter_mut().zip(vals.iter()) {
                    *s += v;
                }
                p.lci = [p.lci[0].min(l[0]), p.lci[1].max(l[0])];
            });
            p
        })
        .collect();
    cancel.check()?;
    let t = partials.iter().fold(Partial::EMPTY, |a, p| a.merge(p));
    let c = t.count as f64;
    let mean = |k: usize| if t.count > 0 { t.sums[k] / c } else { f64::NAN };
    Ok(MechanismGlobal {
        poses: t.poses,
        area: t.poses as f64 * g.step * g.step,
        conditioned: t.count,
        gec: [mean(0), mean(1)],
        gep: [mean(2), mean(3)],
        ger: [mean(4), mean(5)],
        mean_lci: mean(6),
        mean_leci: mean(7),
        lci_range: t.lci,
        min_margin: if t.poses > 0 { t.min_margin } else { f64::NAN },
        x_range: t.x,
        y_range: t.y,
    })
}
