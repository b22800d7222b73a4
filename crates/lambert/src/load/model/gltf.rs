//! glTF 2.0 (`.gltf` with external or data-URI buffers, and binary `.glb`), via the `gltf` crate.
//!
//! - **Nodes**: the default scene's node hierarchy (or, without scenes, every root node) is
//!   flattened: world_from_node = world_from_parent × local, where local is the node's
//!   `matrix` or T × R × S. A node whose world matrix is singular (e.g. scale 0, used to hide
//!   things) is skipped with its subtree.
//! - **Meshes**: every primitive of mode TRIANGLES, TRIANGLE_STRIP (triangle i is
//!   (i, i+1, i+2) for even i and (i, i+2, i+1) for odd i, the spec's order keeping the winding) or
//!   TRIANGLE_FAN ((0, i+1, i+2)) becomes one [`Mesh`]; POINTS and LINES primitives are
//!   skipped. Attributes: POSITION, NORMAL (computed when absent), TEXCOORD_0 with v flipped
//!   (glTF's uv (0,0) is the top-left of the image, Lambert's the bottom-left: v' = 1 − v), and
//!   TEXCOORD_1 (the same; for textures whose `texCoord` is 1), COLOR_0 (vec3 or vec4; float or normalized integers; alpha dropped), TANGENT (float
//!   vec4; the normal map's frame; computed by MikkTSpace when absent or broken).
//! - **Materials and textures** ([`super::gltf_material`]): base colour, emission, normal,
//!   occlusion and metallic-roughness textures into the material's slots, metallic/roughness
//!   onto the empirical model, sampler wrap modes and filters, `KHR_texture_transform`.
//!   Primitives without a material get [`Material::default`].
//! - **Cameras**, placed by their node's world transform (glTF cameras also look down −z, +y
//!   up): perspective `yfov` (radians → degrees), `znear`, `zfar` (absent = infinite → znear ×
//!   [`INFINITE_FAR_RATIO`]); orthographic `ymag` → `half_height`. The file's aspect ratio and
//!   `xmag` are ignored: the render's image size sets the aspect.
//! - **Animations** ([`super::gltf_anim`]): the first clip's translation, rotation and scale
//!   channels become keyframed motion ([`crate::scene::Object::motion`],
//!   [`Camera::motion`]) of the mesh and camera nodes they move (directly or through an
//!   ancestor); the shutter stays closed unless the scene opens it.
//! - **Lights** (KHR_lights_punctual): directional, point and spot, pointing down their node's
//!   −z; colour, intensity and `range` as given, inverse-square attenuation (the extension's
//!   physical falloff), spot `innerConeAngle`/`outerConeAngle`.
//!
//! Extensions honoured ([`HONOURED_EXTENSIONS`]): `KHR_lights_punctual`,
//! `KHR_texture_transform`, `KHR_materials_emissive_strength`. A file whose
//! `extensionsRequired` names any other is refused, naming them; other extensions in
//! `extensionsUsed` are ignored with a warning.
//!
//! Errors name the file and the line (invalid JSON) or the JSON path (validation, missing
//! buffer or image files, primitives without positions, required extensions).

use super::gltf_data::{self, Images};
use super::texture::ColorSpace;
use crate::camera::{Camera, Projection};
use crate::geometry::Mesh;
use crate::load::access::Files;
use crate::math::{Mat4, Transform, Vec2, Vec3};
use crate::scene::{Attenuation, Geometry, Light, Material, MaterialId, MeshId, Scene, TextureId, WrapMode};
use crate::texture::TextureFilter;
use crate::{Error, FileLoc, Result};
use std::collections::HashMap;
use std::path::Path;

/// The far plane of a camera with an infinite `zfar`, as a multiple of its near plane: 10⁵
/// keeps about 7 bits of a 24-bit depth buffer's precision at the far end.
pub const INFINITE_FAR_RATIO: f32 = 1e5;

/// The glTF extensions this loader reads.
pub const HONOURED_EXTENSIONS: &[&str] =
    &["KHR_lights_punctual", "KHR_texture_transform", "KHR_materials_emissive_strength"];

/// Deepest node nesting accepted (guards against cyclic hierarchies in invalid files).
const MAX_NODE_DEPTH: usize = 1024;

fn map_gltf_error(path: &Path, e: gltf::Error) -> Error {
    match e {
        gltf::Error::Deserialize(e) => {
            Error::parse(FileLoc::line(path, e.line().max(1)), format!("invalid glTF JSON: {e}"))
        }
        gltf::Error::Validation(errors) => {
            let Some((p, first)) = errors.first() else {
                return Error::parse(FileLoc::file(path), "invalid glTF");
            };
            let more =
                if errors.len() > 1 { format!(" (and {} more problems)", errors.len() - 1) } else { String::new() };
            Error::parse(FileLoc::field(path, p.to_string()), format!("invalid glTF: {first}{more}"))
        }
        gltf::Error::Io(e) => Error::io(path, e),
        gltf::Error::Binary(e) => Error::parse(FileLoc::file(path), format!("invalid GLB container: {e}")),
        other => Error::parse(FileLoc::file(path), format!("cannot import glTF: {other}")),
    }
}

/// One glTF file's conversion: where it is, its data, and the scene textures made so far.
pub(super) struct Ctx<'a> {
    pub(super) path: &'a Path,
    pub(super) files: &'a mut Files,
    pub(super) buffers: Vec<gltf::buffer::Data>,
    /// The file's images, decoded once per source.
    pub(super) images: Images,
    /// Scene textures by (image source, colour space, wrap modes, filter): textures that
    /// differ only in their glTF index share one decoded image.
    pub(super) textures: HashMap<(usize, ColorSpace, WrapMode, WrapMode, Option<TextureFilter>), TextureId>,
    /// The glTF textures converted so far.
    pub(super) used: std::collections::HashSet<usize>,
}

impl<'a> Ctx<'a> {
    /// The triangle meshes of one primitive (`None` for points and lines).
    fn primitive(&self, mesh: &gltf::Mesh, p: &gltf::Primitive) -> Result<Option<Mesh>> {
        use gltf::mesh::Mode;
        let field = format!("meshes[{}].primitives[{}]", mesh.index(), p.index());
        let err = |msg: String| Error::parse(FileLoc::field(self.path, field.clone()), msg);
        let mode = p.mode();
        if !matches!(mode, Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan) {
            return Ok(None);
        }
        let reader = p.reader(|b| self.buffers.get(b.index()).map(|d| &d.0[..]));
        let positions: Vec<Vec3> = reader
            .read_positions()
            .ok_or_else(|| err("has no readable POSITION attribute".into()))?
            .map(Vec3::from)
            .collect();
        let n = positions.len();
        let expect = |what: &str, got: usize| {
            if got == n {
                Ok(())
            } else {
                Err(err(format!("{got} {what} values for {n} positions (accessor data too short?)")))
            }
        };
        // The reader trusts the index accessor's type (it panics on FLOAT): check it first.
        if let Some(a) = p.indices() {
            use gltf::accessor::{DataType, Dimensions};
            let integer = matches!(a.data_type(), DataType::U8 | DataType::U16 | DataType::U32);
            if !integer || a.dimensions() != Dimensions::Scalar {
                return Err(err(format!(
                    "index accessor {} is {:?} {:?}; indices must be unsigned integer scalars",
                    a.index(),
                    a.data_type(),
                    a.dimensions()
                )));
            }
        }
        let flat: Vec<u32> = match reader.read_indices() {
            Some(i) => i.into_u32().collect(),
            None => (0..n as u32).collect(),
        };
        let mut indices = Vec::with_capacity(flat.len() / 3);
        match mode {
            Mode::Triangles => indices.extend(flat.chunks_exact(3).map(|t| [t[0], t[1], t[2]])),
            Mode::TriangleStrip => {
                for i in 0..flat.len().saturating_sub(2) {
                    let t = if i % 2 == 0 {
                        [flat[i], flat[i + 1], flat[i + 2]]
                    } else {
                        [flat[i], flat[i + 2], flat[i + 1]]
                    };
                    indices.push(t);
                }
            }
            Mode::TriangleFan => {
                for i in 1..flat.len().saturating_sub(1) {
                    indices.push([flat[0], flat[i], flat[i + 1]]);
                }
            }
            _ => unreachable!("filtered above"),
        }
        let normals: Option<Vec<Vec3>> = reader.read_normals().map(|it| it.map(Vec3::from).collect());
        if let Some(v) = &normals {
            expect("NORMAL", v.len())?;
        }
        let uvs: Option<Vec<Vec2>> =
            reader.read_tex_coords(0).map(|it| it.into_f32().map(|[u, v]| Vec2::new(u, 1.0 - v)).collect());
        if let Some(v) = &uvs {
            expect("TEXCOORD_0", v.len())?;
        }
        let uvs1: Option<Vec<Vec2>> =
            reader.read_tex_coords(1).map(|it| it.into_f32().map(|[u, v]| Vec2::new(u, 1.0 - v)).collect());
        if let Some(v) = &uvs1 {
            expect("TEXCOORD_1", v.len())?;
        }
        let colors: Option<Vec<Vec3>> = reader.read_colors(0).map(|it| it.into_rgb_f32().map(Vec3::from).collect());
        if let Some(v) = &colors {
            expect("COLOR_0", v.len())?;
        }
        // TANGENT (checked FLOAT VEC4 before): xyz made unit, w a sign; an attribute with a
        // non-finite or zero tangent is dropped, and the prepared scene computes MikkTSpace
        // tangents instead (what glTF asks of a viewer when there are none).
        let tangents: Option<Vec<crate::math::Vec4>> = reader.read_tangents().and_then(|it| {
            it.map(|[x, y, z, w]| {
                let t = Vec3::new(x, y, z).normalize_or_zero();
                (t != Vec3::ZERO && w.is_finite()).then(|| t.extend(if w < 0.0 { -1.0 } else { 1.0 }))
            })
            .collect()
        });
        if let Some(v) = &tangents {
            expect("TANGENT", v.len())?;
        }
        let name = match (mesh.name(), mesh.primitives().len()) {
            (Some(name), 1) => name.to_string(),
            (Some(name), _) => format!("{name}.{}", p.index()),
            (None, _) => field.clone(),
        };
        let mut out = Mesh { tangents, name, positions, normals, uvs, uvs1, colors, indices };
        match out.normals {
            Some(_) => out.normalize_normals(),
            None => out.compute_normals(),
        }
        out.validate().map_err(|e| err(e.to_string()))?;
        Ok(Some(out))
    }
}

/// How many placements the walk from `roots` makes: each node counts once per path from a
/// root (saturating; `u64::MAX` for a cycle reachable from a root).
fn count_placements(doc: &gltf::Document, roots: &[gltf::Node]) -> u64 {
    // Per node: None = not seen, Some(None) = on the current path, Some(Some(n)) = done.
    let mut memo: Vec<Option<Option<u64>>> = vec![None; doc.nodes().len()];
    // Recursion depth is the hierarchy's depth: nodes deeper than MAX_NODE_DEPTH are refused
    // by the walk, and a deeper chain here is counted as unbounded.
    fn bounded(node: &gltf::Node, memo: &mut Vec<Option<Option<u64>>>, depth: usize) -> u64 {
        if depth > MAX_NODE_DEPTH {
            return u64::MAX;
        }
        match memo[node.index()] {
            Some(Some(n)) => return n,
            Some(None) => return u64::MAX,
            None => {}
        }
        memo[node.index()] = Some(None);
        let mut n = 1u64;
        for c in node.children() {
            n = n.saturating_add(bounded(&c, memo, depth + 1));
        }
        memo[node.index()] = Some(Some(n));
        n
    }
    roots.iter().fold(0u64, |total, r| total.saturating_add(bounded(r, &mut memo, 0)))
}

/// Parses a glTF or GLB file's bytes. External files are resolved next to `path`, through
/// `files` (the access rules, which also record them).
///
/// # Errors
/// See the module docs.
pub(crate) fn parse(path: &Path, bytes: &[u8], files: &mut Files) -> Result<Scene> {
    super::gltf_check::precheck(path, bytes)?;
    let gltf::Gltf { document: doc, blob } = gltf::Gltf::from_slice(bytes).map_err(|e| map_gltf_error(path, e))?;
    let buffers = gltf_data::buffers(path, &doc, blob, files)?;
    let images = Images::decode(path, &doc, &buffers, files)?;
    let animation = super::gltf_anim::Animation::read(path, &doc, &buffers, &mut files.warnings)?;
    let mut ctx = Ctx { path, files, buffers, images, textures: HashMap::new(), used: Default::default() };
    let mut scene = Scene::default();
    let ignored: Vec<&str> = doc.extensions_used().filter(|e| !HONOURED_EXTENSIONS.contains(e)).collect();
    if !ignored.is_empty() {
        ctx.files.warnings.push(format!(
            "{} (extensionsUsed): Lambert does not read {}; the file is loaded without {}",
            path.display(),
            ignored.join(", "),
            if ignored.len() == 1 { "it" } else { "them" }
        ));
    }

    // Materials, in file order, then any textures no material slot uses.
    for m in doc.materials() {
        let mat = ctx.material(&mut scene, &m)?;
        scene.add_material(mat);
    }
    for t in doc.textures() {
        if !ctx.used.contains(&t.index()) {
            ctx.texture(&mut scene, &t, ColorSpace::Linear)?;
        }
    }
    let mut default_material = None;

    // Meshes: (mesh id, material id) per triangle primitive.
    let mut mesh_parts: Vec<Vec<(MeshId, MaterialId)>> = Vec::new();
    let mut skipped: Vec<String> = Vec::new(); // points and lines primitives
    for mesh in doc.meshes() {
        let mut parts = Vec::new();
        for p in mesh.primitives() {
            use gltf::mesh::Mode;
            if matches!(p.mode(), Mode::Points | Mode::Lines | Mode::LineLoop | Mode::LineStrip) {
                skipped.push(format!("meshes[{}].primitives[{}] ({:?})", mesh.index(), p.index(), p.mode()));
                continue;
            }
            if let Some(m) = ctx.primitive(&mesh, &p)? {
                let material = match p.material().index() {
                    Some(i) => i as MaterialId,
                    None => *default_material.get_or_insert_with(|| scene.add_material(Material::default())),
                };
                parts.push((scene.add_mesh(m), material));
            }
        }
        mesh_parts.push(parts);
    }
    if !skipped.is_empty() {
        let what = format!(
            "{} primitive(s) of points or lines, which Lambert does not draw (it renders surfaces): {}",
            skipped.len(),
            skipped.iter().take(4).cloned().collect::<Vec<_>>().join(", ")
        );
        if scene.meshes.is_empty() {
            return Err(Error::parse(FileLoc::file(path), format!("nothing to render: the file has only {what}")));
        }
        ctx.files.warnings.push(format!("{}: skipped {what}", path.display()));
    }

    // The node hierarchy, flattened.
    let roots: Vec<gltf::Node> = match doc.default_scene().or_else(|| doc.scenes().next()) {
        Some(s) => s.nodes().collect(),
        None => {
            let children: std::collections::HashSet<usize> =
                doc.nodes().flat_map(|n| n.children().map(|c| c.index()).collect::<Vec<_>>()).collect();
            doc.nodes().filter(|n| !children.contains(&n.index())).collect()
        }
    };
    if roots.is_empty() && doc.nodes().len() > 0 && doc.scenes().len() == 0 {
        return Err(Error::parse(
            FileLoc::field(path, "nodes"),
            "no scene, and every node is the child of another (the node hierarchy is a cycle)",
        ));
    }
    let placements = count_placements(&doc, &roots);
    let limit = crate::limits::GLTF_NODE_PLACEMENTS;
    if placements > limit.get() {
        return Err(Error::parse(
            FileLoc::field(path, "nodes"),
            format!(
                "the node hierarchy expands to {} placements (nodes shared by many parents, or a cycle), \
                 more than the {} Lambert builds ({})",
                if placements == u64::MAX { "unboundedly many".to_string() } else { placements.to_string() },
                limit.get(),
                limit.hint()
            ),
        ));
    }
    let mut stack: Vec<(gltf::Node, Mat4, Vec<usize>)> =
        roots.into_iter().rev().map(|n| (n, Mat4::IDENTITY, Vec::new())).collect();
    while let Some((node, parent, mut chain)) = stack.pop() {
        let depth = chain.len();
        chain.push(node.index());
        if depth > MAX_NODE_DEPTH {
            return Err(Error::parse(
                FileLoc::field(path, format!("nodes[{}]", node.index())),
                "node hierarchy is too deep (a cycle?)",
            ));
        }
        let mut local = Mat4::from_cols_array_2d(&node.transform().matrix());
        let last_row = local.row(3);
        if last_row.is_finite() && last_row != crate::math::Vec4::W {
            // glTF node matrices are affine (the spec: decomposable into T·R·S). A projective
            // last row is dropped, as Blender's importer does, with a word.
            files.warnings.push(format!(
                "{}: nodes[{}]: its matrix is projective (last row {last_row}, not [0, 0, 0, 1]); glTF node \
                 matrices are affine, so the last row is taken as [0, 0, 0, 1]",
                path.display(),
                node.index()
            ));
            local.x_axis.w = 0.0;
            local.y_axis.w = 0.0;
            local.z_axis.w = 0.0;
            local.w_axis.w = 1.0;
        }
        let world = parent * local;
        let Some(world_from_node) = Transform::from_matrix(world) else {
            // Scale 0 (a zero determinant) is the usual way to hide a node; anything else
            // (infinite or huge values, a projective matrix) is worth a word.
            let hidden = world.is_finite() && world.determinant() == 0.0;
            if !hidden {
                files.warnings.push(format!(
                    "{}: nodes[{}]: its world matrix is not finite or not invertible; the node and its \
                     children are skipped",
                    path.display(),
                    node.index()
                ));
            }
            continue;
        };
        let node_name = node.name().map(str::to_string).unwrap_or_else(|| format!("node {}", node.index()));
        // The node's world motion, when it or an ancestor is animated.
        let motion = match animation.as_ref().and_then(|a| a.world_keys(&doc, &chain)) {
            Some(keys) => {
                let field = format!("nodes[{}] (animated)", node.index());
                let m = crate::math::Motion::new(&field, keys)
                    .map_err(|e| Error::parse(FileLoc::field(path, field.clone()), e.to_string()))?;
                Some(m)
            }
            None => None,
        };
        if let Some(mesh) = node.mesh() {
            let parts = &mesh_parts[mesh.index()];
            for (k, &(id, material)) in parts.iter().enumerate() {
                let name = if parts.len() == 1 { node_name.clone() } else { format!("{node_name}.{k}") };
                let still = motion.as_ref().map_or(world_from_node, |m| m.at(f32::NEG_INFINITY));
                scene.add_object(name, Geometry::Mesh(id), still, material);
                if let Some(o) = scene.objects.last_mut() {
                    o.motion = motion.clone();
                }
            }
        }
        if let Some(cam) = node.camera() {
            let projection = match cam.projection() {
                gltf::camera::Projection::Perspective(p) => Projection::Perspective {
                    vfov_deg: p.yfov().to_degrees(),
                    near: p.znear(),
                    far: p.zfar().unwrap_or(p.znear() * INFINITE_FAR_RATIO),
                },
                gltf::camera::Projection::Orthographic(o) => {
                    Projection::Orthographic { half_height: o.ymag(), near: o.znear(), far: o.zfar() }
                }
            };
            projection
                .validate()
                .map_err(|e| Error::parse(FileLoc::field(path, format!("cameras[{}]", cam.index())), e.to_string()))?;
            let name = cam.name().map(str::to_string).unwrap_or_else(|| node_name.clone());
            scene.cameras.push(Camera {
                name,
                world_from_camera: motion.as_ref().map_or(world_from_node, |m| m.at(f32::NEG_INFINITY)),
                projection,
                lens: None,
                shutter: crate::camera::Shutter::CLOSED,
                motion: motion.clone(),
            });
        }
        if let Some(light) = node.light() {
            use gltf::khr_lights_punctual::Kind;
            // Out-of-range values are clamped, with a warning (the scene file refuses them).
            let at = format!("{}: light {}", path.display(), light.index());
            let mut warn = |w: String| files.warnings.push(format!("{at}: {w}"));
            let given = Vec3::from(light.color());
            let color = if given.is_finite() { given.max(Vec3::ZERO) } else { Vec3::ONE };
            if color != given {
                warn(format!("colour {given} is negative or not finite; using {color}"));
            }
            let intensity = light.intensity();
            let intensity = if intensity.is_finite() && intensity >= 0.0 {
                intensity
            } else {
                warn(format!("intensity {intensity} is negative or not finite; using 0"));
                0.0
            };
            let range = match light.range() {
                Some(r) if r > 0.0 => r,
                Some(r) => {
                    warn(format!("range {r} is not positive; using no range"));
                    f32::INFINITY
                }
                None => f32::INFINITY,
            };
            let position = world_from_node.point(Vec3::ZERO);
            let direction = world_from_node.vector(-Vec3::Z).normalize_or(-Vec3::Z);
            scene.lights.push(match light.kind() {
                Kind::Directional => Light::Directional { direction, color, intensity },
                Kind::Point => {
                    Light::Point { position, color, intensity, attenuation: Attenuation::INVERSE_SQUARE, range }
                }
                Kind::Spot { inner_cone_angle, outer_cone_angle } => {
                    let outer = outer_cone_angle.clamp(0.0, std::f32::consts::FRAC_PI_2);
                    let inner = inner_cone_angle.clamp(0.0, outer);
                    if (inner, outer) != (inner_cone_angle, outer_cone_angle) {
                        warn(format!(
                            "cone angles inner {inner_cone_angle}, outer {outer_cone_angle} need 0 ≤ inner ≤ outer ≤ π/2; \
                             using {inner}, {outer}"
                        ));
                    }
                    Light::Spot {
                    position,
                    direction,
                    inner_angle: inner,
                    outer_angle: outer,
                    color,
                    intensity,
                    attenuation: Attenuation::INVERSE_SQUARE,
                    range,
                    }
                }
            });
        }
        for c in node.children().collect::<Vec<_>>().into_iter().rev() {
            stack.push((c, world, chain.clone()));
        }
    }
    Ok(scene)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn invalid_json_names_the_line() {
        let e = parse(
            Path::new("bad.gltf"),
            b"{\n \"asset\": {\"version\": \"2.0\"},\n  oops\n}",
            &mut Files::new(Path::new("bad.gltf"), &Default::default()).unwrap(),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("bad.gltf:3"), "{e}");
    }

    #[test]
    fn a_strip_keeps_its_winding() {
        // A strip of a unit quad as a data URI: positions (0,0,0) (1,0,0) (0,1,0) (1,1,0).
        let floats: [f32; 12] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0];
        let bytes: Vec<u8> = floats.iter().flat_map(|f| f.to_le_bytes()).collect();
        let b64 = base64_encode(&bytes);
        let json = format!(
            r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
            "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"mode":5}}]}}],
            "accessors":[{{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}}],
            "bufferViews":[{{"buffer":0,"byteLength":48}}],
            "buffers":[{{"byteLength":48,"uri":"data:application/octet-stream;base64,{b64}"}}]}}"#
        );
        let mut files = Files::new(Path::new("strip.gltf"), &Default::default()).unwrap();
        let s = parse(Path::new("strip.gltf"), json.as_bytes(), &mut files).unwrap();
        assert_eq!(s.meshes[0].indices, vec![[0, 1, 2], [1, 3, 2]]);
        // Both triangles face +z.
        assert!(s.meshes[0].normals.as_ref().unwrap().iter().all(|n| n.z > 0.99));
        assert_eq!(s.materials, vec![Material::default()]);
    }

    #[test]
    fn attributes_of_the_wrong_type_are_errors_naming_the_attribute() {
        // Found by fuzzing (issue 9): the reader asserts that POSITION is FLOAT VEC3 and
        // reaches `unreachable!` for a TEXCOORD_0 or COLOR_0 of another type.
        let bytes = vec![0u8; 64];
        let b64 = base64_encode(&bytes);
        let doc = |attribute: &str, component: u32, ty: &str| {
            format!(
                r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
                "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"{attribute}":1}}}}]}}],
                "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[0,0,0]}},
                             {{"bufferView":0,"componentType":{component},"count":3,"type":"{ty}"}}],
                "bufferViews":[{{"buffer":0,"byteLength":64}}],
                "buffers":[{{"byteLength":64,"uri":"data:application/octet-stream;base64,{b64}"}}]}}"#
            )
        };
        let cases = [
            ("NORMAL", 5126, "VEC4", "NORMAL must be FLOAT VEC3"),
            ("NORMAL", 5122, "VEC3", "NORMAL must be FLOAT VEC3"),
            ("TEXCOORD_0", 5120, "VEC2", "TEXCOORD_0 must be FLOAT, UNSIGNED_BYTE or UNSIGNED_SHORT VEC2"),
            ("TEXCOORD_0", 5126, "VEC3", "TEXCOORD_0 must be"),
            ("COLOR_0", 5125, "VEC3", "COLOR_0 must be"),
            ("COLOR_0", 5126, "VEC2", "COLOR_0 must be"),
        ];
        for (attribute, component, ty, expected) in cases {
            let json = doc(attribute, component, ty);
            let e = parse(
                Path::new("t.gltf"),
                json.as_bytes(),
                &mut Files::new(Path::new("t.gltf"), &Default::default()).unwrap(),
            )
            .unwrap_err();
            let e = e.to_string();
            assert!(e.contains(&format!("meshes[0].primitives[0].attributes.{attribute}")), "{e}");
            assert!(e.contains("accessor 1 is") && e.contains(expected), "{e}");
        }
        // A POSITION of four components.
        let json =
            doc("NORMAL", 5126, "VEC3").replace(r#""type":"VEC3","min":[0,0,0],"max":[0,0,0]"#, r#""type":"VEC4""#);
        let e = parse(
            Path::new("t.gltf"),
            json.as_bytes(),
            &mut Files::new(Path::new("t.gltf"), &Default::default()).unwrap(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("POSITION must be FLOAT VEC3"), "{e}");
        // The spec's types load.
        for (attribute, component, ty) in
            [("NORMAL", 5126, "VEC3"), ("TEXCOORD_0", 5123, "VEC2"), ("COLOR_0", 5121, "VEC4")]
        {
            let json = doc(attribute, component, ty).replace(
                r#"{"bufferView":0,"componentType":5121"#,
                r#"{"bufferView":0,"normalized":true,"componentType":5121"#,
            );
            parse(
                Path::new("t.gltf"),
                json.as_bytes(),
                &mut Files::new(Path::new("t.gltf"), &Default::default()).unwrap(),
            )
            .unwrap();
        }
    }

    #[test]
    fn images_without_a_source_or_mime_type_and_short_glb_headers_are_errors() {
        // Found by fuzzing (issue 9): `Image::source` unwrapped a missing uri or mimeType, and
        // the GLB reader subtracted its 12-byte header from a smaller length.
        let doc = |image: &str| {
            format!(
                r#"{{"asset":{{"version":"2.0"}},"buffers":[{{"byteLength":4,"uri":"data:application/octet-stream;base64,AAAAAA=="}}],
                "bufferViews":[{{"buffer":0,"byteLength":4}}],"images":[{image}]}}"#
            )
        };
        let cases = [
            (r#"{"bufferView":0}"#, "images[0]", "no mimeType"),
            (r#"{"name":"none"}"#, "images[0]", "neither a uri nor a bufferView"),
            (r#"{"bufferView":3,"mimeType":"image/png"}"#, "images[0]", "names buffer view 3, but the file has 1"),
        ];
        for (image, field, what) in cases {
            let e = parse(
                Path::new("i.gltf"),
                doc(image).as_bytes(),
                &mut Files::new(Path::new("i.gltf"), &Default::default()).unwrap(),
            )
            .unwrap_err();
            let e = e.to_string();
            assert!(e.contains(&format!("i.gltf ({field})")) && e.contains(what), "{image}: {e}");
        }
        for length in [0u32, 11] {
            let mut glb = b"glTF\x02\0\0\0".to_vec();
            glb.extend(length.to_le_bytes());
            glb.extend([0u8; 16]);
            let e = parse(Path::new("s.glb"), &glb, &mut Files::new(Path::new("s.glb"), &Default::default()).unwrap())
                .unwrap_err()
                .to_string();
            assert!(e.contains("s.glb") && e.contains(&format!("file's length as {length} bytes")), "{e}");
        }
    }

    #[test]
    fn accessors_of_count_zero_or_beyond_their_view_are_errors() {
        // Found by fuzzing (issue 9): the reader computes offset + stride × (count − 1) +
        // element unchecked (count 0 underflows; a huge count overflows).
        let b64 = base64_encode(&[0u8; 36]);
        let doc = |accessor: &str| {
            format!(
                r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
                "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}}}}]}}],
                "accessors":[{{"bufferView":0,"componentType":5126,"type":"VEC3","min":[0,0,0],"max":[0,0,0],{accessor}}}],
                "bufferViews":[{{"buffer":0,"byteLength":36}},{{"buffer":0,"byteLength":8}}],
                "buffers":[{{"byteLength":36,"uri":"data:application/octet-stream;base64,{b64}"}}]}}"#
            )
        };
        let sparse = |count: u64| {
            format!(
                r#""count":3,"sparse":{{"count":{count},"indices":{{"bufferView":1,"componentType":5121}},
                "values":{{"bufferView":1}}}}"#
            )
        };
        let cases = [
            (r#""count":0"#.to_string(), "the accessor: count 0"),
            (r#""count":4"#.to_string(), "the accessor needs bytes 0..48 of buffer view 0, whose byteLength is 36"),
            (r#""count":3,"byteOffset":4"#.to_string(), "needs bytes 4..40"),
            (r#""count":18446744073709551615"#.to_string(), "needs bytes 0..221360928884514619380"),
            (sparse(0), "sparse.indices: count 0"),
            (sparse(1), "sparse.values needs bytes 0..12 of buffer view 1, whose byteLength is 8"),
        ];
        for (accessor, expected) in cases {
            let json = doc(&accessor);
            let e = parse(
                Path::new("a.gltf"),
                json.as_bytes(),
                &mut Files::new(Path::new("a.gltf"), &Default::default()).unwrap(),
            )
            .unwrap_err();
            let e = e.to_string();
            assert!(e.contains("a.gltf (accessors[0])") && e.contains(expected), "{accessor}: {e}");
        }
        parse(
            Path::new("a.gltf"),
            doc(r#""count":3"#).as_bytes(),
            &mut Files::new(Path::new("a.gltf"), &Default::default()).unwrap(),
        )
        .unwrap();
        // Found by fuzzing: an image's buffer view beyond its buffer was sliced unchecked.
        let json = doc(r#""count":3"#)
            .replace(r#"{"buffer":0,"byteLength":8}"#, r#"{"buffer":0,"byteOffset":30,"byteLength":8}"#);
        let e = parse(
            Path::new("a.gltf"),
            json.as_bytes(),
            &mut Files::new(Path::new("a.gltf"), &Default::default()).unwrap(),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("a.gltf (bufferViews[1])") && e.contains("ends at byte 38, past its buffer's byteLength 36"),
            "{e}"
        );
    }

    fn base64_encode(data: &[u8]) -> String {
        const T: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        let mut s = String::new();
        for c in data.chunks(3) {
            let n = (c[0] as u32) << 16 | (*c.get(1).unwrap_or(&0) as u32) << 8 | *c.get(2).unwrap_or(&0) as u32;
            for k in 0..4 {
                if k <= c.len() {
                    s.push(T[(n >> (18 - 6 * k) & 63) as usize] as char);
                } else {
                    s.push('=');
                }
            }
        }
        s
    }
}
