//! Automatic framing (filled in by the loader work).
