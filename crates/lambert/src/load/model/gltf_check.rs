//! What the `gltf` crate trusts, checked before it sees a file: the GLB container's header
//! and chunks, the `asset.version`, the required extensions, and every index, count, stride and length its readers
//! use unchecked (they panic or overflow on hostile files). Each error names the file and
//! the JSON path.

use crate::{Error, FileLoc, Result};
use std::path::Path;

/// The JSON of a glTF or GLB file, after checking a GLB container's header and chunks (the
/// `gltf` crate's message for every container fault is "could not completely read the
/// object").
fn json_of<'b>(path: &Path, bytes: &'b [u8]) -> Result<&'b [u8]> {
    if !bytes.starts_with(b"glTF") {
        return Ok(bytes);
    }
    let err = |what: String| Error::parse(FileLoc::file(path), format!("invalid GLB container: {what}"));
    let word = |at: usize| bytes.get(at..at + 4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
    let (Some(version), Some(length)) = (word(4), word(8)) else {
        return Err(err(format!("the 12-byte header is cut short ({} bytes)", bytes.len())));
    };
    if version != 2 {
        return Err(err(format!("GLB version {version}; Lambert reads glTF 2.0 (GLB version 2)")));
    }
    if length as usize != bytes.len() {
        return Err(err(format!(
            "the header gives the file's length as {length} bytes, but it has {} (truncated or padded?)",
            bytes.len()
        )));
    }
    let (Some(json_len), Some(kind)) = (word(12), word(16)) else {
        return Err(err("no chunk follows the header".into()));
    };
    if kind != 0x4E4F_534A {
        return Err(err(format!("the first chunk is of type {kind:#010x}, not JSON")));
    }
    let end = 20usize.saturating_add(json_len as usize);
    if end > bytes.len() {
        return Err(err(format!(
            "the JSON chunk declares {json_len} bytes, but only {} follow (truncated?)",
            bytes.len() - 20
        )));
    }
    if let (Some(bin_len), Some(_)) = (word(end), word(end + 4)) {
        let remaining = bytes.len() - end - 8;
        if bin_len as usize > remaining {
            return Err(err(format!(
                "the binary chunk declares {bin_len} bytes, but only {remaining} follow (truncated?)"
            )));
        }
    }
    Ok(&bytes[20..end])
}

/// Checks the `asset.version` (glTF 1.0 files have another structure, which the 2.0 reader
/// reports as a type error deep inside).
fn check_version(path: &Path, json: &[u8]) -> Result<()> {
    let Ok(v) = gltf::json::deserialize::from_slice::<gltf::json::Value>(json) else { return Ok(()) };
    let version = v.get("asset").and_then(|a| a.get("version")).and_then(|v| v.as_str());
    match version {
        Some(ver) if !ver.starts_with("2.") => Err(Error::parse(
            FileLoc::field(path, "asset.version"),
            format!(
                "glTF {ver} is not supported: Lambert reads glTF 2.0 (convert the file, e.g. with Blender or \
                 gltf-pipeline)"
            ),
        )),
        _ => Ok(()),
    }
}

/// Checks what the `gltf` crate's validation and readers index or assert without checking
/// (it panics on these): every accessor a primitive names exists, every buffer view an
/// accessor names exists and its stride is not smaller than the accessor's element. A file
/// whose JSON does not even parse is left to the real parse, which reports it with its line.
pub(super) fn precheck(path: &Path, bytes: &[u8]) -> Result<()> {
    let json = json_of(path, bytes)?;
    check_version(path, json)?;
    let Ok(g) = gltf::Gltf::from_slice_without_validation(bytes) else { return Ok(()) };
    let root = g.document.as_json();
    let err = |field: String, what: String| Error::parse(FileLoc::field(path, field), what);
    // Required extensions Lambert does not read: the file cannot be shown as meant.
    let honoured = super::gltf::HONOURED_EXTENSIONS;
    let missing: Vec<&str> =
        root.extensions_required.iter().map(String::as_str).filter(|e| !honoured.contains(e)).collect();
    if !missing.is_empty() {
        return Err(err(
            "extensionsRequired".into(),
            format!(
                "the file requires {}, which Lambert does not support (it reads {})",
                missing.join(", "),
                honoured.join(", ")
            ),
        ));
    }
    // `Image::source` unwraps the URI of an image without a buffer view, and the MIME type
    // of one with a buffer view (the spec requires it there).
    for (ii, im) in root.images.iter().enumerate() {
        let field = || format!("images[{ii}]");
        match (&im.buffer_view, &im.uri) {
            (Some(v), _) if v.value() >= root.buffer_views.len() => {
                return Err(err(
                    field(),
                    format!("names buffer view {}, but the file has {}", v.value(), root.buffer_views.len()),
                ));
            }
            (Some(_), _) if im.mime_type.is_none() => {
                return Err(err(field(), "has a bufferView but no mimeType (the spec requires one)".into()));
            }
            (None, None) => return Err(err(field(), "has neither a uri nor a bufferView".into())),
            _ => {}
        }
    }
    let (accessors, views) = (root.accessors.len(), root.buffer_views.len());
    for (mi, m) in root.meshes.iter().enumerate() {
        for (pi, p) in m.primitives.iter().enumerate() {
            let named = p.attributes.values().chain(p.indices.as_ref());
            if let Some(a) = named.map(|a| a.value()).find(|&a| a >= accessors) {
                return Err(err(
                    format!("meshes[{mi}].primitives[{pi}]"),
                    format!("names accessor {a}, but the file has {accessors}"),
                ));
            }
        }
    }
    let buffer_length = |b: usize| root.buffers.get(b).map(|b| b.byte_length.0);
    for (vi, v) in root.buffer_views.iter().enumerate() {
        let end = v.byte_offset.map_or(0, |o| o.0).saturating_add(v.byte_length.0);
        match buffer_length(v.buffer.value()) {
            None => {
                return Err(err(
                    format!("bufferViews[{vi}]"),
                    format!("names buffer {}, but the file has {}", v.buffer.value(), root.buffers.len()),
                ))
            }
            Some(len) if end > len => {
                return Err(err(
                    format!("bufferViews[{vi}]"),
                    format!("ends at byte {end}, past its buffer's byteLength {len}"),
                ))
            }
            Some(_) => {}
        }
    }
    // The reader reads the attributes Lambert uses as the types the spec gives them, and
    // asserts (POSITION, NORMAL, TANGENT) or reaches `unreachable!` (TEXCOORD_0, COLOR_0) on others.
    for (mi, m) in root.meshes.iter().enumerate() {
        for (pi, p) in m.primitives.iter().enumerate() {
            for (semantic, a) in &p.attributes {
                use gltf::json::accessor::{ComponentType as C, Type as T};
                use gltf::json::mesh::Semantic as S;
                use gltf::json::validation::Checked::Valid;
                let ai = a.value();
                let a = &root.accessors[ai];
                let (Valid(semantic), Valid(ct), Valid(ty)) = (semantic, &a.component_type, &a.type_) else {
                    continue; // invalid names and types are reported by the validation
                };
                let (ct, ty) = (ct.0, *ty);
                let small = matches!(ct, C::U8 | C::U16 | C::F32);
                let (ok, name, must) = match semantic {
                    S::Positions => (ct == C::F32 && ty == T::Vec3, "POSITION", "FLOAT VEC3"),
                    S::Normals => (ct == C::F32 && ty == T::Vec3, "NORMAL", "FLOAT VEC3"),
                    S::Tangents => (ct == C::F32 && ty == T::Vec4, "TANGENT", "FLOAT VEC4"),
                    S::TexCoords(0) => {
                        (small && ty == T::Vec2, "TEXCOORD_0", "FLOAT, UNSIGNED_BYTE or UNSIGNED_SHORT VEC2")
                    }
                    S::TexCoords(1) => {
                        (small && ty == T::Vec2, "TEXCOORD_1", "FLOAT, UNSIGNED_BYTE or UNSIGNED_SHORT VEC2")
                    }
                    S::Colors(0) => (
                        small && matches!(ty, T::Vec3 | T::Vec4),
                        "COLOR_0",
                        "FLOAT, UNSIGNED_BYTE or UNSIGNED_SHORT VEC3 or VEC4",
                    ),
                    _ => (true, "", ""), // not read
                };
                if !ok {
                    return Err(err(
                        format!("meshes[{mi}].primitives[{pi}].attributes.{name}"),
                        format!("accessor {ai} is {ct:?} {ty:?}; {name} must be {must}"),
                    ));
                }
            }
        }
    }
    // The reader computes `offset + stride × (count − 1) + element` unchecked: a count of 0
    // underflows, a huge one overflows. Every accessor and sparse part must have a count of
    // at least 1 (as the spec requires) and fit in its buffer view.
    for (ai, a) in root.accessors.iter().enumerate() {
        use gltf::json::validation::Checked::Valid;
        let field = || format!("accessors[{ai}]");
        let fits = |view: usize, offset: u64, count: u64, element: u128, what: &str| -> Result<()> {
            if count == 0 {
                return Err(err(field(), format!("{what}: count 0 (the spec requires at least 1)")));
            }
            let Some(v) = root.buffer_views.get(view) else { return Ok(()) }; // reported below
            let stride = v.byte_stride.map_or(element, |s| s.0 as u128);
            let end = offset as u128 + stride * (count as u128 - 1) + element;
            if end > v.byte_length.0 as u128 {
                return Err(err(
                    field(),
                    format!(
                        "{what} needs bytes {offset}..{end} of buffer view {view}, whose byteLength is {}",
                        v.byte_length.0
                    ),
                ));
            }
            Ok(())
        };
        let (Valid(ct), Valid(ty)) = (&a.component_type, &a.type_) else { continue };
        let element = (ct.0.size() * ty.multiplicity()) as u128;
        match &a.buffer_view {
            Some(v) => fits(v.value(), a.byte_offset.map_or(0, |o| o.0), a.count.0, element, "the accessor")?,
            None => fits(usize::MAX, 0, a.count.0, element, "the accessor")?,
        }
        if let Some(sparse) = &a.sparse {
            let (i, v) = (&sparse.indices, &sparse.values);
            if let Valid(it) = &i.component_type {
                fits(i.buffer_view.value(), i.byte_offset.0, sparse.count.0, it.0.size() as u128, "sparse.indices")?;
            }
            fits(v.buffer_view.value(), v.byte_offset.0, sparse.count.0, element, "sparse.values")?;
        }
    }
    for (ai, a) in root.accessors.iter().enumerate() {
        let field = || format!("accessors[{ai}]");
        let (gltf::json::validation::Checked::Valid(ct), gltf::json::validation::Checked::Valid(ty)) =
            (&a.component_type, &a.type_)
        else {
            continue; // invalid types are reported by the validation
        };
        let element = (ct.0.size() * ty.multiplicity()) as u64;
        let count = a.count.0;
        if let Some(s) = &a.sparse {
            if s.count.0 > count {
                return Err(err(field(), format!("has {} sparse elements but only {count} elements", s.count.0)));
            }
        }
        let Some(v) = &a.buffer_view else {
            let limit = crate::limits::GLTF_DATALESS_ELEMENTS;
            if count > limit.get() {
                return Err(err(
                    field(),
                    format!(
                        "has {count} elements and no buffer view (so none of them is in the file); the limit is \
                         {} ({})",
                        limit.get(),
                        limit.hint()
                    ),
                ));
            }
            continue;
        };
        let Some(view) = root.buffer_views.get(v.value()) else {
            return Err(err(field(), format!("names buffer view {}, but the file has {views}", v.value())));
        };
        if let Some(stride) = view.byte_stride.filter(|s| (s.0 as u64) < element) {
            return Err(err(
                format!("bufferViews[{}]", v.value()),
                format!("byteStride {} is smaller than accessor {ai}'s {element}-byte elements", stride.0),
            ));
        }
    }
    Ok(())
}
