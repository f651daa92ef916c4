//! The `Robot` methods beyond one shape: the tip-pose Jacobian
//! ([`ctr_mechanics::tip_jacobian`]), the snapping analysis
//! ([`ctr_mechanics::analyse_stability`]), inverse kinematics
//! ([`ctr_mechanics::InverseKinematics`]) and the sampled workspace
//! ([`ctr_mechanics::Workspace`]). Each returns the command's report (`microkin_report`)
//! as a dict ([`crate::report`]), from the same library call with the command's default
//! options, on any robot that says how its library errors read and what its actuator
//! offsets are ([`Analysed`]). Each takes the true actuation (commanded plus offsets) and
//! reports the actuations it finds as commanded, as the command does
//! ([`microkin_app::ctr::commanded_solutions`], [`microkin_app::ctr::commanded_cloud`]).

use ctr_mechanics::{
    Accuracy, Actuation, IkOptions, IkTarget, InverseKinematics, MechanicsError, ModelKind,
    Offsets, Options, Robot as Tubes, analyse_stability, tip_jacobian,
};
use microkin_app::ctr::{WorkspaceRequest, commanded_cloud, commanded_solutions};
use microkin_report::ctr::{
    IkReport, JacobianReport, PathReport, StabilityReport, WorkspaceReport,
};
use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::Serialize;

use crate::arrays::rows;
use crate::errors::bad_input;
use crate::report::dict;

/// A robot the analyses run on: its tubes, the Python error of a library error on it
/// (located in its file when it was read from one) and its actuator offsets.
pub(crate) trait Analysed {
    /// The tubes.
    fn tubes(&self) -> &Tubes;
    /// The Python error of `err`.
    fn error(&self, err: &MechanicsError) -> PyErr;
    /// The offsets added to every commanded actuation.
    fn offsets(&self) -> &Offsets;
}

/// `ctr jacobian --json`.
pub(crate) fn jacobian<'py>(
    py: Python<'py>,
    robot: &impl Analysed,
    actuation: &Actuation,
    model: &ModelKind,
) -> PyResult<Bound<'py, PyDict>> {
    let tubes = robot.tubes();
    let j = py
        .detach(|| {
            tip_jacobian(
                tubes,
                actuation,
                model,
                &Options::default(),
                Accuracy::Accurate,
            )
        })
        .map_err(|err| robot.error(&err))?;
    dict(py, &JacobianReport::new(model, &j), &[])
}

/// `ctr stability --json` with, when the S-curve was traced, the curve itself.
#[derive(Serialize)]
struct StabilityDict<'a> {
    #[serde(flatten)]
    report: StabilityReport<'a>,
    /// (tip angle, base rotation, S) per point.
    #[serde(skip_serializing_if = "Option::is_none")]
    curve: Option<Vec<[f64; 3]>>,
}

/// `ctr stability --json` (with `points` S-curve points for a two-tube robot: `sweep` and
/// the curve itself as `curve`, an (M, 3) array of tip angle, base rotation, S).
pub(crate) fn stability<'py>(
    py: Python<'py>,
    robot: &impl Analysed,
    actuation: &Actuation,
    points: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let tubes = robot.tubes();
    if let Some(p) = points
        && !(8..=100_000).contains(&p)
    {
        return Err(bad_input(format!(
            "sweep: expected 8 to 100000 points, got {p}"
        )));
    }
    let analysis = py
        .detach(|| analyse_stability(tubes, actuation, &Options::default(), points))
        .map_err(|err| robot.error(&err))?;
    let curve = analysis
        .curve
        .as_ref()
        .map(|curve| curve.iter().map(|p| [p.tip, p.base, p.stability]).collect());
    let report = StabilityDict {
        report: StabilityReport(&analysis),
        curve,
    };
    dict(py, &report, &[])
}

/// The targets of `ctr ik`: one (3,) position or (N, 3) positions, with optional
/// directions of the same shape (normalised by the library; zero is bad input).
pub(crate) fn ik_targets(
    target: &Bound<'_, PyAny>,
    direction: Option<&Bound<'_, PyAny>>,
) -> PyResult<(Vec<IkTarget>, bool)> {
    let single = target.extract::<Vec<f64>>().is_ok();
    let positions = rows(target, "target", Some(3))?;
    let directions = direction
        .map(|d| rows(d, "direction", Some(3)))
        .transpose()?;
    if let Some(d) = &directions
        && d.len() != positions.len()
    {
        return Err(bad_input(format!(
            "direction: expected {} rows as in target, got {}",
            positions.len(),
            d.len()
        )));
    }
    let targets = positions
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let direction = directions
                .as_ref()
                .map(|d| Vector3::new(d[k][0], d[k][1], d[k][2]));
            if let Some(d) = direction
                && !(d.iter().all(|c| c.is_finite()) && d.norm() > 0.0)
            {
                return Err(bad_input(format!(
                    "direction[{k}]: expected a finite non-zero direction, got ({}, {}, {})",
                    d.x, d.y, d.z
                )));
            }
            if !p.iter().all(|c| c.is_finite()) {
                return Err(bad_input(format!(
                    "target[{k}]: expected finite numbers (m)"
                )));
            }
            Ok(IkTarget {
                position: Vector3::new(p[0], p[1], p[2]),
                direction,
            })
        })
        .collect::<PyResult<Vec<_>>>()?;
    Ok((targets, single))
}

/// `ctr ik --json`: one target (the report of `ctr ik --target`) or a path of targets
/// followed in order (the report of `ctr ik --targets`), from the true actuation `start`;
/// the actuations found are reported as commanded.
pub(crate) fn ik<'py>(
    py: Python<'py>,
    robot: &impl Analysed,
    start: &Actuation,
    model: &ModelKind,
    (targets, single): (Vec<IkTarget>, bool),
    options: IkOptions,
) -> PyResult<Bound<'py, PyDict>> {
    let tubes = robot.tubes();
    if !(options.tolerance.is_finite() && options.tolerance > 0.0) {
        return Err(bad_input(format!(
            "tolerance: expected a finite length > 0 (m), got {}",
            options.tolerance
        )));
    }
    let solver = InverseKinematics::new(tubes, model, &Options::default(), options)
        .map_err(|err| robot.error(&err))?;
    if single {
        let solution = py
            .detach(|| solver.solve(&targets[0], start))
            .map_err(|err| robot.error(&err))?;
        let mut report = IkReport::new(model, targets[0], solution);
        commanded_solutions(robot.offsets(), [&mut report.solution]);
        return dict(py, &report, &[]);
    }
    let solutions = py
        .detach(|| solver.follow(&targets, start))
        .map_err(|err| robot.error(&err))?;
    let mut report = PathReport::new(model, &targets, solutions);
    commanded_solutions(robot.offsets(), &mut report.results);
    dict(py, &report, &[])
}

/// `ctr workspace --json` with the cloud.
#[derive(Serialize)]
struct WorkspaceDict<'a> {
    #[serde(flatten)]
    report: WorkspaceReport<'a>,
    /// Tip positions of the kept samples (m), (M, 3).
    tips: Vec<[f64; 3]>,
    /// Insertion depth of each kept sample (m), (M,).
    depths: Vec<f64>,
    /// Rotations of each kept sample (rad), (M, n).
    rotations: Vec<&'a [f64]>,
    /// Translations of each kept sample (m), (M, n).
    translations: Vec<&'a [f64]>,
}

/// `ctr workspace --json`, with the cloud: `tips` (M, 3), `depths` (M,), and the
/// commanded actuation of each kept sample, `rotations` and `translations` (M, n);
/// `actuation` is the true one whose coordinates are held where asked.
pub(crate) fn workspace<'py>(
    py: Python<'py>,
    robot: &impl Analysed,
    actuation: &Actuation,
    model: &ModelKind,
    request: &WorkspaceRequest,
) -> PyResult<Bound<'py, PyDict>> {
    let tubes = robot.tubes();
    let workspace = request
        .workspace(tubes, actuation, model)
        .map_err(|err| robot.error(&err))?;
    let mut summary = py
        .detach(|| workspace.compute(request.samples, request.resolution, &|| {}))
        .map_err(|err| robot.error(&err))?;
    commanded_cloud(robot.offsets(), &mut summary.cloud);
    let cloud = &summary.cloud;
    let report = WorkspaceDict {
        report: WorkspaceReport::new(
            request.sequence(),
            model,
            &summary,
            workspace.space().dimension(),
        ),
        tips: cloud.iter().map(|s| s.tip.coords.into()).collect(),
        depths: cloud.iter().map(|s| s.depth).collect(),
        rotations: cloud.iter().map(|s| s.actuation.rotations()).collect(),
        translations: cloud.iter().map(|s| s.actuation.translations()).collect(),
    };
    let d = dict(py, &report, &[])?;
    // Where the voxel size came from names the command's flag: not a Python value.
    d.del_item("resolution")?;
    Ok(d)
}
