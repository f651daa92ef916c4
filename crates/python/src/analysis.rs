//! The `Robot` methods beyond one shape: the tip-pose Jacobian
//! ([`ctr_mechanics::tip_jacobian`]), the snapping analysis
//! ([`ctr_mechanics::analyse_stability`]), inverse kinematics
//! ([`ctr_mechanics::InverseKinematics`]) and the sampled workspace
//! ([`ctr_mechanics::Workspace`]). Each returns a dict with the keys of the command's
//! `--json` output (arrays as NumPy arrays), from the same library call with the
//! command's default options.

use ctr_mechanics::{
    Accuracy, Actuation, ActuationSpace, IkOptions, IkSolution, IkTarget, InverseKinematics,
    ModelKind, Options, PointSequence, Sequence, Workspace, analyse_stability, tip_jacobian,
};
use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{array1, array2, rows};
use crate::errors::bad_input;
use crate::robot::Robot;
use crate::shape::frame_dict;

/// Row-major values of a list of rows.
fn rows_flat(rows: &[Vec<f64>]) -> Vec<f64> {
    rows.iter().flatten().copied().collect()
}

/// `ctr jacobian --json`.
pub(crate) fn jacobian<'py>(
    py: Python<'py>,
    robot: &Robot,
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
    let n = tubes.len();
    let d = PyDict::new(py);
    d.set_item("model", model.name())?;
    d.set_item("tip", frame_dict(py, &j.jacobian.tip)?)?;
    d.set_item(
        "jacobian",
        array2(py, 6, 2 * n, rows_flat(&j.jacobian.actuation_rows()))?,
    )?;
    d.set_item(
        "precurvature_jacobian",
        array2(py, 6, n, rows_flat(&j.jacobian.precurvature_rows()))?,
    )?;
    d.set_item("singular_values", array1(py, j.singular_values.clone()))?;
    d.set_item("condition_number", j.condition_number)?;
    d.set_item("scale_length", j.scale_length)?;
    if let Some(s) = j.stability {
        d.set_item("stability", s)?;
    }
    if let Some(e) = j.error_estimate {
        d.set_item("error_estimate", e)?;
    }
    Ok(d)
}

/// `ctr stability --json` (with `points` S-curve points for a two-tube robot: `sweep` and
/// the curve itself as `curve`, an (M, 3) array of tip angle, base rotation, S).
pub(crate) fn stability<'py>(
    py: Python<'py>,
    robot: &Robot,
    actuation: &Actuation,
    points: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    if let Some(p) = points
        && !(8..=100_000).contains(&p)
    {
        return Err(bad_input(format!(
            "sweep: expected 8 to 100000 points, got {p}"
        )));
    }
    let tubes = robot.tubes();
    let analysis = py
        .detach(|| analyse_stability(tubes, actuation, &Options::default(), points))
        .map_err(|err| robot.error(&err))?;
    let d = PyDict::new(py);
    d.set_item("snap_free", analysis.snap_free)?;
    let pairs = analysis
        .pairs
        .iter()
        .map(|p| {
            let pair = PyDict::new(py);
            pair.set_item("tubes", p.tubes.to_vec())?;
            pair.set_item("lambda", p.lambda)?;
            pair.set_item("lambda_critical", p.lambda_critical)?;
            pair.set_item("overlap", p.overlap)?;
            pair.set_item("transmission", p.transmission)?;
            pair.set_item("coupling", p.coupling)?;
            pair.set_item("snap_free", p.snap_free())?;
            Ok(pair)
        })
        .collect::<PyResult<Vec<_>>>()?;
    d.set_item("pairs", pairs)?;
    d.set_item("stability", analysis.stability)?;
    d.set_item("equilibria", analysis.equilibria)?;
    if let (Some(curve), Some(fold), Some(min)) =
        (&analysis.curve, analysis.fold(), analysis.min_stability())
    {
        let sweep = PyDict::new(py);
        sweep.set_item("points", curve.len())?;
        sweep.set_item("fold", fold)?;
        sweep.set_item("min_stability", min)?;
        d.set_item("sweep", sweep)?;
        let values = curve
            .iter()
            .flat_map(|p| [p.tip, p.base, p.stability])
            .collect();
        d.set_item("curve", array2(py, curve.len(), 3, values)?)?;
    }
    Ok(d)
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

fn solution_dict<'py>(
    py: Python<'py>,
    target: &IkTarget,
    solution: &IkSolution,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item(
        "target",
        array1(py, target.position.iter().copied().collect()),
    )?;
    if let Some(dir) = target.direction {
        d.set_item(
            "direction",
            array1(py, dir.normalize().iter().copied().collect()),
        )?;
    }
    d.set_item(
        "rotations",
        array1(py, solution.actuation.rotations().to_vec()),
    )?;
    d.set_item(
        "translations",
        array1(py, solution.actuation.translations().to_vec()),
    )?;
    d.set_item("tip", frame_dict(py, &solution.tip)?)?;
    d.set_item("residual", solution.residual)?;
    if let Some(e) = solution.direction_error {
        d.set_item("direction_error", e)?;
    }
    d.set_item("reached", solution.reached)?;
    d.set_item("iterations", solution.iterations)?;
    d.set_item("starts", solution.starts)?;
    if let Some(s) = solution.stability() {
        d.set_item("stability", s)?;
    }
    Ok(d)
}

/// `ctr ik --json`: one target (a dict with `model` and the solution's keys) or a path of
/// targets followed in order (a dict with `model`, `results` and `reached`).
pub(crate) fn ik<'py>(
    py: Python<'py>,
    robot: &Robot,
    start: &Actuation,
    model: &ModelKind,
    (targets, single): (Vec<IkTarget>, bool),
    options: IkOptions,
) -> PyResult<Bound<'py, PyDict>> {
    if !(options.tolerance.is_finite() && options.tolerance > 0.0) {
        return Err(bad_input(format!(
            "tolerance: expected a finite length > 0 (m), got {}",
            options.tolerance
        )));
    }
    let solver = InverseKinematics::new(robot.tubes(), model, &Options::default(), options)
        .map_err(|err| robot.error(&err))?;
    let d = if single {
        let solution = py
            .detach(|| solver.solve(&targets[0], start))
            .map_err(|err| robot.error(&err))?;
        let d = solution_dict(py, &targets[0], &solution)?;
        d.set_item("model", model.name())?;
        d
    } else {
        let solutions = py
            .detach(|| solver.follow(&targets, start))
            .map_err(|err| robot.error(&err))?;
        let d = PyDict::new(py);
        d.set_item("model", model.name())?;
        let results = targets
            .iter()
            .zip(&solutions)
            .map(|(t, s)| solution_dict(py, t, s))
            .collect::<PyResult<Vec<_>>>()?;
        d.set_item("results", results)?;
        d.set_item("reached", solutions.iter().filter(|s| s.reached).count())?;
        d
    };
    Ok(d)
}

/// The settings of a workspace run.
pub(crate) struct WorkspaceSettings<'a> {
    pub(crate) samples: u64,
    pub(crate) sampler: &'a str,
    pub(crate) seed: u64,
    pub(crate) resolution: Option<f64>,
    pub(crate) fixed_rotations: bool,
    pub(crate) fixed_translations: bool,
}

/// `ctr workspace --json`, with the cloud: `tips` (M, 3), `depths` (M,), and the
/// actuation of each kept sample, `rotations` and `translations` (M, n).
pub(crate) fn workspace<'py>(
    py: Python<'py>,
    robot: &Robot,
    actuation: &Actuation,
    model: &ModelKind,
    settings: &WorkspaceSettings<'_>,
) -> PyResult<Bound<'py, PyDict>> {
    if !(1..=10_000_000).contains(&settings.samples) {
        return Err(bad_input(format!(
            "samples: expected 1 to 10000000, got {}",
            settings.samples
        )));
    }
    if let Some(r) = settings.resolution
        && !(r > 0.0 && r.is_finite())
    {
        return Err(bad_input(format!(
            "resolution: expected a voxel edge > 0 (m), got {r}"
        )));
    }
    let sequence = match settings.sampler {
        "sobol" => Sequence::Sobol,
        "halton" => Sequence::Halton,
        "random" => Sequence::Random {
            seed: settings.seed,
        },
        other => {
            return Err(bad_input(format!(
                "sampler: expected \"sobol\", \"halton\" or \"random\", got {other:?}"
            )));
        }
    };
    let tubes = robot.tubes();
    let mut space = ActuationSpace::new(tubes).map_err(|err| robot.error(&err))?;
    if settings.fixed_rotations {
        space = space.with_fixed_rotations(actuation);
    }
    if settings.fixed_translations {
        space = space.with_fixed_translations(actuation);
    }
    let dimension = space.dimension();
    let options = Options {
        backbone_samples: 10,
        ..Options::default()
    };
    let workspace = Workspace::new(
        tubes,
        space,
        PointSequence::new(sequence, dimension),
        model,
        &options,
    );
    let summary = py
        .detach(|| workspace.compute(settings.samples, settings.resolution, &|| {}))
        .map_err(|err| robot.error(&err))?;
    let d = PyDict::new(py);
    d.set_item("model", model.name())?;
    d.set_item("sampler", settings.sampler)?;
    if settings.sampler == "random" {
        d.set_item("seed", settings.seed)?;
    }
    d.set_item("samples", summary.samples)?;
    d.set_item("stable", summary.stable)?;
    let excluded = PyDict::new(py);
    excluded.set_item("unstable", summary.unstable)?;
    excluded.set_item("not_converged", summary.failed)?;
    d.set_item("excluded", excluded)?;
    d.set_item("volume", summary.volume.volume)?;
    d.set_item("voxel_size", summary.volume.voxel_size)?;
    d.set_item("voxels", summary.volume.voxels)?;
    let extent = PyDict::new(py);
    // + 0.0 turns the −0 of tips on an axis into 0, as the command prints them.
    extent.set_item("x", summary.extent.x.map(|v| v + 0.0).to_vec())?;
    extent.set_item("y", summary.extent.y.map(|v| v + 0.0).to_vec())?;
    extent.set_item("z", summary.extent.z.map(|v| v + 0.0).to_vec())?;
    d.set_item("extent", extent)?;
    d.set_item("depth", summary.depth.to_vec())?;
    d.set_item("dimension", dimension)?;
    let m = summary.cloud.len();
    let n = tubes.len();
    let tips = summary
        .cloud
        .iter()
        .flat_map(|s| s.tip.coords.iter().copied().collect::<Vec<_>>())
        .collect();
    d.set_item("tips", array2(py, m, 3, tips)?)?;
    d.set_item(
        "depths",
        array1(py, summary.cloud.iter().map(|s| s.depth).collect()),
    )?;
    let alpha = summary
        .cloud
        .iter()
        .flat_map(|s| s.actuation.rotations().to_vec())
        .collect();
    let beta = summary
        .cloud
        .iter()
        .flat_map(|s| s.actuation.translations().to_vec())
        .collect();
    d.set_item("rotations", array2(py, m, n, alpha)?)?;
    d.set_item("translations", array2(py, m, n, beta)?)?;
    Ok(d)
}
