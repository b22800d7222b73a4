//! Procedural test and benchmark scenes, identical to the peer renderers' inputs.
//!
//! [`displaced_icosphere`] reproduces `../shared/bench/peers/make_inputs.py` bit for bit in
//! structure and to f32 rounding in value: an icosahedron (12 vertices, 20 faces) subdivided
//! N times by 1 → 4 midpoint subdivision with the midpoints projected to the unit sphere, then
//! every vertex u scaled by
//!
//! ```text
//! r(u) = 1 + 0.1 · sin(5x) · sin(5y) · sin(5z)      (x, y, z = components of u)
//! ```
//!
//! with area-weighted vertex normals (the normalized sum of the unnormalized face normals
//! (p₁ − p₀) × (p₂ − p₀) around each vertex). Faces are counter-clockwise seen from outside.
//! Vertex and triangle order follow the script, so primitive ids agree with Embree's
//! references: a level's new vertices are the edge midpoints sorted by (lower, higher)
//! endpoint index, and face i becomes faces 4i .. 4i+3 = (a, ab, ca), (b, bc, ab),
//! (c, ca, bc), (ab, bc, ca). Arithmetic is f64 in the script's order, rounded to f32 at the
//! end, as the script does.
//!
//! [`benchmark_scene`] places a mesh in front of the peers' camera (`common.py`) with the
//! Blinn-Phong shading of `bench_gl.py`'s fragment shader:
//!
//! ```text
//! c = 0.1·albedo + 0.8·albedo·max(N·L, 0) + 0.5·max(N·H, 0)^32·[N·L > 0],   albedo = (0.9, 0.6, 0.3)
//! ```
//!
//! mapped onto the illumination model ([`lambert::shading::illumination`]): an ambient light of
//! intensity 0.1 with material ambient = albedo, one directional light of intensity 1 with
//! diffuse = 0.8·albedo, specular 0.5, shininess 32, [`SpecularModel::Blinn`], evaluated per
//! pixel ([`ShadingMode::Phong`]).

use lambert::{Camera, Geometry, Light, Material, Mesh, Projection, RenderSettings, Scene, Transform, Vec3};
use lambert::{ShadingMode, SpecularModel};

/// The most subdivisions [`displaced_icosphere`] accepts: level 10 has 20,971,520 triangles
/// (about 0.5 GiB of mesh); level 11 would need more memory than any test should.
pub const MAX_SUBDIVISIONS: u32 = 10;

/// Subdivisions of the peers' `sphere_1m` input (1,310,720 triangles, 655,362 vertices).
pub const SPHERE_1M_SUBDIVISIONS: u32 = 8;
/// Subdivisions of the peers' `sphere_20k` input (20,480 triangles, 10,242 vertices).
pub const SPHERE_20K_SUBDIVISIONS: u32 = 5;

/// The peers' image size.
pub const BENCH_WIDTH: u32 = 1920;
/// The peers' image size.
pub const BENCH_HEIGHT: u32 = 1080;
/// The peers' eye point.
pub const BENCH_EYE: Vec3 = Vec3::new(0.0, 0.0, 3.0);
/// The peers' vertical field of view, degrees.
pub const BENCH_VFOV_DEG: f32 = 45.0;
/// The peers' near plane (bench_gl.py's GL projection).
pub const BENCH_NEAR: f32 = 0.1;
/// The peers' far plane.
pub const BENCH_FAR: f32 = 10.0;
/// The diffuse colour of bench_gl.py's shader.
pub const BENCH_ALBEDO: Vec3 = Vec3::new(0.9, 0.6, 0.3);

/// The direction the peers' directional light travels: (−1, −1, −1)/√3.
pub fn bench_light_direction() -> Vec3 {
    Vec3::splat(-1.0).normalize()
}

type V3 = [f64; 3];

fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// numpy's `np.cross` for 3-vectors, in its operation order.
fn cross(a: V3, b: V3) -> V3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// `v / np.linalg.norm(v)`: sqrt of the left-to-right sum of squares, then a division.
fn normalized(v: V3) -> V3 {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

fn icosahedron() -> (Vec<V3>, Vec<[u32; 3]>) {
    let t = (1.0 + 5.0f64.sqrt()) / 2.0;
    let v = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ];
    let f = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    (v.iter().map(|&p| normalized(p)).collect(), f)
}

/// One 1 → 4 midpoint subdivision, as make_inputs.py's `subdivide`.
fn subdivide(v: &mut Vec<V3>, f: &[[u32; 3]]) -> Vec<[u32; 3]> {
    let nv = v.len() as u64;
    // Edge keys in the script's order: all (0,1) edges, then all (1,2), then all (2,0).
    let key = |a: u32, b: u32| {
        let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
        lo as u64 * (nv + 1) + hi as u64
    };
    let mut keys: Vec<u64> = Vec::with_capacity(3 * f.len());
    for (i, j) in [(0, 1), (1, 2), (2, 0)] {
        keys.extend(f.iter().map(|t| key(t[i], t[j])));
    }
    // np.unique: sorted distinct keys; each midpoint's index is its key's rank.
    let mut uniq = keys.clone();
    uniq.sort_unstable();
    uniq.dedup();
    for &k in &uniq {
        let (lo, hi) = ((k / (nv + 1)) as usize, (k % (nv + 1)) as usize);
        v.push(normalized(add(v[lo], v[hi])));
    }
    let mid = |k: u64| (uniq.binary_search(&k).unwrap_or_default() as u64 + nv) as u32;
    let nf = f.len();
    let mut out = Vec::with_capacity(4 * nf);
    for (i, &[a, b, c]) in f.iter().enumerate() {
        let (ab, bc, ca) = (mid(keys[i]), mid(keys[nf + i]), mid(keys[2 * nf + i]));
        out.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
    }
    out
}

/// The peers' displaced icosphere: an icosahedron subdivided `subdivisions` times (8 gives
/// `sphere_1m`'s 1,310,720 triangles, 5 gives `sphere_20k`'s 20,480), each vertex scaled by
/// r = 1 + 0.1·sin(5x)·sin(5y)·sin(5z), with area-weighted unit vertex normals, wound
/// counter-clockwise seen from outside. Vertex and triangle order match make_inputs.py (see the
/// module docs), so triangle i here is primitive i of the peers' references.
///
/// # Panics
/// When `subdivisions` exceeds [`MAX_SUBDIVISIONS`] (a programming error: the mesh would not
/// fit in memory).
pub fn displaced_icosphere(subdivisions: u32) -> Mesh {
    assert!(subdivisions <= MAX_SUBDIVISIONS, "{subdivisions} subdivisions exceed {MAX_SUBDIVISIONS}");
    let (mut v, mut f) = icosahedron();
    for _ in 0..subdivisions {
        f = subdivide(&mut v, &f);
    }
    // Displace: r = 1 + ((0.1 · sin 5x) · sin 5y) · sin 5z, p = u · r.
    let p: Vec<V3> = v
        .iter()
        .map(|u| {
            let r = 1.0 + 0.1 * (5.0 * u[0]).sin() * (5.0 * u[1]).sin() * (5.0 * u[2]).sin();
            [u[0] * r, u[1] * r, u[2] * r]
        })
        .collect();
    // Area-weighted normals, accumulated as np.add.at does: corner 0 of every face, then 1, then 2.
    let face_normals: Vec<V3> = f
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| p[i as usize]);
            cross(sub(b, a), sub(c, a))
        })
        .collect();
    let mut n = vec![[0.0f64; 3]; p.len()];
    for k in 0..3 {
        for (t, fnrm) in f.iter().zip(&face_normals) {
            let acc = &mut n[t[k] as usize];
            *acc = add(*acc, *fnrm);
        }
    }
    let to_vec3 = |a: V3| Vec3::new(a[0] as f32, a[1] as f32, a[2] as f32);
    Mesh {
        uvs1: None,
        tangents: None,
        name: format!("icosphere_{subdivisions}"),
        positions: p.iter().map(|&q| to_vec3(q)).collect(),
        normals: Some(n.iter().map(|&q| to_vec3(normalized(q))).collect()),
        uvs: None,
        colors: None,
        indices: f,
    }
}

/// The Blinn-Phong material of bench_gl.py's shader, in the illumination model's terms:
/// ambient = albedo (lit by an ambient light of 0.1), diffuse = 0.8·albedo, specular 0.5,
/// shininess 32, per-pixel shading, single-sided (back faces are shaded as seen, with the
/// interpolated normal, like the GL shader, and back-face culling applies to them).
pub fn bench_material() -> Material {
    Material {
        ambient: BENCH_ALBEDO,
        diffuse: 0.8 * BENCH_ALBEDO,
        specular: Vec3::splat(0.5),
        shininess: 32.0,
        shading: Some(ShadingMode::Phong),
        double_sided: false,
        ..Material::diffuse("bench_blinn_phong", BENCH_ALBEDO)
    }
}

/// The lights of the peers' shading: an ambient light of intensity 0.1 and a white
/// directional light of intensity 1 travelling along (−1, −1, −1)/√3.
pub fn bench_lights() -> Vec<Light> {
    vec![
        Light::Ambient { color: Vec3::ONE, intensity: 0.1 },
        Light::Directional { direction: bench_light_direction(), color: Vec3::ONE, intensity: 1.0 },
    ]
}

/// The peers' camera: eye (0, 0, 3) looking at the origin, up +y, 45° vertical field of view,
/// near 0.1, far 10.
pub fn bench_camera() -> Camera {
    let projection = Projection::Perspective { vfov_deg: BENCH_VFOV_DEG, near: BENCH_NEAR, far: BENCH_FAR };
    let mut camera = Camera::look_at(BENCH_EYE, Vec3::ZERO, Vec3::Y, projection)
        .unwrap_or_else(|_| unreachable!("the constant look-at is not degenerate"));
    camera.name = "bench".into();
    camera
}

/// The settings of the peers' benchmark: 1920×1080, 1 spp, Phong shading, Blinn specular, no
/// culling, all threads.
pub fn bench_settings() -> RenderSettings {
    let mut s = RenderSettings::default();
    (s.film.width, s.film.height) = (BENCH_WIDTH, BENCH_HEIGHT);
    s.shading =
        lambert::ShadingSettings { mode: ShadingMode::Phong, specular: SpecularModel::Blinn, ..Default::default() };
    s.raster.cull_backfaces = false;
    s
}

/// The peers' benchmark scene around `mesh` (placed as is, identity transform): the camera
/// of [`bench_camera`], the lights of [`bench_lights`], the material of [`bench_material`],
/// a black background; and [`bench_settings`].
pub fn benchmark_scene(mesh: Mesh) -> (Scene, RenderSettings) {
    let mut scene = Scene::default();
    let name = mesh.name.clone();
    let mesh_id = scene.add_mesh(mesh);
    let material = scene.add_material(bench_material());
    scene.add_object(name, Geometry::Mesh(mesh_id), Transform::IDENTITY, material);
    scene.lights = bench_lights();
    scene.cameras.push(bench_camera());
    scene.background = Vec3::ZERO;
    (scene, bench_settings())
}

/// The side of [`bench_texture`] (the textured peers' benchmark's texture).
pub const BENCH_TEXTURE_SIZE: u32 = 2048;

/// The texture of the textured benchmark (`scripts/bench_gl_textured.py` builds the same
/// texels with numpy): 2048² RGBA8, sRGB-encoded; texel (x, y), row y = 0 at the top:
///
/// ```text
/// r = 255·x / 2047,  g = 255·y / 2047  (integer division: two gradients)
/// b = 220 where ⌊x/128⌋ + ⌊y/128⌋ is odd, else 30  (a 16 × 16 checkerboard)
/// a = 255
/// ```
pub fn bench_texture() -> lambert::Texture {
    let n = BENCH_TEXTURE_SIZE;
    let texels: Vec<[u8; 4]> = (0..n * n)
        .map(|i| {
            let (x, y) = (i % n, i / n);
            let b = if ((x >> 7) + (y >> 7)) % 2 == 1 { 220 } else { 30 };
            [(255 * x / (n - 1)) as u8, (255 * y / (n - 1)) as u8, b, 255]
        })
        .collect();
    let texels = lambert::texture::Texels::new(n, n, true, lambert::texture::TexelData::Rgba8(texels))
        .unwrap_or_else(|_| unreachable!("the texel count matches the size"));
    lambert::Texture {
        name: "bench_texture".into(),
        texels: std::sync::Arc::new(texels),
        wrap_u: lambert::WrapMode::default(),
        wrap_v: lambert::WrapMode::default(),
        filter: None,
    }
}

/// The textured variant of [`benchmark_scene`] (`lambert bench --texture`): the same scene
/// with the albedo read from [`bench_texture`] through spherical mapping about y, computed
/// per pixel from the object-space point, and trilinear filtering. bench_gl_textured.py's
/// shader does the same: u = atan2(x, z)/2π (wrapped to [0, 1)), v = ½ + asin(y/‖p‖)/π,
/// `GL_LINEAR_MIPMAP_LINEAR` on the texture's full MIP chain, albedo = the texel, and the
/// Blinn-Phong terms of [`bench_material`] (ambient 0.1·albedo, diffuse 0.8·albedo).
pub fn textured_benchmark_scene(mesh: Mesh) -> (Scene, RenderSettings) {
    let (mut scene, mut settings) = benchmark_scene(mesh);
    scene.textures.push(bench_texture());
    let m = &mut scene.materials[0];
    (m.ambient, m.diffuse) = (Vec3::ONE, Vec3::splat(0.8));
    m.textures.diffuse = Some(lambert::TextureSlot::new(0));
    m.mapping = lambert::texture::Mapping {
        kind: lambert::texture::MappingKind::Spherical,
        axis: lambert::texture::Axis::Y,
        size: lambert::Vec2::ONE,
    };
    settings.shading.texture_filter = lambert::texture::TextureFilter::Trilinear;
    (scene, settings)
}

/// The largest half-extent [`framed_benchmark_scene`] scales a model to: the peers' sphere
/// reaches ±1.0268 on each axis, so a model framed to ±1 fills the view about as much.
pub const FRAMED_HALF_EXTENT: f32 = 1.0;

/// A loaded model in the peers' benchmark set-up, "framed like the sphere": every object is
/// moved and uniformly scaled so the world bounding box is centred at the origin with its
/// largest half-extent [`FRAMED_HALF_EXTENT`]; every object gets the [`bench_material`]; the
/// model's own cameras and lights are replaced by [`bench_camera`] and [`bench_lights`].
/// Meshes, shapes and object order are kept, so triangle counts are the model's.
///
/// An empty model, or one whose bounds are a single point, is only centred (scale 1).
pub fn framed_benchmark_scene(model: Scene) -> (Scene, RenderSettings) {
    let mut scene = model;
    let bounds = scene.bounds();
    let framing = if bounds.is_empty() || !bounds.min.is_finite() || !bounds.max.is_finite() {
        Transform::IDENTITY
    } else {
        let half = 0.5 * bounds.extent().max_element();
        let scale = if half > 0.0 { Transform::scale(Vec3::splat(FRAMED_HALF_EXTENT / half)) } else { None };
        scale.unwrap_or(Transform::IDENTITY) * Transform::translate(-bounds.center())
    };
    scene.materials = vec![bench_material()];
    scene.textures.clear();
    for o in &mut scene.objects {
        o.material = 0;
        o.world_from_object = framing * o.world_from_object;
    }
    scene.lights = bench_lights();
    scene.cameras = vec![bench_camera()];
    scene.background = Vec3::ZERO;
    (scene, bench_settings())
}

#[cfg(test)]
mod tests {
    use super::*;
    use lambert::shading::{illuminate, NoOcclusion, SurfaceMaterial, SurfacePoint};

    #[test]
    fn triangle_and_vertex_counts_match_the_peers() {
        for (level, tris, verts) in [(0, 20, 12), (1, 80, 42), (5, 20_480, 10_242)] {
            let m = displaced_icosphere(level);
            assert_eq!(m.triangle_count(), tris, "level {level}");
            assert_eq!(m.positions.len(), verts, "level {level}");
            m.validate().unwrap();
        }
    }

    #[test]
    fn sphere_1m_has_the_peers_counts() {
        let m = displaced_icosphere(SPHERE_1M_SUBDIVISIONS);
        assert_eq!(m.triangle_count(), 1_310_720);
        assert_eq!(m.positions.len(), 655_362);
    }

    #[test]
    fn winding_is_outward_and_normals_are_unit_and_outward() {
        let m = displaced_icosphere(4);
        for t in &m.indices {
            let [a, b, c] = t.map(|i| m.positions[i as usize]);
            let n = (b - a).cross(c - a);
            assert!(n.dot((a + b + c) / 3.0) > 0.0, "triangle {t:?} is wound inward");
        }
        for (p, n) in m.positions.iter().zip(m.normals.as_ref().unwrap()) {
            assert!((n.length() - 1.0).abs() < 1e-5);
            assert!(n.dot(*p) > 0.5, "normal {n} at {p} is not outward");
            // Radii lie in [0.9, 1.1] by construction.
            assert!((0.9..=1.1).contains(&p.length()), "{p}");
        }
    }

    #[test]
    fn first_level_keeps_the_icosahedron_and_appends_sorted_midpoints() {
        let m0 = displaced_icosphere(0);
        let m1 = displaced_icosphere(1);
        // The twelve original vertices come first, unchanged by subdivision.
        assert_eq!(&m1.positions[..12], &m0.positions[..]);
        // Midpoint 12 is the edge with the smallest (lo, hi) key: (0, 1); face 0 = (0, 11, 5)
        // becomes (0, m(0,11), m(5,0)) first.
        let u = (Vec3::new(-1.0, 1.618034, 0.0).normalize() + Vec3::new(1.0, 1.618034, 0.0).normalize()).normalize();
        let r = 1.0 + 0.1 * (5.0 * u.x).sin() * (5.0 * u.y).sin() * (5.0 * u.z).sin();
        assert!((m1.positions[12] - u * r).length() < 1e-5);
        assert_eq!(m1.indices[0][0], 0);
        assert_eq!(m1.indices[3][0], m1.indices[0][1], "the centre face starts at ab");
    }

    #[test]
    fn framing_centres_and_scales_a_model() {
        let mut model = Scene::default();
        let mut mesh = displaced_icosphere(1);
        for p in &mut mesh.positions {
            *p = *p * 5.0 + Vec3::new(10.0, -3.0, 2.0);
        }
        let id = model.add_mesh(mesh);
        let red = model.add_material(Material::diffuse("red", Vec3::X));
        let shift = Transform::translate(Vec3::new(0.0, 4.0, 0.0));
        model.add_object("a", Geometry::Mesh(id), shift, red);
        model.add_object("b", Geometry::Mesh(id), Transform::IDENTITY, red);
        let tris = model.triangle_count();
        let (scene, _) = framed_benchmark_scene(model);
        scene.validate().unwrap();
        let b = scene.bounds();
        assert!(b.center().length() < 1e-4, "{:?}", b);
        assert!((0.5 * b.extent().max_element() - FRAMED_HALF_EXTENT).abs() < 1e-4, "{:?}", b);
        assert_eq!(scene.triangle_count(), tris);
        assert_eq!(scene.materials, vec![bench_material()]);
        assert_eq!(scene.cameras.len(), 1);
        // An empty model does not panic.
        let (empty, _) = framed_benchmark_scene(Scene::default());
        assert!(empty.objects.is_empty());
    }

    #[test]
    fn benchmark_shading_equals_the_gl_shader() {
        let (scene, settings) = benchmark_scene(displaced_icosphere(1));
        scene.validate().unwrap();
        settings.validate().unwrap();
        assert_eq!((settings.film.width, settings.film.height), (1920, 1080));
        let m = &scene.materials[0];
        let sm = SurfaceMaterial::new(m, Vec3::ONE);
        let l = -bench_light_direction();
        // The GL fragment shader's formula, written out.
        let gl = |n: Vec3, v: Vec3| {
            let ndl = n.dot(l).max(0.0);
            let h = (l + v).normalize();
            let spec = if ndl > 0.0 { n.dot(h).max(0.0).powf(32.0) } else { 0.0 };
            0.1 * BENCH_ALBEDO + 0.8 * BENCH_ALBEDO * ndl + Vec3::splat(0.5 * spec)
        };
        let mut rng = lambert::Rng::new(&[7]);
        let mut lit = 0;
        for _ in 0..2000 {
            let mut d = || rng.next_f32() * 2.0 - 1.0;
            let n = Vec3::new(d(), d(), d()).normalize();
            let p = Vec3::new(d(), d(), d());
            let v = (BENCH_EYE - p).normalize();
            let sp = SurfacePoint { position: p, normal: n, to_eye: v };
            let c = illuminate(&sp, &sm, &scene.lights, settings.shading.specular, &NoOcclusion);
            let want = gl(n, v);
            assert!((c - want).abs().max_element() < 1e-5, "n {n} v {v}: {c} vs GL {want}");
            lit += (n.dot(l) > 0.0) as usize;
        }
        assert!(lit > 500, "the test covered lit points");
    }
}
