//! glTF animations as motion-blur keyframes ([`crate::math::Motion`]).
//!
//! Only the file's **first** animation clip is read, and of it only node `translation`,
//! `rotation` and `scale` channels (morph-target weights are skipped with a warning).
//! Interpolation: LINEAR (lerp; slerp for rotations) and STEP as the spec defines them;
//! CUBICSPLINE keys take their values without their tangents (interpolated linearly), with a
//! warning. A node's local transform at time t is T(t)·R(t)·S(t), each part from its channel,
//! else the node's own; a mesh (or camera) node's world transform keys are the products of
//! its ancestors' and its own local transforms at the union of the key times of every
//! animated node on its path (between keys those products are interpolated; a STEP channel
//! adds a key just before each step, so the world keys step too).
//!
//! The clip's times become key times as they are (seconds); the shutter stays closed unless
//! the scene opens it (`shutter_open`, `shutter_close`, `--shutter`), so an animated file
//! renders its first key's pose, sharp, until asked for blur.

use crate::math::{Keyframe, Mat4, Quat, Vec3};
use crate::{Error, FileLoc, Result};
use gltf::accessor::{DataType, Dimensions};
use gltf::animation::{util::ReadOutputs, Interpolation, Property};
use std::collections::HashMap;
use std::path::Path;

/// One channel's keys: times and values (a CUBICSPLINE's middle values), and whether it steps.
struct Track<T> {
    times: Vec<f32>,
    values: Vec<T>,
    step: bool,
}

impl<T: Copy> Track<T> {
    /// The value at `t`: the end values outside the keys, the previous key's for STEP, else
    /// `mix` of the two keys about t.
    fn at(&self, t: f32, mix: impl Fn(T, T, f32) -> T) -> T {
        let n = self.times.len();
        if t <= self.times[0] {
            return self.values[0];
        }
        if t >= self.times[n - 1] {
            return self.values[n - 1];
        }
        let b = self.times.partition_point(|&k| k <= t);
        let a = b - 1;
        if self.step {
            return self.values[a];
        }
        let s = (t - self.times[a]) / (self.times[b] - self.times[a]);
        mix(self.values[a], self.values[b], s)
    }
}

/// The animated parts of one node.
#[derive(Default)]
pub(super) struct NodeTracks {
    translation: Option<Track<Vec3>>,
    rotation: Option<Track<Quat>>,
    scale: Option<Track<Vec3>>,
}

impl NodeTracks {
    /// The key times of every channel; a STEP channel adds the instant just before each of
    /// its steps (the previous f32), so the world keys hold the value up to the step.
    fn times(&self) -> Vec<f32> {
        let mut out = Vec::new();
        let mut add = |times: &[f32], step: bool| {
            out.extend_from_slice(times);
            if step {
                out.extend(times.iter().skip(1).map(|t| t.next_down()));
            }
        };
        if let Some(k) = &self.translation {
            add(&k.times, k.step);
        }
        if let Some(k) = &self.rotation {
            add(&k.times, k.step);
        }
        if let Some(k) = &self.scale {
            add(&k.times, k.step);
        }
        out
    }
}

/// The first clip's tracks, by node index.
pub(super) struct Animation {
    nodes: HashMap<usize, NodeTracks>,
}

impl Animation {
    /// Reads the first animation clip (none: `None`).
    ///
    /// # Errors
    /// A sampler whose input is not a strictly increasing list of finite FLOAT times, whose
    /// output has the wrong type or count, named `animations[0].samplers[i]`.
    pub(super) fn read(
        path: &Path,
        doc: &gltf::Document,
        buffers: &[gltf::buffer::Data],
        warnings: &mut Vec<String>,
    ) -> Result<Option<Self>> {
        let Some(clip) = doc.animations().next() else { return Ok(None) };
        if doc.animations().len() > 1 {
            warnings.push(format!(
                "{}: the file has {} animations; motion blur reads the first only",
                path.display(),
                doc.animations().len()
            ));
        }
        let mut nodes: HashMap<usize, NodeTracks> = HashMap::new();
        let mut cubic = false;
        for channel in clip.channels() {
            let sampler = channel.sampler();
            let at = format!("animations[0].samplers[{}]", sampler.index());
            let err = |what: &str, msg: String| Error::parse(FileLoc::field(path, format!("{at}.{what}")), msg);
            let property = channel.target().property();
            if property == Property::MorphTargetWeights {
                warnings.push(format!("{}: {at}: morph-target weights are not animated; skipped", path.display()));
                continue;
            }
            let (input, output) = (sampler.input(), sampler.output());
            if input.data_type() != DataType::F32 || input.dimensions() != Dimensions::Scalar {
                return Err(err("input", "key times must be FLOAT SCALAR".into()));
            }
            let want = if property == Property::Rotation { Dimensions::Vec4 } else { Dimensions::Vec3 };
            let ok_type = output.data_type() == DataType::F32
                || (property == Property::Rotation
                    && matches!(output.data_type(), DataType::I8 | DataType::U8 | DataType::I16 | DataType::U16)
                    && output.normalized());
            if output.dimensions() != want || !ok_type {
                return Err(err("output", format!("a {property:?} channel needs FLOAT {want:?} values")));
            }
            let reader = channel.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
            let times: Vec<f32> = reader.read_inputs().ok_or_else(|| err("input", "unreadable".into()))?.collect();
            if times.is_empty() {
                return Err(err("input", "no key times".into()));
            }
            if let Some(t) = times.iter().find(|t| !t.is_finite()) {
                return Err(err("input", format!("key time {t} is not finite")));
            }
            for (i, w) in times.windows(2).enumerate() {
                if w[1] <= w[0] {
                    return Err(err(
                        "input",
                        format!("key {} at {} is not after the previous key at {}", i + 1, w[1], w[0]),
                    ));
                }
            }
            let interpolation = sampler.interpolation();
            let per_key = if interpolation == Interpolation::CubicSpline { 3 } else { 1 };
            cubic |= per_key == 3;
            let outputs = reader.read_outputs().ok_or_else(|| err("output", "unreadable".into()))?;
            // A CUBICSPLINE key is (in-tangent, value, out-tangent): keep the value.
            let middle = |n: usize| -> Result<Vec<usize>> {
                if n != times.len() * per_key {
                    return Err(err(
                        "output",
                        format!("{n} values for {} keys (need {})", times.len(), times.len() * per_key),
                    ));
                }
                Ok((0..times.len()).map(|k| k * per_key + per_key / 2).collect())
            };
            let step = interpolation == Interpolation::Step;
            let finite3 = |v: Vec<Vec3>| -> Result<Vec<Vec3>> {
                let pick = middle(v.len())?;
                let out: Vec<Vec3> = pick.into_iter().map(|i| v[i]).collect();
                match out.iter().find(|v| !v.is_finite()) {
                    Some(bad) => Err(err("output", format!("value {bad} is not finite"))),
                    None => Ok(out),
                }
            };
            let tracks = nodes.entry(channel.target().node().index()).or_default();
            match outputs {
                ReadOutputs::Translations(it) => {
                    let values = finite3(it.map(Vec3::from).collect())?;
                    tracks.translation = Some(Track { times, values, step });
                }
                ReadOutputs::Scales(it) => {
                    let values = finite3(it.map(Vec3::from).collect())?;
                    if values.iter().any(|s| s.cmpeq(Vec3::ZERO).any()) {
                        return Err(err("output", "a scale factor is zero".into()));
                    }
                    tracks.scale = Some(Track { times, values, step });
                }
                ReadOutputs::Rotations(it) => {
                    let v: Vec<Quat> = it.into_f32().map(Quat::from_array).collect();
                    let pick = middle(v.len())?;
                    let values: Vec<Quat> = pick.into_iter().map(|i| v[i]).collect();
                    if values.iter().any(|q| !q.is_finite() || q.length_squared() < 1e-12) {
                        return Err(err("output", "a rotation is not a finite, non-zero quaternion".into()));
                    }
                    let values = values.into_iter().map(Quat::normalize).collect();
                    tracks.rotation = Some(Track { times, values, step });
                }
                ReadOutputs::MorphTargetWeights(_) => {}
            }
        }
        if cubic {
            warnings.push(format!(
                "{}: animations[0]: CUBICSPLINE keys are read as their values, interpolated linearly \
                 (their tangents are ignored)",
                path.display()
            ));
        }
        Ok(Some(Self { nodes }))
    }

    /// The world-transform keys of the node at the end of `chain` (root first): the product
    /// of the chain's local transforms at the union of their key times, or `None` when no
    /// node of the chain is animated.
    pub(super) fn world_keys(&self, doc: &gltf::Document, chain: &[usize]) -> Option<Vec<Keyframe>> {
        let mut times: Vec<f32> = chain.iter().filter_map(|n| self.nodes.get(n)).flat_map(NodeTracks::times).collect();
        if times.is_empty() {
            return None;
        }
        times.sort_by(f32::total_cmp);
        times.dedup();
        let nodes: Vec<gltf::Node> = chain.iter().filter_map(|&i| doc.nodes().nth(i)).collect();
        let keys = times
            .into_iter()
            .map(|t| {
                let m = nodes.iter().fold(Mat4::IDENTITY, |m, n| m * self.local_at(n, t));
                Keyframe::from_matrix(t, m)
            })
            .collect();
        Some(keys)
    }

    /// Node `n`'s local transform at `t`: its channels' values, else its own parts.
    fn local_at(&self, n: &gltf::Node, t: f32) -> Mat4 {
        let Some(tracks) = self.nodes.get(&n.index()) else {
            return Mat4::from_cols_array_2d(&n.transform().matrix());
        };
        let (t0, r0, s0) = n.transform().decomposed();
        let tr = tracks.translation.as_ref().map_or(Vec3::from(t0), |k| k.at(t, |a, b, s| a.lerp(b, s)));
        let rot = tracks
            .rotation
            .as_ref()
            .map_or(Quat::from_array(r0).normalize(), |k| k.at(t, |a, b, s| a.slerp(b, s).normalize()));
        let sc = tracks.scale.as_ref().map_or(Vec3::from(s0), |k| k.at(t, |a, b, s| a.lerp(b, s)));
        Mat4::from_scale_rotation_translation(sc, rot, tr)
    }
}
