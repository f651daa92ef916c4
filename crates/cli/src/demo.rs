//! `microkin demo [--out DIR]`: runs every capability on the bundled fixtures, prints a
//! short summary and writes the plots and meshes into DIR (default `microkin-demo/`).

use std::path::{Path, PathBuf};

use clap::Args;

use crate::failure::Failure;
use crate::fixtures;
use crate::outputs::Outputs;
use crate::{ctr, fit, printer::num};

/// Arguments of `demo`.
#[derive(Debug, Args)]
pub(crate) struct DemoArgs {
    /// Folder for the plots and meshes (created if missing).
    #[arg(long, default_value = "microkin-demo")]
    pub(crate) out: PathBuf,
}

/// What the demo has done so far: summary lines and files to write (all at the end).
struct Demo {
    dir: PathBuf,
    lines: Vec<String>,
    files: Vec<PathBuf>,
    outputs: Outputs,
}

impl Demo {
    fn write(&mut self, name: &str, contents: &[u8]) -> Result<(), Failure> {
        let path = self.dir.join(name);
        self.outputs.add(&path, contents.to_vec());
        self.files.push(path);
        Ok(())
    }
}

/// Runs the demo.
pub(crate) fn run(args: DemoArgs) -> Result<(), Failure> {
    let mut demo = Demo {
        dir: args.out.clone(),
        lines: Vec::new(),
        files: Vec::new(),
        outputs: Outputs::default(),
    };
    arcs(&mut demo)?;
    ctr_mechanics(&mut demo)?;
    ctr_ik(&mut demo)?;
    ctr_workspace(&mut demo)?;
    ctr_loaded(&mut demo)?;
    ctr_design(&mut demo)?;
    fits(&mut demo)?;
    fit_image(&mut demo)?;
    hexapod(&mut demo)?;
    hexapod_motion(&mut demo)?;
    hexapod_calibration(&mut demo)?;
    std::fs::create_dir_all(&args.out).map_err(|err| {
        Failure::input(format!(
            "{}: cannot create the demo folder: {err}",
            args.out.display()
        ))
    })?;
    std::mem::take(&mut demo.outputs).commit()?;
    println!("microkin demo: every model on the bundled fixtures\n");
    for line in &demo.lines {
        println!("  {line}");
    }
    println!(
        "\nwrote {} files into {}:",
        demo.files.len(),
        display(&demo.dir)
    );
    for file in &demo.files {
        println!("  {}", display(file));
    }
    Ok(())
}

fn display(path: &Path) -> String {
    path.display().to_string()
}

fn arcs(demo: &mut Demo) -> Result<(), Failure> {
    let fixture = fixtures::ARCS_THREE;
    let chain = ctr::arcs_from_ron(fixture.name, fixture.text)?;
    let evaluation = ctr::evaluate_arcs(&chain, 40, &format!("ctr arcs: {}", fixture.name));
    let tip = chain.tip().translation.vector;
    // A 1 mm rod with a 0.6 mm bore, swept along the backbone.
    let mesh = ctr::tube_mesh(&evaluation.samples, 0.5e-3, 0.3e-3);
    demo.lines.push(format!(
        "ctr arcs     {}: {} arcs, tip at ({}, {}, {}) mm; tube mesh of {} triangles",
        fixture.name,
        chain.len(),
        num(tip.x * 1e3, 5),
        num(tip.y * 1e3, 5),
        num(tip.z * 1e3, 5),
        mesh.triangles.len()
    ));
    demo.write("ctr-arcs.svg", evaluation.svg.as_bytes())?;
    demo.write("ctr-arcs.obj", &ctr::MeshFormat::Obj.encode(&mesh)?)
}

fn ctr_ik(demo: &mut Demo) -> Result<(), Failure> {
    use ctr_mechanics::{Actuation, IkOptions, IkTarget, ModelKind, bending_tip};
    let fixture = fixtures::CTR_THREE_TUBE;
    let input = ctr::RobotInput::parse(fixture.name, fixture.text)?;
    // A reachable target: the tip of another actuation (bending-only model).
    let goal = Actuation::new(&[0.5, -1.0, 2.5], &[-0.04, -0.06, -0.1])
        .map_err(|err| input.failure(&err))?;
    let position = bending_tip(&input.robot, &goal).translation.vector;
    let target = IkTarget {
        position,
        direction: None,
    };
    for model in [ModelKind::Bending, ModelKind::Torsion] {
        let report = ctr::ik_solve(&input, &model, IkOptions::default(), &target, None)?;
        demo.lines.push(format!(
            "ctr ik       {}: {} model, {}",
            fixture.name,
            model.description(),
            report.solution.summary()
        ));
    }
    // A short straight path of 5 targets, 2 mm apart, warm-started row to row.
    let targets: Vec<IkTarget> = (0..5)
        .map(|k| IkTarget {
            position: position + nalgebra::Vector3::new(0.002 * f64::from(k), 0.0, 0.0),
            direction: None,
        })
        .collect();
    let path = ctr::ik_follow(
        &input,
        &ModelKind::Bending,
        IkOptions::default(),
        &targets,
        None,
    )?;
    demo.lines.push(format!(
        "ctr ik --targets {}: {}/{} targets of a 8 mm line reached (bending-only)",
        fixture.name,
        path.reached,
        targets.len()
    ));
    Ok(())
}

fn fits(demo: &mut Demo) -> Result<(), Failure> {
    // 20 clicks in an image at 0.1 mm per pixel, two of them bad.
    let fixture = fixtures::ARC_POINTS;
    let scale = fit::ScaleArgs {
        scale: Some(0.1),
        reference: None,
        flip_y: true,
    };
    let circle = fit::fit_circle_text(
        fixture.name,
        fixture.text,
        geometry_fit::Method::Geometric,
        &scale,
        true,
    )?;
    demo.lines.push(format!(
        "fit circle   {}: {}",
        fixture.name,
        circle.summary()
    ));
    demo.write("fit-circle.svg", circle.svg.as_bytes())?;
    let fixture = fixtures::TUBE_POINTS;
    let unscaled = fit::ScaleArgs {
        scale: None,
        reference: None,
        flip_y: false,
    };
    let (report, svg, _) = fit::fit_arcs_text(
        fixture.name,
        fixture.text,
        fit::ArcsRequest::auto(),
        &unscaled,
    )?;
    demo.lines.push(format!(
        "fit arcs     {}: {}",
        fixture.name,
        report.summary()
    ));
    demo.write("fit-arcs.svg", svg.as_bytes())
}

fn fit_image(demo: &mut Demo) -> Result<(), Failure> {
    let (summary, svg) = fit::fit_image_demo()?;
    demo.lines
        .push(format!("fit image    synthetic tube: {summary}"));
    demo.write("fit-image.svg", svg.as_bytes())
}

fn hexapod(demo: &mut Demo) -> Result<(), Failure> {
    use hexapod_model::{AssemblyOptions, Pose, SymmetricLayout, WorkspaceOptions};
    let fixture = fixtures::HEXAPOD_H811;
    let h811 = crate::hexapod::geometry_from_ron(fixture.name, fixture.text)?;
    let numerical = |err: hexapod_model::ModelError| Failure::numerical(err.to_string());
    let pose = Pose::new(5.0, -3.0, 2.0, 4.0, -2.0, 10.0);
    let q = h811.readings(&pose.to_isometry());
    let back = h811
        .forward(&q, &h811.home().to_isometry())
        .map_err(numerical)?;
    demo.lines.push(format!(
        "hexapod ik/fk {}: pose {:?} -> q1 = {} -> pose again in {} Newton iterations (error {})",
        fixture.name,
        pose.to_array(),
        num(q[0], 8),
        back.iterations,
        num(h811.pose_distance(&back.pose, &pose.to_isometry()), 2)
    ));
    let start = std::time::Instant::now();
    let modes = h811.assembly_modes(&[2.0, 1.0, 0.5, -1.0, 0.0, 1.0], AssemblyOptions::default());
    demo.lines.push(format!(
        "hexapod fk --all {}: {} assembly modes in {} s",
        fixture.name,
        modes.len(),
        num(start.elapsed().as_secs_f64(), 3)
    ));
    let bora_fixture = fixtures::HEXAPOD_BORA;
    let bora = crate::hexapod::geometry_from_ron(bora_fixture.name, bora_fixture.text)?;
    let options = WorkspaceOptions {
        orientation: bora.home().to_isometry().rotation,
        angular_step: 4.0,
        leg_diameter: Some(8.0),
        load: None,
    };
    let ws = bora.workspace(&options).map_err(numerical)?;
    demo.lines.push(format!(
        "hexapod workspace {}: volume {} mm³, x [{}, {}] mm (legs 8 mm thick)",
        bora_fixture.name,
        num(ws.volume, 5),
        num(ws.extent[0][0], 4),
        num(ws.extent[0][1], 4)
    ));
    let svg = crate::hexapod::workspace_svg(
        &bora,
        &ws,
        &format!("hexapod workspace: {}", bora_fixture.name),
    );
    demo.write("hexapod-workspace.svg", svg.as_bytes())?;
    let layout = SymmetricLayout::bora_like().build().map_err(numerical)?;
    demo.write(
        "hexapod-bora-layout.ron",
        crate::hexapod::geometry_to_ron(&layout)?.as_bytes(),
    )
}

fn hexapod_motion(demo: &mut Demo) -> Result<(), Failure> {
    use crate::hexapod::{FrameArg, FrameArgs, plan_move};
    use hexapod_model::{Frame, MotionLimits, Pose};
    let fixture = fixtures::HEXAPOD_BORA_CONTROLLER;
    let bora = crate::hexapod::geometry_from_ron(fixture.name, fixture.text)?;
    let frame = FrameArgs {
        frame: FrameArg::User,
    };
    let path = bora.straight_move(
        Frame::User,
        &Pose::new(-5.0, 0.0, 0.0, 0.0, 0.0, 0.0).to_isometry(),
        &Pose::new(3.0, 6.0, 2.0, 0.0, 4.0, 5.0).to_isometry(),
    );
    let limits = MotionLimits {
        speed: 5.0,
        angular_speed: 2.0,
        acceleration: Some(20.0),
        angular_acceleration: Some(10.0),
    };
    let title = format!("hexapod move: {}", fixture.name);
    let planned = plan_move(
        &bora,
        &frame,
        &path,
        bora.leg_diameter(),
        Some((limits, None)),
        &title,
    )?;
    let report = &planned.report;
    demo.lines.push(format!(
        "hexapod move {}: (-5,0,0,0,0,0) -> (3,6,2,0,4,5) in the user frame, {} ({} limit \
         evaluations), {} s at 5 mm/s and 2°/s",
        fixture.name,
        if report.is_valid() {
            "valid"
        } else {
            "refused"
        },
        report.limit_evaluations(),
        num(report.duration_or_zero(), 4)
    ));
    if let Some(svg) = &planned.svg {
        demo.write("hexapod-move.svg", svg.as_bytes())?;
    }
    Ok(())
}

fn hexapod_calibration(demo: &mut Demo) -> Result<(), Failure> {
    use crate::hexapod::{
        ModelArg, ResidualArg, calibrate_files, calibrated_geometry, residual_svg,
    };
    let geometry_fixture = fixtures::HEXAPOD_CALIB_NOMINAL;
    let meas_fixture = fixtures::HEXAPOD_CALIB_MEASUREMENTS;
    let nominal = crate::hexapod::geometry_from_ron(geometry_fixture.name, geometry_fixture.text)?;
    let table = crate::load::CsvTable::parse(
        meas_fixture.name,
        meas_fixture.text,
        "calibration measurements",
    )?;
    let measurements = crate::hexapod::measurements_from_table(&table)?;
    let (cal, _) = calibrate_files(
        &nominal,
        &measurements,
        std::path::Path::new(meas_fixture.name),
        true,
        ResidualArg::Explicit,
        ModelArg::Auto,
    )?;
    let flagged: Vec<String> = cal
        .legs
        .iter()
        .enumerate()
        .flat_map(|(i, l)| {
            l.outlier_poses()
                .into_iter()
                .map(move |k| format!("pose {k} leg {}", i + 1))
        })
        .collect();
    demo.lines.push(format!(
        "hexapod calibrate --robust {}: RMS residual {} mm -> {} µm, flagged: {}",
        meas_fixture.name,
        num(cal.rms_before, 4),
        num(cal.rms_after * 1e3, 3),
        if flagged.is_empty() {
            "none".to_string()
        } else {
            flagged.join(", ")
        }
    ));
    let svg = residual_svg(
        &cal,
        &measurements,
        &format!("hexapod calibration: {}", meas_fixture.name),
    );
    demo.write("hexapod-calibration.svg", svg.as_bytes())?;
    let calibrated = calibrated_geometry(&nominal, &cal)?;
    demo.write(
        "hexapod-calibrated.ron",
        crate::hexapod::geometry_to_ron(&calibrated)?.as_bytes(),
    )
}

fn ctr_workspace(demo: &mut Demo) -> Result<(), Failure> {
    let (robot, obstacle) = (fixtures::CTR_TWO_TUBE, fixtures::CTR_OBSTACLE);
    let (line, svg, ply) = ctr::workspace_demo(
        (robot.name, robot.text),
        (obstacle.name, obstacle.text),
        8192,
    )?;
    demo.lines.push(line);
    demo.write("ctr-workspace.svg", svg.as_bytes())?;
    demo.write("ctr-workspace.ply", ply.as_bytes())
}

fn ctr_design(demo: &mut Demo) -> Result<(), Failure> {
    let (line, svg) = ctr::design_demo(&fixtures::CTR_DESIGN_TWO_TUBE)?;
    demo.lines.push(line);
    demo.write("ctr-design.svg", svg.as_bytes())
}

fn ctr_loaded(demo: &mut Demo) -> Result<(), Failure> {
    let fixture = fixtures::CTR_LOADED;
    let input = ctr::RobotInput::parse(fixture.name, fixture.text)?;
    let load = ctr_mechanics::Load {
        tip_force: nalgebra::Vector3::new(0.05, 0.0, 0.0),
        gravity: nalgebra::Vector3::new(0.0, -9.81, 0.0),
        ..ctr_mechanics::Load::default()
    };
    let (shape, report) = shape(&input, &ctr_mechanics::ModelKind::Loaded(load))?;
    let tip = report.tip.position;
    demo.lines.push(format!(
        "ctr shape    {}: loaded model (tip force 0.05 N along x, gravity along −y), tip at \
         ({}, {}, {}) mm",
        fixture.name,
        num(tip[0] * 1e3, 5),
        num(tip[1] * 1e3, 5),
        num(tip[2] * 1e3, 5),
    ));
    let title = format!("ctr shape --model loaded: {}", fixture.name);
    demo.write(
        "ctr-shape-loaded.svg",
        ctr::shape_svg(&shape, &report, &title).as_bytes(),
    )
}

/// The shape of `input` with `model` at 30 backbone points per section, and its report.
fn shape(
    input: &ctr::RobotInput,
    model: &ctr_mechanics::ModelKind,
) -> Result<(ctr_mechanics::Shape, ctr::ShapeReport), Failure> {
    let options = ctr_mechanics::Options {
        backbone_samples: 30,
        ..ctr_mechanics::Options::default()
    };
    let shape = ctr_mechanics::solve_shape(&input.robot, &input.actuation, model, &options)
        .map_err(|err| input.failure(&err))?;
    let report = ctr::ShapeReport::new(&shape, None);
    Ok((shape, report))
}

fn ctr_mechanics(demo: &mut Demo) -> Result<(), Failure> {
    use ctr_mechanics::ModelKind;
    for (fixture, model, file) in [
        (
            fixtures::CTR_TWO_TUBE,
            ModelKind::Bending,
            "ctr-shape-bending.svg",
        ),
        (
            fixtures::CTR_THREE_TUBE,
            ModelKind::Torsion,
            "ctr-shape-torsion.svg",
        ),
    ] {
        let input = ctr::RobotInput::parse(fixture.name, fixture.text)?;
        let (shape, report) = shape(&input, &model)?;
        let tip = report.tip.position;
        demo.lines.push(format!(
            "ctr shape    {}: {} model, tip at ({}, {}, {}) mm{}",
            fixture.name,
            model.description(),
            num(tip[0] * 1e3, 5),
            num(tip[1] * 1e3, 5),
            num(tip[2] * 1e3, 5),
            report
                .stability
                .map_or_else(String::new, |s| format!(", S = {}", num(s, 4)))
        ));
        let title = format!("ctr shape: {}", fixture.name);
        demo.write(file, ctr::shape_svg(&shape, &report, &title).as_bytes())?;
        if model == ModelKind::Torsion {
            let mesh = shape.tube_mesh(&input.robot, ctr::RADIAL_SEGMENTS);
            demo.write(
                "ctr-shape-torsion.obj",
                &ctr::MeshFormat::Obj.encode(&mesh)?,
            )?;
        }
    }
    let fixture = fixtures::CTR_SNAPPING;
    let input = ctr::RobotInput::parse(fixture.name, fixture.text)?;
    let options = ctr_mechanics::Options::default();
    let analysis =
        ctr_mechanics::analyse_stability(&input.robot, &input.actuation, &options, Some(360))
            .map_err(|err| input.failure(&err))?;
    let report = ctr::StabilityReport::new(&analysis);
    if let Some(curve) = &analysis.curve {
        let title = format!("ctr stability: {}", fixture.name);
        let svg = ctr::sweep_svg(curve, &report, &input.actuation, &title);
        demo.write("ctr-stability-sweep.svg", svg.as_bytes())?;
    }
    demo.lines.push(format!(
        "ctr stability {}: snap-free {}, {} equilibria at its rotations",
        fixture.name,
        if analysis.snap_free {
            "yes"
        } else {
            "no (the S-curve folds)"
        },
        analysis.equilibria
    ));
    Ok(())
}
