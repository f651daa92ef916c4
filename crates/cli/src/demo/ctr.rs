//! The demo's concentric-tube robots: arcs with a tube mesh, the bending and torsion
//! shapes with a mesh, the S-curve of a snapping pair, inverse kinematics to a point and
//! along a line, the workspace with an obstacle, the loaded shape and a design.

use ctr_kinematics::MeshFormat;
use ctr_mechanics::{Actuation, IkOptions, IkTarget, Load, ModelKind, bending_tip};
use microkin_report::ctr::{ShapeReport, StabilityReport};
use nalgebra::{Isometry3, Vector3};

use super::Demo;
use crate::ctr;
use crate::fixtures::{self, CTR_THREE_TUBE, CTR_TWO_TUBE};
use crate::printer::vec3;
use microkin_app::Failure;

/// A frame's origin in millimetres: `(x, y, z)`.
fn millimetres(frame: &Isometry3<f64>) -> String {
    vec3(&(frame.translation.vector * 1e3).into(), 5)
}

/// `ctr arcs` on three arcs, with a 1 mm tube of 0.6 mm bore swept along the backbone.
pub(super) fn arcs(demo: &mut Demo) -> Result<(), Failure> {
    let fixture = fixtures::ARCS_THREE;
    let chain = microkin_app::ctr::arcs_from_ron(fixture.name, fixture.text)?;
    let (report, samples) = microkin_app::ctr::evaluate(&chain, 40);
    let mesh = microkin_app::ctr::tube_mesh(&samples, 0.5e-3, 0.3e-3);
    demo.lines.push(format!(
        "ctr arcs     {}: {} arcs, tip at {} mm; tube mesh of {} triangles",
        fixture.name,
        chain.len(),
        millimetres(&chain.tip()),
        mesh.triangles.len()
    ));
    let svg = report.svg(&format!("ctr arcs: {}", fixture.name));
    demo.write("ctr-arcs.svg", svg.as_bytes())?;
    demo.write(
        "ctr-arcs.obj",
        &microkin_app::ctr::encode(&mesh, MeshFormat::Obj)?,
    )
}

/// `ctr shape` with the bending and the torsion model (and a mesh), and `ctr stability
/// --sweep` of a pair that snaps.
pub(super) fn shapes_and_stability(demo: &mut Demo) -> Result<(), Failure> {
    for (fixture, model, file) in [
        (CTR_TWO_TUBE, ModelKind::Bending, "ctr-shape-bending.svg"),
        (CTR_THREE_TUBE, ModelKind::Torsion, "ctr-shape-torsion.svg"),
    ] {
        let input = microkin_app::ctr::RobotInput::parse(fixture.name, fixture.text)?;
        let shape = ctr::solve_shape(&input, &model, 30)?;
        let report = ShapeReport::new(&shape, None);
        demo.lines.push(format!(
            "ctr shape    {}: {}",
            fixture.name,
            report.summary()
        ));
        let title = format!("ctr shape: {}", fixture.name);
        demo.write(file, report.svg(&title).as_bytes())?;
        if model == ModelKind::Torsion {
            let mesh = shape.tube_mesh(&input.robot, microkin_app::ctr::RADIAL_SEGMENTS);
            let obj = microkin_app::ctr::encode(&mesh, MeshFormat::Obj)?;
            demo.write("ctr-shape-torsion.obj", &obj)?;
            let scene = microkin_scene::shape_scene(&input.robot, &shape, None);
            demo.write_scene("ctr-shape-torsion", &title, scene)?;
        }
    }
    let fixture = fixtures::CTR_SNAPPING;
    let input = microkin_app::ctr::RobotInput::parse(fixture.name, fixture.text)?;
    let analysis = ctr::analyse_stability(&input, Some(360))?;
    let report = StabilityReport(&analysis);
    let title = format!("ctr stability: {}", fixture.name);
    if let Some(svg) = report.sweep_svg(&input.actuation, &title) {
        demo.write("ctr-stability-sweep.svg", svg.as_bytes())?;
    }
    if let Some(curve) = &analysis.curve {
        let options = ctr_mechanics::Options::default();
        let scene =
            microkin_scene::stability_scene(&input.robot, &input.actuation, curve, &options);
        demo.write_scene("ctr-stability-sweep", &title, scene)?;
    }
    let line = format!("ctr stability {}: {}", fixture.name, report.summary());
    demo.lines.push(line);
    Ok(())
}

/// `ctr ik` to the tip of another actuation (bending and torsion models), and `ctr ik
/// --targets` along a straight line of 5 targets 2 mm apart.
pub(super) fn ik(demo: &mut Demo) -> Result<(), Failure> {
    let fixture = CTR_THREE_TUBE;
    let input = microkin_app::ctr::RobotInput::parse(fixture.name, fixture.text)?;
    let goal = Actuation::new(&[0.5, -1.0, 2.5], &[-0.04, -0.06, -0.1])
        .map_err(|err| input.failure(&err))?;
    let position = bending_tip(&input.robot, &goal).translation.vector;
    let target = IkTarget {
        position,
        direction: None,
    };
    for model in [ModelKind::Bending, ModelKind::Torsion] {
        let report =
            microkin_app::ctr::solve_one(&input, &model, IkOptions::default(), &target, None)?;
        demo.lines.push(format!(
            "ctr ik       {}: {} model, {}",
            fixture.name,
            model.description(),
            report.solution.summary()
        ));
    }
    let targets: Vec<IkTarget> = (0..5)
        .map(|k| IkTarget {
            position: position + Vector3::new(0.002 * f64::from(k), 0.0, 0.0),
            direction: None,
        })
        .collect();
    let bending = ModelKind::Bending;
    let path = microkin_app::ctr::follow(&input, &bending, IkOptions::default(), &targets, None)?;
    demo.lines.push(format!(
        "ctr ik --targets {}: {}/{} targets of a 8 mm line reached (bending-only)",
        fixture.name,
        path.reached,
        targets.len()
    ));
    Ok(())
}

/// `ctr workspace` of 8192 Sobol samples with an obstacle.
pub(super) fn workspace(demo: &mut Demo) -> Result<(), Failure> {
    let (robot, obstacle) = (CTR_TWO_TUBE, fixtures::CTR_OBSTACLE);
    let (line, svg, ply) = ctr::workspace_demo(
        (robot.name, robot.text),
        (obstacle.name, obstacle.text),
        8192,
    )?;
    demo.lines.push(line);
    demo.write("ctr-workspace.svg", svg.as_bytes())?;
    demo.write("ctr-workspace.ply", ply.as_bytes())
}

/// `ctr shape --model loaded` under a tip force and gravity.
pub(super) fn loaded(demo: &mut Demo) -> Result<(), Failure> {
    let fixture = fixtures::CTR_LOADED;
    let input = microkin_app::ctr::RobotInput::parse(fixture.name, fixture.text)?;
    let load = Load {
        tip_force: Vector3::new(0.05, 0.0, 0.0),
        gravity: Vector3::new(0.0, -9.81, 0.0),
        ..Load::default()
    };
    let shape = ctr::solve_shape(&input, &ModelKind::Loaded(load), 30)?;
    demo.lines.push(format!(
        "ctr shape    {}: loaded model (tip force 0.05 N along x, gravity along −y), tip at \
         {} mm",
        fixture.name,
        millimetres(&shape.tip),
    ));
    let title = format!("ctr shape --model loaded: {}", fixture.name);
    let svg = ShapeReport::new(&shape, None).svg(&title);
    demo.write("ctr-shape-loaded.svg", svg.as_bytes())
}

/// `ctr design` of the bundled two-tube task with a small budget.
pub(super) fn design(demo: &mut Demo) -> Result<(), Failure> {
    let (line, svg) = microkin_app::ctr::design_demo(
        fixtures::CTR_DESIGN_TWO_TUBE.name,
        fixtures::CTR_DESIGN_TWO_TUBE.text,
    )?;
    demo.lines.push(line);
    demo.write("ctr-design.svg", svg.as_bytes())
}
