//! The solids scenes are made of: a tube's outer surface swept along frames, a UV sphere,
//! a unit cylinder (for hexapod legs, placed by a node's transform) and a convex polygon.
//!
//! A tube surface puts a ring of `m` vertices p + R·(cos(2πk/m)·x + sin(2πk/m)·y) at the
//! frames (x, y their first two axes) where the tangent z has turned by [`RING_TURN`] since
//! the last ring, and at both ends (a straight stretch is one cylinder; the chord of an arc
//! of bend radius ρ between two rings is within ρ·(1 − cos(RING_TURN/2)) ≈ 3.4e-4·ρ of it),
//! joins consecutive rings by quads split in two
//! triangles and closes both ends by a fan over the end ring's own vertices, so the mesh is
//! closed and every vertex lies at the outer radius R from the frames' origins (a hollow
//! tube's bore is not visible from outside and is not drawn; `ctr shape --mesh` writes it).
//! Triangles are counter-clockwise seen from outside.

use std::f64::consts::TAU;

use nalgebra::{Isometry3, Point3, Vector3};

/// Vertices and triangles.
pub type Solid = (Vec<Point3<f64>>, Vec<[u32; 3]>);

/// The largest turn of the tangent between two rings of a tube surface (rad): 3°.
pub const RING_TURN: f64 = 3.0 * std::f64::consts::PI / 180.0;

/// The indices of the `frames` that carry a ring: the first, the last, and each one past
/// which the tangent would have turned by more than [`RING_TURN`] since the last ring.
fn ring_frames(frames: &[Isometry3<f64>]) -> Vec<usize> {
    let tangent = |f: &Isometry3<f64>| f.rotation * Vector3::z();
    let Some(last) = frames.len().checked_sub(1) else {
        return Vec::new();
    };
    let mut rings = vec![0];
    let mut previous = tangent(&frames[0]);
    for k in 1..last {
        if previous.angle(&tangent(&frames[k + 1])) > RING_TURN {
            rings.push(k);
            previous = tangent(&frames[k]);
        }
    }
    if last > 0 {
        rings.push(last);
    }
    rings
}

fn index(i: usize) -> u32 {
    u32::try_from(i).unwrap_or(u32::MAX)
}

/// The outer surface of a tube of `radius` along `frames` (module docs), `m` ≥ 3 vertices
/// per ring; fewer than two frames give nothing.
pub fn tube_surface(frames: &[Isometry3<f64>], radius: f64, m: usize) -> Solid {
    let m = m.max(3);
    if frames.len() < 2 {
        return (Vec::new(), Vec::new());
    }
    let frames: Vec<&Isometry3<f64>> = ring_frames(frames)
        .into_iter()
        .map(|k| &frames[k])
        .collect();
    let mut vertices = Vec::with_capacity(frames.len() * m);
    let mut triangles = Vec::with_capacity(2 * frames.len() * m);
    // The ring's directions, the same for every frame.
    let ring: Vec<(f64, f64)> = (0..m)
        .map(|k| {
            let (s, c) = (TAU * k as f64 / m as f64).sin_cos();
            (radius * c, radius * s)
        })
        .collect();
    for frame in &frames {
        let rotation = frame.rotation.to_rotation_matrix();
        let (x, y) = (rotation.matrix().column(0), rotation.matrix().column(1));
        let centre = frame.translation.vector;
        vertices.extend(
            ring.iter()
                .map(|&(c, s)| Point3::from(centre + x * c + y * s)),
        );
    }
    for ring in 0..frames.len() - 1 {
        let (a, b) = (ring * m, (ring + 1) * m);
        for k in 0..m {
            let k1 = (k + 1) % m;
            triangles.push([a + k, a + k1, b + k1].map(index));
            triangles.push([a + k, b + k1, b + k].map(index));
        }
    }
    let last = (frames.len() - 1) * m;
    for k in 1..m - 1 {
        // The first ring faces −z (backwards), the last +z.
        triangles.push([0, k + 1, k].map(index));
        triangles.push([last, last + k, last + k + 1].map(index));
    }
    (vertices, triangles)
}

/// A UV sphere of `radius` about `centre`, `n` ≥ 3 segments around and `n / 2` bands.
pub fn sphere(centre: &Point3<f64>, radius: f64, n: usize) -> Solid {
    let n = n.max(3);
    let bands = (n / 2).max(2);
    let mut vertices = vec![centre + Vector3::new(0.0, 0.0, -radius)];
    for b in 1..bands {
        let polar = std::f64::consts::PI * b as f64 / bands as f64;
        let (sp, cp) = polar.sin_cos();
        for k in 0..n {
            let (s, c) = (TAU * k as f64 / n as f64).sin_cos();
            vertices.push(centre + radius * Vector3::new(sp * c, sp * s, -cp));
        }
    }
    vertices.push(centre + Vector3::new(0.0, 0.0, radius));
    let top = vertices.len() - 1;
    let ring = |b: usize, k: usize| 1 + (b - 1) * n + k % n;
    let mut triangles = Vec::new();
    for k in 0..n {
        triangles.push([0, ring(1, k + 1), ring(1, k)].map(index));
        for b in 1..bands - 1 {
            triangles.push([ring(b, k), ring(b, k + 1), ring(b + 1, k + 1)].map(index));
            triangles.push([ring(b, k), ring(b + 1, k + 1), ring(b + 1, k)].map(index));
        }
        triangles.push([top, ring(bands - 1, k), ring(bands - 1, k + 1)].map(index));
    }
    (vertices, triangles)
}

/// A cylinder of radius 1 from z = 0 to z = 1, `m` sides: scaled and placed by a node's
/// transform.
pub fn unit_cylinder(m: usize) -> Solid {
    let frames = [Isometry3::identity(), Isometry3::translation(0.0, 0.0, 1.0)];
    tube_surface(&frames, 1.0, m)
}

/// A convex polygon through `corners` (in order), as a fan from the first.
pub fn polygon(corners: &[Point3<f64>]) -> Solid {
    let triangles = (1..corners.len().saturating_sub(1))
        .map(|k| [0, k, k + 1].map(index))
        .collect();
    (corners.to_vec(), triangles)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every edge of a closed, consistently oriented mesh is used once in each direction.
    fn closed(triangles: &[[u32; 3]]) -> bool {
        let mut edges = std::collections::HashMap::new();
        for t in triangles {
            for k in 0..3 {
                *edges.entry((t[k], t[(k + 1) % 3])).or_insert(0) += 1;
            }
        }
        edges
            .iter()
            .all(|(&(a, b), &n)| n == 1 && edges.get(&(b, a)) == Some(&1))
    }

    /// Volume by the divergence theorem (positive when oriented outward).
    fn volume((v, t): &Solid) -> f64 {
        t.iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| v[i as usize].coords);
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum()
    }

    /// A straight stretch then a quarter circle of bend radius 0.05 m in 200 frames each:
    /// the straight part is one cylinder, the arc has a ring every 3° at most, and every
    /// vertex is at the radius from its frame.
    #[test]
    fn rings_stand_where_the_tangent_turns() {
        let mut frames: Vec<Isometry3<f64>> = (0..200)
            .map(|k| Isometry3::translation(0.0, 0.0, 0.1 * f64::from(k) / 199.0))
            .collect();
        let rho = 0.05;
        for k in 1..=200 {
            let theta = std::f64::consts::FRAC_PI_2 * f64::from(k) / 200.0;
            let position = Vector3::new(rho * (1.0 - theta.cos()), 0.0, 0.1 + rho * theta.sin());
            let rotation = nalgebra::UnitQuaternion::from_axis_angle(&Vector3::y_axis(), theta);
            frames.push(Isometry3::from_parts(position.into(), rotation));
        }
        let rings = ring_frames(&frames);
        // The straight stretch and the arc's first 3° are one cylinder.
        assert!(
            rings[0] == 0 && (200..=206).contains(&rings[1]),
            "{rings:?}"
        );
        assert_eq!(*rings.last().unwrap(), frames.len() - 1);
        let tangent = |k: usize| frames[k].rotation * Vector3::z();
        for pair in rings.windows(2) {
            assert!(tangent(pair[0]).angle(&tangent(pair[1])) <= RING_TURN + 1e-12);
        }
        // 90° in steps of at most 3° (each step a whole number of 0.45° frames).
        assert!((31..=35).contains(&(rings.len() - 2)), "{}", rings.len());
        let (vertices, triangles) = tube_surface(&frames, 1e-3, 16);
        assert!(closed(&triangles));
        assert_eq!(vertices.len(), rings.len() * 16);
        for (r, ring) in vertices.chunks(16).zip(&rings) {
            for v in r {
                let d = (v.coords - frames[*ring].translation.vector).norm();
                assert!((d - 1e-3).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn a_straight_tube_is_a_closed_prism_of_the_polygon_area() {
        let m = 32;
        let frames: Vec<_> = (0..=4)
            .map(|k| Isometry3::translation(0.0, 0.0, 0.01 * f64::from(k)))
            .collect();
        let solid = tube_surface(&frames, 1e-3, m);
        assert!(closed(&solid.1));
        let polygon_area = 0.5 * m as f64 * 1e-6 * (TAU / m as f64).sin();
        let expected = polygon_area * 0.04;
        assert!((volume(&solid) - expected).abs() < 1e-9 * expected.max(1.0));
        assert!(volume(&solid) > 0.0);
    }

    #[test]
    fn the_sphere_and_the_cylinder_are_closed_and_outward() {
        let s = sphere(&Point3::new(1.0, 2.0, 3.0), 0.5, 16);
        assert!(closed(&s.1));
        assert!(volume(&s) > 0.0 && volume(&s) < 4.0 / 3.0 * std::f64::consts::PI * 0.125);
        for p in &s.0 {
            assert!(((p - Point3::new(1.0, 2.0, 3.0)).norm() - 0.5).abs() < 1e-12);
        }
        let c = unit_cylinder(12);
        assert!(closed(&c.1) && volume(&c) > 0.0);
    }
}
