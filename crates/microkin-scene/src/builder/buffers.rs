//! The binary buffer of a scene: one buffer view per accessor, 4-byte aligned; f32
//! accessors (with their min and max where glTF asks for them) and index accessors (u16
//! when the vertices allow it, else u32).

use gltf_json as json;
use json::validation::Checked::Valid;
use json::validation::USize64;

use super::{Scene, index};

impl Scene {
    /// Appends `values`, each as the `N` bytes `bytes` gives, as a buffer view (4-byte
    /// aligned) with an optional target.
    pub(crate) fn view<T: Copy, const N: usize>(
        &mut self,
        values: &[T],
        bytes: impl Fn(T) -> [u8; N],
        target: Option<json::buffer::Target>,
    ) -> json::Index<json::buffer::View> {
        while self.bin.len() % 4 != 0 {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.reserve(values.len() * N);
        for &value in values {
            self.bin.extend_from_slice(&bytes(value));
        }
        let view = json::buffer::View {
            buffer: index(0),
            byte_length: USize64::from(self.bin.len() - offset),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            extensions: None,
            extras: Default::default(),
            name: None,
            target: target.map(Valid),
        };
        self.root.push(view)
    }

    /// An accessor of f32 vectors (`width` components each), with min and max when asked.
    pub(crate) fn floats(
        &mut self,
        values: &[f32],
        width: usize,
        target: Option<json::buffer::Target>,
        bounds: bool,
    ) -> json::Index<json::Accessor> {
        let view = self.view(values, f32::to_le_bytes, target);
        let (min, max) = if bounds {
            let mut lo = vec![f32::INFINITY; width];
            let mut hi = vec![f32::NEG_INFINITY; width];
            for chunk in values.chunks(width) {
                for (k, x) in chunk.iter().enumerate() {
                    lo[k] = lo[k].min(*x);
                    hi[k] = hi[k].max(*x);
                }
            }
            (Some(json::Value::from(lo)), Some(json::Value::from(hi)))
        } else {
            (None, None)
        };
        let type_ = match width {
            1 => json::accessor::Type::Scalar,
            3 => json::accessor::Type::Vec3,
            _ => json::accessor::Type::Vec4,
        };
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(values.len() / width),
            component_type: Valid(json::accessor::GenericComponentType(
                json::accessor::ComponentType::F32,
            )),
            extensions: None,
            extras: Default::default(),
            type_: Valid(type_),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    /// An index accessor: u16 when every index fits, else u32.
    pub(crate) fn indices(
        &mut self,
        indices: &[u32],
        vertices: usize,
    ) -> json::Index<json::Accessor> {
        let target = Some(json::buffer::Target::ElementArrayBuffer);
        let (view, component) = if vertices <= usize::from(u16::MAX) {
            let narrow = |i: u32| u16::try_from(i).unwrap_or(u16::MAX).to_le_bytes();
            (
                self.view(indices, narrow, target),
                json::accessor::ComponentType::U16,
            )
        } else {
            (
                self.view(indices, u32::to_le_bytes, target),
                json::accessor::ComponentType::U32,
            )
        };
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(indices.len()),
            component_type: Valid(json::accessor::GenericComponentType(component)),
            extensions: None,
            extras: Default::default(),
            type_: Valid(json::accessor::Type::Scalar),
            min: None,
            max: None,
            name: None,
            normalized: false,
            sparse: None,
        })
    }
}
