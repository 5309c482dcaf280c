//! Long calls without the GIL that Ctrl-C (or any signal handler that raises) still stops.

use crate::cancel::Cancel;
use crate::error::Error;
use pyo3::prelude::*;

/// Batches at least this long release the GIL and run on rayon.
pub(crate) const PARALLEL_THRESHOLD: usize = 4096;

/// How often a long call without the GIL looks at Python's signal handlers (Ctrl-C).
const SIGNAL_POLL: std::time::Duration = std::time::Duration::from_millis(20);

/// Runs `work` on the rayon pool without the GIL while this thread runs Python's signal
/// handlers every [`SIGNAL_POLL`] (`PyErr_CheckSignals`, a no-op outside the main thread). When a
/// handler raises (Ctrl-C's `KeyboardInterrupt`, a CLI's SIGTERM handler), the work is cancelled
/// through its [`Cancel`] flag, awaited (the loops read it per row or chunk, so within a few
/// milliseconds), and the handler's exception is returned: a long call stops as Python code
/// does, instead of deferring Ctrl-C until it returns.
pub(crate) fn interruptible<T: Send>(py: Python<'_>, work: impl FnOnce(&Cancel) -> T + Send) -> PyResult<T> {
    use std::sync::mpsc::{sync_channel, RecvTimeoutError};
    let cancel = Cancel::new();
    let mut raised: Option<PyErr> = None;
    let done = py.detach(|| {
        let (tx, rx) = sync_channel(1);
        rayon::in_place_scope(|s| {
            let cancel = &cancel;
            s.spawn(move |_| {
                let _ = tx.send(work(cancel));
            });
            loop {
                match rx.recv_timeout(SIGNAL_POLL) {
                    Ok(v) => return Some(v),
                    // The worker panicked; the scope re-raises its panic on exit.
                    Err(RecvTimeoutError::Disconnected) => return None,
                    Err(RecvTimeoutError::Timeout) if raised.is_none() => {
                        if let Err(e) = Python::attach(|py| py.check_signals()) {
                            raised = Some(e);
                            cancel.cancel();
                        }
                    }
                    Err(RecvTimeoutError::Timeout) => {}
                }
            }
        })
    });
    match (raised, done) {
        (Some(e), _) => Err(e),
        (None, Some(v)) => Ok(v),
        (None, None) => Err(Error::WorkerFailed.into()),
    }
}

/// [`interruptible`] for core calls that return the crate's `Result`.
pub(crate) fn interruptible_result<T: Send>(
    py: Python<'_>,
    work: impl FnOnce(&Cancel) -> crate::error::Result<T> + Send,
) -> PyResult<T> {
    Ok(interruptible(py, work)??)
}
