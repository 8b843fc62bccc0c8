//! Long calls run on a thread of their own while the interpreter's thread waits without the
//! GIL, waking every 50 ms to check for signals: Ctrl-C asks the library's runs to stop
//! ([`gspm::integrator::run::progress::request_cancel`]) and is raised once they have.

use gspm::integrator::run::progress;
use pyo3::prelude::*;
use std::sync::{Mutex, mpsc};
use std::time::Duration;

/// `work()`, with the GIL released and Ctrl-C honoured; a panic becomes `gspm.Error`.
pub fn interruptible<T: Send>(py: Python<'_>, work: impl FnOnce() -> T + Send) -> PyResult<T> {
    progress::clear_cancel();
    let (done, result) = mpsc::channel();
    // a Receiver is not Sync: the lock lets the GIL-free closure borrow it
    let result = Mutex::new(result);
    let mut interrupted = None;
    let outcome = std::thread::scope(|s| {
        s.spawn(move || {
            let _ = done.send(std::panic::catch_unwind(std::panic::AssertUnwindSafe(work)));
        });
        loop {
            match py.detach(|| {
                let result = result.lock().expect("only this thread locks it");
                result.recv_timeout(Duration::from_millis(50))
            }) {
                Ok(outcome) => break outcome,
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    if let Err(e) = py.check_signals() {
                        progress::request_cancel();
                        interrupted.get_or_insert(e);
                    }
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    break Err(Box::new("the worker ended without a result"));
                }
            }
        }
    });
    progress::clear_cancel();
    if let Some(e) = interrupted {
        return Err(e);
    }
    outcome.map_err(|_| {
        super::errors::raise(py, "Error", "gspm panicked (a bug: please report it)", None)
    })
}
