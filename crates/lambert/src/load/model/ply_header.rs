//! The header of a Stanford PLY file: `ply`, `format`, `element`, `property`, `comment` /
//! `obj_info` lines and `end_header`. Lines of any other keyword (older exporters write a bare
//! `Created by ...`) are skipped with a warning naming the line, as assimp and Blender do;
//! what cannot be read is an error naming the line: a missing or unknown `format`, a
//! `property` before any `element`, an unknown type, a bad count, a second `vertex` or
//! `face` element, a header without `end_header`.

use crate::{Error, FileLoc, Result};
use std::path::Path;

/// A PLY scalar type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    pub(super) fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    /// Bytes of one value in a binary body.
    pub(super) fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    pub(super) fn is_float(self) -> bool {
        matches!(self, Scalar::F32 | Scalar::F64)
    }

    /// The value that means "full intensity" for a colour of this type.
    pub(super) fn color_max(self) -> f64 {
        match self {
            Scalar::I8 => 127.0,
            Scalar::U8 => 255.0,
            Scalar::I16 => 32767.0,
            Scalar::U16 => 65535.0,
            Scalar::I32 => i32::MAX as f64,
            Scalar::U32 => u32::MAX as f64,
            Scalar::F32 | Scalar::F64 => 1.0,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Kind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Clone, Debug)]
pub(super) struct Property {
    pub(super) name: String,
    pub(super) kind: Kind,
}

#[derive(Clone, Debug)]
pub(super) struct Element {
    pub(super) name: String,
    pub(super) count: usize,
    pub(super) props: Vec<Property>,
    /// 1-based header line of the `element` statement.
    pub(super) line: usize,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Format {
    Ascii,
    BinaryLe,
    BinaryBe,
}

pub(super) struct Header {
    pub(super) format: Format,
    pub(super) elements: Vec<Element>,
    /// Byte offset of the body.
    pub(super) body: usize,
    /// Number of header lines (the body's first line is `lines + 1`).
    pub(super) lines: usize,
}

/// Header lines of unknown keywords reported one by one; the rest are counted in one warning.
const MAX_UNKNOWN_LINE_WARNINGS: usize = 4;

/// Parses the header at the start of `bytes`; lines it skips are reported to `warnings`.
///
/// # Errors
/// What cannot be read (see the module docs), naming `path` and the header line.
pub(super) fn parse_header(path: &Path, bytes: &[u8], warnings: &mut Vec<String>) -> Result<Header> {
    let mut unknown = 0usize;
    let err = |line: usize, msg: String| Error::parse(FileLoc::line(path, line), msg);
    let mut pos = 0;
    let mut line_no = 0;
    let mut format = None;
    let mut elements: Vec<Element> = Vec::new();
    loop {
        if pos >= bytes.len() {
            return Err(err(line_no.max(1), "header has no 'end_header' line (truncated file?)".into()));
        }
        let end = bytes[pos..].iter().position(|&b| b == b'\n').map_or(bytes.len(), |i| pos + i);
        let raw = &bytes[pos..end];
        pos = (end + 1).min(bytes.len());
        line_no += 1;
        let line = std::str::from_utf8(raw)
            .map_err(|_| err(line_no, "header line is not ASCII text".into()))?
            .trim_end_matches('\r');
        let mut words = line.split_ascii_whitespace();
        let Some(keyword) = words.next() else { continue };
        if line_no == 1 {
            if keyword != "ply" {
                return Err(err(1, format!("not a PLY file: the first line is '{line}', expected 'ply'")));
            }
            continue;
        }
        match keyword {
            "format" => {
                format = Some(match words.next() {
                    Some("ascii") => Format::Ascii,
                    Some("binary_little_endian") => Format::BinaryLe,
                    Some("binary_big_endian") => Format::BinaryBe,
                    other => return Err(err(line_no, format!("unknown PLY format {:?}", other.unwrap_or("")))),
                });
            }
            "comment" | "obj_info" => {}
            "element" => {
                let (Some(name), Some(count)) = (words.next(), words.next()) else {
                    return Err(err(line_no, "expected 'element <name> <count>'".into()));
                };
                let count = count
                    .parse::<usize>()
                    .map_err(|_| err(line_no, format!("element '{name}' has a bad count '{count}'")))?;
                // The elements the loader reads are found by name: a second one would be read
                // with the first one's properties.
                if let Some(first) = elements.iter().find(|e| e.name == name && (name == "vertex" || name == "face")) {
                    return Err(err(
                        line_no,
                        format!("element '{name}' is declared twice (first on line {})", first.line),
                    ));
                }
                elements.push(Element { name: name.into(), count, props: Vec::new(), line: line_no });
            }
            "property" => {
                let Some(el) = elements.last_mut() else {
                    return Err(err(line_no, "property before any element".into()));
                };
                let ty = words.next().unwrap_or("");
                let scalar = |s: Option<&str>| {
                    let s = s.unwrap_or("");
                    Scalar::parse(s).ok_or_else(|| err(line_no, format!("unknown property type '{s}'")))
                };
                let kind = if ty == "list" {
                    let count = scalar(words.next())?;
                    if count.is_float() {
                        return Err(err(line_no, "a list's count type must be an integer type".into()));
                    }
                    Kind::List { count, item: scalar(words.next())? }
                } else {
                    Kind::Scalar(scalar(Some(ty))?)
                };
                let Some(name) = words.next() else {
                    return Err(err(line_no, "property has no name".into()));
                };
                el.props.push(Property { name: name.into(), kind });
            }
            "end_header" => break,
            other => {
                // Older exporters write free text ("Created by ..."): skipped, as assimp and
                // Blender do.
                unknown += 1;
                if unknown <= MAX_UNKNOWN_LINE_WARNINGS {
                    warnings.push(format!(
                        "{}:{line_no}: header line '{}' has an unknown keyword '{other}'; skipped",
                        path.display(),
                        line.trim()
                    ));
                }
            }
        }
    }
    if unknown > MAX_UNKNOWN_LINE_WARNINGS {
        warnings.push(format!(
            "{}: {} more header lines of unknown keywords skipped",
            path.display(),
            unknown - MAX_UNKNOWN_LINE_WARNINGS
        ));
    }
    let format = format.ok_or_else(|| err(2, "header has no 'format' line".into()))?;
    Ok(Header { format, elements, body: pos, lines: line_no })
}
