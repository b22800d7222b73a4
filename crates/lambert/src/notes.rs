//! # The course notes, heading by heading
//!
//! Each heading of the course notes (`../shared/seed/`), and the one place in Lambert that
//! implements it. "Phong" names two things in the notes, and both keep the name: the Phong
//! *specular model* (r̂·v̂)ⁿ, beside Blinn's, and Phong *shading*, normals interpolated per
//! pixel, beside flat and Gouraud.
//!
//! | notes heading | what it covers | where |
//! | --- | --- | --- |
//! | Vector Equations | length, angle (θ = arccos), projection, dot and cross products, normals | `math/vector.rs` |
//! | Viewing Transformation; Rotation Matrix Component | look-at: R_v from eye, look-at point and up; V = R_v T(−eye) | [`crate::camera::viewing`] |
//! | Perspective projection (matrix, NDC) | symmetric and general frustum (typo fixed), orthographic; NDC | [`crate::camera::projection`] |
//! | Viewport | NDC to pixels; pinhole K matrices (OpenCV/OpenGL poses) | [`crate::camera::viewport`], [`crate::camera::intrinsics`] |
//! | Painter's Algorithm | sort by minimum (or maximum, centroid) depth, draw farthest first; cyclic overlap and interpenetration detected | `raster/visibility/painter/` ([`crate::visibility`]) |
//! | Binary Space Partitioning Trees; Picking a partition line | 3D BSP over triangles, least-crossing planes, back-to-front traversal; the 2D version drawn as SVG | `raster/visibility/bsp.rs`, `bsp2d.rs` ([`crate::visibility`]) |
//! | Z-buffer: Algorithm | initialize zbuf to the maximal value; keep the nearer sample | `raster/zbuffer.rs`, `raster/tile.rs` |
//! | Equation for z from projection matrix | z′ = (z(f+n) − 2fn)/(z(f−n)); its precision; z-fighting remedies (near plane, reversed-z, polygon offset) | `raster/zbuffer.rs`, [`crate::camera::projection`] |
//! | Linear interpolating interior z values; Compute coefficients using edge parameters | plane equation z = A_z x + B_z y + C_z | `raster/tile.rs` |
//! | Edge Equation for interpolation | A = y₀ − y₁, B = x₁ − x₀, C; fixed-point snapping; top-left fill rule | `raster/edge.rs` |
//! | Clipping (homogeneous) | Sutherland–Hodgman against the six frustum planes | `raster/clip.rs` |
//! | Map values in screen space to values in eye space and interpolate | perspective-correct interpolation | `raster/shade.rs` |
//! | Illumination; Empirical Illumination in OpenGL | I = I_ambient + I_diffuse + I_specular; directional, point and spot lights, attenuation | [`crate::shading::illumination`] |
//! | Empirical model of specular: Phong Illumination; Difference between Phong and Blinn | (r̂·v̂)ⁿ and (n̂·Ĥ)ⁿ | [`crate::shading::illumination`] ([`crate::SpecularModel`]) |
//! | Shading Methods | flat (centroid, face normal), Gouraud (per vertex), Phong (per pixel) | `raster/bin.rs`, `raster/vertex.rs`, `raster/shade.rs` ([`crate::ShadingMode`]) |
//! | Anti-aliasing | supersampling: rotated grid, stratified | `sampling/pattern.rs` |
//! | Ray Tracing | rays from the eye through the same camera | `trace/camera.rs` |
//! | Ray-Sphere, Ray-Polygon, Ray-Triangle Intersection | sphere (robust form), plane, polygon, disk, quad, box; watertight triangles | `trace/intersect/`, `trace/accel/triangle.rs` |
//! | Shadow ray origin | shadow rays from the offset hit point | `trace/integrator/whitted.rs` |
//! | Computing transition direction t; Total internal reflection | t = n v + (n c₁ − c₂) n, TIR, Fresnel | [`crate::shading::optics`] |
//! | Acceleration Methods | bounding volumes (sphere, AABB, OBB, k-DOP), uniform grid, BVH | `trace/bounds/`, `trace/accel/` ([`crate::raycast`]) |
//! | Whitted recursion | I = I_local + k_r I_r + k_t I_t | `trace/integrator/whitted.rs` |
//!
//! | Texture; Mapping objects to texture (planar, cylindrical, spherical) | per-vertex (s, t) decals, or coordinates generated per sample from the object-space point; seams and poles | [`crate::texture::mapping`] |
//! | Cube mapping | a 3 × 2 atlas of faces for objects; six faces for environments | [`crate::texture::mapping`], [`crate::texture::environment`] |
//! | Wrapping | repeat, clamp-to-edge, mirrored repeat | [`crate::texture::wrap`] |
//! | Linear interpolation of u and v … distortion | perspective-correct (s, t), and the `perspective_correct = false` setting that shows the affine distortion | `raster/interpolate.rs`, `raster/shade.rs` |
//! | Magnification | nearest; bilinear (α, β) | [`crate::texture::filter`] |
//! | Minification; MIP Mapping; Finding MIP Level | the pyramid (1/3 overhead), λ = log₂ m from the rasterizer's plane equations and the ray tracer's ray differentials; ⌊λ⌋ and trilinear | [`crate::texture::mip`], [`crate::texture::filter`], `trace/hit.rs` |
//! | anisotropic filtering: the summed-area table | T(x₁, y₁) − T(x₀, y₁) − T(x₁, y₀) + T(x₀, y₀), exact in integers | [`crate::texture::sat`] |
//! | Environmental Mapping | normal → reflection vector → index into the map; the one-point caveat | [`crate::texture::environment`], `raster/shade.rs`, [`crate::shading::textured`] |
//! | Bump Mapping | the height function's partial derivatives perturb the normal (and tangent-space normal maps, in the mesh's or MikkTSpace's frame) | [`crate::shading::textured`], `scene/tangents.rs` |
//! | Shadow Maps | a depth render from each light (orthographic for directional lights, fitted to what the view sees; perspective for spots; a cube for point lights), the point's depth compared with the map's, constant and slope-scaled bias, percentage-closer filtering; the shading code's [`crate::shading::Occluder`] | `raster/shadow/` |
//! | Forward Ray Tracing; Backwards Ray tracing | light tracing: rays from the lights, each surface joined to the eye ([`crate::raycast::CameraRays::connect`]'s importance) and splatted; the fraction of light paths that would reach the eye, measured (`docs/light-tracing.md`) | `trace/forward/`, `lighting/emission.rs` |
//! | Distributed Ray Tracing: depth of field | a thin lens ([`crate::camera::ThinLens`]: aperture radius and focal distance, or f-number), jittered lens points, rays through the focal-plane point | `camera/lens.rs`, `trace/camera.rs` |
//! | Distributed Ray Tracing: motion blur | a shutter interval ([`crate::camera::Shutter`]), ray times lerp(open, close, u) from the Sobol time dimension, keyframed T·R·S transforms ([`crate::math::Motion`], lerp/slerp) on objects and cameras, motion bounds, glTF animation import | `camera/shutter.rs`, `math/motion.rs`, `trace/camera.rs`, `trace/scene.rs`, `load/model/gltf_anim.rs` |
//! | Distributed Ray Tracing: sampling | warps to the disk, sphere, hemispheres, spherical cap, triangle, Phong and Blinn lobes with their pdfs (chi-square tested); Owen-scrambled Sobol, random and stratified samplers | `sampling/warp.rs`, `sampling/sobol.rs` |
//! | Distributed Ray Tracing: soft shadows | area lights ([`crate::scene::Light::Area`]: spheres, disks, quads, boxes, emissive meshes), one jittered point per light and pixel sample ([`crate::lighting::Lights`]), the visible fraction attenuating the light | [`crate::lighting`], `trace/integrator/whitted.rs` |
//! | Distributed Ray Tracing: glossy reflection, translucency | reflected and refracted rays drawn from a Phong lobe about the ideal direction, set by the material's glossiness | `trace/integrator/whitted.rs` |
//! | (beyond the notes) path tracing | the diffuse interreflection the notes leave out: next-event estimation, multiple importance sampling, Russian roulette, an energy-conserving form of the empirical material ([`crate::shading::bsdf`]) | `trace/integrator/path.rs` |
//! | Image-Based Rendering: Panoramas Created by stitching together multiple images | a spherical (equirectangular) and cylindrical camera in the ray tracers ([`crate::Projection::Spherical`], [`crate::camera::panoramic`]); cube-map and equirectangular capture with either renderer; N perspective views with known rotations warped and blended (feathering, multi-band); any view re-projected bilinearly (`docs/image-based-rendering.md`) | [`crate::ibr`] (`ibr/capture.rs`, `ibr/stitch.rs`, `ibr/view.rs`) |
//! | Displacement Mapping | tessellation (uniform, or edge-length-driven red-green refinement) and vertices moved along their normals by the height map, before either renderer sees the mesh | `geometry/displace.rs`, `scene/displacement.rs` |
//!
//! The notes' remaining headings — Image-Based Rendering's light fields and light-stage
//! relighting — are the subject of the issues that follow; this page grows with them.
