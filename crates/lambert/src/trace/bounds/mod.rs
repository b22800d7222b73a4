//! Bounding volumes (being written).
