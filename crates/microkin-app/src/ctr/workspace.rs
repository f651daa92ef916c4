//! `ctr workspace`: what a workspace run is asked (how many samples of which sequence,
//! what is held, the voxel edge) and the rules every front end checks it by.

use ctr_mechanics::{
    Actuation, MechanicsError, ModelKind, Robot, Sequence, Workspace, WorkspaceSampling,
};

use crate::failure::Failure;

/// The most samples one workspace run takes (each costs a shape solve and about 100
/// bytes of cloud).
pub const MAX_SAMPLES: u32 = 10_000_000;

/// A workspace run: the sampling and how many samples, the voxel edge of the volume (m;
/// `None`: the default from the cloud's size).
#[derive(Debug, Clone, Copy)]
pub struct WorkspaceRequest {
    /// The sequence, what is held, the clearance's backbone points.
    pub sampling: WorkspaceSampling,
    /// Samples, 1 to [`MAX_SAMPLES`].
    pub samples: u64,
    /// Voxel edge (m), positive.
    pub resolution: Option<f64>,
}

impl WorkspaceRequest {
    /// The request, its samples and voxel edge checked; `names` are the names of the
    /// samples and resolution options for messages.
    pub fn new(
        sampling: WorkspaceSampling,
        samples: u64,
        resolution: Option<f64>,
        names: [&str; 2],
    ) -> Result<Self, Failure> {
        if !(1..=u64::from(MAX_SAMPLES)).contains(&samples) {
            return Err(Failure::input(format!(
                "{}: expected 1 to {MAX_SAMPLES}, got {samples}",
                names[0]
            )));
        }
        if let Some(r) = resolution {
            check_resolution(names[1], r)?;
        }
        Ok(Self {
            sampling,
            samples,
            resolution,
        })
    }

    /// The sequence sampled.
    pub fn sequence(&self) -> Sequence {
        self.sampling.sequence
    }

    /// The workspace of `robot` holding `actuation`'s coordinates where asked, without
    /// obstacles.
    pub fn workspace<'a>(
        &self,
        robot: &'a Robot,
        actuation: &Actuation,
        model: &ModelKind,
    ) -> Result<Workspace<'a>, MechanicsError> {
        self.sampling.workspace(robot, actuation, model, None)
    }
}

/// A voxel edge given for option `option`: finite and positive (m).
pub fn check_resolution(option: &str, value: f64) -> Result<f64, Failure> {
    if value > 0.0 && value.is_finite() {
        Ok(value)
    } else {
        Err(Failure::input(format!(
            "{option}: expected a voxel edge > 0 (m), got {value}"
        )))
    }
}

/// The sequence named `name` (`sobol`, `halton`, `random` with `seed`).
pub fn sequence_named(option: &str, name: &str, seed: u64) -> Result<Sequence, Failure> {
    match name {
        "sobol" => Ok(Sequence::Sobol),
        "halton" => Ok(Sequence::Halton),
        "random" => Ok(Sequence::Random { seed }),
        other => Err(Failure::input(format!(
            "{option}: expected \"sobol\", \"halton\" or \"random\", got {other:?}"
        ))),
    }
}
