//! Primitive assembly, clipping, culling and binning: the triangle stage.
//!
//! Triangles are processed in fixed-size chunks ([`CHUNK`]) in parallel. Each chunk
//! (an [`Item`]) keeps, for every screen tile, the list of its triangles that may cover it,
//! in submission order. The tile stage walks the items in order, so each tile sees the
//! triangles in exactly the order they were submitted, whatever the thread count.

use super::clip::{clip_triangle, Outcode};
use super::setup::{is_front, pixel_bounds, signed_area2, SampleSpan, ScreenVertex, CLIPPED_FLAG};
use super::shadow::illuminate;
use super::vertex::{Draw, Viewer, WindowMap};
use crate::math::Vec3;
use crate::scene::Light;
use crate::shading::{ShadingMode, SpecularModel, SurfaceMaterial, SurfacePoint};
use rayon::prelude::*;

/// Triangles per item.
pub const CHUNK: usize = 4096;
/// Tile side in pixels.
pub const TILE: u32 = 64;

/// A triangle made by clipping: its window vertices and their barycentric coordinates in the
/// original triangle.
#[derive(Clone, Copy, Debug)]
pub struct ClippedTri {
    /// Index of the original triangle within the item.
    pub parent: u32,
    /// Window vertices.
    pub v: [ScreenVertex; 3],
    /// Barycentrics of each vertex in the original triangle.
    pub bary: [Vec3; 3],
}

/// A triangle, or a part of one, in an explicit drawing order (the painter's algorithm and
/// BSP traversal produce these).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeqPrim {
    /// Index into the draws.
    pub draw: u32,
    /// Triangle within the draw's mesh.
    pub tri: u32,
    /// The corners as barycentric coordinates in that triangle, or `None` for the whole
    /// triangle.
    pub bary: Option<[Vec3; 3]>,
}

/// One chunk of triangles, binned: either a run of one object's triangles (z-buffer order) or
/// a run of an explicit sequence.
pub struct Item {
    /// Index into the draws (for a run of one object's triangles).
    pub draw: u32,
    /// First triangle of the run within the object's mesh.
    pub first_tri: u32,
    /// For a run of a sequence: (draw, triangle) of each local triangle.
    pub prims: Vec<(u32, u32)>,
    /// `refs[tile_start[t]..tile_start[t + 1]]` are the triangles that may cover tile t.
    pub tile_start: Vec<u32>,
    /// Triangle references: a local index (< [`CHUNK`]) or [`CLIPPED_FLAG`] | clipped index.
    pub refs: Vec<u32>,
    /// Triangles made by clipping.
    pub clipped: Vec<ClippedTri>,
    /// Flat shading: one colour per local triangle (front, back), when the draw is flat.
    pub flat: Vec<[Vec3; 2]>,
}

impl Item {
    /// The (draw, triangle) of local triangle `local`.
    #[inline]
    pub fn source(&self, local: u32) -> (u32, u32) {
        if self.prims.is_empty() {
            (self.draw, self.first_tri + local)
        } else {
            self.prims[local as usize]
        }
    }
}

/// The tile grid of an image.
#[derive(Clone, Copy, Debug)]
pub struct TileGrid {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Tiles across.
    pub cols: u32,
    /// Tiles down.
    pub rows: u32,
}

impl TileGrid {
    /// The grid covering `width × height`.
    pub fn new(width: u32, height: u32) -> Self {
        Self { width, height, cols: width.div_ceil(TILE), rows: height.div_ceil(TILE) }
    }

    /// Number of tiles.
    pub fn count(&self) -> usize {
        (self.cols * self.rows) as usize
    }
}

/// What the triangle stage needs besides the draws.
pub struct TriangleContext<'a> {
    /// Clip → window mapping.
    pub window: WindowMap,
    /// The tile grid.
    pub grid: TileGrid,
    /// Lights (for flat shading).
    pub lights: &'a [Light],
    /// The viewer (for flat shading).
    pub viewer: Viewer,
    /// Specular model.
    pub specular: SpecularModel,
    /// Where samples lie within a pixel.
    pub span: SampleSpan,
    /// The frame's shadow maps, when it has them (flat shading looks them up at the
    /// centroid).
    pub shadows: Option<&'a super::shadow::ShadowMaps>,
}

/// Runs the triangle stage over all draws, in submission order (objects in scene order,
/// triangles in mesh order), or over an explicit sequence.
pub fn bin_all(ctx: &TriangleContext, draws: &[Draw], sequence: Option<&[SeqPrim]>) -> Vec<Item> {
    if let Some(seq) = sequence {
        let chunks: Vec<&[SeqPrim]> = seq.chunks(CHUNK).collect();
        return chunks.par_iter().map(|c| bin_chunk(ctx, draws, Run::Sequence(c))).collect();
    }
    let mut work = Vec::new();
    for (d, draw) in draws.iter().enumerate() {
        let n = draw.mesh.indices.len();
        for start in (0..n).step_by(CHUNK) {
            work.push((d as u32, start as u32, (n - start).min(CHUNK) as u32));
        }
    }
    work.par_iter().map(|&(d, first, count)| bin_chunk(ctx, draws, Run::Mesh { draw: d, first, count })).collect()
}

/// What one item holds.
#[derive(Clone, Copy)]
enum Run<'a> {
    Mesh { draw: u32, first: u32, count: u32 },
    Sequence(&'a [SeqPrim]),
}

fn bin_chunk(ctx: &TriangleContext, draws: &[Draw], run: Run) -> Item {
    let grid = ctx.grid;
    let mut clipped = Vec::new();
    let count = match run {
        Run::Mesh { count, .. } => count,
        Run::Sequence(s) => s.len() as u32,
    };
    let any_flat = match run {
        Run::Mesh { draw, .. } => draws[draw as usize].mode == ShadingMode::Flat,
        Run::Sequence(s) => s.iter().any(|p| draws[p.draw as usize].mode == ShadingMode::Flat),
    };
    let flat = if any_flat { vec![[Vec3::ZERO; 2]; count as usize] } else { Vec::new() };
    let mut flat = flat;
    // (tile range, reference) per surviving triangle, then a counting sort by tile.
    let mut entries: Vec<([u16; 4], u32)> = Vec::with_capacity(count as usize);
    let tile_shift = TILE.trailing_zeros();
    let push = |b: [i32; 4], r: u32, entries: &mut Vec<([u16; 4], u32)>| {
        entries.push((
            [
                (b[0] as u32 >> tile_shift) as u16,
                (b[1] as u32 >> tile_shift) as u16,
                (b[2] as u32 >> tile_shift) as u16,
                (b[3] as u32 >> tile_shift) as u16,
            ],
            r,
        ));
    };
    for local in 0..count {
        let (d, t, part) = match run {
            Run::Mesh { draw, first, .. } => (draw, first + local, None),
            Run::Sequence(s) => (s[local as usize].draw, s[local as usize].tri, s[local as usize].bary),
        };
        let draw = &draws[d as usize];
        let tri = draw.mesh.indices[t as usize];
        let [i0, i1, i2] = tri.map(|i| i as usize);
        let mut any = false;
        if let Some(bary) = part {
            // A fragment of the triangle: its corners in clip space are the barycentric blends
            // of the triangle's (projection is linear in homogeneous coordinates); it always
            // goes through the clipper, which keeps barycentrics in the original triangle.
            let clip = [i0, i1, i2].map(|i| draw.clip_from_object * draw.mesh.positions[i].extend(1.0));
            let corners = bary.map(|b| clip[0] * b.x + clip[1] * b.y + clip[2] * b.z);
            let codes = corners.map(super::clip::outcode);
            if codes[0] & codes[1] & codes[2] == 0 {
                let poly = clip_triangle(corners, codes);
                let pv = poly.vertices();
                if pv.len() >= 3 {
                    let sv: Vec<ScreenVertex> = pv.iter().map(|c| ctx.window.to_screen(c.pos)).collect();
                    let compose = |b: Vec3| bary[0] * b.x + bary[1] * b.y + bary[2] * b.z;
                    for k in 1..pv.len() - 1 {
                        let v = [sv[0], sv[k], sv[k + 1]];
                        let area = signed_area2(&v);
                        if area == 0 || (draw.cull_back && !is_front(area, draw.front_ccw)) {
                            continue;
                        }
                        if let Some(b) = pixel_bounds(&v, ctx.span, grid.width, grid.height) {
                            let idx = clipped.len() as u32;
                            let bary = [compose(pv[0].bary), compose(pv[k].bary), compose(pv[k + 1].bary)];
                            clipped.push(ClippedTri { parent: local, v, bary });
                            push(b, CLIPPED_FLAG | idx, &mut entries);
                            any = true;
                        }
                    }
                }
            }
            if any && draw.mode == ShadingMode::Flat {
                flat[local as usize] = flat_color(ctx, draw, [i0, i1, i2]);
            }
            continue;
        }
        let codes: [Outcode; 3] = [draw.outcode[i0], draw.outcode[i1], draw.outcode[i2]];
        if codes[0] & codes[1] & codes[2] != 0 {
            continue; // trivially outside one plane
        }
        if codes[0] | codes[1] | codes[2] == 0 {
            let v = [draw.screen[i0], draw.screen[i1], draw.screen[i2]];
            let area = signed_area2(&v);
            if area == 0 || (draw.cull_back && !is_front(area, draw.front_ccw)) {
                continue;
            }
            if let Some(b) = pixel_bounds(&v, ctx.span, grid.width, grid.height) {
                push(b, local, &mut entries);
                any = true;
            }
        } else {
            let clip = [i0, i1, i2].map(|i| draw.clip_from_object * draw.mesh.positions[i].extend(1.0));
            let poly = clip_triangle(clip, codes);
            let pv = poly.vertices();
            if pv.len() >= 3 {
                let sv: Vec<ScreenVertex> = pv.iter().map(|c| ctx.window.to_screen(c.pos)).collect();
                for k in 1..pv.len() - 1 {
                    let v = [sv[0], sv[k], sv[k + 1]];
                    let area = signed_area2(&v);
                    if area == 0 || (draw.cull_back && !is_front(area, draw.front_ccw)) {
                        continue;
                    }
                    if let Some(b) = pixel_bounds(&v, ctx.span, grid.width, grid.height) {
                        let idx = clipped.len() as u32;
                        clipped.push(ClippedTri { parent: local, v, bary: [pv[0].bary, pv[k].bary, pv[k + 1].bary] });
                        push(b, CLIPPED_FLAG | idx, &mut entries);
                        any = true;
                    }
                }
            }
        }
        if any && draw.mode == ShadingMode::Flat {
            flat[local as usize] = flat_color(ctx, draw, [i0, i1, i2]);
        }
    }
    // Counting sort by tile, keeping submission order within each tile.
    let mut tile_start = vec![0u32; grid.count() + 1];
    for (r, _) in &entries {
        for ty in r[1]..=r[3] {
            for tx in r[0]..=r[2] {
                tile_start[(ty as u32 * grid.cols + tx as u32) as usize + 1] += 1;
            }
        }
    }
    for t in 0..grid.count() {
        tile_start[t + 1] += tile_start[t];
    }
    let mut fill = tile_start.clone();
    let mut refs = vec![0u32; tile_start[grid.count()] as usize];
    for (r, id) in &entries {
        for ty in r[1]..=r[3] {
            for tx in r[0]..=r[2] {
                let t = (ty as u32 * grid.cols + tx as u32) as usize;
                refs[fill[t] as usize] = *id;
                fill[t] += 1;
            }
        }
    }
    let (draw, first_tri, prims) = match run {
        Run::Mesh { draw, first, .. } => (draw, first, Vec::new()),
        Run::Sequence(s) => (0, 0, s.iter().map(|p| (p.draw, p.tri)).collect()),
    };
    Item { draw, first_tri, prims, tile_start, refs, clipped, flat }
}

/// Flat shading: one illumination evaluation per polygon, at its centroid
/// (1/3 Σ pᵢ, notes: "Use centroid for illumination") with the face normal, for the front
/// and the back side.
fn flat_color(ctx: &TriangleContext, draw: &Draw, idx: [usize; 3]) -> [Vec3; 2] {
    let [p0, p1, p2] = idx.map(|i| draw.attr[i].world);
    let centroid = (p0 + p1 + p2) / 3.0;
    let mut n = crate::math::vector::triangle_unit_normal(p0, p1, p2).unwrap_or(Vec3::Z);
    if !draw.front_ccw {
        n = -n;
    }
    let vc = match &draw.mesh.colors {
        Some(c) => (c[idx[0]] + c[idx[1]] + c[idx[2]]) / 3.0,
        None => Vec3::ONE,
    };
    let sm = SurfaceMaterial::new(draw.material, vc);
    let to_eye = ctx.viewer.to_eye(centroid);
    let front = SurfacePoint { position: centroid, normal: n, to_eye };
    let back = SurfacePoint { normal: -n, ..front };
    let f = illuminate(&front, &sm, ctx.lights, ctx.specular, ctx.shadows, || n);
    let b = if draw.material.double_sided {
        illuminate(&back, &sm, ctx.lights, ctx.specular, ctx.shadows, || n)
    } else {
        f
    };
    [f, b]
}
