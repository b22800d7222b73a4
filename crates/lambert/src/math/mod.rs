//! Math: a thin layer over glam.
//!
//! glam supplies the vector and matrix types ([`Vec3`], [`Mat4`], ...). This module adds
//! the named vector equations of the course notes (see [`vector`]) and a [`Transform`]
//! that keeps a matrix together with its inverse.

pub mod approx;
pub mod lanes;
pub mod motion;
pub mod transform;
pub mod vector;

pub use glam::{Affine2, Mat2, Mat3, Mat4, Quat, UVec2, Vec2, Vec3, Vec3A, Vec4};
pub use motion::{compose as compose_motion, Keyframe, Motion};
pub use transform::Transform;
