//! What `ctr workspace` prints and draws: how it sampled and the library's
//! [`ctr_mechanics::WorkspaceSummary`] (SPEC's keys) as JSON and tables, and the tip cloud
//! in three views coloured by insertion depth.

use ctr_mechanics::{ModelKind, RuleCounts, Sequence, TipSample, WorkspaceSummary};
use serde::Serialize;

use super::views::{clearance_line, draw_clearance, three_views_with_key};
use crate::figure::{Item, Panel, Shape, Stroke, colour};
use crate::text::{Report, Table, num};

/// What `ctr workspace` prints: how it sampled, and the library's summary.
#[derive(Debug, Serialize)]
pub struct WorkspaceReport<'a> {
    model: &'static str,
    #[serde(skip)]
    description: &'static str,
    sampler: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    seed: Option<u64>,
    /// How many of the cloud's equilibria each rule decided (twisting models).
    #[serde(skip_serializing_if = "Option::is_none")]
    rules: Option<RuleCounts>,
    /// Where the voxel size came from.
    resolution: &'static str,
    /// Free coordinates sampled (2 per tube unless held).
    dimension: usize,
    /// The library's summary.
    #[serde(flatten)]
    pub summary: &'a WorkspaceSummary,
}

impl<'a> WorkspaceReport<'a> {
    /// The report of `summary`, sampled with `sequence` over `dimension` free coordinates
    /// and solved with `model`.
    pub fn new(
        sequence: Sequence,
        model: &ModelKind,
        summary: &'a WorkspaceSummary,
        dimension: usize,
    ) -> Self {
        let (sampler, seed) = match sequence {
            Sequence::Sobol => ("sobol", None),
            Sequence::Halton => ("halton", None),
            Sequence::Random { seed } => ("random", Some(seed)),
        };
        Self {
            model: model.name(),
            description: model.description(),
            sampler,
            seed,
            rules: (*model != ModelKind::Bending).then_some(summary.rules),
            resolution: if summary.voxel_size_given {
                "--resolution"
            } else {
                "default: longest side / clamp(∛N/2, 8, 100)"
            },
            dimension,
            summary,
        }
    }
}

impl WorkspaceReport<'_> {
    /// One line for people: samples, volume and voxel edge, and the samples colliding
    /// with the obstacles called `obstacles`.
    pub fn summary(&self, obstacles: &str) -> String {
        let summary = self.summary;
        format!(
            "{} samples, volume {} cm³ ({} mm voxels), {} colliding with {obstacles}",
            summary.samples,
            num(summary.volume.volume * 1e6, 4),
            num(summary.volume.voxel_size * 1e3, 3),
            summary.clearance.as_ref().map_or(0, |c| c.colliding),
        )
    }
}

impl Report for WorkspaceReport<'_> {
    fn human(&self, out: &mut String) {
        let summary = self.summary;
        out.push_str(&format!(
            "workspace: {} {} samples over {} free coordinates, {} model\n\
             in the cloud: {} (excluded: {} unstable, {} not converged)\n\n",
            summary.samples,
            match self.sampler {
                "sobol" => "Sobol",
                "halton" => "Halton",
                other => other,
            },
            self.dimension,
            self.description,
            summary.stable,
            summary.unstable,
            summary.failed
        ));
        if let Some(r) = &self.rules {
            out.push_str(&format!(
                "equilibria decided: {} certified, {} continued, {} searched\n\n",
                r.certified, r.continued, r.searched
            ));
        }
        let mut table = Table::new(&["axis", "min (mm)", "max (mm)"]);
        for (axis, range) in [
            ("x", summary.extent.x),
            ("y", summary.extent.y),
            ("z", summary.extent.z),
        ] {
            table.row(vec![
                axis.to_owned(),
                num((range[0] + 0.0) * 1e3, 5),
                num((range[1] + 0.0) * 1e3, 5),
            ]);
        }
        table.render(out);
        out.push_str(&format!(
            "\nvolume {} cm³ ({} voxels of {} mm, {})\ninsertion depth {}–{} mm\n",
            num(summary.volume.volume * 1e6, 5),
            summary.volume.voxels,
            num(summary.volume.voxel_size * 1e3, 4),
            self.resolution,
            num(summary.depth[0] * 1e3, 5),
            num(summary.depth[1] * 1e3, 5)
        ));
        if let Some(c) = &summary.clearance {
            out.push_str(&format!(
                "obstacles: {} of {} samples colliding; least {} (sample {})\n",
                c.colliding,
                c.evaluated,
                clearance_line(&c.min),
                c.sample
            ));
        }
    }
}

/// A duration for people: seconds, minutes or hours.
pub fn duration(seconds: f64) -> String {
    if seconds < 120.0 {
        format!("{} s", num(seconds, 2))
    } else if seconds < 7200.0 {
        format!("{} min", num(seconds / 60.0, 2))
    } else {
        format!("{} h", num(seconds / 3600.0, 2))
    }
}

/// A sequential colour scale (viridis, 8 steps) for the depth bins.
const DEPTH_COLOURS: [&str; 8] = [
    "#440154", "#46327E", "#365C8D", "#277F8E", "#1FA187", "#4AC16D", "#A0DA39", "#FDE725",
];

/// Most points drawn per view (the first ones of the sequence).
pub const MAX_PLOTTED: usize = 6000;

impl WorkspaceReport<'_> {
    /// The tip cloud in three views (SVG text), coloured by insertion depth, colliding
    /// samples crossed and the least clearance marked.
    pub fn cloud_svg(&self, title: &str) -> String {
        let summary = self.summary;
        // The first samples, not every k-th: a prefix of a low-discrepancy sequence is
        // evenly spread, a stride of it is not (every 4th Sobol point has u_0 < 1/2).
        let shown: Vec<&TipSample> = summary.cloud.iter().take(MAX_PLOTTED).collect();
        let [lo, hi] = summary.depth;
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
            if let Some(c) = &summary.clearance {
                draw_clearance(&c.min, panel, mm);
            }
            first = false;
        });
        figure.caption(format!(
            "{} of {} tips in the cloud ({} shown), coloured by insertion depth {}–{} mm",
            summary.stable,
            summary.samples,
            shown.len(),
            num(lo * 1e3, 4),
            num(hi * 1e3, 4)
        ));
        figure.caption(format!(
            "volume {} cm³ by {} voxels of {} mm ({})",
            num(summary.volume.volume * 1e6, 4),
            summary.volume.voxels,
            num(summary.volume.voxel_size * 1e3, 3),
            self.resolution
        ));
        if let Some(c) = &summary.clearance {
            figure.caption(format!(
                "{} of {} samples collide with the obstacles; least clearance {} mm (dashed)",
                c.colliding,
                c.evaluated,
                num(c.min.distance * 1e3, 4)
            ));
        }
        figure.render()
    }
}
