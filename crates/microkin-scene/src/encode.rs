//! A finished scene as bytes: binary glTF (`.glb`: a 12-byte header, the JSON chunk and the
//! BIN chunk, through [`gltf::binary::Glb`]), JSON glTF (`.gltf`: one file, the buffer as a
//! base64 `data:` URI), or the HTML viewer with the GLB embedded ([`crate::html`]).

use std::borrow::Cow;
use std::path::Path;

use base64::Engine as _;
use base64::engine::general_purpose::STANDARD;

use crate::{Scene, SceneError};

/// A scene file's format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SceneFormat {
    /// Binary glTF, one file.
    Glb,
    /// JSON glTF, the buffer embedded as a data URI.
    Gltf,
}

impl SceneFormat {
    /// The format named by `path`'s extension (`.glb`, `.gltf`, any case).
    pub fn from_path(path: &Path) -> Result<Self, SceneError> {
        let extension = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match extension.as_deref() {
            Some("glb") => Ok(Self::Glb),
            Some("gltf") => Ok(Self::Gltf),
            _ => Err(SceneError::Format(path.display().to_string())),
        }
    }
}

fn encode_error(err: impl std::fmt::Display) -> SceneError {
    SceneError::Encode(err.to_string())
}

/// A finished scene: the glTF document and its binary buffer, to encode in any format.
#[derive(Debug, Clone)]
pub struct Document {
    root: gltf_json::Root,
    bin: Vec<u8>,
}

impl Scene {
    /// The finished document.
    pub fn into_document(self) -> Document {
        let (root, bin) = self.finish();
        Document { root, bin }
    }

    /// The scene as binary glTF.
    pub fn to_glb(self) -> Result<Vec<u8>, SceneError> {
        self.into_document().glb()
    }

    /// The scene as one JSON glTF file.
    pub fn to_gltf(self) -> Result<Vec<u8>, SceneError> {
        self.into_document().gltf()
    }

    /// The scene in `format`.
    pub fn encode(self, format: SceneFormat) -> Result<Vec<u8>, SceneError> {
        self.into_document().encode(format)
    }
}

impl Document {
    /// Binary glTF.
    pub fn glb(&self) -> Result<Vec<u8>, SceneError> {
        let json = self.root.to_vec().map_err(encode_error)?;
        let glb = gltf::binary::Glb {
            header: gltf::binary::Header {
                magic: *b"glTF",
                version: 2,
                length: 0, // computed by the writer
            },
            json: Cow::Owned(json),
            bin: (!self.bin.is_empty()).then_some(Cow::Borrowed(self.bin.as_slice())),
        };
        glb.to_vec().map_err(encode_error)
    }

    /// One JSON glTF file, the buffer as a base64 data URI.
    pub fn gltf(&self) -> Result<Vec<u8>, SceneError> {
        let mut root = self.root.clone();
        if let Some(buffer) = root.buffers.first_mut() {
            buffer.uri = Some(format!(
                "data:application/octet-stream;base64,{}",
                STANDARD.encode(&self.bin)
            ));
        }
        root.to_vec_pretty().map_err(encode_error)
    }

    /// The document in `format`.
    pub fn encode(&self, format: SceneFormat) -> Result<Vec<u8>, SceneError> {
        match format {
            SceneFormat::Glb => self.glb(),
            SceneFormat::Gltf => self.gltf(),
        }
    }

    /// The HTML viewer page with this document embedded ([`crate::html::page`]).
    pub fn html(&self, title: &str) -> Result<String, SceneError> {
        Ok(crate::html::page(title, &self.glb()?))
    }
}
