//! Shading the visible samples of a tile, and resolving samples to pixels.
//!
//! Perspective-correct interpolation: screen-space barycentrics λᵢ (linear in x, y) are
//! turned into eye-space ones by λᵢ' = (λᵢ / wᵢ) / Σⱼ(λⱼ / wⱼ), because 1/w and a/w are
//! linear in screen space while an attribute a itself is not (notes: "Map values in screen
//! space to values in eye space and interpolate"). For clipped triangles the result is
//! composed with each clipped vertex's barycentrics in the original triangle.
//!
//! Then, by shading mode: flat takes the triangle's one colour, Gouraud interpolates the
//! vertex colours, Phong interpolates the normal and evaluates the illumination here.

use super::bin::{Item, CLIPPED_FLAG};
use super::tile::{SampleBuffer, BACK_FLAG, EMPTY};
use super::vertex::{surface_material, Draw, Viewer};
use super::zbuffer::{key_depth, DepthFormat};
use crate::film::NO_ID;
use crate::math::{Mat4, Vec3};
use crate::scene::Light;
use crate::shading::{illuminate, NoOcclusion, ShadingMode, SpecularModel, SurfacePoint};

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
    /// Whether any AOV beyond colour is wanted.
    pub want_aovs: bool,
}

/// The shaded result of one sample.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    /// Colour.
    pub color: Vec3,
    /// Window depth.
    pub depth: f32,
    /// Eye-space z.
    pub z_eye: f32,
    /// Distance from the eye.
    pub distance: f32,
    /// World normal.
    pub n_world: Vec3,
    /// Camera normal.
    pub n_camera: Vec3,
    /// Albedo.
    pub albedo: Vec3,
    /// Object id.
    pub object: u32,
    /// Material id.
    pub material: u32,
    /// Primitive id.
    pub primitive: u32,
}

impl Sample {
    /// A background sample.
    pub fn background(color: Vec3) -> Self {
        Self {
            color,
            depth: 1.0,
            z_eye: f32::NEG_INFINITY,
            distance: f32::INFINITY,
            n_world: Vec3::ZERO,
            n_camera: Vec3::ZERO,
            albedo: Vec3::ZERO,
            object: NO_ID,
            material: NO_ID,
            primitive: NO_ID,
        }
    }
}

impl ShadeContext<'_> {
    /// Shades sample `i` of `buf`.
    #[inline]
    pub fn shade(&self, buf: &SampleBuffer, i: usize) -> Sample {
        let item_idx = buf.item[i];
        if item_idx == EMPTY {
            return Sample::background(self.background);
        }
        let item = &self.items[item_idx as usize];
        let draw = &self.draws[item.draw as usize];
        let r = buf.tri[i];
        let back = r & BACK_FLAG != 0;
        let r = r & !BACK_FLAG;
        let (l1, l2) = (buf.l1[i], buf.l2[i]);
        let l0 = 1.0 - l1 - l2;

        // Perspective-correct barycentrics in the original triangle.
        let (local, b) = if r & CLIPPED_FLAG != 0 {
            let c = &item.clipped[(r & !CLIPPED_FLAG) as usize];
            let q = Vec3::new(l0 * c.v[0].inv_w, l1 * c.v[1].inv_w, l2 * c.v[2].inv_w);
            let q = q / (q.x + q.y + q.z);
            (c.parent, c.bary[0] * q.x + c.bary[1] * q.y + c.bary[2] * q.z)
        } else {
            let tri = draw.mesh.indices[(item.first_tri + r) as usize];
            let s = tri.map(|k| draw.screen[k as usize].inv_w);
            let q = Vec3::new(l0 * s[0], l1 * s[1], l2 * s[2]);
            (r, q / (q.x + q.y + q.z))
        };
        let prim = item.first_tri + local;
        let idx = draw.mesh.indices[prim as usize].map(|k| k as usize);
        let lerp3 = |a: &[Vec3]| a[idx[0]] * b.x + a[idx[1]] * b.y + a[idx[2]] * b.z;
        let p = lerp3(&draw.world_pos);
        let side = back as usize;
        let flip = back && draw.material.double_sided;

        let (color, normal) = match draw.mode {
            ShadingMode::Flat => {
                let [p0, p1, p2] = idx.map(|k| draw.world_pos[k]);
                let mut n = crate::math::vector::triangle_unit_normal(p0, p1, p2).unwrap_or(Vec3::Z);
                if !draw.front_ccw {
                    n = -n;
                }
                (item.flat[local as usize][side], if flip { -n } else { n })
            }
            ShadingMode::Gouraud => {
                let g = draw.gouraud.as_deref().unwrap_or(&[]);
                let c = if g.is_empty() {
                    Vec3::ZERO
                } else {
                    g[idx[0]][side] * b.x + g[idx[1]][side] * b.y + g[idx[2]][side] * b.z
                };
                let n = lerp3(&draw.world_normal).normalize_or(Vec3::Z);
                (c, if flip { -n } else { n })
            }
            ShadingMode::Phong => {
                let mut n = lerp3(&draw.world_normal).normalize_or(Vec3::Z);
                if flip {
                    n = -n;
                }
                let vc = draw.mesh.colors.as_deref().map_or(Vec3::ONE, lerp3);
                let sm = surface_material(draw.material, vc);
                let sp = SurfacePoint { position: p, normal: n, to_eye: self.viewer.to_eye(p) };
                (illuminate(&sp, &sm, self.lights, self.specular, &NoOcclusion), n)
            }
        };
        if !self.want_aovs {
            return Sample { color, ..Sample::background(Vec3::ZERO) };
        }
        let vc = draw.mesh.colors.as_deref().map_or(Vec3::ONE, lerp3);
        let p_eye = self.camera_from_world.transform_point3(p);
        Sample {
            color,
            depth: key_depth(self.format, buf.depth[i]),
            z_eye: p_eye.z,
            distance: p_eye.length(),
            n_world: normal,
            n_camera: self.camera_from_world.transform_vector3(normal).normalize_or(Vec3::ZERO),
            albedo: draw.material.diffuse * vc,
            object: draw.object,
            material: draw.material_id,
            primitive: prim,
        }
    }
}
