//! A material's textures at a surface point, for both renderers: the lookups in the scene's
//! textures ([`super::scene_textures`]) that turn a [`Material`] into the reflectances of
//! one point ([`SurfaceMaterial`]), eight points at a time for the rasterizer's batches.
//!
//! The diffuse texture multiplies the ambient and diffuse colours, the specular texture the
//! specular colour, the emission texture the emission (glTF: the emissive factor times the
//! emissive texture). Each slot's texture transform maps (u, v) (and the footprint) before
//! the lookup. The occlusion texture (glTF, red channel) multiplies the ambient term only, by
//! 1 + strength · (occlusion − 1) (glTF's formula). A glTF metallic-roughness texture is
//! converted per texel: base colour (factor × base-colour texture × vertex colour), metallic
//! (factor × blue) and roughness (factor × green) become diffuse, specular and shininess by
//! [`empirical_from_metallic_roughness`], the conversion the glTF loader uses for materials
//! without that texture.
//!
//! Bump and normal maps perturb the shading normal ([`Texturing::normal`]), from the surface's
//! tangents ∂p/∂u, ∂p/∂v:
//!
//! - Bump mapping (notes: "The texture map is treated as a single-valued height function …
//!   just its partial derivatives"; Blinn 1978): for p' = p + B(u, v) n̂,
//!   n' = ∂p'/∂u × ∂p'/∂v ≈ ∂p/∂u × ∂p/∂v + B_u (n̂ × ∂p/∂v) + B_v (∂p/∂u × n̂), with B the
//!   height map's red channel times the slot's strength (MTL `-bm`), B_u and B_v central
//!   differences over the pixel's footprint (at least half a texel).
//! - Normal maps (tangent space, glTF `normalTexture`, MTL `norm`): n_t = 2c − 1 with its x
//!   and y scaled by the strength (glTF `scale`), n' = T n_t.x + B n_t.y + N n_t.z, where
//!   T is ∂p/∂u made orthogonal to the normal N and B = w (N × T) with w = ±1 the frame's
//!   handedness (the sign of (N × T)·∂p/∂v), glTF's convention. The tangents are the
//!   triangle's own (from its texture coordinates, as MikkTSpace computes them per
//!   triangle before averaging them per vertex); meshes' stored tangents are not read.

use super::illumination::SurfaceMaterial;
pub use super::scene_textures::{SceneTextures, TexPoint, TexPoint8};
use crate::math::lanes::{V3x8, LANES};
use crate::math::{Vec2, Vec3, Vec4};
use crate::scene::{AlphaMode, Environment, EnvironmentMap, Material, TextureSlot};
use crate::shading::batch::SurfaceMaterials;
use crate::texture::batch::Rgba8;
use crate::texture::TextureFilter;

/// The empirical model's terms of a glTF metallic-roughness surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Empirical {
    /// Diffuse (and ambient) reflectance.
    pub diffuse: Vec3,
    /// Specular reflectance.
    pub specular: Vec3,
    /// Specular exponent.
    pub shininess: f32,
}

/// The smallest GGX α = roughness² used (a perfectly smooth surface would need an infinite
/// exponent): with it the exponent reaches [`MAX_PBR_SHININESS`].
const MIN_PBR_ALPHA: f32 = 1e-4;

/// The largest exponent a metallic-roughness surface converts to: beyond it the highlight is
/// far below one pixel.
const MAX_PBR_SHININESS: f32 = 1e4;

/// Converts glTF metallic-roughness parameters (base colour, metallic m and roughness r, each
/// clamped to [0, 1]) to the empirical model:
///
/// - diffuse = base × (1 − m) (metals have no diffuse term),
/// - F₀ = lerp(0.04, base, m) (dielectrics reflect 4 % at normal incidence, metals their colour),
/// - shininess n = 2/α² − 2 with α = r² (the usual Blinn-Phong ↔ GGX correspondence),
///   clamped to [1, 10⁴],
/// - specular = min(1, F₀ · (n + 8)/8) (the normalization of Blinn-Phong, so rough
///   surfaces get dim wide highlights and smooth ones bright narrow ones).
#[inline]
pub fn empirical_from_metallic_roughness(base: Vec3, metallic: f32, roughness: f32) -> Empirical {
    let (metallic, roughness) = (metallic.clamp(0.0, 1.0), roughness.clamp(0.0, 1.0));
    let alpha = (roughness * roughness).max(MIN_PBR_ALPHA);
    let shininess = (2.0 / (alpha * alpha) - 2.0).clamp(1.0, MAX_PBR_SHININESS);
    let f0 = Vec3::splat(0.04).lerp(base, metallic);
    Empirical { diffuse: base * (1.0 - metallic), specular: (f0 * (shininess + 8.0) / 8.0).min(Vec3::ONE), shininess }
}

/// A material's texture values at one point, per slot (`None` where it has no texture, or,
/// for the metallic-roughness slot, no metallic-roughness factors).
#[derive(Clone, Copy, Debug, Default)]
struct SlotValues {
    diffuse: Option<Vec4>,
    metallic_roughness: Option<Vec4>,
    occlusion: Option<Vec4>,
    specular: Option<Vec4>,
    emission: Option<Vec4>,
}

/// The textures of a render and the filter setting.
#[derive(Clone, Copy, Debug)]
pub struct Texturing<'a> {
    /// The scene's textures.
    pub textures: &'a SceneTextures,
    /// The render setting `texture_filter`.
    pub filter: TextureFilter,
}

impl Texturing<'_> {
    /// The reflectances of `material` at a point of vertex colour `vertex_color` and texture
    /// position `at`.
    #[inline]
    pub fn surface(&self, material: &Material, vertex_color: Vec3, at: &TexPoint) -> SurfaceMaterial {
        let look = |s: &Option<TextureSlot>| s.as_ref().map(|s| self.textures.lookup(s, at, self.filter));
        let slots = &material.textures;
        let values = SlotValues {
            diffuse: look(&slots.diffuse),
            metallic_roughness: if material.metallic_roughness.is_some() {
                look(&slots.metallic_roughness)
            } else {
                None
            },
            occlusion: look(&slots.occlusion),
            specular: look(&slots.specular),
            emission: look(&slots.emission),
        };
        Self::surface_from(material, vertex_color, &values)
    }

    /// [`Self::surface`] of eight points at once (the rasterizer's batches; the lookups eight
    /// at a time by [`SceneTextures::lookup8`]), bit for bit: the same products lane by lane,
    /// and the metallic-roughness conversion one lane at a time.
    #[inline]
    pub fn surface8(&self, material: &Material, vertex_colors: &V3x8, at: &TexPoint8) -> SurfaceMaterials {
        let look = |s: &Option<TextureSlot>| s.as_ref().map(|s| self.textures.lookup8(s, at, self.filter));
        let slots = &material.textures;
        let rgb = |c: Rgba8| V3x8 { x: c[0], y: c[1], z: c[2] };
        let diffuse = look(&slots.diffuse);
        let (occlusion, specular, emission) = (look(&slots.occlusion), look(&slots.specular), look(&slots.emission));
        if material.metallic_roughness.is_some() {
            let metallic_roughness = look(&slots.metallic_roughness);
            let lane = |v: &Option<Rgba8>, k: usize| v.map(|c| Vec4::new(c[0].0[k], c[1].0[k], c[2].0[k], c[3].0[k]));
            let mut out = SurfaceMaterials::default();
            for k in 0..LANES {
                let values = SlotValues {
                    diffuse: lane(&diffuse, k),
                    metallic_roughness: lane(&metallic_roughness, k),
                    occlusion: lane(&occlusion, k),
                    specular: lane(&specular, k),
                    emission: lane(&emission, k),
                };
                out.set(k, &Self::surface_from(material, vertex_colors.get(k), &values));
            }
            return out;
        }
        // SurfaceMaterial::new, then `surface_from`'s products.
        let mut m = SurfaceMaterials::splat(&SurfaceMaterial::new(material, Vec3::ONE));
        m.ambient = V3x8::splat(material.ambient).mul3(*vertex_colors);
        m.diffuse = V3x8::splat(material.diffuse).mul3(*vertex_colors);
        if let Some(c) = diffuse.map(rgb) {
            m.ambient = m.ambient.mul3(c);
            m.diffuse = m.diffuse.mul3(c);
        }
        if let (Some(s), Some(o)) = (&slots.occlusion, occlusion) {
            m.ambient = m.ambient * ((o[0] - 1.0) * s.strength + 1.0);
        }
        if let Some(c) = specular.map(rgb) {
            m.specular = m.specular.mul3(c);
        }
        if let Some(c) = emission.map(rgb) {
            m.emission = m.emission.mul3(c);
        }
        m
    }

    /// The reflectances of `material` at a point of vertex colour `vertex_color` whose texture
    /// values are `v` (see the module docs).
    #[inline(always)]
    fn surface_from(material: &Material, vertex_color: Vec3, v: &SlotValues) -> SurfaceMaterial {
        let mut sm = SurfaceMaterial::new(material, vertex_color);
        let base = v.diffuse.map(Vec4::truncate);
        match &material.metallic_roughness {
            Some(f) => {
                // glTF: roughness in G, metalness in B; the base colour as the loader's.
                let t = v.metallic_roughness.unwrap_or(Vec4::ONE);
                let color = f.base_color * base.unwrap_or(Vec3::ONE) * vertex_color;
                let e = empirical_from_metallic_roughness(color, f.metallic * t.z, f.roughness * t.y);
                (sm.ambient, sm.diffuse, sm.specular, sm.shininess) = (e.diffuse, e.diffuse, e.specular, e.shininess);
            }
            None => {
                if let Some(c) = base {
                    sm.ambient *= c;
                    sm.diffuse *= c;
                }
            }
        }
        if let (Some(s), Some(occlusion)) = (&material.textures.occlusion, v.occlusion) {
            sm.ambient *= 1.0 + s.strength * (occlusion.x - 1.0);
        }
        if let Some(c) = v.specular {
            sm.specular *= c.truncate();
        }
        if let Some(c) = v.emission {
            sm.emission *= c.truncate();
        }
        sm
    }

    /// The shading normal `n` (unit, facing the viewer) after the material's bump and normal
    /// maps, for a surface of tangents `dpdu`, `dpdv` at `at`; `n` itself when the material
    /// has neither (or the tangents are degenerate). The normal map's frame is the mesh's
    /// interpolated `tangent` when it has one (xyz along ∂p/∂u, bitangent w (n × t), w
    /// already negated by the caller where `n` is a back face's flipped normal), else
    /// ∂p/∂u with the handedness of ∂p/∂v.
    #[inline]
    pub fn normal(
        &self,
        material: &Material,
        n: Vec3,
        (dpdu, dpdv): (Vec3, Vec3),
        tangent: Option<Vec4>,
        at: &TexPoint,
    ) -> Vec3 {
        let slots = &material.textures;
        let mut n = n;
        if let Some(s) = &slots.normal {
            let (along, w) = match tangent {
                Some(t) if t.truncate() != Vec3::ZERO => (t.truncate(), if t.w < 0.0 { -1.0 } else { 1.0 }),
                _ => (dpdu, 0.0),
            };
            let t = (along - n * n.dot(along)).normalize_or_zero();
            if t != Vec3::ZERO {
                let c = self.textures.lookup(s, at, self.filter);
                let m = Vec3::new((2.0 * c.x - 1.0) * s.strength, (2.0 * c.y - 1.0) * s.strength, 2.0 * c.z - 1.0);
                let w = if w != 0.0 {
                    w
                } else if n.cross(t).dot(dpdv) < 0.0 {
                    -1.0
                } else {
                    1.0
                };
                let b = n.cross(t) * w;
                n = (t * m.x + b * m.y + n * m.z).normalize_or(n);
            }
        }
        if let Some(s) = &slots.bump {
            let cross = dpdu.cross(dpdv);
            if cross.length_squared() > 0.0 {
                let (bu, bv) = self.height_gradient(s, at);
                let sign = if cross.dot(n) < 0.0 { -1.0 } else { 1.0 };
                let perturbed = cross + (n.cross(dpdv) * bu + dpdu.cross(n) * bv) * s.strength;
                n = (perturbed * sign).normalize_or(n);
            }
        }
        n
    }

    /// (∂B/∂u, ∂B/∂v) of the height map in slot `s` at `at`, by central differences over
    /// the footprint (at least half a texel), in the slot's (untransformed) coordinates.
    fn height_gradient(&self, s: &TextureSlot, at: &TexPoint) -> (f32, f32) {
        let texels = self.textures.texels(s.texture);
        let (uv, fp) = at.set(s.uv_set);
        let at = &TexPoint::new(uv, fp);
        // Steps in the surface's (u, v) that move half a texel in the texture after the
        // slot's transform, or the footprint if larger.
        let m = s.transform.matrix2;
        let texel = Vec2::new(
            0.5 / (m.x_axis.length() * texels.width() as f32).max(1e-12),
            0.5 / (m.y_axis.length() * texels.height() as f32).max(1e-12),
        );
        let du = (0.5 * (fp.duvdx.x.abs() + fp.duvdy.x.abs())).max(texel.x);
        let dv = (0.5 * (fp.duvdx.y.abs() + fp.duvdy.y.abs())).max(texel.y);
        let h = |d: Vec2| self.textures.lookup(s, &TexPoint::new(at.uv + d, at.footprint), self.filter).x;
        let bu = (h(Vec2::new(du, 0.0)) - h(Vec2::new(-du, 0.0))) / (2.0 * du);
        let bv = (h(Vec2::new(0.0, dv)) - h(Vec2::new(0.0, -dv))) / (2.0 * dv);
        (if bu.is_finite() { bu } else { 0.0 }, if bv.is_finite() { bv } else { 0.0 })
    }

    /// The environment's radiance from direction `dir` (any length), whose change per pixel
    /// is `dddx`, `dddy` (the lookup's footprint; zero for none).
    #[inline]
    pub fn environment(&self, env: &Environment, dir: Vec3, dddx: Vec3, dddy: Vec3) -> Vec3 {
        // The map turns by +rotation about y: look up the direction turned back.
        let turn = crate::math::Quat::from_rotation_y(-env.rotation);
        let (d, dx, dy) = (turn * dir, turn * dddx, turn * dddy);
        let cube = matches!(env.map, EnvironmentMap::Cube(_));
        let l = crate::texture::environment::lookup(d, dx, dy, cube);
        let id = match env.map {
            EnvironmentMap::Equirect(t) => t,
            EnvironmentMap::Cube(faces) => faces[l.face],
        };
        let at = TexPoint::new(l.uv, l.footprint);
        self.textures.lookup(&TextureSlot::new(id), &at, self.filter).truncate() * env.intensity
    }

    /// The coverage α of `material` at `at`: its `opacity` times the alpha of its opacity
    /// texture, or else of its diffuse texture ([`crate::scene::TextureSlots::opacity`]); `at` is `None`
    /// for a material that reads no texture.
    #[inline]
    pub fn alpha(&self, material: &Material, at: Option<&TexPoint>) -> f32 {
        let s = &material.textures;
        let texel = match (at, &s.opacity, &s.diffuse) {
            (Some(at), Some(slot), _) => self.textures.coverage(slot, at, self.filter),
            (Some(at), None, Some(slot)) => self.textures.lookup(slot, at, self.filter).w,
            _ => 1.0,
        };
        material.opacity * texel
    }

    /// Whether the surface of `material` is there at a point of coverage `alpha`, for
    /// visibility (the camera's, a shadow ray's or a shadow map's): the alpha test of a
    /// masked material; always for an opaque one; for a blended one, `blend_cutoff`
    /// (`None`: never, the caller blends it instead).
    #[inline]
    pub fn present(material: &Material, alpha: f32, blend_cutoff: Option<f32>) -> bool {
        match material.alpha_mode {
            AlphaMode::Opaque => true,
            AlphaMode::Mask => alpha >= material.alpha_cutoff,
            AlphaMode::Blend => blend_cutoff.is_some_and(|c| alpha >= c),
        }
    }

    /// Whether `material` perturbs its normals (bump or normal map).
    #[inline]
    pub fn perturbs(material: &Material) -> bool {
        material.textures.normal.is_some() || material.textures.bump.is_some()
    }

    /// Whether `material` reads any texture at all (so a renderer may skip computing the
    /// footprint).
    #[inline]
    pub fn reads(material: &Material) -> bool {
        let s = &material.textures;
        s.diffuse.is_some()
            || s.specular.is_some()
            || s.emission.is_some()
            || s.occlusion.is_some()
            || s.metallic_roughness.is_some()
            || (s.opacity.is_some() && material.uses_alpha())
            || Self::perturbs(material)
    }

    /// λ of the material's first colour texture at `at` (diffuse, specular, emission), or
    /// `None` when it has none.
    pub fn lod(&self, material: &Material, at: &TexPoint) -> Option<f32> {
        let s = &material.textures;
        let slot = s.diffuse.as_ref().or(s.specular.as_ref()).or(s.emission.as_ref())?;
        Some(self.textures.lod(slot, at))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metallic_roughness_conversion_at_its_ends() {
        let base = Vec3::new(0.8, 0.4, 0.2);
        // A rough dielectric: its base colour as diffuse, a dim 4 % highlight of exponent 1.
        let e = empirical_from_metallic_roughness(base, 0.0, 1.0);
        assert_eq!((e.diffuse, e.shininess), (base, 1.0));
        assert!((e.specular - Vec3::splat(0.04 * 9.0 / 8.0)).abs().max_element() < 1e-6);
        // A metal: no diffuse term, its colour as F₀; half roughness gives α = 1/4, n = 30.
        let e = empirical_from_metallic_roughness(base, 1.0, 0.5);
        assert_eq!((e.diffuse, e.shininess), (Vec3::ZERO, 30.0));
        assert!((e.specular - (base * 38.0 / 8.0).min(Vec3::ONE)).abs().max_element() < 1e-6);
        // Out-of-range inputs are clamped; a mirror-smooth surface stops at the largest exponent.
        assert_eq!(
            empirical_from_metallic_roughness(base, -1.0, 2.0),
            empirical_from_metallic_roughness(base, 0.0, 1.0)
        );
        assert_eq!(empirical_from_metallic_roughness(base, 0.0, 0.0).shininess, MAX_PBR_SHININESS);
    }
}
