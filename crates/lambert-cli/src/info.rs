//! `lambert info`: what a scene or model contains.

use anyhow::Result;
use clap::Args;
use lambert::{Geometry, Light, Projection, Scene, Vec3};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `lambert info`.
#[derive(Debug, Args)]
pub struct InfoArgs {
    /// The scene file (.toml) or model (.obj, .gltf, .glb, .ply, .ply.gz) to describe.
    #[arg(value_name = "SCENE|MODEL")]
    pub scene: PathBuf,
    /// A folder whose files the scene may name besides its own folder (repeatable).
    #[arg(long = "allow-path", value_name = "DIR")]
    pub allow_paths: Vec<PathBuf>,
}

/// Runs `lambert info`: prints the description to stdout.
///
/// # Errors
/// An unreadable or invalid scene.
pub fn run(args: InfoArgs) -> Result<()> {
    let options = lambert::LoadOptions { allow_paths: args.allow_paths.clone() };
    let loaded = crate::about_file(lambert::load_with(&args.scene, &options), "loading", &args.scene)?;
    let mut text = describe(&loaded.scene);
    // The render settings the scene sets (those that differ from the defaults).
    let set: Vec<(&str, lambert::Value)> = lambert::KEYS
        .iter()
        .filter_map(|k| loaded.settings.get(k.name).ok().filter(|v| *v != k.default_value()).map(|v| (k.name, v)))
        .collect();
    if !set.is_empty() {
        let _ = writeln!(text, "render settings:");
        for (key, value) in set {
            let _ = writeln!(text, "  {key} = {value}");
        }
    }
    // The painter's-algorithm diagnosis through the scene's camera 0, at the scene's aspect
    // ratio: which triangles cannot be ordered by depth (cycles, interpenetration).
    if let Some(camera) = loaded.scene.cameras.first() {
        let prepared = lambert::Prepared::new(loaded.scene.clone())?;
        let report = prepared.painter_report(camera, loaded.settings.film.aspect());
        let verdict = if report.is_orderable() { "drawable in depth order" } else { "NOT drawable in depth order" };
        let _ = writeln!(text, "painter's algorithm (camera 0): {verdict}: {report}");
    }
    for w in &loaded.warnings {
        let _ = writeln!(text, "warning: {w}");
    }
    let _ = writeln!(text, "sources:");
    for s in &loaded.sources {
        let _ = writeln!(text, "  {}", s.display());
    }
    print!("{}: {text}", args.scene.display());
    Ok(())
}

fn v3(v: Vec3) -> String {
    format!("({:.4}, {:.4}, {:.4})", v.x, v.y, v.z)
}

/// The description of a scene (everything but settings and sources), starting with a summary line.
pub fn describe(scene: &Scene) -> String {
    let mut t = String::new();
    let vertices: usize = scene.meshes.iter().map(|m| m.positions.len()).sum();
    let mesh_objects = scene.objects.iter().filter(|o| matches!(o.geometry, Geometry::Mesh(_))).count();
    let mut kinds: Vec<(&str, usize)> = Vec::new();
    for l in &scene.lights {
        match kinds.iter_mut().find(|(k, _)| *k == l.kind()) {
            Some((_, n)) => *n += 1,
            None => kinds.push((l.kind(), 1)),
        }
    }
    let kinds: Vec<String> = kinds.iter().map(|(k, n)| format!("{n} {k}")).collect();
    let _ = writeln!(t, "{} object{}", scene.objects.len(), if scene.objects.len() == 1 { "" } else { "s" });
    let _ = writeln!(
        t,
        "  objects: {} ({} mesh instances, {} shapes)",
        scene.objects.len(),
        mesh_objects,
        scene.objects.len() - mesh_objects
    );
    let _ = writeln!(t, "  meshes: {} ({vertices} vertices)", scene.meshes.len());
    let _ =
        writeln!(t, "  triangles: {} (as drawn, instances and tessellated shapes included)", scene.triangle_count());
    let _ = writeln!(t, "  materials: {}", scene.materials.len());
    let _ = writeln!(t, "  textures: {}", scene.textures.len());
    let _ = writeln!(
        t,
        "  lights: {}{}",
        scene.lights.len(),
        if kinds.is_empty() { String::new() } else { format!(" ({})", kinds.join(", ")) }
    );
    let _ = writeln!(t, "  cameras: {}", scene.cameras.len());
    let b = scene.bounds();
    if b.is_empty() {
        let _ = writeln!(t, "  bounds: empty");
    } else {
        let _ = writeln!(t, "  bounds: min {} max {} (size {})", v3(b.min), v3(b.max), v3(b.extent()));
    }
    let _ = writeln!(t, "  background: {}", v3(scene.background));

    if !scene.objects.is_empty() {
        let _ = writeln!(t, "objects:");
        for (i, o) in scene.objects.iter().enumerate() {
            let what = match &o.geometry {
                Geometry::Mesh(id) => match scene.meshes.get(*id as usize) {
                    Some(m) => format!("mesh {id} '{}' ({} triangles)", m.name, m.triangle_count()),
                    None => format!("mesh {id} (missing)"),
                },
                Geometry::Shape(s) => s.kind().to_string(),
            };
            let _ = writeln!(t, "  {i} '{}': {what}, material {}", o.name, o.material);
        }
    }
    if !scene.materials.is_empty() {
        let _ = writeln!(t, "materials:");
        for (i, m) in scene.materials.iter().enumerate() {
            let _ = writeln!(
                t,
                "  {i} '{}': ambient {} diffuse {} specular {} shininess {}{}{}",
                m.name,
                v3(m.ambient),
                v3(m.diffuse),
                v3(m.specular),
                m.shininess,
                if m.emission != Vec3::ZERO { format!(" emission {}", v3(m.emission)) } else { String::new() },
                m.shading.map(|s| format!(" shading {s}")).unwrap_or_default(),
            );
        }
    }
    if !scene.textures.is_empty() {
        let _ = writeln!(t, "textures:");
        for (i, tex) in scene.textures.iter().enumerate() {
            let tx = &tex.texels;
            let _ = writeln!(
                t,
                "  {i} '{}': {}×{} {} ({} bytes per texel{})",
                tex.name,
                tx.width(),
                tx.height(),
                tx.data().format_name(),
                tx.data().bytes_per_texel(),
                if tx.is_srgb() { ", sRGB" } else { "" }
            );
        }
    }
    if !scene.lights.is_empty() {
        let _ = writeln!(t, "lights:");
        for (i, l) in scene.lights.iter().enumerate() {
            let _ = writeln!(t, "  {i} {}", describe_light(l));
        }
    }
    if !scene.cameras.is_empty() {
        let _ = writeln!(t, "cameras:");
        for (i, c) in scene.cameras.iter().enumerate() {
            let _ = writeln!(
                t,
                "  {i} '{}': eye {} forward {} {}",
                c.name,
                v3(c.eye()),
                v3(c.forward()),
                describe_projection(&c.projection)
            );
        }
    }
    t
}

fn describe_light(l: &Light) -> String {
    match l {
        Light::Ambient { color, intensity } => format!("ambient: color {} intensity {intensity}", v3(*color)),
        Light::Directional { direction, color, intensity } => {
            format!("directional: direction {} color {} intensity {intensity}", v3(*direction), v3(*color))
        }
        Light::Point { position, color, intensity, range, .. } => {
            format!("point: position {} color {} intensity {intensity} range {range}", v3(*position), v3(*color))
        }
        Light::Spot { position, direction, inner_angle, outer_angle, color, intensity, range, .. } => format!(
            "spot: position {} direction {} cone {:.2}°..{:.2}° color {} intensity {intensity} range {range}",
            v3(*position),
            v3(*direction),
            inner_angle.to_degrees(),
            outer_angle.to_degrees(),
            v3(*color)
        ),
        Light::Area { object } => format!("area: object {object}"),
    }
}

fn describe_projection(p: &Projection) -> String {
    match *p {
        Projection::Perspective { vfov_deg, near, far } => {
            format!("perspective vfov {vfov_deg}° near {near} far {far}")
        }
        Projection::Frustum { left, right, bottom, top, near, far } => {
            format!("frustum l {left} r {right} b {bottom} t {top} near {near} far {far}")
        }
        Projection::Orthographic { half_height, near, far } => {
            format!("orthographic half-height {half_height} near {near} far {far}")
        }
        Projection::Spherical { near, far } => format!("spherical (equirectangular 360°×180°) near {near} far {far}"),
        Projection::Cylindrical { hfov_deg, near, far } => {
            format!("cylindrical hfov {hfov_deg}° near {near} far {far}")
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lambert::{Material, Shape, Transform};

    #[test]
    fn describe_counts_and_lists_everything() {
        let mut s = Scene::default();
        let m = s.add_material(Material::diffuse("red", Vec3::new(0.8, 0.1, 0.1)));
        s.add_object(
            "ball",
            Geometry::Shape(Shape::Sphere { center: Vec3::ZERO, radius: 1.0 }),
            Transform::IDENTITY,
            m,
        );
        s.lights.push(Light::Ambient { color: Vec3::ONE, intensity: 0.1 });
        s.lights.push(Light::Directional { direction: -Vec3::Y, color: Vec3::ONE, intensity: 1.0 });
        s.lights.push(Light::Ambient { color: Vec3::ONE, intensity: 0.2 });
        let t = describe(&s);
        assert!(t.contains("lights: 3 (2 ambient, 1 directional)"), "{t}");
        assert!(t.contains("'red': ambient (0.8000, 0.1000, 0.1000)"), "{t}");
        assert!(t.contains("bounds: min (-1.0000, -1.0000, -1.0000) max (1.0000, 1.0000, 1.0000)"), "{t}");
        assert!(t.contains("0 'ball': sphere, material 0"), "{t}");
    }
}
