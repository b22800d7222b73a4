//! Whitted ray tracing (notes: "Ray Tracing"): for every sample a primary ray from the eye
//! ([`crate::trace::camera`]); at its nearest hit the SAME illumination as the rasterizer
//! ([`crate::shading::illuminate`]) with shadow rays as the [`Occluder`], plus, recursively
//! up to `max_depth` bounces:
//!
//! - mirror reflection r̂ = l̂ − 2(n̂·l̂)n̂ weighted by the material's `reflectivity`;
//! - refraction t = n v + (n c₁ − c₂) n ([`crate::shading::optics::refract`]) weighted by
//!   `transparency`, with the material's `ior`; under total internal reflection the
//!   transmitted weight goes to the reflection. The transmitted radiance is filtered by the
//!   material's `transmission` colour T_f (MTL `Tf`; white by default).
//!
//! I = I_local + k_r I_reflected + k_t T_f ⊙ I_transmitted. With `fresnel = true` (the default,
//! beyond the notes) a transparent surface splits k_t by the exact dielectric Fresnel
//! reflectance F: k_r + k_t F reflected, k_t (1 − F) transmitted.
//!
//! The ray tree is bounded: a branch whose weight (the product of the factors from the
//! primary ray) falls below [`MIN_WEIGHT`] is not traced, and one primary ray's tree traces
//! at most [`MAX_TREE_RAYS`] reflection and refraction rays, so no scene and no `max_depth`
//! makes a sample's work grow as 2^depth.
//!
//! Media: every ray carries a small stack of the media it is inside (object, ior). A ray
//! entering an object's front side goes from the stack's top index (1 for air) to the
//! material's `ior` and pushes it; leaving (hitting a back side) goes from the object's
//! entry to the index below it and pops it, so glass in glass and water in glass work.
//! The camera is assumed to be in air.
//!
//! Shadows (the notes' test): a light is blocked when a hit exists with 0 < t < the
//! distance from the (offset) origin to the light; shadow rays start at the hit point moved
//! off the surface by [`crate::trace::hit::ORIGIN_OFFSET_REL`] along the geometric normal,
//! to the viewer's side, so a light behind the surface (seen through a single-sided back
//! face, or past a thin wall) is blocked by the surface itself. Transparent objects cast
//! full shadows (as in Whitted's paper).
//!
//! Shading modes: the ray tracer evaluates illumination at every hit. `shading = "phong"`
//! interpolates the vertex normals (barycentrically, as the rasterizer); `"flat"` uses the
//! face's geometric normal at the hit; `"gouraud"` falls back to per-hit shading with the
//! interpolated normal (there is no vertex colour to interpolate along a ray). Double-sided
//! materials flip the normals of back faces, as in the rasterizer. The ray tracer ignores
//! `cull_backfaces` (rays see both sides).
//!
//! Textures: every hit looks its material's textures up with the footprint of its ray
//! differential (Igehy): the primary ray's from the camera, and for a reflected or refracted
//! ray the origin moving with the hit point and the direction reflected (∂r = ∂d −
//! 2(∂d·n)n) or refracted (a finite difference of the refraction) about the same normal —
//! pbrt's propagation without the normal's own derivatives, so exact for flat mirrors and
//! an underestimate of the spread on curved ones.
//!
//! The frame loop (tiles, samples, primary packets, film) is [`crate::trace::render`];
//! shadow, reflection and refraction rays are traced one by one.

use super::{Integrator, SampleContext};
use crate::geometry::Ray;
use crate::math::Vec3;
use crate::scene::AlphaMode;
use crate::scene::Scene;
use crate::shading::optics::{fresnel_dielectric, reflect, refract};
use crate::shading::{illuminate, Occluder, ShadingSettings, SurfaceMaterial, SurfacePoint, Texturing};
use crate::trace::alpha;
use crate::trace::hit::{Hit, RayDifferential};
use crate::trace::render::{lit_normal, tex_point};
use crate::trace::scene::{TraceScene, TraceStats};
use crate::trace::TraceSettings;
use std::cell::Cell;

/// The deepest nesting of media a ray tracks.
pub const MAX_MEDIA: usize = 8;

/// The media a ray is inside: a stack of (object, index of refraction).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Media {
    objects: [u32; MAX_MEDIA],
    iors: [f32; MAX_MEDIA],
    len: usize,
}

impl Media {
    /// Outside everything.
    pub const EMPTY: Media = Media { objects: [0; MAX_MEDIA], iors: [0.0; MAX_MEDIA], len: 0 };

    /// The index of refraction the ray travels in (1 outside everything).
    pub fn current(&self) -> f32 {
        if self.len == 0 {
            1.0
        } else {
            self.iors[self.len - 1]
        }
    }

    /// The stack after entering `object` of index `ior` (the oldest entry is dropped when
    /// full).
    pub fn entered(mut self, object: u32, ior: f32) -> Self {
        if self.len == MAX_MEDIA {
            self.objects.copy_within(1.., 0);
            self.iors.copy_within(1.., 0);
            self.len -= 1;
        }
        self.objects[self.len] = object;
        self.iors[self.len] = ior;
        self.len += 1;
        self
    }

    /// The index of `object` if the ray is inside it, and the stack after leaving it.
    pub fn left(mut self, object: u32) -> (Option<f32>, Self) {
        match (0..self.len).rev().find(|&k| self.objects[k] == object) {
            Some(k) => {
                let ior = self.iors[k];
                self.objects.copy_within(k + 1..self.len, k);
                self.iors.copy_within(k + 1..self.len, k);
                self.len -= 1;
                (Some(ior), self)
            }
            None => (None, self),
        }
    }
}

/// The smallest weight (the product of the reflection and transmission factors from the
/// primary ray) of a ray worth tracing: below it a branch can change the pixel by less than
/// 1/4096 of the radiance it brings, and it is cut. This bounds the tree of two nested glass
/// spheres at `max_depth = 64`, which would otherwise double at every bounce.
pub const MIN_WEIGHT: f32 = 1.0 / 4096.0;

/// The most secondary rays (reflection and refraction, not shadow rays) one primary ray's
/// tree may trace: a last bound on the work of one sample whatever the scene; rays past it
/// are not traced (each pixel's tree is traced in the same order, so images stay
/// deterministic).
pub const MAX_TREE_RAYS: u32 = 4096;

/// Where a ray is in the tree of the primary ray it descends from.
#[derive(Clone, Copy)]
struct Branch {
    /// Bounces since the primary ray.
    depth: u32,
    /// The product of the weights from the primary ray (1 for the primary ray).
    weight: f32,
    /// The media the ray is inside.
    media: Media,
    /// How the ray changes with the pixel position.
    differential: RayDifferential,
}

impl Branch {
    fn primary(differential: RayDifferential) -> Branch {
        Branch { depth: 0, weight: 1.0, media: Media::EMPTY, differential }
    }
}

/// The derivative of `f(d)` along `dd`, by a central difference of relative step 10⁻³.
fn directional(f: impl Fn(Vec3) -> Option<Vec3>, d: Vec3, dd: Vec3) -> Vec3 {
    let len = dd.length();
    if !(len > 0.0 && len.is_finite()) {
        return Vec3::ZERO;
    }
    let h = 1e-3 / len;
    match (f(d + dd * h), f(d - dd * h)) {
        (Some(a), Some(b)) => (a - b) / (2.0 * h),
        _ => Vec3::ZERO,
    }
}

/// What is left of one primary ray's budget, and which camera sample it belongs to (for
/// the random numbers of area lights and glossy lobes).
struct RayTree {
    rays_left: u32,
    seed: u64,
    pixel: [u32; 2],
    sample: u32,
    sampler: crate::sampling::Sampler,
    keys: crate::sampling::sobol::SobolKeys,
}

impl RayTree {
    /// The sampler's value in dimension `k` of a ray at `depth`.
    #[inline]
    fn u(&self, depth: u32, k: u32) -> f32 {
        let d = crate::sampling::dimension::INTEGRATOR.next_multiple_of(4) + depth * DIMENSIONS_PER_BOUNCE + k;
        match self.sampler {
            crate::sampling::Sampler::Sobol => self.keys.sample(self.sample, d),
            other => other.sample(self.seed, self.pixel, self.sample, d),
        }
    }

    #[inline]
    fn u2(&self, depth: u32, k: u32) -> crate::math::Vec2 {
        crate::math::Vec2::new(self.u(depth, k), self.u(depth, k + 1))
    }
}

/// Sample dimensions a bounce of the distributed tracer draws (from the integrator's first
/// group of four): the glossy reflection (2) and translucent refraction (2) lobes, then a
/// group of four per area light (where on it (2), which emitter), for up to 15 lights (more
/// reuse them).
const DIMENSIONS_PER_BOUNCE: u32 = 64;

/// The Phong exponent of the lobe a glossiness g ∈ (0, 1] spreads reflected and refracted
/// rays into: 2/g² − 2 (the Blinn exponent of a Beckmann surface of roughness g), so g → 0 is
/// the mirror and g = 1 the cosine-like lobe of exponent 0.
pub fn glossy_exponent(glossiness: f32) -> f32 {
    let g = glossiness.clamp(1e-4, 1.0);
    2.0 / (g * g) - 2.0
}

/// A direction in the Phong lobe of exponent `exponent` about the unit `ideal`, kept on the
/// side of the surface (geometric normal `ng`) that `ideal` is on; `ideal` itself when the
/// sample falls on the other side.
fn glossy_direction(ideal: Vec3, exponent: f32, u: crate::math::Vec2, ng: Vec3) -> Vec3 {
    let d =
        crate::sampling::warp::Frame::from_normal(ideal).world_from_local(crate::sampling::warp::phong(u, exponent));
    if d.dot(ng).signum() == ideal.dot(ng).signum() {
        d
    } else {
        ideal
    }
}

/// The Whitted integrator over a built [`TraceScene`].
pub struct Whitted<'a> {
    /// The geometry (and through it the scene's materials and lights).
    pub scene: &'a TraceScene,
    /// Default shading mode and specular model.
    pub shading: ShadingSettings,
    /// Most bounces and Fresnel weighting.
    pub settings: TraceSettings,
    /// The scene's textures and the filter.
    pub texturing: Texturing<'a>,
    /// Whether any material uses its coverage ([`crate::trace::alpha::any`]): rays then
    /// pass masked-out surfaces and blend through blended ones.
    pub alpha: bool,
    /// The scene's area lights, sampled for soft shadows (`None` when it has none).
    pub area_lights: Option<crate::lighting::Lights>,
}

/// Shadow rays as the shading module's [`Occluder`].
struct ShadowRays<'a> {
    scene: &'a TraceScene,
    /// For the coverage of masked and blended occluders, when the scene has any.
    alpha: Option<&'a Texturing<'a>>,
    hit: &'a Hit,
    /// Unit vector towards the viewer (the side of the surface the shading is for).
    to_viewer: Vec3,
    stats: &'a Cell<TraceStats>,
}

impl Occluder for ShadowRays<'_> {
    fn visibility(&self, _light: usize, position: Vec3, to_light: Vec3, light_distance: f32) -> f32 {
        // Off the surface on the viewer's side: a light on the other side is then blocked
        // by the surface itself (no leaking through thin walls).
        let origin = self.hit.offset_origin(self.to_viewer);
        let (dir, tmax) = if light_distance.is_finite() {
            let d = position + to_light * light_distance - origin;
            let len = d.length();
            if len <= 0.0 {
                return 1.0;
            }
            (d / len, len)
        } else {
            (to_light, f32::INFINITY)
        };
        let mut stats = self.stats.get();
        let ray = Ray::with_time(origin, dir, self.hit.time);
        let through = match self.alpha {
            Some(texturing) => alpha::transmittance(self.scene, texturing, &ray, tmax, &mut stats),
            None if self.scene.occluded(&ray, 0.0, tmax, &mut stats) => 0.0,
            None => 1.0,
        };
        self.stats.set(stats);
        through
    }
}

impl Integrator for Whitted<'_> {
    fn scene(&self) -> &Scene {
        self.scene.scene()
    }

    fn background(&self, ray: &Ray, rd: &RayDifferential) -> Vec3 {
        super::background(self.scene.scene(), &self.texturing, ray, rd)
    }

    fn radiance(&self, ray: &Ray, hit: &Hit, ctx: &mut SampleContext) -> Vec3 {
        let mut tree = RayTree {
            rays_left: MAX_TREE_RAYS,
            seed: ctx.seed,
            pixel: ctx.pixel,
            sample: ctx.sample,
            sampler: ctx.sampler,
            keys: ctx.keys,
        };
        self.shade(hit, ray, Branch::primary(ctx.differential), &mut tree, ctx.stats)
    }
}

impl Whitted<'_> {
    /// The light of the area lights at `hit` (notes: "Distributed ray tracing", soft
    /// shadows): per light one point, jittered over the pixel's samples, with a shadow ray;
    /// the empirical model's terms towards it with the intensity L_e / (π p_ω) of that
    /// point (L_e the emitted radiance, p_ω its density per solid angle), so the diffuse term
    /// is k_d E / π for the light's irradiance E, as the path tracer's.
    #[allow(clippy::too_many_arguments)]
    fn area_light(
        &self,
        lights: &crate::lighting::Lights,
        hit: &Hit,
        ray: &Ray,
        sp: &SurfacePoint,
        sm: &SurfaceMaterial,
        depth: u32,
        tree: &RayTree,
        stats: &mut TraceStats,
    ) -> Vec3 {
        let mut color = Vec3::ZERO;
        for k in 0..lights.areas.len() {
            let base = 4 + 4 * (k as u32 % 15);
            let Some(s) = lights.sample_area(k, sp.position, tree.u(depth, base + 2), tree.u2(depth, base)) else {
                continue;
            };
            let ndl = sp.normal.dot(s.to_light);
            if ndl <= 0.0 || s.radiance == Vec3::ZERO || s.pdf.is_nan() || s.pdf <= 0.0 {
                continue;
            }
            let cell = Cell::new(*stats);
            let shadow = ShadowRays {
                scene: self.scene,
                alpha: self.alpha.then_some(&self.texturing),
                hit,
                to_viewer: -ray.dir,
                stats: &cell,
            };
            let vis = shadow.visibility(usize::MAX, sp.position, s.to_light, s.distance * (1.0 - 1e-4));
            *stats = cell.get();
            if vis <= 0.0 {
                continue;
            }
            let mut c = sm.diffuse * ndl;
            if sm.specular != Vec3::ZERO {
                c += sm.specular
                    * crate::shading::illumination::specular_factor(
                        self.shading.specular,
                        sp.normal,
                        s.to_light,
                        sp.to_eye,
                        sm.shininess,
                    );
            }
            color += c * s.radiance * (vis / (std::f32::consts::PI * s.pdf));
        }
        color
    }

    /// The radiance arriving along the secondary ray `ray` of `branch`.
    fn trace(&self, ray: &Ray, branch: Branch, tree: &mut RayTree, stats: &mut TraceStats) -> Vec3 {
        tree.rays_left -= 1;
        let mut hit = self.scene.intersect(ray, 0.0, f32::INFINITY, stats);
        if self.alpha {
            let rd = &branch.differential;
            hit = alpha::visible(self.scene, &self.texturing, ray, rd, (hit, f32::INFINITY), false, stats);
        }
        match hit {
            Some(hit) => self.shade(&hit, ray, branch, tree, stats),
            None => self.background(ray, &branch.differential),
        }
    }

    /// Whether a child ray of weight `weight` (relative to the primary ray) is traced: it
    /// must be worth seeing, and the primary ray's tree must have rays left.
    fn spawn(weight: f32, tree: &RayTree) -> bool {
        weight >= MIN_WEIGHT && tree.rays_left > 0
    }

    /// The radiance leaving `hit` towards the origin of `ray`: of its surface, composited
    /// over what is behind it when the surface is blended.
    fn shade(&self, hit: &Hit, ray: &Ray, branch: Branch, tree: &mut RayTree, stats: &mut TraceStats) -> Vec3 {
        let material = &self.scene.scene().materials[hit.material as usize];
        if material.alpha_mode != AlphaMode::Blend {
            return self.shade_surface(hit, ray, branch, tree, stats);
        }
        let a = alpha::alpha_at(self.scene.scene(), &self.texturing, hit, ray, &branch.differential).clamp(0.0, 1.0);
        let mut color = Vec3::ZERO;
        if a > 0.0 {
            color += a * self.shade_surface(hit, ray, Branch { weight: branch.weight * a, ..branch }, tree, stats);
        }
        // What is behind, along the same ray (its differential stays exact: the ray is the
        // same line), as one more ray of the tree.
        let behind = Branch { weight: branch.weight * (1.0 - a), ..branch };
        if a < 1.0 && Self::spawn(behind.weight, tree) {
            tree.rays_left -= 1;
            let rd = &branch.differential;
            let next = alpha::visible(
                self.scene,
                &self.texturing,
                ray,
                rd,
                (alpha::beyond(self.scene, ray, hit, f32::INFINITY, stats), f32::INFINITY),
                false,
                stats,
            );
            color += (1.0 - a)
                * match next {
                    Some(next) => self.shade(&next, ray, behind, tree, stats),
                    None => self.background(ray, rd),
                };
        }
        color
    }

    /// The radiance leaving the surface at `hit` towards the origin of `ray`.
    fn shade_surface(&self, hit: &Hit, ray: &Ray, branch: Branch, tree: &mut RayTree, stats: &mut TraceStats) -> Vec3 {
        let Branch { depth, weight, media, differential } = branch;
        let material = &self.scene.scene().materials[hit.material as usize];
        // The texture position, once for the normal maps and the colour lookups.
        let at = Texturing::reads(material).then(|| tex_point(self.scene.scene(), hit, ray, &differential));
        let n = lit_normal(self.scene.scene(), &self.texturing, self.shading.mode, hit, ray, at.as_ref());
        let sm = match &at {
            Some(at) => self.texturing.surface(material, hit.vertex_color, at),
            None => SurfaceMaterial::new(material, hit.vertex_color),
        };
        let sp = SurfacePoint { position: hit.point, normal: n, to_eye: -ray.dir };
        let cell = Cell::new(*stats);
        let mut color = illuminate(
            &sp,
            &sm,
            &self.scene.scene().lights,
            self.shading.specular,
            &ShadowRays {
                scene: self.scene,
                alpha: self.alpha.then_some(&self.texturing),
                hit,
                to_viewer: -ray.dir,
                stats: &cell,
            },
        );
        *stats = cell.get();
        if let Some(lights) = &self.area_lights {
            color += self.area_light(lights, hit, ray, &sp, &sm, depth, tree, stats);
        }
        let (kr, kt) = (material.reflectivity, material.transparency);
        if depth >= self.settings.max_depth || (kr <= 0.0 && kt <= 0.0) {
            return color;
        }
        // The normal facing the incoming ray (the shading normal, unless it disagrees with
        // the geometric side).
        let back = hit.is_back_face(ray.dir);
        let ng = if back { -hit.geometric_normal } else { hit.geometric_normal };
        // (The bump- or normal-mapped normal, when the material has one, so mirrors show it.)
        let shading_normal = if Texturing::perturbs(material) { n } else { hit.shading_normal };
        let ns = if shading_normal.dot(ray.dir) < 0.0 { shading_normal } else { -shading_normal };
        let nf = if ns.dot(ng) > 0.0 { ns } else { ng };
        // How the hit point moves with the pixel: the children's origins move with it.
        let moves = hit.differentials(ray, &differential);
        let mut reflect_weight = kr;
        if kt > 0.0 {
            let (n1, n2, inside) = if back {
                let (entry, rest) = media.left(hit.object);
                (entry.unwrap_or(material.ior), rest.current(), rest)
            } else {
                (media.current(), material.ior, media.entered(hit.object, material.ior))
            };
            match refract(ray.dir, nf, n1, n2) {
                Some(t_dir) => {
                    let t_dir = t_dir.normalize_or(ray.dir);
                    // Translucency: refracted rays spread in a lobe about the ideal direction.
                    let t_dir = if material.glossiness > 0.0 {
                        glossy_direction(t_dir, glossy_exponent(material.glossiness), tree.u2(depth, 2), ng)
                    } else {
                        t_dir
                    };
                    let f = if self.settings.fresnel { fresnel_dielectric(-ray.dir.dot(nf), n1, n2) } else { 0.0 };
                    reflect_weight += kt * f;
                    let trans_weight = kt * (1.0 - f);
                    // The filter colour scales what the branch can bring (for the cut-off).
                    let filter = material.transmission;
                    let branch_weight = weight * trans_weight * filter.max_element();
                    if trans_weight > 0.0 && Self::spawn(branch_weight, tree) {
                        let r = Ray::with_time(hit.offset_origin(t_dir), t_dir, ray.time);
                        let bend = |d: Vec3| refract(d, nf, n1, n2).map(|t| t.normalize_or(t_dir));
                        let differential = RayDifferential {
                            dodx: moves.dpdx,
                            dddx: directional(bend, ray.dir, differential.dddx),
                            dody: moves.dpdy,
                            dddy: directional(bend, ray.dir, differential.dddy),
                        };
                        let child = Branch { depth: depth + 1, weight: branch_weight, media: inside, differential };
                        color += trans_weight * filter * self.trace(&r, child, tree, stats);
                    }
                }
                None => reflect_weight += kt, // total internal reflection
            }
        }
        if reflect_weight > 0.0 && Self::spawn(weight * reflect_weight, tree) {
            let r_dir = reflect(ray.dir, nf).normalize_or(-ray.dir);
            // Glossy reflection: reflected rays spread in a lobe about the mirror direction.
            let r_dir = if material.glossiness > 0.0 {
                glossy_direction(r_dir, glossy_exponent(material.glossiness), tree.u2(depth, 0), ng)
            } else {
                r_dir
            };
            let r = Ray::with_time(hit.offset_origin(r_dir), r_dir, ray.time);
            // r = d − 2(d·n)n ⇒ ∂r = ∂d − 2[(∂d·n + d·∂n) n + (d·n) ∂n] (pbrt's rule; ∂n from
            // the surface's curvature, turned to the side the normal faces).
            let side = if nf.dot(hit.shading_normal) < 0.0 { -1.0 } else { 1.0 };
            let mirrored = |dd: Vec3, dn: Vec3| {
                let dn = dn * side;
                dd - (nf * (dd.dot(nf) + ray.dir.dot(dn)) + dn * ray.dir.dot(nf)) * 2.0
            };
            let differential = RayDifferential {
                dodx: moves.dpdx,
                dddx: mirrored(differential.dddx, moves.dndx),
                dody: moves.dpdy,
                dddy: mirrored(differential.dddy, moves.dndy),
            };
            let child = Branch { depth: depth + 1, weight: weight * reflect_weight, media, differential };
            color += reflect_weight * self.trace(&r, child, tree, stats);
        }
        color
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn media_stack_nests() {
        let m = Media::default();
        assert_eq!(m.current(), 1.0);
        let glass = m.entered(3, 1.5);
        let water = glass.entered(7, 1.33);
        assert_eq!(water.current(), 1.33);
        let (ior, back_in_glass) = water.left(7);
        assert_eq!((ior, back_in_glass.current()), (Some(1.5).map(|_| 1.33), 1.5));
        let (ior, out) = back_in_glass.left(3);
        assert_eq!((ior, out.current()), (Some(1.5), 1.0));
        assert_eq!(out.left(9).0, None, "leaving what was never entered");
        assert_eq!(Media::EMPTY, Media::default());
        // Overlapping (not nested) objects leave in any order.
        let (_, only_water) = water.left(3);
        assert_eq!(only_water.current(), 1.33);
    }
}
