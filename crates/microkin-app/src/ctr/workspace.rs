//! `ctr workspace`: what a workspace run is asked (how many samples of which sequence,
//! what is held, the voxel edge) and the rules every front end checks it by.

use ctr_mechanics::{
    Actuation, MechanicsError, ModelKind, Robot, Sequence, TipSample, Workspace, WorkspaceSampling,
};
use microkin_report::ctr::duration;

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

/// The most memory a kept cloud and its `--out` text may take (bytes).
pub const MAX_CLOUD_BYTES: u64 = 1 << 31;

/// Refuses, before any sample is solved, an `--out` cloud of `samples` samples (each held
/// in memory, then written as a row of about 25 bytes per column) beyond
/// [`MAX_CLOUD_BYTES`].
pub fn check_cloud_size(samples: u64, tubes: usize) -> Result<(), Failure> {
    let columns = 7 + 2 * tubes as u64;
    let each = std::mem::size_of::<TipSample>() as u64 + 25 * columns;
    let bytes = samples.saturating_mul(each);
    if bytes <= MAX_CLOUD_BYTES {
        return Ok(());
    }
    Err(Failure::input(format!(
        "--out: a cloud of {samples} samples takes about {:.1} GB in memory ({each} bytes a \
         sample), more than the {:.1} GB microkin holds for it; use --samples {} or fewer \
         with --out (without --out, a run holds 24 bytes a sample)",
        bytes as f64 / 1e9,
        MAX_CLOUD_BYTES as f64 / 1e9,
        MAX_CLOUD_BYTES / each
    )))
}

/// The run time of `samples` samples of `workspace` with `model`, estimated from its first
/// samples (s); refused beyond `max_minutes` (`--max-minutes`).
pub fn check_estimate(
    workspace: &Workspace<'_>,
    samples: u64,
    model: &ModelKind,
    max_minutes: f64,
) -> Result<f64, Failure> {
    let estimate = workspace.estimate(samples).as_secs_f64();
    if estimate > 60.0 * max_minutes {
        return Err(Failure::input(format!(
            "--samples {samples}: about {} for the {} model on this machine (estimated from its \
             first samples), beyond --max-minutes {max_minutes}: use fewer samples, the bending \
             model, or a larger --max-minutes",
            duration(estimate),
            model.description(),
        )));
    }
    Ok(estimate)
}
