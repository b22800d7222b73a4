//! OpenEXR: encoding float and u32 channels (ZIP compressed, one part), reading the colour
//! of a file, and the size and error helpers both directions share.

use crate::image::{check_size, Image};
use crate::math::Vec3;
use crate::{Error, Result};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

pub(crate) type Channel = exr::prelude::AnyChannel<exr::prelude::FlatSamples>;

pub(crate) fn float_channel(name: String, values: Vec<f32>) -> Channel {
    exr::prelude::AnyChannel::new(exr::prelude::Text::from(name.as_str()), exr::prelude::FlatSamples::F32(values))
}

pub(crate) fn rgb_channels(image: &Image<Vec3>, prefix: &str) -> Vec<Channel> {
    vec3_channels(image, prefix, ["R", "G", "B"])
}

pub(crate) fn vec3_channels(image: &Image<Vec3>, prefix: &str, names: [&str; 3]) -> Vec<Channel> {
    (0..3)
        .map(|i| float_channel(format!("{prefix}{}", names[i]), image.pixels().iter().map(|v| v[i]).collect()))
        .collect()
}

pub(crate) fn encode_exr(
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
    // Blocks in increasing order: files are byte-identical from run to run (with the default,
    // unspecified order, parallel compression writes blocks as they finish).
    let encoding = exr::prelude::Encoding {
        compression: Compression::ZIP16,
        line_order: exr::prelude::LineOrder::Increasing,
        ..exr::prelude::Encoding::default()
    };
    let layer = Layer::new(size, attributes, encoding, AnyChannels::sort(channels.into()));
    exr::prelude::Image::from_layer(layer).write().to_buffered(&mut *w).map_err(|e| exr_error(path, e))?;
    w.flush().map_err(|e| Error::io(path, e))
}

pub(crate) fn exr_error(path: &Path, e: exr::error::Error) -> Error {
    match e {
        exr::error::Error::Io(io) => Error::io(path, io),
        other => Error::Image { path: path.to_path_buf(), message: other.to_string() },
    }
}

pub(crate) fn exr_parse(path: &Path, message: impl Into<String>) -> Error {
    Error::Image { path: path.to_path_buf(), message: message.into() }
}

/// True when the file starts with the OpenEXR magic number.
pub(crate) fn starts_with_exr_magic(path: &Path) -> Result<bool> {
    use std::io::Read;
    let mut magic = [0u8; 4];
    let mut file = File::open(path).map_err(|e| Error::io(path, e))?;
    Ok(file.read_exact(&mut magic).is_ok() && magic == [0x76, 0x2f, 0x31, 0x01])
}

/// The size of an EXR file (every part must share it), checked before any pixel is read.
pub(crate) fn exr_size(path: &Path) -> Result<(u32, u32)> {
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

pub(crate) fn samples_f32(s: &exr::prelude::FlatSamples) -> Vec<f32> {
    s.values_as_f32().collect()
}

/// The colour of an EXR file: unprefixed `R G B` (or `Y`) of the first part that has them.
pub(crate) fn read_exr_rgb(path: &Path) -> Result<Image<Vec3>> {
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
