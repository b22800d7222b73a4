//! `[[object]]` nodes: a transform plus exactly one of an analytic `shape`, a `mesh` model
//! file, or `children` nodes. The hierarchy is flattened into [`crate::scene::Object`]s.
//!
//! A node's local transform is `matrix` (row-major, affine) or T · R · S from `translate`,
//! `rotate` / `rotate_euler_deg` and `scale`; its world transform is
//! world_from_node = world_from_parent · parent_from_node. `rotate_euler_deg = [x, y, z]`
//! rotates about the fixed world axes x first, then y, then z: R = R_z · R_y · R_x.
//! A node's `material` applies to it and to descendants that name none.
//!
//! Motion blur: a node's `motion = [{ time = 0, translate = [...] }, { time = 1, ... }]`
//! gives its local transform at each key time (each key takes the transform keys above; the
//! node's own `translate`, `rotate`, ... then cannot be given). A moving parent moves its
//! children: world_from_node(t) = world_from_parent(t) · parent_from_node(t), keyed at the
//! union of the key times ([`crate::math::motion::compose`]).

use super::schema::At;
use super::schema::{ObjectDef, ObjectKeyDef, ShapeKind, Triple};
use super::{finite3, Builder};
use crate::geometry::Shape;
use crate::math::{compose_motion, Keyframe, Mat4, Motion, Quat, Transform, Vec3, Vec4};
use crate::scene::{Geometry, MaterialId};
use crate::Result;
use std::ops::Range;

/// Default side of the square a rasterizer draws for a plane.
pub(super) const DEFAULT_PLANE_SIZE: f32 = 100.0;

/// The parameters each shape takes (every other shape parameter is an error).
fn shape_params(kind: ShapeKind) -> &'static [&'static str] {
    match kind {
        ShapeKind::Sphere => &["center", "radius"],
        ShapeKind::Plane => &["point", "normal", "size"],
        ShapeKind::Cuboid => &["min", "max"],
        ShapeKind::Disk => &["center", "normal", "radius"],
        ShapeKind::Quad => &["corner", "edge_u", "edge_v"],
    }
}

fn shape_name(kind: ShapeKind) -> &'static str {
    match kind {
        ShapeKind::Sphere => "sphere",
        ShapeKind::Plane => "plane",
        ShapeKind::Cuboid => "box",
        ShapeKind::Disk => "disk",
        ShapeKind::Quad => "quad",
    }
}

/// Where a node sits in the file and in the hierarchy.
struct NodeCtx<'p> {
    /// `object[2].children[0]`, for unnamed nodes.
    path: String,
    /// The parent's world transform.
    world_from_parent: Transform,
    /// The parent's world motion, when it (or an ancestor) moves.
    parent_motion: Option<Motion>,
    /// The nearest ancestor's material.
    material: Option<MaterialId>,
    /// The parent's full name (`""` at the top).
    parent_name: &'p str,
}

impl Builder<'_> {
    /// Adds every top-level `[[object]]` and its descendants.
    pub(super) fn objects(&mut self, defs: &[At<ObjectDef>]) -> Result<()> {
        for (i, def) in defs.iter().enumerate() {
            let at = NodeCtx {
                path: format!("object[{i}]"),
                world_from_parent: Transform::IDENTITY,
                parent_motion: None,
                material: None,
                parent_name: "",
            };
            self.node(def, &at)?;
        }
        Ok(())
    }

    fn node(&mut self, def: &At<ObjectDef>, at: &NodeCtx<'_>) -> Result<()> {
        let span = def.span();
        let o = def.get_ref();
        let ctx = self.ctx;
        let label = match &o.name {
            Some(n) => format!("object '{n}'"),
            None => at.path.clone(),
        };
        let err = |key: Option<&str>, msg: String| ctx.error(&span, key, &label, msg);
        let name = match &o.name {
            Some(n) if at.parent_name.is_empty() => n.clone(),
            Some(n) => format!("{}/{n}", at.parent_name),
            None => at.path.clone(),
        };
        let local_motion = self.local_motion(o, &span, &label)?;
        let local = match &local_motion {
            Some(m) => m.at(f32::NEG_INFINITY),
            None => self.local_transform(o, &span, &label)?,
        };
        let motion =
            compose_motion((at.parent_motion.as_ref(), &at.world_from_parent), (local_motion.as_ref(), &local));
        // A moving node's still transform: the one at its first key.
        let world = match &motion {
            Some(m) => m.at(f32::NEG_INFINITY),
            None => at.world_from_parent * local,
        };
        let material = match &o.material {
            Some(m) => match self.materials.get(m) {
                Some((id, _)) => Some(*id),
                None => {
                    let mut known: Vec<_> = self.materials.keys().map(String::as_str).collect();
                    known.sort_unstable();
                    let known = if known.is_empty() { "none are defined".to_string() } else { known.join(", ") };
                    return Err(err(Some("material"), format!("unknown material '{m}' (defined: {known})")));
                }
            },
            None => at.material,
        };

        // Exactly one kind of geometry.
        let kinds: Vec<&str> =
            [("shape", o.shape.is_some()), ("mesh", o.mesh.is_some()), ("children", o.children.is_some())]
                .into_iter()
                .filter_map(|(k, p)| p.then_some(k))
                .collect();
        match kinds.as_slice() {
            [] => return Err(err(None, "needs one of `shape`, `mesh` or `children`".into())),
            [_] => {}
            [a, b, ..] => {
                return Err(err(
                    Some(b),
                    format!("`{a}` and `{b}` cannot be combined: a node has one of `shape`, `mesh` or `children`"),
                ));
            }
        }
        let params = [
            ("center", o.center.is_some()),
            ("radius", o.radius.is_some()),
            ("point", o.point.is_some()),
            ("normal", o.normal.is_some()),
            ("size", o.size.is_some()),
            ("min", o.min.is_some()),
            ("max", o.max.is_some()),
            ("corner", o.corner.is_some()),
            ("edge_u", o.edge_u.is_some()),
            ("edge_v", o.edge_v.is_some()),
        ];
        let allowed = o.shape.map(shape_params).unwrap_or(&[]);
        if let Some((k, _)) = params.iter().find(|(k, p)| *p && !allowed.contains(k)) {
            let msg = match o.shape {
                Some(s) => {
                    format!("shape \"{}\" has no parameter `{k}` (it takes {})", shape_name(s), allowed.join(", "))
                }
                None => format!("`{k}` is a shape parameter, but this node has no `shape`"),
            };
            return Err(err(Some(k), msg));
        }

        if let Some(kind) = o.shape {
            let shape = self.shape(kind, o, &span, &label)?;
            let material = match material {
                Some(m) => m,
                None => self.default_material(),
            };
            self.scene.add_object(name, Geometry::Shape(shape), world, material);
            if let Some(last) = self.scene.objects.last_mut() {
                last.motion = motion;
            }
        } else if let Some(reference) = &o.mesh {
            let place = (world, motion);
            self.mesh_instance(reference, &span, &label, &name, o.name.is_some(), place, material)?;
        } else if let Some(children) = &o.children {
            for (j, child) in children.iter().enumerate() {
                let at = NodeCtx {
                    path: format!("{}.children[{j}]", at.path),
                    world_from_parent: world,
                    parent_motion: motion.clone(),
                    material,
                    parent_name: &name,
                };
                self.node(child, &at)?;
            }
        }
        Ok(())
    }

    /// The node's `motion`: its parent_from_node transform at each key time, or `None`.
    fn local_motion(&self, o: &ObjectDef, span: &Range<usize>, label: &str) -> Result<Option<Motion>> {
        let Some(defs) = &o.motion else { return Ok(None) };
        let ctx = self.ctx;
        let still = [
            ("translate", o.translate.is_some()),
            ("rotate", o.rotate.is_some()),
            ("rotate_euler_deg", o.rotate_euler_deg.is_some()),
            ("scale", o.scale.is_some()),
            ("matrix", o.matrix.is_some()),
        ];
        if let Some((k, _)) = still.iter().find(|(_, p)| *p) {
            let msg = format!("`motion` and `{k}` cannot be combined (give the transform in each key)");
            return Err(ctx.error(span, Some(k), label, msg));
        }
        let mut keys = Vec::with_capacity(defs.len());
        for (i, k) in defs.iter().enumerate() {
            let key_label = format!("{label}.motion[{i}]");
            let time = k.time.ok_or_else(|| ctx.error(span, Some("time"), &key_label, "a key needs a `time`"))?;
            let ObjectKeyDef { translate, rotate, rotate_euler_deg, scale, matrix, .. } = *k;
            let def = ObjectDef { translate, rotate, rotate_euler_deg, scale, matrix, ..Default::default() };
            let t = self.local_transform(&def, span, &key_label)?;
            keys.push(Keyframe::from_matrix(time, t.matrix()));
        }
        let field = format!("{label}.motion");
        Motion::new(&field, keys).map(Some).map_err(|e| {
            let msg = e.to_string();
            ctx.error(span, Some("motion"), label, msg)
        })
    }

    /// The node's parent_from_node transform.
    fn local_transform(&self, o: &ObjectDef, span: &Range<usize>, label: &str) -> Result<Transform> {
        let ctx = self.ctx;
        let err = |key: &str, msg: String| ctx.error(span, Some(key), label, msg);
        if let Some(rows) = o.matrix {
            let trs = [
                ("translate", o.translate.is_some()),
                ("rotate", o.rotate.is_some()),
                ("rotate_euler_deg", o.rotate_euler_deg.is_some()),
                ("scale", o.scale.is_some()),
            ];
            if let Some((k, _)) = trs.iter().find(|(_, p)| *p) {
                return Err(err(k, format!("`matrix` and `{k}` cannot be combined (use one or the other)")));
            }
            let m = Mat4::from_cols_array_2d(&rows).transpose();
            if !m.row(3).abs_diff_eq(Vec4::W, 1e-6) {
                return Err(err("matrix", format!("the last row must be [0, 0, 0, 1], not {}", m.row(3))));
            }
            return Transform::from_matrix(m)
                .ok_or_else(|| err("matrix", "the matrix is singular or not finite".into()));
        }
        let t = finite3(ctx, span, "translate", label, o.translate.unwrap_or([0.0; 3]))?;
        let r = match (o.rotate, o.rotate_euler_deg) {
            (Some(_), Some(_)) => {
                return Err(err("rotate_euler_deg", "`rotate` and `rotate_euler_deg` cannot be combined".into()));
            }
            (Some([angle_deg, x, y, z]), None) => {
                let axis = Vec3::new(x, y, z);
                if !angle_deg.is_finite() || !axis.is_finite() {
                    return Err(err("rotate", "angle and axis must be finite".into()));
                }
                let axis = crate::math::vector::normalize(axis)
                    .ok_or_else(|| err("rotate", "the rotation axis [ax, ay, az] is zero".into()))?;
                Quat::from_axis_angle(axis, angle_deg.to_radians())
            }
            (None, Some(e)) => {
                let e = finite3(ctx, span, "rotate_euler_deg", label, e)?;
                euler_xyz(e)
            }
            (None, None) => Quat::IDENTITY,
        };
        let s = Vec3::from(o.scale.unwrap_or(Triple([1.0; 3])).0);
        if !s.is_finite() || s.cmpeq(Vec3::ZERO).any() {
            return Err(err(
                "scale",
                format!("scale {s} makes the transform singular (factors must be finite and non-zero)"),
            ));
        }
        Transform::from_trs(t, r, s).ok_or_else(|| err("scale", "the transform is singular".into()))
    }

    /// The shape with its parameters (defaults filled in), checked.
    fn shape(&self, kind: ShapeKind, o: &ObjectDef, span: &Range<usize>, label: &str) -> Result<Shape> {
        let ctx = self.ctx;
        let err = |key: &str, msg: String| ctx.error(span, Some(key), label, msg);
        let v = |key: &str, value: Option<[f32; 3]>, default: [f32; 3]| {
            finite3(ctx, span, key, label, value.unwrap_or(default))
        };
        let positive = |key: &str, value: Option<f32>, default: f32| {
            let x = value.unwrap_or(default);
            if x > 0.0 && x.is_finite() {
                Ok(x)
            } else {
                Err(err(key, format!("{key} must be > 0 and finite, not {x}")))
            }
        };
        let unit = |key: &str, value: Option<[f32; 3]>| -> Result<Vec3> {
            let n = v(key, value, [0.0, 1.0, 0.0])?;
            crate::math::vector::normalize(n).ok_or_else(|| err(key, format!("{key} is zero")))
        };
        let shape = match kind {
            ShapeKind::Sphere => {
                Shape::Sphere { center: v("center", o.center, [0.0; 3])?, radius: positive("radius", o.radius, 1.0)? }
            }
            ShapeKind::Plane => Shape::Plane {
                point: v("point", o.point, [0.0; 3])?,
                normal: unit("normal", o.normal)?,
                size: positive("size", o.size, DEFAULT_PLANE_SIZE)?,
            },
            ShapeKind::Cuboid => {
                let min = v("min", o.min, [-0.5; 3])?;
                let max = v("max", o.max, [0.5; 3])?;
                if min.cmpge(max).any() {
                    return Err(err("max", format!("max {max} must exceed min {min} on every axis")));
                }
                Shape::Cuboid { min, max }
            }
            ShapeKind::Disk => Shape::Disk {
                center: v("center", o.center, [0.0; 3])?,
                normal: unit("normal", o.normal)?,
                radius: positive("radius", o.radius, 1.0)?,
            },
            ShapeKind::Quad => {
                let corner = v("corner", o.corner, [-0.5, -0.5, 0.0])?;
                let edge_u = v("edge_u", o.edge_u, [1.0, 0.0, 0.0])?;
                let edge_v = v("edge_v", o.edge_v, [0.0, 1.0, 0.0])?;
                if edge_u.cross(edge_v).length_squared() < 1e-20 {
                    return Err(err("edge_v", "edge_u and edge_v are parallel (or zero): the quad has no area".into()));
                }
                Shape::Quad { corner, edge_u, edge_v }
            }
        };
        // The shape's own checks, as a backstop.
        shape.validate().map_err(|e| ctx.error(span, Some("shape"), label, e.to_string()))?;
        Ok(shape)
    }

    /// Loads (once) the model file and places a copy at `world`.
    #[allow(clippy::too_many_arguments, reason = "the node's context, passed flat")]
    fn mesh_instance(
        &mut self,
        reference: &str,
        span: &Range<usize>,
        label: &str,
        name: &str,
        named: bool,
        (world, motion): (Transform, Option<Motion>),
        material: Option<MaterialId>,
    ) -> Result<()> {
        let ctx = self.ctx;
        let path = self.existing_file(span, "mesh", label, reference)?;
        let model = match self.models.get(&path) {
            Some(m) => m.clone(),
            None => {
                let scene = crate::load::model::load_in(&path, &mut self.files)
                    .map_err(|e| ctx.error(span, Some("mesh"), label, format!("cannot load '{reference}': {e}")))?;
                self.models.insert(path.clone(), scene.clone());
                scene
            }
        };
        let range = match &motion {
            // A moving node: its motion composed onto each object's (still or moving) transform.
            Some(m) => {
                let range = self.scene.append(model, Transform::IDENTITY);
                for object in &mut self.scene.objects[range.clone()] {
                    object.motion =
                        compose_motion((Some(m), &world), (object.motion.as_ref(), &object.world_from_object));
                    if let Some(om) = &object.motion {
                        object.world_from_object = om.at(f32::NEG_INFINITY);
                    }
                }
                range
            }
            None => self.scene.append(model, world),
        };
        let single = range.len() == 1;
        for object in &mut self.scene.objects[range] {
            if let Some(m) = material {
                object.material = m;
            }
            if named {
                object.name =
                    if single || object.name.is_empty() { name.to_string() } else { format!("{name}/{}", object.name) };
            }
        }
        Ok(())
    }
}

/// R = R_z(z) · R_y(y) · R_x(x) from degrees: about x first, then y, then z (fixed axes).
fn euler_xyz(deg: Vec3) -> Quat {
    Quat::from_rotation_z(deg.z.to_radians())
        * Quat::from_rotation_y(deg.y.to_radians())
        * Quat::from_rotation_x(deg.x.to_radians())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_rotates_about_x_first() {
        let q = euler_xyz(Vec3::new(90.0, 0.0, 90.0));
        // x first: +y → +z; then z: +z stays.
        assert!((q * Vec3::Y).abs_diff_eq(Vec3::Z, 1e-6), "{}", q * Vec3::Y);
        // The other order would give −x.
        assert!((euler_xyz(Vec3::new(0.0, 0.0, 90.0)) * Vec3::X).abs_diff_eq(Vec3::Y, 1e-6));
        assert!((euler_xyz(Vec3::new(0.0, 90.0, 0.0)) * Vec3::Z).abs_diff_eq(Vec3::X, 1e-6));
    }
}
