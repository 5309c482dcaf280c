//! The 2-PPa's reason codes: the bits of an infeasible pose, by name and as sentences.

use crate::reason::Reason;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The names of the bits set in a reason code.
#[pyfunction]
pub(crate) fn reason_names(code: u32) -> Vec<&'static str> {
    Reason(code).names()
}

/// A sentence per bit set in a reason code.
#[pyfunction]
pub(crate) fn reason_text(code: u32) -> String {
    Reason(code).describe()
}

/// Adds `REASON_BITS`, the bits of the reason codes by name, to `_core`.
pub(super) fn constants(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let d = PyDict::new(m.py());
    for (r, n) in Reason::ALL {
        d.set_item(n, r.0)?;
    }
    m.add("REASON_BITS", d)
}
