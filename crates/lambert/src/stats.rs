//! What a render measured and counted, typed: every statistic is a [`Stat`], so a renamed
//! statistic is a compile error in every test that reads it, never a lookup that silently
//! finds nothing.

use crate::names::named_enum;

named_enum! {
    /// One measured quantity of a render. The name is what `lambert render --stats` prints.
    pub enum Stat: "statistic" {
        /// Rasterizer: shadow-map depth renders.
        ShadowMapMs = "shadow map ms",
        /// Rasterizer: texels of the frame's shadow maps.
        ShadowMapTexels = "shadow map texels",
        /// Rasterizer: lights whose shadow maps an earlier frame rendered (spot and point
        /// lights' maps are kept by the prepared scene).
        ShadowMapsReused = "shadow maps reused",
        /// Rasterizer: vertex stage time.
        VertexMs = "vertex ms",
        /// Rasterizer: painter sort or BSP traversal time.
        DrawingOrderMs = "drawing order ms",
        /// Rasterizer: clipping, culling, triangle setup and binning time.
        BinningMs = "triangle setup and binning ms",
        /// Rasterizer: triangles submitted (all objects).
        TrianglesSubmitted = "triangles submitted",
        /// Rasterizer: triangle–tile pairs binned.
        TileBins = "triangle-tile pairs binned",
        /// Rasterizer: triangles made by clipping.
        TrianglesClipped = "triangles made by clipping",
        /// Rasterizer: scan conversion, depth test and shading time.
        RasterShadeMs = "raster and shade ms",
        /// Both renderers: assembling the film.
        FilmMs = "film ms",
        /// Painter's algorithm: triangle pairs whose order cannot be decided.
        PainterUndecidable = "painter undecidable pairs",
        /// Painter's algorithm: interpenetrating triangle pairs.
        PainterInterpenetrating = "painter interpenetrating pairs",
        /// Painter's algorithm: cycles of overlapping triangles.
        PainterCycles = "painter cycles",
        /// BSP trees built for this render (0 when the prepared scene had one).
        BspBuilds = "bsp trees built",
        /// Time to build the BSP tree (the build this render reused, if it built none).
        BspBuildMs = "bsp build ms",
        /// BSP tree nodes.
        BspNodes = "bsp nodes",
        /// BSP tree depth.
        BspDepth = "bsp depth",
        /// Polygons split by BSP planes.
        BspSplits = "bsp splits",
        /// BSP fragments (polygons after splitting).
        BspFragments = "bsp fragments",
        /// Rasterizer: meshes tessellated or given normals for this render (0 when the
        /// prepared scene had them).
        RasterMeshBuilds = "raster meshes prepared",
        /// Both renderers: MIP pyramids and summed-area tables built for this render (0 when
        /// the prepared scene had what the texture filter needs).
        TextureBuilds = "texture filter structures built",
        /// Both renderers: bytes of texels, MIP levels and summed-area tables.
        TextureBytes = "texture bytes",
        /// Ray tracer: acceleration structures built for this render (0 when the prepared
        /// scene had them).
        AccelBuilds = "acceleration structures built",
        /// Ray tracer: time to build the acceleration structures (the build this render
        /// reused, if it built none).
        AccelBuildMs = "acceleration build ms",
        /// Ray tracer: bytes of all acceleration structures.
        AccelBytes = "acceleration bytes",
        /// Ray tracer: tracing and shading time.
        TraceShadeMs = "trace and shade ms",
        /// Ray tracer: the samples every pixel took (`spp`, or the count a render with a
        /// `time_limit` reached).
        SamplesPerPixel = "samples per pixel",
        /// Ray tracer: accelerator nodes (grid cells) visited.
        NodesVisited = "accelerator nodes visited",
        /// Ray tracer: primitive intersection tests.
        PrimitiveTests = "primitive tests",
        /// Ray tracer: object intersection tests.
        ObjectTests = "object tests",
        /// Ray tracer: bounding-volume tests.
        VolumeTests = "bounding-volume tests",
        /// Ray tracer: object tests saved by bounding volumes.
        VolumeRejects = "object tests saved by bounding volumes",
        /// Light tracer: paths traced from the lights.
        LightPaths = "light paths",
        /// Light tracer: the fraction of light paths with a vertex the eye sees.
        LightPathsSeen = "light paths seen by the eye",
        /// Light tracer: surface vertices of the light paths.
        LightPathVertices = "light path vertices",
        /// Light tracer: vertices joined to the eye (seen, inside the image).
        EyeConnections = "eye connections",
        /// Light tracer: the expected number of times a light path traced forward without
        /// connections enters the lens (per path; 0 for a pinhole camera): the notes' "not
        /// many make it to eyepoint".
        LensHits = "light paths entering the lens",
    }
}

/// The statistics of one render, in pipeline order.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RenderStats {
    entries: Vec<(Stat, f64)>,
}

impl RenderStats {
    /// Records `value` for `stat` (replacing an earlier value of it).
    pub fn set(&mut self, stat: Stat, value: f64) {
        match self.entries.iter_mut().find(|(s, _)| *s == stat) {
            Some(e) => e.1 = value,
            None => self.entries.push((stat, value)),
        }
    }

    /// The value of `stat`, if this render measured it.
    pub fn get(&self, stat: Stat) -> Option<f64> {
        self.entries.iter().find(|(s, _)| *s == stat).map(|(_, v)| *v)
    }

    /// Records every statistic of `other` (its values win).
    pub fn extend(&mut self, other: &RenderStats) {
        for (s, v) in other.iter() {
            self.set(s, v);
        }
    }

    /// Every recorded statistic, in the order recorded.
    pub fn iter(&self) -> impl Iterator<Item = (Stat, f64)> + '_ {
        self.entries.iter().copied()
    }
}

/// A stopwatch that records the time since its last lap as a statistic.
pub(crate) struct Laps {
    clock: std::time::Instant,
}

impl Laps {
    pub(crate) fn start() -> Self {
        Self { clock: std::time::Instant::now() }
    }

    /// Records the milliseconds since the last lap as `stat` and starts the next lap.
    pub(crate) fn lap(&mut self, stats: &mut RenderStats, stat: Stat) {
        stats.set(stat, self.clock.elapsed().as_secs_f64() * 1e3);
        self.clock = std::time::Instant::now();
    }
}
