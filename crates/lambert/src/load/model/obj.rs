//! Wavefront OBJ (`.obj`) with its material libraries (`.mtl`).
//!
//! A single-pass parser of its own (not tobj: tobj reports no line numbers and allocates a
//! `String` per line), with the semantics of tobj's `triangulate: true, single_index: true`:
//!
//! - `v x y z [w]` (divided by w) or `v x y z r g b` (vertex colours, linear), `vt u [v [w]]`
//!   (OBJ's uv (0,0) is the bottom-left of the image, as in Lambert), `vn x y z`.
//! - `f` with `v`, `v/vt`, `v//vn` or `v/vt/vn` references; negative indices count back from
//!   the last element defined *before the line* (−1 = the latest). A reference must name an
//!   element already defined (OBJ has no forward references). Polygons are fan-triangulated
//!   (v₀, vᵢ, vᵢ₊₁). `l` and `p` (lines and points) are skipped.
//! - One mesh and one object per (`o`/`g` name, `usemtl` material) pair; each mesh has one
//!   vertex per distinct (v, vt, vn) triple. Normals are computed when the file gives none
//!   (area-weighted); given normals are normalized.
//! - `mtllib`: every material of the library becomes a scene material, used or not. The
//!   MTL statements and texture options read are listed in [`super::mtl`].
//!
//! Errors always name the file and the line: a malformed statement (`v 1 2`, `f 1 2 x`), a
//! non-finite number, an index out of range or zero, a face with fewer than 3 vertices, a
//! missing `.mtl` file (named on the `mtllib` line of the `.obj`), a missing texture file
//! (an error, named on its line of the `.mtl`: a silently untextured model would hide the
//! mistake), and a `usemtl` naming a material that none of the loaded libraries defines. A
//! file without any `mtllib` may still say `usemtl name`: those faces get a default material
//! of that name. Faces outside any `usemtl` get [`Material::default`].

use super::mtl::{Library, TextureCache};
use crate::geometry::Mesh;
use crate::load::access::Files;
use crate::math::{Transform, Vec2, Vec3};
use crate::scene::{Geometry, Material, MaterialId, Scene};
use crate::{Error, FileLoc, Result};
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::path::{Path, PathBuf};

/// The Fx hash (rustc's): far faster than SipHash for the integer keys of vertex dedup.
#[derive(Default)]
struct FxHasher(u64);

impl Hasher for FxHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.add(b as u64);
        }
    }
    #[inline]
    fn write_u32(&mut self, i: u32) {
        self.add(i as u64);
    }
    #[inline]
    fn write_u64(&mut self, i: u64) {
        self.add(i);
    }
    #[inline]
    fn finish(&self) -> u64 {
        self.0
    }
}

impl FxHasher {
    #[inline]
    fn add(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(5) ^ x).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

type FxMap<K, V> = HashMap<K, V, BuildHasherDefault<FxHasher>>;

/// No uv / no normal in a (v, vt, vn) key.
const NONE: u32 = u32::MAX;

/// The faces of one (name, material) pair, with its own vertex arrays.
struct Group {
    name: String,
    material: Option<MaterialId>,
    positions: Vec<Vec3>,
    uvs: Vec<Vec2>,
    normals: Vec<Vec3>,
    colors: Vec<Vec3>,
    indices: Vec<[u32; 3]>,
    any_uv: bool,
    any_normal: bool,
    map: FxMap<(u32, u32, u32), u32>,
}

struct Parser<'a> {
    path: &'a Path,
    positions: Vec<Vec3>,
    colors: Vec<Vec3>,
    has_colors: bool,
    uvs: Vec<Vec2>,
    normals: Vec<Vec3>,
    groups: Vec<Group>,
    group_of: HashMap<(String, Option<MaterialId>), usize>,
    current: Option<usize>,
    name: String,
    material: Option<MaterialId>,
    material_of: HashMap<String, MaterialId>,
    loaded_mtl: bool,
    textures: TextureCache,
    face: Vec<u32>,
    /// What was wrong but recovered from (values out of range, clamped).
    warnings: Vec<String>,
}

/// Parses an OBJ file's text, loading its material libraries and textures relative to it
/// through `files` (which records them and applies the access rules).
///
/// # Errors
/// See the module docs; each error names the file and line.
pub(crate) fn parse(path: &Path, text: &str, files: &mut Files) -> Result<Scene> {
    let mut scene = Scene::default();
    let mut p = Parser {
        path,
        positions: Vec::new(),
        colors: Vec::new(),
        has_colors: false,
        uvs: Vec::new(),
        normals: Vec::new(),
        groups: Vec::new(),
        group_of: HashMap::new(),
        current: None,
        name: String::new(),
        material: None,
        material_of: HashMap::new(),
        loaded_mtl: false,
        textures: HashMap::new(),
        face: Vec::with_capacity(8),
        warnings: Vec::new(),
    };
    for (i, line) in text.lines().enumerate() {
        p.line(i + 1, line, &mut scene, files)?;
    }
    files.warnings.append(&mut p.warnings);
    p.finish(scene)
}

fn floats<const N: usize>(words: &mut std::str::SplitAsciiWhitespace) -> Option<[f32; N]> {
    let mut a = [0.0; N];
    for v in &mut a {
        *v = words.next()?.parse().ok()?;
    }
    Some(a)
}

impl<'a> Parser<'a> {
    fn err(&self, line: usize, msg: impl Into<String>) -> Error {
        Error::parse(FileLoc::line(self.path, line), msg)
    }

    fn line(&mut self, n: usize, line: &str, scene: &mut Scene, files: &mut Files) -> Result<()> {
        let line = match line.find('#') {
            Some(i) => &line[..i],
            None => line,
        };
        let mut words = line.split_ascii_whitespace();
        let Some(keyword) = words.next() else { return Ok(()) };
        match keyword {
            "v" => {
                let vals: Vec<&str> = words.collect();
                let parse = |s: &str| s.parse::<f32>().map_err(|_| self.err(n, format!("'{s}' is not a number")));
                if !matches!(vals.len(), 3 | 4 | 6 | 7) {
                    return Err(self.err(
                        n,
                        format!("'v' needs x y z [w] or x y z r g b, found {} values: '{}'", vals.len(), line.trim()),
                    ));
                }
                let mut p = Vec3::new(parse(vals[0])?, parse(vals[1])?, parse(vals[2])?);
                if vals.len() == 4 {
                    let w = parse(vals[3])?;
                    if w == 0.0 {
                        return Err(self.err(n, "vertex weight w is 0"));
                    }
                    p /= w;
                }
                if !p.is_finite() {
                    return Err(self.err(
                        n,
                        format!("vertex {} has a non-finite position '{}'", self.positions.len() + 1, line.trim()),
                    ));
                }
                if vals.len() >= 6 {
                    let c = Vec3::new(parse(vals[3])?, parse(vals[4])?, parse(vals[5])?);
                    if !c.is_finite() {
                        return Err(self.err(n, "non-finite vertex colour"));
                    }
                    if !self.has_colors {
                        self.has_colors = true;
                        self.colors.resize(self.positions.len(), Vec3::ONE);
                    }
                    self.colors.push(c);
                } else if self.has_colors {
                    self.colors.push(Vec3::ONE);
                }
                self.positions.push(p);
            }
            "vt" => {
                let u = words.next().map(str::parse::<f32>);
                let v = words.next().map(str::parse::<f32>).unwrap_or(Ok(0.0));
                match (u, v) {
                    (Some(Ok(u)), Ok(v)) if u.is_finite() && v.is_finite() => self.uvs.push(Vec2::new(u, v)),
                    (Some(Ok(_)), Ok(_)) => return Err(self.err(n, "non-finite texture coordinate")),
                    _ => return Err(self.err(n, format!("'vt' needs u [v [w]]: '{}'", line.trim()))),
                }
            }
            "vn" => match floats::<3>(&mut words) {
                Some(v) if Vec3::from(v).is_finite() => self.normals.push(Vec3::from(v)),
                Some(_) => return Err(self.err(n, "non-finite normal")),
                None => return Err(self.err(n, format!("'vn' needs x y z: '{}'", line.trim()))),
            },
            "f" => self.face(n, words)?,
            "o" | "g" => {
                self.name = words.collect::<Vec<_>>().join(" ");
                self.current = None;
            }
            "usemtl" => {
                let name = line.trim_start()[6..].trim();
                if name.is_empty() {
                    return Err(self.err(n, "'usemtl' without a material name"));
                }
                let id = match self.material_of.get(name) {
                    Some(&id) => id,
                    None if !self.loaded_mtl => {
                        let id = scene.add_material(Material { name: name.into(), ..Material::default() });
                        self.material_of.insert(name.into(), id);
                        id
                    }
                    None => {
                        return Err(self.err(n, format!("material '{name}' is not defined in the loaded mtllib files")))
                    }
                };
                self.material = Some(id);
                self.current = None;
            }
            "mtllib" => {
                let rest = line.trim_start()[6..].trim();
                if rest.is_empty() {
                    return Err(self.err(n, "'mtllib' without a file name"));
                }
                // One library whose name has spaces, or several names.
                let at = FileLoc::line(self.path, n);
                let files_named: Vec<PathBuf> = match files.resolve(&at, rest) {
                    Ok(f) => vec![f],
                    Err(e) if !rest.contains(char::is_whitespace) => return Err(e),
                    Err(_) => rest.split_ascii_whitespace().map(|f| files.resolve(&at, f)).collect::<Result<_>>()?,
                };
                for f in files_named {
                    let text = String::from_utf8_lossy(&files.read(&f)?).into_owned();
                    let mut library =
                        Library { path: &f, scene, files, textures: &mut self.textures, warnings: &mut self.warnings };
                    for m in library.parse(&text)? {
                        let name = m.name.clone();
                        let id = scene.add_material(m);
                        self.material_of.insert(name, id);
                    }
                    self.loaded_mtl = true;
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// Resolves one index of a face reference (1-based, or negative = relative).
    #[inline]
    fn index(&self, n: usize, s: &str, count: usize, what: &str) -> Result<u32> {
        let i: i64 = s.parse().map_err(|_| self.err(n, format!("face {what} index '{s}' is not an integer")))?;
        let resolved = if i > 0 { i - 1 } else { count as i64 + i };
        if i == 0 {
            return Err(self.err(n, format!("face {what} index 0 is invalid (OBJ indices start at 1)")));
        }
        if resolved < 0 || resolved >= count as i64 {
            let (keyword, plural) = match what {
                "vertex" => ("v", "vertices"),
                "texture coordinate" => ("vt", "texture coordinates"),
                _ => ("vn", "normals"),
            };
            return Err(self.err(
                n,
                format!(
                    "face {what} index {i} out of range: {count} {plural} ('{keyword}' lines) come before this line"
                ),
            ));
        }
        Ok(resolved as u32)
    }

    fn face(&mut self, n: usize, words: std::str::SplitAsciiWhitespace) -> Result<()> {
        let g = match self.current {
            Some(g) => g,
            None => {
                let key = (self.name.clone(), self.material);
                let g = *self.group_of.entry(key).or_insert_with(|| {
                    self.groups.push(Group {
                        name: self.name.clone(),
                        material: self.material,
                        positions: Vec::new(),
                        uvs: Vec::new(),
                        normals: Vec::new(),
                        colors: Vec::new(),
                        indices: Vec::new(),
                        any_uv: false,
                        any_normal: false,
                        map: FxMap::default(),
                    });
                    self.groups.len() - 1
                });
                self.current = Some(g);
                g
            }
        };
        let mut face = std::mem::take(&mut self.face);
        face.clear();
        for w in words {
            let mut parts = w.splitn(3, '/');
            let v = self.index(n, parts.next().unwrap_or(""), self.positions.len(), "vertex")?;
            let vt = match parts.next() {
                None | Some("") => NONE,
                Some(s) => self.index(n, s, self.uvs.len(), "texture coordinate")?,
            };
            let vn = match parts.next() {
                None => NONE,
                Some("") => return Err(self.err(n, format!("malformed face vertex '{w}'"))),
                Some(s) => self.index(n, s, self.normals.len(), "normal")?,
            };
            let group = &mut self.groups[g];
            let next = group.positions.len() as u32;
            let id = *group.map.entry((v, vt, vn)).or_insert(next);
            if id == next {
                group.positions.push(self.positions[v as usize]);
                if self.has_colors {
                    group.colors.resize(group.positions.len() - 1, Vec3::ONE);
                    group.colors.push(self.colors[v as usize]);
                }
                if vt != NONE {
                    group.uvs.resize(group.positions.len() - 1, Vec2::ZERO);
                    group.uvs.push(self.uvs[vt as usize]);
                    group.any_uv = true;
                }
                if vn != NONE {
                    group.normals.resize(group.positions.len() - 1, Vec3::ZERO);
                    group.normals.push(self.normals[vn as usize]);
                    group.any_normal = true;
                }
            }
            face.push(id);
        }
        if face.len() < 3 {
            return Err(self.err(n, format!("a face needs at least 3 vertices, found {}", face.len())));
        }
        let group = &mut self.groups[g];
        for i in 1..face.len() - 1 {
            group.indices.push([face[0], face[i], face[i + 1]]);
        }
        self.face = face;
        Ok(())
    }

    fn finish(self, mut scene: Scene) -> Result<Scene> {
        if self.groups.iter().all(|g| g.indices.is_empty()) {
            return Err(Error::parse(FileLoc::file(self.path), "the file has no faces ('f' lines)"));
        }
        let stem = self.path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let mut default_material = None;
        for g in self.groups {
            if g.indices.is_empty() {
                continue;
            }
            let n = g.positions.len();
            let name = if g.name.is_empty() { stem.clone() } else { g.name };
            let mut mesh = Mesh {
                uvs1: None,
                tangents: None,
                name: name.clone(),
                positions: g.positions,
                normals: g.any_normal.then(|| {
                    let mut v = g.normals;
                    v.resize(n, Vec3::ZERO);
                    v
                }),
                uvs: g.any_uv.then(|| {
                    let mut v = g.uvs;
                    v.resize(n, Vec2::ZERO);
                    v
                }),
                colors: self.has_colors.then(|| {
                    let mut v = g.colors;
                    v.resize(n, Vec3::ONE);
                    v
                }),
                indices: g.indices,
            };
            match mesh.normals {
                Some(_) => mesh.normalize_normals(),
                None => mesh.compute_normals(),
            }
            mesh.validate()?;
            let material = match g.material {
                Some(m) => m,
                None => *default_material.get_or_insert_with(|| scene.add_material(Material::default())),
            };
            let id = scene.add_mesh(mesh);
            scene.add_object(name, Geometry::Mesh(id), Transform::IDENTITY, material);
        }
        Ok(scene)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::load::LoadOptions;

    fn load(text: &str) -> Result<Scene> {
        parse(Path::new("t.obj"), text, &mut Files::new(Path::new("t.obj"), &Default::default()).unwrap())
    }

    #[test]
    fn negative_indices_are_relative_to_the_line() {
        let s = load("v 0 0 0\nv 1 0 0\nv 1 1 0\nf -3 -2 -1\nv 5 5 5\nv 6 5 5\nv 6 6 5\nf -3 -2 -1\n").unwrap();
        let m = &s.meshes[0];
        assert_eq!(m.positions.len(), 6);
        assert_eq!(m.indices, vec![[0, 1, 2], [3, 4, 5]]);
        assert_eq!(m.bounds().max, Vec3::new(6.0, 6.0, 5.0));
        assert_eq!(s.materials, vec![Material::default()]);
    }

    #[test]
    fn single_index_splits_vertices_by_uv_and_polygons_fan() {
        let s = load(
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n\
                      f 1/1 2/2 3/3 4/4\nf 1/5 3/3 4/4\n",
        )
        .unwrap();
        let m = &s.meshes[0];
        assert_eq!(m.indices, vec![[0, 1, 2], [0, 2, 3], [4, 2, 3]]);
        assert_eq!(m.positions.len(), 5);
        assert_eq!(m.uvs.as_ref().unwrap()[4], Vec2::new(0.5, 0.5));
        assert!(m.normals.as_ref().unwrap().iter().all(|n| (*n - Vec3::Z).length() < 1e-6));
    }

    #[test]
    fn groups_and_materials_split_meshes() {
        let s =
            load("v 0 0 0\nv 1 0 0\nv 1 1 0\no a\nusemtl red\nf 1 2 3\nusemtl blue\nf 1 2 3\no b\nf 1 2 3\n").unwrap();
        assert_eq!(s.objects.len(), 3);
        assert_eq!(s.materials.iter().map(|m| m.name.as_str()).collect::<Vec<_>>(), ["red", "blue"]);
        assert_eq!(s.objects[2].name, "b");
        assert_eq!(s.objects[2].material, 1);
    }

    #[test]
    fn malformed_lines_are_named() {
        let cases = [
            ("v 1 2 3\nv 1 2 3\nv 1 2\n", ":3", "'v' needs"),
            ("v 1 2 3\nv 1 2 3\nv 1 2 3\nf 1 2 x\n", ":4", "not an integer"),
            ("v 1 2 3\nv nan 2 3\nv 1 2 3\nf 1 2 3\n", ":2", "non-finite"),
            ("v 1 2 3\nv inf 2 3\n", ":2", "non-finite"),
            ("v 1 2 3\nv 1 2 3\nv 1 2 3\nf 1 2 4\n", ":4", "out of range"),
            ("v 1 2 3\nv 1 2 3\nv 1 2 3\nf 1 2 -4\n", ":4", "out of range"),
            ("v 1 2 3\nv 1 2 3\nv 1 2 3\nf 0 1 2\n", ":4", "index 0"),
            ("v 1 2 3\nv 1 2 3\nf 1 2\n", ":3", "at least 3"),
            ("v 1 2 3\nv 1 2 3\nv 1 2 3\nf 1/1 2 3\n", ":4", "out of range"),
            ("v 1 2 3\nmtllib nothere.mtl\n", ":2", "nothere.mtl"),
            ("v 1 2 3\nmtllib /dev/zero\n", ":2", "outside the scene's folder"),
            ("v 1 2 3\nmtllib ../../../../../../../../etc/passwd\n", ":2", "outside the scene's folder"),
            ("# only a comment\n", "t.obj", "no faces"),
        ];
        for (text, place, what) in cases {
            let e = load(text).unwrap_err().to_string();
            assert!(e.contains("t.obj") && e.contains(place) && e.contains(what), "{text:?}: {e}");
        }
        // Allowed, devices and FIFOs are still refused: they would block or never end.
        let mut files = Files::new(Path::new("t.obj"), &LoadOptions { allow_paths: vec!["/dev".into()] }).unwrap();
        for device in ["/dev/zero", "/dev/stdin"] {
            let e = parse(Path::new("t.obj"), &format!("v 1 2 3\nmtllib {device}\n"), &mut files).unwrap_err();
            assert!(e.to_string().contains("t.obj:2") && e.to_string().contains("not a regular file"), "{e}");
        }
    }

    #[test]
    fn mtl_lines_starting_with_unicode_whitespace_are_not_keywords() {
        // Found by fuzzing (issue 9): the keyword ends at ASCII whitespace but the rest of the
        // line was cut after any whitespace (a vertical tab), slicing past the end of the line.
        let dir = std::env::temp_dir().join(format!("lambert-obj-unicode-ws-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mtl = "newmtl red\nKd 1 0 0\n\u{b}\n\u{a0}\n\u{3000}Kd 0 1 0\n\u{85} x\n";
        std::fs::write(dir.join("m.mtl"), mtl).unwrap();
        std::fs::write(dir.join("m.obj"), "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n").unwrap();
        let obj = dir.join("m.obj");
        let mut files = Files::new(&obj, &LoadOptions::default()).unwrap();
        let s = parse(&obj, &std::fs::read_to_string(&obj).unwrap(), &mut files).unwrap();
        assert_eq!(s.materials[0].diffuse, Vec3::new(1.0, 0.0, 0.0), "unknown statements are skipped");
        std::fs::remove_dir_all(dir).unwrap();
    }
}
