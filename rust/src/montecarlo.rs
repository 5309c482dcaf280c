//! The exact forward kinematics of a perturbed 2-PPa, for the Monte-Carlo check of the
//! first-order error model (eq. 38).
//!
//! Each sample perturbs the seven error sources of eq. 39, in the columns' order of
//! [`crate::indices::ERROR_SOURCES`]: x_A5, x_B5, L2, L3, L4, L5, L6. The platform point of the
//! perturbed mechanism comes from eqs. 17–18 ([`solve_fk`]) on a copy of the design with the
//! perturbed lengths, so a sample's pose error carries every order of the perturbation, not
//! only the linear term J_E δ that the error indices predict.

use crate::cancel::Cancel;
use crate::design::Design;
use crate::error::Result;
use crate::kinematics::{solve_fk, AssemblyMode};
use crate::reason::Reason;
use rayon::prelude::*;

/// Samples below this count run on the calling thread: rayon's start-up would dominate.
const PARALLEL_THRESHOLD: usize = 4096;

/// The design with the link-length errors δ[2..7] added (L2, L3, L4, L5, L6). Not validated: a
/// large perturbation may give a mechanism that does not assemble, which [`solve_fk`] reports.
#[inline]
pub fn perturbed_design(d: &Design, delta: &[f64; 7]) -> Design {
    Design {
        l2: d.l2 + delta[2],
        l3: d.l3 + delta[3],
        l4: d.l4 + delta[4],
        l5: d.l5 + delta[5],
        l6: d.l6 + delta[6],
        ..*d
    }
}

/// The platform point of the perturbed mechanism for one sample: sliders at
/// (x_A5 + δ[0], x_B5 + δ[1]) and lengths perturbed by δ[2..7]; geometry only (joint limits do
/// not apply to an error sample). NaN and `NO_ASSEMBLY` when the perturbed limbs do not meet.
#[inline]
pub fn fk_perturbed_one(d: &Design, joints: [f64; 2], delta: &[f64; 7], mode: AssemblyMode) -> ([f64; 2], Reason) {
    let p = perturbed_design(d, delta);
    let (q, r) = solve_fk(&p, joints[0] + delta[0], joints[1] + delta[1], mode);
    if r.is_ok() {
        ([q.x_p, q.y_p], r)
    } else {
        ([f64::NAN; 2], r)
    }
}

/// [`fk_perturbed_one`] over paired samples (`joints[k]`, `deltas[k]`), in parallel for long
/// batches. The output is in the input order whatever the scheduling.
///
/// Stops early with [`crate::Error::Interrupted`] once `cancel` is set.
///
/// # Panics
/// When the two slices differ in length (the Python wrapper checks this first).
pub fn fk_perturbed(
    d: &Design,
    joints: &[[f64; 2]],
    deltas: &[[f64; 7]],
    mode: AssemblyMode,
    cancel: &Cancel,
) -> Result<Vec<([f64; 2], Reason)>> {
    assert_eq!(joints.len(), deltas.len(), "one perturbation per joint pair");
    let one = |(q, e): (&[f64; 2], &[f64; 7])| {
        if cancel.is_cancelled() {
            ([f64::NAN; 2], Reason::NO_ASSEMBLY)
        } else {
            fk_perturbed_one(d, *q, e, mode)
        }
    };
    let out = if joints.len() >= PARALLEL_THRESHOLD {
        joints.par_iter().zip(deltas.par_iter()).map(one).collect()
    } else {
        joints.iter().zip(deltas.iter()).map(one).collect()
    };
    cancel.check().map(|_| out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::indices::error_jacobian;
    use crate::kinematics::solve_ik;

    fn designs() -> [Design; 2] {
        [Design::paper(), Design::with_lengths(220.0, 90.0, 15.0, 120.0, 25.0, 7.0, 4.0, [0, 0]).unwrap()]
    }

    #[test]
    fn zero_perturbation_returns_the_nominal_pose() {
        for d in designs() {
            let (q, _) = solve_ik(&d, 100.0, 70.0);
            let (p, r) = fk_perturbed_one(&d, [q.x_a5, q.x_b5], &[0.0; 7], AssemblyMode::Up);
            assert!(r.is_ok());
            assert!((p[0] - 100.0).abs() < 1e-10 && (p[1] - 70.0).abs() < 1e-10, "{p:?}");
        }
    }

    #[test]
    fn central_differences_equal_the_error_jacobian_of_eq_38() {
        // ERRATA oracle: J_E is the derivative of the FK with respect to the seven sources.
        let h = 1e-6;
        for d in designs() {
            for (x, y) in [(100.0, 70.0), (90.0, 80.0), (110.0, 60.0)] {
                let (q, _) = solve_ik(&d, x, y);
                let je = error_jacobian(&d, &q);
                for k in 0..7 {
                    let mut e = [0.0; 7];
                    e[k] = h;
                    let (pp, _) = fk_perturbed_one(&d, [q.x_a5, q.x_b5], &e, AssemblyMode::Up);
                    e[k] = -h;
                    let (pm, _) = fk_perturbed_one(&d, [q.x_a5, q.x_b5], &e, AssemblyMode::Up);
                    for i in 0..2 {
                        let fd = (pp[i] - pm[i]) / (2.0 * h);
                        assert!(
                            (fd - je[i][k]).abs() < 1e-6 * (1.0 + je[i][k].abs()),
                            "{d:?} ({x}, {y}) J_E[{i}][{k}] = {} vs {fd}",
                            je[i][k]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn batch_equals_the_per_sample_call_in_order() {
        let d = Design::paper();
        let (q, _) = solve_ik(&d, 97.5, 80.0);
        let n = 2 * PARALLEL_THRESHOLD + 3;
        let joints = vec![[q.x_a5, q.x_b5]; n];
        let deltas: Vec<[f64; 7]> =
            (0..n).map(|k| std::array::from_fn(|j| ((k * 7 + j) as f64 * 0.37).sin() * 0.5)).collect();
        let out = fk_perturbed(&d, &joints, &deltas, AssemblyMode::Up, &crate::cancel::NEVER).unwrap();
        for k in [0, 1, n / 2, n - 1] {
            assert_eq!(out[k].0, fk_perturbed_one(&d, joints[k], &deltas[k], AssemblyMode::Up).0);
        }
    }

    #[test]
    fn a_perturbation_that_breaks_the_mechanism_is_reported() {
        let d = Design::paper();
        let (q, _) = solve_ik(&d, 97.5, 90.0);
        // Shorten both rods far below the height: the circles no longer meet above the rail.
        let (p, r) = fk_perturbed_one(&d, [q.x_a5, q.x_b5], &[0.0, 0.0, -60.0, 0.0, -60.0, 0.0, 0.0], AssemblyMode::Up);
        assert!(r.contains(Reason::NO_ASSEMBLY) && p[0].is_nan());
    }
}
