//! The ray tracer (issue 3, in progress): intersections, bounding volumes, acceleration
//! structures and the Whitted integrator.

pub mod accel;
pub mod bounds;
pub mod intersect;
