//! Geometry: triangle meshes, analytic shapes, bounding boxes.

pub mod aabb;
pub mod mesh;
pub mod shape;

pub use aabb::Aabb;
pub use mesh::Mesh;
pub use shape::Shape;
