//! Long calls that Ctrl-C interrupts. The work runs on a worker thread, the GIL released,
//! while the calling thread runs Python's signal handlers every [`POLL`]; when one raises
//! (`KeyboardInterrupt`, from SIGINT), the work's stop flag is set, the worker ends what is
//! under way (a tuning generation, a chunk of Monte Carlo runs, a control step) and returns
//! what it has, and the call raises `KeyboardInterrupt` (a plain one, so that an uncaught one
//! still ends Python as Ctrl-C does) carrying the best-so-far result as `.partial`.

use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::Duration;
use wmr_core::{CascadeController, CascadeOutput, DynamicOutput, KinematicInput, Vec2};

/// How often the calling thread runs Python's signal handlers while the work runs.
pub const POLL: Duration = Duration::from_millis(50);

/// Runs `work` on a worker thread with the GIL released, running Python's signal handlers
/// every [`POLL`] on this thread; the first exception they raise sets `stop`, which `work`
/// must read at its steps. Returns what `work` returned and that exception, if any.
pub fn run<T: Send>(
    py: Python<'_>,
    stop: &AtomicBool,
    work: impl FnOnce() -> T + Send,
) -> (T, Option<PyErr>) {
    std::thread::scope(|scope| {
        let (tx, mut rx) = mpsc::channel();
        let worker = scope.spawn(move || {
            // The receiver waits until the end of this call: the send cannot fail.
            let _ = tx.send(work());
        });
        let mut raised = None;
        loop {
            // The receiver goes into the GIL-free closure and back (it is not `Sync`).
            let (got, back) = py.detach(move || (rx.recv_timeout(POLL), rx));
            rx = back;
            match got {
                Ok(value) => return (value, raised),
                Err(RecvTimeoutError::Timeout) => {}
                Err(RecvTimeoutError::Disconnected) => match worker.join() {
                    Err(panic) => std::panic::resume_unwind(panic),
                    Ok(()) => unreachable!("the worker sends its result before it ends"),
                },
            }
            if raised.is_none() {
                if let Err(e) = py.check_signals() {
                    stop.store(true, Ordering::Relaxed);
                    raised = Some(e);
                }
            }
        }
    })
}

/// The exception of a call that `raised` (a signal handler's exception) interrupted: when it
/// is a `KeyboardInterrupt`, a `KeyboardInterrupt(message)` whose `.partial` is `partial`
/// (the raw result of the work done, or None); else the handler's own exception.
pub fn interrupted(
    py: Python<'_>,
    raised: PyErr,
    message: String,
    partial: Option<Bound<'_, PyAny>>,
) -> PyErr {
    if !raised.is_instance_of::<PyKeyboardInterrupt>(py) {
        return raised;
    }
    let e = PyKeyboardInterrupt::new_err(message);
    match e.value(py).setattr("partial", partial) {
        Ok(()) => e,
        Err(other) => other,
    }
}

/// A cascade that a stop flag ends: once `stop` is set, its output is non-finite, which
/// stops the run at that control step (the simulator's divergence check); until then it is
/// the inner cascade's, bit for bit.
pub struct Stoppable<'a, C: ?Sized> {
    pub inner: &'a mut C,
    pub stop: &'a AtomicBool,
}

impl<C: CascadeController + ?Sized> CascadeController for Stoppable<'_, C> {
    fn control(&mut self, input: &KinematicInput) -> CascadeOutput {
        if self.stop.load(Ordering::Relaxed) {
            return CascadeOutput {
                dynamic: DynamicOutput {
                    u: Vec2::repeat(f64::NAN),
                    ..DynamicOutput::default()
                },
                ..CascadeOutput::default()
            };
        }
        self.inner.control(input)
    }

    fn fallbacks(&self) -> u64 {
        self.inner.fallbacks()
    }
}
