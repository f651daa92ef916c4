//! Reading scenes back with the `gltf` crate: nodes by name, world transforms in f64 (each
//! node's f32 TRS or matrix converted first, quaternions renormalised in f64), mesh
//! positions and animation keyframes; and the fixtures.
#![allow(
    dead_code,
    unreachable_pub,
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic
)]

use ctr_mechanics::{Actuation, Configuration, Robot};
use nalgebra::{Matrix4, Point3, Quaternion, UnitQuaternion, Vector3};

/// A GLB read back.
pub struct Doc {
    pub gltf: gltf::Gltf,
    pub blob: Vec<u8>,
    parents: Vec<Option<usize>>,
}

impl Doc {
    pub fn read(glb: &[u8]) -> Self {
        let gltf = gltf::Gltf::from_slice(glb).expect("a GLB gltf reads");
        let blob = gltf.blob.clone().unwrap_or_default();
        let mut parents = vec![None; gltf.nodes().count()];
        for node in gltf.nodes() {
            for child in node.children() {
                parents[child.index()] = Some(node.index());
            }
        }
        Self {
            gltf,
            blob,
            parents,
        }
    }

    pub fn node(&self, name: &str) -> gltf::Node<'_> {
        self.gltf
            .nodes()
            .find(|n| n.name() == Some(name))
            .unwrap_or_else(|| panic!("no node named {name}"))
    }

    pub fn names(&self) -> Vec<String> {
        self.gltf
            .nodes()
            .filter_map(|n| n.name().map(str::to_owned))
            .collect()
    }

    /// The local matrix of node `index` in f64.
    pub fn local(&self, index: usize) -> Matrix4<f64> {
        let node = self.gltf.nodes().nth(index).unwrap();
        match node.transform() {
            gltf::scene::Transform::Matrix { matrix } => {
                Matrix4::from_fn(|r, c| f64::from(matrix[c][r]))
            }
            gltf::scene::Transform::Decomposed {
                translation: t,
                rotation: q,
                scale: s,
            } => {
                let [x, y, z, w] = q.map(f64::from);
                let rotation = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z));
                let mut m = rotation.to_homogeneous();
                for c in 0..3 {
                    for r in 0..3 {
                        m[(r, c)] *= f64::from(s[c]);
                    }
                }
                for r in 0..3 {
                    m[(r, 3)] = f64::from(t[r]);
                }
                m
            }
        }
    }

    /// The world matrix of node `index` (the root's mapping included).
    pub fn world(&self, index: usize) -> Matrix4<f64> {
        self.world_with(index, |i| self.local(i))
    }

    fn world_with(&self, index: usize, local: impl Fn(usize) -> Matrix4<f64>) -> Matrix4<f64> {
        let mut m = local(index);
        let mut at = index;
        while let Some(parent) = self.parents[at] {
            m = local(parent) * m;
            at = parent;
        }
        m
    }

    /// The world matrix of node `name` at time `t` of animation `animation`, every node's
    /// animated translation, rotation and scale sampled as the glTF specification says
    /// (linear: lerp, rotations slerp; step: held), in f64.
    pub fn world_at(&self, name: &str, animation: &str, t: f64) -> Matrix4<f64> {
        let animation = self
            .gltf
            .animations()
            .find(|a| a.name() == Some(animation))
            .unwrap_or_else(|| panic!("no animation {animation}"));
        let local = |index: usize| {
            let node = self.gltf.nodes().nth(index).unwrap();
            let gltf::scene::Transform::Decomposed {
                translation,
                rotation,
                scale,
            } = node.transform()
            else {
                return self.local(index);
            };
            let mut trs = [
                translation.map(f64::from).to_vec(),
                rotation.map(f64::from).to_vec(),
                scale.map(f64::from).to_vec(),
            ];
            for channel in animation.channels() {
                if channel.target().node().index() != index {
                    continue;
                }
                let reader = channel.reader(|_| Some(&self.blob));
                let times: Vec<f64> = reader.read_inputs().unwrap().map(f64::from).collect();
                let (slot, width) = match channel.target().property() {
                    gltf::animation::Property::Translation => (0, 3),
                    gltf::animation::Property::Rotation => (1, 4),
                    gltf::animation::Property::Scale => (2, 3),
                    gltf::animation::Property::MorphTargetWeights => continue,
                };
                let values: Vec<f64> = match reader.read_outputs().unwrap() {
                    gltf::animation::util::ReadOutputs::Translations(v) => {
                        v.flatten().map(f64::from).collect()
                    }
                    gltf::animation::util::ReadOutputs::Scales(v) => {
                        v.flatten().map(f64::from).collect()
                    }
                    gltf::animation::util::ReadOutputs::Rotations(v) => {
                        v.into_f32().flatten().map(f64::from).collect()
                    }
                    gltf::animation::util::ReadOutputs::MorphTargetWeights(_) => continue,
                };
                let key = |k: usize| values[width * k..width * (k + 1)].to_vec();
                let k = times.iter().rposition(|&x| x <= t).unwrap_or(0);
                let step =
                    channel.sampler().interpolation() == gltf::animation::Interpolation::Step;
                trs[slot] = if t <= times[0] || k + 1 == times.len() || step {
                    key(if t <= times[0] { 0 } else { k })
                } else {
                    let u = (t - times[k]) / (times[k + 1] - times[k]);
                    let (a, b) = (key(k), key(k + 1));
                    if slot == 1 {
                        let q = |v: &[f64]| {
                            UnitQuaternion::from_quaternion(Quaternion::new(v[3], v[0], v[1], v[2]))
                        };
                        let q = q(&a).slerp(&q(&b), u);
                        vec![q.i, q.j, q.k, q.w]
                    } else {
                        a.iter().zip(&b).map(|(x, y)| x + u * (y - x)).collect()
                    }
                };
            }
            let [x, y, z, w] = [trs[1][0], trs[1][1], trs[1][2], trs[1][3]];
            let rotation = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z));
            let mut m = rotation.to_homogeneous();
            for c in 0..3 {
                for r in 0..3 {
                    m[(r, c)] *= trs[2][c];
                }
                m[(c, 3)] = trs[0][c];
            }
            m
        };
        self.world_with(self.node(name).index(), local)
    }

    pub fn world_of(&self, name: &str) -> Matrix4<f64> {
        self.world(self.node(name).index())
    }

    /// The positions of node `name`'s mesh (its first primitive), in its own coordinates.
    pub fn positions(&self, name: &str) -> Vec<Point3<f64>> {
        let node = self.node(name);
        let mesh = node.mesh().expect("the node has a mesh");
        let primitive = mesh.primitives().next().unwrap();
        let reader = primitive.reader(|_| Some(&self.blob));
        reader
            .read_positions()
            .unwrap()
            .map(|p| Point3::from(p.map(f64::from)))
            .collect()
    }

    /// The keyframe times of the channels of animation `name` that target node `node`.
    pub fn keyframes(&self, animation: &str, node: &str) -> Vec<(String, Vec<f32>)> {
        let target = self.node(node).index();
        let animation = self
            .gltf
            .animations()
            .find(|a| a.name() == Some(animation))
            .unwrap_or_else(|| panic!("no animation {animation}"));
        animation
            .channels()
            .filter(|c| c.target().node().index() == target)
            .map(|c| {
                let reader = c.reader(|_| Some(&self.blob));
                let times = reader.read_inputs().unwrap().collect();
                (format!("{:?}", c.target().property()), times)
            })
            .collect()
    }
}

/// A world position in the robot's base frame: the inverse of (x, y, z) → s·(x, z, −y).
pub fn base_frame(world: &Matrix4<f64>, metres_per_unit: f64) -> Vector3<f64> {
    let w = world.fixed_view::<3, 1>(0, 3);
    Vector3::new(w[0], -w[2], w[1]) / metres_per_unit
}

/// A robot fixture of `fixtures/`.
pub fn robot(text: &str) -> (Robot, Actuation) {
    let config: Configuration = ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str(text)
        .unwrap();
    config.validate().unwrap()
}

pub const THREE_TUBE: &str = include_str!("../../../../fixtures/ctr-three-tube.ron");
pub const SNAPPING: &str = include_str!("../../../../fixtures/ctr-snapping.ron");
pub const H811: &str = include_str!("../../../../fixtures/hexapod-h811.ron");
pub const BORA: &str = include_str!("../../../../fixtures/hexapod-bora-controller.ron");
pub const OBSTACLE: &str = include_str!("../../../../fixtures/ctr-obstacle.obj");

/// A hexapod fixture.
pub fn hexapod(text: &str) -> hexapod_model::Geometry {
    let file: hexapod_model::GeometryFile = ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str(text)
        .unwrap();
    hexapod_model::Geometry::try_from(file).unwrap()
}

/// The distance from `p` to the polyline through `points`.
pub fn distance_to_polyline(p: &Point3<f64>, points: &[Point3<f64>]) -> f64 {
    points
        .windows(2)
        .map(|w| {
            let d = w[1] - w[0];
            let u = ((p - w[0]).dot(&d) / d.norm_squared().max(f64::MIN_POSITIVE)).clamp(0.0, 1.0);
            (p - (w[0] + d * u)).norm()
        })
        .fold(f64::INFINITY, f64::min)
}
