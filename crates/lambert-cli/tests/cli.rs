//! End-to-end tests of the `lambert` binary: exit codes, error messages, output files.

use lambert::image::io::{read_image, read_image_encoded, write_exr_rgb, write_png_rgb8};
use lambert::image::Image;
use lambert::math::Vec3;
use lambert::output::read_exr_layers;
use lambert::AovImage;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A small scene: a sphere on a box under a point light, seen by one camera.
const SCENE: &str = r#"
background = [0.1, 0.1, 0.2]
[render]
width = 48
height = 32
[[camera]]
eye = [0, 1, 4]
look_at = [0, 0.5, 0]
[[material]]
name = "red"
diffuse = [0.8, 0.1, 0.1]
[[light]]
type = "point"
position = [2, 4, 3]
[[object]]
shape = "sphere"
center = [0, 0.5, 0]
radius = 0.5
material = "red"
"#;

/// One quad as an OBJ model (the loader frames it with an automatic camera and lights).
const OBJ: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";

fn lambert(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lambert")).current_dir(dir).args(args).output().expect("run lambert")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A fresh folder holding `scene.toml` and `quad.obj`.
fn workdir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.toml"), SCENE).unwrap();
    std::fs::write(dir.path().join("quad.obj"), OBJ).unwrap();
    dir
}

/// The files in `dir` besides the two inputs.
fn outputs(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| !["scene.toml", "quad.obj"].contains(&p.file_name().unwrap().to_str().unwrap()))
        .collect();
    v.sort();
    v
}

/// Asserts a failed run: exit code `code`, one `error: ` line naming every `needle`.
fn assert_error(o: &Output, code: i32, needles: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(code), "stderr: {err}");
    assert!(err.starts_with("error: ") || err.starts_with("error:"), "{err}");
    for n in needles {
        assert!(err.contains(n), "'{n}' not in: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

// ----------------------------------------------------------------------------------------
// Errors

#[test]
fn a_missing_scene_is_named_and_nothing_is_written() {
    let dir = workdir();
    let o = lambert(dir.path(), &["render", "nope.toml", "-o", "out.png"]);
    assert_error(&o, 2, &["nope.toml"]);
    assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
    assert!(outputs(dir.path()).is_empty(), "{:?}", outputs(dir.path()));
    let o = lambert(dir.path(), &["info", "missing.obj"]);
    assert_error(&o, 2, &["missing.obj"]);
}

#[test]
fn unknown_options_are_usage_errors() {
    let dir = workdir();
    let o = lambert(dir.path(), &["render", "scene.toml", "--frobnicate"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--frobnicate"), "{}", stderr(&o));
    let o = lambert(dir.path(), &["render", "scene.toml", "--shading", "toon"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("toon"), "{}", stderr(&o));
    let o = lambert(dir.path(), &["frobnicate"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(outputs(dir.path()).is_empty());
}

#[test]
fn bad_sizes_name_the_setting() {
    let dir = workdir();
    for (flag, value) in [("--width", "0"), ("--width", "100000"), ("--height", "0")] {
        let o = lambert(dir.path(), &["render", "scene.toml", flag, value, "-o", "out.png"]);
        assert_error(&o, 2, &[flag.trim_start_matches('-')]);
        assert!(outputs(dir.path()).is_empty());
    }
    let o = lambert(dir.path(), &["render", "scene.toml", "--spp", "1000", "-o", "out.png"]);
    assert_error(&o, 2, &["spp"]);
}

#[test]
fn unknown_set_keys_are_named() {
    let dir = workdir();
    let o = lambert(dir.path(), &["render", "scene.toml", "--set", "widht=64", "-o", "out.png"]);
    assert_error(&o, 2, &["widht"]);
    let o = lambert(dir.path(), &["render", "scene.toml", "--set", "novalue", "-o", "out.png"]);
    assert_error(&o, 2, &["novalue"]);
    let o = lambert(dir.path(), &["render", "scene.toml", "--set", "tonemap=sepia", "-o", "out.png"]);
    assert_error(&o, 2, &["sepia"]);
    assert!(outputs(dir.path()).is_empty());
}

#[test]
fn bad_output_paths_fail_before_loading_or_rendering() {
    let dir = workdir();
    // The scene does not even exist: the output path is checked first.
    let o = lambert(dir.path(), &["render", "nope.toml", "-o", "out.bmp"]);
    assert_error(&o, 2, &["out.bmp"]);
    assert!(!stderr(&o).contains("nope.toml"), "{}", stderr(&o));
    let o = lambert(dir.path(), &["render", "scene.toml", "-o", "no/such/folder/out.png"]);
    assert_error(&o, 2, &["no/such/folder"]);
    assert!(outputs(dir.path()).is_empty());
}

// ----------------------------------------------------------------------------------------
// info

#[test]
fn info_lists_the_scene() {
    let dir = workdir();
    let o = lambert(dir.path(), &["info", "scene.toml"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    for needle in [
        "objects: 1",
        "materials: 1",
        "lights: 1 (1 point)",
        "cameras: 1",
        "'red'",
        "sphere",
        "bounds:",
        "width = 48",
        "scene.toml",
    ] {
        assert!(out.contains(needle), "'{needle}' not in:\n{out}");
    }
    // A bare model gets an automatic camera.
    let o = lambert(dir.path(), &["info", "quad.obj"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("triangles: 2"), "{out}");
    assert!(out.contains("(4 vertices)"), "{out}");
    assert!(out.contains("eye ("), "{out}");
}

// ----------------------------------------------------------------------------------------
// diff

fn gradient(w: u32, h: u32, offset: f32) -> Image<Vec3> {
    Image::from_vec(w, h, (0..w * h).map(|i| Vec3::new(i as f32 / (w * h) as f32, 0.5, 0.25 + offset)).collect())
        .unwrap()
}

#[test]
fn diff_of_identical_images_passes_with_infinite_psnr() {
    let dir = workdir();
    write_exr_rgb(&dir.path().join("a.exr"), &gradient(8, 4, 0.0)).unwrap();
    let o = lambert(dir.path(), &["diff", "a.exr", "a.exr", "--tolerance", "0"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("PSNR: inf"), "{out}");
    assert!(out.contains("differing pixels: 0 of 32"), "{out}");
}

#[test]
fn diff_reports_and_fails_above_the_tolerance() {
    let dir = workdir();
    write_exr_rgb(&dir.path().join("a.exr"), &gradient(8, 4, 0.0)).unwrap();
    write_exr_rgb(&dir.path().join("b.exr"), &gradient(8, 4, 0.3)).unwrap();
    // One channel in three off by 0.3: RMSE = 0.3 / √3 = 0.1732, PSNR = 15.23 dB.
    let o = lambert(dir.path(), &["diff", "a.exr", "b.exr"]);
    assert_eq!(o.status.code(), Some(0), "no tolerance: report only");
    assert!(stdout(&o).contains("RMSE: 1.7320"), "{}", stdout(&o));
    assert!(stdout(&o).contains("PSNR: 15.22"), "{}", stdout(&o));
    let o = lambert(dir.path(), &["diff", "a.exr", "b.exr", "--tolerance", "0.1"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("exceeds"), "{}", stderr(&o));
    let o = lambert(dir.path(), &["diff", "a.exr", "b.exr", "--tolerance", "0.2"]);
    assert_eq!(o.status.code(), Some(0));

    // The difference image holds |a − b| × scale.
    let o = lambert(dir.path(), &["diff", "a.exr", "b.exr", "-o", "d.exr", "--scale", "2"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let d = read_image(&dir.path().join("d.exr")).unwrap();
    assert!(d.pixels().iter().all(|c| c.x == 0.0 && c.y == 0.0 && (c.z - 0.6).abs() < 1e-5));
    let o = lambert(dir.path(), &["diff", "a.exr", "b.exr", "-o", "d.png"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (d, _) = read_image_encoded(&dir.path().join("d.png")).unwrap();
    assert!(d.pixels().iter().all(|c| (c.z * 255.0).round() == 77.0), "{:?}", d.get(0, 0));
}

#[test]
fn diff_of_8_bit_images_compares_display_values() {
    let dir = workdir();
    let a = Image::new(4, 4, [100u8, 100, 100]);
    let mut b = a.clone();
    *b.get_mut(0, 0) = [103, 100, 100];
    write_png_rgb8(&dir.path().join("a.png"), &a).unwrap();
    write_png_rgb8(&dir.path().join("b.png"), &b).unwrap();
    let o = lambert(dir.path(), &["diff", "a.png", "b.png"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // 3/255 = 1.176e-2 in display values.
    assert!(stdout(&o).contains("max abs difference: 1.1764"), "{}", stdout(&o));
    assert!(stdout(&o).contains("display"), "{}", stdout(&o));
    assert!(stdout(&o).contains("differing pixels: 1 of 16"), "{}", stdout(&o));
}

#[test]
fn diff_errors() {
    let dir = workdir();
    write_exr_rgb(&dir.path().join("a.exr"), &gradient(8, 4, 0.0)).unwrap();
    write_exr_rgb(&dir.path().join("small.exr"), &gradient(4, 4, 0.0)).unwrap();
    let o = lambert(dir.path(), &["diff", "a.exr", "small.exr", "-o", "d.png"]);
    assert_error(&o, 2, &["8×4", "4×4"]);
    assert!(!dir.path().join("d.png").exists());
    let o = lambert(dir.path(), &["diff", "a.exr", "missing.png"]);
    assert_error(&o, 2, &["missing.png"]);
    std::fs::write(dir.path().join("junk.png"), "not a png").unwrap();
    let o = lambert(dir.path(), &["diff", "junk.png", "a.exr"]);
    assert_error(&o, 2, &["junk.png"]);
    let o = lambert(dir.path(), &["diff", "a.exr", "a.exr", "-o", "d.gif"]);
    assert_error(&o, 2, &["d.gif"]);
    let o = lambert(dir.path(), &["diff", "a.exr", "a.exr", "--tolerance", "-1"]);
    assert_error(&o, 2, &["tolerance"]);
}

// ----------------------------------------------------------------------------------------
// render (needs the rasterizer)

#[test]
fn render_writes_a_png_of_the_requested_size() {
    let dir = workdir();
    let o = lambert(dir.path(), &["render", "scene.toml", "-o", "t.png", "--width", "40", "--set", "height=24"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("40×24"), "summary: {}", stderr(&o));
    let im = read_image(&dir.path().join("t.png")).unwrap();
    assert_eq!((im.width(), im.height()), (40, 24));
    // The red sphere is in the middle, the blue-grey background in the corner.
    let centre = *im.get(20, 12);
    assert!(centre.x > centre.y && centre.x > centre.z, "centre {centre}");
    assert!((*im.get(0, 0) - Vec3::new(0.1, 0.1, 0.2)).abs().max_element() < 0.01, "corner {}", im.get(0, 0));
    assert_eq!(outputs(dir.path()), vec![dir.path().join("t.png")]);

    // --quiet prints nothing; the default output is <stem>.png in the current folder.
    let o = lambert(dir.path(), &["render", "quad.obj", "--quiet", "--width", "16", "--height", "16"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).is_empty(), "{}", stderr(&o));
    assert_eq!(read_image(&dir.path().join("quad.png")).unwrap().width(), 16);
}

#[test]
fn render_writes_aov_layers_with_integer_ids() {
    let dir = workdir();
    let o = lambert(
        dir.path(),
        &["render", "scene.toml", "-o", "t.exr", "--aov", "depth", "--aov", "object_id", "--aov", "normal_world", "-q"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let layers = read_exr_layers(&dir.path().join("t.exr")).unwrap();
    let names: Vec<&str> = layers.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names.len(), 4, "{names:?}");
    for n in ["", "depth", "object_id", "normal_world"] {
        assert!(names.contains(&n), "{n} missing from {names:?}");
    }
    let ids = layers.iter().find(|(n, _)| n == "object_id").unwrap();
    let AovImage::Id(ids) = &ids.1 else { panic!("object_id is not a u32 layer: {:?}", ids.1) };
    assert_eq!(*ids.get(24, 16), 0, "the sphere is object 0");
    assert_eq!(*ids.get(0, 0), lambert::NO_ID, "background");

    // With a PNG, the AOVs go to sibling EXR files.
    let o = lambert(dir.path(), &["render", "scene.toml", "-o", "p.png", "--aov", "material_id", "-q"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let layers = read_exr_layers(&dir.path().join("p.material_id.exr")).unwrap();
    assert!(matches!(layers.as_slice(), [(name, AovImage::Id(_))] if name == "material_id"), "{layers:?}");
}

#[test]
fn outputs_never_overwrite_inputs() {
    // A scene `tex.toml` whose texture is `tex.png`: the default output (`tex.png`) and an
    // explicit `-o tex.png` would both destroy it.
    let dir = tempfile::tempdir().unwrap();
    let texture = Image::from_vec(2, 2, vec![[200u8, 10, 10]; 4]).unwrap();
    write_png_rgb8(&dir.path().join("tex.png"), &texture).unwrap();
    let scene =
        "[[camera]]\neye = [0, 0, 3]\nlook_at = [0, 0, 0]\n[[material]]\nname = \"t\"\ndiffuse_texture = \"tex.png\"\n\
                 [[object]]\nshape = \"sphere\"\nradius = 1\nmaterial = \"t\"\n";
    std::fs::write(dir.path().join("tex.toml"), scene).unwrap();
    let before = std::fs::read(dir.path().join("tex.png")).unwrap();
    for args in [
        vec!["render", "tex.toml", "--width", "16", "--height", "16"],
        vec!["render", "tex.toml", "--width", "16", "--height", "16", "-o", "tex.png"],
        vec!["render", "tex.toml", "--width", "16", "--height", "16", "-o", "./sub/../tex.png"],
        vec!["render", "tex.toml", "--width", "16", "--height", "16", "-o", "tex.toml.png", "--set", "aovs=[]"],
    ] {
        std::fs::create_dir_all(dir.path().join("sub")).unwrap();
        let o = lambert(dir.path(), &args);
        if args.contains(&"tex.toml.png") {
            assert!(o.status.success(), "{}", stderr(&o));
            continue;
        }
        assert_error(&o, 2, &["would overwrite the input file", "tex.png"]);
    }
    // An AOV heat map next to the output may not overwrite an input either.
    std::fs::copy(dir.path().join("tex.png"), dir.path().join("x.overdraw.png")).unwrap();
    let scene2 = scene.replace("tex.png", "x.overdraw.png");
    std::fs::write(dir.path().join("x.toml"), scene2).unwrap();
    let o = lambert(
        dir.path(),
        &["render", "x.toml", "--width", "16", "--height", "16", "-o", "x.png", "--aov", "overdraw"],
    );
    assert_error(&o, 2, &["would overwrite the input file", "x.overdraw.png"]);
    assert_eq!(std::fs::read(dir.path().join("tex.png")).unwrap(), before, "the texture is untouched");
    // `lambert diff a b -o a` would overwrite its own input.
    std::fs::copy(dir.path().join("tex.png"), dir.path().join("b.png")).unwrap();
    let o = lambert(dir.path(), &["diff", "tex.png", "b.png", "-o", "tex.png"]);
    assert_error(&o, 2, &["would overwrite the input file"]);
    assert_eq!(std::fs::read(dir.path().join("tex.png")).unwrap(), before);
}

#[test]
fn files_outside_the_scene_folder_need_allow_path() {
    // `scene/s.toml` names `../shared/tex.png`: refused (exit 2, nothing written) until the
    // folder is allowed with --allow-path.
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("scene")).unwrap();
    std::fs::create_dir_all(dir.path().join("shared")).unwrap();
    write_png_rgb8(&dir.path().join("shared/tex.png"), &Image::from_vec(2, 2, vec![[9u8, 200, 9]; 4]).unwrap())
        .unwrap();
    let scene = "[[camera]]\neye = [0, 0, 3]\nlook_at = [0, 0, 0]\n[[material]]\nname = \"t\"\n\
                 diffuse_texture = \"../shared/tex.png\"\n[[object]]\nshape = \"sphere\"\nmaterial = \"t\"\n";
    std::fs::write(dir.path().join("scene/s.toml"), scene).unwrap();
    let render = ["render", "scene/s.toml", "--width", "8", "--height", "8", "-o", "out.png"];
    let o = lambert(dir.path(), &render);
    assert_error(&o, 2, &["s.toml:6", "diffuse_texture", "outside the scene's folder", "--allow-path"]);
    assert!(!dir.path().join("out.png").exists());
    let o = lambert(dir.path(), &[&render[..], &["--allow-path", "shared"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.path().join("out.png").is_file());
    let o = lambert(dir.path(), &["info", "scene/s.toml", "--allow-path", "shared"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = lambert(dir.path(), &[&render[..], &["--allow-path", "nowhere"]].concat());
    assert_error(&o, 2, &["nowhere"]);
}

#[test]
fn aperture_flags_give_the_camera_a_lens() {
    let dir = workdir();
    let run = |extra: &[&str], out: &str| {
        let mut args = vec!["render", "quad.obj", "--renderer", "raytrace", "--width", "48", "--height", "36", "-q"];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["-o", out]);
        lambert(dir.path(), &args)
    };
    for (extra, out) in [(&[][..], "pinhole.png"), (&["--aperture", "0.3", "--focal-distance", "9"][..], "blurred.png")]
    {
        let o = run(extra, out);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let read = |f: &str| std::fs::read(dir.path().join(f)).unwrap();
    assert_ne!(read("pinhole.png"), read("blurred.png"), "the lens blurs the quad's edges");
    // Focused on the scene's centre by default; a zero aperture is the pinhole.
    assert!(run(&["--aperture", "0.3"], "centre.png").status.success());
    assert!(run(&["--aperture", "0"], "zero.png").status.success());
    assert_eq!(read("pinhole.png"), read("zero.png"));
    assert_error(&run(&["--focal-distance", "3"], "x.png"), 2, &["--focal-distance needs --aperture"]);
    assert_error(&run(&["--aperture=-1"], "x.png"), 2, &["aperture_radius"]);
    assert!(!dir.path().join("x.png").exists());
}

#[test]
fn the_shutter_flag_opens_the_render_camera_shutter() {
    let dir = workdir();
    let scene = r#"
[render]
width = 48
height = 24
renderer = "raytrace"
spp = 4

[[camera]]
eye = [0, 0, 6]
look_at = [0, 0, 0]

[[light]]
type = "ambient"
intensity = 1

[[object]]
shape = "sphere"
radius = 0.5
motion = [{ time = 0, translate = [-1, 0, 0] }, { time = 1, translate = [1, 0, 0] }]
"#;
    std::fs::write(dir.path().join("m.toml"), scene).unwrap();
    let run = |extra: &[&str], out: &str| {
        let mut args = vec!["render", "m.toml", "-q"];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["-o", out]);
        lambert(dir.path(), &args)
    };
    for (extra, out) in [(&[][..], "still.png"), (&["--shutter", "0", "1"][..], "blurred.png")] {
        let o = run(extra, out);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let read = |f: &str| std::fs::read(dir.path().join(f)).unwrap();
    assert_ne!(read("still.png"), read("blurred.png"), "the open shutter blurs the moving sphere");
    assert!(run(&["--shutter", "0", "0"], "instant.png").status.success());
    assert_eq!(read("still.png"), read("instant.png"));
    assert_error(&run(&["--shutter", "1", "0"], "x.png"), 2, &["--shutter", "shutter_close"]);
    assert!(!dir.path().join("x.png").exists());
}
