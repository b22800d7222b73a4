//! The bad-input catalogue (issue 9): every hostile or broken input we know of, across formats
//! and settings, with its exact outcome — an error on standard error naming the file and the
//! line or field, exit code 2 and no output file; or a documented recovery (exit 0, a warning,
//! an image). Each case runs the real `lambert` binary in a fresh folder, under a watchdog (a
//! hang fails the case), and must never panic.
//!
//! `docs/reliability.md` lists the same cases in its "Bad-input catalogue" table; a test checks
//! that every case is there. `LAMBERT_PRINT_CATALOGUE=1 cargo test -p lambert-cli --test
//! catalogue -- --nocapture` prints the table's rows.

use std::io::Write as _;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// What a case must produce.
enum Outcome {
    /// Exit 2, no output file, and standard error naming every needle.
    Error(&'static [&'static str]),
    /// Exit 0, an output image, and standard error (the warnings) naming every needle.
    Recovered(&'static [&'static str]),
}

struct Case {
    name: &'static str,
    /// What the input is, for the documentation table.
    what: &'static str,
    /// Files to write, the first one being the scene rendered (unless `args` say otherwise).
    files: Vec<(&'static str, Vec<u8>)>,
    /// Extra arguments after `render <first file> -o out.png --width 16 --height 12`; or the
    /// whole command line when it starts with a subcommand.
    args: Vec<String>,
    env: Vec<(&'static str, &'static str)>,
    outcome: Outcome,
}

fn case(name: &'static str, what: &'static str, files: Vec<(&'static str, Vec<u8>)>, outcome: Outcome) -> Case {
    Case { name, what, files, args: vec![], env: vec![], outcome }
}

fn text(s: &str) -> Vec<u8> {
    s.as_bytes().to_vec()
}

const TRI: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
const CAMERA: &str = "[[camera]]\neye = [0, 0, 4]\nlook_at = [0, 0, 0]\n";
const PLY_HEAD: &str =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";

fn scene(body: &str) -> Vec<u8> {
    text(&format!("{CAMERA}{body}"))
}

fn sphere_scene(extra: &str) -> Vec<u8> {
    scene(&format!("[[object]]\nshape = \"sphere\"\n{extra}"))
}

fn png(w: u32, h: u32) -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("t.png");
    let img = lambert::image::Image::from_vec(w, h, vec![[200u8, 100, 50]; (w * h) as usize]).unwrap();
    lambert::image::io::write_png_rgb8(&p, &img).unwrap();
    std::fs::read(p).unwrap()
}

fn base64(data: &[u8]) -> String {
    const A: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for c in data.chunks(3) {
        let n = (c[0] as u32) << 16 | (*c.get(1).unwrap_or(&0) as u32) << 8 | *c.get(2).unwrap_or(&0) as u32;
        for i in 0..4 {
            out.push(if i <= c.len() { A[(n >> (18 - 6 * i) & 63) as usize] as char } else { '=' });
        }
    }
    out
}

/// One triangle's positions (36 bytes) and indices (6 bytes, padded to 8) as a base64 buffer.
fn triangle_buffer() -> String {
    let floats: [f32; 9] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    let mut bytes: Vec<u8> = floats.iter().flat_map(|f| f.to_le_bytes()).collect();
    bytes.extend([0u8, 0, 1, 0, 2, 0, 0, 0]);
    format!("data:application/octet-stream;base64,{}", base64(&bytes))
}

/// A one-triangle glTF; `accessors`, `views`, `primitive`, `nodes` and `extra` replace its parts.
fn gltf(
    accessors: Option<&str>,
    views: Option<&str>,
    primitive: Option<&str>,
    nodes: Option<&str>,
    extra: &str,
) -> Vec<u8> {
    let accessors = accessors.unwrap_or(
        r#"[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},
            {"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}]"#,
    );
    let views = views.unwrap_or(r#"[{"buffer":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":6}]"#);
    let primitive = primitive.unwrap_or(r#"{"attributes":{"POSITION":0},"indices":1}"#);
    let nodes = nodes.unwrap_or(r#""nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}]"#);
    text(&format!(
        r#"{{"asset":{{"version":"2.0"}},"buffers":[{{"byteLength":44,"uri":"{}"}}],"bufferViews":{views},
        "accessors":{accessors},"meshes":[{{"primitives":[{primitive}]}}],{nodes}{extra}}}"#,
        triangle_buffer()
    ))
}

fn glb(json: &[u8], version: u32, declared_len: Option<u32>, first_chunk: u32) -> Vec<u8> {
    let mut json = json.to_vec();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let len = 12 + 8 + json.len() as u32;
    let mut out = b"glTF".to_vec();
    out.extend(version.to_le_bytes());
    out.extend(declared_len.unwrap_or(len).to_le_bytes());
    out.extend((json.len() as u32).to_le_bytes());
    out.extend(first_chunk.to_le_bytes());
    out.extend(json);
    out
}

fn gz(data: &[u8]) -> Vec<u8> {
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    e.write_all(data).unwrap();
    e.finish().unwrap()
}

fn cases() -> Vec<Case> {
    use Outcome::{Error as E, Recovered as R};
    let mut c = vec![
        // ---- OBJ and MTL
        case("obj-nan-vertex", "OBJ `v nan 0 0`", vec![("m.obj", text("v 0 0 0\nv nan 0 0\n"))], E(&["m.obj:2", "non-finite"])),
        case("obj-inf-vertex", "OBJ `v inf 0 0`", vec![("m.obj", text("v inf 0 0\n"))], E(&["m.obj:1", "non-finite"])),
        case("obj-short-vertex", "OBJ `v 1 2`", vec![("m.obj", text("v 1 2\n"))], E(&["m.obj:1", "'v' needs"])),
        case("obj-w-zero", "OBJ vertex weight 0", vec![("m.obj", text("v 1 2 3 0\n"))], E(&["m.obj:1", "weight w is 0"])),
        case("obj-index-past-end", "OBJ face index past the vertices", vec![("m.obj", text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n"))], E(&["m.obj:4", "out of range", "3 vertices"])),
        case("obj-index-zero", "OBJ face index 0", vec![("m.obj", text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"))], E(&["m.obj:4", "index 0"])),
        case("obj-negative-index-past-start", "OBJ relative index before the first vertex", vec![("m.obj", text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n"))], E(&["m.obj:4", "out of range"])),
        case("obj-face-two-vertices", "OBJ face of two vertices", vec![("m.obj", text("v 0 0 0\nv 1 0 0\nf 1 2\n"))], E(&["m.obj:3", "at least 3"])),
        case("obj-face-not-integer", "OBJ face index `x`", vec![("m.obj", text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"))], E(&["m.obj:4", "not an integer"])),
        case("obj-uv-index-past-end", "OBJ `f 1/9 …` with one `vt`", vec![("m.obj", text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/9 2/1 3/1\n"))], E(&["m.obj:5", "texture coordinates"])),
        case("obj-no-faces", "OBJ with vertices only", vec![("m.obj", text("v 0 0 0\nv 1 0 0\n"))], E(&["m.obj", "no faces"])),
        case("obj-empty", "empty OBJ", vec![("m.obj", text("\n  \n"))], E(&["m.obj", "empty"])),
        case("obj-huge-coordinates", "OBJ at 10³⁰", vec![("m.obj", text("v 1e30 0 0\nv 0 1e30 0\nv 0 0 1e30\nf 1 2 3\n"))], E(&["m.obj", "too large to frame"])),
        case("obj-mtllib-missing", "`mtllib` naming a missing file", vec![("m.obj", text(&format!("mtllib nope.mtl\n{TRI}")))], E(&["m.obj:1", "nope.mtl", "not found"])),
        case("obj-mtllib-outside", "`mtllib ../x.mtl`", vec![("m.obj", text(&format!("mtllib ../x.mtl\n{TRI}")))], E(&["m.obj:1", "outside the scene's folder"])),
        case("obj-mtllib-device", "`mtllib /dev/zero`", vec![("m.obj", text(&format!("mtllib /dev/zero\n{TRI}")))], E(&["m.obj:1", "outside the scene's folder"])),
        case("obj-usemtl-undefined", "`usemtl` naming no material of the library", vec![("m.obj", text(&format!("mtllib m.mtl\nusemtl nope\n{TRI}"))), ("m.mtl", text("newmtl a\n"))], E(&["m.obj:2", "nope", "not defined"])),
        case("mtl-ns-negative", "MTL `Ns -10`", vec![("m.obj", text(&format!("mtllib m.mtl\nusemtl a\n{TRI}"))), ("m.mtl", text("newmtl a\nNs -10\n"))], R(&["m.mtl:2", "Ns"])),
        case("mtl-kd-negative", "MTL `Kd -1 0.5 2`", vec![("m.obj", text(&format!("mtllib m.mtl\nusemtl a\n{TRI}"))), ("m.mtl", text("newmtl a\nKd -1 0.5 2\n"))], R(&["m.mtl:2", "Kd"])),
        case("mtl-d-above-one", "MTL `d 1.5`", vec![("m.obj", text(&format!("mtllib m.mtl\nusemtl a\n{TRI}"))), ("m.mtl", text("newmtl a\nd 1.5\n"))], R(&["m.mtl:2"])),
        case("mtl-texture-missing", "MTL `map_Kd` naming a missing file", vec![("m.obj", text(&format!("mtllib m.mtl\nusemtl a\n{TRI}"))), ("m.mtl", text("newmtl a\nmap_Kd nope.png\n"))], E(&["m.mtl:2", "nope.png", "not found"])),
        case("mtl-texture-outside", "MTL `map_Kd ../x.png`", vec![("m.obj", text(&format!("mtllib m.mtl\nusemtl a\n{TRI}"))), ("m.mtl", text("newmtl a\nmap_Kd ../x.png\n"))], E(&["m.mtl:2", "outside the scene's folder"])),
        case("mtl-texture-garbage", "MTL texture that is not an image", vec![("m.obj", text(&format!("mtllib m.mtl\nusemtl a\n{TRI}"))), ("m.mtl", text("newmtl a\nmap_Kd t.png\n")), ("t.png", text("not a png"))], E(&["t.png", "cannot"])),
        case("mtl-texture-huge-header", "PNG header claiming 40000 × 40000", vec![("m.obj", text(&format!("mtllib m.mtl\nusemtl a\n{TRI}"))), ("m.mtl", text("newmtl a\nmap_Kd t.png\n")), ("t.png", huge_png_header())], E(&["t.png", "40000×40000", "exceeds"])),
        case("mtl-clamp-option", "MTL `map_Kd -clamp on t.png`", vec![("m.obj", text(&format!("mtllib m.mtl\nusemtl a\n{TRI}"))), ("m.mtl", text("newmtl a\nmap_Kd -clamp on t.png\n")), ("t.png", png(2, 2))], R(&[])),
        case("mtl-windows-path", "MTL `map_Kd C:\\Users\\me\\t.png`", vec![("m.obj", text(&format!("mtllib m.mtl\nusemtl a\n{TRI}"))), ("m.mtl", text("newmtl a\nmap_Kd C:\\Users\\me\\t.png\n")), ("t.png", png(2, 2))], R(&["m.mtl:2", "not found; using"])),
        case("mtl-texture-option-malformed", "MTL `map_Kd -s abc t.png`", vec![("m.obj", text(&format!("mtllib m.mtl\nusemtl a\n{TRI}"))), ("m.mtl", text("newmtl a\nmap_Kd -s abc t.png\n")), ("t.png", png(2, 2))], R(&["m.mtl:2", "'-s' needs a number, found 'abc'"])),
        case("mtl-illum-unknown", "MTL `illum 12`", vec![("m.obj", text(&format!("mtllib m.mtl\nusemtl a\n{TRI}"))), ("m.mtl", text("newmtl a\nillum 12\n"))], R(&["m.mtl:2", "illum", "found '12'; using 2"])),
        // ---- PLY
        case("ply-bad-magic", "PLY not starting with `ply`", vec![("m.ply", text("plx\nformat ascii 1.0\nend_header\n"))], E(&["m.ply:1", "not a PLY file"])),
        case("ply-unknown-type", "PLY property type `flaot`", vec![("m.ply", text("ply\nformat ascii 1.0\nelement vertex 1\nproperty flaot x\nend_header\n0\n"))], E(&["m.ply:4", "flaot"])),
        case("ply-unknown-header-line", "PLY header line `Created by Scanner 2.1`", vec![("m.ply", text(&format!("{PLY_HEAD}element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").replace("format ascii 1.0\n", "format ascii 1.0\nCreated by Scanner 2.1\n")))], R(&["m.ply:3", "unknown keyword 'Created'"])),
        case("ply-vertexs", "PLY `element vertexs`", vec![("m.ply", text("ply\nformat ascii 1.0\nelement vertexs 3\nproperty float x\nend_header\n"))], E(&["m.ply", "no 'vertex' element", "did you mean 'vertex'"])),
        case("ply-no-z", "PLY vertex without `z`", vec![("m.ply", text("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n"))], E(&["m.ply:3", "'z'"])),
        case("ply-point-cloud", "PLY of vertices and no faces", vec![("m.ply", text(&format!("{PLY_HEAD}end_header\n0 0 0\n1 0 0\n0 1 0\n")))], E(&["m.ply", "point cloud", "3 vertices"])),
        case("ply-not-a-number", "ASCII PLY value `x`", vec![("m.ply", text(&format!("{PLY_HEAD}end_header\n0 0 0\n1 0 0\n0 1 x\n")))], E(&["m.ply", "line 10", "'x' is not a number"])),
        case("ply-truncated", "ASCII PLY cut short", vec![("m.ply", text(&format!("{PLY_HEAD}element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n")))], E(&["m.ply:3", "ends after 2 of the 3 rows"])),
        case("ply-index-past-end", "PLY face index past the vertices", vec![("m.ply", text(&format!("{PLY_HEAD}element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n")))], E(&["m.ply", "line 13", "out of range"])),
        case("ply-inf-vertex", "PLY vertex `inf`", vec![("m.ply", text(&format!("{PLY_HEAD}element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n")))], E(&["m.ply", "line 11", "non-finite"])),
        case("ply-data-after-last", "PLY body longer than its counts", vec![("m.ply", text(&format!("{PLY_HEAD}element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n")))], E(&["m.ply", "data after the last element"])),
        case("ply-binary-lying-count", "binary PLY declaring 10⁹ vertices in 36 bytes", vec![("m.ply", [&b"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n"[..], &[0u8; 36]].concat())], E(&["m.ply:3", "declares 1000000000 rows"])),
        case("ply-binary-truncated-face", "binary PLY face cut short", vec![("m.ply", [&b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"[..], &[0u8; 36], &[3u8, 0, 0]].concat())], E(&["m.ply", "face", "truncated"])),
        case("ply-empty-element-2^64", "binary PLY element of 2⁶⁴ − 1 rows without properties", vec![("m.ply", [&b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nelement junk 18446744073709551615\nend_header\n"[..], &[0u8; 12], &1f32.to_le_bytes(), &[0u8; 12], &1f32.to_le_bytes(), &[0u8; 4], &[3u8, 0, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0]].concat())], R(&[])),
        case("ply-gz-corrupt", "`.ply.gz` that is not gzip", vec![("m.ply.gz", text("not gzip at all"))], E(&["m.ply.gz", "cannot decompress"])),
    ];
    let mut bomb = case(
        "ply-gz-bomb",
        "`.ply.gz` inflating past the limit (limit lowered to 1 MiB)",
        vec![("m.ply.gz", gz(&vec![b' '; 3 << 20]))],
        E(&["m.ply.gz", "inflates to more than 1 MiB", "LAMBERT_MAX_INFLATED_MIB"]),
    );
    bomb.env = vec![("LAMBERT_MAX_INFLATED_MIB", "1")];
    c.push(bomb);
    let mut k = case(
        "limit-image-pixels-lowered",
        "a 16 × 12 render with `LAMBERT_MAX_IMAGE_PIXELS=100`",
        vec![("s.toml", sphere_scene(""))],
        E(&["192 pixels exceeds the limit of 100", "LAMBERT_MAX_IMAGE_PIXELS"]),
    );
    k.env = vec![("LAMBERT_MAX_IMAGE_PIXELS", "100")];
    c.push(k);
    let mut k = case(
        "limit-gltf-placements-lowered",
        "two placements with `LAMBERT_MAX_GLTF_PLACEMENTS=1`",
        vec![(
            "m.gltf",
            gltf(None, None, None, Some(r#""nodes":[{"mesh":0},{"mesh":0}],"scenes":[{"nodes":[0,1]}]"#), ""),
        )],
        E(&["m.gltf", "2 placements", "LAMBERT_MAX_GLTF_PLACEMENTS"]),
    );
    k.env = vec![("LAMBERT_MAX_GLTF_PLACEMENTS", "1")];
    c.push(k);
    c.push(case("ply-gz-ok", "a valid `.ply.gz`", vec![("m.ply.gz", gz(format!("{PLY_HEAD}element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n").as_bytes()))], R(&[])));
    // ---- glTF and GLB
    let float_indices = r#"[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},{"bufferView":0,"componentType":5126,"count":3,"type":"SCALAR"}]"#;
    c.extend([
        case("gltf-invalid-json", "glTF with a trailing comma", vec![("m.gltf", text("{\n\"asset\": {\"version\": \"2.0\"},\n}\n"))], E(&["m.gltf:3", "invalid glTF JSON"])),
        case("gltf-version-1", "glTF 1.0", vec![("m.gltf", text(r#"{"asset":{"version":"1.0"},"meshes":{"m":{}}}"#))], E(&["m.gltf", "asset.version", "glTF 1.0 is not supported"])),
        case("gltf-float-indices", "index accessor of FLOAT", vec![("m.gltf", gltf(Some(float_indices), None, None, None, ""))], E(&["m.gltf", "indices must be unsigned integer scalars"])),
        case("gltf-small-stride", "`byteStride` 4 for VEC3 floats", vec![("m.gltf", gltf(None, Some(r#"[{"buffer":0,"byteLength":36,"byteStride":4},{"buffer":0,"byteOffset":36,"byteLength":6}]"#), None, None, ""))], E(&["m.gltf", "bufferViews[0]", "byteStride 4"])),
        case("gltf-missing-accessor", "attribute naming accessor 9", vec![("m.gltf", gltf(None, None, Some(r#"{"attributes":{"POSITION":9}}"#), None, ""))], E(&["m.gltf", "meshes[0].primitives[0]", "accessor 9"])),
        case("gltf-sparse-huge", "sparse accessor of 2³¹ − 1 elements, no buffer view", vec![("m.gltf", gltf(Some(r#"[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},{"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"},{"componentType":5126,"count":2147483647,"type":"VEC3","sparse":{"count":1,"indices":{"bufferView":1,"componentType":5123},"values":{"bufferView":0}}}]"#), None, Some(r#"{"attributes":{"POSITION":0,"NORMAL":2},"indices":1}"#), None, ""))], E(&["m.gltf", "accessors[2]", "no buffer view", "limit"])),
        case("gltf-accessor-past-view", "accessor of 300 elements in a 36-byte view", vec![("m.gltf", gltf(Some(r#"[{"bufferView":0,"componentType":5126,"count":300,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},{"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}]"#), None, None, None, ""))], E(&["m.gltf", "accessors[0]", "needs bytes 0..3600 of buffer view 0"])),
        case("gltf-view-past-buffer", "buffer view past its buffer", vec![("m.gltf", gltf(None, Some(r#"[{"buffer":0,"byteLength":36},{"buffer":0,"byteOffset":40,"byteLength":6}]"#), None, None, ""))], E(&["m.gltf", "bufferViews[1]", "past its buffer"])),
        case("gltf-buffer-missing", "buffer URI naming a missing file", vec![("m.gltf", text(&String::from_utf8(gltf(None, None, None, None, "")).unwrap().replacen(&triangle_buffer(), "nope.bin", 1)))], E(&["m.gltf", "buffers[0].uri", "not found"])),
        case("gltf-buffer-outside", "buffer URI `%2e%2e/secret.bin`", vec![("m.gltf", text(&String::from_utf8(gltf(None, None, None, None, "")).unwrap().replacen(&triangle_buffer(), "%2e%2e/secret.bin", 1)))], E(&["m.gltf", "buffers[0].uri", "outside the scene's folder"])),
        case("gltf-buffer-network", "buffer URI `https://…`", vec![("m.gltf", text(&String::from_utf8(gltf(None, None, None, None, "")).unwrap().replacen(&triangle_buffer(), "https://example.com/b.bin", 1)))], E(&["m.gltf", "buffers[0].uri", "never fetches"])),
        case("gltf-buffer-bad-base64", "buffer data: URI with broken base64", vec![("m.gltf", text(&String::from_utf8(gltf(None, None, None, None, "")).unwrap().replacen(&triangle_buffer(), "data:application/octet-stream;base64,@@@@", 1)))], E(&["m.gltf", "buffers[0]", "base64"])),
        case("gltf-buffer-short", "buffer shorter than its byteLength", vec![("m.gltf", text(&String::from_utf8(gltf(None, None, None, None, "")).unwrap().replacen("\"byteLength\":44", "\"byteLength\":4400", 1)))], E(&["m.gltf", "buffers[0]", "fewer than its byteLength"])),
        case("gltf-image-garbage", "image data: URI that is not an image", vec![("m.gltf", gltf(None, None, None, None, r#","images":[{"uri":"data:image/png;base64,AAAA"}],"textures":[{"source":0}]"#))], E(&["m.gltf", "images[0]", "cannot decode"])),
        case("gltf-billion-laughs", "40 nodes each naming the next twice (2⁴⁰ placements)", vec![("m.gltf", gltf(None, None, None, Some(&laughs()), ""))], E(&["m.gltf", "placements"])),
        case("gltf-cycle-no-scene", "node cycle and no scenes", vec![("m.gltf", gltf(None, None, None, Some(r#""nodes":[{"mesh":0,"children":[1]},{"children":[0]}]"#), ""))], E(&["m.gltf", "cycle"])),
        case("gltf-points-only", "glTF of POINTS primitives only", vec![("m.gltf", gltf(None, None, Some(r#"{"attributes":{"POSITION":0},"mode":0}"#), None, ""))], E(&["m.gltf", "only 1 primitive(s) of points or lines"])),
        case("gltf-lines-and-triangles", "LINES beside triangles", vec![("m.gltf", text(&String::from_utf8(gltf(None, None, Some(r#"{"attributes":{"POSITION":0},"indices":1},{"attributes":{"POSITION":0},"mode":1}"#), None, "")).unwrap()))], R(&["m.gltf", "skipped 1 primitive(s)"])),
        case("gltf-light-negative", "KHR light of intensity −5 and inner cone > outer", vec![("m.gltf", gltf(None, None, None, Some(r#""nodes":[{"mesh":0},{"extensions":{"KHR_lights_punctual":{"light":0}},"translation":[0,0,3]}],"scenes":[{"nodes":[0,1]}]"#), r#","extensionsUsed":["KHR_lights_punctual"],"extensions":{"KHR_lights_punctual":{"lights":[{"type":"spot","intensity":-5,"spot":{"innerConeAngle":0.7,"outerConeAngle":0.3}}]}}"#))], R(&["intensity", "cone"])),
        case("gltf-extension-required-unknown", "`extensionsRequired` naming `EXT_imaginary`", vec![("m.gltf", gltf(None, None, None, None, r#","extensionsUsed":["EXT_imaginary"],"extensionsRequired":["EXT_imaginary"]"#))], E(&["m.gltf", "extensionsRequired", "requires EXT_imaginary"])),
        case("gltf-extension-used-unknown", "`extensionsUsed` naming `EXT_imaginary`", vec![("m.gltf", gltf(None, None, None, None, r#","extensionsUsed":["EXT_imaginary"]"#))], R(&["m.gltf", "extensionsUsed", "does not read EXT_imaginary"])),
        case("gltf-node-infinite-matrix", "node scaled by 10³⁰ (singular world matrix)", vec![("m.gltf", gltf(None, None, None, Some(r#""nodes":[{"mesh":0},{"mesh":0,"scale":[1e30,1e30,1e30]}],"scenes":[{"nodes":[0,1]}]"#), ""))], R(&["nodes[1]"])),
        case("gltf-node-projective-matrix", "node matrix with last row (0, 0, 0.5, 1)", vec![("m.gltf", gltf(None, None, None, Some(r#""nodes":[{"mesh":0,"matrix":[1,0,0,0, 0,1,0,0, 0,0,1,0.5, 0,0,0,1]}],"scenes":[{"nodes":[0]}]"#), ""))], R(&["nodes[0]", "projective"])),
        case("glb-truncated", "GLB cut short", vec![("m.glb", glb(&gltf(None, None, None, None, ""), 2, Some(100_000), 0x4E4F_534A))], E(&["m.glb", "invalid GLB container", "100000 bytes"])),
        case("glb-version-1", "GLB version 1", vec![("m.glb", glb(&gltf(None, None, None, None, ""), 1, None, 0x4E4F_534A))], E(&["m.glb", "GLB version 1"])),
        case("glb-first-chunk-not-json", "GLB whose first chunk is not JSON", vec![("m.glb", glb(&gltf(None, None, None, None, ""), 2, None, 0x004E_4942))], E(&["m.glb", "not JSON"])),
        case("glb-ok", "a valid GLB", vec![("m.glb", glb(&gltf(None, None, None, None, ""), 2, None, 0x4E4F_534A))], R(&[])),
    ]);
    // ---- scene files
    c.extend([
        case("toml-empty", "empty scene file", vec![("s.toml", text("\n"))], E(&["s.toml", "the file is empty"])),
        case("toml-syntax", "TOML syntax error", vec![("s.toml", scene("[[object]\n"))], E(&["s.toml:4"])),
        case("toml-non-utf8", "scene file with byte 0xFF", vec![("s.toml", [&scene("# ")[..], &[0xFF, b'\n']].concat())], E(&["s.toml:4", "not UTF-8"])),
        case("toml-no-camera", "scene without a camera", vec![("s.toml", text("[[object]]\nshape = \"sphere\"\n"))], E(&["s.toml", "no camera"])),
        case("toml-unknown-field", "object field `radus`", vec![("s.toml", sphere_scene("radus = 2\n"))], E(&["s.toml:6", "radus"])),
        case("toml-unknown-shape", "`shape = \"spere\"`", vec![("s.toml", scene("[[object]]\nshape = \"spere\"\n"))], E(&["s.toml:5", "spere"])),
        case("toml-negative-radius", "sphere of radius −1", vec![("s.toml", sphere_scene("radius = -1\n"))], E(&["s.toml:6", "radius"])),
        case("toml-eye-huge", "camera eye at 3·10³⁸", vec![("s.toml", text("[[camera]]\neye = [3e38, 0, 0]\nlook_at = [0, 0, 0]\n[[object]]\nshape = \"sphere\"\n"))], E(&["s.toml:2", "camera[0].eye"])),
        case("toml-eye-nan", "camera eye `nan`", vec![("s.toml", text("[[camera]]\neye = [nan, 0, 4]\nlook_at = [0, 0, 0]\n[[object]]\nshape = \"sphere\"\n"))], E(&["s.toml:2", "eye"])),
        case("toml-eye-equals-look-at", "eye equal to look_at", vec![("s.toml", text("[[camera]]\neye = [0, 0, 0]\nlook_at = [0, 0, 0]\n[[object]]\nshape = \"sphere\"\n"))], E(&["s.toml:3", "camera[0].look_at", "eye point equals look-at point"])),
        case("toml-unknown-material", "object naming an undefined material", vec![("s.toml", sphere_scene("material = \"nope\"\n"))], E(&["s.toml:6", "nope"])),
        case("toml-mesh-missing", "`mesh` naming a missing file", vec![("s.toml", scene("[[object]]\nmesh = \"nope.obj\"\n"))], E(&["s.toml:5", "nope.obj", "not found"])),
        case("toml-mesh-broken", "`mesh` naming a broken OBJ", vec![("s.toml", scene("[[object]]\nmesh = \"m.obj\"\n")), ("m.obj", text("v 0 0 0\nf 1 2 3\n"))], E(&["s.toml:5", "m.obj:2"])),
        case("toml-texture-outside", "texture `../x.png`", vec![("s.toml", scene("[[material]]\nname = \"m\"\ndiffuse_texture = \"../x.png\"\n[[object]]\nshape = \"sphere\"\nmaterial = \"m\"\n"))], E(&["s.toml:6", "diffuse_texture", "outside the scene's folder"])),
        case("toml-texture-etc-passwd", "texture `/etc/passwd`", vec![("s.toml", scene("[[material]]\nname = \"m\"\ndiffuse_texture = \"/etc/passwd\"\n[[object]]\nshape = \"sphere\"\nmaterial = \"m\"\n"))], E(&["s.toml:6", "outside the scene's folder"])),
        case("toml-texture-network", "texture `http://…`", vec![("s.toml", scene("[[material]]\nname = \"m\"\ndiffuse_texture = \"http://example.com/t.png\"\n[[object]]\nshape = \"sphere\"\nmaterial = \"m\"\n"))], E(&["s.toml:6", "never fetches"])),
        case("toml-render-typo", "`[render]` key `widht`", vec![("s.toml", text(&format!("[render]\nwidht = 10\n{CAMERA}[[object]]\nshape = \"sphere\"\n")))], E(&["s.toml:2", "widht", "did you mean 'width'"])),
        case("toml-render-wrong-type", "`[render] spp = \"four\"`", vec![("s.toml", text(&format!("[render]\nspp = \"four\"\n{CAMERA}[[object]]\nshape = \"sphere\"\n")))], E(&["s.toml:2", "spp"])),
        case("toml-negative-background", "background −1", vec![("s.toml", text(&format!("background = [-1, 0, 0]\n{CAMERA}[[object]]\nshape = \"sphere\"\n")))], E(&["s.toml", "background"])),
        case("toml-max-depth-64-glass", "two nested glass spheres at `max_depth = 64`", vec![("s.toml", text(&format!("[render]\nrenderer = \"raytrace\"\nmax_depth = 64\n{CAMERA}[[material]]\nname = \"g\"\ndiffuse = [0, 0, 0]\ntransparency = 1\nior = 1.5\nreflectivity = 1\n[[light]]\ntype = \"point\"\nposition = [0, 3, 3]\n[[object]]\nshape = \"sphere\"\nmaterial = \"g\"\n[[object]]\nshape = \"sphere\"\nradius = 0.5\nmaterial = \"g\"\n")))], R(&[])),
    ]);
    // ---- settings and command line
    let settings = |name, what, args: &[&str], outcome| {
        let mut k = case(name, what, vec![("s.toml", sphere_scene(""))], outcome);
        k.args = args.iter().map(|s| s.to_string()).collect();
        k
    };
    let s = vec![
        settings(
            "set-seed-beyond-i64",
            "`--set seed=18446744073709551615`",
            &["--set", "seed=18446744073709551615"],
            E(&["seed"]),
        ),
        settings("set-unknown-key", "`--set widht=3`", &["--set", "widht=3"], E(&["widht", "did you mean 'width'"])),
        settings("set-no-equals", "`--set width`", &["--set", "width"], E(&["key=value"])),
        settings("threads-100000", "`-t 100000`", &["-t", "100000"], E(&["threads", "1024"])),
        settings(
            "bsp-candidates-1e9",
            "`--set bsp_candidates=1000000000`",
            &["--set", "bsp_candidates=1000000000"],
            E(&["bsp_candidates"]),
        ),
        settings("width-zero", "`--width 0`", &["--width", "0"], E(&["width"])),
        settings("width-40000", "`--width 40000`", &["--width", "40000"], E(&["width", "32768"])),
        settings("spp-1000", "`--spp 1000`", &["--spp", "1000"], E(&["spp"])),
        settings("max-depth-65", "`--set max_depth=65`", &["--set", "max_depth=65"], E(&["max_depth"])),
        settings(
            "unknown-renderer",
            "`--set renderer=pathtracer`",
            &["--set", "renderer=pathtracer"],
            E(&["unknown renderer 'pathtracer'", "raster, raytrace"]),
        ),
        settings("camera-index-9", "`--camera 9` with one camera", &["--camera", "9"], E(&["camera 9 does not exist"])),
        settings(
            "allow-path-missing",
            "`--allow-path nowhere`",
            &["--allow-path", "nowhere"],
            E(&["allow_path", "nowhere"]),
        ),
        settings("unknown-flag", "`--frobnicate`", &["--frobnicate"], E(&["--frobnicate"])),
        settings(
            "output-bad-extension",
            "`-o out.bmp`",
            &["-o", "out.bmp"],
            E(&["out.bmp", "unknown output extension"]),
        ),
    ];
    c.extend(s);
    let mut k = case("output-overwrites-texture", "`-o t.png` where t.png is the scene's texture", vec![("s.toml", scene("[[material]]\nname = \"m\"\ndiffuse_texture = \"t.png\"\n[[object]]\nshape = \"sphere\"\nmaterial = \"m\"\n")), ("t.png", png(2, 2))], E(&["would overwrite the input file", "t.png"]));
    k.args = vec!["-o".into(), "t.png".into()];
    c.push(k);
    let mut k = case(
        "diff-overwrites-input",
        "`lambert diff a.png b.png -o a.png`",
        vec![("a.png", png(2, 2)), ("b.png", png(2, 2))],
        E(&["a.png", "overwrite"]),
    );
    k.args = ["diff", "a.png", "b.png", "-o", "a.png"].iter().map(|s| s.to_string()).collect();
    c.push(k);
    let mut k = case(
        "unsupported-extension",
        "`lambert render model.fbx`",
        vec![("m.fbx", text("Kaydara FBX Binary"))],
        E(&["m.fbx", "unsupported"]),
    );
    k.args = ["render", "m.fbx", "-o", "out.png"].iter().map(|s| s.to_string()).collect();
    c.push(k);
    c
}

/// A PNG signature, an IHDR of 40000 × 40000 RGBA and an IDAT holding a zlib header only.
fn huge_png_header() -> Vec<u8> {
    fn crc32(data: &[u8]) -> u32 {
        let mut c = !0u32;
        for &b in data {
            c ^= b as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 { 0xEDB8_8320 ^ (c >> 1) } else { c >> 1 };
            }
        }
        !c
    }
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    let ihdr = [&40_000u32.to_be_bytes()[..], &40_000u32.to_be_bytes(), &[8, 6, 0, 0, 0]].concat();
    for (kind, body) in [(&b"IHDR"[..], ihdr), (b"IDAT", vec![0x78, 0x9c]), (b"IEND", vec![])] {
        out.extend((body.len() as u32).to_be_bytes());
        let chunk = [kind, &body].concat();
        out.extend(&chunk);
        out.extend(crc32(&chunk).to_be_bytes());
    }
    out
}

/// 40 nodes, each naming the next twice; the last holds the mesh.
fn laughs() -> String {
    let nodes: Vec<String> = (0..40)
        .map(|i| if i < 39 { format!(r#"{{"children":[{},{}]}}"#, i + 1, i + 1) } else { r#"{"mesh":0}"#.into() })
        .collect();
    format!(r#""nodes":[{}],"scenes":[{{"nodes":[0]}}]"#, nodes.join(","))
}

/// Runs one case; returns a description of what went wrong, if anything.
fn run(c: &Case) -> Option<String> {
    let dir = tempfile::tempdir().unwrap();
    let work = dir.path().join("work");
    std::fs::create_dir_all(&work).unwrap();
    for (name, bytes) in &c.files {
        std::fs::write(work.join(name), bytes).unwrap();
    }
    // A file beside the scene folder, for the cases that try to reach it.
    std::fs::write(dir.path().join("secret.bin"), [7u8; 64]).unwrap();
    std::fs::write(dir.path().join("x.mtl"), "newmtl a\n").unwrap();
    std::fs::write(dir.path().join("x.png"), png(2, 2)).unwrap();
    let args: Vec<String> = if c.args.first().is_some_and(|a| ["diff", "render", "info"].contains(&a.as_str())) {
        c.args.clone()
    } else {
        let mut a: Vec<String> = ["render", c.files[0].0, "-o", "out.png", "--width", "16", "--height", "12"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        if c.args.iter().any(|a| a == "--width") {
            a.drain(4..6);
        }
        if let Some(i) = c.args.iter().position(|a| a == "-o") {
            a.drain(2..4);
            a.extend(c.args[i..i + 2].iter().cloned());
            a.extend(c.args[..i].iter().chain(&c.args[i + 2..]).cloned());
        } else {
            a.extend(c.args.iter().cloned());
        }
        a
    };
    let before: Vec<(String, Vec<u8>)> =
        c.files.iter().map(|(n, _)| (n.to_string(), std::fs::read(work.join(n)).unwrap())).collect();
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_lambert"));
    cmd.current_dir(&work)
        .args(&args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .env_remove("LAMBERT_MAX_INFLATED_MIB")
        .env_remove("LAMBERT_MAX_IMAGE_PIXELS")
        .env_remove("LAMBERT_MAX_GLTF_PLACEMENTS")
        .env_remove("LAMBERT_MAX_GLTF_DATALESS_ELEMENTS");
    for (k, v) in &c.env {
        cmd.env(k, v);
    }
    let mut child = cmd.spawn().unwrap();
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > Duration::from_secs(60) {
            child.kill().ok();
            return Some("did not finish in 60 s (a hang)".into());
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let mut stderr = String::new();
    std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut stderr).unwrap();
    if stderr.contains("panicked") {
        return Some(format!("panicked: {stderr}"));
    }
    for (n, bytes) in &before {
        if std::fs::read(work.join(n)).ok().as_ref() != Some(bytes) {
            return Some(format!("input {n} was changed"));
        }
    }
    let leftovers: Vec<String> = std::fs::read_dir(&work)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !c.files.iter().any(|(f, _)| f == n))
        .collect();
    let (code, needles) = match &c.outcome {
        Outcome::Error(n) => (2, n),
        Outcome::Recovered(n) => (0, n),
    };
    if status.code() != Some(code) {
        return Some(format!("exit {:?}, expected {code}; stderr: {stderr}", status.code()));
    }
    if let Some(n) = needles.iter().find(|n| !stderr.contains(*n)) {
        return Some(format!("'{n}' not in stderr: {stderr}"));
    }
    match &c.outcome {
        Outcome::Error(_) if !leftovers.is_empty() => Some(format!("an error left files behind: {leftovers:?}")),
        Outcome::Error(_) if !stderr.starts_with("error: ") => Some(format!("stderr is not an error line: {stderr}")),
        Outcome::Recovered(_) if c.args.first().is_none_or(|a| a != "diff") && !work.join("out.png").is_file() => {
            Some(format!("no image written; stderr: {stderr}"))
        }
        _ => None,
    }
}

#[test]
fn every_bad_input_has_its_exact_outcome() {
    let cases = cases();
    assert!(cases.len() >= 60, "{} cases", cases.len());
    let mut names: Vec<&str> = cases.iter().map(|c| c.name).collect();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), cases.len(), "case names must be unique");
    let failures: Vec<String> = cases.iter().filter_map(|c| run(c).map(|f| format!("{}: {f}", c.name))).collect();
    assert!(failures.is_empty(), "{} of {} cases failed:\n{}", failures.len(), cases.len(), failures.join("\n"));
}

#[test]
fn the_catalogue_is_documented() {
    let doc = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/reliability.md")).unwrap();
    let cases = cases();
    if std::env::var_os("LAMBERT_PRINT_CATALOGUE").is_some() {
        for (i, c) in cases.iter().enumerate() {
            let outcome = match &c.outcome {
                Outcome::Error(n) => format!("exit 2: error naming {}", quote(n)),
                Outcome::Recovered([]) => "exit 0: renders".to_string(),
                Outcome::Recovered(n) => format!("exit 0: renders, warning naming {}", quote(n)),
            };
            println!("| {} | `{}` | {} | {} |", i + 1, c.name, c.what.replace('|', "\\|"), outcome.replace('|', "\\|"));
        }
    }
    let missing: Vec<&str> = cases.iter().map(|c| c.name).filter(|n| !doc.contains(&format!("| `{n}` |"))).collect();
    assert!(missing.is_empty(), "docs/reliability.md's catalogue lacks: {missing:?}");
}

fn quote(needles: &[&str]) -> String {
    needles.iter().map(|n| format!("“{n}”")).collect::<Vec<_>>().join(", ")
}
