//! Ctrl-C during a run: a library [`Monitor`] whose stop request asks Python
//! whether a signal arrived.
//!
//! The integrators ask `cancelled()` at every 1 % of a run and every 2048
//! steps. When the run was started from Python's main thread (the only one
//! that receives signals), the monitor — on that thread, at most every
//! 100 ms — briefly takes the GIL and calls `PyErr_CheckSignals`, which runs
//! Python's handler: on Ctrl-C that raises `KeyboardInterrupt`, which the
//! monitor keeps, and the run stops with `Status::Cancelled`. The caller
//! then raises the kept exception instead of a `RunError`. Runs started from
//! other threads never take the GIL (signals are not theirs to handle), so
//! parallel runs do not contend for it.
use geardyn::integrate::Monitor;
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Time between two signal checks.
const CHECK_EVERY: Duration = Duration::from_millis(100);

/// Watches one run from Python (see the module docs).
pub struct SignalMonitor {
    /// The OS thread that started the run, when it is Python's main thread.
    main: Option<std::thread::ThreadId>,
    stop: AtomicBool,
    last_check: Mutex<Instant>,
    raised: Mutex<Option<PyErr>>,
}

impl SignalMonitor {
    /// A monitor for a run started now, on the current thread (with the GIL).
    pub fn new(py: Python<'_>) -> PyResult<Self> {
        let threading = py.import("threading")?;
        let main = threading.call_method0("main_thread")?;
        let current = threading.call_method0("current_thread")?;
        Ok(SignalMonitor {
            main: main.is(&current).then(|| std::thread::current().id()),
            stop: AtomicBool::new(false),
            last_check: Mutex::new(Instant::now()),
            raised: Mutex::new(None),
        })
    }

    /// The exception Python's signal handler raised during the run (e.g.
    /// `KeyboardInterrupt`), taken out of the monitor.
    pub fn take_raised(&self) -> Option<PyErr> {
        self.raised.lock().ok().and_then(|mut r| r.take())
    }
}

impl Monitor for SignalMonitor {
    fn cancelled(&self) -> bool {
        if self.stop.load(Ordering::Relaxed) {
            return true;
        }
        if self.main != Some(std::thread::current().id()) {
            return false;
        }
        {
            let Ok(mut last) = self.last_check.lock() else {
                return false;
            };
            if last.elapsed() < CHECK_EVERY {
                return false;
            }
            *last = Instant::now();
        }
        match Python::attach(|py| py.check_signals()) {
            Ok(()) => false,
            Err(e) => {
                if let Ok(mut r) = self.raised.lock() {
                    *r = Some(e);
                }
                self.stop.store(true, Ordering::Relaxed);
                true
            }
        }
    }
}
