//! Why a scene could not be built or written.

/// Why a scene could not be built or written.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum SceneError {
    /// A mesh (named) has no vertices, or its indices point past them.
    #[error("the scene's {0} has no vertices to draw")]
    Empty(String),
    /// A position, transform or keyframe (of the named item) is NaN or infinite.
    #[error(
        "the scene's {0} has a non-finite coordinate: the result overflowed or is undefined \
         for this input"
    )]
    NonFinite(String),
    /// An animation (named) has no keyframes, times that do not increase, or a value
    /// count that is not the time count.
    #[error("the animation {0} has no keyframes or times that do not increase")]
    Keyframes(String),
    /// The file name's extension names no scene format.
    #[error("{0}: unknown scene format; expected a file name ending in .glb or .gltf")]
    Format(String),
    /// The document could not be encoded (the encoder's message).
    #[error("cannot encode the scene: {0}")]
    Encode(String),
    /// A model evaluation the scene needs failed (the model's message).
    #[error("cannot draw the scene: {0}")]
    Model(String),
}
