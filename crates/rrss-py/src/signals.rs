//! Ctrl-C during long calls.
//!
//! The long calls run with the GIL released, so Python's signal handlers
//! cannot run until they return. Their loops are therefore cut into
//! chunks (of a sample, of a batch, of the k_mix grid; the core only
//! computes and knows nothing of this), and between chunks [`Signals::poll`]
//! runs the pending handlers at most every [`INTERVAL`]: a
//! `KeyboardInterrupt` raised there ends the call (as [`Fail::Python`]),
//! a few milliseconds after the signal.
//!
//! The searches that are one long call of the core (the fastest move over
//! k_mix and the legs' accelerations, the fastest cycle) cannot be cut
//! into chunks from outside: [`interruptible`] runs them on a thread of
//! their own and waits for the answer, polling for signals meanwhile. On
//! Ctrl-C the call returns at once; the thread finishes its search in the
//! background (it touches nothing of Python) and its answer is dropped.

use crate::error::{Fail, Res};
use pyo3::Python;
use std::sync::mpsc::{sync_channel, RecvTimeoutError};
use std::time::{Duration, Instant};

/// Longest stretch of work between two checks for signals.
pub const INTERVAL: Duration = Duration::from_millis(5);

/// Items per chunk of the batch loops over poses or times (a few
/// microseconds to a few milliseconds of work).
pub const CHUNK: usize = 1024;

/// Checks for signals now and then during work done without the GIL.
pub struct Signals {
    last: Instant,
}

impl Default for Signals {
    fn default() -> Self {
        Self::new()
    }
}

impl Signals {
    /// Starts the clock.
    pub fn new() -> Self {
        Signals {
            last: Instant::now(),
        }
    }

    /// Runs Python's signal handlers if [`INTERVAL`] has passed since the
    /// last time; the exception a handler raises (`KeyboardInterrupt`)
    /// becomes the call's. Call between chunks of work, with the GIL
    /// released.
    pub fn poll(&mut self) -> Res<()> {
        if self.last.elapsed() < INTERVAL {
            return Ok(());
        }
        // Only the main thread runs signal handlers; elsewhere this is a
        // no-op that returns Ok.
        Python::attach(|py| py.check_signals()).map_err(Fail::Python)?;
        self.last = Instant::now();
        Ok(())
    }

    /// `work` on the chunks `0..CHUNK`, `CHUNK..2 CHUNK`, .. of `0..n`
    /// in order, polling between them; stops at the first failure.
    pub fn chunks(
        &mut self,
        n: usize,
        mut work: impl FnMut(std::ops::Range<usize>) -> Res<()>,
    ) -> Res<()> {
        let mut start = 0;
        while start < n {
            let end = n.min(start + CHUNK);
            work(start..end)?;
            self.poll()?;
            start = end;
        }
        Ok(())
    }
}

/// `work` on a thread of its own, its answer awaited with the GIL
/// released and Python's signal handlers run every [`INTERVAL`] (module
/// docs): the exception a handler raises (`KeyboardInterrupt`) becomes
/// the call's at once, and the thread's answer, when it comes, is
/// dropped.
pub fn interruptible<R: Send + 'static>(
    py: Python<'_>,
    work: impl FnOnce() -> R + Send + 'static,
) -> Res<R> {
    let (answer, wait) = sync_channel(1);
    std::thread::Builder::new()
        .name("rrss-search".into())
        .spawn(move || {
            // The receiver is gone after an interrupt: nobody to tell.
            let _ = answer.send(work());
        })
        .map_err(|e| Fail::Memory(format!("cannot start the search's thread: {e}")))?;
    py.detach(move || {
        let mut signals = Signals::new();
        loop {
            match wait.recv_timeout(INTERVAL) {
                Ok(r) => return Ok(r),
                Err(RecvTimeoutError::Timeout) => signals.poll()?,
                // Not reached: the core does not panic.
                Err(RecvTimeoutError::Disconnected) => {
                    return Err(Fail::arg(
                        "internal error: the search ended without an answer",
                    ))
                }
            }
        }
    })
}
