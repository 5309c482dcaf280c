//! The crate's one error type. Its mapping to Python exceptions lives in `python.rs`.

use crate::reason::Reason;

/// Everything that can go wrong in planar2t's core.
///
/// Variants carry the offending values so that a message can name them.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An argument broke a rule: `name = value: rule`.
    #[error("{name} = {value}: {rule}")]
    InvalidParameter {
        /// The parameter's name, as the user spells it (`L2`, `x_A5_range`, `points`).
        name: String,
        /// The offending value, formatted.
        value: String,
        /// The rule it broke (`must be > 0`, `must be finite`, ...).
        rule: String,
    },
    /// A pose or a joint pair the mechanism cannot take.
    #[error("{what} is unreachable: {}{detail}", reason.describe())]
    Unreachable {
        /// The pose or joints, formatted (`(x_P, y_P) = (110, 90)`).
        what: String,
        /// Which constraints failed.
        reason: Reason,
        /// Extra detail (the violated value), may be empty.
        detail: String,
    },
    /// An allocation the system refused: a map or batch too large for the memory there is.
    #[error("could not allocate {bytes} bytes for {what}")]
    OutOfMemory {
        /// What was being allocated, and what to do instead.
        what: String,
        /// How many bytes were asked for.
        bytes: u64,
    },
    /// A long computation stopped because its [`crate::cancel::Cancel`] flag was set (Ctrl-C).
    #[error("interrupted")]
    Interrupted,
}

impl Error {
    /// Shorthand for [`Error::InvalidParameter`]; numbers are shown as [`num`] shows them.
    pub fn invalid(name: impl Into<String>, value: impl Shown, rule: impl Into<String>) -> Self {
        Error::InvalidParameter { name: name.into(), value: value.shown(), rule: rule.into() }
    }
}

/// A number as Python's `repr` writes it: the shortest digits that read back to the same
/// float, with an exponent outside 1e-4 ≤ |v| < 1e16 (Rust's `{}` would print 1e-300 with
/// three hundred digits).
pub fn num(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e16).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// A bound as a message states it, in scientific notation: `1e9`, `1e-6`.
pub fn sci(v: f64) -> String {
    format!("{v:e}")
}

/// A value as an error message shows it.
pub trait Shown {
    /// The value, formatted for a message.
    fn shown(&self) -> String;
}

impl Shown for f64 {
    fn shown(&self) -> String {
        num(*self)
    }
}

macro_rules! shown_as_display {
    ($($t:ty),*) => {$(
        impl Shown for $t {
            fn shown(&self) -> String {
                self.to_string()
            }
        }
    )*};
}
shown_as_display!(String, &str, &String, usize, u64, i64, i32, u32, i8);

/// The largest length of a design (mm): 1 km. Bounded so that the squares and sums of the
/// kinematics (L², L² − y², …) never overflow or lose every digit.
pub const MAX_LENGTH: f64 = 1e9;

/// The smallest positive length of a design (mm): 1 nm.
pub const MIN_LENGTH: f64 = 1e-6;

/// The largest coordinate of a point or a slider (mm), |v| ≤ 1e12: beyond it x_P ± L loses
/// every digit of the lengths.
pub const MAX_COORDINATE: f64 = 1e12;

/// Refuses a non-finite coordinate, or one beyond ±[`MAX_COORDINATE`].
pub fn coordinate(name: &str, v: f64) -> Result<f64> {
    if v.abs() <= MAX_COORDINATE {
        Ok(v)
    } else if v.is_finite() {
        Err(Error::invalid(name, v, format!("must be within ±{} mm", sci(MAX_COORDINATE))))
    } else {
        Err(Error::invalid(name, v, "must be a finite number"))
    }
}

/// Result with the crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// Refuses a non-finite number.
pub fn finite(name: &str, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::invalid(name, v, "must be a finite number"))
    }
}
