//! `microkin ctr arcs FILE.ron`: the arc-parameter model of SPEC.md. Bending directions in
//! the file are relative to the previous arc's end frame.

use std::path::PathBuf;

use clap::Args;
use ctr_kinematics::{Arc, ArcChain, Directions};
use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};

use crate::cli::OutputArgs;
use crate::failure::Failure;
use crate::load;
use crate::outputs::Outputs;
use crate::plot::{Figure, Panel, Shape, Stroke, colour};
use crate::printer::{self, Report, Table, num, vec3};

/// Arguments of `ctr arcs`.
#[derive(Debug, Args)]
pub(crate) struct ArcsArgs {
    /// RON file with `arcs: [(curvature, bending_direction, length), …]` (SI units).
    pub(crate) file: PathBuf,
    /// Backbone points per arc (the base point is added once).
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub(crate) samples: u32,
    /// Write the backbone in three orthographic views to this SVG file.
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// The arc list file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ArcsFile {
    arcs: Vec<Arc>,
}

/// A frame in JSON: position and row-major rotation.
#[derive(Debug, Serialize)]
pub(crate) struct FrameReport {
    pub(crate) position: [f64; 3],
    pub(crate) rotation: [[f64; 3]; 3],
}

impl FrameReport {
    pub(crate) fn from_isometry(frame: &Isometry3<f64>) -> Self {
        let m = frame.rotation.to_rotation_matrix();
        let m = m.matrix();
        Self {
            position: frame.translation.vector.into(),
            rotation: [0, 1, 2].map(|r| [m[(r, 0)], m[(r, 1)], m[(r, 2)]]),
        }
    }
}

/// What `ctr arcs` prints.
#[derive(Debug, Serialize)]
pub(crate) struct ArcsReport {
    tip: FrameReport,
    frames: Vec<FrameReport>,
    backbone: Vec<[f64; 3]>,
    total_length: f64,
}

impl Report for ArcsReport {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "{} arcs, total length {} m\n\n",
            self.frames.len(),
            num(self.total_length, 6)
        ));
        let mut table = Table::new(&["arc", "end x (m)", "end y (m)", "end z (m)"]);
        for (j, frame) in self.frames.iter().enumerate() {
            let p = frame.position;
            table.row(vec![
                j.to_string(),
                num(p[0], 6),
                num(p[1], 6),
                num(p[2], 6),
            ]);
        }
        table.render(out);
        let r = &self.tip.rotation;
        out.push_str(&format!(
            "\ntip position {} m\ntip tangent  {}\n",
            vec3(&self.tip.position, 6),
            vec3(&[r[0][2], r[1][2], r[2][2]], 6)
        ));
    }
}

/// Parses an arc list from RON text.
pub(crate) fn arcs_from_ron(name: &str, text: &str) -> Result<ArcChain, Failure> {
    let file: ArcsFile = load::ron_str(name, text, "an arc list `( arcs: [...] )`")?;
    ArcChain::new(&file.arcs, Directions::Relative)
        .map_err(|err| Failure::input(format!("{name}: {err}")))
}

/// The report and the SVG (when asked) for a chain.
pub(crate) fn evaluate(chain: &ArcChain, samples: u32, title: &str) -> (ArcsReport, String) {
    let per_arc = samples as usize;
    let mut backbone = vec![[0.0; 3]];
    for j in 0..chain.len() {
        let (start, length) = (chain.arc_start(j), chain.arcs()[j].length);
        for k in 1..=per_arc {
            let s = start + length * k as f64 / per_arc as f64;
            backbone.push(chain.point_at(s).coords.into());
        }
    }
    let report = ArcsReport {
        tip: FrameReport::from_isometry(&chain.tip()),
        frames: chain
            .end_frames()
            .map(|f| FrameReport::from_isometry(&f))
            .collect(),
        backbone,
        total_length: chain.total_length(),
    };
    let svg = three_views(&report, title);
    (report, svg)
}

fn three_views(report: &ArcsReport, title: &str) -> String {
    let mm = |p: &[f64; 3], a: usize, b: usize| [p[a] * 1e3, p[b] * 1e3];
    let mut figure = Figure::new(title, 3, 300.0, 300.0);
    for (name, a, b, xl, yl) in [
        ("x–z view", 0, 2, "x (mm)", "z (mm)"),
        ("y–z view", 1, 2, "y (mm)", "z (mm)"),
        ("x–y view", 0, 1, "x (mm)", "y (mm)"),
    ] {
        let mut panel = Panel::new(name, xl, yl).equal_aspect();
        panel.line(
            report.backbone.iter().map(|p| mm(p, a, b)).collect(),
            Stroke::solid(colour(0), 2.5),
            Some("backbone"),
        );
        panel.markers(vec![[0.0, 0.0]], Shape::Ring, colour(7), Some("base"));
        panel.markers(
            report
                .frames
                .iter()
                .map(|f| mm(&f.position, a, b))
                .collect(),
            Shape::Dot,
            colour(1),
            Some("arc ends"),
        );
        figure.panel(panel);
    }
    let tip = report.tip.position;
    figure.caption(format!(
        "{} arcs, length {} mm; tip at ({}, {}, {}) mm",
        report.frames.len(),
        num(report.total_length * 1e3, 5),
        num(tip[0] * 1e3, 5),
        num(tip[1] * 1e3, 5),
        num(tip[2] * 1e3, 5)
    ));
    figure.render()
}

/// Runs `ctr arcs`.
pub(crate) fn run(args: &ArcsArgs) -> Result<(), Failure> {
    let name = args.file.display().to_string();
    let text = load::read_text(&args.file, "an arc list")?;
    let chain = arcs_from_ron(&name, &text)?;
    let (report, svg) = evaluate(&chain, args.samples, &format!("ctr arcs: {name}"));
    let mut outputs = Outputs::default();
    if let Some(path) = &args.svg {
        outputs.add(path, svg.into_bytes());
    }
    outputs.commit()?;
    printer::print_stdout(&report, args.output.json)
}
