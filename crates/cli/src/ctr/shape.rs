//! `microkin ctr shape FILE.ron`: the bending-only, the torsionally compliant or the
//! externally loaded model of a concentric-tube robot (SPEC.md; MODELS.md §2–3b), for the
//! file's actuation or for every row of `--actuations A.csv`.

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use ctr_kinematics::{TriMesh, sweep_tube};
use ctr_mechanics::{
    Actuation, BendingShape, Equilibrium, Load, LoadedEquilibrium, LoadedModel, LoadedOptions,
    MechanicsError, Robot, Sections, TorsionModel, TorsionOptions, TorsionSolution, TubeVector,
    pair_stability,
};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use nalgebra::{Isometry3, Vector3};
use rayon::prelude::*;
use serde::Serialize;

use crate::cli::OutputArgs;
use crate::ctr::arcs::{FrameReport, MeshFormat};
use crate::ctr::load_args::LoadArgs;
use crate::ctr::obstacles::{ClearanceReport, read_obstacles, report_clearance};
use crate::ctr::robot_file;
use crate::ctr::views::three_views;
use crate::failure::Failure;
use crate::load::{self, CsvTable};
use crate::outputs::Outputs;
use crate::plot::{Item, Shape, Stroke, colour};
use crate::printer::{self, Report, Table, num, vec3};

/// Which mechanics model to evaluate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Serialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum Model {
    /// Torsionally rigid tubes: each section a circular arc (f_specific).
    Bending,
    /// Torsionally compliant tubes (Dupont et al. 2010), every equilibrium searched.
    Torsion,
    /// Torsionally compliant tubes under a tip force and moment and gravity (Rucker,
    /// Jones & Webster 2010).
    Loaded,
}

impl Model {
    /// The model's name on the command line.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Model::Bending => "bending",
            Model::Torsion => "torsion",
            Model::Loaded => "loaded",
        }
    }

    /// How the model is named in tables and captions.
    pub(crate) fn describe(self) -> &'static str {
        match self {
            Model::Bending => "bending-only",
            Model::Torsion => "torsion",
            Model::Loaded => "loaded",
        }
    }
}

/// Arguments of `ctr shape`.
#[derive(Debug, Args)]
pub(crate) struct ShapeArgs {
    /// RON file with `tubes`, `rotations` and `translations` (SI units).
    pub(crate) file: PathBuf,
    /// The mechanics model.
    #[arg(long, value_enum, default_value_t = Model::Torsion)]
    pub(crate) model: Model,
    /// Backbone points per section (the base point is added once).
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub(crate) samples: u32,
    /// Write the backbone in three views, sections coloured by tube set, to this SVG file.
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    /// Write every tube's exposed extent, swept with its own diameters along the backbone,
    /// to this mesh file (`.obj` or binary `.stl`).
    #[arg(long)]
    pub(crate) mesh: Option<PathBuf>,
    /// Evaluate every row of this CSV (columns rotation_0…, translation_0…) instead of the
    /// file's actuation, in parallel, warm-starting along the rows.
    #[arg(long)]
    pub(crate) actuations: Option<PathBuf>,
    /// Triangle mesh (OBJ, metres) to report the robot's clearance to.
    #[arg(long)]
    pub(crate) obstacles: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) load: LoadArgs,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// One section in JSON.
#[derive(Debug, Serialize)]
pub(crate) struct SectionReport {
    start: f64,
    end: f64,
    /// Bending: the section's constant curvature. Torsion: the curvature at its start.
    curvature: f64,
    /// Absolute bending direction in the Bishop frame (rad), same convention.
    bending_direction: f64,
    tubes: Vec<usize>,
}

/// What `ctr shape` prints for one actuation.
#[derive(Debug, Serialize)]
pub(crate) struct ShapeReport {
    model: Model,
    pub(crate) tip: FrameReport,
    sections: Vec<SectionReport>,
    backbone: Vec<[f64; 3]>,
    /// Backbone length in front of the plate (m).
    length: f64,
    /// ψ_i(ℓ_i) − α_i: each tube's twist from its base to its tip (rad).
    #[serde(skip_serializing_if = "Option::is_none")]
    twist: Option<Vec<f64>>,
    /// ψ_i(ℓ_i): each tube's angle at its tip in the Bishop frame (rad).
    #[serde(skip_serializing_if = "Option::is_none")]
    tip_angles: Option<Vec<f64>>,
    /// S = det(∂α/∂ψ_L) of the returned equilibrium (> 0: stable).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) stability: Option<f64>,
    /// How many distinct equilibria the search found.
    #[serde(skip_serializing_if = "Option::is_none")]
    equilibria: Option<usize>,
    /// Elastic energy of the returned equilibrium (J).
    #[serde(skip_serializing_if = "Option::is_none")]
    energy: Option<f64>,
    /// Energy and S of every equilibrium found, least energy first.
    #[serde(skip_serializing_if = "Option::is_none")]
    all_equilibria: Option<Vec<EquilibriumReport>>,
    /// Loaded: the tip compliance ∂(tip position, tool-frame rotation)/∂(F, M), 6×6 rows.
    #[serde(skip_serializing_if = "Option::is_none")]
    compliance: Option<Vec<[f64; 6]>>,
    /// Loaded: the load applied (echoed).
    #[serde(skip_serializing_if = "Option::is_none")]
    load: Option<LoadReport>,
    /// Loaded: internal force n(0) and moment m(0) at the front plate (N, N·m).
    #[serde(skip_serializing_if = "Option::is_none")]
    base_force: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    base_moment: Option<[f64; 3]>,
    /// Loaded: the unloaded (torsion) backbone the load was continued from, for the SVG.
    #[serde(skip)]
    unloaded: Vec<[f64; 3]>,
    /// The Bishop frames of the backbone samples with their arc lengths (for meshes).
    #[serde(skip)]
    frames: Vec<(f64, Isometry3<f64>)>,
    /// With `--obstacles`: the closest approach to the mesh.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) clearance: Option<ClearanceReport>,
}

/// The load in JSON.
#[derive(Debug, Clone, Copy, Serialize)]
pub(crate) struct LoadReport {
    tip_force: [f64; 3],
    tip_moment: [f64; 3],
    gravity: [f64; 3],
}

/// One equilibrium in JSON.
#[derive(Debug, Serialize)]
pub(crate) struct EquilibriumReport {
    energy: f64,
    stability: f64,
    twist: Vec<f64>,
}

impl Report for ShapeReport {
    fn human(&self, out: &mut String) {
        let model = match self.model {
            Model::Bending => "bending-only (torsionally rigid)",
            Model::Torsion => "torsionally compliant",
            Model::Loaded => "externally loaded",
        };
        out.push_str(&format!(
            "{model} model: {} sections, length {} m\n\n",
            self.sections.len(),
            num(self.length, 6)
        ));
        let mut table = Table::new(&[
            "section",
            "start (m)",
            "end (m)",
            "curvature (1/m)",
            "direction (rad)",
            "tubes",
        ]);
        for (j, s) in self.sections.iter().enumerate() {
            table.row(vec![
                j.to_string(),
                num(s.start, 6),
                num(s.end, 6),
                num(s.curvature, 6),
                num(s.bending_direction, 6),
                tube_list(&s.tubes),
            ]);
        }
        table.render(out);
        let r = &self.tip.rotation;
        out.push_str(&format!(
            "\ntip position {} m\ntip tangent  {}\n",
            vec3(&self.tip.position, 6),
            vec3(&[r[0][2], r[1][2], r[2][2]], 6)
        ));
        if let (Some(twist), Some(s), Some(count), Some(energy)) =
            (&self.twist, self.stability, self.equilibria, self.energy)
        {
            let twist: Vec<String> = twist.iter().map(|t| num(*t, 5)).collect();
            out.push_str(&format!(
                "twist (tip − base) [{}] rad\nstability S = {} ({}), energy {} J\n\
                 equilibria found: {count}{}\n",
                twist.join(", "),
                num(s, 5),
                if s > 0.0 { "stable" } else { "unstable" },
                num(energy, 5),
                if count > 1 {
                    " (the least-energy stable one is shown)"
                } else {
                    ""
                }
            ));
        }
        if let Some(c) = &self.clearance {
            out.push_str(&c.human());
            out.push('\n');
        }
        if let (Some(load), Some(c), Some(n0), Some(m0)) = (
            &self.load,
            &self.compliance,
            &self.base_force,
            &self.base_moment,
        ) {
            out.push_str(&format!(
                "tip force {} N, tip moment {} N·m, gravity {} m/s²\n\
                 base force {} N, base moment {} N·m\n\ncompliance (tip position in m, \
                 tool rotation in rad, per N and per N·m):\n",
                vec3(&load.tip_force, 5),
                vec3(&load.tip_moment, 5),
                vec3(&load.gravity, 5),
                vec3(n0, 5),
                vec3(m0, 5)
            ));
            let mut table = Table::new(&["", "F_x", "F_y", "F_z", "M_x", "M_y", "M_z"]);
            for (name, row) in ["p_x", "p_y", "p_z", "φ_x", "φ_y", "φ_z"].iter().zip(c) {
                let mut cells = vec![(*name).to_string()];
                cells.extend(row.iter().map(|x| num(*x, 4)));
                table.row(cells);
            }
            table.render(out);
        }
    }
}

fn tube_list(tubes: &[usize]) -> String {
    tubes
        .iter()
        .map(usize::to_string)
        .collect::<Vec<_>>()
        .join(",")
}

fn section_reports(sections: &Sections) -> Vec<SectionReport> {
    sections
        .as_slice()
        .iter()
        .map(|s| SectionReport {
            start: s.start,
            end: s.end,
            curvature: s.curvature,
            bending_direction: s.bending_direction,
            tubes: s.tubes.iter().collect(),
        })
        .collect()
}

fn position(frame: &Isometry3<f64>) -> [f64; 3] {
    frame.translation.vector.into()
}

/// The bending-only report.
pub(crate) fn bending_report(
    robot: &Robot,
    actuation: &Actuation,
    samples: usize,
) -> Result<ShapeReport, Failure> {
    let shape = BendingShape::new(robot, actuation)
        .map_err(|err| Failure::numerical(format!("bending model: {err}")))?;
    let backbone = shape.backbone(samples);
    Ok(ShapeReport {
        model: Model::Bending,
        tip: FrameReport::from_isometry(&shape.tip()),
        sections: section_reports(shape.sections()),
        backbone: backbone.iter().map(|p| position(&p.frame)).collect(),
        frames: backbone.iter().map(|p| (p.s, p.frame)).collect(),
        length: shape.sections().total_length(),
        twist: None,
        tip_angles: None,
        stability: None,
        equilibria: None,
        energy: None,
        all_equilibria: None,
        clearance: None,
        compliance: None,
        load: None,
        base_force: None,
        base_moment: None,
        unloaded: Vec::new(),
    })
}

/// Solves the torsion model with the full equilibrium search.
pub(crate) fn solve_torsion(
    robot: &Robot,
    actuation: &Actuation,
) -> Result<(TorsionModel, TorsionSolution), Failure> {
    let model = TorsionModel::new(robot, actuation, TorsionOptions::default());
    let solution = model
        .solve(actuation.rotations())
        .map_err(|err| Failure::numerical(err.to_string()))?;
    Ok((model, solution))
}

/// The torsion report.
pub(crate) fn torsion_report(
    robot: &Robot,
    actuation: &Actuation,
    samples: usize,
) -> Result<ShapeReport, Failure> {
    let (model, solution) = solve_torsion(robot, actuation)?;
    let eq = &solution.equilibrium;
    let profile = model
        .profile(&eq.tip_angles, samples)
        .map_err(|err| Failure::numerical(err.to_string()))?;
    let starts: Vec<_> = profile
        .iter()
        .map(|p| (p.angles, Vector3::zeros()))
        .collect();
    let summary = |e: &Equilibrium| Summary {
        twist: e.twist(),
        tip_angles: e.tip_angles,
        stability: e.stability,
        energy: e.energy,
    };
    Ok(twisted_report(
        Model::Torsion,
        robot,
        model.sections(),
        samples,
        (&eq.tip, summary(eq)),
        profile.iter().map(|p| (p.s, p.frame)).collect(),
        &starts,
        solution.equilibria.iter().map(summary).collect(),
    ))
}

/// What the torsion and loaded reports say of one equilibrium.
struct Summary {
    twist: TubeVector,
    tip_angles: TubeVector,
    stability: f64,
    energy: f64,
}

/// The report of a twisted (torsion or loaded) equilibrium `chosen` at tip frame `tip`,
/// with its backbone `frames` (`samples` per section) and, at each sample, the tube angles
/// and the internal moment in the backbone frame (zero without load); `all` are every
/// equilibrium found. Each section's curvature and direction are those at its start:
/// u_xy = (1/K)[(Rᵀm)_xy + Σ k_iκ_i(−sin ψ_i, cos ψ_i)] (MODELS.md §3b; §3 at m = 0).
#[allow(clippy::too_many_arguments)]
fn twisted_report(
    model: Model,
    robot: &Robot,
    sections: &Sections,
    samples: usize,
    (tip, chosen): (&Isometry3<f64>, Summary),
    frames: Vec<(f64, Isometry3<f64>)>,
    at_samples: &[(TubeVector, Vector3<f64>)],
    all: Vec<Summary>,
) -> ShapeReport {
    let n = robot.len();
    let mut reports = section_reports(sections);
    for (j, (report, section)) in reports.iter_mut().zip(sections.as_slice()).enumerate() {
        let Some((angles, moment)) = at_samples.get(j * samples) else {
            continue;
        };
        let (mut ux, mut uy) = (moment.x, moment.y);
        for i in section.curved.iter() {
            let tube = &robot.tubes()[i];
            let m = tube.bending_stiffness() * tube.curvature;
            ux -= m * angles[i].sin();
            uy += m * angles[i].cos();
        }
        report.curvature = ux.hypot(uy) / section.stiffness;
        if report.curvature > 0.0 {
            report.bending_direction = (-ux).atan2(uy);
        }
    }
    let first = |v: TubeVector| v.iter().take(n).copied().collect::<Vec<f64>>();
    ShapeReport {
        model,
        tip: FrameReport::from_isometry(tip),
        sections: reports,
        backbone: frames.iter().map(|(_, f)| position(f)).collect(),
        frames,
        length: sections.total_length(),
        twist: Some(first(chosen.twist)),
        tip_angles: Some(first(chosen.tip_angles)),
        stability: Some(chosen.stability),
        equilibria: Some(all.len()),
        energy: Some(chosen.energy),
        all_equilibria: Some(
            all.into_iter()
                .map(|e| EquilibriumReport {
                    energy: e.energy,
                    stability: e.stability,
                    twist: first(e.twist),
                })
                .collect(),
        ),
        clearance: None,
        compliance: None,
        load: None,
        base_force: None,
        base_moment: None,
        unloaded: Vec::new(),
    }
}

/// The loaded model of `robot`, its construction errors as input errors naming the file,
/// the line and the field (the flag for a bad load, the tube and `density` for gravity).
pub(crate) fn loaded_model(
    name: &str,
    text: &str,
    robot: &Robot,
    actuation: &Actuation,
    load: &Load,
) -> Result<LoadedModel, Failure> {
    LoadedModel::new(robot, actuation, load, LoadedOptions::default()).map_err(|err| match err {
        MechanicsError::InvalidLoad { field, .. } => {
            Failure::input(format!("--{}: {err}", field.replace('_', "-")))
        }
        MechanicsError::MissingDensity { .. } => {
            Failure::input(robot_file::located(name, text, &err))
        }
        _ => Failure::numerical(err.to_string()),
    })
}

/// The loaded report: the least-energy stable loaded equilibrium, its compliance, and the
/// unloaded backbone it was continued from.
pub(crate) fn loaded_report(
    model: &LoadedModel,
    robot: &Robot,
    actuation: &Actuation,
    samples: usize,
) -> Result<ShapeReport, Failure> {
    let numerical = |err: MechanicsError| Failure::numerical(err.to_string());
    let solution = model.solve(actuation.rotations()).map_err(numerical)?;
    let eq = &solution.equilibrium;
    let profile = model.profile(eq, samples).map_err(numerical)?;
    let unloaded = model
        .torsion()
        .profile(&solution.unloaded.tip_angles, samples)
        .map_err(numerical)?;
    let compliance = model.compliance(eq).map_err(numerical)?;
    let starts: Vec<_> = profile
        .iter()
        .map(|p| (p.angles, p.frame.rotation.inverse() * p.moment))
        .collect();
    let summary = |e: &LoadedEquilibrium| Summary {
        twist: e.twist(),
        tip_angles: e.tip_angles,
        stability: e.stability,
        energy: e.energy,
    };
    let mut report = twisted_report(
        Model::Loaded,
        robot,
        model.sections(),
        samples,
        (&eq.tip, summary(eq)),
        profile.iter().map(|p| (p.s, p.frame)).collect(),
        &starts,
        solution.equilibria.iter().map(summary).collect(),
    );
    let load = model.load();
    report.compliance = Some(
        (0..6)
            .map(|r| std::array::from_fn(|c| compliance[(r, c)]))
            .collect(),
    );
    report.load = Some(LoadReport {
        tip_force: load.tip_force.into(),
        tip_moment: load.tip_moment.into(),
        gravity: load.gravity.into(),
    });
    report.base_force = Some(eq.base_force.into());
    report.base_moment = Some(eq.base_moment.into());
    report.unloaded = unloaded.iter().map(|p| position(&p.frame)).collect();
    Ok(report)
}

/// The shape in three orthographic views, each section coloured by its set of tubes.
pub(crate) fn shape_svg(report: &ShapeReport, title: &str, samples: usize) -> String {
    let mut sets: Vec<&[usize]> = Vec::new();
    for s in &report.sections {
        if !sets.contains(&s.tubes.as_slice()) {
            sets.push(&s.tubes);
        }
    }
    let arrow_length = 0.25 * report.length;
    let arrows: Vec<([f64; 3], [f64; 3], &str)> = report
        .load
        .iter()
        .flat_map(|load| {
            let mut arrows = Vec::new();
            let tip = report.tip.position;
            let force = Vector3::from(load.tip_force);
            if force.norm() > 0.0 {
                let to = Vector3::from(tip) + force.normalize() * arrow_length;
                arrows.push((tip, to.into(), "F"));
            }
            let gravity = Vector3::from(load.gravity);
            if let (true, Some(mid)) = (
                gravity.norm() > 0.0,
                report.backbone.get(report.backbone.len() / 2),
            ) {
                let to = Vector3::from(*mid) + gravity.normalize() * (0.5 * arrow_length);
                arrows.push((*mid, to.into(), "g"));
            }
            arrows
        })
        .collect();
    let mut figure = three_views(title, |panel, mm| {
        if !report.unloaded.is_empty() {
            panel.line(
                report.unloaded.iter().map(mm).collect(),
                Stroke::dashed("#999999", 1.5),
                Some("unloaded"),
            );
        }
        for (from, to, text) in &arrows {
            let (from, to) = (mm(from), mm(to));
            panel.push(Item::Arrow {
                from,
                to,
                colour: colour(3),
            });
            panel.push(Item::Label {
                at: to,
                text: (*text).to_string(),
                colour: colour(3),
            });
        }
        let mut labelled = Vec::new();
        for (j, section) in report.sections.iter().enumerate() {
            let lo = j * samples;
            let hi = ((j + 1) * samples + 1).min(report.backbone.len());
            let Some(points) = report.backbone.get(lo..hi) else {
                continue;
            };
            let set = sets
                .iter()
                .position(|s| *s == section.tubes.as_slice())
                .unwrap_or(0);
            let label = (!labelled.contains(&set)).then(|| {
                labelled.push(set);
                format!("tubes {}", tube_list(&section.tubes))
            });
            panel.line(
                points.iter().map(mm).collect(),
                Stroke::solid(colour(set), 3.0),
                label.as_deref(),
            );
        }
        panel.markers(
            vec![mm(&report.tip.position)],
            Shape::Dot,
            colour(7),
            Some("tip"),
        );
        if let Some(c) = &report.clearance {
            c.draw(panel, mm);
        }
    });
    let tip = report.tip.position;
    figure.caption(format!(
        "{} model, {} sections, length {} mm; tip at ({}, {}, {}) mm",
        report.model.describe(),
        report.sections.len(),
        num(report.length * 1e3, 5),
        num(tip[0] * 1e3, 5),
        num(tip[1] * 1e3, 5),
        num(tip[2] * 1e3, 5)
    ));
    if let (Some(s), Some(count)) = (report.stability, report.equilibria) {
        figure.caption(format!(
            "stability S = {}; {count} equilibri{} found, least-energy stable shown",
            num(s, 4),
            if count == 1 { "um" } else { "a" }
        ));
    }
    if let Some(c) = &report.clearance {
        figure.caption(c.human());
    }
    if let Some(load) = &report.load {
        figure.caption(format!(
            "tip force {} N, tip moment {} N·m, gravity {} m/s²; dashed: unloaded \
             shape; arrows: load directions",
            vec3(&load.tip_force, 4),
            vec3(&load.tip_moment, 4),
            vec3(&load.gravity, 4)
        ));
    }
    figure.render()
}

/// Radial segments of each meshed tube.
const RADIAL_SEGMENTS: usize = 24;

/// Each tube swept with its own outer and inner diameter along the part of the backbone
/// where it is exposed, [0, its tip], in the Bishop frames of the backbone samples.
pub(crate) fn tubes_mesh(report: &ShapeReport, robot: &Robot, actuation: &Actuation) -> TriMesh {
    let mut mesh = TriMesh::new();
    for (i, tube) in robot.tubes().iter().enumerate() {
        let tip = actuation.translations().get(i).copied().unwrap_or(0.0) + tube.length();
        let frames: Vec<Isometry3<f64>> = report
            .frames
            .iter()
            .filter(|(s, _)| *s <= tip + ctr_mechanics::MERGE_TOLERANCE)
            .map(|(_, f)| *f)
            .collect();
        if frames.len() >= 2 {
            mesh.append(&sweep_tube(
                &frames,
                0.5 * tube.outer_diameter,
                0.5 * tube.inner_diameter,
                RADIAL_SEGMENTS,
            ));
        }
    }
    mesh
}

/// One row of `--actuations`.
#[derive(Debug, Serialize)]
pub(crate) struct RowReport {
    tip: FrameReport,
    #[serde(skip_serializing_if = "Option::is_none")]
    stability: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    equilibria: Option<usize>,
}

/// What `ctr shape --actuations` prints.
#[derive(Debug, Serialize)]
pub(crate) struct BatchReport {
    model: Model,
    results: Vec<RowReport>,
}

impl Report for BatchReport {
    fn human(&self, out: &mut String) {
        out.push_str(&format!(
            "{} actuations, {} model\n\n",
            self.results.len(),
            self.model.describe()
        ));
        let mut table = Table::new(&["row", "tip x (m)", "tip y (m)", "tip z (m)", "S"]);
        for (k, r) in self.results.iter().enumerate() {
            let p = r.tip.position;
            table.row(vec![
                (k + 1).to_string(),
                num(p[0], 6),
                num(p[1], 6),
                num(p[2], 6),
                r.stability.map_or_else(String::new, |s| num(s, 4)),
            ]);
        }
        table.render(out);
    }
}

/// Reads `--actuations`: one actuation per row, checked against the robot.
fn read_actuations(table: &CsvTable, robot: &Robot) -> Result<Vec<Actuation>, Failure> {
    let n = robot.len();
    let names: Vec<String> = (0..n)
        .map(|i| format!("rotation_{i}"))
        .chain((0..n).map(|i| format!("translation_{i}")))
        .collect();
    let columns: Vec<&str> = names.iter().map(String::as_str).collect();
    let rows = table.numeric(&columns)?;
    if rows.is_empty() {
        return Err(Failure::input(format!(
            "{}: no data rows; expected one actuation per row with columns {}",
            table.name(),
            columns.join(",")
        )));
    }
    rows.into_iter()
        .enumerate()
        .map(|(k, row)| {
            robot.actuation(&row[..n], &row[n..]).map_err(|err| {
                Failure::input(format!("{}:{}: {err}", table.name(), table.line_of(k)))
            })
        })
        .collect()
}

/// Evaluates one row; `previous` is the equilibrium of the row before in the same chunk.
fn torsion_row(
    robot: &Robot,
    actuation: &Actuation,
    previous: Option<&Equilibrium>,
) -> Result<(Equilibrium, usize), MechanicsError> {
    let model = TorsionModel::new(robot, actuation, TorsionOptions::default());
    warm_or_search(
        robot,
        actuation,
        previous,
        |prev| {
            model
                .solve_near(actuation.rotations(), prev)
                .ok()
                .filter(Equilibrium::is_stable)
        },
        || {
            let solution = model.solve(actuation.rotations())?;
            Ok((solution.equilibrium, solution.equilibria.len()))
        },
    )
}

/// Evaluates one row of the loaded model, warm-started from `previous` as [`torsion_row`].
fn loaded_row(
    model: &LoadedModel,
    robot: &Robot,
    actuation: &Actuation,
    previous: Option<&LoadedEquilibrium>,
) -> Result<(LoadedEquilibrium, usize), MechanicsError> {
    warm_or_search(
        robot,
        actuation,
        previous,
        |prev| {
            model
                .solve_near(actuation.rotations(), prev)
                .ok()
                .filter(LoadedEquilibrium::is_stable)
        },
        || {
            let solution = model.solve(actuation.rotations())?;
            Ok((solution.equilibrium, solution.equilibria.len()))
        },
    )
}

/// A warm start from `previous` (`warm`, which returns only a stable equilibrium) where
/// the design cannot snap, so the equilibrium is unique; elsewhere, or when the warm start
/// fails, every equilibrium is searched (`search`, which also says how many it found).
fn warm_or_search<E>(
    robot: &Robot,
    actuation: &Actuation,
    previous: Option<&E>,
    warm: impl FnOnce(&E) -> Option<E>,
    search: impl FnOnce() -> Result<(E, usize), MechanicsError>,
) -> Result<(E, usize), MechanicsError> {
    let unique = pair_stability(robot, actuation)
        .iter()
        .all(|p| p.snap_free());
    if let (true, Some(prev)) = (unique, previous) {
        if let Some(eq) = warm(prev) {
            return Ok((eq, 1));
        }
    }
    search()
}

fn run_batch(
    args: &ShapeArgs,
    (name, text): (&str, &str),
    robot: &Robot,
    load: Option<&Load>,
    path: &std::path::Path,
) -> Result<(), Failure> {
    let table = CsvTable::read(path, "actuations")?;
    let actuations = read_actuations(&table, robot)?;
    // The loaded model depends on the translations: one per row, built up front so that
    // its input errors (gravity without a density) are reported before any solve.
    let loaded_models = match load {
        Some(load) => actuations
            .iter()
            .map(|a| loaded_model(name, text, robot, a, load).map(Some))
            .collect::<Result<Vec<_>, _>>()?,
        None => actuations.iter().map(|_| None).collect(),
    };
    let bar = if std::io::stderr().is_terminal() {
        let bar = ProgressBar::with_draw_target(
            Some(actuations.len() as u64),
            ProgressDrawTarget::stderr(),
        );
        if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} rows, {eta} left") {
            bar.set_style(style);
        }
        bar
    } else {
        ProgressBar::hidden()
    };
    let chunk = actuations
        .len()
        .div_ceil(4 * rayon::current_num_threads())
        .max(1);
    let model = args.model;
    let results: Vec<Result<RowReport, Failure>> = actuations
        .par_chunks(chunk)
        .enumerate()
        .flat_map_iter(|(c, rows)| {
            let mut previous: Option<Equilibrium> = None;
            let mut previous_loaded: Option<LoadedEquilibrium> = None;
            let bar = bar.clone();
            let table = &table;
            let loaded_models = &loaded_models;
            rows.iter()
                .enumerate()
                .map(move |(k, actuation)| {
                    let line = table.line_of(c * chunk + k);
                    let report = match model {
                        Model::Bending => Ok(RowReport {
                            tip: FrameReport::from_isometry(&ctr_mechanics::bending_tip(
                                robot, actuation,
                            )),
                            stability: None,
                            equilibria: None,
                        }),
                        Model::Torsion => torsion_row(robot, actuation, previous.as_ref())
                            .map(|(eq, count)| {
                                previous = Some(eq);
                                RowReport {
                                    tip: FrameReport::from_isometry(&eq.tip),
                                    stability: Some(eq.stability),
                                    equilibria: Some(count),
                                }
                            })
                            .map_err(|err| {
                                Failure::numerical(format!("{}:{line}: {err}", table.name()))
                            }),
                        Model::Loaded => match loaded_models.get(c * chunk + k) {
                            Some(Some(m)) => {
                                loaded_row(m, robot, actuation, previous_loaded.as_ref())
                                    .map(|(eq, count)| {
                                        previous_loaded = Some(eq);
                                        RowReport {
                                            tip: FrameReport::from_isometry(&eq.tip),
                                            stability: Some(eq.stability),
                                            equilibria: Some(count),
                                        }
                                    })
                                    .map_err(|err| {
                                        Failure::numerical(format!(
                                            "{}:{line}: loaded model: {err}",
                                            table.name()
                                        ))
                                    })
                            }
                            _ => Err(Failure::numerical(format!(
                                "{}:{line}: no loaded model for this row",
                                table.name()
                            ))),
                        },
                    };
                    bar.inc(1);
                    report
                })
                .collect::<Vec<_>>()
        })
        .collect();
    bar.finish_and_clear();
    let results = results.into_iter().collect::<Result<Vec<_>, _>>()?;
    printer::print_stdout(&BatchReport { model, results }, args.output.json)
}

/// Runs `ctr shape`.
pub(crate) fn run(args: &ShapeArgs) -> Result<(), Failure> {
    let name = args.file.display().to_string();
    let text = load::read_text(&args.file, robot_file::WHAT)?;
    let (robot, actuation) = robot_file::robot_from_ron(&name, &text)?;
    let mesh_format = args
        .mesh
        .as_deref()
        .map(MeshFormat::from_path)
        .transpose()?;
    let obstacles = args.obstacles.as_deref().map(read_obstacles).transpose()?;
    let load = args.load.load(args.model)?;
    if let Some(path) = &args.actuations {
        if obstacles.is_some() {
            return Err(Failure::input(
                "--obstacles: not available with --actuations; use `ctr workspace` or one \
                 actuation at a time",
            ));
        }
        return run_batch(args, (&name, &text), &robot, load.as_ref(), path);
    }
    let samples = args.samples as usize;
    let mut report = match (args.model, &load) {
        (Model::Bending, _) => bending_report(&robot, &actuation, samples)?,
        (Model::Loaded, Some(load)) => {
            let model = loaded_model(&name, &text, &robot, &actuation, load)?;
            loaded_report(&model, &robot, &actuation, samples)?
        }
        _ => torsion_report(&robot, &actuation, samples)?,
    };
    if let Some(obstacles) = &obstacles {
        report.clearance = report_clearance(&report.frames, &robot, &actuation, obstacles);
    }
    let mut outputs = Outputs::default();
    if let Some(path) = &args.svg {
        let svg = shape_svg(&report, &format!("ctr shape: {name}"), samples);
        outputs.add(path, svg.into_bytes());
    }
    if let (Some(path), Some(format)) = (&args.mesh, mesh_format) {
        outputs.add(
            path,
            format.encode(&tubes_mesh(&report, &robot, &actuation))?,
        );
    }
    outputs.commit()?;
    printer::print_stdout(&report, args.output.json)
}
