//! The loaded model's flags, shared by `ctr shape` and `ctr jacobian`: the tip wrench and
//! gravity in the base frame (SI units; MODELS.md §3b).

use clap::Args;
use ctr_mechanics::Load;
use nalgebra::Vector3;

use crate::ctr::shape::Model;
use crate::failure::Failure;
use crate::load;

/// `--tip-force`, `--tip-moment` and `--gravity`.
#[derive(Debug, Args)]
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
    /// The load (each flag 3 finite numbers, absent flags zero) for `--model loaded`,
    /// `None` for the other models; the flags with another model are an input error.
    pub(crate) fn load(&self, model: Model) -> Result<Option<Load>, Failure> {
        let given = self.tip_force.is_some() || self.tip_moment.is_some() || self.gravity.is_some();
        if model != Model::Loaded {
            return if given {
                Err(Failure::input(format!(
                    "--tip-force, --tip-moment and --gravity need `--model loaded` (got `--model {}`)",
                    model.name()
                )))
            } else {
                Ok(None)
            };
        }
        let parse = |flag: &str, value: &Option<String>| -> Result<Vector3<f64>, Failure> {
            match value {
                Some(text) => Ok(Vector3::from_column_slice(&load::number_list(
                    flag, text, 3,
                )?)),
                None => Ok(Vector3::zeros()),
            }
        };
        Ok(Some(Load {
            tip_force: parse("--tip-force", &self.tip_force)?,
            tip_moment: parse("--tip-moment", &self.tip_moment)?,
            gravity: parse("--gravity", &self.gravity)?,
            ..Load::default()
        }))
    }
}
