//! The dimensions and limits of a 2-PPa robot (Fig. 3(f), Fig. 8), and their validation.
//!
//! Units: millimetres and radians. Limb A is the left PPa chain (slider A5, parallelogram
//! A1A2A4A3 of rod length L2 and bar length 2·L3), limb B the right one (B5, B1B2B4B3, L4, 2·L5).
//! L6 is the X distance from A4 (or B2) to the platform point P; it may be negative.

use crate::error::{finite, num, sci, Error, Result, MAX_LENGTH, MIN_LENGTH};
use std::f64::consts::PI;

/// An interval of a joint variable, both ends inclusive.
pub type Range = [f64; 2];

/// A 2-PPa design: link lengths, rod diameter, joint ranges and the limbs' planes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Design {
    /// Length of the base rail; the sliders' default strokes are placed on [0, L1].
    pub l1: f64,
    /// Rod length of limb A's parallelogram (A1A2 = A3A4).
    pub l2: f64,
    /// Half length of limb A's bars (A1A3 = A2A4 = 2·L3).
    pub l3: f64,
    /// Rod length of limb B's parallelogram (B1B2 = B3B4).
    pub l4: f64,
    /// Half length of limb B's bars (B1B3 = B2B4 = 2·L5).
    pub l5: f64,
    /// X offset from A4 (and B2) to P; the prototype has L6 = −L3.
    pub l6: f64,
    /// Diameter of the cylindrical rods, for the interference check of eq. 21.
    pub rod_diameter: f64,
    /// Stroke of slider A5.
    pub x_a5_range: Range,
    /// Stroke of slider B5.
    pub x_b5_range: Range,
    /// Range of θ1, the slope of A3A4 from +X.
    pub theta1_range: Range,
    /// Range of θ2, the slope of B3B4 from +X.
    pub theta2_range: Range,
    /// The plane (layer along Z) of each limb; rods of the two limbs can touch only when equal.
    pub limb_planes: [i32; 2],
}

impl Default for Design {
    fn default() -> Self {
        Design::paper()
    }
}

impl Design {
    /// The prototype of Sec. IV-B: L1 = 195, L2 = L4 = 100, L3 = L5 = 22.5, L6 = −L3 (mm),
    /// 4 mm rods, L3 ≤ x_A5 ≤ L1 − 2L3, 2L3 ≤ x_B5 ≤ L1 − L3, π/36 ≤ θ1 ≤ 17π/36,
    /// 19π/36 ≤ θ2 ≤ 35π/36, limbs in different planes (the paper's "not in the same plane").
    pub fn paper() -> Design {
        Design::with_lengths(195.0, 100.0, 22.5, 100.0, 22.5, -22.5, 4.0, [0, 1])
            .expect("the paper's prototype is valid")
    }

    /// A design from its lengths, with the paper's rules for the ranges generalised to
    /// asymmetric limbs: x_A5 ∈ [L3, L1 − L3 − L5], x_B5 ∈ [L3 + L5, L1 − L5] (the paper's
    /// ranges when L3 = L5), and the paper's angle ranges.
    #[allow(clippy::too_many_arguments)]
    pub fn with_lengths(
        l1: f64,
        l2: f64,
        l3: f64,
        l4: f64,
        l5: f64,
        l6: f64,
        rod_diameter: f64,
        limb_planes: [i32; 2],
    ) -> Result<Design> {
        Design::with_ranges(l1, l2, l3, l4, l5, l6, rod_diameter, limb_planes, [None; 4])
    }

    /// As [`Design::with_lengths`], with the ranges (x_A5, x_B5, θ1, θ2) given where `Some`. When a
    /// derived stroke would be empty the error names L1, the length that is too short.
    #[allow(clippy::too_many_arguments)]
    pub fn with_ranges(
        l1: f64,
        l2: f64,
        l3: f64,
        l4: f64,
        l5: f64,
        l6: f64,
        rod_diameter: f64,
        limb_planes: [i32; 2],
        ranges: [Option<Range>; 4],
    ) -> Result<Design> {
        let d = Design {
            l1,
            l2,
            l3,
            l4,
            l5,
            l6,
            rod_diameter,
            x_a5_range: ranges[0].unwrap_or([l3, l1 - l3 - l5]),
            x_b5_range: ranges[1].unwrap_or([l3 + l5, l1 - l5]),
            theta1_range: ranges[2].unwrap_or([PI / 36.0, 17.0 * PI / 36.0]),
            theta2_range: ranges[3].unwrap_or([19.0 * PI / 36.0, 35.0 * PI / 36.0]),
            limb_planes,
        };
        d.validate_lengths()?;
        let short = (ranges[0].is_none() && l1 < 2.0 * l3 + l5) || (ranges[1].is_none() && l1 < l3 + 2.0 * l5);
        if short {
            let need = (2.0 * l3 + l5).max(l3 + 2.0 * l5);
            return Err(Error::invalid(
                "L1",
                l1,
                format!("must be at least max(2·L3 + L5, L3 + 2·L5) = {} mm for the default strokes; or give the stroke ranges", num(need)),
            ));
        }
        d.validate()?;
        Ok(d)
    }

    /// Checks every rule; the error names the parameter, its value and the rule.
    pub fn validate(&self) -> Result<()> {
        self.validate_lengths()?;
        self.validate_ranges()
    }

    fn validate_lengths(&self) -> Result<()> {
        let bounds = format!("must be between {} and {} mm", sci(MIN_LENGTH), sci(MAX_LENGTH));
        for (name, v) in [("L1", self.l1), ("L2", self.l2), ("L3", self.l3), ("L4", self.l4), ("L5", self.l5)] {
            if !(finite(name, v)? > 0.0) {
                return Err(Error::invalid(name, v, "must be > 0 mm"));
            }
            if !(MIN_LENGTH..=MAX_LENGTH).contains(&v) {
                return Err(Error::invalid(name, v, bounds));
            }
        }
        if !(finite("L6", self.l6)?.abs() <= MAX_LENGTH) {
            return Err(Error::invalid("L6", self.l6, format!("must be within ±{} mm", sci(MAX_LENGTH))));
        }
        if !(finite("rod_diameter", self.rod_diameter)? >= 0.0) {
            return Err(Error::invalid("rod_diameter", self.rod_diameter, "must be >= 0 mm"));
        }
        if !(self.rod_diameter <= MAX_LENGTH) {
            return Err(Error::invalid(
                "rod_diameter",
                self.rod_diameter,
                format!("must be at most {} mm", sci(MAX_LENGTH)),
            ));
        }
        Ok(())
    }

    fn validate_ranges(&self) -> Result<()> {
        for (name, r) in [("x_A5_range", self.x_a5_range), ("x_B5_range", self.x_b5_range)] {
            check_range(name, r)?;
            if r[0] < 0.0 || r[1] > self.l1 {
                return Err(Error::invalid(
                    name,
                    fmt_range(r),
                    format!("must lie within [0, L1] = [0, {}]", num(self.l1)),
                ));
            }
        }
        for (name, r) in [("theta1_range", self.theta1_range), ("theta2_range", self.theta2_range)] {
            check_range(name, r)?;
            if r[0] < -PI || r[1] > PI {
                return Err(Error::invalid(name, fmt_range(r), "must lie within [-pi, pi] rad"));
            }
        }
        Ok(())
    }

    /// True when rods of limb A and limb B lie in one plane and so can touch.
    pub fn limbs_coplanar(&self) -> bool {
        self.limb_planes[0] == self.limb_planes[1]
    }

    /// True for L2 = L4 and L3 = L5: the mirror-symmetric case of eq. 25.
    pub fn is_symmetric(&self) -> bool {
        self.l2 == self.l4 && self.l3 == self.l5
    }
}

fn check_range(name: &str, r: Range) -> Result<()> {
    if !(r[0].is_finite() && r[1].is_finite()) {
        return Err(Error::invalid(name, fmt_range(r), "ends must be finite numbers"));
    }
    if r[0] > r[1] {
        return Err(Error::invalid(name, fmt_range(r), "must be ordered (low <= high)"));
    }
    Ok(())
}

pub(crate) fn fmt_range(r: Range) -> String {
    format!("[{}, {}]", num(r[0]), num(r[1]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_prototype_ranges_are_the_papers() {
        let d = Design::paper();
        assert_eq!(d.x_a5_range, [22.5, 150.0]);
        assert_eq!(d.x_b5_range, [45.0, 172.5]);
        assert!(!d.limbs_coplanar());
        assert!(d.is_symmetric());
    }

    #[test]
    fn bad_lengths_are_refused_by_name() {
        let e = Design::with_lengths(195.0, -1.0, 22.5, 100.0, 22.5, -22.5, 4.0, [0, 1]).unwrap_err();
        assert!(e.to_string().starts_with("L2 = -1"), "{e}");
        let e = Design::with_lengths(195.0, 100.0, 22.5, f64::NAN, 22.5, -22.5, 4.0, [0, 1]).unwrap_err();
        assert!(e.to_string().contains("L4"), "{e}");
        let mut d = Design::paper();
        d.theta1_range = [1.0, 0.5];
        assert!(d.validate().unwrap_err().to_string().contains("theta1_range"));
    }

    #[test]
    fn lengths_are_bounded_and_named_with_short_numbers() {
        let e = Design::with_lengths(1e-300, 100.0, 22.5, 100.0, 22.5, -22.5, 4.0, [0, 1]).unwrap_err();
        assert_eq!(e.to_string(), "L1 = 1e-300: must be between 1e-6 and 1e9 mm");
        let e = Design::with_lengths(195.0, 1e200, 22.5, 1e200, 22.5, -22.5, 4.0, [0, 1]).unwrap_err();
        assert!(e.to_string().starts_with("L2 = 1e200: "), "{e}");
        assert!(Design::with_lengths(195.0, 100.0, 22.5, 100.0, 22.5, -2e9, 4.0, [0, 1]).is_err());
    }
}
