//! Film files: a [`Film`] written as PNG or OpenEXR with its AOVs, and AOV layers read back.
//!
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
//!
//!
//! [`read_exr_layers`] reads every layer of an EXR file back as [`AovImage`]s, for checking
//! AOVs. Plain images (textures, references) are read and written by [`crate::image::io`].

use crate::film::{Aov, AovImage, Film, HeatScale};
use crate::image::io::exr::{
    encode_exr, exr_error, exr_parse, exr_size, float_channel, rgb_channels, samples_f32, vec3_channels, Channel,
};
use crate::image::io::png::encode_png;
use crate::image::io::stage::{parent_folder, Staged};
use crate::image::tonemap::to_srgb8_all;
use crate::image::{check_size, Image, OutputSettings};
use crate::math::Vec3;
use crate::{Error, Result};
use std::path::{Path, PathBuf};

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
            let rgb8 = to_srgb8_all(film.color.pixels(), settings.exposure, settings.tonemap);
            let rgb8 = Image::from_vec(film.width(), film.height(), rgb8)?;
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
                    let heat = crate::image::heatmap::heat_map(values, scale == HeatScale::Log);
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

/// Every file [`write_film`] writes for a film with `aovs` at `path`: the colour file, then
/// (PNG) each AOV's `<stem>.<aov>.exr` and each diagnostic's heat map `<stem>.<aov>.png`.
pub fn film_paths(path: &Path, aovs: &[Aov]) -> Result<Vec<PathBuf>> {
    let mut paths = vec![path.to_path_buf()];
    if OutputFormat::from_path(path)? == OutputFormat::Png {
        for &aov in aovs {
            let exr = aov_sibling_path(path, aov);
            if aov.heat_map().is_some() {
                paths.push(exr.with_extension("png"));
            }
            paths.push(exr);
        }
    }
    Ok(paths)
}

/// Checks that no output path is one of the files an input was read from (a scene's
/// texture, a model, the scene file itself, an image being compared), so that writing an
/// output never destroys an input. Paths are compared after resolving `.`/`..` and symbolic
/// links (an output that does not exist yet is resolved through its folder).
///
/// # Errors
/// [`Error::InvalidParameter`] naming the output and the input it would overwrite.
pub fn check_not_inputs(outputs: &[PathBuf], inputs: &[PathBuf]) -> Result<()> {
    let resolve = |p: &Path| -> PathBuf {
        if let Ok(c) = std::fs::canonicalize(p) {
            return c;
        }
        match (p.file_name(), std::fs::canonicalize(parent_folder(p))) {
            (Some(name), Ok(folder)) => folder.join(name),
            _ => p.to_path_buf(),
        }
    };
    let inputs: Vec<(PathBuf, &PathBuf)> = inputs.iter().map(|i| (resolve(i), i)).collect();
    for out in outputs {
        let o = resolve(out);
        if let Some((_, input)) = inputs.iter().find(|(i, _)| *i == o) {
            return Err(Error::invalid(
                "output",
                format!(
                    "{} would overwrite the input file {} (choose another output name)",
                    out.display(),
                    input.display()
                ),
            ));
        }
    }
    Ok(())
}

/// The file an AOV goes to next to a PNG output: `<stem>.<aov>.exr` in the same folder.
pub fn aov_sibling_path(png_path: &Path, aov: Aov) -> PathBuf {
    let stem = png_path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    png_path.with_file_name(format!("{stem}.{}.exr", aov.name()))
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::film::NO_ID;
    use crate::image::io::stage::testing::{no_temp_files_in, temp_dir};
    use crate::image::io::{read_image, read_image_encoded, Encoding};
    use crate::image::tonemap::to_srgb8;
    use std::fs;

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
    fn exr_files_are_byte_identical_from_run_to_run() {
        // Many ZIP blocks (16 rows each), compressed in parallel: the file must not depend on
        // which block finished first.
        let dir = temp_dir("exr-bytes");
        let (w, h) = (64, 400);
        let color = Image::from_vec(w, h, (0..w * h).map(|i| Vec3::splat((i % 97) as f32 / 7.0)).collect()).unwrap();
        let depth = Image::from_vec(w, h, (0..w * h).map(|i| (i % 13) as f32).collect()).unwrap();
        let film = Film {
            color,
            aovs: vec![(Aov::Depth, AovImage::Scalar(depth))],
            stats: Default::default(),
            log: Vec::new(),
        };
        let bytes: Vec<Vec<u8>> = (0..4)
            .map(|k| {
                let path = dir.join(format!("f{k}.exr"));
                write_film(&path, &film, &OutputSettings::default()).unwrap();
                fs::read(&path).unwrap()
            })
            .collect();
        assert!(bytes.windows(2).all(|p| p[0] == p[1]));
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn outputs_never_name_an_input() {
        let dir = temp_dir("inputs");
        let tex = dir.join("tex.png");
        fs::write(&tex, b"not really a png").unwrap();
        let inputs = vec![dir.join("scene.toml"), tex.clone()];
        // The texture itself, by another spelling of its path.
        let other = dir.join("sub").join("..").join("tex.png");
        fs::create_dir_all(dir.join("sub")).unwrap();
        let e = check_not_inputs(&[other], &inputs).unwrap_err().to_string();
        assert!(e.contains("would overwrite the input file") && e.contains("tex.png"), "{e}");
        // The files derived from a PNG output: AOV EXRs and heat maps.
        let paths = film_paths(&dir.join("tex.png"), &[Aov::Overdraw, Aov::Depth]).unwrap();
        assert_eq!(paths.len(), 4, "{paths:?}");
        let heat = dir.join("x.overdraw.png");
        fs::write(&heat, b"x").unwrap();
        let outs = film_paths(&dir.join("x.png"), &[Aov::Overdraw]).unwrap();
        assert!(check_not_inputs(&outs, &[heat]).is_err(), "a heat map may not overwrite an input");
        assert!(check_not_inputs(&film_paths(&dir.join("out.png"), &[Aov::Depth]).unwrap(), &inputs).is_ok());
        fs::remove_dir_all(dir).unwrap();
    }
}
