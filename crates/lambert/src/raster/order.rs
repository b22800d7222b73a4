//! The drawing order of the painter's algorithm and of BSP traversal, as a sequence of
//! triangles and triangle fragments for the triangle stage ([`super::bin`]), and the
//! diagnosis of views the painter's algorithm cannot draw.

use super::bin::SeqPrim;
use super::vertex::Draw;
use super::visibility;
use crate::camera::Camera;
use crate::math::Vec3;
use crate::scene::{Geometry, Scene};
use crate::settings::{RenderSettings, Visibility};
use crate::{Error, Result};

/// The scene's triangles in world space, in submission order (objects, then triangles),
/// as the rasterizer draws them (shapes tessellated).
fn world_triangles(scene: &Scene) -> (Vec<[Vec3; 3]>, Vec<(u32, u32)>) {
    let (mut tris, mut sources) = (Vec::new(), Vec::new());
    for (i, o) in scene.objects.iter().enumerate() {
        let tess;
        let mesh = match &o.geometry {
            Geometry::Mesh(id) => &scene.meshes[*id as usize],
            Geometry::Shape(sh) => {
                tess = sh.tessellate();
                &tess
            }
        };
        let m = o.world_from_object.matrix();
        for (t, idx) in mesh.indices.iter().enumerate() {
            tris.push(idx.map(|k| m.transform_point3(mesh.positions[k as usize])));
            sources.push((i as u32, t as u32));
        }
    }
    (tris, sources)
}

/// A BSP tree over a scene's triangles, built once and reusable for any viewpoint.
pub struct SceneBsp {
    /// The tree.
    pub tree: visibility::bsp::BspTree,
    /// (object, triangle) of each input triangle, by the tree's `Fragment::source`.
    pub sources: Vec<(u32, u32)>,
    /// Build time.
    pub build_ms: f64,
}

impl SceneBsp {
    /// Builds the tree with the settings' partition choice, candidates and seed.
    pub fn build(scene: &Scene, settings: &RenderSettings) -> Self {
        let t0 = std::time::Instant::now();
        let (tris, sources) = world_triangles(scene);
        let bs = visibility::bsp::BspSettings {
            choice: settings.bsp_partition,
            candidates: settings.bsp_candidates,
            seed: settings.seed,
        };
        let tree = visibility::bsp::BspTree::build(&tris, &bs);
        Self { tree, sources, build_ms: t0.elapsed().as_secs_f64() * 1e3 }
    }
}

/// The painter's-algorithm diagnosis of a view: which triangles cannot be ordered by depth
/// (cyclic overlap, interpenetration), for the camera's view at `aspect`.
pub fn painter_report(scene: &Scene, camera: &Camera, aspect: f32) -> visibility::painter::OverlapReport {
    let (tris, _) = world_triangles(scene);
    let v = camera.camera_from_world().matrix();
    let p = camera.clip_from_camera(aspect);
    let (mut eye, mut screen, mut index) = (Vec::new(), Vec::new(), Vec::new());
    for (i, t) in tris.iter().enumerate() {
        let e = t.map(|q| v.transform_point3(q));
        let c = e.map(|q| p * q.extend(1.0));
        if c.iter().all(|c| c.w > 0.0) {
            eye.push(e);
            screen.push(c.map(|c| crate::math::Vec2::new(c.x / c.w, c.y / c.w)));
            index.push(i as u32);
        }
    }
    let viewer = if camera.projection.is_perspective() {
        visibility::painter::Viewer::Perspective
    } else {
        visibility::painter::Viewer::Orthographic
    };
    let mut r = visibility::painter::detect_overlaps_for(&eye, &screen, viewer);
    // Back to the scene's triangle numbering.
    for (a, b) in r.undecidable_pairs.iter_mut().chain(r.interpenetrating_pairs.iter_mut()) {
        (*a, *b) = (index[*a as usize], index[*b as usize]);
    }
    for c in &mut r.cycles {
        for t in c.iter_mut() {
            *t = index[*t as usize];
        }
    }
    r
}

/// The drawing order for the settings' visibility method: `None` for the z-buffer
/// (submission order), the triangles farthest first for the painter's algorithm, the
/// fragments back to front for BSP. Statistics and warnings go to `stats` and `log`.
///
/// # Errors
/// BSP visibility without a tree.
#[allow(clippy::too_many_arguments)]
pub fn sequence(
    scene: &Scene,
    settings: &RenderSettings,
    camera: &Camera,
    aspect: f32,
    draws: &[Draw],
    bsp: Option<&SceneBsp>,
    stats: &mut Vec<(String, f64)>,
    log: &mut Vec<String>,
) -> Result<Option<Vec<SeqPrim>>> {
    Ok(match settings.visibility {
        Visibility::ZBuffer => None,
        Visibility::Painter => {
            // Eye-space depth d = −z_eye of every vertex, then the triangles farthest first.
            let v = camera.camera_from_world().matrix();
            let mut depths = Vec::new();
            let mut prims = Vec::new();
            for (d, draw) in draws.iter().enumerate() {
                let dv: Vec<f32> = draw.attr.iter().map(|a| -v.transform_point3(a.world).z).collect();
                for (t, idx) in draw.mesh.indices.iter().enumerate() {
                    depths.push(idx.map(|k| dv[k as usize]));
                    prims.push(SeqPrim { draw: d as u32, tri: t as u32, bary: None });
                }
            }
            let order = visibility::painter::painter_order(&depths, settings.painter_key);
            if settings.painter_check {
                let report = painter_report(scene, camera, aspect);
                stats.push(("painter undecidable pairs".into(), report.undecidable_pairs.len() as f64));
                stats.push(("painter interpenetrating pairs".into(), report.interpenetrating_pairs.len() as f64));
                stats.push(("painter cycles".into(), report.cycles.len() as f64));
                if !report.is_orderable() {
                    log.push(format!(
                        "painter's algorithm: this view cannot be drawn correctly in depth order: {report}"
                    ));
                }
            }
            Some(order.into_iter().map(|i| prims[i as usize]).collect())
        }
        Visibility::Bsp => {
            let bsp = bsp.ok_or_else(|| Error::invalid("visibility", "BSP visibility needs the scene's BspTree"))?;
            let st = bsp.tree.stats();
            for (k, val) in [
                ("bsp build ms", bsp.build_ms),
                ("bsp nodes", st.nodes as f64),
                ("bsp depth", st.depth as f64),
                ("bsp splits", st.splits as f64),
                ("bsp fragments", st.fragments as f64),
            ] {
                stats.push((k.into(), val));
            }
            // The viewpoint; an orthographic camera views from infinitely far back.
            let eye =
                if camera.projection.is_perspective() { camera.eye() } else { camera.eye() - camera.forward() * 1e7 };
            let mut seq = Vec::new();
            bsp.tree.visit_back_to_front(eye, |f| {
                let (d, t) = bsp.sources[f.source as usize];
                let whole = f.bary.len() == 3 && f.bary[0] == Vec3::X && f.bary[1] == Vec3::Y && f.bary[2] == Vec3::Z;
                if whole {
                    seq.push(SeqPrim { draw: d, tri: t, bary: None });
                } else {
                    for k in 1..f.bary.len().saturating_sub(1) {
                        seq.push(SeqPrim { draw: d, tri: t, bary: Some([f.bary[0], f.bary[k], f.bary[k + 1]]) });
                    }
                }
            });
            Some(seq)
        }
    })
}
