//! Clearance between the robot and obstacles given as a triangle mesh (e.g. anatomy).
//!
//! The robot is a chain of capsules, one per pair of consecutive backbone points
//! (p_k, p_{k+1}) at arc lengths (s_k, s_{k+1}). A capsule's radius is the outer radius
//! OD/2 of the outermost tube present at its mid arc length s_m = (s_k + s_{k+1})/2, that
//! is the lowest index i with β_i ≤ s_m < β_i + L_i. The backbones of
//! [`crate::BendingShape::backbone`] and [`crate::TorsionModel::profile`] sample every
//! section end, so every capsule lies inside one section and its radius is exact. Capsule
//! ends are hemispheres: the tip is rounded by its radius.
//!
//! For each capsule with axis segment σ and radius r, d_σ = min over the mesh of the
//! distance from σ to the triangles (a bounding-volume-hierarchy query), and the clearance
//! is
//!
//! ```text
//! distance = min over capsules of (d_σ − r)      (m)
//! ```
//!
//! the gap between the capsule surface and the mesh surface when positive. A negative
//! value is a penetration: the mesh surface reaches r − d_σ into the capsule. The depth is
//! measured from the capsule's axis, so it saturates at −r when the backbone itself
//! crosses the mesh surface (the mesh is treated as a surface, not a solid; no inside
//! test). Lengths in m; every point is in the base frame (s = 0 at the front plate, z
//! along insertion).
//!
//! ```
//! use ctr_mechanics::{Actuation, BendingShape, Obstacles, Robot, Tube};
//! use nalgebra::Point3;
//! let tube = Tube { outer_diameter: 2e-3, inner_diameter: 1e-3, youngs_modulus: 60e9,
//!     poisson_ratio: 0.3, straight_length: 0.1, curved_length: 0.0, curvature: 0.0,
//!     density: None };
//! let robot = Robot::new(vec![tube]).unwrap();
//! let actuation = Actuation { rotations: vec![0.0], translations: vec![-0.05] };
//! let backbone = BendingShape::new(&robot, &actuation).unwrap().backbone(4);
//! // A wall x = 0.01 beside the straight robot (0 ≤ z ≤ 0.05).
//! let wall = Obstacles::new(
//!     vec![Point3::new(0.01, -1.0, -1.0), Point3::new(0.01, 1.0, -1.0),
//!          Point3::new(0.01, 0.0, 1.0)],
//!     vec![[0, 1, 2]],
//! ).unwrap();
//! let clearance = wall.clearance(&robot, &actuation, &backbone).unwrap();
//! assert!((clearance.distance - (0.01 - 1e-3)).abs() < 1e-12);
//! assert_eq!(clearance.tube, 0);
//! ```

use nalgebra::{Isometry3, Point3};
use parry3d::query::{ClosestPoints, DefaultQueryDispatcher, PointQuery, Ray, RayCast};
use parry3d::shape::{CompositeShapeRef, Segment, TriMesh};

use crate::{Actuation, BackbonePoint, MechanicsError, Robot};

/// A triangle is degenerate when twice its area is below this fraction of its longest
/// edge squared (its height is below ~1e-12 of its longest edge).
const DEGENERATE_RATIO: f64 = 1e-12;

/// A validated triangle mesh of obstacles, held with its bounding-volume hierarchy.
#[derive(Clone)]
pub struct Obstacles {
    mesh: TriMesh,
}

impl std::fmt::Debug for Obstacles {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Obstacles")
            .field("vertices", &self.mesh.vertices().len())
            .field("triangles", &self.mesh.indices().len())
            .finish()
    }
}

/// The closest approach of the robot to the obstacles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance {
    /// Distance between the capsule surface and the mesh (m); negative when penetrating
    /// (down to −r when the backbone itself crosses the mesh surface).
    pub distance: f64,
    /// Arc length of the closest backbone point (m).
    pub s: f64,
    /// The closest point on the backbone (the capsule axis).
    pub backbone_point: Point3<f64>,
    /// The closest point on the robot's surface: the backbone point moved by the radius
    /// toward the obstacle (away from it when penetrating; the backbone point itself when
    /// the backbone touches the mesh).
    pub robot_point: Point3<f64>,
    /// The closest point on the mesh.
    pub obstacle_point: Point3<f64>,
    /// The tube whose outer surface is closest (0-based, outermost first).
    pub tube: usize,
    /// Its outer radius there (m).
    pub radius: f64,
    /// The closest mesh triangle (0-based).
    pub triangle: usize,
}

/// The outermost tube present at arc length `s` and its outer radius (m), or `None` where
/// no tube is (in front of every tip). The actuation must have passed [`Robot::check`].
pub fn outer_tube_at(robot: &Robot, actuation: &Actuation, s: f64) -> Option<(usize, f64)> {
    robot
        .tubes()
        .iter()
        .zip(&actuation.translations)
        .position(|(tube, &beta)| beta <= s && s < beta + tube.length())
        .and_then(|i| {
            robot
                .tubes()
                .get(i)
                .map(|tube| (i, 0.5 * tube.outer_diameter))
        })
}

impl Obstacles {
    /// Validates the mesh (at least one triangle, finite vertices, indices in range,
    /// non-degenerate triangles) and builds its bounding-volume hierarchy.
    pub fn new(
        vertices: Vec<Point3<f64>>,
        triangles: Vec<[u32; 3]>,
    ) -> Result<Self, MechanicsError> {
        if triangles.is_empty() {
            return Err(MechanicsError::EmptyObstacles {
                vertices: vertices.len(),
            });
        }
        for (vertex, p) in vertices.iter().enumerate() {
            if let Some(axis) = (0..3).find(|&k| !p[k].is_finite()) {
                return Err(MechanicsError::NonFiniteVertex {
                    vertex,
                    axis,
                    value: p[axis],
                });
            }
        }
        for (triangle, t) in triangles.iter().enumerate() {
            let mut corners = [Point3::origin(); 3];
            for (corner, &index) in corners.iter_mut().zip(t) {
                *corner =
                    *vertices
                        .get(index as usize)
                        .ok_or(MechanicsError::VertexIndexOutOfRange {
                            triangle,
                            index,
                            vertices: vertices.len(),
                        })?;
            }
            let [a, b, c] = corners;
            let twice_area = (b - a).cross(&(c - a)).norm();
            let longest = (b - a).norm().max((c - b).norm()).max((a - c).norm());
            // Vertices are finite here, so the comparison is never with NaN.
            if twice_area <= DEGENERATE_RATIO * longest * longest {
                return Err(MechanicsError::DegenerateTriangle {
                    triangle,
                    area: 0.5 * twice_area,
                    longest_edge: longest,
                });
            }
        }
        let vertex_count = vertices.len();
        let mesh =
            TriMesh::new(vertices, triangles).map_err(|_| MechanicsError::EmptyObstacles {
                vertices: vertex_count,
            })?;
        Ok(Self { mesh })
    }

    /// The vertices.
    pub fn vertices(&self) -> &[Point3<f64>] {
        self.mesh.vertices()
    }

    /// The triangles (vertex indices).
    pub fn triangles(&self) -> &[[u32; 3]] {
        self.mesh.indices()
    }

    /// The axis-aligned bounding box, (min corner, max corner).
    pub fn bounds(&self) -> (Point3<f64>, Point3<f64>) {
        let aabb = self.mesh.local_aabb();
        (aabb.mins, aabb.maxs)
    }

    /// The clearance of the robot whose backbone is `backbone` (points in increasing s,
    /// from [`crate::BendingShape::backbone`] or the positions of
    /// [`crate::TorsionModel::profile`]). `None` when no capsule can be formed (fewer than
    /// two points, or no tube in front of the plate).
    pub fn clearance(
        &self,
        robot: &Robot,
        actuation: &Actuation,
        backbone: &[BackbonePoint],
    ) -> Option<Clearance> {
        self.clearance_along(
            robot,
            actuation,
            backbone.iter().map(|p| (p.s, p.position())),
        )
    }

    /// As [`Obstacles::clearance`], for backbone points given as (s, position) pairs.
    pub fn clearance_along(
        &self,
        robot: &Robot,
        actuation: &Actuation,
        points: impl IntoIterator<Item = (f64, Point3<f64>)>,
    ) -> Option<Clearance> {
        let mut best: Option<Clearance> = None;
        let mut previous: Option<(f64, Point3<f64>)> = None;
        for (s, p) in points {
            let capsule = previous.and_then(|(s0, p0)| {
                Some((s0, p0, outer_tube_at(robot, actuation, 0.5 * (s0 + s))?))
            });
            previous = Some((s, p));
            let Some((s0, p0, (tube, radius))) = capsule else {
                continue;
            };
            // Only an axis nearer than the best surface gap so far (+ r) can improve it.
            let margin = best.map_or(f64::MAX, |b| b.distance + radius);
            if let Some(c) = self.segment_clearance(s0, p0, s, p, radius, tube, margin) {
                if best.is_none_or(|b| c.distance < b.distance) {
                    best = Some(c);
                }
            }
        }
        best
    }

    /// The clearance of one capsule, if its axis is within `margin` of the mesh.
    #[allow(clippy::too_many_arguments)]
    fn segment_clearance(
        &self,
        s0: f64,
        p0: Point3<f64>,
        s1: f64,
        p1: Point3<f64>,
        radius: f64,
        tube: usize,
        margin: f64,
    ) -> Option<Clearance> {
        let segment = Segment::new(p0, p1);
        // Best-first descent of the mesh's BVH; the mesh's points come back in its own
        // frame and the segment's in the frame given (both the base frame here).
        let (triangle, points) = CompositeShapeRef(&self.mesh).closest_points_to_shape(
            &DefaultQueryDispatcher,
            &Isometry3::identity(),
            &segment,
            margin,
        )?;
        let (obstacle_point, axis_point, gap) = match points {
            ClosestPoints::WithinMargin(on_mesh, on_axis) => {
                (on_mesh, on_axis, (on_mesh - on_axis).norm())
            }
            ClosestPoints::Intersecting => {
                let hit = self.crossing(p0, p1);
                (hit, hit, 0.0)
            }
            ClosestPoints::Disjoint => return None,
        };
        let along = p1 - p0;
        let length2 = along.norm_squared();
        let t = if length2 > 0.0 {
            ((axis_point - p0).dot(&along) / length2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let toward = obstacle_point - axis_point;
        let robot_point = if gap > 0.0 {
            axis_point + toward * (radius / gap)
        } else {
            axis_point
        };
        Some(Clearance {
            distance: gap - radius,
            s: s0 + t * (s1 - s0),
            backbone_point: axis_point,
            robot_point,
            obstacle_point,
            tube,
            radius,
            triangle: triangle as usize,
        })
    }

    /// Where the segment p0 → p1 crosses the mesh surface (it is known to touch it).
    fn crossing(&self, p0: Point3<f64>, p1: Point3<f64>) -> Point3<f64> {
        let ray = Ray::new(p0, p1 - p0);
        match self.mesh.cast_local_ray(&ray, 1.0, false) {
            Some(t) => ray.point_at(t),
            None => self.mesh.project_local_point(&p0, false).point,
        }
    }
}
