//! Scenes of concentric-tube robots at one actuation (`ctr arcs`, `ctr shape`) and the
//! parts every robot scene shares: each tube's outer surface over its own extent along the
//! backbone, outermost first ([0, its tip], in the backbone's Bishop frames, radius its
//! outer diameter / 2), the backbone as a line, the base frame's axes, the tip frame, and
//! obstacles with the closest approach marked. Metres, the robot's base frame (z along
//! insertion, s = 0 at the front plate).

use ctr_kinematics::BackboneSample;
use ctr_mechanics::{BackbonePoint, Clearance, MERGE_TOLERANCE, Obstacles, Robot, Shape};
use microkin_report::figure::colour;
use nalgebra::{Isometry3, Point3};

use crate::shapes::{sphere, tube_surface};
use crate::{LengthUnit, MaterialId, NodeId, Scene, SceneError, Trs};

/// Vertices per tube ring.
pub const RADIAL_SEGMENTS: usize = 24;

/// The red of violations, snaps and closest approaches (the SVG figures' clearance red).
pub const RED: &str = "#C00000";

/// The grey of obstacles.
const OBSTACLE_GREY: &str = "#999999";

/// The material of tube `i` (the SVG palette's colour `i`).
pub(crate) fn tube_material(scene: &mut Scene, i: usize) -> MaterialId {
    scene.material(&format!("tube {i}"), colour(i))
}

/// The base frame's axes, `length` long: x, y, z as segments under a node `base`.
pub(crate) fn base_axes(scene: &mut Scene, length: f64) -> Result<NodeId, SceneError> {
    let base = scene.node(Some("base"), None, &Trs::identity(), None)?;
    for (k, name) in ["x", "y", "z"].into_iter().enumerate() {
        // x vermillion, y green, z blue: the palette's colours 1, 2, 0.
        let material = scene.material(&format!("axis {name}"), colour([1, 2, 0][k]));
        let mut end = Point3::origin();
        end[k] = length;
        let mesh = scene.segments(&format!("axis {name}"), &[Point3::origin(), end], material)?;
        scene.node(
            Some(&format!("axis {name}")),
            Some(base),
            &Trs::identity(),
            Some(mesh),
        )?;
    }
    Ok(base)
}

/// How [`robot_parts`] draws a robot.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RobotStyle {
    /// Vertices per tube ring.
    pub(crate) segments: usize,
    /// Whether the tubes and the backbone carry their names (`tube i`, `backbone`).
    pub(crate) named: bool,
    /// Whether the backbone is red (an unstable configuration).
    pub(crate) red: bool,
    /// Whether each tube is drawn only where it is exposed (beyond the tips of the tubes
    /// around it), not inside them where it cannot be seen: for the robots of animations.
    pub(crate) exposed_only: bool,
}

/// The tubes of `robot` at `translations` along `backbone` and the backbone line, under
/// `parent`, drawn in `style`; a tube runs over its own extent, from the plate (or, when
/// only its exposed part is drawn, from the farthest tip of the tubes around it) to its
/// tip.
pub(crate) fn robot_parts(
    scene: &mut Scene,
    parent: Option<NodeId>,
    robot: &Robot,
    (translations, backbone): (&[f64], &[BackbonePoint]),
    style: RobotStyle,
) -> Result<(), SceneError> {
    let mut covered = 0.0_f64;
    for (i, tube) in robot.tubes().iter().enumerate() {
        let tip = translations.get(i).copied().unwrap_or(0.0) + tube.length();
        let from = if style.exposed_only { covered } else { 0.0 };
        covered = covered.max(tip);
        let frames: Vec<Isometry3<f64>> = backbone
            .iter()
            .filter(|p| p.s >= from - MERGE_TOLERANCE && p.s <= tip + MERGE_TOLERANCE)
            .map(|p| p.frame)
            .collect();
        let (vertices, triangles) =
            tube_surface(&frames, 0.5 * tube.outer_diameter, style.segments);
        if triangles.is_empty() {
            continue; // a tube retracted behind the plate, or hidden in the tubes around it
        }
        let name = format!("tube {i}");
        let material = tube_material(scene, i);
        let mesh = scene.triangles(&name, &vertices, &triangles, material)?;
        let label = style.named.then_some(name.as_str());
        scene.node(label, parent, &Trs::identity(), Some(mesh))?;
    }
    let points: Vec<Point3<f64>> = backbone.iter().map(BackbonePoint::position).collect();
    backbone_line(scene, parent, &points, style.named, style.red)
}

/// The backbone through `points` (`backbone` when `named`), black or red.
pub(crate) fn backbone_line(
    scene: &mut Scene,
    parent: Option<NodeId>,
    points: &[Point3<f64>],
    named: bool,
    red: bool,
) -> Result<(), SceneError> {
    let material = if red {
        scene.material("snap", RED)
    } else {
        scene.material("backbone", colour(7))
    };
    let mesh = scene.polyline("backbone", points, material)?;
    scene.node(
        named.then_some("backbone"),
        parent,
        &Trs::identity(),
        Some(mesh),
    )?;
    Ok(())
}

/// The obstacles' mesh and, with a clearance, the closest approach: a red line from the
/// robot's surface to the obstacle and a red sphere of `marker` radius on the obstacle.
pub(crate) fn obstacles_parts(
    scene: &mut Scene,
    obstacles: &Obstacles,
    clearance: Option<&Clearance>,
    marker: f64,
) -> Result<(), SceneError> {
    let material = scene.material("obstacles", OBSTACLE_GREY);
    let mesh = scene.triangles(
        "obstacles",
        obstacles.vertices(),
        obstacles.triangles(),
        material,
    )?;
    scene.node(Some("obstacles"), None, &Trs::identity(), Some(mesh))?;
    if let Some(c) = clearance {
        let red = scene.material("closest approach", RED);
        let line = scene.segments("closest approach", &[c.robot_point, c.obstacle_point], red)?;
        scene.node(Some("closest approach"), None, &Trs::identity(), Some(line))?;
        let (v, t) = sphere(&Point3::origin(), marker, 16);
        let ball = scene.triangles("closest obstacle point", &v, &t, red)?;
        let at = Trs::at(c.obstacle_point.coords);
        scene.node(Some("closest obstacle point"), None, &at, Some(ball))?;
    }
    Ok(())
}

/// A length for axes and markers: a fraction of the robot's size.
pub(crate) fn scale_of(length: f64) -> f64 {
    if length.is_finite() && length > 0.0 {
        length
    } else {
        0.01
    }
}

/// The scene of `ctr shape`: `robot`'s tubes along `shape`, its backbone, base axes and
/// `tip`, and the obstacles with their closest approach when given.
pub fn shape_scene(
    robot: &Robot,
    shape: &Shape,
    obstacles: Option<(&Obstacles, Option<&Clearance>)>,
) -> Result<Scene, SceneError> {
    let mut scene = Scene::new(LengthUnit::Metre);
    let size = scale_of(shape.length);
    base_axes(&mut scene, 0.2 * size)?;
    let parts = (shape.actuation.translations(), shape.backbone.as_slice());
    let style = RobotStyle {
        segments: RADIAL_SEGMENTS,
        named: true,
        red: false,
        exposed_only: false,
    };
    robot_parts(&mut scene, None, robot, parts, style)?;
    scene.frame("tip", None, &shape.tip, None)?;
    if let Some((mesh, clearance)) = obstacles {
        obstacles_parts(&mut scene, mesh, clearance, 0.01 * size)?;
    }
    Ok(scene)
}

/// The scene of `ctr arcs`: one tube of `radius` (a bare arc list has no tube sizes) swept
/// along the sampled backbone, the backbone, base axes and the `tip` frame.
pub fn arcs_scene(
    samples: &[BackboneSample],
    tip: &Isometry3<f64>,
    radius: f64,
) -> Result<Scene, SceneError> {
    let mut scene = Scene::new(LengthUnit::Metre);
    let length = samples.last().map_or(0.0, |s| s.s);
    base_axes(&mut scene, 0.2 * scale_of(length))?;
    let frames: Vec<Isometry3<f64>> = samples.iter().map(BackboneSample::frame).collect();
    let (vertices, triangles) = tube_surface(&frames, radius, RADIAL_SEGMENTS);
    if !triangles.is_empty() {
        let material = tube_material(&mut scene, 0);
        let mesh = scene.triangles("tube 0", &vertices, &triangles, material)?;
        scene.node(Some("tube 0"), None, &Trs::identity(), Some(mesh))?;
    }
    let points: Vec<Point3<f64>> = samples.iter().map(|s| s.position).collect();
    backbone_line(&mut scene, None, &points, true, false)?;
    scene.frame("tip", None, tip, None)?;
    Ok(scene)
}
