//! The prepared scene: a scene plus everything the renderers build from it once and reuse
//! for every later render, camera and setting that does not change it — the ray tracer's
//! acceleration structures, the rasterizer's tessellations and normals, the BSP tree and
//! the textures' MIP pyramids and summed-area tables. Shadow maps are rendered with each
//! frame: a directional light's map is fitted to the view.
//!
//! A [`Prepared`] owns its scene behind an [`Arc`], so it can be kept (in a Python object,
//! across the frames of an animation) without borrowing anything. Each structure is built on
//! the first render that needs it; a later render with another acceleration-structure kind
//! or BSP setting replaces it. The statistics of every render say what it built
//! ([`Stat::AccelBuilds`], [`Stat::BspBuilds`], [`Stat::RasterMeshBuilds`]), so reuse can be
//! checked.

use crate::camera::Camera;
use crate::raster::visibility::painter::OverlapReport;
use crate::raster::visibility::BspSettings;
use crate::raster::{RasterScene, SceneBsp};
use crate::scene::Scene;
use crate::shading::SceneTextures;
use crate::stats::{RenderStats, Stat};
use crate::trace::{TraceScene, TraceSettings};
use crate::Result;
use std::sync::{Arc, Mutex, OnceLock};

/// A validated scene and the structures built from it, shared by every render of it.
pub struct Prepared {
    scene: Arc<Scene>,
    /// Where the renderers' origin lies in the scene ([`crate::scene::render_origin`]).
    origin: crate::math::Vec3,
    /// The scene the renderers see: `scene` itself, or moved by `-origin` when it lies far
    /// from the origin (so f32 is as precise there as at home).
    render: Arc<Scene>,
    raster: OnceLock<Arc<RasterScene>>,
    trace: Mutex<Option<Built<(crate::trace::accel::AccelKind, crate::trace::bounds::BoundingVolumeKind), TraceScene>>>,
    bsp: Mutex<Option<Built<(BspSettings, u32), SceneBsp>>>,
    /// The textures with their MIP pyramids and summed-area tables (built when a render's
    /// filter first needs them).
    textures: SceneTextures,
}

/// A structure built for a key of settings.
struct Built<K, T> {
    key: K,
    value: Arc<T>,
}

impl Prepared {
    /// Validates `scene` and wraps it; nothing is built until a render needs it.
    ///
    /// # Errors
    /// [`Scene::validate`]'s errors.
    pub fn new(scene: Scene) -> Result<Self> {
        Self::shared(Arc::new(scene))
    }

    /// [`Prepared::new`] for a scene shared with others.
    ///
    /// # Errors
    /// [`Scene::validate`]'s errors.
    pub fn shared(scene: Arc<Scene>) -> Result<Self> {
        scene.validate()?;
        // Displacement mapping changes the geometry both renderers see (not the scene's).
        let displaced = match crate::scene::displacement::displaced(&scene)? {
            Some(d) => {
                // (A huge displacement_scale can move vertices to where nothing is finite.)
                d.validate()?;
                Arc::new(d)
            }
            None => scene.clone(),
        };
        // Normal maps need tangent frames: MikkTSpace where the meshes have none.
        let displaced = match crate::scene::tangents::with_tangents(&displaced) {
            Some(t) => Arc::new(t),
            None => displaced,
        };
        let origin = crate::scene::render_origin(&displaced);
        let render = if origin == crate::math::Vec3::ZERO { displaced } else { Arc::new(displaced.recentred(origin)) };
        let textures = SceneTextures::new(&render.textures);
        Ok(Self {
            scene,
            origin,
            render,
            raster: OnceLock::new(),
            trace: Mutex::new(None),
            bsp: Mutex::new(None),
            textures,
        })
    }

    /// `camera` as the renderers see it: moved with the scene ([`Prepared::shared`] moves a
    /// scene far from the origin next to it).
    pub(crate) fn view(&self, camera: &Camera) -> Camera {
        if self.origin == crate::math::Vec3::ZERO {
            return camera.clone();
        }
        Camera { world_from_camera: crate::scene::moved(camera.world_from_camera, -self.origin), ..camera.clone() }
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The textures, with what `filter` needs built (the count goes to
    /// [`Stat::TextureBuilds`], the bytes to [`Stat::TextureBytes`]).
    pub(crate) fn textures(&self, filter: crate::texture::TextureFilter, stats: &mut RenderStats) -> &SceneTextures {
        let built = self.textures.prepare(filter);
        stats.set(Stat::TextureBuilds, built as f64);
        let (own, extra) = self.textures.memory_bytes();
        stats.set(Stat::TextureBytes, (own + extra) as f64);
        &self.textures
    }

    /// The rasterizer's meshes, built on first use.
    pub(crate) fn raster(&self, stats: &mut RenderStats) -> Arc<RasterScene> {
        let mut made = 0;
        let r = self.raster.get_or_init(|| {
            let r = RasterScene::build(self.render.clone());
            made = r.meshes_made();
            Arc::new(r)
        });
        stats.set(Stat::RasterMeshBuilds, made as f64);
        r.clone()
    }

    /// The ray tracer's scene for `settings`' structure kinds, built on first use (or when
    /// the kinds changed since the last build).
    pub(crate) fn trace(&self, settings: &TraceSettings, stats: &mut RenderStats) -> Arc<TraceScene> {
        let key = (settings.accel, settings.bounding_volume);
        let mut slot = self.trace.lock().unwrap_or_else(|e| e.into_inner());
        let clock = std::time::Instant::now();
        let built = match slot.as_ref().filter(|b| b.key == key) {
            Some(b) => {
                stats.set(Stat::AccelBuilds, 0.0);
                b.value.clone()
            }
            None => {
                let ts = Arc::new(TraceScene::build(self.render.clone(), key.0, key.1));
                *slot = Some(Built { key, value: ts.clone() });
                stats.set(Stat::AccelBuilds, 1.0);
                ts
            }
        };
        stats.set(Stat::AccelBuildMs, clock.elapsed().as_secs_f64() * 1e3);
        stats.set(Stat::AccelBytes, built.memory_bytes() as f64);
        built
    }

    /// The BSP tree for `settings` over the rasterizer's meshes `raster` (from
    /// [`Prepared::raster`]), built on first use (or when the settings or the growth limit
    /// `max_growth` changed).
    ///
    /// # Errors
    /// A tree that would hold more than `max_growth` fragments per triangle.
    pub(crate) fn bsp(
        &self,
        raster: &RasterScene,
        settings: &BspSettings,
        max_growth: u32,
        stats: &mut RenderStats,
    ) -> Result<Arc<SceneBsp>> {
        let key = (*settings, max_growth);
        let mut slot = self.bsp.lock().unwrap_or_else(|e| e.into_inner());
        let built = match slot.as_ref().filter(|b| b.key == key) {
            Some(b) => {
                stats.set(Stat::BspBuilds, 0.0);
                stats.set(Stat::BspBuildMs, 0.0);
                b.value.clone()
            }
            None => {
                let tree = Arc::new(SceneBsp::build(raster, settings, max_growth)?);
                *slot = Some(Built { key, value: tree.clone() });
                stats.set(Stat::BspBuilds, 1.0);
                stats.set(Stat::BspBuildMs, tree.build_ms);
                tree
            }
        };
        Ok(built)
    }

    /// The painter's-algorithm diagnosis of the view through `camera` at `aspect` (width
    /// over height): which triangles cannot be ordered by depth (cyclic overlap,
    /// interpenetration).
    pub fn painter_report(&self, camera: &Camera, aspect: f32) -> OverlapReport {
        crate::raster::painter_report(&self.raster(&mut RenderStats::default()), &self.view(camera), aspect)
    }
}

impl std::fmt::Debug for Prepared {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Prepared").field("objects", &self.scene.objects.len()).finish_non_exhaustive()
    }
}
