//! Long runs from Python: work closure → its result, run without the GIL on a worker thread
//! with the engine's deep stack, while the calling thread watches for Ctrl-C.
//!
//! CPython handles a signal only on its main thread, between bytecodes: a Rust call that holds
//! the thread for a minute would leave Ctrl-C pending for that minute. So the calling thread
//! releases the GIL and waits for the worker, waking every [`POLL`] to ask Python whether a
//! signal arrived (`check_signals`, which runs the handlers). When one did, the run's
//! interrupt flag is raised; every stage of the core checks it, so the worker soon returns,
//! and the caller gets the handler's exception (`KeyboardInterrupt`) instead of the result.

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Duration;

/// How often the waiting thread looks for signals.
const POLL: Duration = Duration::from_millis(25);

/// Stack of the worker thread: grounding and compiling recurse deeply (the CLI's main thread
/// has as much; the memory is reserved, not committed).
const STACK_BYTES: usize = 1 << 30;

/// Runs `work` on a worker thread without the GIL; Ctrl-C raises `flag` and becomes the
/// caller's `KeyboardInterrupt` (or whatever the signal handler raised). A panic in the
/// work is reported as `RuntimeError`, never unwound into Python.
pub fn interruptible<T: Send>(
    py: Python<'_>,
    flag: &Arc<AtomicBool>,
    work: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    flag.store(false, Ordering::SeqCst);
    let (result, signalled) = py.detach(|| {
        std::thread::scope(|scope| {
            let (tx, rx) = mpsc::channel();
            let spawned = std::thread::Builder::new()
                .stack_size(STACK_BYTES)
                .spawn_scoped(scope, move || {
                    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(work));
                    let _ = tx.send(outcome);
                });
            if spawned.is_err() {
                return (None, None);
            }
            let mut signalled: Option<PyErr> = None;
            loop {
                match rx.recv_timeout(POLL) {
                    Ok(outcome) => return (Some(outcome), signalled),
                    Err(mpsc::RecvTimeoutError::Timeout) => {
                        if signalled.is_none() {
                            if let Err(e) = Python::attach(|py| py.check_signals()) {
                                flag.store(true, Ordering::SeqCst);
                                signalled = Some(e);
                            }
                        }
                    }
                    Err(mpsc::RecvTimeoutError::Disconnected) => return (None, signalled),
                }
            }
        })
    });
    if let Some(e) = signalled {
        return Err(e);
    }
    match result {
        Some(Ok(value)) => Ok(value),
        Some(Err(_)) => Err(PyRuntimeError::new_err(
            "internal error in tablog (a bug: please report the program that caused it)",
        )),
        None => Err(PyRuntimeError::new_err(
            "cannot start a worker thread for the run",
        )),
    }
}
