//! Visibility algorithms other than the z-buffer, as self-contained building blocks the
//! rasterizer calls (the notes' "Painter's Algorithm" and "Binary Space Partitioning Trees"):
//!
//! - [`bsp`]: 3D BSP trees over triangles: Sutherland–Hodgman splitting, least-crossing
//!   partition choice, back-to-front traversal for any viewpoint from one tree.
//! - [`bsp2d`]: the notes' 2D case over oriented line segments, with an SVG drawing of the
//!   partition lines and of the tree.
//! - [`painter`]: the painter's sort keys (minimum, maximum, centroid depth) and the detector
//!   of what the painter cannot order: cyclic overlap and interpenetration.

pub mod bsp;
pub mod bsp2d;
pub mod painter;
