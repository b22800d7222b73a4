//! Where light starts: sampling a ray leaving the scene's lights, for forward ray tracing
//! (the notes' "compute all rays from light source"; `trace/forward/`).
//!
//! A light is chosen by its power, then a ray leaving it:
//! - an area light's emitter (chosen by power among all of them, as the path tracer's light
//!   sampling does): a point uniformly by area ([`super::Emitter::sample_position`]) and a
//!   direction from the cosine-weighted hemisphere on its front side;
//! - a point light: a direction uniformly over the sphere; a spot light: uniformly within
//!   its outer cone;
//! - a directional light: its direction, from a point uniformly on a disk of the scene's
//!   bounding-sphere radius R facing it, outside the scene (pbrt's infinite lights);
//! - the environment: a direction importance-sampled by luminance
//!   ([`super::environment::EnvironmentLight`]), travelling the other way, from such a disk.
//!
//! The sample's weight is the flux-like throughput β that light tracing carries: for an
//! emitter L_e cos θ / (p_choice p_A p_ω) = π L_e / (p_choice p_A). Delta lights follow the
//! renderers' units ([`crate::scene::Light`]): a surface at distance d receives the irradiance
//! π E(d) cos θ, E(d) the light's colour × intensity × attenuation × cone
//! ([`crate::shading::illumination::incident`]), so the weight is known only at the first hit:
//! β = π E(d) d² / (p_choice p_ω) ([`EmissionSample::delta_weight`]). A directional light's
//! β is π E π R² / p_choice, the environment's L_e π R² / (p_choice p_ω).

use super::environment::EnvironmentLight;
use super::{luminance, Distribution1D, Lights};
use crate::geometry::Ray;
use crate::math::{Vec2, Vec3};
use crate::sampling::warp::{self, Frame};
use crate::scene::{Light, Scene};
use crate::shading::illumination::incident;
use std::f32::consts::PI;

/// A light that rays can start from.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Source {
    /// An emitter of [`Lights::emitters`].
    Emitter(usize),
    /// A point, spot or directional light of the scene (an index of [`Scene::lights`]).
    Delta(usize),
    /// The environment map.
    Environment,
}

/// The scene's lights as sources of rays.
#[derive(Clone, Debug)]
pub struct Emission {
    sources: Vec<Source>,
    by_power: Distribution1D,
    /// The scene's bounding sphere (for directional lights and the environment).
    centre: Vec3,
    radius: f32,
}

/// Where a sampled ray left from, for the connection of the light itself to the eye and for
/// the delta lights' weight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    /// A point of an area light: the point, its front normal, its radiance and the density of
    /// the point per unit area (with the light's choice).
    Surface {
        /// The point.
        point: Vec3,
        /// The unit front normal.
        normal: Vec3,
        /// The radiance leaving the front side.
        radiance: Vec3,
        /// Density per unit area, with the choice.
        pdf_area: f32,
    },
    /// A point or spot light (index of [`Scene::lights`]) and the density of the direction
    /// per solid angle, with the choice: the weight is set at the first hit.
    Delta {
        /// The light.
        light: usize,
        /// Density of the direction, with the choice.
        pdf: f32,
    },
    /// A directional light or the environment: from outside the scene, weight known.
    Infinite,
}

/// A ray leaving a light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmissionSample {
    /// The ray (unit direction).
    pub ray: Ray,
    /// The throughput β of the ray (zero for [`Start::Delta`] until the first hit).
    pub weight: Vec3,
    /// Where it started.
    pub start: Start,
}

impl Emission {
    /// The lights of `scene`: its area lights `lights`, its point, spot and directional lights
    /// and its environment `environment` (ambient lights emit nothing a path can carry).
    pub fn new(scene: &Scene, lights: &Lights, environment: Option<&EnvironmentLight>) -> Self {
        let (centre, radius) = crate::load::auto::bounding_sphere(scene.bounds());
        let radius = if radius.is_finite() && radius > 0.0 { radius * 1.01 } else { 1.0 };
        let centre = if centre.is_finite() { centre } else { Vec3::ZERO };
        let disk = PI * radius * radius;
        let mut sources = Vec::new();
        let mut powers = Vec::new();
        for (i, e) in lights.emitters.iter().enumerate() {
            sources.push(Source::Emitter(i));
            powers.push(PI * e.power());
        }
        for (i, light) in scene.lights.iter().enumerate() {
            let power = match *light {
                Light::Point { color, intensity, .. } => 4.0 * PI * PI * luminance(color * intensity),
                Light::Spot { color, intensity, outer_angle, .. } => {
                    let cone = 2.0 * PI * (1.0 - outer_angle.min(PI).cos());
                    cone * PI * luminance(color * intensity)
                }
                Light::Directional { color, intensity, .. } => PI * luminance(color * intensity) * disk,
                Light::Ambient { .. } | Light::Area { .. } => continue,
            };
            sources.push(Source::Delta(i));
            powers.push(power.max(0.0));
        }
        if let Some(env) = environment {
            sources.push(Source::Environment);
            powers.push(env.power.max(0.0) * disk);
        }
        Self { by_power: Distribution1D::new(&powers), sources, centre, radius }
    }

    /// The size of the scene (the largest coordinate of its bounding sphere), for offsetting
    /// rays from the lights' surfaces.
    pub fn scale(&self) -> f32 {
        self.centre.abs().max_element() + self.radius
    }

    /// Whether no light emits anything.
    pub fn is_empty(&self) -> bool {
        self.by_power.total() <= 0.0
    }

    /// A ray leaving one of the lights, for the uniform numbers `u_choice`, `u_position` and
    /// `u_direction`; `env` looks the environment's radiance up. `None` where the sample
    /// carries nothing.
    pub fn sample(
        &self,
        scene: &Scene,
        lights: &Lights,
        environment: Option<(&EnvironmentLight, &dyn Fn(Vec3) -> Vec3)>,
        u_choice: f32,
        u_position: Vec2,
        u_direction: Vec2,
    ) -> Option<EmissionSample> {
        let (i, pmf, _) = self.by_power.sample_discrete(u_choice)?;
        match self.sources[i] {
            Source::Emitter(e) => {
                let emitter = &lights.emitters[e];
                let (point, normal, pdf_area) = emitter.sample_position(u_position);
                let pdf_area = pdf_area * pmf;
                let dir = Frame::from_normal(normal).world_from_local(warp::cosine_hemisphere(u_direction));
                if !(pdf_area > 0.0 && pdf_area.is_finite()) || dir.dot(normal) <= 0.0 {
                    return None;
                }
                // L cos θ / (p_A · cos θ / π).
                let weight = emitter.radiance * (PI / pdf_area);
                let start = Start::Surface { point, normal, radiance: emitter.radiance, pdf_area };
                Some(EmissionSample { ray: Ray::new(point, dir), weight, start })
            }
            Source::Delta(l) => match scene.lights[l] {
                Light::Point { position, .. } => {
                    let dir = warp::sphere(u_direction);
                    let pdf = warp::sphere_pdf(dir) * pmf;
                    let start = Start::Delta { light: l, pdf };
                    Some(EmissionSample { ray: Ray::new(position, dir), weight: Vec3::ZERO, start })
                }
                Light::Spot { position, direction, outer_angle, .. } => {
                    if outer_angle.is_nan() || outer_angle <= 0.0 {
                        return None; // (A cone of no width lights nothing.)
                    }
                    let cos_max = outer_angle.min(PI).cos();
                    let dir = Frame::from_normal(direction.normalize_or(-Vec3::Z))
                        .world_from_local(warp::cap(u_direction, cos_max));
                    let pdf = warp::cap_pdf(Vec3::Z, cos_max) * pmf;
                    let start = Start::Delta { light: l, pdf };
                    Some(EmissionSample { ray: Ray::new(position, dir), weight: Vec3::ZERO, start })
                }
                Light::Directional { direction, color, intensity } => {
                    let dir = direction.normalize_or(-Vec3::Y);
                    let weight = color * (intensity * PI * PI * self.radius * self.radius / pmf);
                    Some(EmissionSample { ray: self.ray_into_scene(dir, u_position), weight, start: Start::Infinite })
                }
                Light::Ambient { .. } | Light::Area { .. } => None,
            },
            Source::Environment => {
                let (env, radiance) = environment?;
                let (d, pdf) = env.sample(u_direction)?;
                let pdf = pdf * pmf;
                if pdf.is_nan() || pdf <= 0.0 {
                    return None;
                }
                let weight = radiance(d) * (PI * self.radius * self.radius / pdf);
                Some(EmissionSample { ray: self.ray_into_scene(-d, u_position), weight, start: Start::Infinite })
            }
        }
    }

    /// A ray along unit `dir` from a point of the disk of the bounding sphere's radius facing
    /// it, one radius before the centre (all of the scene is ahead of it).
    fn ray_into_scene(&self, dir: Vec3, u: Vec2) -> Ray {
        let frame = Frame::from_normal(dir);
        let p = warp::disk(u) * self.radius;
        let origin = self.centre - dir * self.radius + frame.world_from_local(Vec3::new(p.x, p.y, 0.0));
        Ray::new(origin, dir)
    }
}

impl EmissionSample {
    /// The throughput of a ray from a point or spot light (`Start::Delta`) that first meets a
    /// surface at `point`: π E(d) d² / p, with E(d) what
    /// [`crate::shading::illumination::incident`] gives there (colour, intensity,
    /// attenuation, range and cone, as every renderer lights with); the sample's own weight
    /// for other lights.
    pub fn delta_weight(&self, scene: &Scene, point: Vec3) -> Vec3 {
        match self.start {
            Start::Delta { light, pdf } => match incident(&scene.lights[light], point) {
                Some((_, dist, e)) if pdf > 0.0 => e * (PI * dist * dist / pdf),
                _ => Vec3::ZERO,
            },
            _ => self.weight,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Sampler;

    /// E[β] over rays: the light's flux in the renderers' units.
    fn flux(scene: &Scene, n: u32, at: impl Fn(&EmissionSample) -> Vec3) -> Vec3 {
        let lights = Lights::new(scene);
        let emission = Emission::new(scene, &lights, None);
        let mut sum = Vec3::ZERO;
        for i in 0..n {
            let u = |d| Sampler::Sobol.sample_2d(11, [0, 0], i, d);
            if let Some(s) = emission.sample(scene, &lights, None, Sampler::Sobol.sample(11, [0, 0], i, 6), u(0), u(2))
            {
                sum += at(&s);
            }
        }
        sum / n as f32
    }

    #[test]
    fn an_emitter_sends_pi_radiance_area() {
        let mut scene = Scene::default();
        let m = scene.add_material(crate::scene::Material { emission: Vec3::splat(2.0), ..Default::default() });
        let quad = crate::geometry::Shape::Quad { corner: Vec3::ZERO, edge_u: Vec3::X * 3.0, edge_v: Vec3::Z };
        scene.add_object("light", crate::scene::Geometry::Shape(quad), crate::math::Transform::IDENTITY, m);
        scene.lights.push(Light::Area { object: 0 });
        let phi = flux(&scene, 4096, |s| s.weight);
        assert!((phi.x - PI * 2.0 * 3.0).abs() < 1e-3 * phi.x, "{phi}");
    }

    #[test]
    fn a_point_light_irradiates_a_sphere_around_it_as_the_renderers_do() {
        // Inverse-square attenuation: at distance d every renderer gives the irradiance
        // π I / d², over the sphere of radius d the flux 4π² I.
        let mut scene = Scene::default();
        scene.lights.push(Light::Point {
            position: Vec3::ONE,
            color: Vec3::ONE,
            intensity: 3.0,
            attenuation: crate::scene::Attenuation::INVERSE_SQUARE,
            range: f32::INFINITY,
        });
        let phi = flux(&scene, 1024, |s| s.delta_weight(&scene, s.ray.origin + s.ray.dir * 2.0));
        assert!((phi.x - 4.0 * PI * PI * 3.0).abs() < 1e-3 * phi.x, "{phi}");
    }
}
