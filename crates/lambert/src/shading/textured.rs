//! A material's textures at a surface point, for both renderers: the scene's textures with
//! the structures their filters need (MIP pyramids, summed-area tables, built once per
//! prepared scene), and the lookups that turn a [`Material`] into the reflectances of one
//! point ([`SurfaceMaterial`]).
//!
//! The diffuse texture multiplies the ambient and diffuse colours, the specular texture the
//! specular colour, the emission texture the emission (glTF: the emissive factor times the
//! emissive texture). Each slot's texture transform maps (u, v) (and the footprint) before
//! the lookup.

use super::illumination::SurfaceMaterial;
use crate::math::{Vec2, Vec3, Vec4};
use crate::scene::{Material, Texture, TextureSlot};
use crate::texture::filter::Source;
use crate::texture::mip::MipChain;
use crate::texture::sat::SummedAreaTable;
use crate::texture::{Footprint, TextureFilter};
use rayon::prelude::*;
use std::sync::{Arc, OnceLock};

/// One scene texture and what its filters read, built on first need.
struct Entry {
    texture: Texture,
    mips: OnceLock<MipChain>,
    sat: OnceLock<SummedAreaTable>,
}

/// The scene's textures, ready to filter.
pub struct SceneTextures {
    entries: Vec<Entry>,
}

/// Where a point is in texture space: its (u, v) and the pixel's footprint there.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TexPoint {
    /// Texture coordinates.
    pub uv: Vec2,
    /// Screen-space derivatives of `uv`.
    pub footprint: Footprint,
}

impl SceneTextures {
    /// The textures of a scene; nothing is built yet.
    pub fn new(textures: &[Texture]) -> Self {
        Self {
            entries: textures
                .iter()
                .map(|t| Entry { texture: t.clone(), mips: OnceLock::new(), sat: OnceLock::new() })
                .collect(),
        }
    }

    /// The filter texture `i` uses under the render setting `setting`.
    fn filter(&self, i: usize, setting: TextureFilter) -> TextureFilter {
        match setting {
            TextureFilter::Auto => self.entries[i].texture.filter.unwrap_or(TextureFilter::Trilinear),
            f => f,
        }
    }

    /// Builds what `setting` needs that is not built yet (in parallel, one texture per
    /// task); returns how many structures were built.
    pub fn prepare(&self, setting: TextureFilter) -> usize {
        (0..self.entries.len())
            .into_par_iter()
            .map(|i| {
                let (e, f) = (&self.entries[i], self.filter(i, setting));
                let mut built = 0;
                if f.needs_mips() && e.mips.get().is_none() {
                    e.mips.get_or_init(|| MipChain::build(Arc::clone(&e.texture.texels)));
                    built += 1;
                }
                if f == TextureFilter::Sat && e.sat.get().is_none() {
                    e.sat.get_or_init(|| SummedAreaTable::build(&e.texture.texels));
                    built += 1;
                }
                built
            })
            .sum()
    }

    /// Bytes of texel storage: the textures' own, and what their pyramids and tables add.
    pub fn memory_bytes(&self) -> (usize, usize) {
        let own = self.entries.iter().map(|e| e.texture.texels.memory_bytes()).sum();
        let extra = self
            .entries
            .iter()
            .map(|e| e.mips.get().map_or(0, MipChain::extra_bytes) + e.sat.get().map_or(0, |s| s.memory_bytes()))
            .sum();
        (own, extra)
    }

    /// The slot's texture at `at`, filtered by `setting` (resolved per texture).
    #[inline]
    pub fn lookup(&self, slot: &TextureSlot, at: &TexPoint, setting: TextureFilter) -> Vec4 {
        let i = slot.texture as usize;
        let e = &self.entries[i];
        let source = Source {
            base: &e.texture.texels,
            wrap: (e.texture.wrap_u, e.texture.wrap_v),
            mips: e.mips.get(),
            sat: e.sat.get(),
        };
        let uv = slot.transform.transform_point2(at.uv);
        source.sample(uv, at.footprint.transformed(slot.transform.matrix2), self.filter(i, setting))
    }

    /// The notes' λ = log₂ m of the slot's texture at `at` (for the `mip_level` output).
    pub fn lod(&self, slot: &TextureSlot, at: &TexPoint) -> f32 {
        let t = &self.entries[slot.texture as usize].texture.texels;
        at.footprint.transformed(slot.transform.matrix2).lod(t.width(), t.height())
    }
}

impl std::fmt::Debug for SceneTextures {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SceneTextures").field("textures", &self.entries.len()).finish()
    }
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
        let mut sm = SurfaceMaterial::new(material, vertex_color);
        let slots = &material.textures;
        if let Some(s) = &slots.diffuse {
            let c = self.textures.lookup(s, at, self.filter).truncate();
            sm.ambient *= c;
            sm.diffuse *= c;
        }
        if let Some(s) = &slots.specular {
            sm.specular *= self.textures.lookup(s, at, self.filter).truncate();
        }
        if let Some(s) = &slots.emission {
            sm.emission *= self.textures.lookup(s, at, self.filter).truncate();
        }
        sm
    }

    /// Whether `material` reads any texture at all (so a renderer may skip computing the
    /// footprint).
    #[inline]
    pub fn reads(material: &Material) -> bool {
        let s = &material.textures;
        s.diffuse.is_some() || s.specular.is_some() || s.emission.is_some()
    }

    /// λ of the material's first colour texture at `at` (diffuse, specular, emission), or
    /// `None` when it has none.
    pub fn lod(&self, material: &Material, at: &TexPoint) -> Option<f32> {
        let s = &material.textures;
        let slot = s.diffuse.as_ref().or(s.specular.as_ref()).or(s.emission.as_ref())?;
        Some(self.textures.lod(slot, at))
    }
}
