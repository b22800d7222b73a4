//! Acceleration structures (being written).
