//! `[[light]]` tables: ambient, directional, point and spot lights (notes:
//! "Illumination") and area lights. Each `type` takes only its own fields; `direction` is the
//! way the light travels (a sun overhead has direction [0, −1, 0]). An area light names an
//! object (`object = "lamp"`: the object of that name, or every object under it when it is
//! a node or a model file); the object's material's `emission` is the radiance it emits.

use super::schema::At;
use super::schema::{LightDef, LightKind};
use super::{finite3, Builder};
use crate::math::Vec3;
use crate::scene::{Attenuation, Light};
use crate::Result;

/// Default spot inner cone half-angle, degrees (glTF's default).
pub(super) const DEFAULT_INNER_ANGLE_DEG: f32 = 0.0;
/// Default spot outer cone half-angle, degrees (glTF's default, π/4).
pub(super) const DEFAULT_OUTER_ANGLE_DEG: f32 = 45.0;

impl Builder<'_> {
    /// Adds every `[[light]]`.
    pub(super) fn lights(&mut self, defs: &[At<LightDef>]) -> Result<()> {
        for (i, def) in defs.iter().enumerate() {
            let span = def.span();
            let l = def.get_ref();
            let ctx = self.ctx;
            let label = format!("light[{i}]");
            let err = |key: Option<&str>, msg: String| ctx.error(&span, key, &label, msg);
            let kind = match l.kind {
                LightKind::Ambient => "ambient",
                LightKind::Directional => "directional",
                LightKind::Point => "point",
                LightKind::Spot => "spot",
                LightKind::Area => "area",
            };

            // Fields each type takes.
            let allowed: &[&str] = match l.kind {
                LightKind::Ambient => &["color", "intensity"],
                LightKind::Area => &["object"],
                LightKind::Directional => &["color", "intensity", "direction"],
                LightKind::Point => &["color", "intensity", "position", "attenuation", "range"],
                LightKind::Spot => &[
                    "color",
                    "intensity",
                    "position",
                    "direction",
                    "attenuation",
                    "range",
                    "inner_angle_deg",
                    "outer_angle_deg",
                ],
            };
            let present = [
                ("color", l.color.is_some()),
                ("intensity", l.intensity.is_some()),
                ("direction", l.direction.is_some()),
                ("position", l.position.is_some()),
                ("attenuation", l.attenuation.is_some()),
                ("range", l.range.is_some()),
                ("inner_angle_deg", l.inner_angle_deg.is_some()),
                ("outer_angle_deg", l.outer_angle_deg.is_some()),
                ("object", l.object.is_some()),
            ];
            if let Some((k, _)) = present.iter().find(|(k, p)| *p && !allowed.contains(k)) {
                let article = if kind.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
                let msg = format!("{article} {kind} light has no field `{k}` (it takes {})", allowed.join(", "));
                return Err(err(Some(k), msg));
            }

            // Common fields.
            let color = match l.color {
                Some(c) => {
                    let c = Vec3::from(c.0);
                    if !(c.is_finite() && c.min_element() >= 0.0) {
                        return Err(err(Some("color"), format!("colour {c} must be finite and ≥ 0")));
                    }
                    c
                }
                None => Vec3::ONE,
            };
            let intensity = l.intensity.unwrap_or(1.0);
            if !(intensity.is_finite() && intensity >= 0.0) {
                return Err(err(Some("intensity"), format!("{intensity} must be finite and ≥ 0")));
            }
            let direction = || -> Result<Vec3> {
                let d = l.direction.ok_or_else(|| err(None, format!("a {kind} light needs `direction`")))?;
                let d = finite3(ctx, &span, "direction", &label, d)?;
                crate::math::vector::normalize(d).ok_or_else(|| err(Some("direction"), "direction is zero".into()))
            };
            let position = || -> Result<Vec3> {
                let p = l.position.ok_or_else(|| err(None, format!("a {kind} light needs `position`")))?;
                finite3(ctx, &span, "position", &label, p)
            };
            let attenuation = || -> Result<Attenuation> {
                let Some([constant, linear, quadratic]) = l.attenuation else { return Ok(Attenuation::NONE) };
                let a = [constant, linear, quadratic];
                if a.iter().any(|v| !(v.is_finite() && *v >= 0.0)) || a.iter().all(|v| *v == 0.0) {
                    let msg = format!("{a:?} must be finite, ≥ 0 and not all zero");
                    return Err(err(Some("attenuation"), msg));
                }
                Ok(Attenuation { constant, linear, quadratic })
            };
            let range = || -> Result<f32> {
                match l.range {
                    None => Ok(f32::INFINITY),
                    Some(r) if r > 0.0 && !r.is_nan() => Ok(r),
                    Some(r) => Err(err(Some("range"), format!("{r} must be > 0"))),
                }
            };

            let light = match l.kind {
                // After the objects exist: see `area_lights`.
                LightKind::Area => continue,
                LightKind::Ambient => Light::Ambient { color, intensity },
                LightKind::Directional => Light::Directional { direction: direction()?, color, intensity },
                LightKind::Point => Light::Point {
                    position: position()?,
                    color,
                    intensity,
                    attenuation: attenuation()?,
                    range: range()?,
                },
                LightKind::Spot => {
                    let inner = l.inner_angle_deg.unwrap_or(DEFAULT_INNER_ANGLE_DEG);
                    let outer = l.outer_angle_deg.unwrap_or(DEFAULT_OUTER_ANGLE_DEG);
                    if !(outer > 0.0 && outer <= 90.0) {
                        return Err(err(Some("outer_angle_deg"), format!("{outer} is not in (0, 90]")));
                    }
                    if !(inner >= 0.0 && inner <= outer) {
                        return Err(err(
                            Some("inner_angle_deg"),
                            format!("{inner} is not in [0, outer_angle_deg = {outer}]"),
                        ));
                    }
                    Light::Spot {
                        position: position()?,
                        direction: direction()?,
                        inner_angle: inner.to_radians(),
                        outer_angle: outer.to_radians(),
                        color,
                        intensity,
                        attenuation: attenuation()?,
                        range: range()?,
                    }
                }
            };
            self.scene.lights.push(light);
        }
        Ok(())
    }

    /// Adds the `[[light]]`s of type `area`, once the objects they name exist.
    pub(super) fn area_lights(&mut self, defs: &[At<LightDef>]) -> Result<()> {
        for (i, def) in defs.iter().enumerate() {
            let l = def.get_ref();
            if l.kind != LightKind::Area {
                continue;
            }
            let span = def.span();
            let label = format!("light[{i}]");
            let Some(name) = &l.object else {
                return Err(self.ctx.error(
                    &span,
                    None,
                    &label,
                    "an area light needs `object`, the name of an emitting object",
                ));
            };
            let under = format!("{name}/");
            let found: Vec<usize> = (0..self.scene.objects.len())
                .filter(|&k| {
                    let n = &self.scene.objects[k].name;
                    n == name || n.starts_with(&under)
                })
                .collect();
            if found.is_empty() {
                let names: Vec<&str> = self.scene.objects.iter().take(12).map(|o| o.name.as_str()).collect();
                let msg = format!("no object is named \"{name}\" (objects: {})", names.join(", "));
                return Err(self.ctx.error(&span, Some("object"), &label, msg));
            }
            for k in found {
                let o = &self.scene.objects[k];
                if let crate::scene::Geometry::Shape(crate::geometry::Shape::Plane { .. }) = o.geometry {
                    let msg = format!("object \"{}\" is an infinite plane, which cannot be an area light", o.name);
                    return Err(self.ctx.error(&span, Some("object"), &label, msg));
                }
                let emits =
                    self.scene.materials.get(o.material as usize).is_some_and(|m| m.emission.max_element() > 0.0);
                if !emits {
                    let msg = format!(
                        "object \"{}\" is an area light but its material emits nothing (set `emission`)",
                        o.name
                    );
                    return Err(self.ctx.error(&span, Some("object"), &label, msg));
                }
                self.scene.lights.push(Light::Area { object: k as u32 });
            }
        }
        Ok(())
    }
}
