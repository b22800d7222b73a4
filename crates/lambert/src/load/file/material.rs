//! `[[material]]` tables: the notes' empirical material (ambient, diffuse, specular,
//! shininess) plus the ray tracer's fields and texture files.
//!
//! Colour textures (`diffuse_texture`, `specular_texture`, `emission_texture`) are decoded
//! from sRGB to linear; data textures (`normal_texture`, `bump_texture`, `opacity_texture`,
//! `displacement_texture`) stay as stored.
//! A texture is a file or a procedural pattern (`{ pattern = "checker", ... }`); the
//! material's `texture_scale`, `texture_offset` and `texture_rotation` map (u, v) for all
//! its textures, and `texture_filter` overrides the render's `auto` filter for them.

use super::schema::At;
use super::schema::{EnvironmentDef, MaterialDef, ProceduralDef, TextureDef, Triple, WrapDef};
use super::{finite3, Builder};
use crate::load::model::texture::{self, ColorSpace};
use crate::math::{Affine2, Vec2, Vec3};
use crate::scene::{Environment, EnvironmentMap, Material, MaterialId, Texture, TextureId, TextureSlot, WrapMode};
use crate::texture::{Procedural, TextureFilter};
use crate::Result;
use std::ops::Range;

/// The most uniform tessellation rounds (4⁸ = 65,536 triangles per input triangle).
const MAX_DISPLACEMENT_LEVELS: u32 = 8;

/// The name that objects without a `material` use, if the file defines it.
pub(super) const DEFAULT_MATERIAL: &str = "default";

impl Builder<'_> {
    /// Adds every `[[material]]`, in file order.
    pub(super) fn materials(&mut self, defs: &[At<MaterialDef>]) -> Result<()> {
        for (i, def) in defs.iter().enumerate() {
            let span = def.span();
            let m = def.get_ref();
            let ctx = self.ctx;
            let label = format!("material[{i}]");
            let name = m.name.clone().ok_or_else(|| ctx.error(&span, None, &label, "`name` is required"))?;
            if name.is_empty() {
                return Err(ctx.error(&span, Some("name"), &label, "`name` must not be empty"));
            }
            if let Some((_, first)) = self.materials.get(&name) {
                let at = first.map_or_else(|| "earlier".to_string(), |line| format!("at line {line}"));
                let msg = format!("duplicate material name '{name}' (first defined {at})");
                return Err(ctx.error(&span, Some("name"), &label, msg));
            }
            let label = format!("material '{name}'");
            let color = |key: &str, v: Option<Triple>, default: Vec3| -> Result<Vec3> {
                let Some(v) = v else { return Ok(default) };
                let c = Vec3::from(v.0);
                if c.is_finite() && c.min_element() >= 0.0 {
                    Ok(c)
                } else {
                    Err(ctx.error(&span, Some(key), &label, format!("colour {c} must be finite and ≥ 0")))
                }
            };
            let scalar = |key: &str, v: Option<f32>, default: f32, lo: f32, hi: f32| -> Result<f32> {
                let Some(v) = v else { return Ok(default) };
                if v.is_finite() && v >= lo && v <= hi {
                    Ok(v)
                } else {
                    let range = if hi.is_finite() { format!("[{lo}, {hi}]") } else { format!("≥ {lo}") };
                    Err(ctx.error(&span, Some(key), &label, format!("{v} is not in {range}")))
                }
            };
            let base = Material::default();
            let diffuse = color("diffuse", m.diffuse, base.diffuse)?;
            let mut mat = Material {
                name: name.clone(),
                ambient: color("ambient", m.ambient, diffuse)?,
                diffuse,
                specular: color("specular", m.specular, base.specular)?,
                shininess: scalar("shininess", m.shininess, base.shininess, 0.0, f32::INFINITY)?,
                emission: color("emission", m.emission, base.emission)?,
                reflectivity: scalar("reflectivity", m.reflectivity, base.reflectivity, 0.0, 1.0)?,
                transparency: scalar("transparency", m.transparency, base.transparency, 0.0, 1.0)?,
                transmission: base.transmission,
                ior: scalar("ior", m.ior, base.ior, 0.0, f32::INFINITY)?,
                glossiness: scalar("glossiness", m.glossiness, base.glossiness, 0.0, 1.0)?,
                textures: Default::default(),
                alpha_mode: m.alpha_mode.unwrap_or_default(),
                opacity: scalar("opacity", m.opacity, base.opacity, 0.0, 1.0)?,
                alpha_cutoff: scalar("alpha_cutoff", m.alpha_cutoff, base.alpha_cutoff, 0.0, 1.0)?,
                displacement: crate::scene::Displacement {
                    midlevel: scalar(
                        "displacement_midlevel",
                        m.displacement_midlevel,
                        0.0,
                        f32::NEG_INFINITY,
                        f32::INFINITY,
                    )?,
                    levels: m.displacement_levels.unwrap_or(0),
                    max_edge: match m.displacement_max_edge {
                        None => None,
                        Some(e) => {
                            Some(scalar("displacement_max_edge", Some(e), 0.0, f32::MIN_POSITIVE, f32::INFINITY)?)
                        }
                    },
                },
                metallic_roughness: None,
                mapping: crate::texture::Mapping::UV,
                shading: m.shading,
                double_sided: m.double_sided.unwrap_or(base.double_sided),
                depth_bias_factor: m.depth_bias_factor.unwrap_or(base.depth_bias_factor),
                depth_bias_units: m.depth_bias_units.unwrap_or(base.depth_bias_units),
            };
            if mat.ior == 0.0 {
                return Err(ctx.error(&span, Some("ior"), &label, "ior must be > 0"));
            }
            let wrap = match m.texture_wrap.unwrap_or(WrapDef::Repeat) {
                WrapDef::Repeat => WrapMode::Repeat,
                WrapDef::Clamp => WrapMode::Clamp,
                WrapDef::Mirror => WrapMode::Mirror,
            };
            let finite2 = |key: &str, v: Option<[f32; 2]>, default: f32| -> Result<Vec2> {
                let v = v.map_or(Vec2::splat(default), Vec2::from);
                if v.is_finite() {
                    Ok(v)
                } else {
                    Err(ctx.error(&span, Some(key), &label, format!("{v} is not finite")))
                }
            };
            let size = finite2("mapping_size", m.mapping_size, 1.0)?;
            if size.min_element() <= 0.0 {
                return Err(ctx.error(&span, Some("mapping_size"), &label, format!("{size} must be positive")));
            }
            mat.mapping = crate::texture::Mapping {
                kind: m.mapping.unwrap_or_default(),
                axis: m.mapping_axis.unwrap_or_default(),
                size,
            };
            let scale = finite2("texture_scale", m.texture_scale, 1.0)?;
            let offset = finite2("texture_offset", m.texture_offset, 0.0)?;
            let rotation = m.texture_rotation.unwrap_or(0.0);
            if !rotation.is_finite() {
                return Err(ctx.error(&span, Some("texture_rotation"), &label, "must be finite (degrees)"));
            }
            if m.texture_filter == Some(TextureFilter::Auto) {
                return Err(ctx.error(&span, Some("texture_filter"), &label, "a material names a filter, not auto"));
            }
            // uv' = offset + R(rotation) · (scale ⊙ uv).
            let transform = Affine2::from_scale_angle_translation(scale, rotation.to_radians(), offset);
            let filter = m.texture_filter;
            let slot = |b: &mut Self, key: &str, def: &Option<TextureDef>, srgb: bool| -> Result<Option<TextureSlot>> {
                let texture = match def {
                    None => return Ok(None),
                    Some(TextureDef::File(file)) => b.texture(&span, key, &label, file, srgb, (wrap, filter))?,
                    Some(TextureDef::Procedural(p)) => b.procedural(&span, key, &label, p, wrap, filter)?,
                };
                Ok(Some(TextureSlot { transform, ..TextureSlot::new(texture) }))
            };
            mat.textures.diffuse = slot(self, "diffuse_texture", &m.diffuse_texture, true)?;
            mat.textures.specular = slot(self, "specular_texture", &m.specular_texture, true)?;
            mat.textures.emission = slot(self, "emission_texture", &m.emission_texture, true)?;
            mat.textures.normal = slot(self, "normal_texture", &m.normal_texture, false)?;
            mat.textures.bump = slot(self, "bump_texture", &m.bump_texture, false)?;
            mat.textures.opacity = slot(self, "opacity_texture", &m.opacity_texture, false)?;
            mat.textures.displacement = slot(self, "displacement_texture", &m.displacement_texture, false)?
                .map(|s| TextureSlot { strength: m.displacement_scale.unwrap_or(1.0), ..s });
            if let Some(scale) = m.displacement_scale {
                scalar("displacement_scale", Some(scale), 1.0, f32::NEG_INFINITY, f32::INFINITY)?;
            }
            if mat.displacement.levels > MAX_DISPLACEMENT_LEVELS {
                let msg = format!("{} is more than {MAX_DISPLACEMENT_LEVELS}", mat.displacement.levels);
                return Err(ctx.error(&span, Some("displacement_levels"), &label, msg));
            }
            let id = self.scene.add_material(mat);
            self.materials.insert(name, (id, ctx.line_of(span.start)));
        }
        Ok(())
    }

    /// The material objects use when neither they nor an ancestor name one: the file's
    /// material called `default` if there is one, else a built-in grey matte.
    pub(super) fn default_material(&mut self) -> MaterialId {
        if let Some((id, _)) = self.materials.get(DEFAULT_MATERIAL) {
            return *id;
        }
        *self.default_material.get_or_insert_with(|| self.scene.add_material(Material::default()))
    }

    /// Decodes (once) the texture file `reference`.
    fn texture(
        &mut self,
        span: &Range<usize>,
        key: &str,
        label: &str,
        reference: &str,
        srgb: bool,
        (wrap, filter): (WrapMode, Option<TextureFilter>),
    ) -> Result<TextureId> {
        let path = self.existing_file(span, key, label, reference)?;
        if let Some(id) = self.textures.get(&(path.clone(), srgb, wrap, filter)) {
            return Ok(*id);
        }
        let space = if srgb { ColorSpace::Srgb } else { ColorSpace::Linear };
        let image = self
            .files
            .texture(&path, space)
            .map_err(|e| self.ctx.error(span, Some(key), label, format!("cannot load texture: {e}")))?;
        let mut texture = texture::texture(&path, image);
        texture.wrap_u = wrap;
        texture.wrap_v = wrap;
        texture.filter = filter;
        self.scene.textures.push(texture);
        let id = (self.scene.textures.len() - 1) as TextureId;
        self.textures.insert((path, srgb, wrap, filter), id);
        Ok(id)
    }

    /// The `[environment]` table: an equirectangular `map` (repeating around, clamped at the
    /// poles) or six cube `faces` (+x, −x, +y, −y, +z, −z; clamped), colour images (8-bit
    /// ones sRGB-decoded), times `intensity`, turned by `rotation` degrees about y.
    pub(super) fn environment(&mut self, def: &At<EnvironmentDef>) -> Result<()> {
        let (span, label) = (def.span(), "[environment]".to_string());
        let ctx = self.ctx;
        let def = def.get_ref();
        let intensity = def.intensity.unwrap_or(1.0);
        if !(intensity.is_finite() && intensity >= 0.0) {
            return Err(ctx.error(&span, Some("intensity"), &label, format!("{intensity} must be finite and ≥ 0")));
        }
        let rotation = def.rotation.unwrap_or(0.0);
        if !rotation.is_finite() {
            return Err(ctx.error(&span, Some("rotation"), &label, "must be finite (degrees)"));
        }
        let one = |b: &mut Self, key: &str, t: &TextureDef, u: WrapMode, v: WrapMode| -> Result<TextureId> {
            let id = match t {
                TextureDef::File(file) => b.texture(&span, key, &label, file, true, (u, None))?,
                TextureDef::Procedural(p) => b.procedural(&span, key, &label, p, u, None)?,
            };
            let tex = &mut b.scene.textures[id as usize];
            (tex.wrap_u, tex.wrap_v) = (u, v);
            Ok(id)
        };
        let map = match (&def.map, &def.faces) {
            (Some(m), None) => EnvironmentMap::Equirect(one(self, "map", m, WrapMode::Repeat, WrapMode::Clamp)?),
            (None, Some(faces)) if faces.len() == 6 => {
                let mut ids = [0; 6];
                for (id, f) in ids.iter_mut().zip(faces) {
                    *id = one(self, "faces", f, WrapMode::Clamp, WrapMode::Clamp)?;
                }
                EnvironmentMap::Cube(ids)
            }
            (None, Some(faces)) => {
                let n = faces.len();
                return Err(ctx.error(
                    &span,
                    Some("faces"),
                    &label,
                    format!("{n} faces; a cube has 6 (+x, −x, +y, −y, +z, −z)"),
                ));
            }
            (Some(_), Some(_)) => {
                return Err(ctx.error(&span, Some("faces"), &label, "give `map` or `faces`, not both"))
            }
            (None, None) => {
                return Err(ctx.error(&span, None, &label, "needs `map` (equirectangular) or `faces` (a cube)"))
            }
        };
        self.scene.environment = Some(Environment { map, intensity, rotation: rotation.to_radians() });
        Ok(())
    }

    /// Bakes a procedural texture.
    fn procedural(
        &mut self,
        span: &Range<usize>,
        key: &str,
        label: &str,
        def: &ProceduralDef,
        wrap: WrapMode,
        filter: Option<TextureFilter>,
    ) -> Result<TextureId> {
        let mut p = Procedural::new(def.pattern);
        p.size = def.size.unwrap_or(p.size);
        p.cells = def.cells.unwrap_or(p.cells);
        if let Some([a, b]) = def.colors {
            p.colors = [finite3(self.ctx, span, key, label, a.0)?, finite3(self.ctx, span, key, label, b.0)?];
        }
        let texels = p.bake().map_err(|e| self.ctx.error(span, Some(key), label, e.to_string()))?;
        self.scene.textures.push(Texture {
            name: format!("{} {}² ({} cells)", p.pattern, p.size, p.cells),
            texels: std::sync::Arc::new(texels),
            wrap_u: wrap,
            wrap_v: wrap,
            filter,
        });
        Ok((self.scene.textures.len() - 1) as TextureId)
    }
}
