//! Scene files (filled in by the scene-file work).
