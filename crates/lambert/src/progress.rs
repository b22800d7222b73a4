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
    /// Once it has answered yes it must keep answering yes: the render's last check is what
    /// turns the skipped tiles into [`crate::Error::Cancelled`].
    fn cancelled(&self) -> bool {
        false
    }
}

/// Reports nothing.
pub struct Silent;

impl Progress for Silent {
    fn advance(&self, _: u64, _: u64) {}
}
