//! The painter's algorithm: sort keys, and the detector of what it cannot order (the notes:
//! "Sort by minimum depth and rasterize from farthest to nearest"; problem 2, "cyclical
//! overlap and interpenetration ... impossible to determine").
//!
//! ## Sort keys
//! Depth is eye-space depth d = −z_eye (positive in front of the camera). [`painter_order`]
//! sorts triangles farthest first by one key of their three vertex depths: the notes' minimum
//! ([`PainterKey::Min`], the nearest vertex), or, as documented options, the maximum or the
//! centroid (mean). The sort is stable: ties keep submission order.
//!
//! ## Overlap detection
//! [`detect_overlaps`] works on triangles in eye space (a perspective camera at the origin
//! looking down −z) together with their screen-space projections (any viewport mapping of
//! (x/d, y/d): pixels or NDC); [`detect_overlaps_for`] also takes orthographic views. For every pair whose screen triangles overlap in a region of
//! positive area (touching along an edge does not count), it decides which must be drawn
//! first, with Newell's tests in order:
//!
//! 1. depth extents: if one triangle's whole depth range is beyond the other's, it is first;
//! 2. planes: P is first if P lies wholly behind Q's plane (on the side away from the eye), or
//!    Q lies wholly on the eye's side of P's plane (and symmetrically for Q first);
//! 3. otherwise the pair is **undecidable** by those tests. If the triangles intersect (the
//!    triangle–triangle test: each crosses the other's plane, and the two crossing segments
//!    overlap on the planes' common line) they are **interpenetrating** and no order exists.
//!    If not, one is in front of the other over the whole overlap (else they would intersect),
//!    so the order is decided exactly by casting the ray through the centroid of the screen
//!    overlap polygon.
//!
//! Each decision is an edge "P must be drawn before Q"; a cycle in that graph (found with
//! Tarjan's strongly connected components) is the notes' cyclical overlap: no drawing order of
//! whole triangles is right. Coplanar overlapping pairs (z-fighting) get no edge.
//!
//! Cost: pairs are found through a uniform screen grid (about one cell per triangle, at most
//! [`MAX_GRID_CELLS_PER_AXIS`]² cells, coarser when big triangles would fill it with more than
//! [`MAX_ENTRIES_PER_TRIANGLE`] entries each), so only triangles sharing a cell are compared;
//! at most [`MAX_PAIR_TESTS`] pairs are tested exactly and [`MAX_PAIR_VISITS`] candidate
//! pairs looked at, after which the search stops and the report says so
//! ([`OverlapReport::truncated`]). Triangles with a vertex at or behind the eye (d ≤ 0: the
//! caller should have clipped them), non-finite ones, and ones with no screen area are
//! ignored.
//!
//! The parts: [`keys`] (sort keys and order), [`overlap`] (the pairwise tests), [`grid`] (the
//! screen grid), [`scc`] (cycle finding), and [`detect`] (the detector's driver and report).

mod detect;
mod grid;
mod keys;
mod overlap;
mod scc;

pub use detect::{detect_overlaps, detect_overlaps_for, OverlapReport};
pub use keys::{painter_order, PainterKey};
pub use overlap::Viewer;

// The detector's limits and tolerances (used by `detect` and `grid`).

/// The most pairs [`detect_overlaps`] tests exactly before it stops (4,194,304: about a
/// second of work); [`OverlapReport::truncated`] tells when it was reached.
pub const MAX_PAIR_TESTS: usize = 1 << 22;

/// The most candidate pairs (triangles sharing a grid cell, most rejected by their bounding
/// boxes in a few instructions) [`detect_overlaps`] looks at before it stops, with
/// [`OverlapReport::truncated`] set: 2²⁸, well under a second.
pub const MAX_PAIR_VISITS: usize = 1 << 28;

/// The screen grid is made coarser while its cell entries would exceed this many per
/// triangle on average (see [`detect_overlaps`]).
pub const MAX_ENTRIES_PER_TRIANGLE: usize = 16;

/// The screen grid of [`detect_overlaps`] has at most this many cells per axis.
pub const MAX_GRID_CELLS_PER_AXIS: usize = 1024;

/// Screen overlaps narrower than this fraction of the screen extent (the bounding box of all
/// screen triangles) are touches (shared edges and vertices of a mesh), not overlaps: 1e-6 of
/// 2000 px is 0.002 px, far below a sample spacing and well above f32 rounding of shared
/// vertices (exactly equal anyway).
pub const SCREEN_EPSILON_REL: f32 = 1e-6;

/// "On the plane" tolerance of the plane tests, relative to the eye-space bounding box
/// diagonal: f32 plane offsets carry about 1e-7 relative error; 1e-5 keeps adjacent mesh
/// triangles (sharing vertices exactly) from counting as crossing each other's planes.
pub const DEPTH_EPSILON_REL: f32 = 1e-5;
