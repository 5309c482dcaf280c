//! Inverse and forward kinematics of the 2-PPa (Sec. III) and its Jacobians (eqs. 19–20).
//!
//! Conventions (Fig. 8): the sliders A5, B5 move on the X axis; θ1 is the slope of rod A3A4 and
//! θ2 that of B3B4, both from +X. The working branch of the inverse kinematics has θ1 acute and
//! θ2 obtuse (ERRATA reading 1: eq. 13's arcsin must be read as π − arcsin). With
//! c₁ = √(L2² − y²) and c₂ = √(L4² − y²):
//!
//! x_A5 = x_P − L3 − L6 − c₁ (eq. 10),  x_B5 = x_P + L5 + L6 + c₂ (eq. 13, x_P1 read as x_P).

use crate::design::Design;
use crate::error::Error;
use crate::reason::Reason;
use crate::trig::atan2;

/// Which solution of eq. 18 the forward kinematics takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AssemblyMode {
    /// y_P > 0: the working mode of the prototype.
    #[default]
    Up,
    /// y_P < 0: the mirror image below the rail.
    Down,
}

impl std::str::FromStr for AssemblyMode {
    type Err = Error;

    /// `"up"` or `"down"`, as the `mode` argument spells them.
    fn from_str(mode: &str) -> Result<Self, Error> {
        match mode {
            "up" => Ok(AssemblyMode::Up),
            "down" => Ok(AssemblyMode::Down),
            _ => Err(Error::invalid("mode", format!("{mode:?}"), "must be \"up\" or \"down\"")),
        }
    }
}

/// A complete configuration: platform point, slider positions and passive angles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Configuration {
    /// Platform point P, X (mm).
    pub x_p: f64,
    /// Platform point P, Y (mm).
    pub y_p: f64,
    /// Slider A5 (mm).
    pub x_a5: f64,
    /// Slider B5 (mm).
    pub x_b5: f64,
    /// Slope of A3A4 (rad).
    pub theta1: f64,
    /// Slope of B3B4 (rad).
    pub theta2: f64,
}

impl Configuration {
    /// Every field NaN: the value a batch call returns for an infeasible point.
    pub const NAN: Configuration = Configuration {
        x_p: f64::NAN,
        y_p: f64::NAN,
        x_a5: f64::NAN,
        x_b5: f64::NAN,
        theta1: f64::NAN,
        theta2: f64::NAN,
    };

    /// η₁ = x_P − x_A5 − L3 − L6 (below eq. 38): the X extent of limb A's rods.
    pub fn eta1(&self, d: &Design) -> f64 {
        self.x_p - self.x_a5 - d.l3 - d.l6
    }

    /// η₂ = x_P − x_B5 + L5 + L6: the X extent of limb B's rods.
    pub fn eta2(&self, d: &Design) -> f64 {
        self.x_p - self.x_b5 + d.l5 + d.l6
    }
}

/// √((L − y)(L + y)): the X extent of a rod of length L at height y, without the cancellation of
/// L² − y² near y = L. NaN when |y| > L.
#[inline(always)]
pub fn rod_run(l: f64, y: f64) -> f64 {
    ((l - y) * (l + y)).sqrt()
}

/// The sliders' positions for platform X `x` and rod runs c₁, c₂ (second lines of eqs. 10, 13).
/// The one expression both the per-pose and the per-row workspace paths evaluate, so that the
/// two agree to the last bit on the stroke limits.
#[inline(always)]
pub fn sliders(d: &Design, x: f64, c1: f64, c2: f64) -> (f64, f64) {
    (x - d.l3 - d.l6 - c1, x + d.l5 + d.l6 + c2)
}

/// Eqs. 10 and 13 on the working branch, geometry only (no joint limits): the reason holds
/// `REACH_A` / `REACH_B` when a limb is too short, and the configuration is then NaN.
///
/// Straight-line code (every value computed, the NaN selected) with [`atan2`] instead of libm's:
/// the batch loops of `batch.rs` inline this very function and vectorise it, so a batch result
/// equals the scalar one to the bit.
#[inline(always)]
pub fn solve_ik(d: &Design, x: f64, y: f64) -> (Configuration, Reason) {
    let reason = reach(d, y);
    let c1 = rod_run(d.l2, y);
    let c2 = rod_run(d.l4, y);
    let (x_a5, x_b5) = sliders(d, x, c1, c2);
    let q = Configuration {
        x_p: x,
        y_p: y,
        x_a5,
        x_b5,
        // atan2(y, c1) is arcsin(y/L2) for c1 ≥ 0; atan2(y, −c2) is π − arcsin(y/L4) (reading 1).
        theta1: atan2(y, c1),
        theta2: atan2(y, -c2),
    };
    (if reason.is_ok() { q } else { Configuration::NAN }, reason)
}

/// The configuration at (0, y) on the working branch, without joint limits (a singular or
/// out-of-range pose is allowed); `Err` with the reach bits when a limb cannot reach height y.
///
/// Everything but the rods' coordinates (J_Q, J_X, J, the indices, the singularity class, the
/// rods' distance) is independent of x_P, the mechanism translating along the rail: taken at
/// x_P = 0 they are the workspace rows' values to the bit, and a large x_P cannot round them
/// away. The scalar and the batch bindings take their configuration here.
#[inline]
pub fn local(d: &Design, y: f64) -> Result<Configuration, Reason> {
    let (q, reach) = solve_ik(d, 0.0, y);
    if reach.is_ok() {
        Ok(q)
    } else {
        Err(reach)
    }
}

/// The reach bits of eqs. 10 and 13 at height y: |y| > L2 or |y| > L4 leaves a limb short.
#[inline(always)]
pub fn reach(d: &Design, y: f64) -> Reason {
    let a = if y.abs() > d.l2 { Reason::REACH_A } else { Reason::OK };
    let b = if y.abs() > d.l4 { Reason::REACH_B } else { Reason::OK };
    a | b
}

/// Eqs. 17–18, geometry only: the platform point for given sliders in the chosen assembly mode.
///
/// With a = x_A5 + L3 + L6 and b = x_B5 − L5 − L6 the limbs' circles are centred at (a, 0) and
/// (b, 0) with radii L2 and L4; eq. 17 is x_P = (a + b)/2 + (L2² − L4²)/(2(b − a)), written so.
/// `NO_ASSEMBLY` when b = a (eq. 17's denominator vanishes: the type-II singularity of Fig. 9(i))
/// or the circles do not meet. Straight-line code, as [`solve_ik`].
#[inline(always)]
pub fn solve_fk(d: &Design, x_a5: f64, x_b5: f64, mode: AssemblyMode) -> (Configuration, Reason) {
    let a = x_a5 + d.l3 + d.l6;
    let b = x_b5 - d.l5 - d.l6;
    let gap = b - a;
    let scale = a.abs() + b.abs() + d.l2 + d.l4;
    // u = x_P − a, the X extent of limb A's rods (η₁).
    let u = 0.5 * gap + 0.5 * (d.l2 - d.l4) * (d.l2 + d.l4) / gap;
    let h2 = (d.l2 - u) * (d.l2 + u);
    let assembles = gap.abs() > 1e-12 * scale && h2 >= 0.0;
    let h = h2.sqrt();
    let y = match mode {
        AssemblyMode::Up => h,
        AssemblyMode::Down => -h,
    };
    let x = a + u;
    let q = Configuration { x_p: x, y_p: y, x_a5, x_b5, theta1: atan2(y, u), theta2: atan2(y, x - b) };
    if assembles {
        (q, Reason::OK)
    } else {
        (Configuration::NAN, Reason::NO_ASSEMBLY)
    }
}

/// J_Q and J_X of eq. 19 as printed: J_Q = diag(−η₁, −η₂), J_X = [[η₁, y], [η₂, y]].
pub fn jq_jx(d: &Design, q: &Configuration) -> ([[f64; 2]; 2], [[f64; 2]; 2]) {
    let (e1, e2) = (q.eta1(d), q.eta2(d));
    ([[-e1, 0.0], [0.0, -e2]], [[e1, q.y_p], [e2, q.y_p]])
}

/// The kinematic Jacobian J with q̇ = J ẋ, [ẋ_A5, ẋ_B5] = J [ẋ_P, ẏ_P].
///
/// Differentiating eqs. 14–15 gives J_Q q̇ + J_X ẋ = 0 with J_Q, J_X as printed, so J = −J_Q⁻¹ J_X
/// = [[1, y/η₁], [1, y/η₂]]; eq. 20 drops the sign, which no norm-based index sees.
/// Entries are infinite at a type-I singularity (η₁ = 0 or η₂ = 0).
#[inline]
pub fn jacobian(d: &Design, q: &Configuration) -> [[f64; 2]; 2] {
    [[1.0, q.y_p / q.eta1(d)], [1.0, q.y_p / q.eta2(d)]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn experiment_start_matches_the_paper() {
        // Sec. V: X = (110, 90) in the model frame; with the 17.5 mm offset, 83.911 and 171.09 mm.
        let (q, r) = solve_ik(&Design::paper(), 110.0, 90.0);
        assert!(r.is_ok());
        assert!((q.x_a5 + 17.5 - 83.911011).abs() < 5e-7, "{}", q.x_a5 + 17.5);
        assert!((q.x_b5 + 17.5 - 171.088989).abs() < 5e-7, "{}", q.x_b5 + 17.5);
        assert!(q.theta1 < std::f64::consts::FRAC_PI_2 && q.theta2 > std::f64::consts::FRAC_PI_2);
    }

    #[test]
    fn round_trip_on_asymmetric_designs() {
        let designs = [
            Design::paper(),
            Design::with_lengths(220.0, 90.0, 15.0, 120.0, 25.0, 7.0, 4.0, [0, 0]).unwrap(),
            Design::with_lengths(300.0, 140.0, 30.0, 110.0, 20.0, -40.0, 6.0, [0, 1]).unwrap(),
        ];
        for d in designs {
            for i in 0..40 {
                for j in 1..40 {
                    let x = 40.0 + 3.0 * i as f64;
                    let y = (d.l2.min(d.l4)) * j as f64 / 41.0;
                    let (q, r) = solve_ik(&d, x, y);
                    assert!(r.is_ok());
                    let (p, r) = solve_fk(&d, q.x_a5, q.x_b5, AssemblyMode::Up);
                    assert!(r.is_ok(), "{d:?} {x} {y}");
                    assert!((p.x_p - x).abs() < 1e-9 && (p.y_p - y).abs() < 1e-9, "{p:?} vs {x} {y}");
                    assert!((p.theta1 - q.theta1).abs() < 1e-9 && (p.theta2 - q.theta2).abs() < 1e-9);
                }
            }
        }
    }

    #[test]
    fn jacobian_matches_finite_differences_of_ik() {
        let d = Design::with_lengths(220.0, 90.0, 15.0, 120.0, 25.0, 7.0, 4.0, [0, 0]).unwrap();
        let (x, y, h) = (100.0, 60.0, 1e-6);
        let (q, _) = solve_ik(&d, x, y);
        let j = jacobian(&d, &q);
        let (qx, _) = solve_ik(&d, x + h, y);
        let (qy, _) = solve_ik(&d, x, y + h);
        let (qxm, _) = solve_ik(&d, x - h, y);
        let (qym, _) = solve_ik(&d, x, y - h);
        let fd = [
            [(qx.x_a5 - qxm.x_a5) / (2.0 * h), (qy.x_a5 - qym.x_a5) / (2.0 * h)],
            [(qx.x_b5 - qxm.x_b5) / (2.0 * h), (qy.x_b5 - qym.x_b5) / (2.0 * h)],
        ];
        for r in 0..2 {
            for c in 0..2 {
                assert!((j[r][c] - fd[r][c]).abs() < 1e-7, "{j:?} {fd:?}");
            }
        }
    }

    #[test]
    fn local_is_ik_at_x_zero_and_refuses_an_unreachable_height() {
        let d = Design::with_lengths(220.0, 90.0, 15.0, 120.0, 25.0, 7.0, 4.0, [0, 0]).unwrap();
        let q = local(&d, 60.0).unwrap();
        assert_eq!(q, solve_ik(&d, 0.0, 60.0).0);
        // J and the indices do not depend on x_P: the same at (0, y) as at (x, y).
        let (far, _) = solve_ik(&d, 140.0, 60.0);
        assert_eq!(jacobian(&d, &q), jacobian(&d, &far));
        // Above L2 = 90 limb A is short; above L4 = 120 both are.
        assert_eq!(local(&d, 100.0), Err(Reason::REACH_A));
        assert_eq!(local(&d, -130.0), Err(Reason::REACH_A | Reason::REACH_B));
    }

    #[test]
    fn mode_parses_its_two_names_only() {
        assert_eq!("up".parse::<AssemblyMode>(), Ok(AssemblyMode::Up));
        assert_eq!("down".parse::<AssemblyMode>(), Ok(AssemblyMode::Down));
        let e = "Up".parse::<AssemblyMode>().unwrap_err();
        assert_eq!(e.to_string(), r#"mode = "Up": must be "up" or "down""#);
    }

    #[test]
    fn degenerate_denominator_is_detected() {
        let d = Design::paper();
        // b = a: x_B5 − L5 − L6 = x_A5 + L3 + L6, i.e. x_B5 = x_A5 (L6 = −L3 = −L5).
        let (q, r) = solve_fk(&d, 80.0, 80.0, AssemblyMode::Up);
        assert_eq!(r, Reason::NO_ASSEMBLY);
        assert!(q.x_p.is_nan());
        // Circles too far apart.
        assert_eq!(solve_fk(&d, 0.0, 300.0, AssemblyMode::Up).1, Reason::NO_ASSEMBLY);
    }
}
