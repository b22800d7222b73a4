//! Image files: writing films (PNG and OpenEXR, with AOVs) and reading images back.
//!
//! # Writing
//! [`write_film`] picks the format from the extension of the output path:
//!
//! - **`.png`**: the colour after exposure, tone mapping and sRGB encoding to 8 bits
//!   ([`crate::image::tonemap::to_srgb8`] with the settings' `exposure` and `tonemap`). Each AOV
//!   goes to its own OpenEXR file `<stem>.<aov>.exr` next to the PNG (`out.png` →
//!   `out.depth.exr`), with the channels listed below, unprefixed, and the EXR layer name set
//!   to [`Aov::name`].
//! - **`.exr`**: ONE single-part OpenEXR file (ZIP compressed). The colour is linear 32-bit
//!   float `R`, `G`, `B` (no exposure, no tone map). Each AOV is an OpenEXR *layer* in the
//!   same part: its channels are prefixed with the layer name [`Aov::name`] and a dot
//!   (`depth.Z`, `normal_world.X`, `object_id.id`), the layer convention every OpenEXR reader
//!   understands.
//!
//! AOV channels:
//!
//! | AOV kind | AOVs | channels | sample type |
//! | --- | --- | --- | --- |
//! | scalar | `depth`, `z_eye`, `distance` | `Z` | f32 |
//! | direction | `normal_world`, `normal_camera` | `X`, `Y`, `Z` | f32 |
//! | colour | `albedo` | `R`, `G`, `B` | f32 |
//! | id | `object_id`, `material_id`, `primitive_id` | `id` | u32, never converted to float |
//!
//! Every file is first written to a temporary file in the destination folder
//! (`.<name>.tmp-<pid>-<n>`) and renamed into place only when every file of the film has been
//! written, so an error never leaves a partial output (the temporary files are removed).
//!
//! # Reading
//! [`read_image`] reads PNG and JPEG (8 or 16 bit, decoded from sRGB to linear), Radiance
//! `.hdr` and OpenEXR (linear as stored; EXR colour from the unprefixed `R`, `G`, `B` channels,
//! or `Y` for greyscale). [`read_image_encoded`] returns the stored values without decoding
//! sRGB. [`read_exr_layers`] returns every layer of an EXR file, for checking AOVs.

use crate::film::{Aov, HeatScale};
use crate::film::{AovImage, Film};
use crate::image::tonemap::{srgb_decode, to_srgb8};
use crate::image::OutputSettings;
use crate::image::{check_size, Image};
use crate::math::Vec3;
use crate::{Error, Result};
use std::fs::{self, File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// The formats [`write_film`] writes, by extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputFormat {
    /// 8-bit sRGB PNG (AOVs in separate EXR files).
    Png,
    /// Linear float OpenEXR (AOVs as layers of the same file).
    Exr,
}

impl OutputFormat {
    /// The format for an output path, from its (case-insensitive) extension.
    ///
    /// # Errors
    /// [`Error::UnsupportedFormat`] naming the path for any other extension.
    pub fn from_path(path: &Path) -> Result<Self> {
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("png") => Ok(OutputFormat::Png),
            Some("exr") => Ok(OutputFormat::Exr),
            Some(other) => Err(Error::UnsupportedFormat {
                path: path.to_path_buf(),
                reason: format!("unknown output extension '.{other}' (expected .png or .exr)"),
            }),
            None => Err(Error::UnsupportedFormat {
                path: path.to_path_buf(),
                reason: "no file extension (expected .png or .exr)".into(),
            }),
        }
    }
}

/// How the values of an image read from a file are encoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    /// Linear values (EXR, Radiance HDR).
    Linear,
    /// sRGB-encoded display values in [0, 1] (PNG, JPEG: stored integer / maximum).
    Srgb,
}

/// Checks that `path` can be an output of [`write_film`]: the extension is `.png` or `.exr`,
/// the parent folder exists, and the path is not a folder. Call it before rendering so a bad
/// output path fails early.
///
/// # Errors
/// [`Error::UnsupportedFormat`] or [`Error::Io`] naming the path.
pub fn check_output_path(path: &Path) -> Result<()> {
    OutputFormat::from_path(path)?;
    let folder = parent_folder(path);
    if !folder.is_dir() {
        return Err(Error::io(
            path,
            std::io::Error::new(
                std::io::ErrorKind::NotFound,
                format!("output folder '{}' does not exist", folder.display()),
            ),
        ));
    }
    if path.is_dir() {
        return Err(Error::io(path, std::io::Error::other("is a folder, not a file")));
    }
    Ok(())
}

/// Writes a film: the colour in the format of `path`'s extension and every AOV of the film
/// (see the module docs for the layout), with `settings`' exposure and tone map for PNG.
///
/// Returns every path written, the colour file first.
///
/// # Errors
/// An unknown extension or missing folder ([`check_output_path`]), an empty film, or an I/O
/// or encoding error naming the file. Nothing is left behind on error.
pub fn write_film(path: &Path, film: &Film, settings: &OutputSettings) -> Result<Vec<PathBuf>> {
    check_output_path(path)?;
    check_size(film.width(), film.height())?;
    let mut staged = Staged::default();
    match OutputFormat::from_path(path)? {
        OutputFormat::Png => {
            let rgb8 = film.color.map(|&c| to_srgb8(c, settings.exposure, settings.tonemap));
            staged.stage(path, |tmp| encode_png(tmp, path, &rgb8))?;
            for (aov, image) in &film.aovs {
                let aov_path = aov_sibling_path(path, *aov);
                let channels = aov_channels(image, "")?;
                let attributes = exr::prelude::LayerAttributes::named(aov.name());
                staged.stage(&aov_path, |tmp| {
                    encode_exr(tmp, &aov_path, film.width(), film.height(), channels, attributes)
                })?;
                // Diagnostics also get a false-colour heat map `<stem>.<aov>.png` to look at.
                if let (AovImage::Scalar(values), Some(scale)) = (image, aov.heat_map()) {
                    let heat = super::heatmap::heat_map(values, scale == HeatScale::Log);
                    let heat_path = aov_path.with_extension("png");
                    staged.stage(&heat_path, |tmp| encode_png(tmp, &heat_path, &heat))?;
                }
            }
        }
        OutputFormat::Exr => {
            let mut channels = rgb_channels(&film.color, "");
            for (aov, image) in &film.aovs {
                channels.extend(aov_channels(image, &format!("{}.", aov.name()))?);
            }
            let attributes = exr::prelude::LayerAttributes::default();
            staged.stage(path, |tmp| encode_exr(tmp, path, film.width(), film.height(), channels, attributes))?;
        }
    }
    staged.commit()
}

/// The file an AOV goes to next to a PNG output: `<stem>.<aov>.exr` in the same folder.
pub fn aov_sibling_path(png_path: &Path, aov: Aov) -> PathBuf {
    let stem = png_path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    png_path.with_file_name(format!("{stem}.{}.exr", aov.name()))
}

/// Writes an 8-bit RGB PNG (values stored as given; no transfer function applied).
///
/// # Errors
/// Zero or absurd size, I/O or encoding errors naming the file. No partial file is left.
pub fn write_png_rgb8(path: &Path, image: &Image<[u8; 3]>) -> Result<()> {
    check_size(image.width(), image.height())?;
    let mut staged = Staged::default();
    staged.stage(path, |tmp| encode_png(tmp, path, image))?;
    staged.commit().map(|_| ())
}

/// Writes a linear 32-bit float RGB OpenEXR file (channels `R`, `G`, `B`).
///
/// # Errors
/// Zero or absurd size, I/O or encoding errors naming the file. No partial file is left.
pub fn write_exr_rgb(path: &Path, image: &Image<Vec3>) -> Result<()> {
    check_size(image.width(), image.height())?;
    let channels = rgb_channels(image, "");
    let mut staged = Staged::default();
    staged.stage(path, |tmp| {
        encode_exr(tmp, path, image.width(), image.height(), channels, exr::prelude::LayerAttributes::default())
    })?;
    staged.commit().map(|_| ())
}

/// Reads an image as linear RGB: PNG and JPEG are decoded from sRGB, Radiance HDR and
/// OpenEXR are linear as stored (alpha is dropped; greyscale is replicated to RGB).
///
/// # Errors
/// Missing or unreadable file, unknown format, zero or absurd size, or (EXR) no colour
/// channels; every message names the file.
pub fn read_image(path: &Path) -> Result<Image<Vec3>> {
    let (image, encoding) = read_image_encoded(path)?;
    Ok(match encoding {
        Encoding::Linear => image,
        Encoding::Srgb => image.map(|c| Vec3::new(srgb_decode(c.x), srgb_decode(c.y), srgb_decode(c.z))),
    })
}

/// Reads an image as stored: PNG and JPEG as display values in [0, 1] (stored integer /
/// maximum, still sRGB-encoded), HDR and EXR as linear values. Also returns which it is.
///
/// # Errors
/// As [`read_image`].
pub fn read_image_encoded(path: &Path) -> Result<(Image<Vec3>, Encoding)> {
    let is_exr = path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("exr"));
    if is_exr || starts_with_exr_magic(path)? {
        return Ok((read_exr_rgb(path)?, Encoding::Linear));
    }
    use ::image::ImageDecoder;
    let image_err = |e: ::image::ImageError| Error::Image { path: path.to_path_buf(), message: e.to_string() };
    let reader =
        ::image::ImageReader::open(path).and_then(|r| r.with_guessed_format()).map_err(|e| Error::io(path, e))?;
    let Some(format) = reader.format() else {
        return Err(Error::UnsupportedFormat {
            path: path.to_path_buf(),
            reason: "not a PNG, JPEG, Radiance HDR or OpenEXR image".into(),
        });
    };
    let encoding = match format {
        ::image::ImageFormat::Png | ::image::ImageFormat::Jpeg => Encoding::Srgb,
        ::image::ImageFormat::Hdr => Encoding::Linear,
        other => {
            return Err(Error::UnsupportedFormat {
                path: path.to_path_buf(),
                reason: format!("{other:?} images are not supported (PNG, JPEG, Radiance HDR, OpenEXR)"),
            })
        }
    };
    let decoder = reader.into_decoder().map_err(image_err)?;
    let (width, height) = decoder.dimensions();
    check_size(width, height).map_err(|e| Error::Image { path: path.to_path_buf(), message: e.to_string() })?;
    let decoded = ::image::DynamicImage::from_decoder(decoder).map_err(image_err)?.into_rgb32f();
    let pixels = decoded.pixels().map(|p| Vec3::from_array(p.0)).collect();
    Ok((Image::from_vec(width, height, pixels)?, encoding))
}

/// Every layer of an OpenEXR file, in file order: the unprefixed channels of a part form
/// the layer named after the part's layer name (`""` when it has none, e.g. the colour of a
/// film written by [`write_film`]); channels `<name>.<channel>` form the layer `<name>`.
///
/// A layer of one u32 channel is [`AovImage::Id`]; of one float channel, [`AovImage::Scalar`];
/// of three float channels `R G B` or `X Y Z`, [`AovImage::Vector`] in that order. An `A`
/// (alpha) channel next to `R G B` is ignored.
///
/// # Errors
/// Unreadable files and layers of any other shape, naming the file and layer.
pub fn read_exr_layers(path: &Path) -> Result<Vec<(String, AovImage)>> {
    let (width, height) = exr_size(path)?;
    let image = exr::prelude::read_all_flat_layers_from_file(path).map_err(|e| exr_error(path, e))?;
    let mut out = Vec::new();
    for layer in &image.layer_data {
        if layer.size.x() != width as usize || layer.size.y() != height as usize {
            return Err(exr_parse(path, "parts of different sizes are not supported"));
        }
        let part_name = layer.attributes.layer_name.as_ref().map(|t| t.to_string()).unwrap_or_default();
        // Group channels by prefix, keeping the order of first appearance.
        let mut groups: Vec<(String, Vec<(String, &exr::prelude::FlatSamples)>)> = Vec::new();
        for channel in &layer.channel_data.list {
            let full = channel.name.to_string();
            let (prefix, short) = match full.rsplit_once('.') {
                Some((p, s)) => (p.to_string(), s.to_string()),
                None => (part_name.clone(), full.clone()),
            };
            match groups.iter_mut().find(|(p, _)| *p == prefix) {
                Some((_, list)) => list.push((short, &channel.sample_data)),
                None => groups.push((prefix, vec![(short, &channel.sample_data)])),
            }
        }
        for (name, channels) in groups {
            let image = layer_image(path, &name, width, height, &channels)?;
            out.push((name, image));
        }
    }
    Ok(out)
}

// ---------------------------------------------------------------------------------------
// Staging: temporary files renamed into place.

/// Files written to temporary names, renamed into place by [`Staged::commit`]; removed when
/// dropped uncommitted.
#[derive(Default)]
struct Staged {
    /// (temporary, final) paths.
    files: Vec<(PathBuf, PathBuf)>,
}

/// Distinguishes temporary files of concurrent writes in one process.
static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

impl Staged {
    /// Writes one file through `write` into a fresh temporary file next to `path`.
    fn stage(&mut self, path: &Path, write: impl FnOnce(&mut BufWriter<File>) -> Result<()>) -> Result<()> {
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = path.with_file_name(format!(".{name}.tmp-{}-{n}", std::process::id()));
        let file = OpenOptions::new().write(true).create_new(true).open(&tmp).map_err(|e| Error::io(path, e))?;
        // Registered before writing, so a failed write is cleaned up by `Drop`.
        self.files.push((tmp, path.to_path_buf()));
        let mut writer = BufWriter::new(file);
        write(&mut writer)?;
        let file = writer.into_inner().map_err(|e| Error::io(path, e.into_error()))?;
        file.sync_all().map_err(|e| Error::io(path, e))?;
        Ok(())
    }

    /// Renames every staged file into place; returns the final paths.
    fn commit(mut self) -> Result<Vec<PathBuf>> {
        let files = std::mem::take(&mut self.files);
        let mut done = Vec::with_capacity(files.len());
        for (i, (tmp, path)) in files.iter().enumerate() {
            if let Err(e) = fs::rename(tmp, path) {
                // Remove the temporary files not yet renamed.
                for (t, _) in &files[i..] {
                    let _ = fs::remove_file(t);
                }
                return Err(Error::io(path, e));
            }
            done.push(path.clone());
        }
        Ok(done)
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        for (tmp, _) in &self.files {
            let _ = fs::remove_file(tmp);
        }
    }
}

fn parent_folder(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

// ---------------------------------------------------------------------------------------
// Encoders.

fn encode_png(w: &mut BufWriter<File>, path: &Path, image: &Image<[u8; 3]>) -> Result<()> {
    let bytes: Vec<u8> = image.pixels().iter().flatten().copied().collect();
    let buffer = ::image::RgbImage::from_raw(image.width(), image.height(), bytes)
        .ok_or_else(|| Error::Image { path: path.to_path_buf(), message: "pixel buffer of the wrong size".into() })?;
    buffer
        .write_to(w, ::image::ImageFormat::Png)
        .map_err(|e| Error::Image { path: path.to_path_buf(), message: e.to_string() })?;
    w.flush().map_err(|e| Error::io(path, e))
}

type Channel = exr::prelude::AnyChannel<exr::prelude::FlatSamples>;

fn float_channel(name: String, values: Vec<f32>) -> Channel {
    exr::prelude::AnyChannel::new(exr::prelude::Text::from(name.as_str()), exr::prelude::FlatSamples::F32(values))
}

fn rgb_channels(image: &Image<Vec3>, prefix: &str) -> Vec<Channel> {
    vec3_channels(image, prefix, ["R", "G", "B"])
}

fn vec3_channels(image: &Image<Vec3>, prefix: &str, names: [&str; 3]) -> Vec<Channel> {
    (0..3)
        .map(|i| float_channel(format!("{prefix}{}", names[i]), image.pixels().iter().map(|v| v[i]).collect()))
        .collect()
}

fn aov_channels(image: &AovImage, prefix: &str) -> Result<Vec<Channel>> {
    Ok(match image {
        AovImage::Scalar(im) => vec![float_channel(format!("{prefix}Z"), im.pixels().to_vec())],
        AovImage::Vector(im) => {
            // Albedo is a colour; the other vector AOVs are directions.
            let is_colour = prefix.trim_end_matches('.') == Aov::Albedo.name();
            vec3_channels(im, prefix, if is_colour { ["R", "G", "B"] } else { ["X", "Y", "Z"] })
        }
        AovImage::Id(im) => {
            vec![exr::prelude::AnyChannel::new(
                exr::prelude::Text::from(format!("{prefix}id").as_str()),
                exr::prelude::FlatSamples::U32(im.pixels().to_vec()),
            )]
        }
    })
}

fn encode_exr(
    w: &mut BufWriter<File>,
    path: &Path,
    width: u32,
    height: u32,
    channels: Vec<Channel>,
    attributes: exr::prelude::LayerAttributes,
) -> Result<()> {
    use exr::prelude::{AnyChannels, Compression, Layer, Vec2, WritableImage};
    let expected = width as usize * height as usize;
    if channels.iter().any(|c| c.sample_data.len() != expected) {
        return Err(Error::Image {
            path: path.to_path_buf(),
            message: "an AOV has a different size than the colour".into(),
        });
    }
    let size = Vec2(width as usize, height as usize);
    let encoding = exr::prelude::Encoding { compression: Compression::ZIP16, ..exr::prelude::Encoding::default() };
    let layer = Layer::new(size, attributes, encoding, AnyChannels::sort(channels.into()));
    exr::prelude::Image::from_layer(layer).write().to_buffered(&mut *w).map_err(|e| exr_error(path, e))?;
    w.flush().map_err(|e| Error::io(path, e))
}

// ---------------------------------------------------------------------------------------
// EXR reading.

fn exr_error(path: &Path, e: exr::error::Error) -> Error {
    match e {
        exr::error::Error::Io(io) => Error::io(path, io),
        other => Error::Image { path: path.to_path_buf(), message: other.to_string() },
    }
}

fn exr_parse(path: &Path, message: impl Into<String>) -> Error {
    Error::Image { path: path.to_path_buf(), message: message.into() }
}

/// True when the file starts with the OpenEXR magic number.
fn starts_with_exr_magic(path: &Path) -> Result<bool> {
    use std::io::Read;
    let mut magic = [0u8; 4];
    let mut file = File::open(path).map_err(|e| Error::io(path, e))?;
    Ok(file.read_exact(&mut magic).is_ok() && magic == [0x76, 0x2f, 0x31, 0x01])
}

/// The size of an EXR file (every part must share it), checked before any pixel is read.
fn exr_size(path: &Path) -> Result<(u32, u32)> {
    let meta = exr::meta::MetaData::read_from_file(path, false).map_err(|e| exr_error(path, e))?;
    let header = meta.headers.first().ok_or_else(|| exr_parse(path, "no image parts"))?;
    let (w, h) = (header.layer_size.x(), header.layer_size.y());
    let (w, h) = (u32::try_from(w).unwrap_or(u32::MAX), u32::try_from(h).unwrap_or(u32::MAX));
    check_size(w, h).map_err(|e| exr_parse(path, e.to_string()))?;
    if meta.headers.iter().any(|hd| hd.deep) {
        return Err(exr_parse(path, "deep EXR images are not supported"));
    }
    Ok((w, h))
}

fn samples_f32(s: &exr::prelude::FlatSamples) -> Vec<f32> {
    s.values_as_f32().collect()
}

fn layer_image(
    path: &Path,
    name: &str,
    width: u32,
    height: u32,
    channels: &[(String, &exr::prelude::FlatSamples)],
) -> Result<AovImage> {
    use exr::prelude::FlatSamples;
    let find = |n: &str| channels.iter().find(|(c, _)| c == n).map(|(_, s)| *s);
    let shape_err = || {
        let names: Vec<_> = channels.iter().map(|(c, _)| c.as_str()).collect();
        exr_parse(path, format!("layer '{name}': unsupported channels [{}]", names.join(", ")))
    };
    if let [(_, only)] = channels {
        return Ok(match only {
            FlatSamples::U32(v) => AovImage::Id(Image::from_vec(width, height, v.clone())?),
            other => AovImage::Scalar(Image::from_vec(width, height, samples_f32(other))?),
        });
    }
    let rgb = [find("R"), find("G"), find("B")];
    let xyz = [find("X"), find("Y"), find("Z")];
    let has_alpha_only_extra = channels.len() == 4 && find("A").is_some();
    let picked = if rgb.iter().all(Option::is_some) && (channels.len() == 3 || has_alpha_only_extra) {
        rgb
    } else if xyz.iter().all(Option::is_some) && channels.len() == 3 {
        xyz
    } else {
        return Err(shape_err());
    };
    let [x, y, z] = picked.map(|c| c.map(samples_f32).unwrap_or_default());
    let pixels = x.iter().zip(&y).zip(&z).map(|((&x, &y), &z)| Vec3::new(x, y, z)).collect();
    Ok(AovImage::Vector(Image::from_vec(width, height, pixels)?))
}

/// The colour of an EXR file: unprefixed `R G B` (or `Y`) of the first part that has them.
fn read_exr_rgb(path: &Path) -> Result<Image<Vec3>> {
    let (width, height) = exr_size(path)?;
    let image = exr::prelude::read_all_flat_layers_from_file(path).map_err(|e| exr_error(path, e))?;
    for layer in &image.layer_data {
        if layer.size.x() != width as usize || layer.size.y() != height as usize {
            continue;
        }
        let find = |n: &str| layer.channel_data.list.iter().find(|c| c.name.eq(n)).map(|c| &c.sample_data);
        let pixels: Vec<Vec3> = match (find("R"), find("G"), find("B"), find("Y")) {
            (Some(r), Some(g), Some(b), _) => {
                let (r, g, b) = (samples_f32(r), samples_f32(g), samples_f32(b));
                r.iter().zip(&g).zip(&b).map(|((&r, &g), &b)| Vec3::new(r, g, b)).collect()
            }
            (_, _, _, Some(y)) => samples_f32(y).into_iter().map(Vec3::splat).collect(),
            _ => continue,
        };
        return Image::from_vec(width, height, pixels);
    }
    Err(exr_parse(path, "no colour channels (R, G, B or Y) found"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::film::NO_ID;

    fn temp_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("lambert-io-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn test_film() -> Film {
        let (w, h) = (5, 3);
        let color = Image::from_vec(w, h, (0..w * h).map(|i| Vec3::new(i as f32 * 0.1, 0.5, 2.0)).collect()).unwrap();
        let depth = Image::from_vec(w, h, (0..w * h).map(|i| i as f32 / 15.0).collect()).unwrap();
        let normals = Image::new(w, h, Vec3::new(0.0, 0.0, 1.0));
        let albedo = Image::new(w, h, Vec3::new(0.25, 0.5, 0.75));
        // Ids above 2^24 are not representable as f32: they must survive exactly.
        let ids = Image::from_vec(w, h, (0..w * h).map(|i| if i == 0 { NO_ID } else { (1 << 24) + 1 + i }).collect())
            .unwrap();
        Film {
            color,
            aovs: vec![
                (Aov::Depth, AovImage::Scalar(depth)),
                (Aov::NormalWorld, AovImage::Vector(normals)),
                (Aov::Albedo, AovImage::Vector(albedo)),
                (Aov::ObjectId, AovImage::Id(ids)),
            ],
            stats: Default::default(),
            log: Vec::new(),
        }
    }

    fn no_temp_files_in(dir: &Path) {
        let leftovers: Vec<_> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.contains(".tmp-"))
            .collect();
        assert!(leftovers.is_empty(), "{leftovers:?}");
    }

    #[test]
    fn exr_film_round_trips_colour_and_aov_layers() {
        let dir = temp_dir("exr");
        let path = dir.join("film.exr");
        let film = test_film();
        let written = write_film(&path, &film, &OutputSettings::default()).unwrap();
        assert_eq!(written, vec![path.clone()]);
        no_temp_files_in(&dir);

        // The colour is linear, not tone mapped (2.0 stays 2.0).
        let color = read_image(&path).unwrap();
        assert_eq!(color, film.color);

        let layers = read_exr_layers(&path).unwrap();
        let get = |n: &str| &layers.iter().find(|(name, _)| name == n).unwrap_or_else(|| panic!("no {n}")).1;
        assert_eq!(get(""), &AovImage::Vector(film.color.clone()));
        assert_eq!(get("depth"), film.aov(Aov::Depth).unwrap());
        assert_eq!(get("normal_world"), film.aov(Aov::NormalWorld).unwrap());
        assert_eq!(get("albedo"), film.aov(Aov::Albedo).unwrap());
        assert_eq!(get("object_id"), film.aov(Aov::ObjectId).unwrap());
        assert_eq!(layers.len(), 5);

        // The channel names and types are as documented.
        let meta = exr::meta::MetaData::read_from_file(&path, false).unwrap();
        let names: Vec<String> = meta.headers[0].channels.list.iter().map(|c| c.name.to_string()).collect();
        for n in ["R", "G", "B", "depth.Z", "normal_world.X", "albedo.R", "object_id.id"] {
            assert!(names.iter().any(|c| c == n), "{n} missing from {names:?}");
        }
        let id = meta.headers[0].channels.list.iter().find(|c| c.name.eq("object_id.id")).unwrap();
        assert_eq!(id.sample_type, exr::meta::attribute::SampleType::U32);
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn png_film_writes_tone_mapped_colour_and_aov_siblings() {
        let dir = temp_dir("png");
        let path = dir.join("out.png");
        let film = test_film();
        let settings = OutputSettings { exposure: -1.0, ..Default::default() };
        let written = write_film(&path, &film, &settings).unwrap();
        let names: Vec<_> = written.iter().map(|p| p.file_name().unwrap().to_string_lossy().into_owned()).collect();
        assert_eq!(names, ["out.png", "out.depth.exr", "out.normal_world.exr", "out.albedo.exr", "out.object_id.exr"]);
        no_temp_files_in(&dir);

        // The PNG holds to_srgb8 of the colour, with the exposure.
        let (stored, encoding) = read_image_encoded(&path).unwrap();
        assert_eq!(encoding, Encoding::Srgb);
        for (s, c) in stored.pixels().iter().zip(film.color.pixels()) {
            let expect = to_srgb8(*c, -1.0, settings.tonemap);
            let got = [s.x, s.y, s.z].map(|v| (v * 255.0).round() as u8);
            assert_eq!(got, expect);
        }

        let ids = read_exr_layers(&dir.join("out.object_id.exr")).unwrap();
        assert_eq!(ids, vec![("object_id".to_string(), film.aov(Aov::ObjectId).unwrap().clone())]);
        let depth = read_exr_layers(&dir.join("out.depth.exr")).unwrap();
        assert_eq!(&depth[0].1, film.aov(Aov::Depth).unwrap());
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn output_paths_are_checked() {
        let dir = temp_dir("check");
        assert!(check_output_path(&dir.join("a.png")).is_ok());
        assert!(check_output_path(&dir.join("a.EXR")).is_ok());
        let e = check_output_path(&dir.join("a.bmp")).unwrap_err().to_string();
        assert!(e.contains("a.bmp") && e.contains(".bmp"), "{e}");
        let e = check_output_path(&dir.join("noext")).unwrap_err().to_string();
        assert!(e.contains("noext"), "{e}");
        let e = check_output_path(&dir.join("missing/a.png")).unwrap_err().to_string();
        assert!(e.contains("missing"), "{e}");
        fs::create_dir(dir.join("d.png")).unwrap();
        assert!(check_output_path(&dir.join("d.png")).is_err());
        // Nothing was written by the failed writes either.
        let film = test_film();
        assert!(write_film(&dir.join("x.tiff"), &film, &OutputSettings::default()).is_err());
        assert!(!dir.join("x.tiff").exists());
        no_temp_files_in(&dir);
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn failed_film_writes_leave_nothing() {
        let dir = temp_dir("fail");
        let mut film = test_film();
        // An AOV of the wrong size makes the write fail after the colour was staged.
        film.aovs.push((Aov::PrimitiveId, AovImage::Id(Image::new(2, 2, 0))));
        for name in ["bad.png", "bad.exr"] {
            assert!(write_film(&dir.join(name), &film, &OutputSettings::default()).is_err());
        }
        let entries: Vec<_> = fs::read_dir(&dir).unwrap().collect();
        assert!(entries.is_empty(), "{entries:?}");
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn plain_writers_and_readers_round_trip() {
        let dir = temp_dir("plain");
        let rgb8 = Image::from_vec(2, 1, vec![[0u8, 128, 255], [10, 20, 30]]).unwrap();
        write_png_rgb8(&dir.join("p.png"), &rgb8).unwrap();
        let (back, _) = read_image_encoded(&dir.join("p.png")).unwrap();
        assert_eq!(back.map(|c| [c.x, c.y, c.z].map(|v| (v * 255.0).round() as u8)), rgb8);
        // read_image decodes sRGB: 128 → 0.2158605.
        let linear = read_image(&dir.join("p.png")).unwrap();
        assert!((linear.get(0, 0).y - 0.215_860_5).abs() < 1e-5);

        let hdr = Image::from_vec(1, 2, vec![Vec3::new(100.0, -1.0, 0.0), Vec3::splat(0.5)]).unwrap();
        write_exr_rgb(&dir.join("h.exr"), &hdr).unwrap();
        assert_eq!(read_image(&dir.join("h.exr")).unwrap(), hdr);
        no_temp_files_in(&dir);
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn bad_inputs_are_errors_naming_the_file() {
        let dir = temp_dir("bad");
        let missing = dir.join("missing.png");
        assert!(read_image(&missing).unwrap_err().to_string().contains("missing.png"));
        fs::write(dir.join("junk.png"), b"not an image at all").unwrap();
        assert!(read_image(&dir.join("junk.png")).unwrap_err().to_string().contains("junk.png"));
        fs::write(dir.join("junk.exr"), b"v/1\x01 truncated").unwrap();
        assert!(read_image(&dir.join("junk.exr")).unwrap_err().to_string().contains("junk.exr"));
        assert!(write_png_rgb8(&dir.join("z.png"), &Image::new(0, 4, [0u8; 3])).is_err());
        assert!(!dir.join("z.png").exists());
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn jpeg_and_radiance_hdr_are_read() {
        let dir = temp_dir("formats");
        // A flat grey JPEG decodes to (about) the linear value of its sRGB level.
        let jpg = dir.join("grey.jpg");
        ::image::RgbImage::from_pixel(16, 8, ::image::Rgb([128, 128, 128])).save(&jpg).unwrap();
        let im = read_image(&jpg).unwrap();
        assert_eq!((im.width(), im.height()), (16, 8));
        assert!(im.pixels().iter().all(|c| (c.x - 0.2158).abs() < 0.01), "{:?}", im.get(0, 0));
        // Radiance HDR keeps values above 1 (RGBE: 8-bit mantissas under a shared exponent, so
        // about 1% of the largest channel).
        let hdr = dir.join("bright.hdr");
        let bright = ::image::Rgb32FImage::from_pixel(4, 2, ::image::Rgb([6.5, 3.0, 12.0]));
        ::image::DynamicImage::ImageRgb32F(bright).save(&hdr).unwrap();
        let (im, encoding) = read_image_encoded(&hdr).unwrap();
        assert_eq!(encoding, Encoding::Linear);
        let c = *im.get(3, 1);
        assert!((c - Vec3::new(6.5, 3.0, 12.0)).abs().max_element() < 0.1, "{c}");
        fs::remove_dir_all(dir).unwrap();
    }
}
