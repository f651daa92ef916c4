//! A whole workspace run: every sample evaluated in parallel (rayon), the cloud with its
//! exclusions, extent, insertion depths, voxel volume and clearance summary, and an
//! estimate of a run's duration measured on its first samples.

use std::time::{Duration, Instant};

use rayon::prelude::*;

use super::{Excluded, Extent, TipSample, VoxelVolume, Workspace, default_voxel_size};
use crate::{Clearance, MechanicsError, RuleCounts};

/// Samples timed by [`Workspace::estimate`].
const PROBE_SAMPLES: u64 = 32;

/// The clearance over a cloud.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CloudClearance {
    /// Samples that touch or penetrate the mesh (clearance ≤ 0).
    pub colliding: usize,
    /// Samples with a clearance (some tube in front of the plate).
    pub evaluated: usize,
    /// The sample of least clearance (its index in the sequence).
    pub sample: u64,
    /// That clearance.
    pub min: Clearance,
}

/// What [`Workspace::compute`] measures.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkspaceSummary {
    /// The samples in the cloud, in sequence order.
    pub cloud: Vec<TipSample>,
    /// Samples drawn.
    pub samples: u64,
    /// Samples excluded because every equilibrium found is unstable (the robot snaps).
    pub unstable: usize,
    /// Samples excluded because the model failed.
    pub failed: usize,
    /// The first of those failures, in sequence order.
    pub first_failure: Option<MechanicsError>,
    /// [min, max] of the tips per axis (m).
    pub extent: Extent,
    /// [min, max] insertion depth over the cloud (m).
    pub depth: [f64; 2],
    /// The voxel count (module docs of `workspace`).
    pub volume: VoxelVolume,
    /// Whether the voxel edge was given (else [`default_voxel_size`]).
    pub voxel_size_given: bool,
    /// With obstacles: the clearance over the cloud.
    pub clearance: Option<CloudClearance>,
    /// How many of the cloud's equilibria each rule decided (all zero for the bending
    /// model; an excluded sample was searched).
    pub rules: RuleCounts,
}

impl Workspace<'_> {
    /// Evaluates samples 0…`samples` − 1 in parallel and summarises the cloud, with voxels
    /// of edge `voxel_size` (or [`default_voxel_size`]); `progress` is called once per
    /// sample evaluated (from any thread). Errors: no sample in the cloud (a numerical
    /// failure that says how many were unstable and how the first failure failed).
    ///
    /// ```
    /// use ctr_mechanics::{ActuationSpace, Configuration, ModelKind, Options, PointSequence,
    ///     Sequence, Workspace};
    /// // fixtures/ctr-two-tube.ron, as in docs/ctr.md's `ctr workspace … --samples 20000`.
    /// let text = include_str!("../../../../fixtures/ctr-two-tube.ron");
    /// let config: Configuration = ron::Options::default()
    ///     .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
    ///     .from_str(text).unwrap();
    /// let (robot, _) = config.validate().unwrap();
    /// let space = ActuationSpace::new(&robot).unwrap();
    /// let sequence = PointSequence::new(Sequence::Sobol, space.dimension());
    /// let workspace = Workspace::new(&robot, space, sequence, &ModelKind::Bending,
    ///     &Options::default());
    /// let summary = workspace.compute(20_000, None, &|| {}).unwrap();
    /// assert_eq!(summary.volume.voxels, 520); // of 13.62 mm
    /// assert!((summary.volume.volume * 1e6 - 1314.69).abs() < 0.005); // cm³
    /// ```
    pub fn compute(
        &self,
        samples: u64,
        voxel_size: Option<f64>,
        progress: &(dyn Fn() + Sync),
    ) -> Result<WorkspaceSummary, MechanicsError> {
        let outcomes: Vec<Result<TipSample, Excluded>> = (0..samples)
            .into_par_iter()
            .map(|i| {
                let outcome = self.evaluate(i);
                progress();
                outcome
            })
            .collect();
        let (mut unstable, mut failed, mut first_failure) = (0, 0, None);
        let mut cloud = Vec::with_capacity(outcomes.len());
        for outcome in outcomes {
            match outcome {
                Ok(sample) => cloud.push(sample),
                Err(Excluded::Unstable) => unstable += 1,
                Err(Excluded::Failed(err)) => {
                    failed += 1;
                    first_failure.get_or_insert(err);
                }
            }
        }
        let tips: Vec<_> = cloud.iter().map(|s| s.tip).collect();
        let Some(extent) = Extent::of(&tips) else {
            return Err(MechanicsError::EmptyWorkspace {
                unstable,
                failed,
                first_failure: first_failure.map(Box::new),
            });
        };
        let voxel_size_given = voxel_size.is_some();
        let edge = voxel_size.unwrap_or_else(|| default_voxel_size(&extent, cloud.len()));
        let volume = VoxelVolume::of(&tips, edge);
        let depth = cloud
            .iter()
            .fold([f64::INFINITY, f64::NEG_INFINITY], |d, s| {
                [d[0].min(s.depth), d[1].max(s.depth)]
            });
        let clearance = self.obstacles.and_then(|_| cloud_clearance(&cloud));
        let rules = RuleCounts::of(cloud.iter().map(|s| s.rule));
        Ok(WorkspaceSummary {
            cloud,
            samples,
            unstable,
            failed,
            first_failure,
            extent,
            depth,
            volume,
            voxel_size_given,
            clearance,
            rules,
        })
    }

    /// How long [`Workspace::compute`] of `samples` samples would take on this machine:
    /// the first `PROBE_SAMPLES` (32) samples evaluated on one thread, scaled to `samples`
    /// over rayon's threads. The probe's own duration is part of the cost of asking.
    pub fn estimate(&self, samples: u64) -> Duration {
        let probe = PROBE_SAMPLES.min(samples).max(1);
        let start = Instant::now();
        for i in 0..probe {
            // Only the time matters here.
            let _ = self.evaluate(i);
        }
        let per_sample = start.elapsed().as_secs_f64() / probe as f64;
        let threads = rayon::current_num_threads().max(1) as f64;
        Duration::from_secs_f64(per_sample * samples as f64 / threads)
    }
}

/// The clearance summary of a cloud; `None` when no sample has a clearance.
fn cloud_clearance(cloud: &[TipSample]) -> Option<CloudClearance> {
    let with: Vec<(u64, &Clearance)> = cloud
        .iter()
        .filter_map(|s| s.clearance.as_ref().map(|c| (s.index, c)))
        .collect();
    let (sample, min) = with
        .iter()
        .min_by(|a, b| a.1.distance.total_cmp(&b.1.distance))?;
    Some(CloudClearance {
        colliding: with.iter().filter(|(_, c)| c.distance <= 0.0).count(),
        evaluated: with.len(),
        sample: *sample,
        min: **min,
    })
}
