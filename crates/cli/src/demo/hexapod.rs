//! The demo's hexapods: inverse and forward kinematics with every assembly mode of the
//! H-811, the BORA's workspace and a symmetric layout, a validated move in the user frame,
//! and a robust calibration from measured poses.

use super::Demo;
use crate::fixtures;
use crate::printer::num;
use microkin_app::Failure;

/// `hexapod ik`, `fk`, `fk --all` and `workspace`, and a symmetric BORA-like layout.
pub(super) fn kinematics(demo: &mut Demo) -> Result<(), Failure> {
    use hexapod_model::{AssemblyOptions, Pose, SymmetricLayout, WorkspaceOptions};
    let fixture = fixtures::HEXAPOD_H811;
    let h811 = microkin_app::hexapod::geometry_from_ron(fixture.name, fixture.text)?;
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
    let bora = microkin_app::hexapod::geometry_from_ron(bora_fixture.name, bora_fixture.text)?;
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
    let svg = microkin_report::hexapod::workspace_svg(
        &bora,
        &ws,
        &format!("hexapod workspace: {}", bora_fixture.name),
    );
    demo.write("hexapod-workspace.svg", svg.as_bytes())?;
    let layout = SymmetricLayout::bora_like().build().map_err(numerical)?;
    demo.write(
        "hexapod-bora-layout.ron",
        microkin_app::hexapod::geometry_to_ron(&layout)?.as_bytes(),
    )
}

/// `hexapod move` of the BORA in its user frame.
pub(super) fn motion(demo: &mut Demo) -> Result<(), Failure> {
    use crate::hexapod::{FrameArg, FrameArgs, plan_move};
    use hexapod_model::{Frame, MotionLimits, Pose};
    let fixture = fixtures::HEXAPOD_BORA_CONTROLLER;
    let bora = microkin_app::hexapod::geometry_from_ron(fixture.name, fixture.text)?;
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

/// `hexapod calibrate --robust` on the bundled measurements.
pub(super) fn calibration(demo: &mut Demo) -> Result<(), Failure> {
    use hexapod_calib::{LegModel, ResidualKind};
    use microkin_app::hexapod::{calibrate_files, calibrated_geometry};
    use microkin_report::hexapod::residual_svg;
    let geometry_fixture = fixtures::HEXAPOD_CALIB_NOMINAL;
    let meas_fixture = fixtures::HEXAPOD_CALIB_MEASUREMENTS;
    let nominal =
        microkin_app::hexapod::geometry_from_ron(geometry_fixture.name, geometry_fixture.text)?;
    let table = microkin_app::load::CsvTable::parse(
        meas_fixture.name,
        meas_fixture.text,
        "calibration measurements",
    )?;
    let measurements = microkin_app::hexapod::measurements_from_table(&table)?;
    let (cal, _) = calibrate_files(
        &nominal,
        &measurements,
        std::path::Path::new(meas_fixture.name),
        true,
        ResidualKind::Explicit,
        LegModel::Auto,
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
        microkin_app::hexapod::geometry_to_ron(&calibrated)?.as_bytes(),
    )
}
