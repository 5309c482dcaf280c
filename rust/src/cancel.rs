//! Cooperative cancellation of the long loops (a map, a reduction, a batch): a flag the loops
//! read between chunks of work, set by whoever wants them to stop (the Python bindings set it on
//! Ctrl-C). A loop that sees it set stops early and its caller returns [`Error::Interrupted`],
//! never a partial result.

use crate::error::{Error, Result};
use std::sync::atomic::{AtomicBool, Ordering};

/// A cancellation flag shared by one call's worker threads.
#[derive(Debug, Default)]
pub struct Cancel(AtomicBool);

/// A flag nobody sets: for callers that never cancel.
pub static NEVER: Cancel = Cancel::new();

impl Cancel {
    /// A flag not yet set.
    pub const fn new() -> Cancel {
        Cancel(AtomicBool::new(false))
    }

    /// Asks every loop reading this flag to stop.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// True once [`Cancel::cancel`] was called. One relaxed load: cheap enough per row or chunk.
    #[inline]
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }

    /// `Err(Interrupted)` once cancelled.
    pub fn check(&self) -> Result<()> {
        if self.is_cancelled() {
            Err(Error::Interrupted)
        } else {
            Ok(())
        }
    }
}
