//! The scene's textures ready to filter (each with the MIP pyramid and summed-area table
//! its filter needs, built once per prepared scene), and where a surface point is in them
//! ([`TexPoint`], eight lanes of them [`TexPoint8`]): the lookups that
//! [`super::textured::Texturing`] applies to a material's slots, for both renderers.

use crate::math::lanes::V2x8;
use crate::math::{Vec2, Vec4};
use crate::scene::{Texture, TextureSlot};
use crate::texture::batch::{Footprint8, Rgba8};
use crate::texture::filter::Source;
use crate::texture::mip::MipChain;
use crate::texture::sat::SummedAreaTable;
use crate::texture::{Footprint, Texels, TextureFilter};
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

/// Where a point is in texture space: its (u, v) and the pixel's footprint there, in each
/// of the two texture-coordinate sets (the same when the mesh has one).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TexPoint {
    /// Texture coordinates.
    pub uv: Vec2,
    /// Screen-space derivatives of `uv`.
    pub footprint: Footprint,
    /// The second set's coordinates (slots of `uv_set` 1).
    pub uv1: Vec2,
    /// Screen-space derivatives of `uv1`.
    pub footprint1: Footprint,
}

impl TexPoint {
    /// A point with one texture-coordinate set (both sets alike).
    #[inline]
    pub fn new(uv: Vec2, footprint: Footprint) -> Self {
        Self { uv, footprint, uv1: uv, footprint1: footprint }
    }

    /// The coordinates and footprint of set `set` (0 or 1).
    #[inline]
    pub fn set(&self, set: u8) -> (Vec2, Footprint) {
        if set == 1 {
            (self.uv1, self.footprint1)
        } else {
            (self.uv, self.footprint)
        }
    }
}

/// Eight lanes' [`TexPoint`]s (the rasterizer's batches).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TexPoint8 {
    /// Texture coordinates.
    pub uv: V2x8,
    /// Screen-space derivatives of `uv`.
    pub footprint: Footprint8,
    /// The second set's coordinates.
    pub uv1: V2x8,
    /// Screen-space derivatives of `uv1`.
    pub footprint1: Footprint8,
}

impl TexPoint8 {
    /// Lanes with one texture-coordinate set (both sets alike).
    #[inline]
    pub fn new(uv: V2x8, footprint: Footprint8) -> Self {
        Self { uv, footprint, uv1: uv, footprint1: footprint }
    }

    /// Lane `k`.
    pub fn get(&self, k: usize) -> TexPoint {
        TexPoint {
            uv: self.uv.get(k),
            footprint: self.footprint.get(k),
            uv1: self.uv1.get(k),
            footprint1: self.footprint1.get(k),
        }
    }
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

    /// Texture `i`'s texels, wrap modes and built structures, and its filter under `setting`.
    #[inline(always)]
    fn source(&self, i: usize, setting: TextureFilter) -> (Source<'_>, TextureFilter) {
        let e = &self.entries[i];
        let source = Source {
            base: &e.texture.texels,
            wrap: (e.texture.wrap_u, e.texture.wrap_v),
            mips: e.mips.get(),
            sat: e.sat.get(),
        };
        (source, self.filter(i, setting))
    }

    /// The slot's texture at `at`, filtered by `setting` (resolved per texture).
    #[inline]
    pub fn lookup(&self, slot: &TextureSlot, at: &TexPoint, setting: TextureFilter) -> Vec4 {
        let (source, filter) = self.source(slot.texture as usize, setting);
        let (uv, footprint) = at.set(slot.uv_set);
        let uv = slot.transform.transform_point2(uv);
        source.sample(uv, footprint.transformed(slot.transform.matrix2), filter)
    }

    /// [`Self::lookup`] of eight lanes at once ([`crate::texture::batch`]), bit for bit.
    #[inline]
    pub fn lookup8(&self, slot: &TextureSlot, at: &TexPoint8, setting: TextureFilter) -> Rgba8 {
        let (source, filter) = self.source(slot.texture as usize, setting);
        let (uv, footprint) = if slot.uv_set == 1 { (&at.uv1, &at.footprint1) } else { (&at.uv, &at.footprint) };
        let (uv, footprint) = crate::texture::batch::transformed(&slot.transform, uv, footprint);
        source.sample8(&uv, &footprint, filter)
    }

    /// The coverage the slot's texture gives at `at` (see [`crate::scene::TextureSlots::opacity`]): its
    /// alpha, or its first channel when it has no alpha.
    #[inline]
    pub fn coverage(&self, slot: &TextureSlot, at: &TexPoint, setting: TextureFilter) -> f32 {
        let t = self.lookup(slot, at, setting);
        if self.entries[slot.texture as usize].texture.texels.data().has_alpha() {
            t.w
        } else {
            t.x
        }
    }

    /// The texels of texture `id`.
    pub(super) fn texels(&self, id: crate::scene::TextureId) -> &Texels {
        &self.entries[id as usize].texture.texels
    }

    /// The notes' λ = log₂ m of the slot's texture at `at` (for the `mip_level` output).
    pub fn lod(&self, slot: &TextureSlot, at: &TexPoint) -> f32 {
        let t = &self.entries[slot.texture as usize].texture.texels;
        at.set(slot.uv_set).1.transformed(slot.transform.matrix2).lod(t.width(), t.height())
    }
}

impl std::fmt::Debug for SceneTextures {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SceneTextures").field("textures", &self.entries.len()).finish()
    }
}
