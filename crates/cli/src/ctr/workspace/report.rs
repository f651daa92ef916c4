//! What `ctr workspace` prints and draws: the library's
//! [`ctr_mechanics::WorkspaceSummary`] as JSON and tables, and the tip cloud in three views
//! coloured by insertion depth.

use ctr_mechanics::{ModelKind, RuleCounts, TipSample, WorkspaceSummary};
use serde::Serialize;

use super::{Sampler, Settings};
use crate::ctr::report::ClearanceReport;
use crate::ctr::views::three_views_with_key;
use crate::plot::{Item, Panel, Shape, Stroke, colour};
use crate::printer::{Report, Table, num};

/// Samples left out of the cloud.
#[derive(Debug, Default, Serialize)]
pub(crate) struct ExcludedReport {
    /// Every equilibrium found was unstable (the robot snaps there).
    unstable: usize,
    /// The model failed to converge.
    not_converged: usize,
}

/// Clearance over the samples.
#[derive(Debug, Serialize)]
pub(crate) struct WorkspaceClearance {
    /// Samples that touch or penetrate the mesh.
    pub(super) colliding: usize,
    /// Samples with a clearance (some tube in front of the plate).
    evaluated: usize,
    /// The sample of least clearance (its index in the sequence) and that clearance.
    sample: u64,
    min: ClearanceReport,
}

/// What `ctr workspace` prints.
#[derive(Debug, Serialize)]
pub(crate) struct WorkspaceReport {
    model: &'static str,
    #[serde(skip)]
    description: &'static str,
    sampler: Sampler,
    #[serde(skip_serializing_if = "Option::is_none")]
    seed: Option<u64>,
    /// Samples drawn.
    pub(super) samples: usize,
    /// Samples in the cloud (for the bending model every sample).
    stable: usize,
    excluded: ExcludedReport,
    /// How many of the cloud's equilibria each rule decided (twisting models).
    #[serde(skip_serializing_if = "Option::is_none")]
    rules: Option<RuleCounts>,
    /// Reachable volume estimate (m³): occupied voxels × voxel_size³.
    pub(super) volume: f64,
    /// Voxel edge (m).
    pub(super) voxel_size: f64,
    voxels: usize,
    /// Where the voxel size came from.
    resolution: String,
    /// [min, max] of the tips per axis (m).
    extent: ExtentReport,
    /// [min, max] insertion depth (backbone length in front of the plate) over the cloud (m).
    depth: [f64; 2],
    /// Free coordinates sampled (2 per tube unless held).
    dimension: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(super) clearance: Option<WorkspaceClearance>,
}

/// An extent in JSON.
#[derive(Debug, Serialize)]
pub(crate) struct ExtentReport {
    x: [f64; 2],
    y: [f64; 2],
    z: [f64; 2],
}

impl Report for WorkspaceReport {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "workspace: {} {} samples over {} free coordinates, {} model\n\
             in the cloud: {} (excluded: {} unstable, {} not converged)\n\n",
            self.samples,
            match self.sampler {
                Sampler::Sobol => "Sobol",
                Sampler::Halton => "Halton",
                Sampler::Random => "random",
            },
            self.dimension,
            self.description,
            self.stable,
            self.excluded.unstable,
            self.excluded.not_converged
        ));
        if let Some(r) = &self.rules {
            out.push_str(&format!(
                "equilibria decided: {} certified, {} continued, {} searched\n\n",
                r.certified, r.continued, r.searched
            ));
        }
        let mut table = Table::new(&["axis", "min (mm)", "max (mm)"]);
        for (axis, range) in [
            ("x", self.extent.x),
            ("y", self.extent.y),
            ("z", self.extent.z),
        ] {
            table.row(vec![
                axis.to_owned(),
                num(range[0] * 1e3, 5),
                num(range[1] * 1e3, 5),
            ]);
        }
        table.render(out);
        out.push_str(&format!(
            "\nvolume {} cm³ ({} voxels of {} mm, {})\ninsertion depth {}–{} mm\n",
            num(self.volume * 1e6, 5),
            self.voxels,
            num(self.voxel_size * 1e3, 4),
            self.resolution,
            num(self.depth[0] * 1e3, 5),
            num(self.depth[1] * 1e3, 5)
        ));
        if let Some(c) = &self.clearance {
            out.push_str(&format!(
                "obstacles: {} of {} samples colliding; least {} (sample {})\n",
                c.colliding,
                c.evaluated,
                c.min.human(),
                c.sample
            ));
        }
    }
}

impl WorkspaceReport {
    /// The report of a run of `samples` over `dimension` free coordinates.
    pub(super) fn new(
        args: &Settings,
        model: &ModelKind,
        summary: &WorkspaceSummary,
        dimension: usize,
    ) -> Self {
        let extent = summary.extent;
        Self {
            model: model.name(),
            description: model.description(),
            sampler: args.sampler,
            seed: (args.sampler == Sampler::Random).then_some(args.seed),
            samples: summary.samples as usize,
            stable: summary.cloud.len(),
            excluded: ExcludedReport {
                unstable: summary.unstable,
                not_converged: summary.failed,
            },
            rules: (*model != ModelKind::Bending).then_some(summary.rules),
            volume: summary.volume.volume,
            voxel_size: summary.volume.voxel_size,
            voxels: summary.volume.voxels,
            resolution: if summary.voxel_size_given {
                "--resolution".to_owned()
            } else {
                "default: longest side / clamp(∛N/2, 8, 100)".to_owned()
            },
            // + 0.0 turns the −0 of tips on an axis into 0.
            extent: ExtentReport {
                x: extent.x.map(|v| v + 0.0),
                y: extent.y.map(|v| v + 0.0),
                z: extent.z.map(|v| v + 0.0),
            },
            depth: summary.depth,
            dimension,
            clearance: summary.clearance.as_ref().map(|c| WorkspaceClearance {
                colliding: c.colliding,
                evaluated: c.evaluated,
                sample: c.sample,
                min: ClearanceReport::from(&c.min),
            }),
        }
    }
}

/// A sequential colour scale (viridis, 8 steps) for the depth bins.
const DEPTH_COLOURS: [&str; 8] = [
    "#440154", "#46327E", "#365C8D", "#277F8E", "#1FA187", "#4AC16D", "#A0DA39", "#FDE725",
];

/// Most points drawn per view (the first ones of the sequence).
const MAX_PLOTTED: usize = 6000;

pub(super) fn cloud_svg(cloud: &[TipSample], title: &str, report: &WorkspaceReport) -> String {
    // The first samples, not every k-th: a prefix of a low-discrepancy sequence is evenly
    // spread, a stride of it is not (every 4th Sobol point has u_0 < 1/2).
    let shown: Vec<&TipSample> = cloud.iter().take(MAX_PLOTTED).collect();
    let [lo, hi] = report.depth;
    let span = (hi - lo).max(f64::MIN_POSITIVE);
    let bins = DEPTH_COLOURS.len();
    let bin_of = |d: f64| (((d - lo) / span * bins as f64) as usize).min(bins - 1);
    let colliding = |s: &TipSample| s.clearance.is_some_and(|c| c.distance <= 0.0);
    let edge = |b: usize| (lo + span * b as f64 / bins as f64) * 1e3;
    // The colour bar: one thick segment per depth bin on a depth axis.
    let mut key =
        Panel::new("colour: insertion depth", "", "insertion depth (mm)").without_x_ticks();
    for (b, &fill) in DEPTH_COLOURS.iter().enumerate() {
        key.line(
            vec![[0.0, edge(b)], [0.0, edge(b + 1)]],
            Stroke::solid(fill, 60.0),
            None,
        );
    }
    let mut first = true;
    let mut figure = three_views_with_key(title, key, |panel, mm| {
        for (b, &fill) in DEPTH_COLOURS.iter().enumerate() {
            let points: Vec<[f64; 2]> = shown
                .iter()
                .filter(|s| bin_of(s.depth) == b && !colliding(s))
                .map(|s| mm(&s.tip.coords.into()))
                .collect();
            panel.push(Item::Markers {
                points,
                shape: Shape::Dot,
                colour: fill,
                size: 1.6,
                label: None,
            });
        }
        let hits: Vec<[f64; 2]> = shown
            .iter()
            .filter(|s| colliding(s))
            .map(|s| mm(&s.tip.coords.into()))
            .collect();
        if !hits.is_empty() {
            panel.push(Item::Markers {
                points: hits,
                shape: Shape::Cross,
                colour: colour(1),
                size: 2.5,
                label: first.then(|| "colliding".to_owned()),
            });
        }
        if let Some(c) = &report.clearance {
            c.min.draw(panel, mm);
        }
        first = false;
    });
    figure.caption(format!(
        "{} of {} tips in the cloud ({} shown), coloured by insertion depth {}–{} mm",
        report.stable,
        report.samples,
        shown.len(),
        num(lo * 1e3, 4),
        num(hi * 1e3, 4)
    ));
    figure.caption(format!(
        "volume {} cm³ by {} voxels of {} mm ({})",
        num(report.volume * 1e6, 4),
        report.voxels,
        num(report.voxel_size * 1e3, 3),
        report.resolution
    ));
    if let Some(c) = &report.clearance {
        figure.caption(format!(
            "{} of {} samples collide with the obstacles; least clearance {} mm (dashed)",
            c.colliding,
            c.evaluated,
            num(c.min.distance * 1e3, 4)
        ));
    }
    figure.render()
}
