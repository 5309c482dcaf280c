//! The crate's one error type. Its mapping to Python exceptions lives in `python/mod.rs`, in
//! the one `impl From<Error> for PyErr`.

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
    /// A pose of a general mechanism (`crate::mechanism`) it cannot take; its reason bits are
    /// the engine's own (`crate::mechanism::analysis::REASONS`), not the 2-PPa's.
    #[error("{what} is unreachable: {}", crate::mechanism::analysis::describe(*reason))]
    MechanismUnreachable {
        /// The pose, formatted (`(x_P, y_P) = (110, 90)`).
        what: String,
        /// The engine's reason bits.
        reason: Reason,
    },
    /// A quantity that is undefined at a singular pose: `what is why`.
    #[error("{what} is {why}")]
    Singular {
        /// The pose, formatted (`(x_P, y_P) = (0, 0)`).
        what: String,
        /// Which singularity, and what it leaves undefined.
        why: String,
    },
    /// An argument of the wrong kind (a bool for a number, a list for an array, an unknown
    /// keyword): Python's `TypeError`. The message names the argument.
    #[error("{0}")]
    WrongType(String),
    /// An argument whose shape, length or composition is wrong, where `name = value: rule`
    /// does not fit (an array's shape, a count of items, an unknown name). The message names it.
    #[error("{0}")]
    BadArgument(String),
    /// A worker thread of a long call panicked.
    #[error("a worker thread of the computation failed (a bug: please report it)")]
    WorkerFailed,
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

/// Refuses the first value of `rows` (k values a row, row-major) that is not finite or lies
/// beyond ±[`MAX_COORDINATE`], naming it `name[row, column]`: the check of every (N, K) array
/// argument of points, joints or perturbations (mm).
pub fn coordinate_rows(name: &str, rows: &[f64], k: usize) -> Result<()> {
    match rows.iter().position(|v| !(v.abs() <= MAX_COORDINATE)) {
        None => Ok(()),
        Some(i) => Err(bad_coordinate(name, rows, k, i)),
    }
}

/// The error of [`coordinate_rows`] for the value `rows[i]`.
pub fn bad_coordinate(name: &str, rows: &[f64], k: usize, i: usize) -> Error {
    let rule = format!("must be a finite number within ±{} mm", sci(MAX_COORDINATE));
    Error::invalid(format!("{name}[{}, {}]", i / k, i % k), rows[i], rule)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coordinate_rows_names_the_first_bad_value() {
        assert_eq!(coordinate_rows("points", &[0.0, 1.0, -1e12, 1e12], 2), Ok(()));
        let e = coordinate_rows("points", &[0.0, 1.0, 2.0, 1e13], 2).unwrap_err();
        assert_eq!(e.to_string(), "points[1, 1] = 10000000000000: must be a finite number within ±1e12 mm");
        let e = coordinate_rows("perturbations", &[0.0; 7].iter().copied().chain([f64::NAN]).collect::<Vec<_>>(), 7);
        assert_eq!(e.unwrap_err().to_string(), "perturbations[1, 0] = NaN: must be a finite number within ±1e12 mm");
    }
}
