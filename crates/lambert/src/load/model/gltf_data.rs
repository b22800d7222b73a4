//! glTF buffers and images: where their bytes come from and how images become texels.
//!
//! Bytes come from the GLB binary chunk, from `data:` URIs (base64 or percent-encoded, decoded
//! here), or from files, which go through the load's access rules ([`Files::resolve`]: relative
//! to the glTF file, confined to the scene's folder, regular files only). The `gltf` crate's
//! own importer is not used: it would open any path a file names. Every error names
//! `buffers[i]` or `images[i]`.
//!
//! Images with the same source (URI or buffer view) are decoded once; an image file named by
//! several glTF files of one scene is decoded once for the whole load ([`Files::image`]).

use super::texture::{self, ColorSpace};
use crate::load::access::{percent_decode, percent_decode_bytes, Files};
use crate::texture::Texels;
use crate::{Error, FileLoc, Result};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The file a glTF URI names, resolved by the access rules (`None` for a `data:` URI).
fn file_of(path: &Path, field: &str, uri: &str, files: &mut Files) -> Result<Option<PathBuf>> {
    if uri.starts_with("data:") {
        return Ok(None);
    }
    let at = FileLoc::field(path, field);
    // A relative URI is percent-encoded; one with a scheme is decoded by the access rules.
    let reference = if uri.contains(':') {
        uri.to_string()
    } else {
        percent_decode(uri).ok_or_else(|| Error::parse(at.clone(), format!("URI '{uri}' is not valid UTF-8")))?
    };
    files.resolve(&at, &reference).map(Some)
}

/// The bytes of a `data:` URI: `data:[<media type>][;base64],<data>`.
fn data_uri_bytes(uri: &str) -> std::result::Result<Vec<u8>, String> {
    let rest = uri.strip_prefix("data:").ok_or("not a data: URI")?;
    let (meta, payload) = rest.split_once(',').ok_or("a data: URI needs a ',' before its data")?;
    if meta.ends_with(";base64") {
        base64_decode(payload).ok_or_else(|| "the data: URI's base64 data is malformed".to_string())
    } else {
        Ok(percent_decode_bytes(payload))
    }
}

/// Decodes standard base64 (RFC 4648 §4), padding optional, ASCII whitespace ignored.
fn base64_decode(text: &str) -> Option<Vec<u8>> {
    let value = |c: u8| match c {
        b'A'..=b'Z' => Some(c - b'A'),
        b'a'..=b'z' => Some(c - b'a' + 26),
        b'0'..=b'9' => Some(c - b'0' + 52),
        b'+' | b'-' => Some(62),
        b'/' | b'_' => Some(63),
        _ => None,
    };
    let digits = text.bytes().filter(|c| !c.is_ascii_whitespace());
    let mut out = Vec::with_capacity(text.len() / 4 * 3);
    let (mut acc, mut bits, mut padding) = (0u32, 0u32, 0usize);
    for c in digits {
        if c == b'=' {
            padding += 1;
            continue;
        }
        if padding > 0 {
            return None; // data after padding
        }
        acc = (acc << 6) | value(c)? as u32;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    // Leftover bits must be fewer than a byte (4 or 2 from 2 or 3 final digits), and zero.
    (bits < 6 && acc == 0 && padding <= 2).then_some(out)
}

/// Every buffer's data, each error naming the buffer. Data is padded to a multiple of four
/// bytes, as the `gltf` crate's readers expect.
pub(super) fn buffers(
    path: &Path,
    doc: &gltf::Document,
    mut blob: Option<Vec<u8>>,
    files: &mut Files,
) -> Result<Vec<gltf::buffer::Data>> {
    doc.buffers()
        .map(|b| {
            let field = format!("buffers[{}]", b.index());
            let fail = |message: String| Error::parse(FileLoc::field(path, field.clone()), message);
            let mut data = match b.source() {
                gltf::buffer::Source::Bin => {
                    blob.take().ok_or_else(|| fail("names the GLB binary chunk, but the file has none".into()))?
                }
                gltf::buffer::Source::Uri(uri) => match file_of(path, &format!("{field}.uri"), uri, files)? {
                    Some(file) => files.read(&file)?,
                    None => data_uri_bytes(uri).map_err(fail)?,
                },
            };
            if data.len() < b.length() {
                return Err(fail(format!("holds {} bytes, fewer than its byteLength {}", data.len(), b.length())));
            }
            while !data.len().is_multiple_of(4) {
                data.push(0);
            }
            Ok(gltf::buffer::Data(data))
        })
        .collect()
}

/// A file's images, decoded once per source, and their texels per colour space.
pub(super) struct Images {
    /// Per glTF image, the first image with the same source.
    pub(super) source: Vec<usize>,
    /// Per first-of-source image, its file (texels shared by the whole load) or `None`.
    file: Vec<Option<PathBuf>>,
    /// Per first-of-source image, the decoded image.
    decoded: Vec<Option<Arc<image::DynamicImage>>>,
    /// Texels of embedded images by (image, colour space).
    texels: HashMap<(usize, ColorSpace), Arc<Texels>>,
}

impl Images {
    /// Decodes every image of the file, each error naming the image.
    pub(super) fn decode(
        path: &Path,
        doc: &gltf::Document,
        buffers: &[gltf::buffer::Data],
        files: &mut Files,
    ) -> Result<Self> {
        let mut first: HashMap<String, usize> = HashMap::new();
        let n = doc.images().len();
        let mut images =
            Self { source: Vec::with_capacity(n), file: vec![None; n], decoded: vec![None; n], texels: HashMap::new() };
        for im in doc.images() {
            let i = im.index();
            let field = format!("images[{i}]");
            let fail = |message: String| Error::parse(FileLoc::field(path, field.clone()), message);
            let key = match im.source() {
                gltf::image::Source::Uri { uri, .. } => format!("uri {uri}"),
                gltf::image::Source::View { view, .. } => format!("view {}", view.index()),
            };
            if let Some(&k) = first.get(&key) {
                images.source.push(k);
                continue;
            }
            let decoded = match im.source() {
                gltf::image::Source::Uri { uri, .. } => match file_of(path, &format!("{field}.uri"), uri, files)? {
                    Some(file) => {
                        let decoded = files.image(&file).map_err(|e| fail(format!("cannot decode the image: {e}")))?;
                        images.file[i] = Some(file);
                        decoded
                    }
                    None => {
                        let bytes = data_uri_bytes(uri).map_err(&fail)?;
                        Arc::new(decode_named(path, &field, &bytes)?)
                    }
                },
                gltf::image::Source::View { view, .. } => {
                    let buffer = buffers.get(view.buffer().index()).map(|b| &b.0[..]).unwrap_or_default();
                    let bytes =
                        buffer.get(view.offset()..view.offset().saturating_add(view.length())).ok_or_else(|| {
                            fail(format!(
                                "buffer view {} lies outside its buffer of {} bytes",
                                view.index(),
                                buffer.len()
                            ))
                        })?;
                    Arc::new(decode_named(path, &field, bytes)?)
                }
            };
            first.insert(key, i);
            images.decoded[i] = Some(decoded);
            images.source.push(i);
        }
        Ok(images)
    }

    /// The texels of glTF image `image` in colour space `space`.
    pub(super) fn texels(&mut self, image: usize, space: ColorSpace, files: &mut Files) -> Result<Arc<Texels>> {
        let s = self.source[image];
        if let Some(file) = &self.file[s] {
            return files.texture(file, space);
        }
        if let Some(t) = self.texels.get(&(s, space)) {
            return Ok(Arc::clone(t));
        }
        let decoded = self.decoded[s].as_ref().expect("every first-of-source image is decoded");
        let texels = Arc::new(texture::texels(Path::new(&format!("images[{s}]")), decoded, space)?);
        self.texels.insert((s, space), Arc::clone(&texels));
        Ok(texels)
    }
}

/// Decodes an embedded image, errors naming the glTF file and the image.
fn decode_named(path: &Path, field: &str, bytes: &[u8]) -> Result<image::DynamicImage> {
    texture::decode(Path::new(field), bytes).map_err(|e| {
        let message = match e {
            Error::Image { message, .. } => message,
            other => other.to_string(),
        };
        Error::parse(FileLoc::field(path, field), format!("cannot decode the image: {message}"))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn data_uris_decode_base64_and_percent_escapes() {
        assert_eq!(base64_decode("TWFu").as_deref(), Some(&b"Man"[..]));
        assert_eq!(base64_decode("TWE=").as_deref(), Some(&b"Ma"[..]));
        assert_eq!(base64_decode("TQ==").as_deref(), Some(&b"M"[..]));
        assert_eq!(base64_decode("TQ").as_deref(), Some(&b"M"[..]));
        assert_eq!(base64_decode("TW\nFu").as_deref(), Some(&b"Man"[..]));
        assert_eq!(base64_decode(""), Some(vec![]));
        assert_eq!(base64_decode("TQ=x"), None);
        assert_eq!(base64_decode("T"), None);
        assert_eq!(base64_decode("T!=="), None);
        assert_eq!(data_uri_bytes("data:application/octet-stream;base64,AAEC").unwrap(), vec![0, 1, 2]);
        assert_eq!(data_uri_bytes("data:,a%20b").unwrap(), b"a b".to_vec());
        assert!(data_uri_bytes("data:no-comma").is_err());
    }
}
