//! The binary buffer of a scene: one buffer view per accessor, 4-byte aligned; f32
//! accessors (with their min and max where glTF asks for them) and index accessors (u16
//! when the vertices allow it, else u32).
//!
//! Accessors of identical content are written once: an accessor whose bytes, layout and
//! target equal an earlier one's is that accessor (the red copy of a mesh shares its
//! vertices, robots of one topology share their indices, channels of equal keyframe times
//! share their input).

use std::borrow::Cow;
use std::hash::BuildHasher;

use gltf_json as json;
use json::accessor::{ComponentType, Type};
use json::validation::Checked::Valid;
use json::validation::USize64;

use super::{Scene, index};

/// What makes two accessors one: their bytes (by hash, then compared), component type,
/// element type, target and whether they carry bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(super) struct Content {
    hash: u64,
    len: usize,
    component: u32,
    width: usize,
    target: Option<u32>,
    bounds: bool,
}

/// The accessors written so far, by content: each with its bytes' offset in the buffer.
pub(super) type Written =
    std::collections::HashMap<Content, Vec<(usize, json::Index<json::Accessor>)>>;

/// An accessor's layout: its component and element types, its target and its bounds.
struct Layout {
    component: ComponentType,
    width: usize,
    target: Option<json::buffer::Target>,
    bounds: Option<(json::Value, json::Value)>,
}

/// `values` as little-endian bytes: their own memory on a little-endian machine.
fn little_endian<T: bytemuck::Pod, const N: usize>(
    values: &[T],
    bytes: impl Fn(T) -> [u8; N],
) -> Cow<'_, [u8]> {
    if cfg!(target_endian = "little") {
        Cow::Borrowed(bytemuck::cast_slice(values))
    } else {
        Cow::Owned(values.iter().flat_map(|&v| bytes(v)).collect())
    }
}

impl Scene {
    /// The accessor of `count` elements whose little-endian bytes are `bytes`, in a buffer
    /// view of its own (4-byte aligned), or the earlier accessor of the same content.
    fn accessor(
        &mut self,
        bytes: &[u8],
        count: usize,
        layout: Layout,
    ) -> json::Index<json::Accessor> {
        let content = Content {
            hash: foldhash::fast::FixedState::with_seed(0).hash_one(bytes),
            len: bytes.len(),
            component: layout.component.as_gl_enum(),
            width: layout.width,
            target: layout.target.map(|t| t as u32),
            bounds: layout.bounds.is_some(),
        };
        let earlier = self.written.get(&content).and_then(|list| {
            list.iter()
                .find(|(at, _)| self.bin[*at..*at + bytes.len()] == *bytes)
                .map(|(_, accessor)| *accessor)
        });
        if let Some(accessor) = earlier {
            return accessor;
        }
        while self.bin.len() % 4 != 0 {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        let view = self.root.push(json::buffer::View {
            buffer: index(0),
            byte_length: USize64::from(bytes.len()),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            extensions: None,
            extras: Default::default(),
            name: None,
            target: layout.target.map(Valid),
        });
        let type_ = match layout.width {
            1 => Type::Scalar,
            3 => Type::Vec3,
            _ => Type::Vec4,
        };
        let (min, max) = layout.bounds.unzip();
        let accessor = self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(count),
            component_type: Valid(json::accessor::GenericComponentType(layout.component)),
            extensions: None,
            extras: Default::default(),
            type_: Valid(type_),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        });
        self.written
            .entry(content)
            .or_default()
            .push((offset, accessor));
        accessor
    }

    /// An accessor of f32 vectors (`width` ≤ 4 components each), with min and max when
    /// asked.
    pub(crate) fn floats(
        &mut self,
        values: &[f32],
        width: usize,
        target: Option<json::buffer::Target>,
        bounds: bool,
    ) -> json::Index<json::Accessor> {
        let bounds = bounds.then(|| {
            let mut lo = [f32::INFINITY; 4];
            let mut hi = [f32::NEG_INFINITY; 4];
            for chunk in values.chunks_exact(width) {
                for (k, x) in chunk.iter().enumerate() {
                    lo[k] = lo[k].min(*x);
                    hi[k] = hi[k].max(*x);
                }
            }
            let first = |v: [f32; 4]| json::Value::from(v[..width.min(4)].to_vec());
            (first(lo), first(hi))
        });
        let layout = Layout {
            component: ComponentType::F32,
            width,
            target,
            bounds,
        };
        let bytes = little_endian(values, f32::to_le_bytes);
        self.accessor(&bytes, values.len() / width, layout)
    }

    /// An index accessor: u16 when every index fits, else u32.
    pub(crate) fn indices(
        &mut self,
        indices: &[u32],
        vertices: usize,
    ) -> json::Index<json::Accessor> {
        let layout = |component| Layout {
            component,
            width: 1,
            target: Some(json::buffer::Target::ElementArrayBuffer),
            bounds: None,
        };
        if vertices <= usize::from(u16::MAX) {
            let narrow: Vec<u16> = indices
                .iter()
                .map(|&i| u16::try_from(i).unwrap_or(u16::MAX))
                .collect();
            let bytes = little_endian(&narrow, u16::to_le_bytes);
            self.accessor(&bytes, indices.len(), layout(ComponentType::U16))
        } else {
            let bytes = little_endian(indices, u32::to_le_bytes);
            self.accessor(&bytes, indices.len(), layout(ComponentType::U32))
        }
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Point3;

    use crate::{LengthUnit, Scene};

    /// Two meshes of one triangle list in two materials share both accessors; a third of
    /// other vertices shares only the indices; the buffer holds each content once.
    #[test]
    fn identical_contents_are_written_once() {
        let mut scene = Scene::new(LengthUnit::Metre);
        let (grey, red) = (
            scene.material("grey", "#999999"),
            scene.material("red", "#ff0000"),
        );
        let square = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(1.0, 1.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
        ];
        let triangles = [[0, 1, 2], [0, 2, 3]];
        let moved = square.map(|p| p + nalgebra::Vector3::new(0.0, 0.0, 2.0));
        scene.triangles("a", &square, &triangles, grey).unwrap();
        scene.triangles("b", &square, &triangles, red).unwrap();
        scene.triangles("c", &moved, &triangles, red).unwrap();
        let (root, bin) = scene.finish();
        let accessors = |mesh: usize| {
            let primitive = &root.meshes[mesh].primitives[0];
            let position = primitive.attributes.values().next().unwrap().value();
            (position, primitive.indices.unwrap().value())
        };
        assert_eq!(accessors(0), accessors(1));
        assert_eq!(accessors(0).1, accessors(2).1);
        assert_ne!(accessors(0).0, accessors(2).0);
        assert_eq!(root.accessors.len(), 3);
        // Two position lists of 48 bytes and one index list of 12, 4-byte aligned.
        assert_eq!(bin.len(), 48 + 12 + 48);
    }
}
