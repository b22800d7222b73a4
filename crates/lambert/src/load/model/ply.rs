//! Stanford PLY (`.ply`, and gzip-compressed `.ply.gz`, decompressed by the caller).
//!
//! Supports the `ascii`, `binary_little_endian` and `binary_big_endian` formats, every scalar
//! type (`char`/`int8` … `double`/`float64`) and list properties of any count and item type.
//! Read from the `vertex` element: `x y z` (required), `nx ny nz`, `red green blue`
//! (integer types are divided by the type's maximum, e.g. uchar / 255, then decoded from sRGB
//! to linear; float colours are taken as linear), and texture coordinates `u v`, `s t`,
//! `texture_u texture_v` or `texture_s texture_t`. From the `face` element: the list
//! `vertex_indices` (or `vertex_index`); polygons are fan-triangulated (v₀, vᵢ, vᵢ₊₁), faces
//! with fewer than three indices are skipped. Every other property and element is skipped.
//!
//! ASCII bodies are read one row per line, so errors name the line; binary errors name the
//! element row and byte offset. Header lines of unknown keywords are skipped with a warning
//! ([`super::ply_header`]). Errors: malformed header (names the header line), truncated
//! body or a header whose counts do not match the body, non-finite values, indices out of
//! range. The result is one mesh with one object and the default material.

use super::ply_header::{parse_header, Element, Format, Header, Kind, Scalar};
use crate::geometry::Mesh;
use crate::image::tonemap::srgb_decode;
use crate::math::{Transform, Vec2, Vec3};
use crate::scene::{Geometry, Material, Scene};
use crate::{Error, FileLoc, Result};
use std::path::Path;

/// Why a value could not be read.
enum ReadErr {
    Truncated,
    Bad(String),
    Extra,
}

/// A stream of element rows (ASCII lines or binary records).
trait Rows {
    /// Starts the next row; false at the end of the data.
    fn start_row(&mut self) -> bool;
    /// The next value of the current row.
    fn value(&mut self, t: Scalar) -> std::result::Result<f64, ReadErr>;
    /// Ends the row (ASCII: no values may be left on the line).
    fn finish_row(&mut self) -> std::result::Result<(), ReadErr>;
    /// Where the current row is, for messages.
    fn location(&self) -> String;
    /// Whether meaningful data follows the last row.
    fn has_trailing_data(&mut self) -> bool;
}

struct AsciiRows<'a> {
    lines: std::str::Lines<'a>,
    tokens: std::str::SplitAsciiWhitespace<'a>,
    line: usize,
}

impl<'a> Rows for AsciiRows<'a> {
    fn start_row(&mut self) -> bool {
        for l in self.lines.by_ref() {
            self.line += 1;
            let t = l.split_ascii_whitespace();
            if t.clone().next().is_some() {
                self.tokens = t;
                return true;
            }
        }
        false
    }

    #[inline]
    fn value(&mut self, t: Scalar) -> std::result::Result<f64, ReadErr> {
        let tok = self.tokens.next().ok_or(ReadErr::Truncated)?;
        if !t.is_float() {
            if let Ok(v) = tok.parse::<i64>() {
                return Ok(v as f64);
            }
        }
        tok.parse::<f64>().map_err(|_| ReadErr::Bad(format!("'{tok}' is not a number")))
    }

    fn finish_row(&mut self) -> std::result::Result<(), ReadErr> {
        if self.tokens.next().is_some() {
            Err(ReadErr::Extra)
        } else {
            Ok(())
        }
    }

    fn location(&self) -> String {
        format!("line {}", self.line)
    }

    fn has_trailing_data(&mut self) -> bool {
        self.start_row()
    }
}

struct BinaryRows<'a> {
    data: &'a [u8],
    pos: usize,
    row_start: usize,
    big_endian: bool,
}

impl<'a> BinaryRows<'a> {
    #[inline]
    fn take<const N: usize>(&mut self) -> std::result::Result<[u8; N], ReadErr> {
        let b = self.data.get(self.pos..self.pos + N).ok_or(ReadErr::Truncated)?;
        self.pos += N;
        let mut a = [0; N];
        a.copy_from_slice(b);
        if self.big_endian {
            a.reverse();
        }
        Ok(a)
    }
}

impl<'a> Rows for BinaryRows<'a> {
    fn start_row(&mut self) -> bool {
        self.row_start = self.pos;
        self.pos < self.data.len()
    }

    #[inline]
    fn value(&mut self, t: Scalar) -> std::result::Result<f64, ReadErr> {
        // Bytes are little-endian after `take` (reversed for big-endian files).
        Ok(match t {
            Scalar::I8 => i8::from_le_bytes(self.take()?) as f64,
            Scalar::U8 => u8::from_le_bytes(self.take()?) as f64,
            Scalar::I16 => i16::from_le_bytes(self.take()?) as f64,
            Scalar::U16 => u16::from_le_bytes(self.take()?) as f64,
            Scalar::I32 => i32::from_le_bytes(self.take()?) as f64,
            Scalar::U32 => u32::from_le_bytes(self.take()?) as f64,
            Scalar::F32 => f32::from_le_bytes(self.take()?) as f64,
            Scalar::F64 => f64::from_le_bytes(self.take()?),
        })
    }

    fn finish_row(&mut self) -> std::result::Result<(), ReadErr> {
        Ok(())
    }

    fn location(&self) -> String {
        format!("byte {}", self.row_start)
    }

    fn has_trailing_data(&mut self) -> bool {
        // A trailing newline or padding is tolerated; anything else means the counts lie.
        self.data[self.pos.min(self.data.len())..].iter().any(|&b| !matches!(b, b'\n' | b'\r' | 0))
    }
}

/// Which vertex property feeds which attribute.
#[derive(Default)]
struct VertexRoles {
    pos: [Option<usize>; 3],
    normal: [Option<usize>; 3],
    color: [Option<usize>; 3],
    uv: [Option<usize>; 2],
}

impl VertexRoles {
    fn new(el: &Element) -> Self {
        let find = |names: &[&str]| {
            el.props.iter().position(|p| names.contains(&p.name.as_str()) && matches!(p.kind, Kind::Scalar(_)))
        };
        Self {
            pos: [find(&["x"]), find(&["y"]), find(&["z"])],
            normal: [find(&["nx"]), find(&["ny"]), find(&["nz"])],
            color: [
                find(&["red", "diffuse_red", "r"]),
                find(&["green", "diffuse_green", "g"]),
                find(&["blue", "diffuse_blue", "b"]),
            ],
            uv: [find(&["u", "s", "texture_u", "texture_s"]), find(&["v", "t", "texture_v", "texture_t"])],
        }
    }
}

/// Parses a PLY file's bytes (already decompressed) into a scene; what was skipped goes to
/// `warnings`.
///
/// # Errors
/// [`Error::Parse`] naming `path` and the header line, or the element, row and line/byte.
pub(crate) fn parse(path: &Path, bytes: &[u8], warnings: &mut Vec<String>) -> Result<Scene> {
    let header = parse_header(path, bytes, warnings)?;
    let body = &bytes[header.body..];
    match header.format {
        Format::Ascii => {
            let text = std::str::from_utf8(body)
                .map_err(|e| Error::parse(FileLoc::file(path), format!("ASCII body is not text: {e}")))?;
            let rows = AsciiRows { lines: text.lines(), tokens: "".split_ascii_whitespace(), line: header.lines };
            read_body(path, &header, body.len(), rows)
        }
        Format::BinaryLe | Format::BinaryBe => {
            let rows = BinaryRows { data: body, pos: 0, row_start: 0, big_endian: header.format == Format::BinaryBe };
            read_body(path, &header, body.len(), rows)
        }
    }
}

/// Checks a binary body's size against the header's counts before anything is read or
/// allocated: each row of an element takes at least its scalars' and list counts' bytes, so
/// a count the body cannot hold is an error at once instead of a long loop or a huge
/// allocation. (An ASCII body is read line by line, which ends with the text, and names the
/// row where it runs short.)
fn check_counts(path: &Path, header: &Header, body_len: usize) -> Result<()> {
    let mut need: u128 = 0;
    for el in &header.elements {
        let row: usize = match header.format {
            Format::Ascii => return Ok(()),
            Format::BinaryLe | Format::BinaryBe => el
                .props
                .iter()
                .map(|p| match p.kind {
                    Kind::Scalar(t) => t.size(),
                    Kind::List { count, .. } => count.size(),
                })
                .sum(),
        };
        need += el.count as u128 * row as u128;
        if need > body_len as u128 {
            return Err(Error::parse(
                FileLoc::line(path, el.line),
                format!(
                    "element '{}' declares {} rows, more than the {body_len}-byte body can hold \
                     (at least {row} bytes a row)",
                    el.name, el.count
                ),
            ));
        }
    }
    Ok(())
}

fn read_body(path: &Path, header: &Header, body_len: usize, mut rows: impl Rows) -> Result<Scene> {
    check_counts(path, header, body_len)?;
    let vertex_el = header.elements.iter().find(|e| e.name == "vertex").ok_or_else(|| {
        let names: Vec<&str> = header.elements.iter().map(|e| e.name.as_str()).collect();
        let hint = names
            .iter()
            .map(|n| crate::names::did_you_mean(n, ["vertex"]))
            .find(|h| !h.is_empty())
            .map(|h| format!(" (it declares '{}'{h})", names.join("', '")))
            .unwrap_or_default();
        Error::parse(FileLoc::file(path), format!("the header declares no 'vertex' element{hint}"))
    })?;
    let roles = VertexRoles::new(vertex_el);
    for (axis, p) in ["x", "y", "z"].iter().zip(roles.pos) {
        if p.is_none() {
            return Err(Error::parse(
                FileLoc::line(path, vertex_el.line),
                format!("element 'vertex' has no scalar property '{axis}'"),
            ));
        }
    }
    let n_vertices = vertex_el.count;
    let has = |r: &[Option<usize>]| r.iter().all(Option::is_some);
    let mut mesh = Mesh {
        name: path.file_stem().map(|s| s.to_string_lossy().trim_end_matches(".ply").to_string()).unwrap_or_default(),
        ..Default::default()
    };
    let mut normals = has(&roles.normal).then(Vec::new);
    let mut colors = has(&roles.color).then(Vec::new);
    let mut uvs = has(&roles.uv).then(Vec::new);
    let mut row_values: Vec<f64> = Vec::new();
    let mut poly: Vec<u32> = Vec::new();

    for el in &header.elements {
        let is_vertex = el.name == "vertex";
        let face_list = if el.name == "face" {
            el.props.iter().position(|p| {
                matches!(p.kind, Kind::List { .. }) && (p.name == "vertex_indices" || p.name == "vertex_index")
            })
        } else {
            None
        };
        if is_vertex {
            // The header's count is untrusted: reserve no more than the body could hold.
            mesh.positions.reserve(el.count.min(body_len / 3));
        }
        let color_types: Vec<Scalar> = roles
            .color
            .iter()
            .filter_map(|c| c.and_then(|i| if let Kind::Scalar(s) = vertex_el.props[i].kind { Some(s) } else { None }))
            .collect();
        // An element without properties has nothing to read (a binary row of it takes no
        // bytes), however many rows it declares.
        let count = if el.props.is_empty() { 0 } else { el.count };
        for row in 0..count {
            let ctx = |rows: &dyn Rows, what: &str| {
                Error::parse(
                    FileLoc::field(path, format!("element '{}' row {row}, {}", el.name, rows.location())),
                    what.to_string(),
                )
            };
            if !rows.start_row() {
                return Err(Error::parse(
                    FileLoc::line(path, el.line),
                    format!(
                        "truncated body: element '{}' ends after {row} of the {} rows the header declares",
                        el.name, el.count
                    ),
                ));
            }
            row_values.clear();
            poly.clear();
            for (pi, p) in el.props.iter().enumerate() {
                let read_err = |rows: &dyn Rows, e: ReadErr| match e {
                    ReadErr::Truncated => ctx(rows, &format!("row ends before property '{}' (truncated?)", p.name)),
                    ReadErr::Bad(m) => ctx(rows, &format!("property '{}': {m}", p.name)),
                    ReadErr::Extra => ctx(rows, "unexpected extra values"),
                };
                match p.kind {
                    Kind::Scalar(t) => {
                        let v = rows.value(t).map_err(|e| read_err(&rows, e))?;
                        row_values.push(v);
                    }
                    Kind::List { count, item } => {
                        row_values.push(0.0);
                        let n = rows.value(count).map_err(|e| read_err(&rows, e))?;
                        if !(0.0..=1e6).contains(&n) || n.fract() != 0.0 {
                            return Err(ctx(&rows, &format!("property '{}' has a bad list length {n}", p.name)));
                        }
                        let n = n as usize;
                        let keep = face_list == Some(pi);
                        for _ in 0..n {
                            let v = rows.value(item).map_err(|e| read_err(&rows, e))?;
                            if keep {
                                if v < 0.0 || v >= n_vertices as f64 || v.fract() != 0.0 {
                                    return Err(ctx(
                                        &rows,
                                        &format!("vertex index {v} out of range (the file has {n_vertices} vertices)"),
                                    ));
                                }
                                poly.push(v as u32);
                            }
                        }
                    }
                }
            }
            rows.finish_row().map_err(|_| {
                ctx(&rows, &format!("more values than the {} properties the header declares", el.props.len()))
            })?;
            if is_vertex {
                let get = |i: Option<usize>| i.map_or(0.0, |i| row_values[i]);
                let p = Vec3::new(get(roles.pos[0]) as f32, get(roles.pos[1]) as f32, get(roles.pos[2]) as f32);
                if !p.is_finite() {
                    return Err(ctx(&rows, &format!("vertex {row} has a non-finite position {p}")));
                }
                mesh.positions.push(p);
                if let Some(n) = &mut normals {
                    let v = Vec3::new(
                        get(roles.normal[0]) as f32,
                        get(roles.normal[1]) as f32,
                        get(roles.normal[2]) as f32,
                    );
                    if !v.is_finite() {
                        return Err(ctx(&rows, &format!("vertex {row} has a non-finite normal")));
                    }
                    n.push(v);
                }
                if let Some(c) = &mut colors {
                    let ch = |k: usize| {
                        let t = color_types[k];
                        let v = get(roles.color[k]);
                        if t.is_float() {
                            v as f32
                        } else {
                            srgb_decode((v / t.color_max()).clamp(0.0, 1.0) as f32)
                        }
                    };
                    let v = Vec3::new(ch(0), ch(1), ch(2));
                    if !v.is_finite() {
                        return Err(ctx(&rows, &format!("vertex {row} has a non-finite colour")));
                    }
                    c.push(v);
                }
                if let Some(t) = &mut uvs {
                    let v = Vec2::new(get(roles.uv[0]) as f32, get(roles.uv[1]) as f32);
                    if !v.is_finite() {
                        return Err(ctx(&rows, &format!("vertex {row} has non-finite texture coordinates")));
                    }
                    t.push(v);
                }
            } else if poly.len() >= 3 {
                // Fan triangulation.
                for i in 1..poly.len() - 1 {
                    mesh.indices.push([poly[0], poly[i], poly[i + 1]]);
                }
            }
        }
    }
    if rows.has_trailing_data() {
        return Err(Error::parse(
            FileLoc::field(path, rows.location()),
            "data after the last element: the header's element counts are smaller than the body".to_string(),
        ));
    }
    if mesh.indices.is_empty() && !mesh.positions.is_empty() {
        let face = header.elements.iter().find(|e| e.name == "face");
        return Err(Error::parse(
            face.map_or_else(|| FileLoc::file(path), |f| FileLoc::line(path, f.line)),
            format!(
                "a point cloud ({} {}, no faces): Lambert renders surfaces; mesh the points first \
                 (e.g. Poisson surface reconstruction in MeshLab or Open3D)",
                mesh.positions.len(),
                if mesh.positions.len() == 1 { "vertex" } else { "vertices" }
            ),
        ));
    }
    mesh.normals = normals;
    mesh.colors = colors;
    mesh.uvs = uvs;
    match mesh.normals {
        Some(_) => mesh.normalize_normals(),
        None => mesh.compute_normals(),
    }
    mesh.validate()?;
    let mut scene = Scene::default();
    let name = mesh.name.clone();
    let id = scene.add_mesh(mesh);
    let mat = scene.add_material(Material::default());
    scene.add_object(name, Geometry::Mesh(id), Transform::IDENTITY, mat);
    Ok(scene)
}

#[cfg(test)]
mod tests {
    use super::*;

    const QUAD: &str = "ply\nformat ascii 1.0\ncomment test\nelement vertex 4\nproperty float x\nproperty float y\n\
        property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nproperty float confidence\n\
        element face 1\nproperty list uchar int vertex_indices\nproperty int flags\nend_header\n\
        0 0 0 255 0 0 1\n1 0 0 0 255 0 1\n1 1 0 0 0 255 1\n0 1 0 255 255 255 0.5\n4 0 1 2 3 7\n";

    fn p() -> &'static Path {
        Path::new("quad.ply")
    }

    fn parse_quiet(path: &Path, bytes: &[u8]) -> Result<Scene> {
        parse(path, bytes, &mut Vec::new())
    }

    #[test]
    fn ascii_quad_is_fan_triangulated_with_colours() {
        let s = parse_quiet(p(), QUAD.as_bytes()).unwrap();
        let m = &s.meshes[0];
        assert_eq!(m.indices, vec![[0, 1, 2], [0, 2, 3]]);
        let c = m.colors.as_ref().unwrap();
        assert_eq!(c[0], Vec3::new(1.0, 0.0, 0.0));
        assert_eq!(c[3], Vec3::ONE);
        assert!(m.normals.as_ref().unwrap().iter().all(|n| (*n - Vec3::Z).length() < 1e-6));
        assert_eq!(s.objects.len(), 1);
        assert_eq!(s.materials.len(), 1);
    }

    #[test]
    fn binary_big_and_little_endian_match_ascii() {
        let ascii = parse_quiet(p(), QUAD.as_bytes()).unwrap();
        for big in [false, true] {
            let fmt = if big { "binary_big_endian" } else { "binary_little_endian" };
            let mut b = format!(
                "ply\nformat {fmt} 1.0\nelement vertex 4\nproperty double x\nproperty float y\nproperty float z\n\
                 property uchar red\nproperty uchar green\nproperty uchar blue\nproperty short confidence\n\
                 element face 1\nproperty list ushort uint vertex_indices\nproperty int flags\nend_header\n"
            )
            .into_bytes();
            let verts = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]];
            let cols = [[255u8, 0, 0], [0, 255, 0], [0, 0, 255], [255, 255, 255]];
            for (v, c) in verts.iter().zip(cols) {
                let x: f64 = v[0];
                let x = if big { x.to_be_bytes() } else { x.to_le_bytes() };
                b.extend(x);
                for &y in &v[1..] {
                    b.extend(if big { (y as f32).to_be_bytes() } else { (y as f32).to_le_bytes() });
                }
                b.extend(c);
                b.extend(if big { 3i16.to_be_bytes() } else { 3i16.to_le_bytes() });
            }
            b.extend(if big { 4u16.to_be_bytes() } else { 4u16.to_le_bytes() });
            for i in 0..4u32 {
                b.extend(if big { i.to_be_bytes() } else { i.to_le_bytes() });
            }
            b.extend(7i32.to_le_bytes());
            let bin = parse_quiet(p(), &b).unwrap();
            assert_eq!(bin.meshes[0], ascii.meshes[0], "{fmt}");
            // Truncating the binary body is an error naming the element.
            let e = parse_quiet(p(), &b[..b.len() - 6]).unwrap_err().to_string();
            assert!(e.contains("quad.ply") && e.contains("face"), "{e}");
        }
    }

    #[test]
    fn bad_input_names_the_place() {
        let huge = QUAD.replace("element vertex 4", "element vertex 99999999999999");
        assert!(parse_quiet(p(), huge.as_bytes()).unwrap_err().to_string().contains("quad.ply"));

        let bad_type = QUAD.replace("property float y", "property flot y");
        let e = parse_quiet(p(), bad_type.as_bytes()).unwrap_err().to_string();
        assert!(e.contains("quad.ply:6") && e.contains("flot"), "{e}");

        let out_of_range = QUAD.replace("4 0 1 2 3 7", "4 0 1 2 9 7");
        let e = parse_quiet(p(), out_of_range.as_bytes()).unwrap_err().to_string();
        assert!(e.contains("line 20") && e.contains("out of range"), "{e}");

        let nan = QUAD.replace("1 1 0 0 0 255 1", "1 nan 0 0 0 255 1");
        let e = parse_quiet(p(), nan.as_bytes()).unwrap_err().to_string();
        assert!(e.contains("line 18") && e.contains("non-finite"), "{e}");

        let lying = QUAD.replace("element vertex 4", "element vertex 5");
        let e = parse_quiet(p(), lying.as_bytes()).unwrap_err().to_string();
        assert!(e.contains("quad.ply") && e.contains("line 20"), "{e}");

        let short = QUAD.replace("element vertex 4", "element vertex 3");
        assert!(parse_quiet(p(), short.as_bytes()).is_err());

        let truncated = &QUAD[..QUAD.len() - 12];
        let e = parse_quiet(p(), truncated.as_bytes()).unwrap_err().to_string();
        assert!(e.contains("truncated") || e.contains("row ends"), "{e}");

        let e = parse_quiet(p(), b"ply\nformat ascii 1.0\nelement vertex 1\n").unwrap_err().to_string();
        assert!(e.contains("end_header"), "{e}");
        let e = parse_quiet(p(), b"OFF\n").unwrap_err().to_string();
        assert!(e.contains("quad.ply:1"), "{e}");
    }

    #[test]
    fn header_counts_the_body_cannot_hold_are_errors_at_once() {
        // 2^64 − 1 rows of an element without properties: nothing to read, no endless loop.
        let mut f = b"ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n\
                     property float z\nelement junk 18446744073709551615\nend_header\n"
            .to_vec();
        f.extend([0u8; 12]);
        // (It reads to its one vertex, a point cloud: the error says so.)
        let e = parse_quiet(p(), &f).unwrap_err().to_string();
        assert!(e.contains("a point cloud (1 vertex, no faces)"), "{e}");
        // A vertex count far beyond the body: refused before reading.
        let f = b"ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n\
                  property float y\nproperty float z\nend_header\n\0\0\0\0";
        let e = parse_quiet(p(), f).unwrap_err().to_string();
        assert!(e.contains("declares 4000000000 rows") && e.contains(":3"), "{e}");
        let f = b"ply\nformat ascii 1.0\nelement vertex 1000000\nproperty float x\nproperty float y\n\
                  property float z\nend_header\n0 0 0\n";
        assert!(parse_quiet(p(), f).unwrap_err().to_string().contains("ends after 1 of the 1000000 rows"));
    }

    #[test]
    fn header_lines_of_unknown_keywords_are_skipped_with_a_warning() {
        // An older exporter's free-text line, as assimp and Blender accept it.
        let old = QUAD.replace("comment test\n", "Created by SomeScanner 1.0\ncomment test\n");
        let mut warnings = Vec::new();
        let s = parse(p(), old.as_bytes(), &mut warnings).unwrap();
        assert_eq!(s.meshes[0], parse_quiet(p(), QUAD.as_bytes()).unwrap().meshes[0]);
        assert_eq!(
            warnings,
            ["quad.ply:3: header line 'Created by SomeScanner 1.0' has an unknown keyword 'Created'; skipped"]
        );
        // Body lines still count from the real header length.
        let bad = old.replace("4 0 1 2 3 7", "4 0 1 2 9 7");
        assert!(parse_quiet(p(), bad.as_bytes()).unwrap_err().to_string().contains("line 21"));
        // Many such lines: four reported, the rest counted.
        let many = QUAD.replace("comment test\n", &"junk\n".repeat(10));
        let mut warnings = Vec::new();
        parse(p(), many.as_bytes(), &mut warnings).unwrap();
        assert_eq!(warnings.len(), 5, "{warnings:?}");
        assert_eq!(warnings[4], "quad.ply: 6 more header lines of unknown keywords skipped");
        // What cannot be read is still refused, naming the line.
        for (text, needle) in [
            (QUAD.replace("format ascii 1.0", "format ascii_le 1.0"), "quad.ply:2: unknown PLY format \"ascii_le\""),
            (
                QUAD.replace("format ascii 1.0\n", "format ascii 1.0\nproperty float w\n"),
                "quad.ply:3: property before any element",
            ),
            (QUAD.replace("format ascii 1.0\n", ""), "quad.ply:2: header has no 'format' line"),
            (
                QUAD.replace("element vertex 4", "element vertex four"),
                "quad.ply:4: element 'vertex' has a bad count 'four'",
            ),
            (QUAD.replace("end_header\n", ""), "end_header"),
        ] {
            let e = parse_quiet(p(), text.as_bytes()).unwrap_err().to_string();
            assert!(e.contains(needle), "{needle}: {e}");
        }
    }

    #[test]
    fn a_second_vertex_or_face_element_is_an_error_naming_both_lines() {
        // Found by fuzzing (issue 9): the second 'vertex' element was read with the first
        // one's property roles and indexed past its row.
        let f = b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n\
                  property float u\nelement vertex 1\nproperty float x\nend_header\n0 0 0 0\n0\n";
        let e = parse_quiet(p(), f).unwrap_err().to_string();
        assert!(e.contains(":8") && e.contains("element 'vertex' is declared twice (first on line 3)"), "{e}");
        let f = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n\
                  element face 0\nproperty list uchar int vertex_indices\nelement face 0\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
        assert!(parse_quiet(p(), f).unwrap_err().to_string().contains("element 'face' is declared twice"));
    }
}
