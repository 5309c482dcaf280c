//! The Python bindings: thin wrappers that convert arguments, release the GIL for batch work
//! and move results into NumPy without a copy. No kinematics lives here, and no validation
//! the Rust API needs too (that is in the core, returning [`Error`]).
//!
//! One file per area; the module `_core` is declared here, declaratively, from their items.
//! Every error reaches Python through the crate's [`Error`] and its one mapping below
//! (`impl From<Error> for PyErr`): invalid parameters become `ValueError`, arguments of the
//! wrong kind `TypeError`, unreachable poses `planar2t.UnreachableError` (a `ValueError` defined
//! in Python).

#![allow(non_snake_case)]

use crate::error::Error;
use pyo3::exceptions::{PyKeyboardInterrupt, PyMemoryError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;

pyo3::import_exception!(planar2t.errors, UnreachableError);

mod args;
mod batch;
mod design;
mod indices;
mod interrupt;
mod kinematics;
mod mechanism;
mod montecarlo;
mod reasons;
mod screw;
mod workspace;

impl From<Error> for PyErr {
    fn from(e: Error) -> PyErr {
        match &e {
            Error::Unreachable { reason, .. } | Error::MechanismUnreachable { reason, .. } => {
                UnreachableError::new_err((e.to_string(), reason.0))
            }
            Error::OutOfMemory { .. } => PyMemoryError::new_err(e.to_string()),
            Error::Interrupted => PyKeyboardInterrupt::new_err(e.to_string()),
            Error::WrongType(_) => PyTypeError::new_err(e.to_string()),
            Error::WorkerFailed => PyRuntimeError::new_err(e.to_string()),
            _ => PyValueError::new_err(e.to_string()),
        }
    }
}

/// The extension module `planar2t._core`: the items of the area files, and the constants that
/// are built at import (dicts and lists).
#[pymodule]
mod _core {
    use pyo3::prelude::*;

    #[pymodule_export]
    use super::batch::{
        error_indices_batch, error_jacobian_batch, jacobians_batch, lci_batch, rod_clearance_batch, singularity_batch,
    };
    #[pymodule_export]
    use super::design::{_design_from_dict, PyDesign, PyGrid};
    #[pymodule_export]
    use super::indices::{error_indices_at, error_jacobian_at, error_model, lci_closed_form, local_condition_index};
    #[pymodule_export]
    use super::kinematics::{
        classify_singularity, fk, fk_batch, ik, ik_batch, jacobians, singularity, FKSolution, IKSolution,
    };
    #[pymodule_export]
    use super::mechanism::{
        mechanism_error_jacobian, mechanism_fk, mechanism_fk_perturbed, mechanism_global_indices, mechanism_ik,
        mechanism_ik_batch, mechanism_jacobians, mechanism_reason_text, mechanism_workspace_map, PyMechanism,
    };
    #[pymodule_export]
    use super::montecarlo::fk_perturbed;
    #[pymodule_export]
    use super::reasons::{reason_names, reason_text};
    #[pymodule_export]
    use super::screw::{
        screw_describe, screw_intersection, screw_loop_mobility, screw_motion_labels, screw_rank, screw_reciprocal,
        screw_reciprocal_products, screw_span, screw_union,
    };
    #[pymodule_export]
    use super::workspace::{exact_workspace_of, global_indices_of, interference, rod_segments, workspace_map};

    /// The tolerance of the screw functions.
    #[pymodule_export]
    const SCREW_TOL: f64 = crate::screw::DEFAULT_TOL;
    /// The reason bit of a batch row whose quantity is undefined (a singular pose).
    #[pymodule_export]
    const SINGULAR_BIT: u32 = crate::reason::Reason::SINGULAR.0;
    /// The general engine's singularity margin below which a node counts as singular.
    #[pymodule_export]
    const MECHANISM_SINGULARITY_MARGIN: f64 = crate::mechanism::workspace::SINGULARITY_MARGIN;
    /// The general engine's tolerance on joint limits.
    #[pymodule_export]
    const MECHANISM_LIMIT_TOLERANCE: f64 = crate::mechanism::analysis::LIMIT_TOLERANCE;

    #[pymodule_init]
    fn init(m: &Bound<'_, PyModule>) -> PyResult<()> {
        use numpy::PyArrayMethods;
        // rust-numpy loads NumPy's C API and its borrow checker on first use and panics if that
        // fails; the first use could be a call that a pending Ctrl-C interrupts. Load both now.
        numpy::PyArray1::<f64>::zeros(m.py(), 1, false).readwrite();
        super::reasons::constants(m)?;
        super::workspace::constants(m)?;
        super::indices::constants(m)?;
        super::batch::constants(m)?;
        super::mechanism::constants(m)?;
        Ok(())
    }
}
