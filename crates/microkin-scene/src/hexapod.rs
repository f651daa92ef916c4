//! Scenes of Gough–Stewart hexapods, in the geometry's length unit (millimetres for the
//! bundled files; the scene's root scales to metres): the base plate through the base
//! joints A_i, the `platform` node at the platform frame (pose (R, t)) carrying the
//! platform plate through its joints B_i, and `leg 1`…`leg 6` as cylinders of the leg
//! diameter from A_i to R·B_i + t (a unit cylinder placed by each leg node's transform:
//! translation A_i, the rotation taking z to the leg, scale (d/2, d/2, ρ_i)). A leg whose
//! limit is violated (stroke, joint angle, clearance) is red; a violated axis (travel)
//! reddens the platform plate.
//!
//! `hexapod move` animates the path s ∈ [0, 1] (`move`, 6 s, even in s) up to the first
//! violation, where the violating legs (and the platform plate for an axis) appear in red.
//! The object frame moves on a line and turns about a fixed axis at a constant rate, so an
//! unnamed node at the object frame, with keyframes at its ends (one per quarter turn),
//! is interpolated exactly by a reader (translation linearly, rotation spherically); the
//! `platform` node hangs under it at O⁻¹. Each leg's rotation and length are keyframed at
//! 2, 4, 8… even steps, as few as put every drawn leg's end within 10⁻⁴ of the machine's
//! size of its platform joint at each step's middle (at most 64 steps).
//! `hexapod workspace` draws the cells of a grid over the workspace's extent whose centres
//! are in the workspace (at the held orientation) as points, the two boundary sections as
//! lines, and the hexapod at the workspace's centre.

use std::f64::consts::FRAC_PI_2;

use hexapod_model::{
    Geometry, PathCheck, StraightMove, Subject, Violation, Workspace, WorkspaceOptions,
};
use microkin_report::figure::colour;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use crate::ctr::{RED, base_axes};
use crate::ctr_motion::show_between;
use crate::shapes::{polygon, unit_cylinder};
use crate::{Interpolation, LengthUnit, MaterialId, MeshId, NodeId, Scene, SceneError, Track, Trs};

/// Sides of a leg cylinder.
const LEG_SIDES: usize = 16;

/// Duration of the move animation (s).
const MOVE_SECONDS: f64 = 6.0;

/// Most leg keyframe intervals of the move animation.
const MAX_MOVE_STEPS: usize = 64;

/// How far a drawn leg may end from its platform joint between keyframes, as a fraction
/// of the machine's size.
const LEG_END_TOLERANCE: f64 = 1e-4;

/// The leg diameter drawn when none is given, as a fraction of the machine's size.
const DEFAULT_LEG_FRACTION: f64 = 0.04;

/// The joints as a plate polygon, ordered by angle about their centroid.
fn plate(joints: &[Vector3<f64>; 6]) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
    let centre = joints.iter().sum::<Vector3<f64>>() / 6.0;
    let mut corners: Vec<Point3<f64>> = joints.iter().map(|j| Point3::from(*j)).collect();
    let angle = |p: &Point3<f64>| (p.y - centre.y).atan2(p.x - centre.x);
    corners.sort_by(|a, b| angle(a).total_cmp(&angle(b)));
    polygon(&corners)
}

/// The leg transform: a unit cylinder from `base` along `leg` (module docs).
fn leg_trs(base: &Vector3<f64>, leg: &Vector3<f64>, radius: f64) -> Trs {
    let length = leg.norm();
    let rotation = UnitQuaternion::rotation_between(&Vector3::z(), leg).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
    });
    Trs {
        translation: *base,
        rotation,
        scale: Vector3::new(radius, radius, length),
    }
}

/// Which legs (0-based) and whether an axis are violated.
fn violated(violations: &[Violation]) -> ([bool; 6], bool) {
    let mut legs = [false; 6];
    let mut axis = false;
    for v in violations {
        match v.subject {
            Subject::Leg(i) => legs[(i.max(1) - 1).min(5)] = true,
            Subject::Legs(i, j) => {
                legs[(i.max(1) - 1).min(5)] = true;
                legs[(j.max(1) - 1).min(5)] = true;
            }
            Subject::Axis(_) => axis = true,
        }
    }
    (legs, axis)
}

/// The meshes and materials a hexapod scene shares.
struct Parts {
    leg: MeshId,
    red_leg: MeshId,
    platform: MeshId,
    red_platform: MeshId,
    radius: f64,
}

fn parts(
    scene: &mut Scene,
    geometry: &Geometry,
    leg_diameter: Option<f64>,
) -> Result<Parts, SceneError> {
    let size = geometry.size();
    let d = leg_diameter
        .or(geometry.leg_diameter())
        .unwrap_or(DEFAULT_LEG_FRACTION * size);
    let (v, t) = unit_cylinder(LEG_SIDES);
    let leg_material = scene.material("legs", colour(4));
    let red: MaterialId = scene.material("violation", RED);
    let leg = scene.triangles("leg", &v, &t, leg_material)?;
    let red_leg = scene.triangles("leg out of limits", &v, &t, red)?;
    let (v, t) = plate(geometry.platform_joints());
    let platform_material = scene.material("platform plate", colour(0));
    let platform = scene.triangles("platform plate", &v, &t, platform_material)?;
    let red_platform = scene.triangles("platform plate out of limits", &v, &t, red)?;
    let base = base_axes(scene, 0.3 * size)?;
    let (v, t) = plate(geometry.base_joints());
    let base_material = scene.material("base plate", "#999999");
    let base_plate = scene.triangles("base plate", &v, &t, base_material)?;
    scene.node(
        Some("base plate"),
        Some(base),
        &Trs::identity(),
        Some(base_plate),
    )?;
    Ok(Parts {
        leg,
        red_leg,
        platform,
        red_platform,
        radius: 0.5 * d,
    })
}

/// The platform frame and the legs at `pose`, red where `violations` say; returns the
/// leg nodes.
fn pose_parts(
    scene: &mut Scene,
    geometry: &Geometry,
    parts: &Parts,
    pose: &Isometry3<f64>,
    violations: &[Violation],
) -> Result<[NodeId; 6], SceneError> {
    let (legs, axis) = violated(violations);
    let plate = if axis {
        parts.red_platform
    } else {
        parts.platform
    };
    scene.frame("platform", None, pose, Some(plate))?;
    leg_nodes(scene, geometry, parts, pose, legs, true)
}

fn leg_nodes(
    scene: &mut Scene,
    geometry: &Geometry,
    parts: &Parts,
    pose: &Isometry3<f64>,
    red: [bool; 6],
    named: bool,
) -> Result<[NodeId; 6], SceneError> {
    let vectors = geometry.leg_vectors(pose);
    let mut nodes = Vec::with_capacity(6);
    for (i, v) in vectors.iter().enumerate() {
        let trs = leg_trs(&geometry.base_joints()[i], v, parts.radius);
        let mesh = if red[i] { parts.red_leg } else { parts.leg };
        let name = format!("leg {}", i + 1);
        nodes.push(scene.node(named.then_some(name.as_str()), None, &trs, Some(mesh))?);
    }
    nodes
        .try_into()
        .map_err(|_| SceneError::Empty("legs".to_owned()))
}

/// The scene of `hexapod ik|fk|check` at the platform `pose`, with the `violations` of
/// its limits (module docs).
pub fn pose_scene(
    geometry: &Geometry,
    pose: &Isometry3<f64>,
    violations: &[Violation],
    leg_diameter: Option<f64>,
    unit: LengthUnit,
) -> Result<Scene, SceneError> {
    let mut scene = Scene::new(unit);
    let parts = parts(&mut scene, geometry, leg_diameter)?;
    pose_parts(&mut scene, geometry, &parts, pose, violations)?;
    Ok(scene)
}

/// The leg transforms at fraction `s` of `path`.
fn legs_at(geometry: &Geometry, path: &StraightMove, s: f64, radius: f64) -> [Trs; 6] {
    let vectors = geometry.leg_vectors(&path.platform_at(s));
    std::array::from_fn(|i| leg_trs(&geometry.base_joints()[i], &vectors[i], radius))
}

/// The far end of a leg drawn with `trs` (the unit cylinder's top).
fn leg_end(trs: &Trs) -> Vector3<f64> {
    trs.translation + trs.rotation * Vector3::new(0.0, 0.0, trs.scale.z)
}

/// Whether a leg drawn between keyframes `a` and `b` as a reader interpolates it (rotation
/// spherically, length linearly) ends, halfway, within `tolerance` of where the leg at
/// the middle, `middle`, ends.
fn halfway_within(a: &Trs, b: &Trs, middle: &Trs, tolerance: f64) -> bool {
    // The hemisphere the animation writes the second rotation in.
    let q1 = if a.rotation.coords.dot(&b.rotation.coords) < 0.0 {
        UnitQuaternion::new_unchecked(-b.rotation.into_inner())
    } else {
        b.rotation
    };
    let drawn = Trs {
        translation: a.translation,
        rotation: a.rotation.slerp(&q1, 0.5),
        scale: (a.scale + b.scale) * 0.5,
    };
    (leg_end(&drawn) - leg_end(middle)).norm() <= tolerance
}

/// The leg keyframes of the move up to fraction `end` (module docs): `k` intervals even
/// in s, `k` doubled from 2 until, at every interval's middle, each leg interpolated as a
/// reader does ends within `tolerance` of its platform joint, or until
/// [`MAX_MOVE_STEPS`]. The middles checked become the keyframes of the next doubling.
fn leg_keyframes(
    geometry: &Geometry,
    path: &StraightMove,
    end: f64,
    radius: f64,
    tolerance: f64,
) -> Vec<[Trs; 6]> {
    let at = |s: f64| legs_at(geometry, path, end * s, radius);
    let mut steps = 2;
    let mut keys: Vec<[Trs; 6]> = (0..=steps).map(|k| at(k as f64 / steps as f64)).collect();
    while steps < MAX_MOVE_STEPS {
        let middles: Vec<[Trs; 6]> = (0..steps)
            .map(|k| at((k as f64 + 0.5) / steps as f64))
            .collect();
        let within = keys.windows(2).zip(&middles).all(|(pair, middle)| {
            (0..6).all(|i| halfway_within(&pair[0][i], &pair[1][i], &middle[i], tolerance))
        });
        if within {
            break;
        }
        let last = keys[steps];
        keys = keys
            .iter()
            .zip(&middles)
            .flat_map(|(key, middle)| [*key, *middle])
            .chain([last])
            .collect();
        steps *= 2;
    }
    keys
}

/// The scene of `hexapod move` along `path` as `check` validated it (module docs).
pub fn move_scene(
    geometry: &Geometry,
    path: &StraightMove,
    check: &PathCheck,
    leg_diameter: Option<f64>,
    unit: LengthUnit,
) -> Result<Scene, SceneError> {
    let mut scene = Scene::new(unit);
    let parts = parts(&mut scene, geometry, leg_diameter)?;
    let end = check.first_violation.as_ref().map_or(1.0, |v| v.fraction);
    let at = |k: usize, steps: usize| k as f64 / steps as f64;
    // The object frame: a keyframe per quarter turn, interpolated exactly.
    let pieces = ((end * path.angle() / FRAC_PI_2).ceil() as usize).clamp(1, 4);
    let object_frames: Vec<Isometry3<f64>> = (0..=pieces)
        .map(|k| path.object_at(end * at(k, pieces)))
        .collect();
    let object = scene.node(None, None, &Trs::rigid(&object_frames[0]), None)?;
    let times: Vec<f64> = (0..=pieces).map(|k| MOVE_SECONDS * at(k, pieces)).collect();
    let translations = object_frames.iter().map(|p| p.translation.vector).collect();
    let rotations = object_frames.iter().map(|p| p.rotation).collect();
    scene.animate(
        "move",
        object,
        &times,
        &Track::Translation(translations),
        Interpolation::Linear,
    )?;
    scene.animate(
        "move",
        object,
        &times,
        &Track::Rotation(rotations),
        Interpolation::Linear,
    )?;
    let object_to_platform = object_frames[0].inverse() * path.platform_at(0.0);
    scene.node(
        Some("platform"),
        Some(object),
        &Trs::rigid(&object_to_platform),
        Some(parts.platform),
    )?;
    let tolerance = LEG_END_TOLERANCE * geometry.size();
    let keys = leg_keyframes(geometry, path, end, parts.radius, tolerance);
    let steps = keys.len() - 1;
    let times: Vec<f64> = (0..=steps).map(|k| MOVE_SECONDS * at(k, steps)).collect();
    let legs = leg_nodes(
        &mut scene,
        geometry,
        &parts,
        &path.platform_at(0.0),
        [false; 6],
        true,
    )?;
    for (i, node) in legs.iter().enumerate() {
        let rotations = keys.iter().map(|t| t[i].rotation).collect();
        let scales = keys.iter().map(|t| t[i].scale).collect();
        scene.animate(
            "move",
            *node,
            &times,
            &Track::Rotation(rotations),
            Interpolation::Linear,
        )?;
        scene.animate(
            "move",
            *node,
            &times,
            &Track::Scale(scales),
            Interpolation::Linear,
        )?;
    }
    if let Some(first) = &check.first_violation {
        let (red, axis) = violated(&first.violations);
        let from = MOVE_SECONDS;
        let hidden = Trs {
            scale: Vector3::zeros(),
            ..Trs::identity()
        };
        let group = scene.node(Some("first violation"), None, &hidden, None)?;
        show_between(&mut scene, "move", group, from, None)?;
        let vectors = geometry.leg_vectors(&first.pose);
        for (i, v) in vectors.iter().enumerate().filter(|(i, _)| red[*i]) {
            let trs = leg_trs(&geometry.base_joints()[i], v, parts.radius * 1.05);
            scene.node(None, Some(group), &trs, Some(parts.red_leg))?;
        }
        if axis {
            scene.node(
                None,
                Some(group),
                &Trs::rigid(&first.pose),
                Some(parts.red_platform),
            )?;
        }
    }
    Ok(scene)
}

/// Grid cells per axis for a workspace of `rays` rays: about 16 cell centres per ray
/// (checking one costs what one step of a ray's march does), 8 to 32.
fn cells_per_axis(rays: usize) -> usize {
    ((16.0 * rays as f64).cbrt().round() as usize).clamp(8, 32)
}

/// The scene of `hexapod workspace` (module docs).
pub fn workspace_scene(
    geometry: &Geometry,
    options: &WorkspaceOptions,
    workspace: &Workspace,
    unit: LengthUnit,
) -> Result<Scene, SceneError> {
    let mut scene = Scene::new(unit);
    let parts = parts(&mut scene, geometry, options.leg_diameter)?;
    let at = |p: Vector3<f64>| Isometry3::from_parts(Translation3::from(p), options.orientation);
    pose_parts(&mut scene, geometry, &parts, &at(workspace.centre), &[])?;
    let n = cells_per_axis(workspace.rays);
    let [ex, ey, ez] = workspace.extent;
    let cell =
        |range: [f64; 2], k: usize| range[0] + (range[1] - range[0]) * (k as f64 + 0.5) / n as f64;
    let mut cells = Vec::new();
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let p = Vector3::new(cell(ex, i), cell(ey, j), cell(ez, k));
                if geometry.feasible(&at(p), options) {
                    cells.push(Point3::from(p));
                }
            }
        }
    }
    let material = scene.material("reachable cells", colour(0));
    let mesh = scene.points("reachable cells", &cells, None, material)?;
    scene.node(Some("reachable cells"), None, &Trs::identity(), Some(mesh))?;
    let c = workspace.centre;
    let sections = [
        ("x-y section", &workspace.xy_slice.boundary, 2),
        ("x-z section", &workspace.xz_slice.boundary, 1),
    ];
    for (name, boundary, fixed) in sections {
        let mut points: Vec<Point3<f64>> = boundary
            .iter()
            .map(|[u, v]| {
                let mut p = c;
                p.x = *u;
                p[3 - fixed] = *v;
                Point3::from(p)
            })
            .collect();
        if let Some(first) = points.first().copied() {
            points.push(first);
        }
        if points.len() > 1 {
            let material = scene.material("workspace sections", colour(7));
            let mesh = scene.polyline(name, &points, material)?;
            scene.node(Some(name), None, &Trs::identity(), Some(mesh))?;
        }
    }
    Ok(scene)
}
