//! Reason codes: which constraints of Sec. IV-B a pose or a joint pair violates, as a bit mask.
//!
//! Batch calls return one code per point (0 = feasible) next to NaN values; scalar calls turn a
//! non-zero code into [`crate::Error::Unreachable`].

/// A bit mask of violated constraints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Reason(pub u32);

impl Reason {
    /// No constraint violated.
    pub const OK: Reason = Reason(0);
    /// |y_P| > L2: limb A cannot reach (eq. 10 has no real θ1).
    pub const REACH_A: Reason = Reason(1 << 0);
    /// |y_P| > L4: limb B cannot reach (eq. 13 has no real θ2).
    pub const REACH_B: Reason = Reason(1 << 1);
    /// x_A5 outside its stroke range.
    pub const STROKE_A: Reason = Reason(1 << 2);
    /// x_B5 outside its stroke range.
    pub const STROKE_B: Reason = Reason(1 << 3);
    /// θ1 outside its range.
    pub const THETA1: Reason = Reason(1 << 4);
    /// θ2 outside its range.
    pub const THETA2: Reason = Reason(1 << 5);
    /// Base bars A1A3 and B1B3 collide: |x_B5 − x_A5| < L3 + L5 (Sec. IV-B).
    pub const BASE_COLLISION: Reason = Reason(1 << 6);
    /// The platform is not between the sliders: x_A5 < x_P < x_B5 fails (Sec. IV-B).
    pub const ORDER: Reason = Reason(1 << 7);
    /// Two rods in one plane come closer than the rod diameter (eq. 21, as capsules).
    pub const INTERFERENCE: Reason = Reason(1 << 8);
    /// Forward kinematics: the two circles of eqs. 14–15 do not meet, or eq. 17's denominator
    /// vanishes (x_B5 = x_A5 + L3 + L5 + 2 L6, a type-II singularity).
    pub const NO_ASSEMBLY: Reason = Reason(1 << 9);
    /// Batch forms of the per-pose quantities: the pose is reachable but singular, so the
    /// quantity is undefined there (J at type I, J_E and the indices at type II). Not a
    /// constraint of Sec. IV-B, hence not in [`Reason::ALL`]: no workspace map ever sets it.
    pub const SINGULAR: Reason = Reason(1 << 10);

    /// Every flag with its name, in bit order.
    pub const ALL: [(Reason, &'static str); 10] = [
        (Reason::REACH_A, "reach_A"),
        (Reason::REACH_B, "reach_B"),
        (Reason::STROKE_A, "stroke_A"),
        (Reason::STROKE_B, "stroke_B"),
        (Reason::THETA1, "theta1"),
        (Reason::THETA2, "theta2"),
        (Reason::BASE_COLLISION, "base_collision"),
        (Reason::ORDER, "order"),
        (Reason::INTERFERENCE, "interference"),
        (Reason::NO_ASSEMBLY, "no_assembly"),
    ];

    /// True when no bit is set.
    pub fn is_ok(self) -> bool {
        self.0 == 0
    }

    /// True when every bit of `other` is set in `self`.
    pub fn contains(self, other: Reason) -> bool {
        self.0 & other.0 == other.0
    }

    /// The names of the set bits.
    pub fn names(self) -> Vec<&'static str> {
        Reason::named().filter(|(r, _)| self.contains(*r)).map(|(_, n)| *n).collect()
    }

    /// The constraints of [`Reason::ALL`], then [`Reason::SINGULAR`].
    fn named() -> impl Iterator<Item = &'static (Reason, &'static str)> {
        Reason::ALL.iter().chain(std::iter::once(&(Reason::SINGULAR, "singular")))
    }

    /// A human-readable list of the violated constraints.
    pub fn describe(self) -> String {
        let descriptions: Vec<&str> =
            Reason::named().filter(|(r, _)| self.contains(*r)).map(|(r, _)| r.sentence()).collect();
        descriptions.join("; ")
    }

    fn sentence(self) -> &'static str {
        match self {
            Reason::REACH_A => "limb A cannot reach (|y_P| > L2)",
            Reason::REACH_B => "limb B cannot reach (|y_P| > L4)",
            Reason::STROKE_A => "x_A5 outside its stroke range",
            Reason::STROKE_B => "x_B5 outside its stroke range",
            Reason::THETA1 => "theta1 outside its range",
            Reason::THETA2 => "theta2 outside its range",
            Reason::BASE_COLLISION => "base bars collide (|x_B5 - x_A5| < L3 + L5)",
            Reason::ORDER => "platform not between the sliders (x_A5 < x_P < x_B5 fails)",
            Reason::INTERFERENCE => "rods interfere (distance < rod diameter)",
            Reason::NO_ASSEMBLY => "no assembly (the limbs' circles do not meet)",
            Reason::SINGULAR => "the pose is singular (the quantity is undefined there)",
            _ => "unknown constraint",
        }
    }
}

impl std::ops::BitOr for Reason {
    type Output = Reason;
    fn bitor(self, rhs: Reason) -> Reason {
        Reason(self.0 | rhs.0)
    }
}

impl std::ops::BitOrAssign for Reason {
    fn bitor_assign(&mut self, rhs: Reason) {
        self.0 |= rhs.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_follow_bits() {
        let r = Reason::STROKE_A | Reason::INTERFERENCE;
        assert_eq!(r.names(), vec!["stroke_A", "interference"]);
        assert!(r.describe().contains("x_A5"));
        assert!(Reason::OK.is_ok());
        assert_eq!((Reason::SINGULAR | Reason::REACH_A).names(), vec!["reach_A", "singular"]);
        assert!(Reason::SINGULAR.describe().contains("singular"));
    }
}
