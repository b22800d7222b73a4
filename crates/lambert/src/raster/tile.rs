//! Scan conversion of one tile (notes: "rasterization with edge equations", "z-buffer").
//!
//! For each triangle binned to the tile, in submission order: orient it so its interior is
//! where all three edge functions are positive, form the edge equations of the notes, walk
//! the samples of its bounding box inside the tile, and for each covered sample (top-left
//! rule on ties) interpolate depth with the plane equation z = A_z x + B_z y + C_z and apply
//! the z-buffer test. A passing sample records the triangle and its screen-space barycentrics
//! λ₁, λ₂ (the notes' interpolation planes of the constant attributes 0/1 at the vertices);
//! shading happens once per visible sample afterwards ([`super::shade`]).

use super::edge::{EdgeFunction, FIXED_ONE, SUBPIXEL_BITS};
use super::setup::{is_front, pixel_bounds, signed_area2, SampleSpan, ScreenVertex, CLIPPED_FLAG};
use super::zbuffer::{clear_key, depth_key, depth_key_reversed, polygon_offset, DepthFormat};

// Defined in `setup` (the vertex stage names it too); re-exported for the render loop's
// `tile::DrawRaster`.
pub use super::setup::DrawRaster;

/// Flag in a sample's triangle reference: the triangle is back-facing.
pub const BACK_FLAG: u32 = 1 << 31;
/// A sample no triangle covers.
pub const EMPTY: u32 = u32::MAX;

/// The per-sample buffers of one tile.
pub struct SampleBuffer {
    /// The tile's top-left pixel in the image (for what depends on where a sample is: the
    /// environment map behind it).
    pub origin: (u32, u32),
    /// Tile width in pixels.
    pub width: u32,
    /// Tile height in pixels.
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// Z-buffer keys (see [`super::zbuffer`]).
    pub depth: Vec<u32>,
    /// Item index of the visible triangle, or [`EMPTY`].
    pub item: Vec<u32>,
    /// Triangle reference within the item, with [`BACK_FLAG`].
    pub tri: Vec<u32>,
    /// Screen-space barycentric of the triangle's second original vertex.
    pub l1: Vec<f32>,
    /// Screen-space barycentric of the triangle's third original vertex.
    pub l2: Vec<f32>,
    /// Fragment writes per sample (only counted when asked for: the overdraw AOV).
    pub writes: Vec<u16>,
}

impl SampleBuffer {
    /// A cleared buffer.
    pub fn new(width: u32, height: u32, spp: u32, format: DepthFormat) -> Self {
        let mut b = Self {
            origin: (0, 0),
            width: 0,
            height: 0,
            spp: 0,
            depth: vec![],
            item: vec![],
            tri: vec![],
            l1: vec![],
            l2: vec![],
            writes: vec![],
        };
        b.reset(width, height, spp, format, false, false);
        b
    }

    /// Clears the buffer for a tile of `width × height` pixels, reusing its memory. Only
    /// the depth and the coverage are cleared: the other fields are read only where a
    /// triangle was written.
    pub fn reset(
        &mut self,
        width: u32,
        height: u32,
        spp: u32,
        format: DepthFormat,
        reversed: bool,
        count_writes: bool,
    ) {
        let n = (width * height * spp) as usize;
        (self.width, self.height, self.spp) = (width, height, spp);
        self.depth.clear();
        self.depth.resize(n, if reversed { u32::MAX } else { clear_key(format) });
        self.writes.clear();
        if count_writes {
            self.writes.resize(n, 0);
        }
        self.item.clear();
        self.item.resize(n, EMPTY);
        for v in [&mut self.l1, &mut self.l2] {
            v.resize(n, 0.0);
        }
        self.tri.resize(n, 0);
    }
}

/// Where the tile is and how its samples are placed.
pub struct TileRaster<'a> {
    /// Top-left pixel of the tile.
    pub x0: i32,
    /// Top-left pixel of the tile.
    pub y0: i32,
    /// Sample offsets in fixed point, `spp` per pixel, row-major over the tile's pixels
    /// (or just `spp` entries when every pixel uses the same pattern).
    pub offsets: &'a [[i32; 2]],
    /// Whether `offsets` holds one pattern for all pixels.
    pub shared_pattern: bool,
    /// The range of the offsets.
    pub span: SampleSpan,
    /// Depth storage.
    pub format: DepthFormat,
    /// Reversed-z keys (see [`super::zbuffer::depth_key_reversed`]).
    pub reversed: bool,
    /// The z-buffer test; off for the painter's algorithm and BSP order (every fragment is
    /// painted over what is there).
    pub depth_test: bool,
    /// Count fragment writes per sample.
    pub count_writes: bool,
}

/// A triangle set up for scan conversion in one tile: its edge equations, depth plane and
/// the tile's pixels its samples may cover.
struct Setup {
    e: [EdgeFunction; 3],
    /// The top-left rule's biases of the edges.
    bias: [i64; 3],
    /// 1 / (twice the area), for the barycentrics.
    inv_area: f32,
    /// The depth plane z = z0 + a_z (x − zx0) + b_z (y − zy0).
    a_z: f32,
    b_z: f32,
    zx0: f32,
    zy0: f32,
    z0: f32,
    /// Vertices 1 and 2 were swapped to orient the triangle.
    swapped: bool,
    /// The triangle is back-facing.
    back: bool,
    /// Pixels px0..=px1 × py0..=py1 (image coordinates).
    px: [i32; 2],
    py: [i32; 2],
}

impl TileRaster<'_> {
    /// Rasterizes one triangle into `buf`. `reference` identifies it (item-local index,
    /// possibly with [`CLIPPED_FLAG`]).
    #[inline]
    pub fn triangle(&self, buf: &mut SampleBuffer, v: [ScreenVertex; 3], draw: DrawRaster, item: u32, reference: u32) {
        self.triangle_where(buf, v, draw, item, reference, |_, _| true);
    }

    /// As [`TileRaster::triangle`], writing only the samples for which `keep(λ₁, λ₂)` holds
    /// (the screen-space barycentrics of the triangle's second and third vertices, as the
    /// buffer stores them): the alpha test of masked materials. `keep` is asked only for
    /// samples that pass the depth test.
    #[inline]
    pub fn triangle_where(
        &self,
        buf: &mut SampleBuffer,
        v: [ScreenVertex; 3],
        draw: DrawRaster,
        item: u32,
        reference: u32,
        keep: impl Fn(f32, f32) -> bool,
    ) {
        debug_assert!(reference & BACK_FLAG == 0 && (reference & !CLIPPED_FLAG) < CLIPPED_FLAG);
        let Some(s) = self.setup(buf, v, draw) else { return };
        let tri_ref = reference | if s.back { BACK_FLAG } else { 0 };
        let (depth_test, count) = (self.depth_test, self.count_writes);
        let (spp, tw) = (buf.spp as usize, buf.width as usize);
        self.walk(&s, spp, tw, |i, key, l1, l2| {
            if (!depth_test || key < buf.depth[i]) && keep(l1, l2) {
                if count {
                    buf.writes[i] = buf.writes[i].saturating_add(1);
                }
                buf.depth[i] = key;
                buf.item[i] = item;
                buf.tri[i] = tri_ref;
                buf.l1[i] = l1;
                buf.l2[i] = l2;
            }
        });
    }

    /// Calls `fragment(i, λ₁, λ₂, back)` for every sample `i` of `buf` the triangle covers
    /// in front of what the buffer holds (the depth test, whatever the visibility method:
    /// painted samples hold the depth of their last fragment), writing nothing: the blended
    /// fragments, composited by the caller.
    #[inline]
    pub fn blend_triangle(
        &self,
        buf: &SampleBuffer,
        v: [ScreenVertex; 3],
        draw: DrawRaster,
        mut fragment: impl FnMut(usize, f32, f32, bool),
    ) {
        let Some(s) = self.setup(buf, v, draw) else { return };
        self.walk(&s, buf.spp as usize, buf.width as usize, |i, key, l1, l2| {
            if key < buf.depth[i] {
                fragment(i, l1, l2, s.back);
            }
        });
    }

    /// The edge equations and depth plane of a triangle, or `None` when it covers no pixel
    /// of the tile (or has no area).
    #[inline]
    fn setup(&self, buf: &SampleBuffer, v: [ScreenVertex; 3], draw: DrawRaster) -> Option<Setup> {
        let front_ccw = draw.front_ccw;
        // The pixels whose samples may lie in the bounding box, clipped to the tile.
        let b = pixel_bounds(&v, self.span, u32::MAX >> 1, u32::MAX >> 1)?;
        let (px0, py0) = (b[0].max(self.x0), b[1].max(self.y0));
        let (px1, py1) = (b[2].min(self.x0 + buf.width as i32 - 1), b[3].min(self.y0 + buf.height as i32 - 1));
        if px0 > px1 || py0 > py1 {
            return None;
        }

        let mut area = signed_area2(&v);
        if area == 0 {
            return None;
        }
        let back = !is_front(area, front_ccw);
        // Orient counter-clockwise in window space (interior positive); remember the swap so
        // barycentrics refer to the original vertex order.
        let (v, swapped) = if area < 0 {
            area = -area;
            ([v[0], v[2], v[1]], true)
        } else {
            (v, false)
        };
        let p = v.map(|s| [s.x, s.y]);
        let e0 = EdgeFunction::new(p[1], p[2]);
        let e1 = EdgeFunction::new(p[2], p[0]);
        let e2 = EdgeFunction::new(p[0], p[1]);

        // Depth plane z = A_z x + B_z y + C_z (per pixel), the notes' plane equation through
        // the three vertices, written relative to v0 for precision:
        // z = z0 + A_z (x − x0) + B_z (y − y0). The plane goes through the unsnapped window
        // positions (as OpenGL implementations do), while coverage uses the snapped edges;
        // for zero-area float triangles the snapped positions are used.
        let inv_area = 1.0 / area as f32;
        let (dz1, dz2) = (v[1].z - v[0].z, v[2].z - v[0].z);
        let (dx1, dy1) = (v[1].fx - v[0].fx, v[1].fy - v[0].fy);
        let (dx2, dy2) = (v[2].fx - v[0].fx, v[2].fy - v[0].fy);
        let det = dx1 * dy2 - dx2 * dy1;
        let (a_z, b_z, zx0, zy0) = if det != 0.0 {
            let inv = 1.0 / det;
            ((dz1 * dy2 - dz2 * dy1) * inv, (dx1 * dz2 - dx2 * dz1) * inv, v[0].fx, v[0].fy)
        } else {
            let s = FIXED_ONE as f32 * inv_area;
            (
                (e1.a as f32 * dz1 + e2.a as f32 * dz2) * s,
                (e1.b as f32 * dz1 + e2.b as f32 * dz2) * s,
                p[0][0] as f32 / FIXED_ONE as f32,
                p[0][1] as f32 / FIXED_ONE as f32,
            )
        };
        let [bias_factor, bias_units] = draw.depth_bias;
        let offset = if bias_factor == 0.0 && bias_units == 0.0 {
            0.0
        } else {
            let max_z = v[0].z.max(v[1].z).max(v[2].z);
            let o = polygon_offset(self.format, bias_factor, bias_units, a_z, b_z, max_z);
            // The offset pushes away from the viewer: towards smaller z_r with reversed-z.
            if self.reversed {
                -o
            } else {
                o
            }
        };
        Some(Setup {
            bias: [e0.bias(), e1.bias(), e2.bias()],
            e: [e0, e1, e2],
            inv_area,
            a_z,
            b_z,
            zx0,
            zy0,
            z0: v[0].z + offset,
            swapped,
            back,
            px: [px0, px1],
            py: [py0, py1],
        })
    }

    /// Calls `f(i, key, λ₁, λ₂)` for every sample `i` the set-up triangle covers (top-left
    /// rule on ties), with its depth key and the barycentrics of the original vertices 1 and
    /// 2; `spp` samples per pixel, `tw` pixels per tile row.
    #[inline(always)]
    fn walk(&self, s: &Setup, spp: usize, tw: usize, mut f: impl FnMut(usize, u32, f32, f32)) {
        let [e0, e1, e2] = &s.e;
        let [b0, b1, b2] = s.bias;
        let ([px0, px1], [py0, py1]) = (s.px, s.py);
        let (a_z, b_z, zx0, zy0, z0, inv_area32) = (s.a_z, s.b_z, s.zx0, s.zy0, s.z0, s.inv_area);
        let to_px = 1.0 / FIXED_ONE as f32;
        let swapped = s.swapped;
        let mut emit = |i: usize, key: u32, l1: f32, l2: f32| {
            if swapped {
                f(i, key, l2, l1)
            } else {
                f(i, key, l1, l2)
            }
        };

        if spp == 1 && self.shared_pattern {
            // One sample per pixel: step the edge functions incrementally along each row
            // (E(x + 1, y) = E(x, y) + A), the classic scan-conversion loop.
            let off = self.offsets[0];
            let step = FIXED_ONE as i64;
            let (sa0, sa1, sa2) = (e0.a * step, e1.a * step, e2.a * step);
            for py in py0..=py1 {
                let sy = ((py as i64) << SUBPIXEL_BITS) + off[1] as i64;
                let sx = ((px0 as i64) << SUBPIXEL_BITS) + off[0] as i64;
                let mut w0 = e0.eval(sx, sy) + b0;
                let mut w1 = e1.eval(sx, sy) + b1;
                let mut w2 = e2.eval(sx, sy) + b2;
                let z_row = z0 + a_z * (sx as f32 * to_px - zx0) + b_z * (sy as f32 * to_px - zy0);
                let row = (py - self.y0) as usize * tw + (px0 - self.x0) as usize;
                for k in 0..=(px1 - px0) as usize {
                    if (w0 | w1 | w2) >= 0 {
                        let z = z_row + a_z * k as f32;
                        let key = if self.reversed { depth_key_reversed(z) } else { depth_key(self.format, z) };
                        emit(row + k, key, (w1 - b1) as f32 * inv_area32, (w2 - b2) as f32 * inv_area32);
                    }
                    w0 += sa0;
                    w1 += sa1;
                    w2 += sa2;
                }
            }
            return;
        }

        for py in py0..=py1 {
            for px in px0..=px1 {
                let pix = (py - self.y0) as usize * tw + (px - self.x0) as usize;
                let offs =
                    if self.shared_pattern { &self.offsets[..spp] } else { &self.offsets[pix * spp..pix * spp + spp] };
                for (k, off) in offs.iter().enumerate() {
                    let sx = ((px as i64) << SUBPIXEL_BITS) + off[0] as i64;
                    let sy = ((py as i64) << SUBPIXEL_BITS) + off[1] as i64;
                    let w0 = e0.eval(sx, sy);
                    let w1 = e1.eval(sx, sy);
                    let w2 = e2.eval(sx, sy);
                    if ((w0 + b0) | (w1 + b1) | (w2 + b2)) < 0 {
                        continue;
                    }
                    let z = z0 + a_z * (sx as f32 * to_px - zx0) + b_z * (sy as f32 * to_px - zy0);
                    let key = if self.reversed { depth_key_reversed(z) } else { depth_key(self.format, z) };
                    emit(pix * spp + k, key, w1 as f32 * inv_area32, w2 as f32 * inv_area32);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;

    fn raster(format: DepthFormat, offsets: &[[i32; 2]]) -> TileRaster<'_> {
        TileRaster {
            x0: 0,
            y0: 0,
            offsets,
            shared_pattern: true,
            span: if offsets.len() == 1 {
                SampleSpan { lo: offsets[0], hi: offsets[0] }
            } else {
                SampleSpan::WHOLE_PIXEL
            },
            format,
            reversed: false,
            depth_test: true,
            count_writes: false,
        }
    }

    /// A grid of jittered vertices (sub-pixel positions, some exactly on sample points)
    /// extending past the tile, split into triangles with both diagonal directions.
    fn jittered_mesh(seed: u64, n: usize, size: i32) -> (Vec<ScreenVertex>, Vec<[usize; 3]>) {
        let mut rng = Rng::new(&[seed]);
        let step = size * FIXED_ONE / (n as i32 - 3);
        let mut verts = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let jit = |r: &mut Rng| {
                    // Snap a third of the vertices exactly onto pixel centres.
                    if r.next_u32().is_multiple_of(3) {
                        0
                    } else {
                        (r.next_f32() * step as f32 * 0.4) as i32 - (step as f32 * 0.2) as i32
                    }
                };
                let x = (i as i32 - 1) * step + FIXED_ONE / 2 + jit(&mut rng);
                let y = (j as i32 - 1) * step + FIXED_ONE / 2 + jit(&mut rng);
                verts.push(ScreenVertex { x, y, fx: x as f32 / 256.0, fy: y as f32 / 256.0, z: 0.5, inv_w: 1.0 });
            }
        }
        let mut tris = Vec::new();
        for j in 0..n - 1 {
            for i in 0..n - 1 {
                let (a, b, c, d) = (j * n + i, j * n + i + 1, (j + 1) * n + i, (j + 1) * n + i + 1);
                if (i + j) % 2 == 0 {
                    tris.push([a, b, d]);
                    tris.push([a, d, c]);
                } else {
                    tris.push([a, b, c]);
                    tris.push([b, d, c]);
                }
            }
        }
        (verts, tris)
    }

    fn coverage_counts(size: u32, spp_offsets: &[[i32; 2]], seed: u64) -> Vec<u32> {
        let (verts, tris) = jittered_mesh(seed, 12, size as i32);
        let r = raster(DepthFormat::Float32, spp_offsets);
        let spp = spp_offsets.len() as u32;
        let mut counts = vec![0u32; (size * size * spp) as usize];
        for (k, t) in tris.iter().enumerate() {
            let v = t.map(|i| verts[i]);
            let mut buf = SampleBuffer::new(size, size, spp, DepthFormat::Float32);
            r.triangle(&mut buf, v, DrawRaster::PLAIN, 0, k as u32);
            for (c, it) in counts.iter_mut().zip(&buf.item) {
                *c += (*it != EMPTY) as u32;
            }
        }
        counts
    }

    #[test]
    fn shared_edges_cover_every_sample_exactly_once() {
        for seed in 0..20 {
            let counts = coverage_counts(48, &[[FIXED_ONE / 2, FIXED_ONE / 2]], seed);
            let bad: Vec<_> = counts.iter().enumerate().filter(|(_, &c)| c != 1).collect();
            assert!(bad.is_empty(), "seed {seed}: samples covered other than once: {bad:?}");
        }
        let pattern: Vec<[i32; 2]> = crate::sampling::pattern::rotated_grid(4)
            .into_iter()
            .map(|o| [(o[0] * FIXED_ONE as f32) as i32, (o[1] * FIXED_ONE as f32) as i32])
            .collect();
        for seed in 0..5 {
            let counts = coverage_counts(32, &pattern, seed);
            assert!(counts.iter().all(|&c| c == 1), "seed {seed} (4 spp)");
        }
    }

    #[test]
    fn depth_is_the_plane_through_the_vertices() {
        let offsets = [[FIXED_ONE / 2, FIXED_ONE / 2]];
        let r = raster(DepthFormat::Float32, &offsets);
        let v = [
            ScreenVertex {
                x: 2 * FIXED_ONE,
                y: FIXED_ONE,
                fx: (2 * FIXED_ONE) as f32 / 256.0,
                fy: (FIXED_ONE) as f32 / 256.0,
                z: 0.2,
                inv_w: 1.0,
            },
            ScreenVertex {
                x: 30 * FIXED_ONE,
                y: 3 * FIXED_ONE,
                fx: (30 * FIXED_ONE) as f32 / 256.0,
                fy: (3 * FIXED_ONE) as f32 / 256.0,
                z: 0.9,
                inv_w: 1.0,
            },
            ScreenVertex {
                x: 5 * FIXED_ONE,
                y: 29 * FIXED_ONE,
                fx: (5 * FIXED_ONE) as f32 / 256.0,
                fy: (29 * FIXED_ONE) as f32 / 256.0,
                z: 0.5,
                inv_w: 1.0,
            },
        ];
        let mut buf = SampleBuffer::new(32, 32, 1, DepthFormat::Float32);
        r.triangle(&mut buf, v, DrawRaster::PLAIN, 0, 0);
        // The plane through the three (x, y, z) points.
        let p = v.map(|s| crate::math::Vec3::new(s.x as f32 / 256.0, s.y as f32 / 256.0, s.z));
        let n = (p[1] - p[0]).cross(p[2] - p[0]);
        let mut covered = 0;
        for y in 0..32 {
            for x in 0..32 {
                let i = (y * 32 + x) as usize;
                if buf.item[i] == EMPTY {
                    continue;
                }
                covered += 1;
                let (sx, sy) = (x as f32 + 0.5, y as f32 + 0.5);
                let z = p[0].z - (n.x * (sx - p[0].x) + n.y * (sy - p[0].y)) / n.z;
                assert!((f32::from_bits(buf.depth[i]) - z).abs() < 1e-6);
                // Barycentrics reproduce the position.
                let (l1, l2) = (buf.l1[i], buf.l2[i]);
                let q = p[0] * (1.0 - l1 - l2) + p[1] * l1 + p[2] * l2;
                assert!((q.x - sx).abs() < 1e-3 && (q.y - sy).abs() < 1e-3);
            }
        }
        assert!(covered > 300);
    }

    #[test]
    fn nearer_fragment_wins_whatever_the_order() {
        let offsets = [[FIXED_ONE / 2, FIXED_ONE / 2]];
        let r = raster(DepthFormat::Fixed24, &offsets);
        let tri = |z: f32| {
            [
                ScreenVertex { x: 0, y: 0, fx: 0.0, fy: 0.0, z, inv_w: 1.0 },
                ScreenVertex { x: 16 * FIXED_ONE, y: 0, fx: 16.0, fy: 0.0, z, inv_w: 1.0 },
                ScreenVertex { x: 0, y: 16 * FIXED_ONE, fx: 0.0, fy: 16.0, z, inv_w: 1.0 },
            ]
        };
        for order in [[0.3f32, 0.6], [0.6, 0.3]] {
            let mut buf = SampleBuffer::new(16, 16, 1, DepthFormat::Fixed24);
            for (k, z) in order.iter().enumerate() {
                r.triangle(&mut buf, tri(*z), DrawRaster::PLAIN, k as u32, 0);
            }
            let near_item = order.iter().position(|&z| z == 0.3).unwrap() as u32;
            assert_eq!(buf.item[0], near_item);
        }
    }
}
