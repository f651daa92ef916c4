//! The accuracy and effort of every model ([`Options`]): the torsion model's solver, the
//! loaded model's (which starts from the torsion model's equilibria) and the backbone
//! sampling of shapes and clearances.

use crate::{LoadedOptions, TorsionOptions};

/// Accuracy and effort of the models, and how finely backbones are sampled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// The torsion model's solver; also the loaded model's unloaded starts.
    pub torsion: TorsionOptions,
    /// The loaded model's solver.
    pub loaded: LoadedOptions,
    /// Backbone points per section (a shape's backbone, and the backbone a clearance to
    /// obstacles is measured on).
    pub backbone_samples: usize,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            torsion: TorsionOptions::default(),
            loaded: LoadedOptions::default(),
            backbone_samples: 20,
        }
    }
}
