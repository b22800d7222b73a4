//! glTF materials and textures as Lambert's materials, texture slots and scene textures.
//!
//! - `baseColorFactor` → diffuse and ambient, `baseColorTexture` → the diffuse slot;
//!   `emissiveFactor` (× `KHR_materials_emissive_strength`'s `emissiveStrength`) → emission,
//!   `emissiveTexture` → the emission slot (emission = factor × texture); `normalTexture` →
//!   the normal slot, its `scale` the slot's strength; `occlusionTexture` → the occlusion slot
//!   (it multiplies the ambient term only, by 1 + strength · (occlusion.r − 1)), its
//!   `strength` the slot's; `doubleSided`; `alphaMode` (OPAQUE, MASK with `alphaCutoff`,
//!   BLEND) → [`Material::alpha_mode`] and `alpha_cutoff`, the base colour's alpha
//!   (`baseColorFactor`'s, clamped to [0, 1]) → `opacity`, times the base colour texture's
//!   alpha at each point.
//! - Metallic/roughness become the empirical model by
//!   [`crate::shading::textured::empirical_from_metallic_roughness`]. With a
//!   `metallicRoughnessTexture` or a `baseColorTexture` the renderers convert factors ×
//!   texels at every point (the material keeps the factors in
//!   [`Material::metallic_roughness`] and the textures in its slots), so a metal's base
//!   colour texture colours its highlights and reflections (metals have no diffuse term for
//!   it to modulate); the material's own diffuse, specular and shininess (what
//!   flat and Gouraud shading use) are converted from the factors times the texture's mean.
//! - Textures: base colour and emission are sRGB-decoded, all others (normal, occlusion,
//!   metallicRoughness) stay linear. Sampler wrap modes map to [`WrapMode`] (REPEAT → Repeat,
//!   CLAMP_TO_EDGE → Clamp, MIRRORED_REPEAT → Mirror), and its filters to
//!   [`Texture::filter`], used when the render setting `texture_filter` is `auto`. Lambert
//!   has one filter for minification and magnification, so `minFilter` decides:
//!
//!   | minFilter | magFilter | filter |
//!   | --- | --- | --- |
//!   | NEAREST | any | nearest |
//!   | LINEAR | any | bilinear |
//!   | NEAREST_MIPMAP_NEAREST, LINEAR_MIPMAP_NEAREST | any | mip |
//!   | NEAREST_MIPMAP_LINEAR, LINEAR_MIPMAP_LINEAR | any | trilinear |
//!   | absent | NEAREST | nearest |
//!   | absent | LINEAR or absent | none (the setting's default, trilinear) |
//!
//! - `KHR_texture_transform` on any textureInfo (normal and occlusion too) becomes the
//!   slot's transform. The extension maps glTF's uv (origin top-left, v down) by
//!   uv_t = T · R · S · uv = o + R(θ)(s ⊙ uv) with R(θ) = [[cos θ, sin θ], [−sin θ, cos θ]]
//!   (rows): "counter-clockwise" in glTF's v-down space, as the extension's text, its sample
//!   model and the three.js, Babylon and Blender implementations have it (the GLSL listing in
//!   the extension, read column-major, has the opposite sign: KhronosGroup/glTF issue 1563).
//!   Lambert's uv is F(uv_glTF) with F(u, v) = (u, 1 − v), so the slot's transform is
//!   F ∘ T_glTF ∘ F. `texCoord` (on the textureInfo or in the extension) 0 or 1 is the
//!   slot's `uv_set`; another set is warned about and read as 0.

use super::gltf::Ctx;
use super::texture::ColorSpace;
use crate::math::{Affine2, Mat2, Vec2, Vec3};
use crate::scene::{AlphaMode, Material, MetallicRoughness, Scene, Texture, TextureId, TextureSlot, WrapMode};
use crate::shading::textured::empirical_from_metallic_roughness;
use crate::texture::TextureFilter;
use crate::{Error, FileLoc, Result};

pub(super) fn wrap(mode: gltf::texture::WrappingMode) -> WrapMode {
    match mode {
        gltf::texture::WrappingMode::Repeat => WrapMode::Repeat,
        gltf::texture::WrappingMode::ClampToEdge => WrapMode::Clamp,
        gltf::texture::WrappingMode::MirroredRepeat => WrapMode::Mirror,
    }
}

/// The filter a sampler asks for (the module's table).
pub(super) fn filter(
    min: Option<gltf::texture::MinFilter>,
    mag: Option<gltf::texture::MagFilter>,
) -> Option<TextureFilter> {
    use gltf::texture::{MagFilter, MinFilter};
    match (min, mag) {
        (Some(MinFilter::Nearest), _) => Some(TextureFilter::Nearest),
        (Some(MinFilter::Linear), _) => Some(TextureFilter::Bilinear),
        (Some(MinFilter::NearestMipmapNearest | MinFilter::LinearMipmapNearest), _) => Some(TextureFilter::Mip),
        (Some(MinFilter::NearestMipmapLinear | MinFilter::LinearMipmapLinear), _) => Some(TextureFilter::Trilinear),
        (None, Some(MagFilter::Nearest)) => Some(TextureFilter::Nearest),
        (None, Some(MagFilter::Linear) | None) => None,
    }
}

/// `KHR_texture_transform` (glTF's uv, v down) as Lambert's slot transform, F ∘ T ∘ F with
/// F(u, v) = (u, 1 − v) (see the module docs for R's sign).
pub(super) fn slot_transform(offset: [f32; 2], rotation: f32, scale: [f32; 2]) -> Affine2 {
    let (sin, cos) = rotation.sin_cos();
    // Columns of R = [[cos, sin], [−sin, cos]].
    let r = Mat2::from_cols(Vec2::new(cos, -sin), Vec2::new(sin, cos));
    let t = Affine2::from_mat2_translation(r * Mat2::from_diagonal(Vec2::from(scale)), Vec2::from(offset));
    let flip = Affine2::from_mat2_translation(Mat2::from_diagonal(Vec2::new(1.0, -1.0)), Vec2::Y);
    flip * t * flip
}

/// What a textureInfo's `KHR_texture_transform` says.
struct TransformExt {
    offset: [f32; 2],
    rotation: f32,
    scale: [f32; 2],
    tex_coord: Option<u32>,
}

/// The extension of a normal or occlusion textureInfo (which the `gltf` crate leaves as JSON).
fn transform_from_json(v: &gltf::json::Value, field: &str, path: &std::path::Path) -> Result<TransformExt> {
    let t: gltf::json::extensions::texture::TextureTransform =
        gltf::json::deserialize::from_value(v.clone()).map_err(|e| {
            Error::parse(FileLoc::field(path, format!("{field}.extensions.KHR_texture_transform")), e.to_string())
        })?;
    Ok(TransformExt { offset: t.offset.0, rotation: t.rotation.0, scale: t.scale.0, tex_coord: t.tex_coord })
}

impl Ctx<'_> {
    /// The scene texture of glTF texture `t` decoded in `space`, made once per (image,
    /// colour space, wrap modes, filter).
    pub(super) fn texture(&mut self, scene: &mut Scene, t: &gltf::Texture, space: ColorSpace) -> Result<TextureId> {
        let sampler = t.sampler();
        let (wrap_u, wrap_v) = (wrap(sampler.wrap_s()), wrap(sampler.wrap_t()));
        let filter = filter(sampler.min_filter(), sampler.mag_filter());
        let key = (self.images.source[t.source().index()], space, wrap_u, wrap_v, filter);
        self.used.insert(t.index());
        if let Some(&id) = self.textures.get(&key) {
            return Ok(id);
        }
        let field = format!("textures[{}]", t.index());
        let image = self
            .images
            .texels(t.source().index(), space, self.files)
            .map_err(|e| Error::parse(FileLoc::field(self.path, field), e.to_string()))?;
        let name = t
            .name()
            .or_else(|| t.source().name())
            .map(str::to_string)
            .unwrap_or_else(|| format!("{} texture {}", self.path.display(), t.index()));
        scene.textures.push(Texture { name, texels: image, wrap_u, wrap_v, filter });
        let id = (scene.textures.len() - 1) as TextureId;
        self.textures.insert(key, id);
        Ok(id)
    }

    /// Mean of channel `c` of a texture's image (for the metallic/roughness fallback).
    fn mean_channel(&mut self, t: &gltf::Texture, c: usize) -> Result<f32> {
        let texels = self.images.texels(t.source().index(), ColorSpace::Linear, self.files)?;
        let texels = texels.to_linear();
        if texels.is_empty() {
            return Ok(1.0);
        }
        let sum: f64 = texels.iter().map(|p| p[c] as f64).sum();
        Ok((sum / texels.len() as f64) as f32)
    }

    fn warn(&mut self, field: &str, what: String) {
        self.files.warnings.push(format!("{} ({field}): {what}", self.path.display()));
    }

    /// `v` clamped to [0, 1], with a warning naming `at`.`key` when it was outside (or 1 when
    /// not finite).
    fn unit(&mut self, v: f32, at: &str, key: &str) -> f32 {
        if (0.0..=1.0).contains(&v) {
            return v;
        }
        let clamped = if v.is_finite() { v.clamp(0.0, 1.0) } else { 1.0 };
        self.warn(&format!("{at}.{key}"), format!("{v} is not in [0, 1]; using {clamped}"));
        clamped
    }

    /// The slot of a textureInfo at JSON path `field`: its texture, transform and strength 1.
    fn slot(
        &mut self,
        scene: &mut Scene,
        texture: &gltf::Texture,
        space: ColorSpace,
        field: &str,
        tex_coord: u32,
        ext: Option<TransformExt>,
    ) -> Result<TextureSlot> {
        let mut slot = TextureSlot::new(self.texture(scene, texture, space)?);
        let set = ext.as_ref().and_then(|e| e.tex_coord).unwrap_or(tex_coord);
        match set {
            0 | 1 => slot.uv_set = set as u8,
            _ => self.warn(
                field,
                format!("texture coordinate set {set} (TEXCOORD_{set}); Lambert reads TEXCOORD_0 and _1: using 0"),
            ),
        }
        if let Some(e) = ext {
            let transform = slot_transform(e.offset, e.rotation, e.scale);
            if transform.is_finite() {
                slot.transform = transform;
            } else {
                self.warn(field, "KHR_texture_transform is not finite; ignored".into());
            }
        }
        Ok(slot)
    }

    fn info_slot(
        &mut self,
        scene: &mut Scene,
        info: &gltf::texture::Info,
        space: ColorSpace,
        field: &str,
    ) -> Result<TextureSlot> {
        let ext = info.texture_transform().map(|t| TransformExt {
            offset: t.offset(),
            rotation: t.rotation(),
            scale: t.scale(),
            tex_coord: t.tex_coord(),
        });
        self.slot(scene, &info.texture(), space, field, info.tex_coord(), ext)
    }

    /// Lambert's material for glTF material `m` (see the module docs).
    pub(super) fn material(&mut self, scene: &mut Scene, m: &gltf::Material) -> Result<Material> {
        let at = match m.index() {
            Some(i) => format!("materials[{i}]"),
            None => "default material".into(),
        };
        let pbr = m.pbr_metallic_roughness();
        let [r, g, b, a] = pbr.base_color_factor();
        let base = Vec3::new(r, g, b);
        let factors = MetallicRoughness {
            base_color: base,
            metallic: pbr.metallic_factor().clamp(0.0, 1.0),
            roughness: pbr.roughness_factor().clamp(0.0, 1.0),
        };
        let (mut metallic, mut roughness) = (factors.metallic, factors.roughness);
        if let Some(info) = pbr.metallic_roughness_texture() {
            // glTF: roughness in G, metalness in B.
            roughness *= self.mean_channel(&info.texture(), 1)?;
            metallic *= self.mean_channel(&info.texture(), 2)?;
        }
        let e = empirical_from_metallic_roughness(base, metallic, roughness);
        let mut emission = Vec3::from(m.emissive_factor());
        if let Some(strength) = m.emissive_strength() {
            if strength.is_finite() && strength >= 0.0 {
                emission *= strength;
            } else {
                self.warn(&at, format!("emissiveStrength {strength} is negative or not finite; using 1"));
            }
        }
        let mut out = Material {
            name: m.name().map(str::to_string).unwrap_or_else(|| match m.index() {
                Some(i) => format!("material {i}"),
                None => "default".into(),
            }),
            ambient: e.diffuse,
            diffuse: e.diffuse,
            specular: e.specular,
            shininess: e.shininess,
            emission,
            double_sided: m.double_sided(),
            alpha_mode: match m.alpha_mode() {
                gltf::material::AlphaMode::Opaque => AlphaMode::Opaque,
                gltf::material::AlphaMode::Mask => AlphaMode::Mask,
                gltf::material::AlphaMode::Blend => AlphaMode::Blend,
            },
            ..Material::default()
        };
        out.opacity = self.unit(a, &at, "pbrMetallicRoughness.baseColorFactor[3]");
        if let Some(cutoff) = m.alpha_cutoff() {
            out.alpha_cutoff = self.unit(cutoff, &at, "alphaCutoff");
        }
        if let Some(info) = pbr.base_color_texture() {
            let field = format!("{at}.pbrMetallicRoughness.baseColorTexture");
            out.textures.diffuse = Some(self.info_slot(scene, &info, ColorSpace::Srgb, &field)?);
        }
        if let Some(info) = pbr.metallic_roughness_texture() {
            let field = format!("{at}.pbrMetallicRoughness.metallicRoughnessTexture");
            out.textures.metallic_roughness = Some(self.info_slot(scene, &info, ColorSpace::Linear, &field)?);
        }
        if out.textures.diffuse.is_some() || out.textures.metallic_roughness.is_some() {
            out.metallic_roughness = Some(factors);
        }
        if let Some(info) = m.emissive_texture() {
            let field = format!("{at}.emissiveTexture");
            out.textures.emission = Some(self.info_slot(scene, &info, ColorSpace::Srgb, &field)?);
        }
        if let Some(info) = m.normal_texture() {
            let field = format!("{at}.normalTexture");
            let ext = match info.extension_value("KHR_texture_transform") {
                Some(v) => Some(transform_from_json(v, &field, self.path)?),
                None => None,
            };
            let mut slot = self.slot(scene, &info.texture(), ColorSpace::Linear, &field, info.tex_coord(), ext)?;
            slot.strength = info.scale();
            out.textures.normal = Some(slot);
        }
        if let Some(info) = m.occlusion_texture() {
            let field = format!("{at}.occlusionTexture");
            let ext = match info.extension_value("KHR_texture_transform") {
                Some(v) => Some(transform_from_json(v, &field, self.path)?),
                None => None,
            };
            let mut slot = self.slot(scene, &info.texture(), ColorSpace::Linear, &field, info.tex_coord(), ext)?;
            let strength = info.strength();
            slot.strength = strength.clamp(0.0, 1.0);
            if slot.strength != strength {
                self.warn(&field, format!("strength {strength} is outside 0 ..= 1; clamped"));
            }
            out.textures.occlusion = Some(slot);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The extension's uv_t = o + R(θ)(s ⊙ uv), R = [[cos, sin], [−sin, cos]], in glTF's uv,
    /// written out component by component.
    fn gltf_reference(uv: Vec2, offset: [f32; 2], rotation: f32, scale: [f32; 2]) -> Vec2 {
        let (s, c) = rotation.sin_cos();
        let (x, y) = (scale[0] * uv.x, scale[1] * uv.y);
        Vec2::new(offset[0] + c * x + s * y, offset[1] - s * x + c * y)
    }

    #[test]
    fn texture_transforms_follow_the_extension_in_lambert_coordinates() {
        let flip = |p: Vec2| Vec2::new(p.x, 1.0 - p.y);
        let cases = [
            ([0.0, 0.0], 0.0, [1.0, 1.0]),
            ([0.5, 0.25], 0.0, [1.0, 1.0]),
            ([0.0, 0.0], 0.0, [2.0, 3.0]),
            ([0.0, 0.0], std::f32::consts::FRAC_PI_8, [1.0, 1.0]),
            ([-0.2, 0.7], 1.3, [1.5, 0.5]),
        ];
        let points = [Vec2::ZERO, Vec2::X, Vec2::Y, Vec2::new(0.3, 0.8), Vec2::new(-2.0, 5.0)];
        for (offset, rotation, scale) in cases {
            let t = slot_transform(offset, rotation, scale);
            for p in points {
                // A point of Lambert's uv is F(p_glTF); its lookup must be F(T(p_glTF)).
                let ours = t.transform_point2(p);
                let expected = flip(gltf_reference(flip(p), offset, rotation, scale));
                assert!(
                    (ours - expected).abs().max_element() < 1e-5,
                    "{offset:?} {rotation} {scale:?} at {p}: {ours} vs {expected}"
                );
            }
        }
        // The identity stays the identity; an offset along glTF's v (down) moves Lambert's v down.
        assert!(slot_transform([0.0, 0.0], 0.0, [1.0, 1.0]).abs_diff_eq(Affine2::IDENTITY, 1e-6));
        assert_eq!(
            slot_transform([0.0, 0.25], 0.0, [1.0, 1.0]).transform_point2(Vec2::new(0.5, 0.5)),
            Vec2::new(0.5, 0.25)
        );
        // A quarter turn takes glTF's +u to −v (towards the image's top edge, v = 0), which in
        // Lambert's v-up coordinates is +v.
        let quarter = slot_transform([0.0, 0.0], std::f32::consts::FRAC_PI_2, [1.0, 1.0]);
        let d = quarter.transform_vector2(Vec2::X);
        assert!((d - Vec2::Y).length() < 1e-6, "{d}");
    }

    #[test]
    fn sampler_filters_map_to_texture_filters() {
        use gltf::texture::{MagFilter as G, MinFilter as M};
        use TextureFilter as F;
        let cases = [
            (Some(M::Nearest), Some(G::Linear), Some(F::Nearest)),
            (Some(M::Linear), Some(G::Nearest), Some(F::Bilinear)),
            (Some(M::NearestMipmapNearest), None, Some(F::Mip)),
            (Some(M::LinearMipmapNearest), Some(G::Linear), Some(F::Mip)),
            (Some(M::NearestMipmapLinear), None, Some(F::Trilinear)),
            (Some(M::LinearMipmapLinear), Some(G::Nearest), Some(F::Trilinear)),
            (None, Some(G::Nearest), Some(F::Nearest)),
            (None, Some(G::Linear), None),
            (None, None, None),
        ];
        for (min, mag, expected) in cases {
            assert_eq!(filter(min, mag), expected, "{min:?} {mag:?}");
        }
    }
}
