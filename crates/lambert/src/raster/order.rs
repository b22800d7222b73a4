//! The drawing order of the painter's algorithm and of BSP traversal, as a sequence of
//! triangles and triangle fragments for the triangle stage ([`super::bin`]), and the
//! diagnosis of views the painter's algorithm cannot draw.

use super::bin::SeqPrim;
use super::prepare::RasterScene;
use super::vertex::Draw;
use super::visibility;
use super::visibility::bsp::BspSettings;
use super::visibility::Visibility;
use crate::camera::Camera;
use crate::math::Vec3;
use crate::stats::{RenderStats, Stat};
use crate::{Error, Result};

/// The scene's triangles in world space, in submission order (objects, then triangles),
/// as the rasterizer draws them (shapes tessellated).
fn world_triangles(prepared: &RasterScene) -> (Vec<[Vec3; 3]>, Vec<(u32, u32)>) {
    let (mut tris, mut sources) = (Vec::new(), Vec::new());
    for (i, o) in prepared.scene().objects.iter().enumerate() {
        let mesh = prepared.mesh(i);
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
    /// Builds the tree with the settings' partition choice, candidates and seed, holding at
    /// most `max_growth` fragments per triangle.
    ///
    /// # Errors
    /// A tree that would grow past the limit, naming `bsp_max_growth`.
    pub(crate) fn build(prepared: &RasterScene, settings: &BspSettings, max_growth: u32) -> Result<Self> {
        let t0 = std::time::Instant::now();
        let (tris, sources) = world_triangles(prepared);
        let tree = visibility::bsp::BspTree::build_bounded(&tris, settings, max_growth).map_err(|e| {
            Error::invalid(
                "bsp_max_growth",
                format!(
                    "{e}; raise bsp_max_growth (at most {}) or use visibility = \"zbuffer\"",
                    visibility::bsp::MAX_GROWTH
                ),
            )
        })?;
        Ok(Self { tree, sources, build_ms: t0.elapsed().as_secs_f64() * 1e3 })
    }
}

/// The painter's-algorithm diagnosis of a view: which triangles cannot be ordered by depth
/// (cyclic overlap, interpenetration), for the camera's view at `aspect`.
pub(crate) fn painter_report(
    prepared: &RasterScene,
    camera: &Camera,
    aspect: f32,
) -> visibility::painter::OverlapReport {
    let (tris, _) = world_triangles(prepared);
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
pub(crate) fn sequence(
    prepared: &RasterScene,
    visibility: &Visibility,
    camera: &Camera,
    aspect: f32,
    draws: &[Draw],
    bsp: Option<&SceneBsp>,
    stats: &mut RenderStats,
    log: &mut Vec<String>,
) -> Result<Option<Vec<SeqPrim>>> {
    Ok(match visibility {
        Visibility::ZBuffer => None,
        Visibility::Painter(painter) => {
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
            let order = super::visibility::painter::painter_order(&depths, painter.key);
            if painter.check {
                let report = painter_report(prepared, camera, aspect);
                stats.set(Stat::PainterUndecidable, report.undecidable_pairs.len() as f64);
                stats.set(Stat::PainterInterpenetrating, report.interpenetrating_pairs.len() as f64);
                stats.set(Stat::PainterCycles, report.cycles.len() as f64);
                if !report.is_orderable() {
                    log.push(format!(
                        "painter's algorithm: this view cannot be drawn correctly in depth order: {report}"
                    ));
                }
            }
            Some(order.into_iter().map(|i| prims[i as usize]).collect())
        }
        Visibility::Bsp(_) => {
            let bsp = bsp.ok_or_else(|| Error::invalid("visibility", "BSP visibility needs the scene's BspTree"))?;
            let st = bsp.tree.stats();
            for (k, val) in [
                (Stat::BspNodes, st.nodes as f64),
                (Stat::BspDepth, st.depth as f64),
                (Stat::BspSplits, st.splits as f64),
                (Stat::BspFragments, st.fragments as f64),
            ] {
                stats.set(k, val);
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
