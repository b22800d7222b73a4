//! Coverage (alpha) along rays: what the ray tracer does with masked and blended materials
//! ([`crate::scene::AlphaMode`]).
//!
//! - Mask: where a hit's coverage α fails the alpha test, the surface is not there: the ray
//!   goes on, in the same direction, from just past it ([`visible`]). Camera, reflection and
//!   refraction rays and shadow rays all see the same holes.
//! - Blend: the surface covers a fraction α (I = α I_surface + (1 − α) I_behind, computed by
//!   the integrator), and lets 1 − α of a light's light through to what it shadows
//!   ([`transmittance`]; straight through, unfiltered: coverage, not glass).
//!
//! A ray passes through at most [`MAX_LAYERS`] cut-away or blended surfaces; past them it
//! sees nothing more (the background; a shadow ray keeps the light that came through), so no scene of stacked
//! cut-outs makes one ray's work unbounded. Lookups use the hit's ray differential, as the
//! shading's do, so the alpha test at a pixel sees the texture level the colour lookups do;
//! shadow rays have no differential and read the finest level.

use super::hit::{Hit, RayDifferential};
use super::render::tex_point;
use super::scene::{TraceScene, TraceStats};
use crate::geometry::Ray;
use crate::scene::{AlphaMode, Scene};
use crate::shading::Texturing;

/// The most surfaces of a masked or blended material one ray passes through.
pub const MAX_LAYERS: u32 = 64;

/// Whether any material of `scene` uses its coverage (its alpha mode is not opaque).
pub fn any(scene: &Scene) -> bool {
    scene.materials.iter().any(|m| m.uses_alpha())
}

/// The coverage α of the surface at `hit`, reached by `ray` whose differential is `rd`.
#[inline]
pub fn alpha_at(scene: &Scene, texturing: &Texturing, hit: &Hit, ray: &Ray, rd: &RayDifferential) -> f32 {
    let m = &scene.materials[hit.material as usize];
    let at = Texturing::reads(m).then(|| tex_point(scene, hit, ray, rd));
    texturing.alpha(m, at.as_ref())
}

/// The next hit along `ray` past `hit` (from just beyond its surface, up to `tmax` along
/// the original ray), with `t` measured along `ray`.
pub fn beyond(scene: &TraceScene, ray: &Ray, hit: &Hit, tmax: f32, stats: &mut TraceStats) -> Option<Hit> {
    let origin = hit.offset_origin(ray.dir);
    let len2 = ray.dir.length_squared();
    let travelled = (origin - ray.origin).dot(ray.dir) / len2;
    let mut next = scene.intersect(&Ray::with_time(origin, ray.dir, ray.time), 0.0, tmax - travelled, stats)?;
    next.t = (next.point - ray.origin).dot(ray.dir) / len2;
    Some(next)
}

/// The first surface at or after `hit` (the nearest hit of `ray`) that is there for the
/// ray: past masked surfaces whose alpha test fails and, when `skip_blended`, past blended
/// ones (for the outputs other than colour, which describe the nearest opaque surface).
/// `None` when the ray leaves the scene (or has passed [`MAX_LAYERS`] surfaces).
pub fn visible(
    scene: &TraceScene,
    texturing: &Texturing,
    ray: &Ray,
    rd: &RayDifferential,
    (hit, tmax): (Option<Hit>, f32),
    skip_blended: bool,
    stats: &mut TraceStats,
) -> Option<Hit> {
    let mut hit = hit?;
    for _ in 0..MAX_LAYERS {
        let m = &scene.scene().materials[hit.material as usize];
        let there = match m.alpha_mode {
            AlphaMode::Opaque => true,
            AlphaMode::Mask => alpha_at(scene.scene(), texturing, &hit, ray, rd) >= m.alpha_cutoff,
            AlphaMode::Blend => !skip_blended,
        };
        if there {
            return Some(hit);
        }
        hit = beyond(scene, ray, &hit, tmax, stats)?;
    }
    None
}

/// The fraction of a light's light that reaches the end of the shadow ray `ray` (from 0 to
/// `tmax`): 0 behind an opaque surface or a masked one that passes its alpha test, times
/// 1 − α for each blended surface it crosses, 1 when nothing is in the way.
pub fn transmittance(scene: &TraceScene, texturing: &Texturing, ray: &Ray, tmax: f32, stats: &mut TraceStats) -> f32 {
    let none = RayDifferential::default();
    let mut through = 1.0;
    let Some(mut hit) = scene.intersect(ray, 0.0, tmax, stats) else { return 1.0 };
    for _ in 0..MAX_LAYERS {
        let m = &scene.scene().materials[hit.material as usize];
        match m.alpha_mode {
            AlphaMode::Opaque => return 0.0,
            AlphaMode::Mask => {
                if alpha_at(scene.scene(), texturing, &hit, ray, &none) >= m.alpha_cutoff {
                    return 0.0;
                }
            }
            AlphaMode::Blend => {
                through *= 1.0 - alpha_at(scene.scene(), texturing, &hit, ray, &none).clamp(0.0, 1.0);
                if through <= 0.0 {
                    return 0.0;
                }
            }
        }
        match beyond(scene, ray, &hit, tmax, stats) {
            Some(h) => hit = h,
            None => return through,
        }
    }
    through
}

/// The fraction of light that travels along `ray` from 0 to `tmax`: [`transmittance`] when
/// the scene has materials with coverage (`alpha`), else 0 or 1 by an occlusion query.
#[inline]
pub fn clear(
    scene: &TraceScene,
    texturing: &Texturing,
    alpha: bool,
    ray: &Ray,
    tmax: f32,
    stats: &mut TraceStats,
) -> f32 {
    if alpha {
        transmittance(scene, texturing, ray, tmax, stats)
    } else if scene.occluded(ray, 0.0, tmax, stats) {
        0.0
    } else {
        1.0
    }
}
