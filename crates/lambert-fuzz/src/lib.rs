//! Fuzzing harness for Lambert (issue 9): one function per parser, each turning arbitrary
//! bytes into the files a user would have and calling the public entry points a user hits
//! ([`lambert::load`], [`lambert::RenderSettings::set_assignment`]). After a successful load
//! the scene is prepared and rendered cheaply (a tiny film, one sample, one thread, few
//! bounces) with the rasterizer and the ray tracer, so hostile geometry reaches both: every
//! input when replayed ([`render_every_input`]), one in [`RENDER_ONE_IN`] when fuzzing.
//!
//! Any `Err` is fine. A panic, a hang or a huge allocation is a finding. The `fuzz/` crate
//! at the repository root calls these functions from libFuzzer; `tests/replay.rs` replays
//! the committed seeds and regression inputs through them in `cargo test`.
//!
//! Files go to one temporary directory per process (named with the process id), with one
//! subfolder per target; they are overwritten on each call. Calls of one target must not run
//! concurrently in one process (they share the files); different targets may.

use lambert::{Loaded, Prepared, RenderSettings, Renderer};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// A target: bytes in, nothing out (it panics on a finding).
pub type Target = fn(&[u8]);

/// The targets, by name (the `fuzz/fuzz_targets/<name>.rs` files and the folders of
/// `fuzz/seeds/` and `fuzz/regressions/`).
pub const TARGETS: &[(&str, Target)] = &[
    ("obj", obj),
    ("ply", ply),
    ("ply_gz", ply_gz),
    ("gltf", gltf),
    ("glb", glb),
    ("scene", scene),
    ("texture", texture),
    ("settings", settings),
];

/// The line that splits an `obj` input into `scene.obj` (before it) and `scene.mtl` (after).
pub const MTL_SEPARATOR: &[u8] = b"\n#MTL\n";

/// The film of the cheap renders after a load: width, height.
const FILM: (u32, u32) = (8, 6);

/// The most ray-tracer bounces of the cheap renders.
const MAX_DEPTH: u32 = 2;

/// The 2×2 checker PNG (the tests' scenes use it) beside the `obj` and `scene` inputs, as
/// `tex.png`.
const CHECKER_PNG: &[u8] = include_bytes!("../../lambert/tests/data/scenes/checker2.png");

/// The per-process directory (created once) and, in it, `target`'s folder.
fn dir(target: &str) -> PathBuf {
    static ROOT: OnceLock<PathBuf> = OnceLock::new();
    let root = ROOT.get_or_init(|| std::env::temp_dir().join(format!("lambert-fuzz-{}", std::process::id())));
    let d = root.join(target);
    std::fs::create_dir_all(&d).unwrap_or_else(|e| panic!("cannot create {}: {e}", d.display()));
    d
}

fn write(path: &Path, bytes: &[u8]) {
    std::fs::write(path, bytes).unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
}

/// Whether to print each outcome to standard error (environment `LAMBERT_FUZZ_LOG=1`; for
/// checking what seeds reach, e.g. `LAMBERT_FUZZ_LOG=1 cargo test -p lambert-fuzz -- --nocapture`).
fn log() -> bool {
    static LOG: OnceLock<bool> = OnceLock::new();
    *LOG.get_or_init(|| std::env::var_os("LAMBERT_FUZZ_LOG").is_some_and(|v| v == "1"))
}

/// One input in [`RENDER_ONE_IN`] is rendered after a successful load, chosen by a hash of
/// the input (so a replay renders the same ones): the loaders are what every input
/// exercises, and a render costs several loads. Coverage guidance keeps the inputs whose
/// renders reach new code.
pub const RENDER_ONE_IN: u64 = 4;

static RENDER_ALL: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Renders every successfully loaded input from now on (the replay test: each regression
/// input must reach the code that failed on it).
pub fn render_every_input() {
    RENDER_ALL.store(true, std::sync::atomic::Ordering::Relaxed);
}

/// Whether `data` is one of the inputs that are rendered (FNV-1a of the bytes).
fn renders(data: &[u8]) -> bool {
    if RENDER_ALL.load(std::sync::atomic::Ordering::Relaxed) {
        return true;
    }
    let h = data.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3));
    h % RENDER_ONE_IN == 0
}

/// Loads `path` as a user would; on success, and for one input in [`RENDER_ONE_IN`],
/// prepares and renders it cheaply.
fn load_and_render(path: &Path, data: &[u8]) {
    match lambert::load(path) {
        Ok(loaded) if renders(data) => render_cheaply(loaded),
        Ok(_) => {}
        Err(e) => check_error(&e),
    }
}

/// The glTF loader turns a panic inside the `gltf` crate into an error ("the glTF reader gave
/// up"), a backstop whose every case is a bug to fix with a real check: count it as a finding
/// here too (libFuzzer's panic hook aborts first; this catches it in the replay test).
fn check_error(e: &lambert::Error) {
    let message = e.to_string();
    if log() {
        eprintln!("  error: {message}");
    }
    assert!(!message.contains("reader gave up"), "the glTF backstop caught a panic: {message}");
}

/// Renders a loaded scene with its own settings, except for what makes a render expensive:
/// the film is [`FILM`], one sample, one thread, at most [`MAX_DEPTH`] bounces.
fn render_cheaply(loaded: Loaded) {
    let Loaded { scene, mut settings, .. } = loaded;
    settings.film.width = FILM.0;
    settings.film.height = FILM.1;
    settings.sampling.spp = 1;
    settings.threads = 1;
    settings.trace.max_depth = settings.trace.max_depth.min(MAX_DEPTH);
    let prepared = match Prepared::new(scene) {
        Ok(p) => p,
        Err(e) => return check_error(&e),
    };
    for renderer in [Renderer::Raster, Renderer::Raytrace] {
        match lambert::render(&prepared, &settings.with_renderer(renderer)) {
            Ok(_) if log() => eprintln!("  rendered with {renderer}"),
            Ok(_) => {}
            Err(e) => check_error(&e),
        }
    }
}

/// OBJ + MTL: the input up to the first [`MTL_SEPARATOR`] is `scene.obj`, the rest
/// `scene.mtl` (absent without a separator), so `mtllib scene.mtl` loads it; `tex.png` (a
/// 2×2 checker) is beside them for `map_Kd tex.png`.
pub fn obj(data: &[u8]) {
    let d = dir("obj");
    static TEX: OnceLock<()> = OnceLock::new();
    TEX.get_or_init(|| write(&d.join("tex.png"), CHECKER_PNG));
    let (obj, mtl) = match data.windows(MTL_SEPARATOR.len()).position(|w| w == MTL_SEPARATOR) {
        Some(i) => (&data[..i + 1], Some(&data[i + MTL_SEPARATOR.len()..])),
        None => (data, None),
    };
    let mtl_path = d.join("scene.mtl");
    match mtl {
        Some(m) => write(&mtl_path, m),
        None => {
            let _ = std::fs::remove_file(&mtl_path);
        }
    }
    let path = d.join("scene.obj");
    write(&path, obj);
    load_and_render(&path, data);
}

/// PLY, ASCII or binary (the header says which): the input is `model.ply`.
pub fn ply(data: &[u8]) {
    let path = dir("ply").join("model.ply");
    write(&path, data);
    load_and_render(&path, data);
}

/// Gzip-compressed PLY (gzip and the inflated-size limit, then the PLY parser): the input
/// is `model.ply.gz`.
pub fn ply_gz(data: &[u8]) {
    let path = dir("ply_gz").join("model.ply.gz");
    write(&path, data);
    load_and_render(&path, data);
}

/// glTF JSON: the input is `model.gltf`; buffers and images come as `data:` URIs inside it.
pub fn gltf(data: &[u8]) {
    let path = dir("gltf").join("model.gltf");
    write(&path, data);
    load_and_render(&path, data);
}

/// Binary glTF: the input is `model.glb` (JSON chunk plus BIN chunk).
pub fn glb(data: &[u8]) {
    let path = dir("glb").join("model.glb");
    write(&path, data);
    load_and_render(&path, data);
}

/// The one-triangle OBJ beside the scene file, so `mesh = "tri.obj"` objects load.
const TRI_OBJ: &[u8] = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n";

/// A scene file: the input is `scene.toml`, with `tri.obj` and `tex.png` beside it.
pub fn scene(data: &[u8]) {
    let d = dir("scene");
    static FILES: OnceLock<()> = OnceLock::new();
    FILES.get_or_init(|| {
        write(&d.join("tri.obj"), TRI_OBJ);
        write(&d.join("tex.png"), CHECKER_PNG);
    });
    let path = d.join("scene.toml");
    write(&path, data);
    load_and_render(&path, data);
}

/// The fixed model of the `texture` target: a textured quad whose material uses `tex.png`
/// as its diffuse colour, its bump map and its opacity (so it is blended, and both
/// renderers' coverage paths read the texture too).
const TEXTURED_OBJ: &[u8] = b"mtllib tex.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n\
vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl textured\nf 1/1 2/2 3/3 4/4\n";
const TEXTURED_MTL: &[u8] =
    b"newmtl textured\nKd 1 1 1\nKs 0.5 0.5 0.5\nmap_Kd tex.png\nmap_Bump tex.png\nmap_d tex.png\n";

/// A texture image: the input is `tex.png` (decoded by content, so JPEG and Radiance HDR
/// payloads are exercised too), used by a fixed OBJ + MTL pair: decoded, and (one in
/// [`RENDER_ONE_IN`]) filtered by both renderers.
pub fn texture(data: &[u8]) {
    let d = dir("texture");
    static MODEL: OnceLock<()> = OnceLock::new();
    MODEL.get_or_init(|| {
        write(&d.join("tex.obj"), TEXTURED_OBJ);
        write(&d.join("tex.mtl"), TEXTURED_MTL);
    });
    write(&d.join("tex.png"), data);
    load_and_render(&d.join("tex.obj"), data);
}

/// Settings as the command line's `--set` gives them: each line of the (lossily UTF-8)
/// input is one `key=value`, applied in order to the default settings, then validated.
pub fn settings(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let mut s = RenderSettings::default();
    for line in text.lines() {
        if let Err(e) = s.set_assignment(line) {
            if log() {
                eprintln!("  error: {e}");
            }
        }
    }
    match s.validate() {
        Ok(()) if log() => eprintln!("  valid"),
        Ok(()) => {}
        Err(e) => check_error(&e),
    }
}
