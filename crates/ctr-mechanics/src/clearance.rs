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
//! distance from σ to the triangles, found by a descent of parry's bounding-volume
//! hierarchy with an exact closed-form segment–triangle distance at the leaves (Ericson,
//! *Real-Time Collision Detection*, §5.1), pruned by the best gap found so far; the
//! clearance is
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
//! let actuation = Actuation::new(&[0.0], &[-0.05]).unwrap();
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

use nalgebra::Point3;
use parry3d::partitioning::BvhNode;
use parry3d::shape::TriMesh;

use crate::{Actuation, BackbonePoint, MAX_COORDINATE, MechanicsError, Robot};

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
        .zip(actuation.translations())
        .position(|(tube, &beta)| beta <= s && s < beta + tube.length())
        .and_then(|i| {
            robot
                .tubes()
                .get(i)
                .map(|tube| (i, 0.5 * tube.outer_diameter))
        })
}

impl Obstacles {
    /// Validates the mesh (at least one triangle, finite vertices within
    /// ±[`MAX_COORDINATE`] m, indices in range, non-degenerate triangles) and builds its
    /// bounding-volume hierarchy.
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
            if let Some(axis) =
                (0..3).find(|&k| !(p[k].is_finite() && p[k].abs() <= MAX_COORDINATE))
            {
                return Err(MechanicsError::InvalidVertex {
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

    /// One obstacle set of several meshes: their vertices and triangles concatenated and
    /// validated as in [`Obstacles::new`]; `None` for no mesh.
    ///
    /// ```
    /// use ctr_mechanics::Obstacles;
    /// use nalgebra::Point3;
    /// let triangle = |z: f64| Obstacles::new(vec![Point3::new(0.0, 0.0, z),
    ///     Point3::new(1e-3, 0.0, z), Point3::new(0.0, 1e-3, z)], vec![[0, 1, 2]]).unwrap();
    /// let both = Obstacles::merge(vec![triangle(0.0), triangle(0.01)]).unwrap().unwrap();
    /// assert_eq!((both.vertices().len(), both.triangles()[1]), (6, [3, 4, 5]));
    /// assert!(Obstacles::merge(Vec::new()).unwrap().is_none());
    /// ```
    pub fn merge(meshes: Vec<Obstacles>) -> Result<Option<Obstacles>, MechanicsError> {
        if meshes.len() <= 1 {
            return Ok(meshes.into_iter().next());
        }
        let (mut vertices, mut triangles) = (Vec::new(), Vec::new());
        for mesh in &meshes {
            let offset = u32::try_from(vertices.len()).unwrap_or(u32::MAX);
            vertices.extend_from_slice(mesh.vertices());
            triangles.extend(
                mesh.triangles()
                    .iter()
                    .map(|t| t.map(|v| v.saturating_add(offset))),
            );
        }
        Obstacles::new(vertices, triangles).map(Some)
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
        let points: Vec<(f64, Point3<f64>)> = points.into_iter().collect();
        // The capsules with a lower bound of their gap: the distance from the segment's box
        // to the mesh's box, less the radius. Searching the most promising first (ties: the
        // distal end first, usually what approaches tissue) gives a tight bound early,
        // which prunes the other capsules' searches.
        let (mesh_lo, mesh_hi) = self.bounds();
        let mut capsules: Vec<(f64, usize, usize, f64)> = points
            .windows(2)
            .enumerate()
            .filter_map(|(k, pair)| {
                let [(s0, p0), (s1, p1)] = [pair[0], pair[1]];
                let (tube, radius) = outer_tube_at(robot, actuation, 0.5 * (s0 + s1))?;
                let bound = box_distance(p0.inf(&p1), p0.sup(&p1), mesh_lo, mesh_hi) - radius;
                Some((bound, k, tube, radius))
            })
            .collect();
        capsules.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)));
        let mut best: Option<Clearance> = None;
        for (bound, k, tube, radius) in capsules {
            if best.is_some_and(|b| bound >= b.distance) {
                break;
            }
            let [(s0, p0), (s1, p1)] = [points[k], points[k + 1]];
            // Only an axis nearer than the best surface gap so far (+ r) can improve it.
            let margin = best.map_or(f64::MAX, |b| b.distance + radius);
            if let Some(c) = self.segment_clearance(s0, p0, s1, p1, radius, tube, margin) {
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
        let (lo, hi) = (p0.inf(&p1), p0.sup(&p1));
        let vertices = self.mesh.vertices();
        let indices = self.mesh.indices();
        // Depth-first descent of the mesh's BVH, nearest child first, pruning boxes whose
        // distance to the segment's box cannot beat the best triangle so far.
        let (triangle, (gap, (axis_point, obstacle_point))) = self.mesh.bvh().find_best(
            margin,
            |node: &BvhNode, _| box_distance(lo, hi, node.mins(), node.maxs()),
            |leaf, _| {
                let [a, b, c] = *indices.get(leaf as usize)?;
                let vertex = |i: u32| vertices.get(i as usize).copied();
                Some(segment_triangle(p0, p1, vertex(a)?, vertex(b)?, vertex(c)?))
            },
        )?;
        let along = p1 - p0;
        let length2 = along.norm_squared();
        let t = if length2 > 0.0 {
            ((axis_point - p0).dot(&along) / length2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let robot_point = if gap > 0.0 {
            axis_point + (obstacle_point - axis_point) * (radius / gap)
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
}

/// Distance between two axis-aligned boxes (0 when they overlap): a lower bound of the
/// distance between anything inside them.
fn box_distance(lo: Point3<f64>, hi: Point3<f64>, mins: Point3<f64>, maxs: Point3<f64>) -> f64 {
    let mut sum = 0.0;
    for k in 0..3 {
        let gap = (mins[k] - hi[k]).max(lo[k] - maxs[k]).max(0.0);
        sum += gap * gap;
    }
    sum.sqrt()
}

/// Distance between segment p0–p1 and triangle abc, with the closest points (on the
/// segment, on the triangle). Exact: 0 where the segment crosses the triangle; otherwise
/// the closest pair has a segment end or a triangle edge in it, so it is the least of the
/// two end-to-triangle and three segment-to-edge distances.
fn segment_triangle(
    p0: Point3<f64>,
    p1: Point3<f64>,
    a: Point3<f64>,
    b: Point3<f64>,
    c: Point3<f64>,
) -> (f64, (Point3<f64>, Point3<f64>)) {
    let normal = (b - a).cross(&(c - a));
    let (d0, d1) = (normal.dot(&(p0 - a)), normal.dot(&(p1 - a)));
    // The segment's ends on opposite sides of the plane (or one on it, not both).
    if (d0 <= 0.0 && d1 >= 0.0 || d0 >= 0.0 && d1 <= 0.0) && (d0 - d1).abs() > 0.0 {
        let x = p0 + (p1 - p0) * (d0 / (d0 - d1));
        let inside = [(a, b), (b, c), (c, a)]
            .iter()
            .all(|&(u, v)| normal.dot(&(v - u).cross(&(x - u))) >= 0.0);
        if inside {
            return (0.0, (x, x));
        }
    }
    let mut best = (f64::INFINITY, (p0, a));
    let mut consider = |on_segment: Point3<f64>, on_triangle: Point3<f64>| {
        let d = (on_triangle - on_segment).norm();
        if d < best.0 {
            best = (d, (on_segment, on_triangle));
        }
    };
    for p in [p0, p1] {
        consider(p, point_triangle(p, a, b, c));
    }
    for (u, v) in [(a, b), (b, c), (c, a)] {
        let (on_segment, on_edge) = segment_segment(p0, p1, u, v);
        consider(on_segment, on_edge);
    }
    best
}

/// The point of triangle abc closest to p (Ericson, *Real-Time Collision Detection*,
/// 2005, §5.1.5: Voronoi regions of the vertices, edges and face).
fn point_triangle(p: Point3<f64>, a: Point3<f64>, b: Point3<f64>, c: Point3<f64>) -> Point3<f64> {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let scale = 1.0 / (va + vb + vc);
    a + ab * (vb * scale) + ac * (vc * scale)
}

/// The closest points of segments p1–q1 and p2–q2 (Ericson 2005, §5.1.9); the second
/// segment has positive length (a validated triangle edge).
fn segment_segment(
    p1: Point3<f64>,
    q1: Point3<f64>,
    p2: Point3<f64>,
    q2: Point3<f64>,
) -> (Point3<f64>, Point3<f64>) {
    let (d1, d2, r) = (q1 - p1, q2 - p2, p1 - p2);
    let (a, e, f) = (d1.norm_squared(), d2.norm_squared(), d2.dot(&r));
    let (s, t) = if a <= f64::MIN_POSITIVE {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        let b = d1.dot(&d2);
        let denom = a * e - b * b;
        let s = if denom > 0.0 {
            ((b * f - c * e) / denom).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let t = (b * s + f) / e;
        if t < 0.0 {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else if t > 1.0 {
            (((b - c) / a).clamp(0.0, 1.0), 1.0)
        } else {
            (s, t)
        }
    };
    (p1 + d1 * s, p2 + d2 * t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Isometry3;
    use parry3d::query::distance;
    use parry3d::shape::{Segment, Triangle};

    /// The closed-form segment–triangle distance against parry's GJK on seeded random
    /// pairs, near and crossing ones included.
    #[test]
    fn segment_triangle_matches_gjk() {
        let mut rng = microkin_rng::SplitMix64::new(11);
        let mut uniform = |lo: f64, hi: f64| rng.uniform(lo, hi);
        let mut crossing = 0;
        for _ in 0..5000 {
            let mut point =
                || Point3::new(uniform(-1.0, 1.0), uniform(-1.0, 1.0), uniform(-1.0, 1.0));
            let (p0, p1, a, b, c) = (point(), point(), point(), point(), point());
            let (d, (on_segment, on_triangle)) = segment_triangle(p0, p1, a, b, c);
            let id = Isometry3::identity();
            let reference =
                distance(&id, &Segment::new(p0, p1), &id, &Triangle::new(a, b, c)).unwrap();
            assert!((d - reference).abs() < 1e-9, "{d} vs {reference}");
            assert!(((on_triangle - on_segment).norm() - d).abs() < 1e-12);
            crossing += usize::from(d == 0.0);
        }
        assert!(crossing > 100, "{crossing} crossing pairs");
    }
}
