//! The fragment stage: the colour of every sample of a tile, Phong fragments eight at a time.
//!
//! The tile's visible samples are taken in order. An uncovered one gets the background (or
//! the environment through its pixel), a flat or Gouraud one its interpolated colour, one at
//! a time ([`ShadeContext::color`]). Phong fragments, where nearly all the time of a frame
//! goes, gather into batches of eight (any mix of triangles and objects). What each lane
//! needs of its triangle (vertices, normals, 1/w, the draw's material) is looked up once per
//! run of samples on one triangle; the batch then computes the perspective-correct
//! barycentrics, interpolates the world position and normal, normalizes them, and evaluates
//! the illumination model over every light for all eight lanes at once
//! ([`crate::shading::batch::illuminate8`]), as llvmpipe's shaders run eight fragments
//! through one 256-bit instruction stream. Lanes of textured materials (one draw's per
//! batch) interpolate their texture coordinates or object-space points with the derivatives
//! ([`super::interpolate::interpolate8`]), generate coordinates ([`crate::texture::Mapping::at8`])
//! and filter ([`crate::shading::Texturing::surface8`]) eight at a time too; lanes whose
//! textures perturb the normal (bump and normal maps) and clipped triangles' lanes do their
//! texture lookups one at a time as they join. Shadow maps and environment reflections are
//! looked up per lane.
//!
//! Every lane computes the same operations in the same order as the one-at-a-time path
//! (`fragment_batch = false`), so the colours are bit-identical to it (tested in
//! `tests/raster.rs` on a scene with every kind of fragment).

use super::interpolate::{interpolate8, lambda_gradients, Planes8};
use super::shade::{Fragment, ShadeContext};
use super::tile::{SampleBuffer, EMPTY};
use super::vertex::Draw;
use crate::math::lanes::{V2x8, V3x8, LANES, M8};
use crate::math::{Vec2, Vec3};
use crate::shading::batch::{illuminate8, SurfaceMaterials, SurfacePoints};
use crate::shading::{ShadingMode, SurfaceMaterial, TexPoint8, Texturing};
use crate::texture::batch::Footprint8;

/// Up to eight Phong fragments waiting to be shaded.
struct Batch<'a> {
    /// Lanes in use.
    len: usize,
    /// Each lane's sample index in the tile.
    sample: [usize; LANES],
    /// Each lane's fragment, when its material reflects the environment.
    frags: [Option<Fragment<'a>>; LANES],
    /// Screen-space barycentrics λ and the rasterized triangle's vertices' 1/w, whose
    /// products give the perspective-correct barycentrics b = (λᵢ/wᵢ)/Σⱼ(λⱼ/wⱼ) in the batch.
    lambda: V3x8,
    inv_w: V3x8,
    /// Lanes whose b is given in `b` instead (clipped and textured fragments, which need it
    /// before the batch).
    has_b: M8,
    b: V3x8,
    /// The triangle's world positions and normals, per vertex.
    world: [V3x8; 3],
    normal: [V3x8; 3],
    /// Lanes whose normal is flipped (a double-sided material's back face).
    flip: M8,
    /// Lanes whose normal is given (perturbed by a bump or normal map) in `given`.
    has_given: M8,
    given: V3x8,
    /// The reflectances, per lane; unset while every lane so far shares `shared`'s.
    materials: SurfaceMaterials,
    /// The reflectances of every lane so far, when they are one draw's uniform ones (the
    /// common case: set once for the batch instead of per lane).
    shared: Option<(*const super::vertex::Draw<'a>, SurfaceMaterial)>,
    /// Lanes whose reflectances come from `tex_draw`'s textures, looked up in the batch.
    textured: M8,
    tex_draw: Option<&'a Draw<'a>>,
    /// The textured lanes' vertex indices (for vertex colours), λ gradients, zero-area
    /// triangles, and vertex attributes ([`TriTex`]).
    idx: [[usize; 3]; LANES],
    dl: [V2x8; 3],
    flat: M8,
    attr: [V3x8; 3],
    attr1: [V2x8; 3],
}

/// What a textured lane needs of its (unclipped) triangle, looked up once per run of
/// samples on it.
#[derive(Clone, Copy)]
struct TriTex {
    /// ∂λᵢ/∂x, ∂λᵢ/∂y per vertex; zero, with `flat`, for a triangle of zero area.
    dl: [Vec2; 3],
    flat: bool,
    /// Per vertex: the object-space position (generated coordinates) or (u, v, 0).
    attr: [Vec3; 3],
    /// Per vertex: the second set's (u, v), when the mesh has one and the mapping reads it.
    attr1: Option<[Vec2; 3]>,
}

impl TriTex {
    fn of(ctx: &ShadeContext, f: &Fragment) -> Self {
        let (dl, flat) = match lambda_gradients(&f.screen) {
            Some(dl) => (dl, false),
            None => ([Vec2::ZERO; 3], true),
        };
        let mesh = &f.draw.mesh;
        if f.draw.material.mapping.generates() {
            return Self { dl, flat, attr: f.idx.map(|k| mesh.positions[k]), attr1: None };
        }
        let attr = ctx.corner_uvs(f).map(|uv| uv.extend(0.0));
        Self { dl, flat, attr, attr1: mesh.uvs1.as_deref().map(|u| f.idx.map(|k| u[k])) }
    }
}

/// What shading a draw's fragments involves, looked up once per triangle.
#[derive(Clone, Copy)]
struct DrawNeeds {
    /// Its textures perturb the normal.
    perturbs: bool,
    /// It reflects the environment.
    reflects: bool,
    /// Its reflectances, when they are the same at every fragment (no textures, no vertex
    /// colours).
    uniform: Option<SurfaceMaterial>,
    /// It reads textures and does not perturb the normal (its lanes are textured in the
    /// batch).
    textured: bool,
    /// Phong shading (batched); else one at a time.
    phong: bool,
}

impl DrawNeeds {
    fn of(ctx: &ShadeContext, draw: &super::vertex::Draw) -> Self {
        let m = draw.material;
        let reads = Texturing::reads(m);
        Self {
            perturbs: reads && Texturing::perturbs(m),
            reflects: ctx.environment.is_some() && m.reflectivity > 0.0,
            uniform: (!reads && draw.mesh.colors.is_none()).then(|| SurfaceMaterial::new(m, Vec3::ONE)),
            textured: reads && !Texturing::perturbs(m),
            phong: draw.mode == ShadingMode::Phong,
        }
    }
}

impl<'a> Batch<'a> {
    fn new() -> Self {
        Self {
            len: 0,
            sample: [0; LANES],
            frags: std::array::from_fn(|_| None),
            lambda: V3x8::ZERO,
            inv_w: V3x8::ZERO,
            has_b: M8::NONE,
            b: V3x8::ZERO,
            world: [V3x8::ZERO; 3],
            normal: [V3x8::ZERO; 3],
            flip: M8::NONE,
            has_given: M8::NONE,
            given: V3x8::ZERO,
            materials: SurfaceMaterials::default(),
            shared: None,
            textured: M8::NONE,
            tex_draw: None,
            idx: [[0; 3]; LANES],
            dl: [V2x8::ZERO; 3],
            flat: M8::NONE,
            attr: [V3x8::ZERO; 3],
            attr1: [V2x8::ZERO; 3],
        }
    }

    /// From lane `k` on, the lanes' reflectances are per lane (the lanes so far get the
    /// shared ones).
    #[inline(always)]
    fn unshare(&mut self, k: usize) {
        if let Some((_, sm)) = self.shared.take() {
            for i in 0..k {
                self.materials.set(i, &sm);
            }
        }
    }

    /// Lane `k`'s reflectances are `m`; `uniform_of`: they are that draw's uniform ones.
    #[inline(always)]
    fn set_material(&mut self, k: usize, m: &SurfaceMaterial, uniform_of: Option<*const super::vertex::Draw<'a>>) {
        match (uniform_of, self.shared) {
            (Some(d), None) if k == 0 => self.shared = Some((d, *m)),
            (Some(d), Some((s, _))) if d == s => {}
            _ => {
                // Mixed from now on.
                self.unshare(k);
                self.materials.set(k, m);
            }
        }
    }

    /// Adds the triangle part of fragment `f` of sample `i` (its b may be stale; `verts`, its
    /// vertices' world positions and normals), as lane `k`.
    #[inline(always)]
    fn push_triangle(&mut self, i: usize, f: &Fragment<'a>, verts: &Verts, needs: &DrawNeeds) -> usize {
        let k = self.len;
        let draw = f.draw;
        self.sample[k] = i;
        for v in 0..3 {
            self.world[v].set(k, verts.world[v]);
            self.normal[v].set(k, verts.normal[v]);
        }
        self.flip.set(k, f.back && draw.material.double_sided);
        self.frags[k] = if needs.reflects { Some(*f) } else { None };
        self.len += 1;
        k
    }

    /// Adds Phong fragment `f` of sample `i` at screen-space barycentrics λ₁, λ₂, for an
    /// unclipped triangle of a material whose reflectances are uniform: its b is computed in
    /// the batch.
    #[inline(always)]
    fn push_uniform(&mut self, i: usize, f: &Fragment<'a>, verts: &Verts, needs: &DrawNeeds, l1: f32, l2: f32) {
        let k = self.push_triangle(i, f, verts, needs);
        let s = &f.screen;
        self.lambda.set(k, Vec3::new(1.0 - l1 - l2, l1, l2));
        self.inv_w.set(k, Vec3::new(s[0].z, s[1].z, s[2].z));
        self.has_b.set(k, false);
        self.has_given.set(k, false);
        if let Some(m) = &needs.uniform {
            self.set_material(k, m, Some(std::ptr::from_ref(f.draw)));
        }
    }

    /// Adds Phong fragment `f` of sample `i` at screen-space barycentrics λ₁, λ₂, for an
    /// unclipped triangle `tri` of a textured draw that does not perturb normals (the
    /// batch's textured draw, if it has one): its texture coordinates, lookups and
    /// reflectances are computed in the batch.
    #[inline(always)]
    fn push_textured(
        &mut self,
        i: usize,
        f: &Fragment<'a>,
        verts: &Verts,
        needs: &DrawNeeds,
        (l1, l2): (f32, f32),
        tri: &TriTex,
    ) {
        debug_assert!(self.tex_draw.is_none_or(|d| std::ptr::eq(d, f.draw)));
        self.push_uniform(i, f, verts, needs, l1, l2);
        let k = self.len - 1;
        self.unshare(k);
        self.textured.set(k, true);
        self.tex_draw = Some(f.draw);
        self.idx[k] = f.idx;
        for v in 0..3 {
            self.dl[v].set(k, tri.dl[v]);
            self.attr[v].set(k, tri.attr[v]);
            if let Some(a1) = &tri.attr1 {
                self.attr1[v].set(k, a1[v]);
            }
        }
        self.flat.set(k, tri.flat);
    }

    /// The reflectances of the textured lanes, from their draw's textures at their texture
    /// positions, eight at a time (what [`ShadeContext::tex_point`] and
    /// [`ShadeContext::surface_material`] compute per fragment); `b`: the lanes'
    /// perspective-correct barycentrics.
    fn texture(&mut self, ctx: &ShadeContext, b: &V3x8) {
        let Some(draw) = self.tex_draw.take() else { return };
        let planes = Planes8 { lambda: &self.lambda, inv_w: &self.inv_w, dl: &self.dl, flat: self.flat };
        let m = draw.material;
        let at = if m.mapping.generates() {
            let (p, dpdx, dpdy) = interpolate8(&planes, &self.attr);
            let (uv, footprint) = m.mapping.at8(&p, &dpdx, &dpdy);
            TexPoint8::new(uv, footprint)
        } else {
            let uvs = self.attr.map(|a| V2x8 { x: a.x, y: a.y });
            let (uv, duvdx, duvdy) = interpolate8(&planes, &uvs);
            let mut at = TexPoint8::new(uv, Footprint8 { duvdx, duvdy });
            if draw.mesh.uvs1.is_some() {
                let (uv1, duvdx, duvdy) = interpolate8(&planes, &self.attr1);
                (at.uv1, at.footprint1) = (uv1, Footprint8 { duvdx, duvdy });
            }
            at
        };
        let textured = self.textured;
        let mut vc = V3x8::splat(Vec3::ONE);
        if let Some(c) = draw.mesh.colors.as_deref() {
            for k in (0..self.len).filter(|&k| textured.get(k)) {
                let ([i0, i1, i2], b) = (self.idx[k], b.get(k));
                vc.set(k, c[i0] * b.x + c[i1] * b.y + c[i2] * b.z);
            }
        }
        let sm = ctx.texturing.surface8(m, &vc, &at);
        self.materials = SurfaceMaterials::select(textured, &sm, &self.materials);
        self.textured = M8::NONE;
    }

    /// Adds Phong fragment `f` (its b up to date) of sample `i`, with its textures looked up
    /// here.
    #[inline]
    fn push(&mut self, ctx: &ShadeContext, i: usize, f: &Fragment<'a>, verts: &Verts, needs: &DrawNeeds) {
        let k = self.push_triangle(i, f, verts, needs);
        self.b.set(k, f.b);
        self.has_b.set(k, true);
        let mut given = false;
        let material = match needs.uniform {
            Some(m) => m,
            None => {
                let at = if needs.perturbs {
                    let (n, _, _, at) = ctx.normal_at(f);
                    self.given.set(k, n);
                    given = true;
                    at
                } else {
                    Texturing::reads(f.draw.material).then(|| ctx.tex_point(f))
                };
                ctx.surface_material(f, at.as_ref())
            }
        };
        self.has_given.set(k, given);
        let uniform_of = needs.uniform.is_some().then(|| std::ptr::from_ref(f.draw));
        self.set_material(k, &material, uniform_of);
    }

    /// Shades the batch's lanes into `out` and empties it.
    fn flush(&mut self, ctx: &ShadeContext, out: &mut [Vec3]) {
        let n = self.len;
        if n == 0 {
            return;
        }
        let active = M8::first(n);
        if let Some((_, m)) = self.shared.take() {
            self.materials = SurfaceMaterials::splat(&m);
        }
        debug_assert!(self.textured.any() == self.tex_draw.is_some());
        // b = q / (q₀ + q₁ + q₂), q = λ · (1/w), as `Fragment::at` computes it.
        let q = self.lambda.mul3(self.inv_w);
        let sum = q.x + q.y + q.z;
        let b = self.has_b.select3(self.b, V3x8 { x: q.x / sum, y: q.y / sum, z: q.z / sum });
        if self.textured.any() {
            self.texture(ctx, &b);
        }
        let (w, nv) = (&self.world, &self.normal);
        let p = w[0] * b.x + w[1] * b.y + w[2] * b.z;
        let normal = (nv[0] * b.x + nv[1] * b.y + nv[2] * b.z).normalize_or(Vec3::Z);
        let normal = self.flip.select3(-normal, normal);
        let normal = self.has_given.select3(self.given, normal);
        let viewer = ctx.viewer;
        let to_eye = if viewer.perspective {
            (V3x8::splat(viewer.eye) - p).normalize_or(-viewer.forward)
        } else {
            V3x8::splat(-viewer.forward)
        };
        let sp = SurfacePoints { position: p, normal, to_eye };
        let c = match ctx.shadows {
            None => illuminate8(
                &sp,
                &self.materials,
                ctx.lights,
                ctx.specular,
                active,
                None::<fn(usize, usize, Vec3, Vec3, f32) -> f32>,
            ),
            Some(maps) => {
                // Each lane's face normal, for the slope bias.
                let face: [Vec3; LANES] = std::array::from_fn(|k| {
                    let w = [w[0].get(k), w[1].get(k), w[2].get(k)];
                    crate::math::vector::triangle_unit_normal(w[0], w[1], w[2]).unwrap_or(normal.get(k))
                });
                let vis = |k: usize, light: usize, p: Vec3, l: Vec3, d: f32| {
                    crate::shading::Occluder::visibility(&maps.at(face[k]), light, p, l, d)
                };
                illuminate8(&sp, &self.materials, ctx.lights, ctx.specular, active, Some(vis))
            }
        };
        for k in 0..n {
            let mut color = c.get(k);
            if let Some(fr) = self.frags[k].take() {
                color += ctx.reflected(&fr, p.get(k), normal.get(k), self.flip.get(k));
            }
            out[self.sample[k]] = color;
        }
        self.len = 0;
    }
}

/// A triangle's vertices' world positions and normals (read once per run of samples).
struct Verts {
    world: [Vec3; 3],
    normal: [Vec3; 3],
}

impl Verts {
    #[inline(always)]
    fn of(f: &Fragment) -> Self {
        let a = f.idx.map(|k| &f.draw.attr[k]);
        Self { world: a.map(|a| a.world), normal: a.map(|a| a.normal) }
    }
}

/// The triangle (item, reference) of a run of samples, its fragment, what its draw needs,
/// its vertices and what its textured lanes need.
type Run<'a> = ((u32, u32), Fragment<'a>, DrawNeeds, Verts, Option<TriTex>);

/// Shades every sample of `buf` into `out` (resized to the buffer's sample count): the
/// colour of its visible surface, or what is behind an uncovered sample; Phong fragments in
/// batches of eight when `batched`, else one at a time.
pub(super) fn shade_colors(ctx: &ShadeContext, buf: &SampleBuffer, out: &mut Vec<Vec3>, batched: bool) {
    let count = buf.depth.len();
    out.clear();
    // Uncovered samples see the background colour, or the environment through their pixel.
    out.resize(count, ctx.background);
    let env = ctx.environment.is_some();
    let mut batch = Batch::new();
    // The triangle's part of the fragment, what its draw needs and what textured lanes need
    // of it, looked up once per run of samples on one triangle.
    let mut last: Option<Run> = None;
    for i in 0..count {
        if buf.item[i] == EMPTY {
            if env {
                out[i] = ctx.background_at(buf, i);
            }
            continue;
        }
        let key = (buf.item[i], buf.tri[i]);
        let (l1, l2) = (buf.l1[i], buf.l2[i]);
        let (f, needs, verts, tri) = match &mut last {
            Some((k, f, needs, verts, tri)) if *k == key => (f, *needs, &*verts, tri),
            slot => {
                let f = ctx.locate(buf, i);
                let needs = DrawNeeds::of(ctx, f.draw);
                let tri = (needs.textured && f.corners.is_none()).then(|| TriTex::of(ctx, &f));
                let verts = Verts::of(&f);
                let (_, f, _, verts, tri) = slot.insert((key, f, needs, verts, tri));
                (f, needs, &*verts, tri)
            }
        };
        let whole = batched && needs.phong && !needs.reflects && f.corners.is_none();
        if whole && needs.uniform.is_some() {
            batch.push_uniform(i, f, verts, &needs, l1, l2);
        } else if let (true, Some(tri)) = (whole, tri.as_ref()) {
            if batch.tex_draw.is_some_and(|d| !std::ptr::eq(d, f.draw)) {
                batch.flush(ctx, out);
            }
            batch.push_textured(i, f, verts, &needs, (l1, l2), tri);
        } else {
            f.set_at(l1, l2);
            if batched && needs.phong {
                batch.push(ctx, i, f, verts, &needs);
            } else {
                out[i] = ctx.color(f).0;
                continue;
            }
        }
        if batch.len == LANES {
            batch.flush(ctx, out);
        }
    }
    batch.flush(ctx, out);
}
