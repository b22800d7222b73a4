//! Lighting as the Monte Carlo integrators see it (notes: "Distributed ray tracing", soft
//! shadows; and the path tracer's light sampling): below both ray-tracing integrators and
//! beside the shading module's empirical model.
//!
//! - [`emitter`]: the surfaces of area lights in world space, with point sampling from a
//!   shading point and its density per solid angle.
//! - [`distribution`]: piecewise-constant distributions (choosing a light by power).
//! - [`emission`]: rays leaving the lights, for forward ray tracing (light tracing).
//! - [`environment`]: importance sampling of the environment map by luminance.
//! - [`Lights`]: every emitter of a scene's area lights, the power distribution over them,
//!   and the map from a hit (object, primitive) back to its emitter, for multiple importance
//!   sampling.
//!
//! An area light ([`crate::scene::Light::Area`]) names an object; its emitters are the
//! object's surface in world space: one per triangle of a mesh, per face of a box, or the
//! sphere, disk or quad itself. Each emits its material's `emission` as radiance from its
//! front side.

pub mod distribution;
pub mod emission;
pub mod emitter;
pub mod environment;

pub use distribution::Distribution1D;
pub use emitter::{Emitter, EmitterSample, EmitterShape};

use crate::geometry::Shape;
use crate::math::{Mat3, Vec2, Vec3};
use crate::scene::{Geometry, Light, Scene};

/// Relative luminance of linear Rec. 709 RGB.
#[inline]
pub fn luminance(c: Vec3) -> f32 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

/// One area light: its emitters and how to pick among them by area (to sample the light as
/// a whole, as the distributed ray tracer does once per light).
#[derive(Clone, Debug)]
pub struct AreaLight {
    /// The emitters, a range of [`Lights::emitters`].
    pub emitters: std::ops::Range<usize>,
    /// Their areas.
    pub by_area: Distribution1D,
    /// Its total area.
    pub area: f32,
    /// The object.
    pub object: u32,
}

/// The area lights of a scene, ready for sampling.
#[derive(Clone, Debug, Default)]
pub struct Lights {
    /// Every emitter.
    pub emitters: Vec<Emitter>,
    /// The area lights, in the order of the scene's lights.
    pub areas: Vec<AreaLight>,
    /// Choosing one emitter among all of them by power.
    pub by_power: Distribution1D,
    /// Per object: the index of its first emitter, or `u32::MAX` when it is not a light.
    first_emitter: Vec<u32>,
}

impl Lights {
    /// The area lights of `scene` (already validated: area lights name existing objects that
    /// are not planes).
    pub fn new(scene: &Scene) -> Self {
        let mut lights = Lights { first_emitter: vec![u32::MAX; scene.objects.len()], ..Default::default() };
        for light in &scene.lights {
            let Light::Area { object } = *light else { continue };
            let Some(o) = scene.objects.get(object as usize) else { continue };
            if lights.first_emitter[object as usize] != u32::MAX {
                continue; // Named twice: one light.
            }
            let radiance = scene.materials.get(o.material as usize).map_or(Vec3::ZERO, |m| m.emission);
            let first = lights.emitters.len();
            let t = &o.world_from_object;
            let p = |v: Vec3| t.point(v);
            let v = |d: Vec3| t.vector(d);
            let mut push = |shape| lights.emitters.push(Emitter::new(shape, radiance, object));
            match &o.geometry {
                Geometry::Mesh(id) => {
                    let Some(mesh) = scene.meshes.get(*id as usize) else { continue };
                    for tri in &mesh.indices {
                        let [a, b, c] = tri.map(|i| p(mesh.positions[i as usize]));
                        push(EmitterShape::Triangle { p0: a, e1: b - a, e2: c - a });
                    }
                }
                &Geometry::Shape(Shape::Sphere { center, radius }) => {
                    let m = t.matrix();
                    let linear = Mat3::from_mat4(m);
                    let (sx, sy, sz) = (linear.x_axis.length(), linear.y_axis.length(), linear.z_axis.length());
                    let similar = (sx - sy).abs() <= 1e-5 * sx
                        && (sx - sz).abs() <= 1e-5 * sx
                        && (linear.x_axis.dot(linear.y_axis)).abs() <= 1e-5 * sx * sy
                        && (linear.x_axis.dot(linear.z_axis)).abs() <= 1e-5 * sx * sz
                        && (linear.y_axis.dot(linear.z_axis)).abs() <= 1e-5 * sy * sz;
                    if similar {
                        push(EmitterShape::Sphere { center: p(center), radius: radius * sx });
                    } else {
                        push(EmitterShape::Ellipsoid {
                            world_from_object: m,
                            object_from_world: t.inverse_matrix(),
                            normal_matrix: t.normal_matrix(),
                            det: linear.determinant().abs(),
                            center,
                            radius,
                        });
                    }
                }
                &Geometry::Shape(Shape::Disk { center, normal, radius }) => {
                    let n = normal.normalize_or(Vec3::Z);
                    let frame = crate::sampling::warp::Frame::from_normal(n);
                    // Local x, y such that x × y = n (the front).
                    let (x, y) = (frame.world_from_local(Vec3::X), frame.world_from_local(Vec3::Y));
                    let (x, y) = if x.cross(y).dot(n) >= 0.0 { (x, y) } else { (y, x) };
                    let (a, b) = (v(x * radius), v(y * radius));
                    // A mirroring transform flips the front with the normal (as the tracer does).
                    let front = t.normal(n);
                    let (a, b) = if a.cross(b).dot(front) >= 0.0 { (a, b) } else { (b, a) };
                    push(EmitterShape::Ellipse { center: p(center), a, b });
                }
                &Geometry::Shape(Shape::Quad { corner, edge_u, edge_v }) => {
                    let (eu, ev) = (v(edge_u), v(edge_v));
                    let front = t.normal(edge_u.cross(edge_v));
                    let (eu, ev) = if eu.cross(ev).dot(front) >= 0.0 { (eu, ev) } else { (ev, eu) };
                    push(EmitterShape::Parallelogram { corner: p(corner), eu, ev });
                }
                &Geometry::Shape(Shape::Cuboid { min, max }) => {
                    // Faces in the intersector's order: +x, −x, +y, −y, +z, −z (outward).
                    let e = max - min;
                    for face in 0..6 {
                        let axis = face / 2;
                        let positive = face % 2 == 0;
                        let (u_axis, v_axis) = ((axis + 1) % 3, (axis + 2) % 3);
                        let mut corner = min;
                        if positive {
                            corner[axis] = max[axis];
                        }
                        let (mut eu, mut ev) = (Vec3::ZERO, Vec3::ZERO);
                        eu[u_axis] = e[u_axis];
                        ev[v_axis] = e[v_axis];
                        // eu × ev points along +axis; swap for the negative faces.
                        let (eu, ev) = if positive { (eu, ev) } else { (ev, eu) };
                        let (weu, wev) = (v(eu), v(ev));
                        let outward = t.normal(eu.cross(ev));
                        let (weu, wev) = if weu.cross(wev).dot(outward) >= 0.0 { (weu, wev) } else { (wev, weu) };
                        push(EmitterShape::Parallelogram { corner: p(corner), eu: weu, ev: wev });
                    }
                }
                Geometry::Shape(Shape::Plane { .. }) => continue,
            }
            let range = first..lights.emitters.len();
            if range.is_empty() {
                continue;
            }
            let areas: Vec<f32> = lights.emitters[range.clone()].iter().map(|e| e.area).collect();
            lights.first_emitter[object as usize] = first as u32;
            lights.areas.push(AreaLight {
                emitters: range,
                area: areas.iter().sum(),
                by_area: Distribution1D::new(&areas),
                object,
            });
        }
        let powers: Vec<f32> = lights.emitters.iter().map(Emitter::power).collect();
        lights.by_power = Distribution1D::new(&powers);
        lights
    }

    /// The delta light that stands for area light `light` (an index of [`Lights::areas`]) in
    /// the rasterizer, which has no area sampling: a spot light at the area-weighted centre of
    /// a flat light, just in front of it, aimed along its normal with a 90° cone (the
    /// smoothstep falloff stands in for the cosine of a Lambertian emitter), and a point
    /// light at the centre of a closed one (a sphere or box). Its intensity L A⊥ / π is what
    /// the emitter sends along its axis in Lambert's units (A⊥ the projected area: A for a
    /// flat light, A / 4 for a sphere), so a surface far from the light receives what the
    /// ray tracers give it.
    pub fn stand_in(&self, light: usize) -> Light {
        let a = &self.areas[light];
        let emitters = &self.emitters[a.emitters.clone()];
        let centre = |e: &Emitter| match e.shape {
            EmitterShape::Sphere { center, .. } | EmitterShape::Ellipse { center, .. } => center,
            EmitterShape::Ellipsoid { world_from_object, center, .. } => world_from_object.transform_point3(center),
            EmitterShape::Triangle { p0, e1, e2 } => p0 + (e1 + e2) / 3.0,
            EmitterShape::Parallelogram { corner, eu, ev } => corner + (eu + ev) * 0.5,
        };
        let normal = |e: &Emitter| match e.shape {
            EmitterShape::Sphere { .. } | EmitterShape::Ellipsoid { .. } => Vec3::ZERO,
            EmitterShape::Triangle { e1, e2, .. } => e1.cross(e2) * 0.5,
            EmitterShape::Parallelogram { eu, ev, .. } => eu.cross(ev),
            EmitterShape::Ellipse { a, b, .. } => a.cross(b) * std::f32::consts::PI,
        };
        let area = a.area.max(f32::MIN_POSITIVE);
        let position = emitters.iter().map(|e| centre(e) * e.area).sum::<Vec3>() / area;
        let facing: Vec3 = emitters.iter().map(normal).sum();
        let radiance = emitters.iter().map(|e| e.radiance * e.area).sum::<Vec3>() / area;
        let flat = facing.length() > 0.5 * area;
        let projected = if flat { facing.length() } else { area / 4.0 };
        let size = (area / std::f32::consts::PI).sqrt();
        let (color, intensity) = (radiance, projected / std::f32::consts::PI);
        let attenuation = crate::scene::Attenuation::INVERSE_SQUARE;
        if flat {
            let direction = facing.normalize();
            Light::Spot {
                position: position + direction * (1e-2 * size),
                direction,
                inner_angle: 0.0,
                outer_angle: std::f32::consts::FRAC_PI_2,
                color,
                intensity,
                attenuation,
                range: f32::INFINITY,
            }
        } else {
            Light::Point { position, color, intensity, attenuation, range: f32::INFINITY }
        }
    }

    /// Whether the scene has no area light.
    pub fn is_empty(&self) -> bool {
        self.emitters.is_empty()
    }

    /// The emitter a hit on `object`'s `primitive` lies on, if the object is an area light.
    #[inline]
    pub fn emitter_of(&self, object: u32, primitive: u32) -> Option<usize> {
        let first = *self.first_emitter.get(object as usize)?;
        if first == u32::MAX {
            return None;
        }
        let i = first as usize + primitive as usize;
        (self.emitters.get(i)?.object == object).then_some(i)
    }

    /// One emitter of all the lights, chosen by power with `u_choice`, and a point on it
    /// for `u`, seen from `from`; the density is per solid angle and includes the choice.
    #[inline]
    pub fn sample(&self, from: Vec3, u_choice: f32, u: Vec2) -> Option<EmitterSample> {
        let (i, pmf, _) = self.by_power.sample_discrete(u_choice)?;
        let mut s = self.emitters[i].sample(from, u)?;
        s.pdf *= pmf;
        Some(s)
    }

    /// The density per solid angle with which [`Lights::sample`] picks `point` (on emitter
    /// `emitter`, front normal `normal`) from `from`.
    #[inline]
    pub fn pdf(&self, emitter: usize, from: Vec3, point: Vec3, normal: Vec3) -> f32 {
        self.by_power.pmf(emitter) * self.emitters[emitter].pdf(from, point, normal)
    }

    /// A point of area light `light` (an index of [`Lights::areas`]): an emitter chosen by
    /// area with `u_choice`, then a point on it; the density includes the choice.
    #[inline]
    pub fn sample_area(&self, light: usize, from: Vec3, u_choice: f32, u: Vec2) -> Option<EmitterSample> {
        let a = &self.areas[light];
        let (k, pmf, _) = a.by_area.sample_discrete(u_choice)?;
        let mut s = self.emitters[a.emitters.start + k].sample(from, u)?;
        s.pdf *= pmf;
        Some(s)
    }
}
