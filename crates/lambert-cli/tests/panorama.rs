//! End-to-end tests of `lambert panorama capture|stitch|view`: outputs, sizes, errors.

use lambert::image::io::read_image;
use lambert::image::metrics::compare;
use std::path::Path;
use std::process::{Command, Output};

/// A sphere and a box under a point light, seen from between them.
const SCENE: &str = r#"
background = [0.3, 0.4, 0.6]
[render]
renderer = "raytrace"
[[camera]]
eye = [0, 1, 0]
look_at = [0, 1, -1]
[[material]]
name = "red"
diffuse = [0.8, 0.1, 0.1]
[[light]]
type = "point"
position = [2, 4, 3]
[[object]]
shape = "sphere"
center = [0, 1, -3]
radius = 0.8
material = "red"
[[object]]
shape = "box"
min = [1, 0, 1]
max = [2, 1, 2]
material = "red"
"#;

fn lambert(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lambert")).current_dir(dir).args(args).output().expect("run lambert")
}

fn ok(o: &Output) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// A failed run: exit 2, one `error: ` line naming every needle, no panic.
fn assert_error(o: &Output, needles: &[&str]) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.starts_with("error: ") && err.trim_end().lines().count() == 1, "{err}");
    for n in needles {
        assert!(err.contains(n), "'{n}' not in: {err}");
    }
}

fn size(p: &Path) -> (u32, u32) {
    let im = read_image(p).unwrap();
    (im.width(), im.height())
}

#[test]
fn capture_stitch_and_view_write_their_images() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("scene.toml"), SCENE).unwrap();
    ok(&lambert(d, &["panorama", "capture", "scene.toml", "-o", "pano.exr", "--size", "64"]));
    assert_eq!(size(&d.join("pano.exr")), (64, 32));
    ok(&lambert(
        d,
        &[
            "panorama",
            "capture",
            "scene.toml",
            "-o",
            "cube.exr",
            "--format",
            "cube",
            "--size",
            "64",
            "--renderer",
            "raster",
        ],
    ));
    assert_eq!(size(&d.join("cube.exr")), (96, 16));
    ok(&lambert(
        d,
        &[
            "panorama",
            "capture",
            "scene.toml",
            "-o",
            "cyl.exr",
            "--format",
            "cylinder",
            "--hfov",
            "180",
            "--size",
            "60",
            "--height",
            "20",
        ],
    ));
    assert_eq!(size(&d.join("cyl.exr")), (60, 20));
    for input in ["pano.exr", "cube.exr"] {
        ok(&lambert(
            d,
            &[
                "panorama", "view", input, "-o", "view.png", "--yaw", "-30", "--pitch", "10", "--fov", "50", "--width",
                "40", "--height", "30",
            ],
        ));
        assert_eq!(size(&d.join("view.png")), (40, 30));
    }
    ok(&lambert(
        d,
        &[
            "panorama",
            "view",
            "cyl.exr",
            "--format",
            "cylinder",
            "--hfov",
            "180",
            "-o",
            "v.exr",
            "--look-at",
            "1,0,-1",
            "--width",
            "20",
            "--height",
            "10",
        ],
    ));
    // Rendered views stitched, saved, and stitched again from their manifest: the same panorama.
    let stitch =
        ["panorama", "stitch", "scene.toml", "-o", "a.exr", "--size", "64", "--views", "6", "--view-size", "48", "36"];
    ok(&lambert(d, &[&stitch[..], &["--save-views", "views"]].concat()));
    assert!(d.join("views/manifest.toml").is_file() && d.join("views/view5.exr").is_file());
    ok(&lambert(d, &["panorama", "stitch", "--manifest", "views/manifest.toml", "-o", "b.exr", "--size", "64"]));
    let (a, b) = (read_image(&d.join("a.exr")).unwrap(), read_image(&d.join("b.exr")).unwrap());
    assert!(compare(&a, &b).unwrap().psnr > 60.0);
    ok(&lambert(
        d,
        &[
            "panorama",
            "stitch",
            "--manifest",
            "views/manifest.toml",
            "-o",
            "c.png",
            "--size",
            "64",
            "--blend",
            "multiband",
        ],
    ));
}

#[test]
fn errors_are_one_line_and_leave_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("scene.toml"), SCENE).unwrap();
    assert_error(&lambert(d, &["panorama", "view", "missing.exr", "-o", "v.png"]), &["missing.exr"]);
    assert_error(&lambert(d, &["panorama", "capture", "scene.toml", "-o", "scene.toml"]), &["scene.toml"]);
    assert_error(&lambert(d, &["panorama", "capture", "scene.toml", "-o", "p.exr", "--size", "0"]), &["width"]);
    std::fs::write(d.join("m.toml"), "[[image]]\nfile = \"x.png\"\n").unwrap();
    std::fs::write(d.join("x.png"), b"not a png").unwrap();
    assert_error(&lambert(d, &["panorama", "stitch", "--manifest", "m.toml", "-o", "p.exr"]), &["fov_deg"]);
    std::fs::write(d.join("m.toml"), "fov_deg = 60\n[[image]]\nfile = \"../x.png\"\nyaw = 3\n").unwrap();
    assert_error(&lambert(d, &["panorama", "stitch", "--manifest", "m.toml", "-o", "p.exr"]), &["m.toml", "yaw"]);
    let o = lambert(d, &["panorama", "view", "scene.toml", "-o", "v.png", "--format", "cube"]);
    assert_eq!(o.status.code(), Some(2));
    for name in ["v.png", "p.exr"] {
        assert!(!d.join(name).exists(), "{name} was written");
    }
}
