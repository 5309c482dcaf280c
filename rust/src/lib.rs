//! # planar2t core
//!
//! Kinematics, singularities, workspace and performance indices of the 2-PPa planar parallel
//! robot with pure translations (Zou et al., Fig. 3(f)), and the screw algebra of its type
//! synthesis. Pure Rust; the Python bindings live in `python/` behind the `python` feature.
//!
//! Units are millimetres and radians throughout. Equation numbers cite the paper; `ERRATA n`
//! cites the readings in `docs/errata.md` under which its numbers reproduce.

#![warn(missing_docs)]
// `!(v >= lo)` is how a NaN fails a constraint instead of passing it; keep those negations.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod batch;
pub mod cancel;
pub mod constraints;
pub mod design;
pub mod error;
pub mod geometry;
pub mod grid;
pub mod indices;
pub mod kinematics;
pub mod mechanism;
pub mod montecarlo;
pub mod reason;
pub mod screw;
pub mod simd;
pub mod singularity;
pub mod trig;
pub mod workspace;

#[cfg(feature = "python")]
mod python;

pub use design::Design;
pub use error::{Error, Result};
pub use grid::Grid;
pub use indices::{ErrorIndices, Norm};
pub use kinematics::{AssemblyMode, Configuration};
pub use reason::Reason;
pub use workspace::{GlobalIndices, Path, WorkspaceMap};
