//! Long Rust work from Python: run with the GIL released, stop on Ctrl-C, report progress.
//!
//! `Python::check_signals` needs the GIL, so the work runs on a scoped thread while the
//! calling thread waits for it with the GIL released, re-attaching every `POLL` (20 ms) to check for
//! signals and to report progress. On `KeyboardInterrupt` (or any error a signal handler
//! raises) it sets the shared cancel flag, which every run checks at each sample, waits for
//! the work to stop and raises: no partial result, nothing touched after the interrupt.

use std::io::Write as _;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc;
use std::time::Duration;

use pyo3::exceptions::PyTypeError;
use pyo3::panic::PanicException;
use pyo3::prelude::*;

use crate::convert;

/// How often the waiting thread checks for Ctrl-C and reports progress.
const POLL: Duration = Duration::from_millis(20);

/// What the work and the waiting thread share.
#[derive(Debug, Default)]
pub struct Shared {
    /// Set on Ctrl-C: the work stops at its next check.
    pub cancel: AtomicBool,
    /// Units of work done (samples of a run, or runs of a sweep).
    pub done: AtomicU64,
}

/// Where progress goes: `progress=True` draws a line on stderr, a callable is called as
/// `progress(done, total)`, an object with `update` (a `tqdm` bar) gets `update(delta)` and,
/// when its `total` is None, its total set.
pub enum Progress {
    /// No progress.
    Off,
    /// `\r{label}: done/total` on stderr.
    Stderr(&'static str),
    /// `f(done, total)`.
    Callable(Py<PyAny>),
    /// `bar.update(delta)`.
    Tqdm(Py<PyAny>),
}

impl Progress {
    /// Reads the `progress` argument of `simulate`, `sweep` or `compare`.
    ///
    /// # Errors
    /// `TypeError` for anything else than None, a bool, a callable or an object with
    /// `update`.
    pub fn from_arg(arg: Option<&Bound<'_, PyAny>>, label: &'static str) -> PyResult<Self> {
        let Some(arg) = arg.filter(|a| !a.is_none()) else {
            return Ok(Self::Off);
        };
        if let Ok(b) = arg.extract::<bool>() {
            return Ok(if b { Self::Stderr(label) } else { Self::Off });
        }
        if arg.hasattr("update")? {
            return Ok(Self::Tqdm(arg.clone().unbind()));
        }
        if arg.is_callable() {
            return Ok(Self::Callable(arg.clone().unbind()));
        }
        Err(PyTypeError::new_err(format!(
            "progress must be None, a bool, a callable progress(done, total) or a tqdm-like \
             object with update(n), got {}",
            convert::type_name(arg)
        )))
    }

    fn start(&self, py: Python<'_>, total: u64) -> PyResult<()> {
        if let Self::Tqdm(bar) = self {
            let bar = bar.bind(py);
            if bar.hasattr("total")? && bar.getattr("total")?.is_none() {
                bar.setattr("total", total)?;
            }
        }
        Ok(())
    }

    fn report(&self, py: Python<'_>, last: &mut u64, done: u64, total: u64) -> PyResult<()> {
        if done == *last {
            return Ok(());
        }
        match self {
            Self::Off => {}
            Self::Stderr(label) => {
                let mut err = std::io::stderr().lock();
                let _ = write!(err, "\r{label}: {done}/{total}");
                if done >= total {
                    let _ = writeln!(err);
                }
            }
            Self::Callable(f) => {
                f.bind(py).call1((done, total))?;
            }
            Self::Tqdm(bar) => {
                bar.bind(py).call_method1("update", (done - *last,))?;
            }
        }
        *last = done;
        Ok(())
    }
}

/// Runs `work` with the GIL released, interruptible by Ctrl-C, reporting `shared.done` out of
/// `total` to `progress` about every 20 ms and at the end.
///
/// # Errors
/// `KeyboardInterrupt` (or whatever a signal handler or the progress callable raised) after
/// the work stopped; `PanicException` if the work panicked.
pub fn run_interruptible<T, F>(
    py: Python<'_>,
    progress: &Progress,
    total: u64,
    work: F,
) -> PyResult<T>
where
    T: Send,
    F: FnOnce(&Shared) -> T + Send,
{
    progress.start(py, total)?;
    let shared = Shared::default();
    let mut last = 0;
    let outcome = py.detach(|| {
        std::thread::scope(|scope| {
            let (tx, rx) = mpsc::channel::<()>();
            let shared = &shared;
            let handle = scope.spawn(move || {
                let out = work(shared);
                // The receiver may be gone already; nothing to tell then.
                let _ = tx.send(());
                out
            });
            let mut failure: Option<PyErr> = None;
            loop {
                let finished =
                    !matches!(rx.recv_timeout(POLL), Err(mpsc::RecvTimeoutError::Timeout));
                let polled = Python::attach(|py| {
                    py.check_signals()?;
                    progress.report(py, &mut last, shared.done.load(Ordering::Relaxed), total)
                });
                if let Err(e) = polled {
                    shared.cancel.store(true, Ordering::Relaxed);
                    failure = Some(e);
                }
                if finished || failure.is_some() {
                    break;
                }
            }
            (handle.join(), failure)
        })
    });
    match outcome {
        (_, Some(err)) => Err(err),
        (Ok(value), None) => Ok(value),
        (Err(_), None) => Err(PanicException::new_err("satrise: the run panicked")),
    }
}
