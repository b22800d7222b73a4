//! Keyframed transforms for motion blur (notes: distributed ray tracing, "motion blur":
//! rays are distributed in time, and each sees the scene where it is at its time).
//!
//! A [`Motion`] is pbrt's `AnimatedTransform` simplified to keyframes: a list of keys
//! (time, translation T, rotation quaternion R, scale S), strictly increasing in time. At
//! time t between keys a and b, with s = (t − t_a)/(t_b − t_a), the transform is
//!
//! M(t) = T(lerp(T_a, T_b, s)) · R(slerp(R_a, R_b, s)) · S(lerp(S_a, S_b, s)),
//!
//! and before the first key (after the last) it is the first (last) key's. Keys given as
//! matrices are decomposed into T·R·S ([`Keyframe::from_matrix`]); shear is not
//! representable and is lost.
//!
//! [`Motion::bounds`] bounds the region a set of object-space points sweeps: exactly the
//! union of the keys' boxes while a segment only translates (a moving convex set stays in
//! the convex hull of its end positions), else the union of boxes at [`BOUND_SAMPLES`]
//! times per segment, each inflated by half the sample spacing times a bound on the speed
//! of any point: ‖dx/ds‖ ≤ ‖ΔT‖ + θ·max‖S p‖ + ‖ΔS‖_∞·‖p‖, θ the segment's rotation angle.

use glam::{Mat4, Quat, Vec3};

use crate::geometry::Aabb;
use crate::math::Transform;
use crate::{Error, Result};

/// One key of a [`Motion`]: the transform T·R·S at `time`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Keyframe {
    /// The key's time (the shutter's units, see [`crate::camera::Shutter`]).
    pub time: f32,
    /// Translation T.
    pub translation: Vec3,
    /// Rotation R (a unit quaternion).
    pub rotation: Quat,
    /// Scale S (no factor zero).
    pub scale: Vec3,
}

impl Keyframe {
    /// A key from its parts (the rotation is normalized).
    pub fn new(time: f32, translation: Vec3, rotation: Quat, scale: Vec3) -> Self {
        Self { time, translation, rotation: rotation.normalize(), scale }
    }

    /// A key from a matrix decomposed into T·R·S (glam's decomposition; shear is lost, a
    /// mirror becomes a negative x scale).
    pub fn from_matrix(time: f32, m: Mat4) -> Self {
        let (scale, rotation, translation) = m.to_scale_rotation_translation();
        Self { time, translation, rotation: rotation.normalize(), scale }
    }

    /// The key's transform T·R·S as a matrix.
    pub fn matrix(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.rotation, self.translation)
    }
}

/// Samples per segment of [`Motion::bounds`] when the segment rotates or scales.
pub const BOUND_SAMPLES: usize = 16;

/// A keyframed transform (see the module docs): at least one key, times finite and strictly
/// increasing, every value finite, no scale factor zero.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Motion {
    keys: Vec<Keyframe>,
}

impl Motion {
    /// A motion from keys.
    ///
    /// # Errors
    /// Names `{field}[i].time` when a time is not finite or not after the previous one,
    /// `{field}[i].translate`/`rotate`/`scale` for a non-finite value or a zero scale, and
    /// `field` when there are no keys.
    pub fn new(field: &str, keys: Vec<Keyframe>) -> Result<Self> {
        if keys.is_empty() {
            return Err(Error::invalid(field, "a motion needs at least one key"));
        }
        for (i, k) in keys.iter().enumerate() {
            if !k.time.is_finite() {
                return Err(Error::invalid(format!("{field}[{i}].time"), format!("{} is not finite", k.time)));
            }
            if i > 0 && k.time <= keys[i - 1].time {
                return Err(Error::invalid(
                    format!("{field}[{i}].time"),
                    format!("{} must be after the previous key's time {}", k.time, keys[i - 1].time),
                ));
            }
            if !k.translation.is_finite() {
                return Err(Error::invalid(format!("{field}[{i}].translate"), "values must be finite"));
            }
            if !k.rotation.is_finite() || k.rotation.length_squared() < 1e-12 {
                return Err(Error::invalid(format!("{field}[{i}].rotate"), "must be a finite, non-zero rotation"));
            }
            if !k.scale.is_finite() || k.scale.abs().min_element() < 1e-12 {
                return Err(Error::invalid(format!("{field}[{i}].scale"), "factors must be finite and non-zero"));
            }
        }
        let keys = keys.into_iter().map(|k| Keyframe { rotation: k.rotation.normalize(), ..k }).collect();
        Ok(Self { keys })
    }

    /// Checks the invariants again (for a motion that came through serde).
    ///
    /// # Errors
    /// As [`Motion::new`].
    pub fn validate(&self, field: &str) -> Result<()> {
        Self::new(field, self.keys.clone()).map(|_| ())
    }

    /// The keys, in time order.
    pub fn keys(&self) -> &[Keyframe] {
        &self.keys
    }

    /// Whether the transform changes at all (some key differs from the first).
    pub fn moves(&self) -> bool {
        let k0 = &self.keys[0];
        self.keys.iter().any(|k| k.translation != k0.translation || k.rotation != k0.rotation || k.scale != k0.scale)
    }

    /// The interpolated key at `time` (clamped to the first and last keys).
    pub fn key_at(&self, time: f32) -> Keyframe {
        let keys = &self.keys;
        let last = keys.len() - 1;
        if time <= keys[0].time || last == 0 {
            return keys[0];
        }
        if time >= keys[last].time {
            return keys[last];
        }
        // The segment [a, a + 1] holding `time`.
        let a = keys.partition_point(|k| k.time <= time) - 1;
        let (ka, kb) = (&keys[a], &keys[a + 1]);
        let s = (time - ka.time) / (kb.time - ka.time);
        lerp_key(ka, kb, s, time)
    }

    /// The transform M(t) at `time`, with its inverse S⁻¹·R⁻¹·T⁻¹ formed from the parts.
    pub fn at(&self, time: f32) -> Transform {
        let k = self.key_at(time);
        Transform::from_trs_parts(k.translation, k.rotation, k.scale)
    }

    /// This motion with `left` applied after every key (`left · M(t)`, each product
    /// decomposed again into T·R·S).
    pub fn then(&self, left: &Transform) -> Motion {
        let keys = self.keys.iter().map(|k| Keyframe::from_matrix(k.time, left.matrix() * k.matrix())).collect();
        Motion { keys }
    }

    /// A box holding every point of the convex hull of `points` (object space) at every
    /// time (see the module docs).
    pub fn bounds(&self, points: &[Vec3]) -> Aabb {
        let reach = points.iter().fold(0.0f32, |r, p| r.max(p.length()));
        let box_at = |k: &Keyframe| {
            let m = k.matrix();
            Aabb::from_points(points.iter().map(|p| m.transform_point3(*p)).collect::<Vec<_>>().iter())
        };
        let mut b = box_at(&self.keys[0]);
        for pair in self.keys.windows(2) {
            let (ka, kb) = (&pair[0], &pair[1]);
            b = b.union(box_at(kb));
            if ka.rotation == kb.rotation && ka.scale == kb.scale {
                continue; // Translation only: the end boxes hold the sweep.
            }
            let theta = angle_between(ka.rotation, kb.rotation);
            let smax = ka.scale.abs().max(kb.scale.abs()).max_element();
            let speed = (kb.translation - ka.translation).length()
                + theta * smax * reach
                + (kb.scale - ka.scale).abs().max_element() * reach;
            let n = BOUND_SAMPLES;
            // Sample times at the centres of n equal parts: every s is within 1/(2n) of one.
            let grow = speed * 0.5 / n as f32;
            for i in 0..n {
                let s = (i as f32 + 0.5) / n as f32;
                let k = lerp_key(ka, kb, s, ka.time + s * (kb.time - ka.time));
                let bi = box_at(&k);
                b = b.union(Aabb { min: bi.min - Vec3::splat(grow), max: bi.max + Vec3::splat(grow) });
            }
        }
        // Round-off of the products: grow by a relative ulp margin.
        let margin = (b.min.abs().max(b.max.abs()).max_element()) * 4.0 * f32::EPSILON;
        Aabb { min: b.min - Vec3::splat(margin), max: b.max + Vec3::splat(margin) }
    }
}

/// The product `outer(t) · inner(t)` of two transforms of which either may move (a still one
/// is `None` with its fixed transform), keyed at the union of both key times (each product
/// decomposed into T·R·S): how a moving parent's motion composes with its child's. Between
/// keys the result interpolates the products, which matches the exact product at the keys
/// and, when only one side moves or both only translate, everywhere. `None` when neither
/// moves.
pub fn compose(outer: (Option<&Motion>, &Transform), inner: (Option<&Motion>, &Transform)) -> Option<Motion> {
    let at = |(m, still): (Option<&Motion>, &Transform), t: f32| m.map_or(still.matrix(), |m| m.at(t).matrix());
    let mut times: Vec<f32> =
        outer.0.iter().chain(inner.0.iter()).flat_map(|m| m.keys.iter().map(|k| k.time)).collect();
    if times.is_empty() {
        return None;
    }
    times.sort_by(f32::total_cmp);
    times.dedup();
    let keys = times.into_iter().map(|t| Keyframe::from_matrix(t, at(outer, t) * at(inner, t))).collect();
    Some(Motion { keys })
}

/// The rotation angle from `a` to `b` along the shorter arc (slerp's path), radians.
fn angle_between(a: Quat, b: Quat) -> f32 {
    let d = a.dot(b).abs().min(1.0);
    2.0 * d.acos()
}

/// Keys `a` and `b` interpolated at `s` ∈ [0, 1]: lerp, slerp (shorter arc), lerp.
fn lerp_key(a: &Keyframe, b: &Keyframe, s: f32, time: f32) -> Keyframe {
    Keyframe {
        time,
        translation: a.translation.lerp(b.translation, s),
        rotation: a.rotation.slerp(b.rotation, s).normalize(),
        scale: a.scale.lerp(b.scale, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::Rng;

    fn key(t: f32, x: f32, angle: f32, s: f32) -> Keyframe {
        Keyframe::new(t, Vec3::new(x, 0.0, 0.0), Quat::from_rotation_z(angle), Vec3::splat(s))
    }

    #[test]
    fn interpolates_between_and_clamps_outside_the_keys() {
        let m = Motion::new("motion", vec![key(0.0, 0.0, 0.0, 1.0), key(1.0, 2.0, 1.0, 3.0)]).unwrap();
        let k = m.key_at(0.5);
        assert!((k.translation.x - 1.0).abs() < 1e-6 && (k.scale.x - 2.0).abs() < 1e-6);
        assert!((angle_between(Quat::IDENTITY, k.rotation) - 0.5).abs() < 1e-5);
        assert_eq!(m.key_at(-3.0), m.keys()[0]);
        assert_eq!(m.key_at(7.0), m.keys()[1]);
        let t = m.at(0.25);
        assert!((t.matrix() * t.inverse_matrix()).abs_diff_eq(Mat4::IDENTITY, 1e-5));
    }

    #[test]
    fn bad_keys_name_the_field() {
        let e = Motion::new("object.motion", vec![key(1.0, 0.0, 0.0, 1.0), key(1.0, 1.0, 0.0, 1.0)]).unwrap_err();
        assert!(e.to_string().contains("object.motion[1].time"), "{e}");
        let e = Motion::new("m", vec![key(0.0, f32::NAN, 0.0, 1.0)]).unwrap_err();
        assert!(e.to_string().contains("m[0].translate"), "{e}");
        let e = Motion::new("m", vec![key(0.0, 0.0, 0.0, 0.0)]).unwrap_err();
        assert!(e.to_string().contains("m[0].scale"), "{e}");
        assert!(Motion::new("m", vec![]).is_err());
    }

    #[test]
    fn composing_with_a_still_parent_keeps_the_keys() {
        let child = Motion::new("m", vec![key(0.0, 0.0, 0.0, 1.0), key(1.0, 2.0, 0.5, 1.0)]).unwrap();
        let parent = Transform::translate(Vec3::new(0.0, 5.0, 0.0));
        let m = compose((None, &parent), (Some(&child), &Transform::IDENTITY)).unwrap();
        for t in [0.0, 0.3, 1.0] {
            let (a, b) = (m.at(t).matrix(), parent.matrix() * child.at(t).matrix());
            assert!(a.abs_diff_eq(b, 1e-5), "{t}: {a} vs {b}");
        }
        assert!(compose((None, &parent), (None, &parent)).is_none());
        // Two moving sides: keyed at the union of the key times.
        let other = Motion::new("m", vec![key(0.5, 1.0, 0.0, 1.0), key(2.0, 3.0, 0.0, 1.0)]).unwrap();
        let both = compose((Some(&other), &parent), (Some(&child), &parent)).unwrap();
        let times: Vec<f32> = both.keys().iter().map(|k| k.time).collect();
        assert_eq!(times, vec![0.0, 0.5, 1.0, 2.0]);
    }

    #[test]
    fn matrices_decompose_into_their_keys() {
        let k = key(0.0, 3.0, 0.7, 2.0);
        let back = Keyframe::from_matrix(0.0, k.matrix());
        assert!(back.matrix().abs_diff_eq(k.matrix(), 1e-5));
    }

    #[test]
    fn bounds_hold_the_swept_points() {
        // A rotating, scaling, translating box: every point at every time is inside.
        let pts: Vec<Vec3> =
            (0..8).map(|i| Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, (i >> 2) as f32) * 2.0 - 1.0).collect();
        let m =
            Motion::new("m", vec![key(0.0, 0.0, 0.0, 1.0), key(1.0, 3.0, 2.5, 0.5), key(2.0, 3.0, -1.0, 2.0)]).unwrap();
        let b = m.bounds(&pts);
        let mut rng = Rng::new(&[7]);
        for _ in 0..20_000 {
            let t = rng.next_f32() * 2.4 - 0.2;
            let p = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - 1.0;
            let w = m.at(t).point(p);
            assert!(w.cmpge(b.min).all() && w.cmple(b.max).all(), "{t} {p} -> {w} outside {b:?}");
        }
        // Pure translation: exactly the end boxes (up to the ulp margin).
        let slide = Motion::new("m", vec![key(0.0, 0.0, 0.0, 1.0), key(1.0, 5.0, 0.0, 1.0)]).unwrap();
        let b = slide.bounds(&pts);
        assert!((b.min.x + 1.0).abs() < 1e-4 && (b.max.x - 6.0).abs() < 1e-4, "{b:?}");
    }
}
