//! Progress reports of long renders: a leaf module, so every renderer can report without
//! importing the entry point.

/// Reports progress of a long render, from any worker thread.
pub trait Progress: Sync {
    /// `done` of `total` work units are finished.
    fn advance(&self, done: u64, total: u64);
}

/// Reports nothing.
pub struct Silent;

impl Progress for Silent {
    fn advance(&self, _: u64, _: u64) {}
}
