//! Animations of a scene: channels of node translations, rotations or scales at keyframe
//! times (seconds), interpolated linearly (rotations spherically, the short way) or held
//! (steps); samplers with equal times share one input accessor (as every accessor of
//! identical content does).

use gltf_json as json;
use json::validation::Checked::Valid;
use nalgebra::{UnitQuaternion, Vector3};

use super::{NodeId, Scene, count, f32x3, index, quaternion};
use crate::SceneError;

/// The values of one animation channel, one per keyframe.
#[derive(Debug, Clone, PartialEq)]
pub enum Track {
    /// Translations.
    Translation(Vec<Vector3<f64>>),
    /// Rotations (interpolated spherically, the short way).
    Rotation(Vec<UnitQuaternion<f64>>),
    /// Scales (a scale of 0 hides a node: visibility switches).
    Scale(Vec<Vector3<f64>>),
}

/// How a channel goes from one keyframe to the next.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// Linearly (spherically for rotations).
    Linear,
    /// Held until the next keyframe.
    Step,
}

impl Scene {
    /// Adds a channel to the animation `name` (created on first use): `node`'s `track`
    /// at `times` (seconds, increasing), with `interpolation` between them.
    pub fn animate(
        &mut self,
        name: &str,
        node: NodeId,
        times: &[f64],
        track: &Track,
        interpolation: Interpolation,
    ) -> Result<(), SceneError> {
        let (values, width, path): (Vec<f32>, usize, _) = match track {
            Track::Translation(v) => (
                v.iter().flat_map(f32x3).collect(),
                3,
                json::animation::Property::Translation,
            ),
            Track::Scale(v) => (
                v.iter().flat_map(f32x3).collect(),
                3,
                json::animation::Property::Scale,
            ),
            Track::Rotation(v) => {
                // Consecutive quaternions in one hemisphere, so that slerp turns the short way.
                let mut previous = [0.0_f32, 0.0, 0.0, 1.0];
                let mut flat = Vec::with_capacity(4 * v.len());
                for q in v {
                    let mut c = quaternion(q);
                    if c.iter().zip(&previous).map(|(a, b)| a * b).sum::<f32>() < 0.0 {
                        c = c.map(|x| -x);
                    }
                    flat.extend_from_slice(&c);
                    previous = c;
                }
                (flat, 4, json::animation::Property::Rotation)
            }
        };
        let interpolation = match interpolation {
            Interpolation::Linear => json::animation::Interpolation::Linear,
            Interpolation::Step => json::animation::Interpolation::Step,
        };
        let input: Vec<f32> = times.iter().map(|&t| t as f32).collect();
        let increasing = input.windows(2).all(|w| w[0] < w[1]);
        if input.is_empty() || !increasing || values.len() != width * input.len() {
            return Err(SceneError::Keyframes(name.to_owned()));
        }
        if !values.iter().chain(&input).all(|x| x.is_finite()) {
            return Err(SceneError::NonFinite(name.to_owned()));
        }
        let input = self.floats(&input, 1, None, true);
        let output = self.floats(&values, width, None, false);
        let at = match self.animations.iter().position(|(n, _)| n == name) {
            Some(at) => at,
            None => {
                let animation = json::Animation {
                    extensions: None,
                    extras: Default::default(),
                    channels: Vec::new(),
                    name: Some(name.to_owned()),
                    samplers: Vec::new(),
                };
                self.animations.push((name.to_owned(), animation));
                self.animations.len() - 1
            }
        };
        let animation = &mut self.animations[at].1;
        let sampler = index(count(animation.samplers.len()));
        animation.samplers.push(json::animation::Sampler {
            extensions: None,
            extras: Default::default(),
            input,
            interpolation: Valid(interpolation),
            output,
        });
        animation.channels.push(json::animation::Channel {
            sampler,
            target: json::animation::Target {
                extensions: None,
                extras: Default::default(),
                node: index(node.0),
                path: Valid(path),
            },
            extensions: None,
            extras: Default::default(),
        });
        Ok(())
    }
}
