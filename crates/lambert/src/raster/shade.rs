//! Shading the visible samples of a tile, and resolving samples to pixels.
//!
//! Perspective-correct interpolation: screen-space barycentrics λᵢ (linear in x, y) are
//! turned into eye-space ones by λᵢ' = (λᵢ / wᵢ) / Σⱼ(λⱼ / wⱼ), because 1/w and a/w are
//! linear in screen space while an attribute a itself is not (notes: "Map values in screen
//! space to values in eye space and interpolate"). For clipped triangles the result is
//! composed with each clipped vertex's barycentrics in the original triangle.
//!
//! With `perspective_correct = false` the screen-space λᵢ are used as they are: the affine
//! interpolation whose distortion the notes describe.
//!
//! Texture coordinates and their screen-space derivatives (the pixel's footprint, for MIP
//! level selection) come from the same planes ([`super::interpolate`]).
//!
//! Then, by shading mode: flat takes the triangle's one colour, Gouraud interpolates the
//! vertex colours, Phong interpolates the normal and evaluates the illumination here. Flat
//! and Gouraud colours are modulated by the diffuse texture (as OpenGL's `GL_MODULATE`);
//! Phong applies every texture of the material to its reflectances.

use super::bin::Item;
use super::interpolate::interpolate;
use super::setup::CLIPPED_FLAG;
use super::shadow::illuminate;
use super::tile::{SampleBuffer, BACK_FLAG, EMPTY};
use super::vertex::{Draw, Viewer};
use super::zbuffer::{key_depth, DepthFormat};
use crate::math::{Mat4, Vec2, Vec3};
use crate::scene::Light;
use crate::shading::{ShadingMode, SpecularModel, SurfaceMaterial, SurfacePoint, TexPoint, Texturing};
use crate::texture::Footprint;

/// Everything shading needs.
pub struct ShadeContext<'a> {
    /// The draws.
    pub draws: &'a [Draw<'a>],
    /// The binned items.
    pub items: &'a [Item],
    /// Lights.
    pub lights: &'a [Light],
    /// The viewer.
    pub viewer: Viewer,
    /// Specular model.
    pub specular: SpecularModel,
    /// Camera from world, for eye-space AOVs.
    pub camera_from_world: Mat4,
    /// Background colour.
    pub background: Vec3,
    /// Depth storage.
    pub format: DepthFormat,
    /// Reversed-z keys.
    pub reversed: bool,
    /// The camera's near and far planes and whether it is a perspective one, for the depth
    /// precision AOV.
    pub near_far_perspective: (f32, f32, bool),
    /// The scene's textures and the filter.
    pub texturing: Texturing<'a>,
    /// Perspective-correct interpolation (else affine in screen space).
    pub perspective_correct: bool,
    /// The frame's shadow maps, when it has them.
    pub shadows: Option<&'a super::shadow::ShadowMaps>,
    /// The environment map, when the scene has one.
    pub environment: Option<EnvView>,
    /// What the requested AOVs need computed at a sample.
    pub needs: AovNeeds,
}

/// What the requested AOVs need computed at a sample besides its depth, position and ids
/// (what is not asked for is left at its background value, and costs nothing).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct AovNeeds {
    /// The shading normal (`normal_world`, `normal_camera`): interpolation, bump and normal
    /// maps.
    pub normal: bool,
    /// The textured surface (`albedo`, `mip_level`): texture lookups.
    pub surface: bool,
    /// Every sample of a pixel, not only the one nearest its centre: the outputs that are
    /// averages over the pixel's samples (normals, albedo, overdraw).
    pub every_sample: bool,
}

impl AovNeeds {
    /// What `aovs` need.
    pub fn of(aovs: &[crate::film::Aov]) -> Self {
        use crate::film::Aov::*;
        let any = |set: &[crate::film::Aov]| aovs.iter().any(|a| set.contains(a));
        Self {
            normal: any(&[NormalWorld, NormalCamera]),
            surface: any(&[Albedo, MipLevel]),
            every_sample: any(&[NormalWorld, NormalCamera, Albedo, Overdraw]),
        }
    }
}

/// The environment map as the rasterizer sees it: behind every uncovered sample, and in
/// reflective materials (the notes' environment mapping).
#[derive(Clone, Copy, Debug)]
pub struct EnvView {
    /// The map.
    pub env: crate::scene::Environment,
    /// World from clip space (the inverse of the render's P · V).
    pub world_from_clip: Mat4,
    /// The film's width and height in pixels.
    pub size: (f32, f32),
}

impl EnvView {
    /// The unit world direction of the view ray through window position (x, y).
    #[inline]
    fn direction(&self, x: f32, y: f32) -> Vec3 {
        let ndc = Vec2::new(2.0 * x / self.size.0 - 1.0, 1.0 - 2.0 * y / self.size.1);
        let near = self.world_from_clip.project_point3(ndc.extend(-1.0));
        let far = self.world_from_clip.project_point3(ndc.extend(1.0));
        (far - near).normalize_or(-Vec3::Z)
    }
}

pub use crate::film::PixelSample as Sample;

/// A visible sample, located in its original triangle.
#[derive(Clone, Copy)]
pub(super) struct Fragment<'d> {
    pub(super) draw: &'d Draw<'d>,
    pub(super) item: &'d Item,
    pub(super) local: u32,
    pub(super) prim: u32,
    pub(super) idx: [usize; 3],
    /// Perspective-correct barycentrics in the original triangle.
    pub(super) b: Vec3,
    pub(super) back: bool,
    /// The rasterized triangle (the original, or the clipped piece): window x, y and the
    /// 1/w used to interpolate (1 when affine), per vertex.
    pub(super) screen: [Vec3; 3],
    /// Screen-space barycentrics of the sample in the rasterized triangle.
    pub(super) lambda: Vec3,
    /// For a clipped piece, its vertices' barycentrics in the original triangle.
    pub(super) corners: Option<[Vec3; 3]>,
}

impl Fragment<'_> {
    /// The same triangle's fragment at screen-space barycentrics λ₁, λ₂ (the triangle's
    /// part of a fragment is looked up once for a run of samples on one triangle).
    #[inline]
    pub(super) fn at(mut self, l1: f32, l2: f32) -> Self {
        self.set_at(l1, l2);
        self
    }

    /// Moves the fragment to screen-space barycentrics λ₁, λ₂ of its triangle (see
    /// [`Self::at`]).
    #[inline]
    pub(super) fn set_at(&mut self, l1: f32, l2: f32) {
        let s = &self.screen;
        self.lambda = Vec3::new(1.0 - l1 - l2, l1, l2);
        let q = self.lambda * Vec3::new(s[0].z, s[1].z, s[2].z);
        let q = q / (q.x + q.y + q.z);
        self.b = match &self.corners {
            Some(c) => c[0] * q.x + c[1] * q.y + c[2] * q.z,
            None => q,
        };
    }
}

impl<'a> ShadeContext<'a> {
    /// Finds the triangle and the eye-space barycentrics of a covered sample.
    #[inline]
    pub(super) fn locate(&self, buf: &SampleBuffer, i: usize) -> Fragment<'a> {
        self.fragment(buf.item[i], buf.tri[i], buf.l1[i], buf.l2[i])
    }

    /// The fragment of triangle `r` (a reference with [`BACK_FLAG`] when back-facing) of item
    /// `item` at screen-space barycentrics λ₁, λ₂ of its second and third vertices.
    #[inline]
    pub(super) fn fragment(&self, item: u32, r: u32, l1: f32, l2: f32) -> Fragment<'a> {
        let item = &self.items[item as usize];
        let back = r & BACK_FLAG != 0;
        let r = r & !BACK_FLAG;
        let corner = |v: &super::setup::ScreenVertex| {
            Vec3::new(v.fx, v.fy, if self.perspective_correct { v.inv_w } else { 1.0 })
        };
        let f = if r & CLIPPED_FLAG != 0 {
            let c = &item.clipped[(r & !CLIPPED_FLAG) as usize];
            let screen = c.v.each_ref().map(corner);
            let (d, prim) = item.source(c.parent);
            let draw = &self.draws[d as usize];
            let idx = draw.mesh.indices[prim as usize].map(|k| k as usize);
            let (b, lambda) = (Vec3::ZERO, Vec3::ZERO);
            Fragment { draw, item, local: c.parent, prim, idx, b, back, screen, lambda, corners: Some(c.bary) }
        } else {
            let (d, prim) = item.source(r);
            let draw = &self.draws[d as usize];
            let idx = draw.mesh.indices[prim as usize].map(|k| k as usize);
            let screen = idx.map(|k| corner(&draw.screen[k]));
            let (b, lambda) = (Vec3::ZERO, Vec3::ZERO);
            Fragment { draw, item, local: r, prim, idx, b, back, screen, lambda, corners: None }
        };
        f.at(l1, l2)
    }

    /// The fragment's texture coordinates and their screen-space derivatives, from the
    /// rasterized triangle's planes (see the module docs).
    #[inline]
    pub(super) fn tex_point(&self, f: &Fragment) -> TexPoint {
        let mapping = &f.draw.material.mapping;
        if mapping.generates() {
            // The mapping of the object-space point, through its derivatives.
            let positions = &f.draw.mesh.positions;
            let (p, dpdx, dpdy) = interpolate(f, f.idx.map(|k| positions[k]));
            let (uv, footprint) = mapping.at(p, dpdx, dpdy);
            return TexPoint::new(uv, footprint);
        }
        let (uv, duvdx, duvdy) = interpolate(f, self.corner_uvs(f));
        let mut at = TexPoint::new(uv, Footprint { duvdx, duvdy });
        if let Some(uvs1) = f.draw.mesh.uvs1.as_deref() {
            let (uv1, duvdx, duvdy) = interpolate(f, f.idx.map(|k| uvs1[k]));
            (at.uv1, at.footprint1) = (uv1, Footprint { duvdx, duvdy });
        }
        at
    }

    /// The texture coordinates of the fragment's triangle's vertices: the mesh's, or (as the
    /// ray tracer's hits on meshes without them) the barycentric corners (0, 0), (1, 0),
    /// (0, 1).
    #[inline]
    pub(super) fn corner_uvs(&self, f: &Fragment) -> [Vec2; 3] {
        match f.draw.mesh.uvs.as_deref() {
            Some(uvs) => f.idx.map(|k| uvs[k]),
            None => [Vec2::ZERO, Vec2::X, Vec2::Y],
        }
    }

    /// The normal `n` after the material's bump and normal maps, with the triangle's world
    /// tangents and, for the normal map, the mesh's interpolated tangent frame when it has
    /// one (see [`crate::shading::textured`]); `flipped`: `n` is a back face's flipped normal.
    #[inline]
    fn perturbed(&self, f: &Fragment, n: Vec3, flipped: bool, at: &TexPoint) -> Vec3 {
        let p = f.idx.map(|k| f.draw.attr[k].world);
        let uv = self.corner_uvs(f);
        let (dpdu, dpdv) = crate::geometry::mesh::uv_tangents(p[1] - p[0], p[2] - p[0], uv[1] - uv[0], uv[2] - uv[0]);
        let tangent = f.draw.tangents.as_deref().map(|t| {
            let b = f.b;
            let (t0, t1, t2) = (t[f.idx[0]], t[f.idx[1]], t[f.idx[2]]);
            let xyz = t0.truncate() * b.x + t1.truncate() * b.y + t2.truncate() * b.z;
            xyz.extend(if flipped { -t0.w } else { t0.w })
        });
        self.texturing.normal(f.draw.material, n, (dpdu, dpdv), tangent, at)
    }

    /// The shading normal and the world position of a fragment, by the draw's shading mode
    /// (flat: the face's normal; Gouraud: the interpolated one; Phong: the interpolated one
    /// after the material's bump and normal maps), whether the normal was flipped (a
    /// double-sided material's back face), and for Phong the texture position when the
    /// material reads textures.
    #[inline]
    pub(super) fn normal_at(&self, f: &Fragment) -> (Vec3, Vec3, bool, Option<TexPoint>) {
        let (draw, b) = (f.draw, f.b);
        let vs = f.idx.map(|k| &draw.attr[k]);
        let flip = f.back && draw.material.double_sided;
        let p = Self::position(f);
        let mut n = match draw.mode {
            ShadingMode::Flat => {
                let n =
                    crate::math::vector::triangle_unit_normal(vs[0].world, vs[1].world, vs[2].world).unwrap_or(Vec3::Z);
                if draw.front_ccw {
                    n
                } else {
                    -n
                }
            }
            _ => (vs[0].normal * b.x + vs[1].normal * b.y + vs[2].normal * b.z).normalize_or(Vec3::Z),
        };
        if flip {
            n = -n;
        }
        if draw.mode != ShadingMode::Phong {
            return (n, p, flip, None);
        }
        // The texture position, once for the normal maps and the colour lookups.
        let at = Texturing::reads(draw.material).then(|| self.tex_point(f));
        if let (Some(at), true) = (&at, Texturing::perturbs(draw.material)) {
            n = self.perturbed(f, n, flip, at);
        }
        (n, p, flip, at)
    }

    /// The fragment's world-space position.
    #[inline]
    pub(super) fn position(f: &Fragment) -> Vec3 {
        let (b, vs) = (f.b, f.idx.map(|k| &f.draw.attr[k]));
        vs[0].world * b.x + vs[1].world * b.y + vs[2].world * b.z
    }

    /// The interpolated vertex colour of a fragment (white for a mesh without colours).
    #[inline]
    pub(super) fn vertex_color(f: &Fragment) -> Vec3 {
        let (b, idx) = (f.b, f.idx);
        match f.draw.mesh.colors.as_deref() {
            Some(c) => c[idx[0]] * b.x + c[idx[1]] * b.y + c[idx[2]] * b.z,
            None => Vec3::ONE,
        }
    }

    /// The reflectances at a Phong fragment: the material's, times the vertex colour and
    /// the textures at `at`.
    #[inline]
    pub(super) fn surface_material(&self, f: &Fragment, at: Option<&TexPoint>) -> SurfaceMaterial {
        let vc = Self::vertex_color(f);
        match at {
            Some(at) => self.texturing.surface(f.draw.material, vc, at),
            None => SurfaceMaterial::new(f.draw.material, vc),
        }
    }

    /// The colour and shading normal of a fragment, by the draw's shading mode (one
    /// fragment at a time; [`super::fragments`] shades Phong fragments eight at a time to
    /// the same bits).
    #[inline]
    pub(super) fn color(&self, f: &Fragment) -> (Vec3, Vec3, Vec3) {
        let (draw, b, idx) = (f.draw, f.b, f.idx);
        let (n, p, flip, at) = self.normal_at(f);
        let color = match draw.mode {
            ShadingMode::Flat => self.modulated(f, f.item.flat[f.local as usize][f.back as usize]),
            ShadingMode::Gouraud => {
                let side = f.back as usize;
                let c = match draw.gouraud.as_deref() {
                    Some(g) => g[idx[0]][side] * b.x + g[idx[1]][side] * b.y + g[idx[2]][side] * b.z,
                    None => Vec3::ZERO,
                };
                self.modulated(f, c)
            }
            ShadingMode::Phong => {
                let sm = self.surface_material(f, at.as_ref());
                let sp = SurfacePoint { position: p, normal: n, to_eye: self.viewer.to_eye(p) };
                let face = || self.face_normal(f, n);
                let mut c = illuminate(&sp, &sm, self.lights, self.specular, self.shadows, face);
                c += self.reflected(f, p, n, flip);
                c
            }
        };
        (color, n, p)
    }

    /// The unit normal of a fragment's triangle (for the shadow maps' slope bias), or
    /// `fallback` for a degenerate one.
    #[inline]
    pub(super) fn face_normal(&self, f: &Fragment, fallback: Vec3) -> Vec3 {
        let w = f.idx.map(|k| f.draw.attr[k].world);
        crate::math::vector::triangle_unit_normal(w[0], w[1], w[2]).unwrap_or(fallback)
    }

    /// What a reflective material adds at a Phong fragment: the environment in the mirror
    /// direction times the material's reflectivity (zero without either).
    #[inline]
    pub(super) fn reflected(&self, f: &Fragment, p: Vec3, n: Vec3, flip: bool) -> Vec3 {
        match (&self.environment, f.draw.material.reflectivity > 0.0) {
            (Some(view), true) => self.reflection(f, view, p, n, flip) * f.draw.material.reflectivity,
            _ => Vec3::ZERO,
        }
    }

    /// The environment seen in the mirror direction at a fragment (notes: "Environmental
    /// Mapping": the normal, the eye ray's reflection about it, the map indexed by the
    /// reflection). The notes' caveat holds: every reflected ray is taken to start from one
    /// point, so the map shows no parallax and no other object. The lookup's footprint is
    /// the reflection's change per pixel, from the interpolated position and normal
    /// (∂r = ∂d − 2[(∂d·n + d·∂n) n + (d·n) ∂n]), so curved mirrors pick coarser levels and
    /// do not sparkle.
    fn reflection(&self, f: &Fragment, view: &EnvView, p: Vec3, n: Vec3, flip: bool) -> Vec3 {
        let d = -self.viewer.to_eye(p);
        let (_, dpdx, dpdy) = interpolate(f, f.idx.map(|k| f.draw.attr[k].world));
        let (big_n, dndx, dndy) = interpolate(f, f.idx.map(|k| f.draw.attr[k].normal));
        let len_n = big_n.length().max(1e-12);
        let sign = if flip { -1.0 } else { 1.0 };
        let unit_dn = |dn: Vec3| (dn - n * n.dot(dn * sign)) * (sign / len_n);
        let dist = (p - self.viewer.eye).length().max(1e-12);
        let dd = |dp: Vec3| if self.viewer.perspective { (dp - d * d.dot(dp)) / dist } else { Vec3::ZERO };
        let r = d - n * (2.0 * d.dot(n));
        let dr = |dd: Vec3, dn: Vec3| dd - (n * (dd.dot(n) + d.dot(dn)) + dn * d.dot(n)) * 2.0;
        let (drx, dry) = (dr(dd(dpdx), unit_dn(dndx)), dr(dd(dpdy), unit_dn(dndy)));
        self.texturing.environment(&view.env, r, drx, dry)
    }

    /// A flat or Gouraud colour times the material's diffuse texture at the fragment.
    #[inline]
    fn modulated(&self, f: &Fragment, c: Vec3) -> Vec3 {
        match &f.draw.material.textures.diffuse {
            Some(slot) => {
                c * self.texturing.textures.lookup(slot, &self.tex_point(f), self.texturing.filter).truncate()
            }
            None => c,
        }
    }

    /// What an uncovered sample of `buf` sees: the environment map through the sample's
    /// pixel (its centre, with the pixel's footprint), else the background colour.
    #[inline]
    pub(super) fn background_at(&self, buf: &SampleBuffer, i: usize) -> Vec3 {
        let Some(view) = &self.environment else { return self.background };
        let pix = i / buf.spp as usize;
        let x = buf.origin.0 as f32 + (pix % buf.width as usize) as f32 + 0.5;
        let y = buf.origin.1 as f32 + (pix / buf.width as usize) as f32 + 0.5;
        let d = view.direction(x, y);
        let (dx, dy) = (
            view.direction(x + 0.5, y) - view.direction(x - 0.5, y),
            view.direction(x, y + 0.5) - view.direction(x, y - 0.5),
        );
        self.texturing.environment(&view.env, d, dx, dy)
    }

    /// The coverage α of the fragment of triangle `r` of item `item` at λ₁, λ₂ (for the
    /// alpha test of masked materials).
    #[inline]
    pub fn alpha_at(&self, item: u32, r: u32, l1: f32, l2: f32) -> f32 {
        let f = self.fragment(item, r, l1, l2);
        let material = f.draw.material;
        let at = Texturing::reads(material).then(|| self.tex_point(&f));
        self.texturing.alpha(material, at.as_ref())
    }

    /// The colour and coverage α of a blended fragment of triangle `r` of item `item` at λ₁,
    /// λ₂.
    #[inline]
    pub fn blended(&self, item: u32, r: u32, l1: f32, l2: f32) -> (Vec3, f32) {
        let f = self.fragment(item, r, l1, l2);
        let material = f.draw.material;
        let at = Texturing::reads(material).then(|| self.tex_point(&f));
        (self.color(&f).0, self.texturing.alpha(material, at.as_ref()).clamp(0.0, 1.0))
    }

    /// The eye-space size of one depth step at distance `d` in front of the camera, for
    /// stored depth value `z`: the step (2⁻²⁴ for fixed24, one ulp of z for float32) divided
    /// by |∂z/∂d|, which is fn/((f − n)d²) for a perspective camera (both for z_w and for
    /// reversed z_r) and 1/(f − n) for an orthographic one.
    pub fn depth_precision(&self, z: f32, d: f32) -> f32 {
        let (n, f, perspective) = self.near_far_perspective;
        let step = match self.format {
            DepthFormat::Fixed24 => 1.0 / super::zbuffer::FIXED24_MAX as f32,
            DepthFormat::Float32 => super::zbuffer::resolvable_step(DepthFormat::Float32, z),
        };
        if perspective {
            step * (f - n) * d * d / (f * n)
        } else {
            step * (f - n)
        }
    }

    /// Sample `i` of `buf` with every AOV value, given its shaded colour.
    #[inline]
    pub fn shade(&self, buf: &SampleBuffer, i: usize, color: Vec3) -> Sample {
        let overdraw = buf.writes.get(i).map_or(0.0, |&w| w as f32);
        if buf.item[i] == EMPTY {
            return Sample { overdraw, ..Sample::background(color) };
        }
        let f = self.locate(buf, i);
        let (normal, p) = if self.needs.normal {
            let (n, p, _, _) = self.normal_at(&f);
            (n, p)
        } else {
            (Vec3::ZERO, Self::position(&f))
        };
        let draw = f.draw;
        let p_eye = self.camera_from_world.transform_point3(p);
        let depth = if self.reversed {
            super::zbuffer::key_depth_reversed(buf.depth[i])
        } else {
            key_depth(self.format, buf.depth[i])
        };
        let (albedo, mip_level) = if !self.needs.surface {
            (Vec3::ZERO, f32::NEG_INFINITY)
        } else if Texturing::reads(draw.material) {
            let at = self.tex_point(&f);
            let sm = self.texturing.surface(draw.material, Self::vertex_color(&f), &at);
            (sm.diffuse, self.texturing.lod(draw.material, &at).map_or(f32::NEG_INFINITY, |l| l.max(0.0)))
        } else {
            (draw.material.diffuse * Self::vertex_color(&f), f32::NEG_INFINITY)
        };
        Sample {
            color,
            depth,
            overdraw,
            depth_precision: self.depth_precision(depth, -p_eye.z),
            z_eye: p_eye.z,
            distance: p_eye.length(),
            n_world: normal,
            n_camera: self.camera_from_world.transform_vector3(normal).normalize_or(Vec3::ZERO),
            albedo,
            object: draw.object,
            material: draw.material_id,
            primitive: f.prim,
            traversal_cost: 0.0,
            mip_level,
            sample_count: 1.0,
            variance: Vec3::ZERO,
        }
    }
}
