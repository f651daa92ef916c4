//! `--model` and the loaded model's `--tip-force`, `--tip-moment`, `--gravity` (base
//! frame, SI; MODELS.md §3b), flattened into every `ctr` command that solves a shape.

use clap::{Args, ValueEnum};
use ctr_mechanics::ModelKind;
use microkin_app::Failure;
use microkin_app::ctr::{LoadFlags, ModelName};

/// `--model`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum ModelArg {
    /// Torsionally rigid tubes: each section a circular arc (f_specific).
    Bending,
    /// Torsionally compliant tubes (Dupont et al. 2010), every equilibrium searched.
    Torsion,
    /// Torsionally compliant tubes under a tip force and moment and gravity (Rucker,
    /// Jones & Webster 2010).
    Loaded,
}

impl From<ModelArg> for ModelName {
    fn from(model: ModelArg) -> Self {
        match model {
            ModelArg::Bending => Self::Bending,
            ModelArg::Torsion => Self::Torsion,
            ModelArg::Loaded => Self::Loaded,
        }
    }
}

/// `--tip-force`, `--tip-moment` and `--gravity`.
#[derive(Debug, Default, Args)]
pub(crate) struct LoadArgs {
    /// Loaded model: force on the distal end, base frame (N), `fx,fy,fz`.
    #[arg(long, value_name = "FX,FY,FZ", allow_hyphen_values = true)]
    pub(crate) tip_force: Option<String>,
    /// Loaded model: moment on the distal end, base frame (N·m), `mx,my,mz`.
    #[arg(long, value_name = "MX,MY,MZ", allow_hyphen_values = true)]
    pub(crate) tip_moment: Option<String>,
    /// Loaded model: gravitational acceleration, base frame (m/s²), `gx,gy,gz`; needs
    /// every tube's `density`.
    #[arg(long, value_name = "GX,GY,GZ", allow_hyphen_values = true)]
    pub(crate) gravity: Option<String>,
}

impl LoadArgs {
    /// The model `--model` names, with the load of `--model loaded`.
    pub(crate) fn model(&self, model: ModelArg) -> Result<ModelKind, Failure> {
        let flags = LoadFlags {
            tip_force: self.tip_force.clone(),
            tip_moment: self.tip_moment.clone(),
            gravity: self.gravity.clone(),
        };
        flags.model(model.into())
    }
}
