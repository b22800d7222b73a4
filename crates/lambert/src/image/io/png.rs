//! PNG encoding (8-bit RGB, values stored as given).

use crate::image::Image;
use crate::{Error, Result};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

pub(crate) fn encode_png(w: &mut BufWriter<File>, path: &Path, image: &Image<[u8; 3]>) -> Result<()> {
    let bytes: Vec<u8> = image.pixels().iter().flatten().copied().collect();
    let buffer = ::image::RgbImage::from_raw(image.width(), image.height(), bytes)
        .ok_or_else(|| Error::Image { path: path.to_path_buf(), message: "pixel buffer of the wrong size".into() })?;
    buffer
        .write_to(w, ::image::ImageFormat::Png)
        .map_err(|e| Error::Image { path: path.to_path_buf(), message: e.to_string() })?;
    w.flush().map_err(|e| Error::io(path, e))
}
