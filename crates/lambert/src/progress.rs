//! Progress reports of long renders, and their cancellation: a leaf module, so every
//! renderer can report without importing the entry point.
//!
//! Cancellation is cooperative: the renderers ask [`Progress::cancelled`] before each tile
//! and skip the rest once it says yes, and the render then returns [`crate::Error::Cancelled`]
//! (a frame stops within one tile per worker, not within one pixel).

/// Reports progress of a long render, from any worker thread, and says whether to stop.
pub trait Progress: Sync {
    /// `done` of `total` work units are finished.
    fn advance(&self, done: u64, total: u64);

    /// Whether the render should stop (checked before every tile; the default never stops).
    /// The first yes is final: the render skips every later tile and returns
    /// [`crate::Error::Cancelled`], even if the reporter would answer no again.
    fn cancelled(&self) -> bool {
        false
    }
}

/// The reporter a render runs with: the caller's, with its first "stop" made final, so a
/// render that skipped tiles always returns [`crate::Error::Cancelled`] and never an
/// incomplete film, whatever the caller's reporter says afterwards.
pub(crate) struct Latched<'a> {
    inner: &'a dyn Progress,
    stopped: std::sync::atomic::AtomicBool,
}

impl<'a> Latched<'a> {
    pub(crate) fn new(inner: &'a dyn Progress) -> Self {
        Self { inner, stopped: std::sync::atomic::AtomicBool::new(false) }
    }
}

impl Progress for Latched<'_> {
    fn advance(&self, done: u64, total: u64) {
        self.inner.advance(done, total);
    }

    fn cancelled(&self) -> bool {
        use std::sync::atomic::Ordering;
        if self.stopped.load(Ordering::Relaxed) {
            return true;
        }
        let stop = self.inner.cancelled();
        if stop {
            self.stopped.store(true, Ordering::Relaxed);
        }
        stop
    }
}

/// Reports nothing.
pub struct Silent;

impl Progress for Silent {
    fn advance(&self, _: u64, _: u64) {}
}
