//! The passes over a tile's triangles (notes: "z-buffer"; glTF's alpha modes): first the
//! opaque and masked triangles, scan-converted into the tile's sample buffer in submission
//! order (masked ones only where their coverage passes the alpha test), then, once those
//! samples are shaded, the blended triangles composited over them far to near
//! (c ← α c_fragment + (1 − α) c), without writing depth.

use super::bin::Item;
use super::setup::{self, CLIPPED_FLAG};
use super::shade::ShadeContext;
use super::tile::{self, SampleBuffer, TileRaster};
use super::vertex::{Draw, Viewer};
use crate::math::Vec3;
use crate::scene::AlphaMode;

/// A triangle reference of an item: its window vertices and its draw.
#[inline]
fn triangle_of<'d>(draws: &'d [Draw<'d>], item: &Item, r: u32) -> ([setup::ScreenVertex; 3], &'d Draw<'d>) {
    if r & CLIPPED_FLAG != 0 {
        let c = &item.clipped[(r & !CLIPPED_FLAG) as usize];
        (c.v, &draws[item.source(c.parent).0 as usize])
    } else {
        let (d, tri) = item.source(r);
        let draw = &draws[d as usize];
        (draw.mesh.indices[tri as usize].map(|k| draw.screen[k as usize]), draw)
    }
}

/// Scan-converts tile `t`'s opaque and masked triangles into `buf`, in submission order
/// (masked ones with the alpha test); blended ones are left to [`blend_tile`].
pub(super) fn draw_tile(
    raster: &TileRaster,
    buf: &mut SampleBuffer,
    draws: &[Draw],
    items: &[Item],
    t: usize,
    sctx: &ShadeContext,
) {
    for (ii, item) in items.iter().enumerate() {
        let refs = &item.refs[item.tile_start[t] as usize..item.tile_start[t + 1] as usize];
        let ii = ii as u32;
        if item.prims.is_empty() {
            // A run of one object's triangles: the common, fast case.
            let draw = &draws[item.draw as usize];
            let material = draw.material;
            for &r in refs {
                let v = if r & CLIPPED_FLAG != 0 {
                    item.clipped[(r & !CLIPPED_FLAG) as usize].v
                } else {
                    draw.mesh.indices[(item.first_tri + r) as usize].map(|k| draw.screen[k as usize])
                };
                match material.alpha_mode {
                    AlphaMode::Opaque => raster.triangle(buf, v, draw.raster, ii, r),
                    AlphaMode::Mask => raster.triangle_where(buf, v, draw.raster, ii, r, |l1, l2| {
                        sctx.alpha_at(ii, r, l1, l2) >= material.alpha_cutoff
                    }),
                    AlphaMode::Blend => {}
                }
            }
        } else {
            for &r in refs {
                let (v, draw) = triangle_of(draws, item, r);
                let material = draw.material;
                match material.alpha_mode {
                    AlphaMode::Opaque => raster.triangle(buf, v, draw.raster, ii, r),
                    AlphaMode::Mask => raster.triangle_where(buf, v, draw.raster, ii, r, |l1, l2| {
                        sctx.alpha_at(ii, r, l1, l2) >= material.alpha_cutoff
                    }),
                    AlphaMode::Blend => {}
                }
            }
        }
    }
}

/// The items that hold blended triangles, in the order they are composited: for z-buffer
/// runs of one object, the objects farthest first (by the eye depth of their vertices'
/// centroid, as real-time engines sort transparent objects; within an object, submission
/// order); runs of an explicit sequence (painter's, BSP: already back to front) in their
/// order, after them.
pub(super) fn blend_order(draws: &[Draw], items: &[Item], viewer: Viewer) -> Vec<usize> {
    let blended = |d: u32| draws[d as usize].material.alpha_mode == AlphaMode::Blend;
    let depth = |d: &Draw| {
        let n = d.attr.len().max(1) as f32;
        let c = d.attr.iter().fold(Vec3::ZERO, |a, v| a + v.world) / n;
        (c - viewer.eye).dot(viewer.forward)
    };
    let depths: Vec<f32> =
        draws.iter().map(|d| if d.material.alpha_mode == AlphaMode::Blend { depth(d) } else { 0.0 }).collect();
    let mut runs: Vec<usize> =
        (0..items.len()).filter(|&i| items[i].prims.is_empty() && blended(items[i].draw)).collect();
    runs.sort_by(|&a, &b| depths[items[b].draw as usize].total_cmp(&depths[items[a].draw as usize]).then(a.cmp(&b)));
    let sequenced =
        (0..items.len()).filter(|&i| !items[i].prims.is_empty() && items[i].prims.iter().any(|&(d, _)| blended(d)));
    runs.extend(sequenced);
    runs
}

/// Composites tile `t`'s blended triangles over its shaded samples' colours `colors`: each
/// fragment in front of the sample's surface is shaded and put over the sample's colour,
/// c ← α c_fragment + (1 − α) c, in [`blend_order`].
pub(super) fn blend_tile(
    raster: &TileRaster,
    buf: &SampleBuffer,
    (draws, items, order): (&[Draw], &[Item], &[usize]),
    t: usize,
    sctx: &ShadeContext,
    colors: &mut [Vec3],
) {
    for &ii in order {
        let item = &items[ii];
        for &r in &item.refs[item.tile_start[t] as usize..item.tile_start[t + 1] as usize] {
            let (v, draw) = triangle_of(draws, item, r);
            if draw.material.alpha_mode != AlphaMode::Blend {
                continue;
            }
            raster.blend_triangle(buf, v, draw.raster, |i, l1, l2, back| {
                let (c, a) = sctx.blended(ii as u32, r | if back { tile::BACK_FLAG } else { 0 }, l1, l2);
                colors[i] = c * a + colors[i] * (1.0 - a);
            });
        }
    }
}
