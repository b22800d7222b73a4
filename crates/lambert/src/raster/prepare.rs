//! What the rasterizer prepares once per scene and reuses for every frame: a triangle mesh
//! for every object (analytic shapes tessellated, normals computed for meshes without them).

use crate::geometry::Mesh;
use crate::scene::{Geometry, Scene};
use rayon::prelude::*;
use std::sync::Arc;

/// A scene as the rasterizer draws it.
pub(crate) struct RasterScene {
    scene: Arc<Scene>,
    /// Per object: the mesh the rasterizer made for it (a tessellated shape, or a copy of a
    /// mesh with computed normals), or `None` to draw the scene's mesh as it is.
    made: Vec<Option<Arc<Mesh>>>,
    /// Distinct meshes made: one per shape, one per mesh completed with normals.
    made_count: usize,
    /// Spot and point lights' shadow maps, kept across frames (they do not depend on the
    /// camera).
    shadow_cache: super::shadow::MapCache,
    /// The lights the rasterizer draws with: the scene's, with each area light replaced by
    /// its delta stand-in ([`crate::lighting::Lights::stand_in`]).
    lights: Vec<crate::scene::Light>,
    /// Per object: whether it is an area light (its stand-in sits inside or on it, so it
    /// casts no shadow map).
    emits: Vec<bool>,
}

impl RasterScene {
    /// Tessellates the shapes and computes missing normals (in parallel; one mesh without
    /// normals shared by many objects is completed once).
    pub(crate) fn build(scene: Arc<Scene>) -> Self {
        let completed: Vec<Option<Arc<Mesh>>> = scene
            .meshes
            .par_iter()
            .map(|m| {
                m.normals.is_none().then(|| {
                    let mut m = m.clone();
                    m.compute_normals();
                    Arc::new(m)
                })
            })
            .collect();
        let shapes = scene.objects.iter().filter(|o| matches!(o.geometry, Geometry::Shape(_))).count();
        let made_count = shapes + completed.iter().flatten().count();
        let made = scene
            .objects
            .par_iter()
            .map(|o| match &o.geometry {
                Geometry::Shape(s) => Some(Arc::new(s.tessellate())),
                Geometry::Mesh(id) => completed[*id as usize].clone(),
            })
            .collect();
        let area = crate::lighting::Lights::new(&scene);
        let mut emits = vec![false; scene.objects.len()];
        let mut k = 0;
        let lights = scene
            .lights
            .iter()
            .filter_map(|l| match *l {
                crate::scene::Light::Area { object } => {
                    // (`Lights` keeps the scene's order and skips repeated objects.)
                    let i = area.areas.iter().skip(k).position(|a| a.object == object)? + k;
                    k = i + 1;
                    emits[object as usize] = true;
                    Some(area.stand_in(i))
                }
                _ => Some(l.clone()),
            })
            .collect();
        Self { scene, made, made_count, shadow_cache: Default::default(), lights, emits }
    }

    /// The lights the rasterizer draws with (area lights by their stand-ins).
    pub(crate) fn lights(&self) -> &[crate::scene::Light] {
        &self.lights
    }

    /// Whether object `i` is an area light.
    pub(crate) fn emits(&self, i: usize) -> bool {
        self.emits[i]
    }

    /// The scene.
    pub(crate) fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The triangle mesh of object `i`.
    pub(crate) fn mesh(&self, i: usize) -> &Mesh {
        match (&self.made[i], &self.scene.objects[i].geometry) {
            (Some(m), _) => m,
            (None, Geometry::Mesh(id)) => &self.scene.meshes[*id as usize],
            (None, Geometry::Shape(_)) => unreachable!("shapes are always tessellated"),
        }
    }

    /// The view-independent shadow maps kept for this scene.
    pub(crate) fn shadow_cache(&self) -> &super::shadow::MapCache {
        &self.shadow_cache
    }

    /// How many meshes this preparation made (tessellations and normal completions; a mesh
    /// shared by many objects is completed once).
    pub(crate) fn meshes_made(&self) -> usize {
        self.made_count
    }
}
