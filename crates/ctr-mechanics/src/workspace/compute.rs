//! A whole workspace run: every sample evaluated in parallel (rayon), the cloud with its
//! exclusions, extent, insertion depths, voxel volume and clearance summary, and an
//! estimate of a run's duration measured on its first samples.
//!
//! Samples are evaluated in blocks of [`BLOCK`] and folded into the summary in sequence
//! order, so that a run holds the tips (24 bytes a sample, for the extent and the voxels)
//! and only as much of the cloud as asked for ([`Workspace::compute_kept`]).

use std::time::{Duration, Instant};

use rayon::prelude::*;

use nalgebra::Point3;

use super::{Excluded, Extent, TipSample, VoxelVolume, Workspace, default_voxel_size};
use crate::{Clearance, MechanicsError, RuleCounts};

/// Samples timed by [`Workspace::estimate`].
const PROBE_SAMPLES: u64 = 32;

/// Samples evaluated in parallel before they are folded into the summary.
const BLOCK: u64 = 1 << 14;

/// The clearance over a cloud.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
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
    /// The samples in the cloud, in sequence order (the first of them only, when fewer
    /// were kept: [`Workspace::compute_kept`]).
    pub cloud: Vec<TipSample>,
    /// Samples in the cloud: those that reached a stable equilibrium.
    pub stable: usize,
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
        self.compute_kept(samples, voxel_size, usize::MAX, progress)
    }

    /// [`Self::compute`] keeping only the first `keep` samples of the cloud in the
    /// summary (every count, extent, depth, volume and clearance is of the whole cloud):
    /// memory is then 24 bytes a sample.
    pub fn compute_kept(
        &self,
        samples: u64,
        voxel_size: Option<f64>,
        keep: usize,
        progress: &(dyn Fn() + Sync),
    ) -> Result<WorkspaceSummary, MechanicsError> {
        let mut fold = Fold::default();
        let mut start = 0;
        while start < samples {
            let end = samples.min(start + BLOCK);
            let outcomes: Vec<Result<TipSample, Excluded>> = (start..end)
                .into_par_iter()
                .map(|i| {
                    let outcome = self.evaluate(i);
                    progress();
                    outcome
                })
                .collect();
            for outcome in outcomes {
                fold.add(outcome, keep);
            }
            start = end;
        }
        let Fold {
            cloud,
            tips,
            unstable,
            failed,
            first_failure,
            depth,
            clearance,
            rules,
        } = fold;
        let Some(extent) = Extent::of(&tips) else {
            return Err(MechanicsError::EmptyWorkspace {
                unstable,
                failed,
                first_failure: first_failure.map(Box::new),
            });
        };
        let voxel_size_given = voxel_size.is_some();
        let edge = match voxel_size {
            Some(edge) => VoxelVolume::check_size(&extent, edge)?,
            None => default_voxel_size(&extent, tips.len()),
        };
        let volume = VoxelVolume::of(&tips, edge);
        Ok(WorkspaceSummary {
            cloud,
            stable: tips.len(),
            samples,
            unstable,
            failed,
            first_failure,
            extent,
            depth,
            volume,
            voxel_size_given,
            clearance: self.obstacles.and(clearance),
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

/// A run's summary accumulated in sequence order.
#[derive(Debug)]
struct Fold {
    cloud: Vec<TipSample>,
    tips: Vec<Point3<f64>>,
    unstable: usize,
    failed: usize,
    first_failure: Option<MechanicsError>,
    depth: [f64; 2],
    clearance: Option<CloudClearance>,
    rules: RuleCounts,
}

impl Default for Fold {
    fn default() -> Self {
        Self {
            cloud: Vec::new(),
            tips: Vec::new(),
            unstable: 0,
            failed: 0,
            first_failure: None,
            depth: [f64::INFINITY, f64::NEG_INFINITY],
            clearance: None,
            rules: RuleCounts::default(),
        }
    }
}

impl Fold {
    /// Adds the next sample's outcome, keeping it in the cloud while it holds fewer
    /// than `keep`.
    fn add(&mut self, outcome: Result<TipSample, Excluded>, keep: usize) {
        let sample = match outcome {
            Ok(sample) => sample,
            Err(Excluded::Unstable) => {
                self.unstable += 1;
                return;
            }
            Err(Excluded::Failed(err)) => {
                self.failed += 1;
                self.first_failure.get_or_insert(err);
                return;
            }
        };
        self.tips.push(sample.tip);
        self.depth = [
            self.depth[0].min(sample.depth),
            self.depth[1].max(sample.depth),
        ];
        if let Some(rule) = sample.rule {
            self.rules.add(rule);
        }
        if let Some(c) = &sample.clearance {
            let least = match &mut self.clearance {
                Some(least) => least,
                None => self.clearance.insert(CloudClearance {
                    colliding: 0,
                    evaluated: 0,
                    sample: sample.index,
                    min: *c,
                }),
            };
            least.evaluated += 1;
            if c.distance <= 0.0 {
                least.colliding += 1;
            }
            // The first sample of least clearance, in sequence order.
            if c.distance.total_cmp(&least.min.distance).is_lt() {
                least.sample = sample.index;
                least.min = *c;
            }
        }
        if self.cloud.len() < keep {
            self.cloud.push(sample);
        }
    }
}
