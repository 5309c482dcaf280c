//! Screw algebra of the type synthesis (Sec. II): twists and wrenches as Plücker 6-vectors,
//! the reciprocal product, spans, reciprocal systems, intersections of twist systems, unions of
//! wrench systems, ranks and readable descriptions.
//!
//! A screw is `[s; s₀]` (ERRATA, "Screw check"): for a twist `s` is the angular velocity and
//! `s₀` the velocity of the point at the origin (`[s_R; r_R × s_R]` for a revolute joint, eq. 4;
//! `[0; s_P]` for a prismatic joint); for a wrench `s` is the force and `s₀` the moment about the
//! origin (`[s_F; r_F × s_F]` for a force, `[0; s_C]` for a couple, eq. 3).
//!
//! The reciprocal product is `$₁ ∘ $₂ = s₁ · s₀₂ + s₂ · s₀₁`: the virtual power of a wrench on a
//! twist (eqs. 5–7). A *system* is a linear span, held as an orthonormal basis (one screw a row).
//!
//! **Tolerance.** Ranks and null spaces come from nalgebra's SVD: a singular value counts when it
//! exceeds `tol · σ_max`, with [`DEFAULT_TOL`] = 1e-9 relative to the largest singular value of
//! the matrix at hand. Twists mix units (rad/s and mm/s), so keep the lengths of one problem in
//! one unit; the relative tolerance makes the rank independent of the overall scale.

use crate::error::{Error, Result};
use nalgebra::DMatrix;

/// A twist or a wrench in Plücker coordinates `[s; s₀]`.
pub type Screw = [f64; 6];

/// The default relative tolerance of ranks and null spaces (of `σ_max`).
pub const DEFAULT_TOL: f64 = 1e-9;

/// A coordinate axis belongs to a span of unit directions when its distance to the span is below
/// this (a direction cosine residual; the bases are orthonormal, so this is scale free).
pub const AXIS_TOL: f64 = 1e-6;

/// Whether a set of screws holds twists (motions) or wrenches (constraints); only descriptions
/// depend on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Rotations `[s; r × s]` and translations `[0; v]`.
    Twist,
    /// Forces `[f; r × f]` and couples `[0; m]`.
    Wrench,
}

impl std::str::FromStr for Kind {
    type Err = Error;

    /// `"twist"` or `"wrench"`, as the `kind` argument spells them.
    fn from_str(kind: &str) -> Result<Self> {
        match kind {
            "twist" => Ok(Kind::Twist),
            "wrench" => Ok(Kind::Wrench),
            _ => Err(Error::invalid("kind", format!("{kind:?}"), "must be \"twist\" or \"wrench\"")),
        }
    }
}

/// `$₁ ∘ $₂ = s₁ · s₀₂ + s₂ · s₀₁`.
pub fn reciprocal_product(a: &Screw, b: &Screw) -> f64 {
    a[0] * b[3] + a[1] * b[4] + a[2] * b[5] + b[0] * a[3] + b[1] * a[4] + b[2] * a[5]
}

/// The tolerance, refused unless finite and in (0, 1).
pub fn check_tol(tol: f64) -> Result<f64> {
    if tol.is_finite() && tol > 0.0 && tol < 1.0 {
        Ok(tol)
    } else {
        Err(Error::invalid("tol", tol, "must be a finite number in (0, 1)"))
    }
}

/// Refuses a screw with a non-finite coordinate, naming it as `name[i]`.
pub fn check_screws(name: &str, screws: &[Screw]) -> Result<()> {
    for (i, s) in screws.iter().enumerate() {
        if let Some(j) = s.iter().position(|v| !v.is_finite()) {
            return Err(Error::invalid(format!("{name}[{i}, {j}]"), s[j], "must be finite"));
        }
    }
    Ok(())
}

/// Orthonormal bases of the row space and of the null space of an `r × c` matrix, split at
/// `tol · σ_max`. The matrix is padded with zero rows to at least `c` rows so that the SVD
/// returns all `c` right singular vectors; nalgebra's order of singular values is not relied on.
fn row_and_null_space(m: &DMatrix<f64>, tol: f64) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let c = m.ncols();
    let r = m.nrows().max(c);
    let padded = DMatrix::from_fn(r, c, |i, j| if i < m.nrows() { m[(i, j)] } else { 0.0 });
    let svd = padded.svd(false, true);
    let v_t = svd.v_t.expect("v_t was requested");
    let sigma_max = svd.singular_values.iter().cloned().fold(0.0, f64::max);
    let (mut row, mut null) = (Vec::new(), Vec::new());
    for (k, &sigma) in svd.singular_values.iter().enumerate() {
        let v: Vec<f64> = (0..c).map(|j| v_t[(k, j)]).collect();
        if sigma_max > 0.0 && sigma > tol * sigma_max {
            row.push(v);
        } else {
            null.push(v);
        }
    }
    (row, null)
}

fn stack(screws: &[Screw]) -> DMatrix<f64> {
    DMatrix::from_fn(screws.len(), 6, |i, j| screws[i][j])
}

fn to_screws(rows: Vec<Vec<f64>>) -> Vec<Screw> {
    rows.into_iter().map(|v| [v[0], v[1], v[2], v[3], v[4], v[5]]).collect()
}

/// An orthonormal basis of the span of `screws` (one screw a row).
pub fn span(screws: &[Screw], tol: f64) -> Vec<Screw> {
    to_screws(row_and_null_space(&stack(screws), tol).0)
}

/// The dimension of the span of `screws`.
pub fn rank(screws: &[Screw], tol: f64) -> usize {
    span(screws, tol).len()
}

/// An orthonormal basis of the ordinary orthogonal complement of the span.
fn complement(screws: &[Screw], tol: f64) -> Vec<Screw> {
    to_screws(row_and_null_space(&stack(screws), tol).1)
}

/// Swaps the halves: `Δ[s; s₀] = [s₀; s]`, so that `a ∘ b = a · Δb`.
fn swap(s: &Screw) -> Screw {
    [s[3], s[4], s[5], s[0], s[1], s[2]]
}

/// The reciprocal system: every screw `x` with `s ∘ x = 0` for all `s` in `screws`, of dimension
/// `6 − rank`. Since `s ∘ x = s · Δx`, it is `Δ` applied to the null space of the stacked screws.
/// A twist system gives its constraint wrenches (eq. 1 → eq. 3), a wrench system its twists (eq. 2).
pub fn reciprocal(screws: &[Screw], tol: f64) -> Vec<Screw> {
    complement(screws, tol).iter().map(swap).collect()
}

/// The intersection of screw systems (the platform's twist system is the intersection of the
/// limbs' twist systems, eq. 2): the null space of the stacked orthogonal complements.
/// An empty list of systems is refused.
pub fn intersection(systems: &[Vec<Screw>], tol: f64) -> Result<Vec<Screw>> {
    if systems.is_empty() {
        return Err(Error::invalid("systems", "[]", "give at least one screw system"));
    }
    let normals: Vec<Screw> = systems.iter().flat_map(|s| complement(s, tol)).collect();
    Ok(complement(&normals, tol))
}

/// The union (sum) of screw systems: the span of all their screws (eq. 1).
pub fn union(systems: &[Vec<Screw>], tol: f64) -> Vec<Screw> {
    let all: Vec<Screw> = systems.iter().flatten().copied().collect();
    span(&all, tol)
}

/// True when both sets span the same system.
pub fn same_system(a: &[Screw], b: &[Screw], tol: f64) -> bool {
    let (ra, rb) = (rank(a, tol), rank(b, tol));
    let both: Vec<Screw> = a.iter().chain(b).copied().collect();
    ra == rb && rank(&both, tol) == ra
}

/// The rank of a general matrix at the module's relative tolerance.
pub fn matrix_rank(m: &DMatrix<f64>, tol: f64) -> usize {
    if m.nrows() == 0 || m.ncols() == 0 {
        return 0;
    }
    row_and_null_space(m, tol).0.len()
}

/// Loop mobility, numerically: the dimension of the joint-rate null space of the closure
/// equations of limbs joining one base to one platform. Every limb's end twist is
/// `Σ_j q̇_j $_j`; the closure asks limb 1's to equal each other limb's, a `6(k − 1) × g`
/// system for `k` limbs and `g` joints; its null space has dimension `g − rank`.
/// `limbs[i]` holds limb `i`'s joint twists at one configuration.
pub fn loop_mobility(limbs: &[Vec<Screw>], tol: f64) -> usize {
    let g: usize = limbs.iter().map(Vec::len).sum();
    if limbs.len() < 2 {
        return g;
    }
    let rows = 6 * (limbs.len() - 1);
    let mut m = DMatrix::zeros(rows, g);
    let mut col = 0;
    for (i, limb) in limbs.iter().enumerate() {
        for t in limb {
            for (j, v) in t.iter().enumerate() {
                if i == 0 {
                    for block in 0..limbs.len() - 1 {
                        m[(6 * block + j, col)] = *v;
                    }
                } else {
                    m[(6 * (i - 1) + j, col)] = -*v;
                }
            }
            col += 1;
        }
    }
    g - matrix_rank(&m, tol)
}

/// A system split into its free part (couples of a wrench system, translations of a twist
/// system: the screws `[0; v]` it holds) and its line part (forces or rotations).
#[derive(Debug, Clone, PartialEq)]
pub struct Decomposition {
    /// Orthonormal directions `v` of the free screws `[0; v]` the system holds.
    pub free: Vec<[f64; 3]>,
    /// Orthonormal directions `s` of the remaining screws (the span of the systems' `s` parts).
    pub lines: Vec<[f64; 3]>,
}

/// The `k` right singular vectors of an `r × 3` matrix with the largest singular values.
fn leading_directions(m: &DMatrix<f64>, k: usize) -> Vec<[f64; 3]> {
    if k == 0 {
        return Vec::new();
    }
    let padded = DMatrix::from_fn(m.nrows().max(3), 3, |i, j| if i < m.nrows() { m[(i, j)] } else { 0.0 });
    let svd = padded.svd(false, true);
    let v_t = svd.v_t.expect("v_t was requested");
    let mut order: Vec<usize> = (0..3).collect();
    order.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
    order.iter().take(k).map(|&i| [v_t[(i, 0)], v_t[(i, 1)], v_t[(i, 2)]]).collect()
}

/// The free and line parts of the span of `screws`.
pub fn decompose(screws: &[Screw], tol: f64) -> Decomposition {
    let basis = span(screws, tol);
    let free_space: Vec<Screw> = (0..3)
        .map(|k| {
            let mut e = [0.0; 6];
            e[3 + k] = 1.0;
            e
        })
        .collect();
    let free = intersection(&[basis.clone(), free_space], tol).expect("two systems");
    // The s parts span exactly dim S − dim F directions. Their rank is taken from that count, not
    // from a threshold relative to their own (possibly round-off sized) largest singular value.
    let s_parts = DMatrix::from_fn(basis.len(), 3, |i, j| basis[i][j]);
    let lines = leading_directions(&s_parts, basis.len() - free.len());
    Decomposition { free: free.iter().map(|f| [f[3], f[4], f[5]]).collect(), lines }
}

const AXES: [char; 3] = ['X', 'Y', 'Z'];

/// The coordinate axes a span of orthonormal directions is spanned by, or `None` when it is not
/// spanned by coordinate axes.
fn axes_of(dirs: &[[f64; 3]]) -> Option<Vec<char>> {
    let inside: Vec<char> = (0..3)
        .filter(|&k| {
            // distance² of e_k to the span = 1 − Σ (d · e_k)²
            let proj: f64 = dirs.iter().map(|d| d[k] * d[k]).sum();
            (1.0 - proj).abs().sqrt() < AXIS_TOL
        })
        .map(|k| AXES[k])
        .collect();
    (inside.len() == dirs.len()).then_some(inside)
}

fn vector_text(d: &[f64; 3]) -> String {
    // Sign-normalised so that one direction reads one way.
    let k = (0..3).find(|&k| d[k].abs() > AXIS_TOL).unwrap_or(0);
    let s = if d[k] < 0.0 { -1.0 } else { 1.0 };
    // Components that print as zero print without a sign.
    let c: Vec<String> =
        d.iter().map(|v| s * v).map(|v| format!("{:.3}", if v.abs() < 5e-4 { 0.0 } else { v })).collect();
    format!("({})", c.join(", "))
}

/// Names of directions: axis letters when the span is spanned by coordinate axes, else vectors.
fn direction_names(dirs: &[[f64; 3]]) -> Vec<String> {
    match axes_of(dirs) {
        Some(axes) => axes.iter().map(|a| a.to_string()).collect(),
        None => dirs.iter().map(vector_text).collect(),
    }
}

fn part_text(n: usize, noun: &str, preposition: &str, dirs: &[[f64; 3]]) -> String {
    let plural = if n == 1 { "" } else { "s" };
    if n == 3 {
        format!("3 {noun}{plural}")
    } else {
        format!("{n} {noun}{plural} {preposition} {}", direction_names(dirs).join(", "))
    }
}

/// A readable description: "3 couples + 1 force along Z", "2 translations along X, Y + 1 rotation
/// about Z", "none" for the zero system. Directions are named by axis when the part is spanned
/// by coordinate axes, else given as unit vectors.
pub fn describe(screws: &[Screw], kind: Kind, tol: f64) -> String {
    let d = decompose(screws, tol);
    let (free_noun, free_prep, line_noun, line_prep) = match kind {
        Kind::Wrench => ("couple", "about", "force", "along"),
        Kind::Twist => ("translation", "along", "rotation", "about"),
    };
    let mut parts = Vec::new();
    if !d.free.is_empty() {
        parts.push(part_text(d.free.len(), free_noun, free_prep, &d.free));
    }
    if !d.lines.is_empty() {
        parts.push(part_text(d.lines.len(), line_noun, line_prep, &d.lines));
    }
    if parts.is_empty() {
        "none".to_string()
    } else {
        parts.join(" + ")
    }
}

/// The motion type of a twist system: `Tx`, `Ty`, `Tz` for its translations and `Rx`, `Ry`, `Rz`
/// for the directions of its rotations (whatever their axes' positions), translations first;
/// a direction off the coordinate axes reads `T(0.600, 0.800, 0.000)`.
pub fn motion_labels(twists: &[Screw], tol: f64) -> Vec<String> {
    let d = decompose(twists, tol);
    let label = |prefix: char, dirs: &[[f64; 3]]| -> Vec<String> {
        match axes_of(dirs) {
            Some(axes) => axes.iter().map(|a| format!("{prefix}{}", a.to_ascii_lowercase())).collect(),
            None => dirs.iter().map(|v| format!("{prefix}{}", vector_text(v))).collect(),
        }
    };
    let mut out = label('T', &d.free);
    out.extend(label('R', &d.lines));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const TX: Screw = [0., 0., 0., 1., 0., 0.];

    #[test]
    fn kind_parses_its_two_names_only() {
        assert_eq!("twist".parse::<Kind>(), Ok(Kind::Twist));
        assert_eq!("wrench".parse::<Kind>(), Ok(Kind::Wrench));
        assert_eq!("force".parse::<Kind>().unwrap_err().to_string(), r#"kind = "force": must be "twist" or "wrench""#);
    }
    const TY: Screw = [0., 0., 0., 0., 1., 0.];

    /// A revolute joint about Z through (x, y): [e_z; r × e_z] (eq. 4).
    fn rz(x: f64, y: f64) -> Screw {
        [0., 0., 1., y, -x, 0.]
    }

    fn planar_p(phi: f64) -> Screw {
        [0., 0., 0., phi.cos(), phi.sin(), 0.]
    }

    #[test]
    fn reciprocal_product_is_symmetric_and_vanishes_for_a_couple_on_a_translation() {
        let a = [0.3, -1.0, 2.0, 0.5, 0.1, -0.7];
        let b = [1.0, 0.2, -0.4, 3.0, 0.0, 1.5];
        assert_eq!(reciprocal_product(&a, &b), reciprocal_product(&b, &a));
        assert_eq!(reciprocal_product(&TX, &[0., 0., 0., 0., 0., 1.]), 0.0);
    }

    #[test]
    fn the_2t_wrench_system_is_three_couples_and_a_z_force() {
        // eq. 2 → eq. 3
        let w = reciprocal(&[TX, TY], DEFAULT_TOL);
        assert_eq!(w.len(), 4);
        assert_eq!(describe(&w, Kind::Wrench, DEFAULT_TOL), "3 couples + 1 force along Z");
        for t in [TX, TY] {
            for s in &w {
                assert!(reciprocal_product(&t, s).abs() < 1e-12);
            }
        }
        // and back: the reciprocal of the wrenches is the twist system
        let t = reciprocal(&w, DEFAULT_TOL);
        assert!(same_system(&t, &[TX, TY], DEFAULT_TOL));
        assert_eq!(motion_labels(&t, DEFAULT_TOL), ["Tx", "Ty"]);
    }

    #[test]
    fn planar_rrr_has_the_planar_twist_system_without_the_z_couple() {
        let t = span(&[rz(0., 0.), rz(40., 10.), rz(-20., 70.)], DEFAULT_TOL);
        assert_eq!(t.len(), 3);
        assert_eq!(motion_labels(&t, DEFAULT_TOL), ["Tx", "Ty", "Rz"]);
        let w = reciprocal(&t, DEFAULT_TOL);
        assert_eq!(describe(&w, Kind::Wrench, DEFAULT_TOL), "2 couples about X, Y + 1 force along Z");
    }

    #[test]
    fn intersection_of_a_translational_and_a_planar_limb_is_2t() {
        let pp = vec![planar_p(0.3), planar_p(1.9)];
        let rrr = vec![rz(0., 0.), rz(40., 10.), rz(-20., 70.)];
        let i = intersection(&[pp.clone(), rrr.clone()], DEFAULT_TOL).unwrap();
        assert_eq!(motion_labels(&i, DEFAULT_TOL), ["Tx", "Ty"]);
        let wrenches = union(&[reciprocal(&pp, DEFAULT_TOL), reciprocal(&rrr, DEFAULT_TOL)], DEFAULT_TOL);
        assert!(same_system(&i, &reciprocal(&wrenches, DEFAULT_TOL), DEFAULT_TOL));
        assert_eq!(loop_mobility(&[pp, rrr], DEFAULT_TOL), 2);
    }

    #[test]
    fn two_joint_r_limbs_leave_one_translation() {
        let rp = vec![rz(10., 20.), planar_p(0.7)];
        let pp = vec![planar_p(0.3), planar_p(1.9)];
        let i = intersection(&[pp, rp], DEFAULT_TOL).unwrap();
        assert_eq!(i.len(), 1);
        assert_eq!(describe(&i, Kind::Twist, DEFAULT_TOL), "1 translation along (0.765, 0.644, 0.000)");
    }

    #[test]
    fn rank_is_scale_free_and_zero_for_nothing() {
        assert_eq!(rank(&[], DEFAULT_TOL), 0);
        assert_eq!(rank(&[[0.0; 6]], DEFAULT_TOL), 0);
        assert_eq!(reciprocal(&[], DEFAULT_TOL).len(), 6);
        let big: Vec<Screw> = [rz(1e3, 2e3), rz(-5e2, 7e2)].iter().map(|s| s.map(|v| v * 1e6)).collect();
        assert_eq!(rank(&big, DEFAULT_TOL), 2);
        assert_eq!(describe(&[], Kind::Twist, DEFAULT_TOL), "none");
    }

    #[test]
    fn bad_tolerance_and_empty_intersection_are_refused() {
        assert!(check_tol(0.0).is_err());
        assert!(check_tol(f64::NAN).is_err());
        assert!(intersection(&[], DEFAULT_TOL).is_err());
        assert!(check_screws("s", &[[0., f64::INFINITY, 0., 0., 0., 0.]]).is_err());
    }
}
