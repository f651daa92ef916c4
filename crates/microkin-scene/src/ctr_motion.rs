//! Animated scenes of concentric-tube robots: the rotation sweep of `ctr stability` and the
//! target sequences of `ctr ik --targets` and `ctr design`.
//!
//! **Sweep.** The S-curve of a two-tube robot is traced in the relative tip angle θ from 0
//! to 2π; point k holds the equilibrium with tip angles (0, θ_k), base rotations (α_0,k,
//! α_0,k + β_k) and stability S_k. Turning the whole robot about z by Δ turns every
//! equilibrium with it, so point k is shown with the outer tube at the file's rotation
//! α_0: its tip frame turned by Rz(α_0 − α_0,k). The animation `sweep` has one keyframe
//! per curve point, 12 s in all: the `tip` node follows the curve's tips at every point;
//! the tip's path is drawn, stable stretches in the SVG plot's stable colour and unstable
//! ones (S ≤ 0) in its unstable colour. Where S first changes sign the curve folds: a robot
//! turned at its base past that base rotation β_f jumps to the other stable branch, the
//! snap. A red sphere `snap` marks the tip at the fold (shown from the fold's keyframe on)
//! and a red segment `snap jump` joins it to the tip on the later stable branch at the
//! same base rotation (the first later stable point with β ≥ β_f). The tubes and backbone
//! are drawn at every `stride`-th point and at the fold and landing points (each costs one
//! backbone integration of the torsion model, about two curve points' cost), each shown
//! until the next one; those on the unstable branch have a red backbone.
//!
//! **Targets.** One group of tubes and backbone per target, each shown for 1.5 s in turn
//! (`targets` animation), the `tip` node jumping with them, and every target a small sphere
//! `target k` (1-based).
//!
//! The robots of both animations draw each tube only where it is exposed, beyond the tips
//! of the tubes around it (an opaque outer tube hides the rest), with 12 vertices a ring.

use ctr_mechanics::{
    Actuation, BackbonePoint, Options, Robot, SCurvePoint, Shape, TorsionModel, TubeVector,
};
use microkin_report::figure::colour;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use crate::ctr::{RED, RobotStyle, base_axes, robot_parts, scale_of};
use crate::shapes::sphere;
use crate::{Interpolation, LengthUnit, NodeId, Scene, SceneError, Track, Trs};

/// Duration of the sweep animation (s).
const SWEEP_SECONDS: f64 = 12.0;

/// Robots drawn along the sweep, about (plus the fold and landing ones).
const SWEEP_ROBOTS: usize = 16;

/// Backbone samples per section of the sweep's robots.
const SWEEP_SAMPLES: usize = 10;

/// Vertices per tube ring in animations (lighter than the still scenes' 24).
const ANIMATED_SEGMENTS: usize = 12;

/// How the robots of animations are drawn: lighter rings, unnamed, each tube only where it
/// is exposed; the backbone red when asked.
fn animated(red: bool) -> RobotStyle {
    RobotStyle {
        segments: ANIMATED_SEGMENTS,
        named: false,
        red,
        exposed_only: true,
    }
}

/// Seconds each target is shown.
const TARGET_SECONDS: f64 = 1.5;

/// Shows `node` from `from` until `until` (seconds) in `animation`: a scale of 1 then, 0
/// before and after, held (the node must start at the scale it has at time 0).
pub(crate) fn show_between(
    scene: &mut Scene,
    animation: &str,
    node: NodeId,
    from: f64,
    until: Option<f64>,
) -> Result<(), SceneError> {
    let (zero, one) = (Vector3::zeros(), Vector3::repeat(1.0));
    let mut times = Vec::with_capacity(3);
    let mut scales = Vec::with_capacity(3);
    if from > 0.0 {
        times.push(0.0);
        scales.push(zero);
    }
    times.push(from);
    scales.push(one);
    if let Some(until) = until {
        times.push(until);
        scales.push(zero);
    }
    scene.animate(
        animation,
        node,
        &times,
        &Track::Scale(scales),
        Interpolation::Step,
    )
}

/// A group node, hidden at time 0 unless `from` is 0.
pub(crate) fn group(scene: &mut Scene, name: &str, from: f64) -> Result<NodeId, SceneError> {
    let trs = Trs {
        scale: Vector3::repeat(if from > 0.0 { 0.0 } else { 1.0 }),
        ..Trs::identity()
    };
    scene.node(Some(name), None, &trs, None)
}

/// Where a sweep folds and lands (module docs): the index of the last stable point before
/// the first unstable one, and of the first later stable point at or past its base
/// rotation, if the curve gets there.
pub fn fold_and_landing(curve: &[SCurvePoint]) -> Option<(usize, Option<usize>)> {
    let fold = curve
        .windows(2)
        .position(|w| w[0].stability > 0.0 && w[1].stability <= 0.0)?;
    let back = curve[fold + 1..].iter().position(|p| p.stability > 0.0)? + fold + 1;
    let landing = curve[back..]
        .iter()
        .position(|p| p.stability > 0.0 && p.base >= curve[fold].base)
        .map(|k| k + back);
    Some((fold, landing))
}

/// The sweep's `tip` frames: point k's tip turned so the outer tube is at `alpha0`.
fn turned(alpha0: f64, p: &SCurvePoint) -> Isometry3<f64> {
    turn(alpha0, p) * p.tip_frame
}

fn turn(alpha0: f64, p: &SCurvePoint) -> Isometry3<f64> {
    let angle = alpha0 - p.outer_rotation;
    Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle),
    )
}

/// The scene of `ctr stability --sweep` (module docs) for `robot` at `actuation` and the
/// traced `curve`; `options.torsion` integrates the drawn robots.
pub fn stability_scene(
    robot: &Robot,
    actuation: &Actuation,
    curve: &[SCurvePoint],
    options: &Options,
) -> Result<Scene, SceneError> {
    if curve.len() < 2 {
        return Err(SceneError::Keyframes("sweep".to_owned()));
    }
    let mut scene = Scene::new(LengthUnit::Metre);
    let alpha0 = actuation.rotations().first().copied().unwrap_or(0.0);
    let n = curve.len();
    let dt = SWEEP_SECONDS / (n - 1) as f64;
    let times: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
    let tips: Vec<Isometry3<f64>> = curve.iter().map(|p| turned(alpha0, p)).collect();
    let model = TorsionModel::new(robot, actuation, options.torsion);
    let length = model.sections().total_length();
    base_axes(&mut scene, 0.2 * scale_of(length))?;

    // The tip's path: stable and unstable stretches.
    let (mut stable, mut unstable) = (Vec::new(), Vec::new());
    for (k, w) in tips.windows(2).enumerate() {
        let pair: [Point3<f64>; 2] = [
            w[0].translation.vector.into(),
            w[1].translation.vector.into(),
        ];
        if curve[k].stability > 0.0 && curve[k + 1].stability > 0.0 {
            stable.extend(pair);
        } else {
            unstable.extend(pair);
        }
    }
    for (name, points, hex) in [
        ("stable branch", stable, colour(0)),
        ("unstable branch", unstable, colour(1)),
    ] {
        if !points.is_empty() {
            let material = scene.material(name, hex);
            let mesh = scene.segments(name, &points, material)?;
            scene.node(Some(name), None, &Trs::identity(), Some(mesh))?;
        }
    }

    // The robots drawn along the sweep.
    let fold = fold_and_landing(curve);
    let stride = n.div_ceil(SWEEP_ROBOTS).max(1);
    let mut stations: Vec<usize> = (0..n).step_by(stride).collect();
    if let Some((f, landing)) = fold {
        stations.push(f);
        stations.extend(landing);
    }
    stations.sort_unstable();
    stations.dedup();
    for (j, &k) in stations.iter().enumerate() {
        let p = &curve[k];
        let mut psi = TubeVector::zeros();
        psi[1] = p.tip;
        let profile = model
            .profile(&psi, SWEEP_SAMPLES)
            .map_err(|err| SceneError::Model(err.to_string()))?;
        let rotate = turn(alpha0, p);
        let backbone: Vec<BackbonePoint> = profile
            .iter()
            .map(|q| BackbonePoint {
                s: q.s,
                frame: rotate * q.frame,
            })
            .collect();
        let from = times[k];
        let node = group(&mut scene, &format!("sweep step {}", k + 1), from)?;
        let parts = (actuation.translations(), backbone.as_slice());
        let red = p.stability <= 0.0;
        robot_parts(&mut scene, Some(node), robot, parts, animated(red))?;
        let until = stations.get(j + 1).map(|&next| times[next]);
        show_between(&mut scene, "sweep", node, from, until)?;
    }

    // The tip, at every point of the curve.
    let tip = scene.node(Some("tip"), None, &Trs::rigid(&tips[0]), None)?;
    let translations = tips.iter().map(|t| t.translation.vector).collect();
    let rotations = tips.iter().map(|t| t.rotation).collect();
    scene.animate(
        "sweep",
        tip,
        &times,
        &Track::Translation(translations),
        Interpolation::Linear,
    )?;
    scene.animate(
        "sweep",
        tip,
        &times,
        &Track::Rotation(rotations),
        Interpolation::Linear,
    )?;

    // The snap: `snap` at the fold's tip; under it, shown from the fold on, the sphere and
    // the jump (in the marker's coordinates).
    if let Some((f, landing)) = fold {
        let red = scene.material("snap", RED);
        let at = tips[f].translation.vector;
        let (v, t) = sphere(&Point3::origin(), 0.015 * scale_of(length), 16);
        let ball = scene.triangles("snap", &v, &t, red)?;
        let marker = scene.node(Some("snap"), None, &Trs::at(at), None)?;
        let hidden = Trs {
            scale: Vector3::zeros(),
            ..Trs::identity()
        };
        let shown = scene.node(None, Some(marker), &hidden, Some(ball))?;
        show_between(&mut scene, "sweep", shown, times[f], None)?;
        if let Some(l) = landing {
            let to = tips[l].translation.vector - at;
            let jump = scene.segments("snap jump", &[Point3::origin(), to.into()], red)?;
            scene.node(Some("snap jump"), Some(shown), &Trs::identity(), Some(jump))?;
        }
    }
    Ok(scene)
}

/// The scene of `ctr ik --targets` and `ctr design` (module docs): `robot` at each of
/// `steps` (the target position and the shape that reaches for it).
pub fn targets_scene(robot: &Robot, steps: &[(Point3<f64>, &Shape)]) -> Result<Scene, SceneError> {
    let mut scene = Scene::new(LengthUnit::Metre);
    let length = steps.iter().map(|(_, s)| s.length).fold(0.0, f64::max);
    let size = scale_of(length);
    base_axes(&mut scene, 0.2 * size)?;
    let material = scene.material("targets", colour(4));
    let (v, t) = sphere(&Point3::origin(), 0.01 * size, 16);
    let ball = scene.triangles("target", &v, &t, material)?;
    let times: Vec<f64> = (0..steps.len())
        .map(|k| k as f64 * TARGET_SECONDS)
        .collect();
    for (k, (target, shape)) in steps.iter().enumerate() {
        scene.node(
            Some(&format!("target {}", k + 1)),
            None,
            &Trs::at(target.coords),
            Some(ball),
        )?;
        let node = group(&mut scene, &format!("robot at target {}", k + 1), times[k])?;
        let parts = (shape.actuation.translations(), shape.backbone.as_slice());
        robot_parts(&mut scene, Some(node), robot, parts, animated(false))?;
        if steps.len() > 1 {
            show_between(
                &mut scene,
                "targets",
                node,
                times[k],
                times.get(k + 1).copied(),
            )?;
        }
    }
    let Some((_, first)) = steps.first() else {
        return Err(SceneError::Keyframes("targets".to_owned()));
    };
    let tip = scene.node(Some("tip"), None, &Trs::rigid(&first.tip), None)?;
    if steps.len() > 1 {
        let translations = steps
            .iter()
            .map(|(_, s)| s.tip.translation.vector)
            .collect();
        let rotations = steps.iter().map(|(_, s)| s.tip.rotation).collect();
        scene.animate(
            "targets",
            tip,
            &times,
            &Track::Translation(translations),
            Interpolation::Step,
        )?;
        scene.animate(
            "targets",
            tip,
            &times,
            &Track::Rotation(rotations),
            Interpolation::Step,
        )?;
    }
    Ok(scene)
}
