//! The scene builder: materials, meshes (triangles, lines, points), a node tree and
//! animations, turned into a glTF 2.0 document ([`gltf_json::Root`]) and its one binary
//! buffer.
//!
//! Every node hangs under one root node, `microkin`, whose matrix maps the robots' z-up
//! base frame to glTF's y-up scene and the file's length unit to metres: a base-frame
//! point (x, y, z) is at s·(x, z, −y) with s = 1 (metres) or 10⁻³ (millimetres). The
//! matrix's entries are 0, ±s, so the mapping adds no rounding beyond s's own.
//!
//! glTF stores f32 numbers (about 7 digits: 4·10⁻⁹ m at 0.1 m). A frame that must be
//! exact ([`Scene::frame`]: a robot tip, a hexapod platform) is therefore two nodes: an
//! unnamed parent at the f32-rounded position and the named node at the remainder (a few
//! 10⁻⁹ in f32, exact to 10⁻¹⁶) with the rotation, so a reader that sums the translations
//! in f64 gets the position to about 10⁻¹⁵ of the robot's size.
//!
//! Each accessor has its own buffer view, 4-byte aligned, and accessors of identical content
//! are one; positions carry their f32 min and max; indices are u16 when the vertices allow
//! it. Triangles carry no normals: glTF
//! readers then shade them flat.

use std::collections::HashMap;

use gltf_json as json;
use json::validation::Checked::Valid;
use json::validation::USize64;
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};

use crate::SceneError;

mod animation;
mod buffers;

pub use animation::{Interpolation, Track};

/// A material of the scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct MaterialId(u32);

/// A mesh of the scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct MeshId(u32);

/// A node of the scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct NodeId(u32);

/// The length unit of the data given to a scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LengthUnit {
    /// Metres.
    Metre,
    /// Millimetres.
    Millimetre,
}

impl LengthUnit {
    /// Metres per unit.
    pub fn metres(self) -> f64 {
        match self {
            Self::Metre => 1.0,
            Self::Millimetre => 1e-3,
        }
    }
}

/// How a primitive's vertices are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    Triangles,
    LineStrip,
    Lines,
    Points,
}

/// A node's local transform (translation, rotation, scale), in the scene's units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trs {
    /// Translation.
    pub translation: Vector3<f64>,
    /// Rotation.
    pub rotation: UnitQuaternion<f64>,
    /// Scale per axis.
    pub scale: Vector3<f64>,
}

impl Trs {
    /// The identity.
    pub fn identity() -> Self {
        Self {
            translation: Vector3::zeros(),
            rotation: UnitQuaternion::identity(),
            scale: Vector3::repeat(1.0),
        }
    }

    /// A rigid transform.
    pub fn rigid(iso: &Isometry3<f64>) -> Self {
        Self {
            translation: iso.translation.vector,
            rotation: iso.rotation,
            scale: Vector3::repeat(1.0),
        }
    }

    /// A pure translation.
    pub fn at(translation: Vector3<f64>) -> Self {
        Self {
            translation,
            ..Self::identity()
        }
    }
}

/// A scene being built (module docs).
#[derive(Debug)]
pub struct Scene {
    root: json::Root,
    bin: Vec<u8>,
    unit: LengthUnit,
    top: Vec<json::Index<json::Node>>,
    materials: HashMap<String, MaterialId>,
    animations: Vec<(String, json::Animation)>,
    written: buffers::Written,
}

pub(crate) fn index<T>(i: u32) -> json::Index<T> {
    json::Index::new(i)
}

pub(crate) fn count(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

/// f32 components of a vector, and whether every one is finite.
pub(crate) fn f32x3(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// A unit quaternion as glTF's `[x, y, z, w]` in f32, renormalised in f32.
pub(crate) fn quaternion(q: &UnitQuaternion<f64>) -> [f32; 4] {
    let c = q.coords;
    let v = [c.x as f32, c.y as f32, c.z as f32, c.w as f32];
    let norm = v.iter().map(|x| x * x).sum::<f32>().sqrt();
    v.map(|x| x / norm)
}

/// A `#RRGGBB` colour (sRGB, as in the SVG figures) as glTF's linear RGB (the sRGB
/// transfer function inverted); black where the text is not a colour.
pub fn linear_rgb(hex: &str) -> [f32; 3] {
    let channel = |k: usize| {
        let byte = hex
            .get(1 + 2 * k..3 + 2 * k)
            .and_then(|h| u8::from_str_radix(h, 16).ok());
        let c = f64::from(byte.unwrap_or(0)) / 255.0;
        let linear = if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        };
        linear as f32
    };
    [channel(0), channel(1), channel(2)]
}

impl Scene {
    /// An empty scene whose data are in `unit` (module docs).
    pub fn new(unit: LengthUnit) -> Self {
        let root = json::Root {
            asset: json::Asset {
                generator: Some(format!("microkin {}", env!("CARGO_PKG_VERSION"))),
                ..json::Asset::default()
            },
            ..json::Root::default()
        };
        Self {
            root,
            bin: Vec::new(),
            unit,
            top: Vec::new(),
            materials: HashMap::new(),
            animations: Vec::new(),
            written: buffers::Written::default(),
        }
    }

    /// The unit of the data.
    pub fn unit(&self) -> LengthUnit {
        self.unit
    }

    /// The material `name` of colour `hex` (`#RRGGBB`), created on first use.
    pub fn material(&mut self, name: &str, hex: &str) -> MaterialId {
        if let Some(id) = self.materials.get(name) {
            return *id;
        }
        let [r, g, b] = linear_rgb(hex);
        let material = json::Material {
            name: Some(name.to_owned()),
            double_sided: true,
            pbr_metallic_roughness: json::material::PbrMetallicRoughness {
                base_color_factor: json::material::PbrBaseColorFactor([r, g, b, 1.0]),
                metallic_factor: json::material::StrengthFactor(0.0),
                roughness_factor: json::material::StrengthFactor(0.6),
                ..Default::default()
            },
            ..Default::default()
        };
        let id = MaterialId(count(self.root.materials.len()));
        self.root.materials.push(material);
        self.materials.insert(name.to_owned(), id);
        id
    }

    fn primitive(
        &mut self,
        name: &str,
        positions: &[Point3<f64>],
        indices: Option<&[u32]>,
        colours: Option<&[[f32; 3]]>,
        mode: Mode,
        material: MaterialId,
    ) -> Result<MeshId, SceneError> {
        if positions.is_empty() {
            return Err(SceneError::Empty(name.to_owned()));
        }
        if positions
            .iter()
            .any(|p| !p.coords.iter().all(|c| c.is_finite()))
        {
            return Err(SceneError::NonFinite(name.to_owned()));
        }
        let mut flat = Vec::with_capacity(3 * positions.len());
        for p in positions {
            flat.extend(f32x3(&p.coords));
        }
        let target = Some(json::buffer::Target::ArrayBuffer);
        let mut attributes = std::collections::BTreeMap::new();
        let position = self.floats(&flat, 3, target, true);
        attributes.insert(Valid(json::mesh::Semantic::Positions), position);
        if let Some(colours) = colours {
            let flat: Vec<f32> = colours.iter().flatten().copied().collect();
            let colour = self.floats(&flat, 3, target, false);
            attributes.insert(Valid(json::mesh::Semantic::Colors(0)), colour);
        }
        let indices = indices.map(|i| self.indices(i, positions.len()));
        let mode = match mode {
            Mode::Triangles => json::mesh::Mode::Triangles,
            Mode::LineStrip => json::mesh::Mode::LineStrip,
            Mode::Lines => json::mesh::Mode::Lines,
            Mode::Points => json::mesh::Mode::Points,
        };
        let id = MeshId(count(self.root.meshes.len()));
        self.root.meshes.push(json::Mesh {
            extensions: None,
            extras: Default::default(),
            name: Some(name.to_owned()),
            primitives: vec![json::mesh::Primitive {
                attributes,
                extensions: None,
                extras: Default::default(),
                indices,
                material: Some(index(material.0)),
                mode: Valid(mode),
                targets: None,
            }],
            weights: None,
        });
        Ok(id)
    }

    /// A triangle mesh (counter-clockwise seen from outside).
    pub fn triangles(
        &mut self,
        name: &str,
        positions: &[Point3<f64>],
        triangles: &[[u32; 3]],
        material: MaterialId,
    ) -> Result<MeshId, SceneError> {
        let flat = triangles.as_flattened();
        if flat.iter().any(|&i| i as usize >= positions.len()) || flat.is_empty() {
            return Err(SceneError::Empty(name.to_owned()));
        }
        self.primitive(name, positions, Some(flat), None, Mode::Triangles, material)
    }

    /// A polyline through `positions`.
    pub fn polyline(
        &mut self,
        name: &str,
        positions: &[Point3<f64>],
        material: MaterialId,
    ) -> Result<MeshId, SceneError> {
        self.primitive(name, positions, None, None, Mode::LineStrip, material)
    }

    /// Separate segments, one per pair of positions.
    pub fn segments(
        &mut self,
        name: &str,
        positions: &[Point3<f64>],
        material: MaterialId,
    ) -> Result<MeshId, SceneError> {
        self.primitive(name, positions, None, None, Mode::Lines, material)
    }

    /// Points, each of its own colour when `colours` are given (linear RGB in [0, 1]).
    pub fn points(
        &mut self,
        name: &str,
        positions: &[Point3<f64>],
        colours: Option<&[[f32; 3]]>,
        material: MaterialId,
    ) -> Result<MeshId, SceneError> {
        self.primitive(name, positions, None, colours, Mode::Points, material)
    }

    /// A node under `parent` (or the root) with a local transform and optionally a mesh.
    pub fn node(
        &mut self,
        name: Option<&str>,
        parent: Option<NodeId>,
        trs: &Trs,
        mesh: Option<MeshId>,
    ) -> Result<NodeId, SceneError> {
        let label = name.unwrap_or("a node");
        let finite = trs.translation.iter().all(|x| x.is_finite())
            && trs.scale.iter().all(|x| x.is_finite())
            && trs.rotation.coords.iter().all(|x| x.is_finite());
        if !finite {
            return Err(SceneError::NonFinite(label.to_owned()));
        }
        let identity = Trs::identity();
        let node = json::Node {
            mesh: mesh.map(|m| index(m.0)),
            name: name.map(str::to_owned),
            translation: (trs.translation != identity.translation).then(|| f32x3(&trs.translation)),
            rotation: (trs.rotation != identity.rotation)
                .then(|| json::scene::UnitQuaternion(quaternion(&trs.rotation))),
            scale: (trs.scale != identity.scale).then(|| f32x3(&trs.scale)),
            ..Default::default()
        };
        let id = self.root.push(node);
        match parent {
            Some(p) => self.root.nodes[p.0 as usize]
                .children
                .get_or_insert_with(Vec::new)
                .push(id),
            None => self.top.push(id),
        }
        Ok(NodeId(id.value() as u32))
    }

    /// A frame placed exactly (module docs): an unnamed parent at the f32-rounded
    /// position, and the named node (returned) at the remainder with the rotation.
    pub fn frame(
        &mut self,
        name: &str,
        parent: Option<NodeId>,
        frame: &Isometry3<f64>,
        mesh: Option<MeshId>,
    ) -> Result<NodeId, SceneError> {
        let t = frame.translation.vector;
        let coarse = Vector3::from(f32x3(&t).map(f64::from));
        let holder = self.node(None, parent, &Trs::at(coarse), None)?;
        let fine = Trs {
            translation: t - coarse,
            rotation: frame.rotation,
            scale: Vector3::repeat(1.0),
        };
        self.node(Some(name), Some(holder), &fine, mesh)
    }

    /// The finished document and its binary buffer (the root node added, the buffer
    /// declared, padded to 4 bytes).
    pub fn finish(mut self) -> (json::Root, Vec<u8>) {
        let s = self.unit.metres() as f32;
        // Column-major: x → x, y → −z, z → y (module docs), scaled to metres.
        let matrix = [
            s, 0.0, 0.0, 0.0, 0.0, 0.0, -s, 0.0, 0.0, s, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0,
        ];
        let root = self.root.push(json::Node {
            name: Some("microkin".to_owned()),
            matrix: Some(matrix),
            children: Some(std::mem::take(&mut self.top)),
            ..Default::default()
        });
        self.root.scenes.push(json::Scene {
            extensions: None,
            extras: Default::default(),
            name: Some("microkin".to_owned()),
            nodes: vec![root],
        });
        self.root.scene = Some(index(0));
        self.root.animations = self.animations.into_iter().map(|(_, a)| a).collect();
        while self.bin.len() % 4 != 0 {
            self.bin.push(0);
        }
        if !self.bin.is_empty() {
            self.root.buffers.push(json::Buffer {
                byte_length: USize64::from(self.bin.len()),
                name: None,
                uri: None,
                extensions: None,
                extras: Default::default(),
            });
        }
        (self.root, self.bin)
    }
}
