//! Why a scene could not be built or written.

use std::fmt;

/// Why a scene could not be built or written.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum SceneError {
    /// A mesh (named) has no vertices, or its indices point past them.
    Empty(String),
    /// A position, transform or keyframe (of the named item) is NaN or infinite.
    NonFinite(String),
    /// An animation (named) has no keyframes, times that do not increase, or a value
    /// count that is not the time count.
    Keyframes(String),
    /// The file name's extension names no scene format.
    Format(String),
    /// The document could not be encoded (the encoder's message).
    Encode(String),
    /// A model evaluation the scene needs failed (the model's message).
    Model(String),
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Empty(name) => write!(f, "the scene's {name} has no vertices to draw"),
            Self::NonFinite(name) => write!(
                f,
                "the scene's {name} has a non-finite coordinate: the result overflowed or is \
                 undefined for this input"
            ),
            Self::Keyframes(name) => write!(
                f,
                "the animation {name} has no keyframes or times that do not increase"
            ),
            Self::Format(name) => write!(
                f,
                "{name}: unknown scene format; expected a file name ending in .glb or .gltf"
            ),
            Self::Encode(message) => write!(f, "cannot encode the scene: {message}"),
            Self::Model(message) => write!(f, "cannot draw the scene: {message}"),
        }
    }
}

impl std::error::Error for SceneError {}
