//! The singularities of Sec. IV-A and Fig. 9: type I (det J_Q = 0), type II (det J_X = 0) and
//! combined, with which case of Fig. 9 a configuration is, and a margin to the nearest one.
//!
//! det J_Q = η₁η₂ and det J_X = y(η₁ − η₂), with η₁ = L2 cos θ1 and η₂ = L4 cos θ2 (eqs. 10, 13).

use crate::error::{finite, sci, Error, Result, MAX_LENGTH};

/// The singularity class of a configuration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SingularityType {
    /// Neither J_Q nor J_X is singular.
    None,
    /// det J_Q = 0 only.
    TypeI,
    /// det J_X = 0 only.
    TypeII,
    /// Both.
    Combined,
}

impl SingularityType {
    /// The name used in the CLI and the Python API.
    pub fn name(self) -> &'static str {
        match self {
            SingularityType::None => "none",
            SingularityType::TypeI => "type I",
            SingularityType::TypeII => "type II",
            SingularityType::Combined => "combined",
        }
    }
}

/// The classification of one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct Singularity {
    /// Type I, II, combined or none.
    pub kind: SingularityType,
    /// The cases of Fig. 9 that hold ('a' … 'i'), in order; 'i' stands for the general
    /// L2 cos θ1 = L4 cos θ2 condition too, drawn in Fig. 9(i) for L2 = L4.
    pub cases: Vec<char>,
    /// |det J_Q| / (L2 L4) = |cos θ1 cos θ2| (0 at type I).
    pub det_jq: f64,
    /// |det J_X| / (L2 L4 ...) normalised as |y (η₁ − η₂)| / (max(L2,L4) (L2 + L4)) (0 at type II).
    pub det_jx: f64,
    /// Distance to the nearest singularity as a number in [0, 1]: the smallest of |cos θ1|,
    /// |cos θ2| (type I), |sin θ1|, |sin θ2| and |η₁ − η₂| / (L2 + L4) (type II); the nearest
    /// singularity is reached when it is 0.
    pub margin: f64,
}

/// Refuses a tolerance of [`classify`] that is not a finite number ≥ 0.
pub fn check_tol(tol: f64) -> Result<f64> {
    if finite("tol", tol)? >= 0.0 {
        Ok(tol)
    } else {
        Err(Error::invalid("tol", tol, "must be >= 0"))
    }
}

/// [`classify`] with its arguments checked, as the Python API takes them: L2, L4 in
/// [0, [`MAX_LENGTH`]] mm, finite angles, [`check_tol`].
pub fn classify_checked(l2: f64, l4: f64, theta1: f64, theta2: f64, tol: f64) -> Result<Singularity> {
    for (n, v) in [("L2", l2), ("L4", l4)] {
        if !(finite(n, v)? >= 0.0 && v <= MAX_LENGTH) {
            return Err(Error::invalid(n, v, format!("must be between 0 and {} mm", sci(MAX_LENGTH))));
        }
    }
    finite("theta1", theta1)?;
    finite("theta2", theta2)?;
    Ok(classify(l2, l4, theta1, theta2, check_tol(tol)?))
}

/// Classifies a configuration given by the rod lengths and angles (L2 or L4 may be 0, for
/// Fig. 9(f–h)). `tol` is the absolute tolerance on the normalised conditions.
pub fn classify(l2: f64, l4: f64, theta1: f64, theta2: f64, tol: f64) -> Singularity {
    let (s1, c1) = theta1.sin_cos();
    let (s2, c2) = theta2.sin_cos();
    let eta1 = l2 * c1;
    let eta2 = l4 * c2;
    let y = if l2 > 0.0 { l2 * s1 } else { l4 * s2 };
    let scale = l2.max(l4).max(f64::MIN_POSITIVE);
    let lsum = (l2 + l4).max(f64::MIN_POSITIVE);
    // Each factor normalised on its own: scale · lsum underflows to 0 when both rods vanish.
    let zero = |v: f64| v.abs() <= tol;

    let l2_zero = zero(l2 / scale);
    let l4_zero = zero(l4 / scale);
    let type1 = zero(eta1 / scale) || zero(eta2 / scale);
    let y_zero = zero(y / scale);
    let bars_level = zero((eta1 - eta2) / lsum);
    let type2 = y_zero || bars_level || l2_zero || l4_zero;

    let mut cases = Vec::new();
    if !l2_zero && !l4_zero {
        if zero(c1) && s1 > 0.0 {
            cases.push('a');
        }
        if zero(c2) && s2 > 0.0 {
            cases.push('b');
        }
        if y_zero {
            match (c1 < 0.0, c2 < 0.0) {
                (true, true) => cases.push('c'),
                (false, true) => cases.push('d'),
                (false, false) => cases.push('e'),
                (true, false) => {}
            }
        }
        if bars_level && !y_zero {
            cases.push('i');
        }
    } else if l2_zero && l4_zero {
        cases.push('h');
    } else if l2_zero {
        cases.push('f');
    } else {
        cases.push('g');
    }

    let kind = match (type1 || l2_zero || l4_zero, type2) {
        (true, true) => SingularityType::Combined,
        (true, false) => SingularityType::TypeI,
        (false, true) => SingularityType::TypeII,
        (false, false) => SingularityType::None,
    };
    let margin = if l2_zero || l4_zero {
        0.0
    } else {
        c1.abs().min(c2.abs()).min(s1.abs()).min(s2.abs()).min((eta1 - eta2).abs() / lsum)
    };
    Singularity { kind, cases, det_jq: (c1 * c2).abs(), det_jx: ((y / scale) * ((eta1 - eta2) / lsum)).abs(), margin }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    const T: f64 = 1e-9;

    #[test]
    fn classify_checked_refuses_bad_arguments() {
        let ok = classify_checked(100.0, 0.0, 1.0, 2.0, T).unwrap();
        assert_eq!(ok, classify(100.0, 0.0, 1.0, 2.0, T));
        let msg = |r: Result<Singularity>| r.unwrap_err().to_string();
        assert_eq!(msg(classify_checked(-1.0, 1.0, 1.0, 2.0, T)), "L2 = -1: must be between 0 and 1e9 mm");
        assert_eq!(msg(classify_checked(1.0, 2e9, 1.0, 2.0, T)), "L4 = 2000000000: must be between 0 and 1e9 mm");
        assert_eq!(msg(classify_checked(1.0, 1.0, f64::NAN, 2.0, T)), "theta1 = NaN: must be a finite number");
        assert_eq!(msg(classify_checked(1.0, 1.0, 1.0, 2.0, -1e-9)), "tol = -1e-9: must be >= 0");
        assert_eq!(check_tol(0.0), Ok(0.0));
    }

    #[test]
    fn each_case_of_fig9() {
        let c = |l2, l4, t1, t2| classify(l2, l4, t1, t2, T);
        // (a) θ1 = π/2 with L2 ≤ L4: y = L2 = L4 sin θ2.
        let a = c(80.0, 100.0, FRAC_PI_2, PI - (0.8f64).asin());
        assert_eq!((a.kind, a.cases.clone()), (SingularityType::TypeI, vec!['a']));
        let b = c(100.0, 80.0, (0.8f64).asin(), FRAC_PI_2);
        assert_eq!((b.kind, b.cases.clone()), (SingularityType::TypeI, vec!['b']));
        assert_eq!(c(100.0, 100.0, PI, PI).cases, vec!['c']);
        assert_eq!(c(100.0, 100.0, 0.0, PI).kind, SingularityType::TypeII);
        assert_eq!(c(100.0, 100.0, 0.0, PI).cases, vec!['d']);
        assert_eq!(c(100.0, 100.0, 0.0, 0.0).cases, vec!['e']);
        assert_eq!(c(0.0, 100.0, 0.0, PI).cases, vec!['f']);
        assert_eq!(c(100.0, 0.0, 0.0, PI).cases, vec!['g']);
        assert_eq!(c(0.0, 0.0, 0.0, PI).cases, vec!['h']);
        assert_eq!(c(0.0, 100.0, 0.0, PI).kind, SingularityType::Combined);
        let i = c(100.0, 100.0, 1.0, 1.0);
        assert_eq!((i.kind, i.cases.clone()), (SingularityType::TypeII, vec!['i']));
        // Combined: L2 = L4 and θ1 = θ2 = π/2.
        let ab = c(100.0, 100.0, FRAC_PI_2, FRAC_PI_2);
        assert_eq!((ab.kind, ab.cases.clone()), (SingularityType::Combined, vec!['a', 'b', 'i']));
        // A working pose of the prototype is regular, with a positive margin.
        let w = c(100.0, 100.0, (0.8f64).asin(), PI - (0.8f64).asin());
        assert_eq!(w.kind, SingularityType::None);
        assert!((w.margin - 0.6).abs() < 1e-12);
    }
}
