//! A surface hit as the Monte Carlo walks see it (the path tracer's and the light tracer's):
//! the textured material there, and the BSDF with its normals facing the arriving ray and the
//! indices of refraction on both sides from the media stack.

use super::whitted::Media;
use crate::geometry::Ray;
use crate::math::Vec3;
use crate::scene::Scene;
use crate::shading::bsdf::Bsdf;
use crate::shading::{ShadingSettings, SurfaceMaterial, TexPoint, Texturing};
use crate::trace::hit::{Hit, RayDifferential};
use crate::trace::render::{lit_normal, tex_point};

/// The material at a hit, textured, and the hit's texture position (`None` when the material
/// reads no texture).
pub(crate) struct SurfaceAt {
    pub material: SurfaceMaterial,
    pub at: Option<TexPoint>,
}

/// The textured material at `h`, reached along `ray` whose change per pixel is `rd`.
#[inline]
pub(crate) fn material_at(scene: &Scene, texturing: &Texturing, h: &Hit, ray: &Ray, rd: &RayDifferential) -> SurfaceAt {
    let material = &scene.materials[h.material as usize];
    let at = Texturing::reads(material).then(|| tex_point(scene, h, ray, rd));
    let surface = match &at {
        Some(at) => texturing.surface(material, h.vertex_color, at),
        None => SurfaceMaterial::new(material, h.vertex_color),
    };
    SurfaceAt { material: surface, at }
}

/// The BSDF at a hit and what the walks need beside it.
pub(crate) struct BsdfAt {
    pub bsdf: Bsdf,
    /// The shading normal, on the side the ray arrived from.
    pub n: Vec3,
    /// The geometric normal, on that side.
    pub ng: Vec3,
    /// The media stack after leaving the object, when the ray arrived at its back (on the
    /// front, the stack after entering is made only when a refraction takes it:
    /// [`BsdfAt::through`]).
    left: Option<Media>,
}

impl BsdfAt {
    /// The media stack beyond the surface of `h` for a ray that refracts through it.
    #[inline]
    pub(crate) fn through(&self, media: &Media, h: &Hit, ior: f32) -> Media {
        self.left.unwrap_or_else(|| media.entered(h.object, ior))
    }
}

/// The BSDF at `h` of the material `surface` (at texture position `surface.at`), for a ray
/// `ray` travelling in `media`: normals facing the ray (the shading normal bent to the
/// geometric side where it falls behind), indices of refraction from the media stack.
#[inline]
pub(crate) fn bsdf_at(
    scene: &Scene,
    texturing: &Texturing,
    shading: &ShadingSettings,
    h: &Hit,
    ray: &Ray,
    surface: &SurfaceAt,
    media: &Media,
) -> BsdfAt {
    let material = &scene.materials[h.material as usize];
    let back = h.is_back_face(ray.dir);
    let n = lit_normal(scene, texturing, shading.mode, h, ray, surface.at.as_ref());
    let ng = if back { -h.geometric_normal } else { h.geometric_normal };
    let n = if n.dot(ng) < 0.0 { ng } else { n };
    let (n1, n2, left) = if back {
        let (entry, rest) = media.left(h.object);
        (entry.unwrap_or(material.ior), rest.current(), Some(rest))
    } else {
        (media.current(), material.ior, None)
    };
    let bsdf = Bsdf::new(
        &surface.material,
        shading.specular,
        (material.reflectivity, material.transparency, material.transmission),
        n,
        ng,
        (n1, n2),
    );
    BsdfAt { bsdf, n, ng, left }
}
