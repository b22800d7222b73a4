//! Geometry: triangle meshes, analytic shapes, bounding boxes.

pub mod aabb;
pub mod displace;
pub mod mesh;
pub mod ray;
pub mod shape;

pub use aabb::Aabb;
pub use mesh::Mesh;
pub use ray::Ray;
pub use shape::Shape;
