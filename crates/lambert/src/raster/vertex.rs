//! The vertex stage: object → world → camera → clip space, then the perspective divide and
//! the viewport, for every vertex of every object (notes: "Viewing Transformation",
//! "Normalize Perspective"). Gouraud-shaded objects are also lit here, once per vertex.

use super::edge::snap;
use super::setup::{DrawRaster, ScreenVertex};
use super::shadow::illuminate;
use crate::camera::Viewport;
use crate::geometry::Mesh;
use crate::math::{Mat4, Vec3, Vec4};
use crate::scene::{Light, Material};
use crate::shading::{ShadingMode, SpecularModel, SurfaceMaterial, SurfacePoint};
use rayon::prelude::*;

/// The clip-space to window mapping of one render.
#[derive(Clone, Copy, Debug)]
pub struct WindowMap {
    half_w: f32,
    half_h: f32,
    /// Reversed-z: z_r = a·(1/w) − b for a perspective camera, 1 − z_w for an orthographic one.
    reversed: Option<(f32, f32, bool)>,
}

impl WindowMap {
    /// For a viewport.
    pub fn new(vp: Viewport) -> Self {
        Self { half_w: vp.width as f32 * 0.5, half_h: vp.height as f32 * 0.5, reversed: None }
    }

    /// With reversed-z for a camera of planes `near`, `far`: the depth is
    /// z_r = n(f − d)/(d(f − n)) = (nf/(f − n))·(1/w) − n/(f − n) (perspective, w = d).
    pub fn with_reversed_z(mut self, near: f32, far: f32, perspective: bool) -> Self {
        let a = near * far / (far - near);
        let b = near / (far - near);
        self.reversed = Some((a, b, perspective));
        self
    }

    /// Perspective divide and viewport: clip → window (x, y snapped to fixed point).
    #[inline]
    pub fn to_screen(self, c: Vec4) -> ScreenVertex {
        let inv_w = 1.0 / c.w;
        let (x, y, z) = (c.x * inv_w, c.y * inv_w, c.z * inv_w);
        // After clipping, x and y lie in the viewport. Clamping to it, with a pixel to spare,
        // changes no clipped vertex (their excursions are rounding, far below a pixel); it
        // bounds what a degenerate w (a vertex on a denormal near plane, where x/w overflows)
        // could blow up, so the fixed-point setup stays within i32 and its products in i64.
        let fx = ((x + 1.0) * self.half_w).clamp(-1.0, 2.0 * self.half_w + 1.0);
        let fy = ((1.0 - y) * self.half_h).clamp(-1.0, 2.0 * self.half_h + 1.0);
        let z = match self.reversed {
            None => (z + 1.0) * 0.5,
            Some((a, b, true)) => a * inv_w - b,
            Some((_, _, false)) => 1.0 - (z + 1.0) * 0.5,
        };
        ScreenVertex { x: snap(fx), y: snap(fy), fx, fy, z, inv_w }
    }
}

/// The attributes of a vertex that shading reads.
#[derive(Clone, Copy, Debug, Default)]
pub struct VertexAttr {
    /// World position.
    pub world: Vec3,
    /// Unit world normal.
    pub normal: Vec3,
}

/// How the viewer sees the scene, for lighting.
#[derive(Clone, Copy, Debug)]
pub struct Viewer {
    /// Eye position, world space.
    pub eye: Vec3,
    /// Unit view direction, world space.
    pub forward: Vec3,
    /// Perspective (the eye is a point) or orthographic (a direction).
    pub perspective: bool,
}

impl Viewer {
    /// The unit vector from `p` towards the viewer.
    #[inline]
    pub fn to_eye(self, p: Vec3) -> Vec3 {
        if self.perspective {
            (self.eye - p).normalize_or(-self.forward)
        } else {
            -self.forward
        }
    }
}

/// One object, ready for the triangle stage.
pub struct Draw<'a> {
    /// Index of the object in the scene.
    pub object: u32,
    /// The object's triangles.
    pub mesh: &'a Mesh,
    /// Its material.
    pub material: &'a Material,
    /// The material's index.
    pub material_id: u32,
    /// The shading mode in effect.
    pub mode: ShadingMode,
    /// Whether counter-clockwise (in NDC) triangles are front faces (false when the
    /// object's transform mirrors).
    pub front_ccw: bool,
    /// Whether back faces are dropped.
    pub cull_back: bool,
    /// What the scan converter needs (winding, polygon offset).
    pub raster: DrawRaster,
    /// Clip from object space (clip coordinates are recomputed for the few triangles that
    /// need clipping).
    pub clip_from_object: Mat4,
    /// Window positions (meaningful where `outcode` is 0): all the scan converter reads.
    pub screen: Vec<ScreenVertex>,
    /// Outcodes (see [`super::clip::outcode`]).
    pub outcode: Vec<u8>,
    /// World positions and normals, for shading.
    pub attr: Vec<VertexAttr>,
    /// Gouraud colours per vertex, for the front and the back side.
    pub gouraud: Option<Vec<[Vec3; 2]>>,
    /// World-space tangents of the normal map's frame ([`world_tangents`]), when the mesh
    /// has them and the material has a normal map.
    pub tangents: Option<Vec<crate::math::Vec4>>,
}

/// The mesh's tangents in world space: xyz by the object's linear map (a surface
/// direction), w times the sign of its determinant (a mirroring transform turns the
/// bitangent w (n × t) the other way).
pub fn world_tangents(mesh: &Mesh, world_from_object: &crate::math::Transform) -> Option<Vec<crate::math::Vec4>> {
    let m = world_from_object.matrix();
    let sign = if world_from_object.swaps_handedness() { -1.0 } else { 1.0 };
    let t = mesh.tangents.as_deref()?;
    Some(t.iter().map(|t| m.transform_vector3(t.truncate()).normalize_or_zero().extend(t.w * sign)).collect())
}

/// Everything the vertex stage needs besides the object.
pub struct VertexContext<'a> {
    /// Clip from world, in f64: composed with each object's transform in double precision,
    /// so that a scene far from the origin (the camera's and the objects' translations both
    /// about 10⁵) does not lose the f32 precision of their difference (see `process`).
    pub clip_from_world: glam::DMat4,
    /// Window mapping.
    pub window: WindowMap,
    /// The viewer.
    pub viewer: Viewer,
    /// The scene's lights.
    pub lights: &'a [Light],
    /// Specular model.
    pub specular: SpecularModel,
    /// The frame's shadow maps, when it has them (Gouraud looks them up per vertex).
    pub shadows: Option<&'a super::shadow::ShadowMaps>,
}

/// The output of the vertex stage for one object.
pub struct VertexOutput {
    /// Clip from object space.
    pub clip_from_object: Mat4,
    /// Window positions.
    pub screen: Vec<ScreenVertex>,
    /// Outcodes.
    pub outcode: Vec<u8>,
    /// World positions and normals.
    pub attr: Vec<VertexAttr>,
}

/// Runs the vertex stage for one object.
pub fn process(ctx: &VertexContext, mesh: &Mesh, world_from_object: &crate::math::Transform) -> VertexOutput {
    let m = world_from_object.matrix();
    let nm = world_from_object.normal_matrix();
    // P V M in f64: V's translation (−R·eye) and M's cancel when camera and object are both
    // far from the origin; in f32 their rounding errors (|eye| · 2⁻²⁴) would move every vertex.
    let clip_from_object = (ctx.clip_from_world * m.as_dmat4()).as_mat4();
    let normals = mesh.normals.as_deref();
    let n = mesh.positions.len();
    let mut screen = vec![ScreenVertex::default(); n];
    let mut outcode = vec![0u8; n];
    let mut attr = vec![VertexAttr::default(); n];
    const CHUNK: usize = 4096;
    screen
        .par_chunks_mut(CHUNK)
        .zip(outcode.par_chunks_mut(CHUNK))
        .zip(attr.par_chunks_mut(CHUNK))
        .enumerate()
        .for_each(|(ci, ((s, o), a))| {
            let base = ci * CHUNK;
            for k in 0..s.len() {
                let p = mesh.positions[base + k];
                let clip = clip_from_object * p.extend(1.0);
                o[k] = super::clip::outcode(clip);
                if o[k] == 0 {
                    s[k] = ctx.window.to_screen(clip);
                }
                let on = normals.map_or(Vec3::Z, |ns| ns[base + k]);
                a[k] = VertexAttr { world: m.transform_point3(p), normal: (nm * on).normalize_or(Vec3::Z) };
            }
        });
    VertexOutput { clip_from_object, screen, outcode, attr }
}

/// Gouraud: illumination once per vertex, for the front side (normal n) and the back side
/// (normal −n, used by double-sided materials).
pub fn gouraud_colors(ctx: &VertexContext, mesh: &Mesh, material: &Material, verts: &[VertexAttr]) -> Vec<[Vec3; 2]> {
    let mut out = vec![[Vec3::ZERO; 2]; verts.len()];
    out.par_chunks_mut(4096).enumerate().for_each(|(ci, chunk)| {
        for (k, o) in chunk.iter_mut().enumerate() {
            let i = ci * 4096 + k;
            let vc = mesh.colors.as_ref().map_or(Vec3::ONE, |c| c[i]);
            let sm = SurfaceMaterial::new(material, vc);
            let p = verts[i].world;
            let to_eye = ctx.viewer.to_eye(p);
            let front = SurfacePoint { position: p, normal: verts[i].normal, to_eye };
            let back = SurfacePoint { normal: -verts[i].normal, ..front };
            let n = verts[i].normal;
            o[0] = illuminate(&front, &sm, ctx.lights, ctx.specular, ctx.shadows, || n);
            o[1] = if material.double_sided {
                illuminate(&back, &sm, ctx.lights, ctx.specular, ctx.shadows, || n)
            } else {
                o[0]
            };
        }
    });
    out
}
