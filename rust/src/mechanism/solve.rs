//! Inverse kinematics of a limb and forward kinematics of the mechanism, by Newton's method on
//! the loop-closure equations with the analytic screw Jacobians of `chain.rs`.
//!
//! **Branches.** Each limb of the alphabet, once its idle DOF is locked, is a square system
//! (2 equations and 2 free joints, or 3 and 3 with an R joint) with at most two roots per
//! platform point (a line or a circle meeting a circle), and the two roots have opposite signs
//! of det J_free, the determinant of the limb's Jacobian over its free joints (for the 2-PPa's
//! limb A it is L2 cos θ1, so the working branch θ1 acute is +1 and θ2 obtuse is −1, ERRATA 1).
//! The limb IK therefore returns the root whose sign is the limb's `branch`; a root with
//! |det| at rounding level (the branch boundary, a type-I singularity) counts as both.
//!
//! **Seeds.** Newton starts from the caller's seed (the neighbour's solution on a grid), then from
//! a fixed set: every free angle on {π/4, 3π/4, −3π/4, −π/4} (the last R set so that the R angles
//! sum to 0), sliders mid-stroke. A start is abandoned after 60 iterations or 8 without a new
//! lowest residual. When no start converges on the branch the point is out of the limb's reach
//! (`REACH_A`/`REACH_B`), with `OTHER_BRANCH_A`/`_B` when one converged on the other branch
//! only; a limb without sliders is refused at once beyond the sum of its rods and links. Roots
//! are polished and their angles wrapped to (−π, π], so a result does not depend on the start
//! that found it.
//!
//! **Forward kinematics.** Unknowns: the platform point and the passive free joints of both
//! limbs (as many as the closure equations). Every root the seeds reach is kept (deduplicated),
//! by descending y_P: the first is the 2-PPa's AssemblyMode::Up, the last its Down.

use super::chain::{column, pose, residual, Joints, Vec2};
use super::linalg::{Lu, Matrix, N};
use super::model::{JointKind, Limb, Mechanism};
use crate::reason::Reason;
use std::f64::consts::PI;

/// Newton iterations before a start is abandoned.
const MAX_ITERATIONS: usize = 60;
/// A start is abandoned when its residual has not reached a new low for this many iterations
/// (out of reach, Newton wanders instead of converging).
const STALL_ITERATIONS: usize = 8;
/// The largest angle step of one iteration (rad): keeps Newton from leaping across branches.
const MAX_ANGLE_STEP: f64 = 0.5;
/// The angles of the fixed seeds.
const SEED_ANGLES: [f64; 4] = [PI / 4.0, 3.0 * PI / 4.0, -3.0 * PI / 4.0, -PI / 4.0];

/// A configuration of the mechanism: the platform point and every joint of both limbs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// The platform point P (mm).
    pub x: Vec2,
    /// The joints of limb A and limb B (mm or rad; a locked joint holds its value).
    pub q: [Joints; 2],
}

/// Tracks a Newton run's best residual to abandon a start that stopped improving.
struct Stall {
    best: f64,
    since: usize,
}

impl Stall {
    fn new() -> Stall {
        Stall { best: f64::INFINITY, since: 0 }
    }

    fn stalled(&mut self, err: f64) -> bool {
        if err < self.best {
            self.best = err;
            self.since = 0;
        } else {
            self.since += 1;
        }
        self.since > STALL_ITERATIONS
    }
}

fn wrap(a: f64) -> f64 {
    let w = a.sin().atan2(a.cos());
    // atan2 gives [−π, π]; −π and π are one angle: keep π so the interval is (−π, π].
    if w == -PI {
        PI
    } else {
        w
    }
}

fn wrap_angles(limb: &Limb, q: &mut Joints) {
    for (k, j) in limb.joints.iter().enumerate() {
        if j.kind.is_angular() {
            q[k] = wrap(q[k]);
        }
    }
}

/// The limb's square Jacobian over its free joints (rows x, y[, orientation]).
pub fn free_jacobian(limb: &Limb, q: &Joints) -> (Matrix, usize) {
    let p = pose(limb, q);
    let mut m = [[0.0; N]; N];
    let n = limb.n_eq();
    for (c, k) in limb.free().into_iter().enumerate() {
        let col = column(limb, q, &p, k);
        for r in 0..n {
            m[r][c] = col[r];
        }
    }
    (m, n)
}

/// det J_free normalised by the columns' norms (Hadamard's ratio, signed).
fn branch_det(limb: &Limb, q: &Joints) -> f64 {
    let (m, n) = free_jacobian(limb, q);
    let lu = Lu::new(&m, n);
    lu.det.signum() * super::linalg::hadamard_ratio(&m, n, lu.det)
}

fn on_branch(limb: &Limb, q: &Joints) -> bool {
    let d = branch_det(limb, q);
    d.abs() <= 1e-9 || d.signum() == f64::from(limb.branch)
}

fn limb_newton(limb: &Limb, x: Vec2, start: &Joints, tol: f64) -> Option<Joints> {
    let free = limb.free();
    let n = limb.n_eq();
    let mut q = *start;
    if let Some((k, v)) = limb.locked {
        q[k] = v;
    }
    let mut converged = false;
    let mut stall = Stall::new();
    for _ in 0..MAX_ITERATIONS {
        let p = pose(limb, &q);
        let f = residual(limb, &p, x);
        let err = f[..n].iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if !err.is_finite() || stall.stalled(err) {
            return None;
        }
        let (m, _) = free_jacobian(limb, &q);
        let lu = Lu::new(&m, n);
        if err <= tol {
            polish(limb, x, &free, &mut q);
            converged = true;
            break;
        }
        if !lu.regular {
            return None;
        }
        let mut b = [0.0; N];
        b[..n].copy_from_slice(&f[..n]);
        lu.solve(&mut b);
        let big = free
            .iter()
            .enumerate()
            .filter(|(_, &k)| limb.joints[k].kind.is_angular())
            .fold(0.0f64, |a, (c, _)| a.max(b[c].abs()));
        let s = if big > MAX_ANGLE_STEP { MAX_ANGLE_STEP / big } else { 1.0 };
        for (c, &k) in free.iter().enumerate() {
            q[k] -= s * b[c];
        }
    }
    if !converged {
        return None;
    }
    wrap_angles(limb, &mut q);
    Some(q)
}

/// Full Newton steps on a converged root while they keep shrinking: one or two steps at a simple
/// root (quadratic convergence), more at a double root (the branch boundary |y| = L of a Pa,
/// where the residual is quadratic in the joint error, so that a small residual alone leaves
/// the joints off by its square root and Newton only halves the error per step).
fn polish(limb: &Limb, x: Vec2, free: &[usize], q: &mut Joints) {
    let n = limb.n_eq();
    let mut last = f64::INFINITY;
    for _ in 0..MAX_ITERATIONS {
        let f = residual(limb, &pose(limb, q), x);
        let (m, _) = free_jacobian(limb, q);
        let lu = Lu::new(&m, n);
        if !lu.regular {
            return;
        }
        let mut b = [0.0; N];
        b[..n].copy_from_slice(&f[..n]);
        lu.solve(&mut b);
        let size = b[..n].iter().fold(0.0f64, |a, v| a.max(v.abs()));
        // The rounding floor: the step no longer shrinks.
        if !(size < last) {
            return;
        }
        for (c, &k) in free.iter().enumerate() {
            q[k] -= b[c];
        }
        let big = free.iter().fold(1.0f64, |a, &k| a.max(q[k].abs()));
        if size <= 1e-15 * big {
            return;
        }
        last = size;
    }
}

/// Calls `f` on each fixed seed of the given joints (angles over [`SEED_ANGLES`], sliders
/// mid-stroke) until it returns true. The last R joint among them is not enumerated but set so
/// that the limb's R angles sum to 0, the platform's orientation: the seed then satisfies that
/// equation already (RRR: 16 seeds instead of 64; a lone R starts at 0).
fn for_each_seed(limb: &Limb, joints: &[usize], mut f: impl FnMut(&Joints) -> bool) {
    let is_r = |k: usize| matches!(limb.joints[k].kind, JointKind::R);
    let mut base = [0.0; 3];
    for (k, j) in limb.joints.iter().enumerate() {
        base[k] = if j.kind.is_angular() { 0.0 } else { 0.5 * (j.range[0] + j.range[1]) };
    }
    let closing_r = joints.iter().copied().rfind(|&k| is_r(k));
    let angular: Vec<usize> =
        joints.iter().copied().filter(|&k| limb.joints[k].kind.is_angular() && Some(k) != closing_r).collect();
    let combos = SEED_ANGLES.len().pow(angular.len() as u32);
    for c in 0..combos {
        let mut q = base;
        let mut code = c;
        for &k in &angular {
            q[k] = SEED_ANGLES[code % SEED_ANGLES.len()];
            code /= SEED_ANGLES.len();
        }
        if let Some(r) = closing_r {
            q[r] = -(0..limb.joints.len()).filter(|&k| k != r && is_r(k)).map(|k| q[k]).sum::<f64>();
        }
        if f(&q) {
            return;
        }
    }
}

/// An upper bound of the distance from a limb's base to its end when it has no slider (a P's
/// travel is unbounded in the geometry: its limits are checked, not solved): the sum of its
/// rods and links.
fn reach_bound(limb: &Limb) -> Option<f64> {
    let mut r = 0.0;
    for j in &limb.joints {
        match j.kind {
            JointKind::P { .. } => return None,
            JointKind::Pa { rod, .. } => r += rod,
            JointKind::R => {}
        }
        r += j.offset[0].hypot(j.offset[1]);
    }
    Some(r)
}

/// Set with REACH_A when limb A has a root at the point, but only on the other branch: the
/// point is reachable in the other working mode (flip the limb's `branch`).
pub const OTHER_BRANCH_A: Reason = Reason(1 << 10);
/// As [`OTHER_BRANCH_A`] for limb B.
pub const OTHER_BRANCH_B: Reason = Reason(1 << 11);

/// The limb's joints on its working branch with its end at X + attach; or, when no start
/// reaches a root on that branch, REACH_A/B, with OTHER_BRANCH_A/B when a start reached one on
/// the other branch.
pub fn limb_ik(m: &Mechanism, i: usize, x: Vec2, seed: Option<&Joints>) -> Result<Joints, Reason> {
    let limb = &m.limbs[i];
    let tol = 1e-11 * m.scale();
    let fail = [Reason::REACH_A, Reason::REACH_B][i];
    if let Some(r) = reach_bound(limb) {
        let (dx, dy) = (x[0] + limb.attach[0] - limb.base[0], x[1] + limb.attach[1] - limb.base[1]);
        if dx.hypot(dy) > r + tol {
            return Err(fail);
        }
    }
    let mut other = false;
    let mut try_start = |s: &Joints| match limb_newton(limb, x, s, tol) {
        Some(q) if on_branch(limb, &q) => Some(q),
        Some(_) => {
            other = true;
            None
        }
        None => None,
    };
    if let Some(q) = seed.and_then(&mut try_start) {
        return Ok(q);
    }
    let mut found = None;
    for_each_seed(limb, &limb.free(), |s| {
        found = try_start(s);
        found.is_some()
    });
    found.ok_or(if other { fail | [OTHER_BRANCH_A, OTHER_BRANCH_B][i] } else { fail })
}

/// Both limbs' IK at X: the state, or the reason bits of the limbs that fail.
pub fn ik(m: &Mechanism, x: Vec2, seed: Option<&State>) -> Result<State, Reason> {
    let qa = limb_ik(m, 0, x, seed.map(|s| &s.q[0]));
    let qb = limb_ik(m, 1, x, seed.map(|s| &s.q[1]));
    match (qa, qb) {
        (Ok(a), Ok(b)) => Ok(State { x, q: [a, b] }),
        (a, b) => Err(a.err().unwrap_or(Reason::OK) | b.err().unwrap_or(Reason::OK)),
    }
}

/// The FK Jacobian ∂F/∂u at a state, u = (x_P, y_P, passive of A, passive of B), F the stacked
/// closures of A then B; square of size n_eq(A) + n_eq(B).
pub fn fk_jacobian(m: &Mechanism, s: &State) -> (Matrix, usize) {
    let mut jm = [[0.0; N]; N];
    let mut row = 0;
    let mut col = 2;
    for (i, limb) in m.limbs.iter().enumerate() {
        let p = pose(limb, &s.q[i]);
        let n = limb.n_eq();
        jm[row][0] = -1.0;
        jm[row + 1][1] = -1.0;
        for k in limb.passive() {
            let c = column(limb, &s.q[i], &p, k);
            for r in 0..n {
                jm[row + r][col] = c[r];
            }
            col += 1;
        }
        row += n;
    }
    (jm, row)
}

fn fk_residual(m: &Mechanism, s: &State) -> ([f64; N], usize) {
    let mut f = [0.0; N];
    let mut row = 0;
    for (i, limb) in m.limbs.iter().enumerate() {
        let r = residual(limb, &pose(limb, &s.q[i]), s.x);
        let n = limb.n_eq();
        f[row..row + n].copy_from_slice(&r[..n]);
        row += n;
    }
    (f, row)
}

fn apply_step(m: &Mechanism, s: &mut State, b: &[f64; N], scale: f64) {
    s.x[0] -= scale * b[0];
    s.x[1] -= scale * b[1];
    let mut c = 2;
    for (i, limb) in m.limbs.iter().enumerate() {
        for k in limb.passive() {
            s.q[i][k] -= scale * b[c];
            c += 1;
        }
    }
}

/// Newton on the mechanism's closure with the actuated joints fixed at their values in `start`.
pub fn fk_newton(m: &Mechanism, start: &State) -> Option<State> {
    let tol = 1e-11 * m.scale();
    let mut s = *start;
    for (i, limb) in m.limbs.iter().enumerate() {
        if let Some((k, v)) = limb.locked {
            s.q[i][k] = v;
        }
    }
    let mut stall = Stall::new();
    for it in 0..=MAX_ITERATIONS {
        let (f, n) = fk_residual(m, &s);
        let err = f[..n].iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if !err.is_finite() || it == MAX_ITERATIONS || stall.stalled(err) {
            return None;
        }
        let (jm, _) = fk_jacobian(m, &s);
        let lu = Lu::new(&jm, n);
        let mut b = f;
        if err <= tol {
            if lu.regular {
                lu.solve(&mut b);
                apply_step(m, &mut s, &b, 1.0);
            }
            break;
        }
        if !lu.regular {
            return None;
        }
        lu.solve(&mut b);
        let mut big = 0.0f64;
        let mut c = 2;
        for limb in &m.limbs {
            for k in limb.passive() {
                if limb.joints[k].kind.is_angular() {
                    big = big.max(b[c].abs());
                }
                c += 1;
            }
        }
        apply_step(m, &mut s, &b, if big > MAX_ANGLE_STEP { MAX_ANGLE_STEP / big } else { 1.0 });
    }
    for (i, limb) in m.limbs.iter().enumerate() {
        wrap_angles(limb, &mut s.q[i]);
    }
    Some(s)
}

/// Every assembly the fixed seeds reach for actuated joints `act` ([limb A, limb B]), sorted by
/// descending y_P (the first is "up"). Empty: no assembly (reason `NO_ASSEMBLY`).
pub fn fk_all(m: &Mechanism, act: [f64; 2]) -> Vec<State> {
    let scale = m.scale();
    let mut starts = Vec::new();
    let [la, lb] = &m.limbs;
    let (pa, pb) = (la.passive(), lb.passive());
    let x0 = [0.5 * (la.base[0] + lb.base[0]), 0.1 * scale];
    for_each_seed(la, &pa, |qa| {
        for_each_seed(lb, &pb, |qb| {
            let mut s = State { x: x0, q: [*qa, *qb] };
            s.q[0][la.actuated] = act[0];
            s.q[1][lb.actuated] = act[1];
            starts.push(s);
            false
        });
        false
    });
    let mut roots: Vec<State> = Vec::new();
    // A huge actuated value can make Newton "converge" on NaN: no assembly, not a root.
    let finite = |r: &State| r.x.iter().chain(r.q.iter().flatten()).all(|v| v.is_finite());
    for s in starts {
        if let Some(r) = fk_newton(m, &s).filter(finite) {
            let same = |o: &State| {
                (o.x[0] - r.x[0]).abs() + (o.x[1] - r.x[1]).abs() <= 1e-7 * scale
                    && (0..2).all(|i| (0..3).all(|k| (o.q[i][k] - r.q[i][k]).abs() <= 1e-7 * scale.max(1.0)))
            };
            if !roots.iter().any(same) {
                roots.push(r);
            }
        }
    }
    roots.sort_by(|a, b| b.x[1].total_cmp(&a.x[1]));
    roots
}
