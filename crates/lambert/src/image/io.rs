//! Image files (filled in by the io work).
