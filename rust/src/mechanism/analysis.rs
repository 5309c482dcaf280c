//! What the paper computes for the 2-PPa, for any mechanism of the family: J_Q, J_X and J from
//! the limbs' screws (eqs. 19–20), singularities as rank drops, LCI (eq. 23), the error model
//! (eqs. 26–29) by exact implicit differentiation of the closure, LECI/LEC/LEP/LER (eqs. 31–34),
//! and the constraints of Sec. IV-B as reason codes.
//!
//! **J_X and J_Q.** For limb i with free-joint Jacobian J_i (square) and actuated column a, the
//! actuation wrench is row a of adj(J_i) = det(J_i)·J_i⁻¹: it is reciprocal to every passive
//! joint's screw. Then J_Q = −diag(det J_A, det J_B) and row i of J_X is that wrench's force
//! (x, y) part, so that J_Q q̇ + J_X ẋ = 0 and J = −J_Q⁻¹ J_X. For the 2-PPa this is exactly
//! eq. 19: det J_A = L2 cos θ1 = η₁ and the wrench is (η₁, y).
//!
//! **Error sources** (all in mm, one unit error each): the actuated joints, a locked joint's
//! value, then per limb its base point, each Pa rod length, each non-zero link offset and its
//! attachment point (`chain::params`). An angular joint enters as ℓ·δq, the displacement at
//! its rod's (or link's) tip, so that every column is in mm per mm. The directions of the P
//! joints are taken as exact (eq. 39 has no angular source either). A mechanism may name its
//! own sources as combinations of these (`Mechanism::error_sources`): the 2-PPa's are the
//! paper's seven of eq. 39.

use super::chain::{self, param_column, params, pose, Param, Rod};
use super::linalg::{hadamard_ratio, Lu, N};
use super::model::{JointKind, Limb, Mechanism};
use super::solve::{fk_jacobian, free_jacobian, State, OTHER_BRANCH_A, OTHER_BRANCH_B};
use crate::geometry::segment_distance;
use crate::indices::{ErrorIndices, Norm};
use crate::reason::Reason;

/// The most error sources a mechanism has.
pub const MAX_SOURCES: usize = 32;

/// Joint limits are checked with this tolerance (mm or rad), so that a node exactly on a limit
/// counts as inside whatever the last bit of its Newton solution (the closed forms hit such
/// nodes exactly, e.g. x_A5 = 22.5 at (82.5, 80) on the paper's grid).
pub const LIMIT_TOLERANCE: f64 = 1e-9;

/// The Jacobians of a configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jacobians {
    /// diag(J_Q) = −(det J_A, det J_B).
    pub j_q: [f64; 2],
    /// J_X, rows A and B.
    pub j_x: [[f64; 2]; 2],
    /// J = −J_Q⁻¹ J_X: actuated joint rates per platform velocity, in mm/mm: the row of an
    /// angular actuator is multiplied by its rod (or link) length, the speed of its tip, so that
    /// LCI compares like with like (for slider actuators, as the 2-PPa's, nothing changes).
    pub j: [[f64; 2]; 2],
    /// Hadamard ratios (|det| over the columns' norms) of J_A and J_B: 0 at a type-I
    /// singularity of that limb.
    pub limb_margin: [f64; 2],
    /// Hadamard ratio of J_X (|sin| of the angle between the actuation wrenches): 0 at type II.
    pub jx_margin: f64,
}

impl Jacobians {
    /// The smallest of the three margins: the distance to the nearest singularity, in [0, 1].
    pub fn margin(&self) -> f64 {
        self.limb_margin[0].min(self.limb_margin[1]).min(self.jx_margin)
    }

    /// LCI = ‖J‖_F² / |det J| (eq. 23 for a 2×2 J); infinite at a singularity.
    pub fn lci(&self) -> f64 {
        let j = &self.j;
        let f2 = j[0][0] * j[0][0] + j[0][1] * j[0][1] + j[1][0] * j[1][0] + j[1][1] * j[1][1];
        f2 / (j[0][0] * j[1][1] - j[0][1] * j[1][0]).abs()
    }
}

/// J_Q, J_X, J and the singularity margins at a state.
pub fn jacobians(m: &Mechanism, s: &State) -> Jacobians {
    let mut j_q = [0.0; 2];
    let mut j_x = [[0.0; 2]; 2];
    let mut limb_margin = [0.0; 2];
    for (i, limb) in m.limbs.iter().enumerate() {
        let (jm, n) = free_jacobian(limb, &s.q[i]);
        let lu = Lu::new(&jm, n);
        let a = limb.free().iter().position(|&k| k == limb.actuated).expect("the actuated joint is free");
        let mut w = [0.0; N];
        w[a] = 1.0;
        lu.solve_transposed(&mut w);
        j_q[i] = -lu.det;
        j_x[i] = [lu.det * w[0], lu.det * w[1]];
        limb_margin[i] = if limb.has_r() { r_limb_margin(limb, &jm) } else { hadamard_ratio(&jm, n, lu.det) };
    }
    let tip = [0, 1].map(|i| tip_length(&m.limbs[i], m.limbs[i].actuated));
    let j = [0, 1].map(|i| [tip[i] * j_x[i][0] / -j_q[i], tip[i] * j_x[i][1] / -j_q[i]]);
    let mut jx = [[0.0; N]; N];
    // Hadamard's ratio over the rows of J_X = over the columns of its transpose.
    jx[0][0] = j_x[0][0];
    jx[1][0] = j_x[0][1];
    jx[0][1] = j_x[1][0];
    jx[1][1] = j_x[1][1];
    let det = j_x[0][0] * j_x[1][1] - j_x[0][1] * j_x[1][0];
    Jacobians { j_q, j_x, j, limb_margin, jx_margin: hadamard_ratio(&jx, 2, det) }
}

/// The type-I margin of a limb with R joints. Its Jacobian's orientation row mixes rad with the
/// mm of the others, so Hadamard's ratio is taken on the translational rows over the joint
/// rates that keep the platform's orientation: each non-R joint, and the relative rotation of
/// each pair of consecutive R joints (q̇_r − q̇_r'). They span that null space of the
/// orientation row, so the ratio is 0 exactly where the limb's Jacobian is singular; for RRR it
/// is |sin| of the angle between the links (the elbow), for a lone R held at 0 that of its
/// other two joints.
fn r_limb_margin(limb: &Limb, jm: &[[f64; N]; N]) -> f64 {
    let mut m = [[0.0; N]; N];
    let mut c = 0;
    let mut prev_r: Option<usize> = None;
    for (col, &k) in limb.free().iter().enumerate() {
        let v = if matches!(limb.joints[k].kind, JointKind::R) {
            let p = prev_r.replace(col);
            match p {
                Some(p) => [jm[0][p] - jm[0][col], jm[1][p] - jm[1][col]],
                None => continue,
            }
        } else {
            [jm[0][col], jm[1][col]]
        };
        if c < 2 {
            m[0][c] = v[0];
            m[1][c] = v[1];
        }
        c += 1;
    }
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    hadamard_ratio(&m, 2, det)
}

/// One uniform error source.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Source {
    /// The actuated joint of a limb.
    Actuator(usize),
    /// The locked joint of a limb.
    Locked(usize),
    /// A dimension of a limb.
    Param(usize, Param),
}

/// Names the error sources of `m` (the columns of its error Jacobian): each a combination
/// `(uniform source index, weight)` of its uniform sources ([`sources`]). Refused, `m`
/// unchanged, unless every index names a uniform source and every weight is finite, and there
/// are at most [`MAX_SOURCES`].
pub fn set_error_sources(m: &mut Mechanism, es: Vec<(String, Vec<(usize, f64)>)>) -> crate::error::Result<()> {
    use crate::error::Error;
    let n = sources(m).len();
    for (name, terms) in &es {
        if let Some((k, _)) = terms.iter().find(|(k, w)| *k >= n || !w.is_finite()) {
            let rule = format!("must combine the {n} uniform sources with finite weights");
            return Err(Error::invalid(format!("error_sources[{name:?}]"), *k, rule));
        }
    }
    if es.len() > MAX_SOURCES {
        return Err(Error::invalid("error_sources", es.len(), format!("at most {MAX_SOURCES}")));
    }
    m.error_sources = es;
    Ok(())
}

/// The uniform sources, in order: both actuators, then per limb its locked joint and its
/// parameters.
pub fn sources(m: &Mechanism) -> Vec<Source> {
    let mut out = vec![Source::Actuator(0), Source::Actuator(1)];
    for (i, limb) in m.limbs.iter().enumerate() {
        if limb.locked.is_some() {
            out.push(Source::Locked(i));
        }
        out.extend(params(limb).into_iter().map(|p| Source::Param(i, p)));
    }
    out
}

/// The names of the sources the error model reports (the mechanism's own, or the uniform ones).
pub fn source_names(m: &Mechanism) -> Vec<String> {
    if !m.error_sources.is_empty() {
        return m.error_sources.iter().map(|(n, _)| n.clone()).collect();
    }
    let letter = |i: usize| ["A", "B"][i];
    sources(m)
        .into_iter()
        .map(|s| match s {
            Source::Actuator(i) => format!("{}.q{}", letter(i), m.limbs[i].actuated),
            Source::Locked(i) => format!("{}.q{}", letter(i), m.limbs[i].locked.map(|l| l.0).unwrap_or(0)),
            Source::Param(i, p) => chain::param_name(i, p),
        })
        .collect()
}

/// The length that turns an angular joint's error into a displacement at its tip (mm): a Pa's
/// rod, an R's link; 1 for a slider (already in mm) or an R without a link.
fn tip_length(limb: &Limb, k: usize) -> f64 {
    let j = &limb.joints[k];
    match j.kind {
        JointKind::P { .. } => 1.0,
        JointKind::Pa { rod, .. } => rod,
        JointKind::R => {
            let l = j.offset[0].hypot(j.offset[1]);
            if l > 0.0 {
                l
            } else {
                1.0
            }
        }
    }
}

/// ∂F/∂source for every uniform source: rows as in `fk_jacobian`.
fn source_columns(m: &Mechanism, s: &State, out: &mut [[f64; N]; MAX_SOURCES]) -> usize {
    let list = sources(m);
    let mut row0 = [0usize; 2];
    row0[1] = m.limbs[0].n_eq();
    let poses = [pose(&m.limbs[0], &s.q[0]), pose(&m.limbs[1], &s.q[1])];
    for (c, src) in list.iter().enumerate().take(MAX_SOURCES) {
        let (i, col) = match *src {
            Source::Actuator(i) | Source::Locked(i) => {
                let limb = &m.limbs[i];
                let k = if matches!(src, Source::Actuator(_)) {
                    limb.actuated
                } else {
                    limb.locked.map(|l| l.0).unwrap_or(0)
                };
                let col = chain::column(limb, &s.q[i], &poses[i], k);
                let t = tip_length(limb, k);
                (i, [col[0] / t, col[1] / t, col[2] / t])
            }
            Source::Param(i, p) => (i, param_column(&m.limbs[i], &s.q[i], &poses[i], p)),
        };
        out[c] = [0.0; N];
        for (r, v) in col.iter().enumerate().take(m.limbs[i].n_eq()) {
            out[c][row0[i] + r] = *v;
        }
    }
    list.len().min(MAX_SOURCES)
}

/// J_E (eq. 29): dX/d(source) for the reported sources, rows Tx and Ty (ERRATA 5). Returns the
/// number of columns filled, or None at a type-II singularity (J_XE, here the FK Jacobian, is
/// not invertible).
pub fn error_jacobian(m: &Mechanism, s: &State, out: &mut [[f64; MAX_SOURCES]; 2]) -> Option<usize> {
    let (jm, n) = fk_jacobian(m, s);
    let lu = Lu::new(&jm, n);
    if !lu.regular {
        return None;
    }
    let mut cols = [[0.0; N]; MAX_SOURCES];
    let count = source_columns(m, s, &mut cols);
    let mut uniform = [[0.0; MAX_SOURCES]; 2];
    for (c, col) in cols.iter_mut().enumerate().take(count) {
        lu.solve(col);
        uniform[0][c] = -col[0];
        uniform[1][c] = -col[1];
    }
    *out = [[0.0; MAX_SOURCES]; 2];
    if m.error_sources.is_empty() {
        *out = uniform;
        return Some(count);
    }
    for (c, (_, terms)) in m.error_sources.iter().enumerate().take(MAX_SOURCES) {
        for &(k, w) in terms {
            for r in 0..2 {
                out[r][c] += w * uniform[r][k];
            }
        }
    }
    Some(m.error_sources.len().min(MAX_SOURCES))
}

/// LECI, LEC, LEP and LER at a state (eqs. 31–34 on J_E), or None at a type-II singularity.
pub fn error_indices(m: &Mechanism, s: &State, norm: Norm) -> Option<ErrorIndices> {
    let mut je = [[0.0; MAX_SOURCES]; 2];
    // Unused columns are zero and change nothing in the Gram matrix of `from_rows`.
    error_jacobian(m, s, &mut je).map(|_| ErrorIndices::from_rows(&je, norm))
}

#[inline]
fn outside(v: f64, r: [f64; 2]) -> bool {
    !(v >= r[0] - LIMIT_TOLERANCE && v <= r[1] + LIMIT_TOLERANCE)
}

/// The position of a limb's footprint along the rail (its slider's carriage or its fixed base).
fn footprint(limb: &Limb, q: f64) -> f64 {
    match limb.rail_direction() {
        Some(dir) => limb.base[0] + dir * q,
        None => limb.base[0],
    }
}

/// The passive joints' limit bits: THETA1 / THETA2 read "a passive joint of limb A / B outside
/// its range" (for the 2-PPa, θ1 and θ2).
pub fn passive_limits(m: &Mechanism, s: &State) -> Reason {
    let mut r = Reason::OK;
    for (i, limb) in m.limbs.iter().enumerate() {
        if limb.passive().into_iter().any(|k| outside(s.q[i][k], limb.joints[k].range)) {
            r |= [Reason::THETA1, Reason::THETA2][i];
        }
    }
    r
}

/// The actuators' limit bits, STROKE_A / STROKE_B (the only ones that change along a row of a
/// rail mechanism).
pub fn actuator_limits(m: &Mechanism, act: [f64; 2]) -> Reason {
    let mut r = Reason::OK;
    for (i, limb) in m.limbs.iter().enumerate() {
        if outside(act[i], limb.joints[limb.actuated].range) {
            r |= [Reason::STROKE_A, Reason::STROKE_B][i];
        }
    }
    r
}

/// The smallest axis distance between a rod of limb A and one of limb B (rods rigid with the
/// platform on both sides excluded); infinite when the limbs lie in different planes.
pub fn interference_distance(m: &Mechanism, s: &State) -> f64 {
    if !m.limbs_coplanar() {
        return f64::INFINITY;
    }
    let mut ra: Vec<Rod> = Vec::with_capacity(12);
    let mut rb: Vec<Rod> = Vec::with_capacity(12);
    chain::rods(&m.limbs[0], &s.q[0], &pose(&m.limbs[0], &s.q[0]), &mut ra);
    chain::rods(&m.limbs[1], &s.q[1], &pose(&m.limbs[1], &s.q[1]), &mut rb);
    let mut best = f64::INFINITY;
    for a in &ra {
        for b in &rb {
            if !(a.on_platform && b.on_platform) {
                best = best.min(segment_distance(a.axis, b.axis));
            }
        }
    }
    best
}

/// Every constraint but the actuators' limits at a state: passive joint limits, base
/// collision, order and interference. They do not change when a rail mechanism's platform
/// moves along X (see `workspace.rs`).
///
/// - **Base collision**, when both limbs' footprints lie on the rail (y = 0; a slider along X or
///   a fixed base): the footprints' gap must be at least the sum of their half lengths
///   (`carriage`), Sec. IV-B's |x_B5 − x_A5| ≥ L3 + L5.
/// - **Order**, when both limbs are actuated by sliders on the rail: footprint A < x_P <
///   footprint B, Sec. IV-B's x_A5 < x_P < x_B5 (it keeps the limbs from crossing over).
/// - **Interference**: rods in one plane closer than the rod diameter (eq. 21, as capsules).
pub fn shape(m: &Mechanism, s: &State) -> Reason {
    let [la, lb] = &m.limbs;
    let mut r = passive_limits(m, s);
    let (fa, fb) = (footprint(la, s.q[0][0]), footprint(lb, s.q[1][0]));
    if la.on_rail() && lb.on_rail() && !((fb - fa).abs() >= la.carriage + lb.carriage - LIMIT_TOLERANCE) {
        r |= Reason::BASE_COLLISION;
    }
    if la.slides_on_rail() && lb.slides_on_rail() && !(fa < s.x[0] && s.x[0] < fb) {
        r |= Reason::ORDER;
    }
    if m.limbs_coplanar() && !(interference_distance(m, s) >= m.rod_diameter) {
        r |= Reason::INTERFERENCE;
    }
    r
}

/// Every constraint at a state.
pub fn check(m: &Mechanism, s: &State) -> Reason {
    shape(m, s) | actuator_limits(m, actuators(m, s))
}

/// The actuated joints' values of a state, [limb A, limb B].
pub fn actuators(m: &Mechanism, s: &State) -> [f64; 2] {
    [s.q[0][m.limbs[0].actuated], s.q[1][m.limbs[1].actuated]]
}

/// The mechanism with its uniform sources moved by `delta` (one entry per `sources(m)`, in mm;
/// angular joints by δ/ℓ, see the module's note), and the actuators' shifts [A, B]: the exact
/// model the error Jacobian linearises, for finite-difference and Monte-Carlo checks.
pub fn perturbed(m: &Mechanism, delta: &[f64]) -> (Mechanism, [f64; 2]) {
    let mut out = m.clone();
    let mut act = [0.0; 2];
    for (src, &d) in sources(m).iter().zip(delta.iter()) {
        match *src {
            Source::Actuator(i) => act[i] = d / tip_length(&m.limbs[i], m.limbs[i].actuated),
            Source::Locked(i) => {
                if let Some((k, v)) = out.limbs[i].locked {
                    out.limbs[i].locked = Some((k, v + d / tip_length(&m.limbs[i], k)));
                }
            }
            Source::Param(i, p) => {
                let l = &mut out.limbs[i];
                match p {
                    Param::Base(a) => l.base[a] += d,
                    Param::Attach(a) => l.attach[a] += d,
                    Param::Offset(k, a) => l.joints[k].offset[a] += d,
                    Param::Rod(k) => {
                        if let JointKind::Pa { rod, half_bar } = l.joints[k].kind {
                            l.joints[k].kind = JointKind::Pa { rod: rod + d, half_bar };
                        }
                    }
                }
            }
        }
    }
    (out, act)
}

/// The reason bits as the general engine reads them: the 2-PPa's bits (so that the two
/// engines' codes compare equal), with names and sentences for any mechanism.
pub const REASONS: [(Reason, &str, &str); 12] = [
    (Reason::REACH_A, "reach_A", "limb A: Newton found no root on its working branch from any start (out of reach)"),
    (Reason::REACH_B, "reach_B", "limb B: Newton found no root on its working branch from any start (out of reach)"),
    (Reason::STROKE_A, "actuator_A", "limb A's actuated joint outside its range"),
    (Reason::STROKE_B, "actuator_B", "limb B's actuated joint outside its range"),
    (Reason::THETA1, "passive_A", "a passive joint of limb A outside its range"),
    (Reason::THETA2, "passive_B", "a passive joint of limb B outside its range"),
    (Reason::BASE_COLLISION, "base_collision", "the limbs' footprints on the rail overlap"),
    (Reason::ORDER, "order", "the platform is not between the two sliders"),
    (Reason::INTERFERENCE, "interference", "rods in one plane closer than the rod diameter"),
    (Reason::NO_ASSEMBLY, "no_assembly", "forward kinematics: Newton found no assembly from any start"),
    (OTHER_BRANCH_A, "other_branch_A", "limb A reaches the point on its other branch only"),
    (OTHER_BRANCH_B, "other_branch_B", "limb B reaches the point on its other branch only"),
];

/// The sentences of the bits set in a reason code, joined by "; ".
pub fn describe(r: Reason) -> String {
    REASONS.iter().filter(|(b, _, _)| r.contains(*b)).map(|(_, _, s)| *s).collect::<Vec<_>>().join("; ")
}
