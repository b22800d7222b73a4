//! The film: what a render produces. Linear float colour plus the requested AOVs.

use crate::image::Image;
use crate::math::Vec3;
use crate::names::named_enum;
use crate::stats::RenderStats;

named_enum! {
    /// An output besides colour (an arbitrary output variable; setting `aovs`).
    pub enum Aov: "AOV" {
        /// The z-buffer value: window depth z_w = (z_ndc + 1)/2 ∈ [0, 1]; background 1.
        Depth = "depth",
        /// Eye-space z (negative in front of the camera); background −∞.
        ZEye = "z_eye",
        /// Euclidean distance from the eye (the ray tracer's hit distance t for unit rays);
        /// background +∞.
        Distance = "distance",
        /// Unit shading normal, world space; background (0, 0, 0).
        NormalWorld = "normal_world",
        /// Unit shading normal, camera space; background (0, 0, 0).
        NormalCamera = "normal_camera",
        /// Diffuse reflectance after textures and vertex colours; background (0, 0, 0).
        Albedo = "albedo",
        /// Index of the object in the scene; background u32::MAX.
        ObjectId = "object_id",
        /// Index of the material; background u32::MAX.
        MaterialId = "material_id",
        /// Index of the triangle within its object; background u32::MAX.
        PrimitiveId = "primitive_id",
        /// How many times the pixel was painted (fragment writes averaged over its samples):
        /// the wasted work of the painter's algorithm; background 0.
        Overdraw = "overdraw",
        /// The eye-space size of one depth-buffer step at the pixel's depth (for the depth
        /// format in use): small near the near plane, large far away; background +∞.
        DepthPrecision = "depth_precision",
        /// Ray tracer: accelerator node (or grid cell) visits plus primitive tests of the
        /// pixel's primary rays, summed over its samples (a heat map of traversal cost); 0 for
        /// the rasterizer.
        TraversalCost = "traversal_cost",
        /// The MIP level of the pixel's first colour texture (diffuse, specular, emission):
        /// the notes' λ = log₂ m, 0 where the texture is magnified; −∞ where no texture is
        /// seen (black in the heat map written next to a PNG).
        MipLevel = "mip_level",
        /// The number of samples the pixel averages (`spp`, or the count a time-limited
        /// render reached); background 0 is never seen (every pixel is sampled).
        SampleCount = "sample_count",
        /// Ray tracer: the variance of the pixel's colour estimate per RGB channel, s²/n
        /// (the unbiased sample variance of the samples' weighted colours over their count,
        /// see `trace::pixels`); 0 with fewer than 2 samples, and 0 from the rasterizer
        /// (which does not estimate it).
        Variance = "variance",
    }
}

impl Aov {
    /// Whether this AOV is a diagnostic that gets a false-colour heat map next to a PNG
    /// output, and whether that map is on a log scale.
    pub fn heat_map(self) -> Option<HeatScale> {
        match self {
            Aov::Overdraw | Aov::TraversalCost | Aov::MipLevel | Aov::SampleCount => Some(HeatScale::Linear),
            Aov::DepthPrecision => Some(HeatScale::Log),
            Aov::Depth
            | Aov::ZEye
            | Aov::Distance
            | Aov::NormalWorld
            | Aov::NormalCamera
            | Aov::Albedo
            | Aov::ObjectId
            | Aov::MaterialId
            | Aov::PrimitiveId
            | Aov::Variance => None,
        }
    }
}

/// The scale of a heat map.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HeatScale {
    /// Values mapped linearly from 0 to the maximum.
    Linear,
    /// Values mapped by their logarithm between the minimum and maximum.
    Log,
}

/// What a render produces: the image size, the part of it to render, and the extra outputs
/// (keys `width`, `height`, `crop`, `aovs`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FilmSettings {
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// Render only this window of the image (the film is the window's size); `None`: all
    /// of it.
    pub crop: Option<Crop>,
    /// Extra outputs, in output order.
    pub aovs: Vec<Aov>,
}

/// A window of the image, in pixels from its top-left corner (key `crop`,
/// `[x, y, width, height]`).
///
/// A cropped render is the window of the whole image's render, bit for bit, colour and
/// every AOV: the camera, the sample positions and the random numbers are those of the
/// whole image, and the renderers work through the same tiles (every tile the window
/// touches, whole, keeping only the window's pixels). So a big image can be rendered in
/// pieces, on one machine or many, and pasted together ([`Film::paste`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Crop {
    /// Left column.
    pub x: u32,
    /// Top row.
    pub y: u32,
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
}

impl Crop {
    /// One past the right column.
    pub fn x1(&self) -> u32 {
        self.x + self.width
    }

    /// One past the bottom row.
    pub fn y1(&self) -> u32 {
        self.y + self.height
    }

    /// Whether `(x, y)` lies in the window.
    pub fn contains(&self, x: u32, y: u32) -> bool {
        (self.x..self.x1()).contains(&x) && (self.y..self.y1()).contains(&y)
    }
}

impl Default for FilmSettings {
    fn default() -> Self {
        Self { width: 640, height: 480, crop: None, aovs: Vec::new() }
    }
}

impl FilmSettings {
    /// Width over height (of the whole image: a crop does not change the camera).
    pub fn aspect(&self) -> f32 {
        self.width as f32 / self.height as f32
    }

    /// The window rendered: the crop, or the whole image.
    pub fn region(&self) -> Crop {
        self.crop.unwrap_or(Crop { x: 0, y: 0, width: self.width, height: self.height })
    }

    /// Checks that the crop lies inside the image.
    ///
    /// # Errors
    /// A crop past the image's right or bottom edge, naming the setting `crop`.
    pub fn check_crop(&self) -> crate::Result<()> {
        match self.crop {
            Some(c)
                if u64::from(c.x) + u64::from(c.width) > u64::from(self.width)
                    || u64::from(c.y) + u64::from(c.height) > u64::from(self.height) =>
            {
                Err(crate::Error::invalid(
                    "crop",
                    format!(
                        "[{}, {}, {}, {}] reaches past the {}×{} image",
                        c.x, c.y, c.width, c.height, self.width, self.height
                    ),
                ))
            }
            _ => Ok(()),
        }
    }
}

/// The pixels of one AOV.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum AovImage {
    /// One float per pixel (depth, z_eye, distance).
    Scalar(Image<f32>),
    /// Three floats per pixel (normals, albedo).
    Vector(Image<Vec3>),
    /// One unsigned integer per pixel, never filtered (ids).
    Id(Image<u32>),
}

/// The id AOVs' value where no object was hit.
pub const NO_ID: u32 = u32::MAX;

/// Everything a renderer knows about one pixel (or one sample), from which the colour and
/// every AOV of the film are made. Both renderers produce these, so the AOVs have one
/// definition (see [`Aov`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelSample {
    /// Colour.
    pub color: Vec3,
    /// Window depth (the z-buffer value).
    pub depth: f32,
    /// Eye-space z.
    pub z_eye: f32,
    /// Distance from the eye.
    pub distance: f32,
    /// World shading normal.
    pub n_world: Vec3,
    /// Camera shading normal.
    pub n_camera: Vec3,
    /// Albedo.
    pub albedo: Vec3,
    /// Object id.
    pub object: u32,
    /// Material id.
    pub material: u32,
    /// Primitive id.
    pub primitive: u32,
    /// Fragments painted (rasterizer), or 1 where a primary ray hit (ray tracer).
    pub overdraw: f32,
    /// Eye-space size of one depth step (rasterizer); +∞ for the ray tracer (no depth buffer).
    pub depth_precision: f32,
    /// Accelerator node visits plus primitive tests (ray tracer); 0 for the rasterizer.
    pub traversal_cost: f32,
    /// MIP level of the first colour texture (−∞ for none).
    pub mip_level: f32,
    /// Samples averaged (of a pixel; 1 for one sample).
    pub sample_count: f32,
    /// Variance of the pixel's colour estimate per channel (0 for one sample).
    pub variance: Vec3,
}

impl PixelSample {
    /// What a pixel that sees nothing holds (the documented background of every AOV).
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
            overdraw: 0.0,
            depth_precision: f32::INFINITY,
            traversal_cost: 0.0,
            mip_level: f32::NEG_INFINITY,
            sample_count: 0.0,
            variance: Vec3::ZERO,
        }
    }
}

/// One AOV's value at a pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum AovValue {
    Scalar(f32),
    Vector(Vec3),
    Id(u32),
}

impl PixelSample {
    /// The value of `aov` this sample holds (the one definition of which field is which
    /// output).
    #[inline]
    pub(crate) fn value(&self, aov: Aov) -> AovValue {
        match aov {
            Aov::Depth => AovValue::Scalar(self.depth),
            Aov::ZEye => AovValue::Scalar(self.z_eye),
            Aov::Distance => AovValue::Scalar(self.distance),
            Aov::NormalWorld => AovValue::Vector(self.n_world),
            Aov::NormalCamera => AovValue::Vector(self.n_camera),
            Aov::Albedo => AovValue::Vector(self.albedo),
            Aov::ObjectId => AovValue::Id(self.object),
            Aov::MaterialId => AovValue::Id(self.material),
            Aov::PrimitiveId => AovValue::Id(self.primitive),
            Aov::Overdraw => AovValue::Scalar(self.overdraw),
            Aov::DepthPrecision => AovValue::Scalar(self.depth_precision),
            Aov::TraversalCost => AovValue::Scalar(self.traversal_cost),
            Aov::MipLevel => AovValue::Scalar(self.mip_level),
            Aov::SampleCount => AovValue::Scalar(self.sample_count),
            Aov::Variance => AovValue::Vector(self.variance),
        }
    }
}

/// The AOV images of a film being rendered: one image per requested AOV (nothing for the
/// outputs not asked for), filled from [`PixelSample`]s, in disjoint bands of rows by
/// parallel workers ([`AovPlanes::bands`]).
pub(crate) struct AovPlanes {
    width: u32,
    height: u32,
    planes: Vec<(Aov, AovImage)>,
}

/// One band of rows of every AOV image, for one worker to write.
pub(crate) struct AovRows<'a> {
    planes: Vec<(Aov, AovSlice<'a>)>,
}

/// Rows of one AOV image.
enum AovSlice<'a> {
    Scalar(&'a mut [f32]),
    Vector(&'a mut [Vec3]),
    Id(&'a mut [u32]),
}

impl AovPlanes {
    /// `aovs`' images of `width × height`, every pixel its background.
    pub(crate) fn new(aovs: &[Aov], width: u32, height: u32) -> Self {
        let bg = PixelSample::background(Vec3::ZERO);
        let planes = aovs
            .iter()
            .map(|&a| {
                let img = match bg.value(a) {
                    AovValue::Scalar(v) => AovImage::Scalar(Image::new(width, height, v)),
                    AovValue::Vector(v) => AovImage::Vector(Image::new(width, height, v)),
                    AovValue::Id(v) => AovImage::Id(Image::new(width, height, v)),
                };
                (a, img)
            })
            .collect();
        Self { width, height, planes }
    }

    /// Whether no AOV was asked for.
    pub(crate) fn is_empty(&self) -> bool {
        self.planes.is_empty()
    }

    /// The images cut into consecutive bands of `rows[i]` rows.
    pub(crate) fn bands(&mut self, rows: &[usize]) -> Vec<AovRows<'_>> {
        let w = self.width as usize;
        let mut bands: Vec<AovRows> = rows.iter().map(|_| AovRows { planes: Vec::new() }).collect();
        for (aov, img) in &mut self.planes {
            let slices: Vec<AovSlice> = match img {
                AovImage::Scalar(i) => split_rows(i.pixels_mut(), w, rows).into_iter().map(AovSlice::Scalar).collect(),
                AovImage::Vector(i) => split_rows(i.pixels_mut(), w, rows).into_iter().map(AovSlice::Vector).collect(),
                AovImage::Id(i) => split_rows(i.pixels_mut(), w, rows).into_iter().map(AovSlice::Id).collect(),
            };
            for (band, slice) in bands.iter_mut().zip(slices) {
                band.planes.push((*aov, slice));
            }
        }
        bands
    }
}

impl AovRows<'_> {
    /// Writes sample `s` as pixel `i` of the band (row-major in the band).
    #[inline]
    pub(crate) fn set(&mut self, i: usize, s: &PixelSample) {
        for (aov, plane) in &mut self.planes {
            match (plane, s.value(*aov)) {
                (AovSlice::Scalar(p), AovValue::Scalar(v)) => p[i] = v,
                (AovSlice::Vector(p), AovValue::Vector(v)) => p[i] = v,
                (AovSlice::Id(p), AovValue::Id(v)) => p[i] = v,
                _ => unreachable!("an AOV's image has its value's type (AovPlanes::new)"),
            }
        }
    }
}

/// `buf` (rows of `width` pixels) cut into consecutive bands of `rows[i]` rows.
pub(crate) fn split_rows<'a, T>(mut buf: &'a mut [T], width: usize, rows: &[usize]) -> Vec<&'a mut [T]> {
    let mut bands = Vec::with_capacity(rows.len());
    for &r in rows {
        let (band, rest) = std::mem::take(&mut buf).split_at_mut(r * width);
        bands.push(band);
        buf = rest;
    }
    bands
}

/// A rendered image with its AOVs. Films serialize with serde, as scenes do (for sending a
/// piece of an image between processes of one Lambert version).
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Film {
    /// Linear RGB radiance.
    pub color: Image<Vec3>,
    /// The requested AOVs, in the order asked for.
    pub aovs: Vec<(Aov, AovImage)>,
    /// What the renderer measured and counted (stage times in ms, triangle counts, ...), in
    /// pipeline order, for `--stats` and for learners.
    pub stats: RenderStats,
    /// Messages for the user about this render (e.g. a painter's-algorithm view that cannot
    /// be ordered), which the CLI prints.
    pub log: Vec<String>,
}

impl Film {
    /// A film of the settings' region (the crop, or the whole image) from row-major colours
    /// and the AOV images a renderer filled.
    ///
    /// # Panics
    /// When the buffers do not hold the region's pixels (a renderer bug).
    pub(crate) fn new(settings: &FilmSettings, color: Vec<Vec3>, aovs: AovPlanes) -> Film {
        let region = settings.region();
        let color = Image::from_vec(region.width, region.height, color).expect("one colour per pixel");
        assert_eq!((aovs.width, aovs.height), (region.width, region.height), "AOVs of the film's size");
        Film { color, aovs: aovs.planes, stats: RenderStats::default(), log: Vec::new() }
    }

    /// An empty film of `width × height` holding `aovs`, every pixel the documented
    /// background (black colour), for [`Film::paste`] to fill.
    pub fn blank(width: u32, height: u32, aovs: &[Aov]) -> Film {
        let settings = FilmSettings { width, height, crop: None, aovs: aovs.to_vec() };
        let n = width as usize * height as usize;
        Film::new(&settings, vec![Vec3::ZERO; n], AovPlanes::new(aovs, width, height))
    }

    /// Copies `part` (a render of the window of this film's image at `(x, y)`, the `crop`
    /// setting) into this film: colour and every AOV. The parts of an image rendered apart,
    /// pasted together, are the whole image's render bit for bit. Statistics and log
    /// messages are not merged (they describe each part's render).
    ///
    /// # Errors
    /// When `part` reaches past this film or does not hold the same AOVs in the same order.
    pub fn paste(&mut self, part: &Film, x: u32, y: u32) -> crate::Result<()> {
        let names = |f: &Film| f.aovs.iter().map(|(a, _)| a.name()).collect::<Vec<_>>();
        if names(self) != names(part) {
            return Err(crate::Error::invalid(
                "aovs",
                format!("a part holds the AOVs {:?}, the film {:?}", names(part), names(self)),
            ));
        }
        self.color.paste(&part.color, x, y)?;
        for ((aov, to), (_, from)) in self.aovs.iter_mut().zip(&part.aovs) {
            match (to, from) {
                (AovImage::Scalar(t), AovImage::Scalar(f)) => t.paste(f, x, y)?,
                (AovImage::Vector(t), AovImage::Vector(f)) => t.paste(f, x, y)?,
                (AovImage::Id(t), AovImage::Id(f)) => t.paste(f, x, y)?,
                _ => return Err(crate::Error::invalid(aov.name(), "a part holds this AOV in another pixel type")),
            }
        }
        Ok(())
    }

    /// The AOV `aov`, if it was rendered.
    pub fn aov(&self, aov: Aov) -> Option<&AovImage> {
        self.aovs.iter().find(|(a, _)| *a == aov).map(|(_, im)| im)
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.color.width()
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.color.height()
    }
}
