//! Triangle meshes of tubes swept along a backbone (the `extrude.m` of the original course
//! material, MODELS §1).
//!
//! A ring of `m` vertices, p + r·(cos(2πk/m)·x + sin(2πk/m)·y) with x, y the frame's first
//! two axes, is placed at every frame; consecutive rings are joined by quads split into two
//! triangles. A hollow tube has an outer surface (radius R, normals outward), an inner
//! surface (radius r, normals toward the axis) and annular end caps; r = 0 gives a solid
//! rod with disc caps. With twist-free (Bishop) frames the rings never rotate about the
//! tangent, so the quads never shear (no twist) and stay open (no pinch) as long as the
//! radius is below the radius of curvature 1/|κ|. The mesh is closed and consistently
//! oriented: every edge is used once in each direction, by exactly two triangles.
//! Lengths are in the units of the frames (metres for chains).

use nalgebra::{Isometry3, Point3, Vector3};

use crate::ArcChain;

/// An indexed triangle mesh; each triangle lists vertex indices counter-clockwise seen
/// from outside.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriMesh {
    /// Vertex positions.
    pub vertices: Vec<Point3<f64>>,
    /// Triangles as indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    /// An empty mesh.
    pub fn new() -> Self {
        Self::default()
    }

    /// Whether the mesh has no triangles.
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }

    /// Appends `other` (its indices shifted past this mesh's vertices), e.g. to write
    /// several tubes into one file.
    pub fn append(&mut self, other: &TriMesh) {
        let offset = self.vertex_index(self.vertices.len());
        self.vertices.extend_from_slice(&other.vertices);
        self.triangles
            .extend(other.triangles.iter().map(|t| t.map(|i| i + offset)));
    }

    /// The unit normal of triangle `t` (zero for a degenerate triangle).
    pub fn normal(&self, t: usize) -> Vector3<f64> {
        let [a, b, c] = self.triangles[t].map(|i| self.vertices[i as usize]);
        (b - a)
            .cross(&(c - a))
            .try_normalize(0.0)
            .unwrap_or_default()
    }

    /// The enclosed volume by the divergence theorem (positive for an outward-oriented
    /// closed mesh).
    pub fn signed_volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.vertices[i as usize].coords);
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum()
    }

    fn vertex_index(&self, i: usize) -> u32 {
        assert!(
            u32::try_from(i).is_ok(),
            "a TriMesh holds at most 2³² vertices"
        );
        i as u32
    }

    /// Adds a ring of `m` vertices of radius `radius` around `frame`; returns its first index.
    fn ring(&mut self, frame: &Isometry3<f64>, radius: f64, m: usize) -> u32 {
        let first = self.vertex_index(self.vertices.len() + m);
        let first = first - m as u32;
        let x = frame.rotation * Vector3::x();
        let y = frame.rotation * Vector3::y();
        let centre = Point3::from(frame.translation.vector);
        self.vertices.extend((0..m).map(|k| {
            let (s, c) = (std::f64::consts::TAU * k as f64 / m as f64).sin_cos();
            centre + (x * c + y * s) * radius
        }));
        first
    }

    /// Joins ring `a` to ring `b` (both of `m` vertices); normals point away from the axis
    /// when `outward`, toward it otherwise.
    fn join(&mut self, a: u32, b: u32, m: u32, outward: bool) {
        for k in 0..m {
            let k1 = (k + 1) % m;
            let (a0, a1, b0, b1) = (a + k, a + k1, b + k, b + k1);
            if outward {
                self.triangles.push([a0, a1, b0]);
                self.triangles.push([a1, b1, b0]);
            } else {
                self.triangles.push([a0, b0, a1]);
                self.triangles.push([a1, b0, b1]);
            }
        }
    }
}

/// The most triangles a swept mesh is built with: 5·10⁶ is 250 MB of binary STL (and
/// twice that in memory while it is encoded).
pub const MAX_MESH_TRIANGLES: u64 = 5_000_000;

/// An upper bound on the triangles [`sweep_tube`] makes through `rings` frames with
/// `radial_segments` per ring: two per segment and ring (the outer wall, and the bore of a
/// `hollow` tube), and the caps.
///
/// ```
/// use ctr_kinematics::{swept_triangles, sweep_tube};
/// use nalgebra::Isometry3;
/// let frames = [Isometry3::identity(), Isometry3::translation(0.0, 0.0, 1.0)];
/// let mesh = sweep_tube(&frames, 0.1, 0.05, 8);
/// assert!(mesh.triangles.len() as u64 <= swept_triangles(2, true, 8));
/// ```
pub fn swept_triangles(rings: u64, hollow: bool, radial_segments: usize) -> u64 {
    let walls = if hollow { 2 } else { 1 };
    rings
        .saturating_mul(walls)
        .saturating_add(2)
        .saturating_mul(2 * radial_segments as u64)
}

/// Sweeps a tube of `outer_radius` and `inner_radius` (0 for a solid rod) along `frames`,
/// with `radial_segments` vertices per ring, closed by end caps; see the module docs.
/// Fewer than two frames give an empty mesh.
///
/// # Panics
/// If `radial_segments < 3`, or unless 0 ≤ `inner_radius` < `outer_radius` < ∞ (caller
/// bugs: validate user input before).
///
/// ```
/// use ctr_kinematics::sweep_tube;
/// use nalgebra::{Isometry3, Vector3};
/// let frames = [Isometry3::identity(), Isometry3::translation(0.0, 0.0, 0.01)];
/// let tube = sweep_tube(&frames, 0.5e-3, 0.3e-3, 16);
/// assert_eq!(tube.vertices.len(), 4 * 16);
/// assert!(tube.signed_volume() > 0.0);
/// ```
pub fn sweep_tube(
    frames: &[Isometry3<f64>],
    outer_radius: f64,
    inner_radius: f64,
    radial_segments: usize,
) -> TriMesh {
    assert!(
        radial_segments >= 3,
        "a tube needs at least 3 radial segments"
    );
    assert!(
        outer_radius.is_finite() && inner_radius >= 0.0 && inner_radius < outer_radius,
        "tube radii must satisfy 0 ≤ inner ({inner_radius}) < outer ({outer_radius}) < ∞"
    );
    let mut mesh = TriMesh::new();
    let (first, last) = match frames {
        [first, .., last] => (first, last),
        _ => return mesh,
    };
    let m = radial_segments;
    let mu = mesh.vertex_index(m);
    let outer: Vec<u32> = frames
        .iter()
        .map(|f| mesh.ring(f, outer_radius, m))
        .collect();
    for pair in outer.windows(2) {
        mesh.join(pair[0], pair[1], mu, true);
    }
    let (o0, o1) = (outer[0], outer[outer.len() - 1]);
    if inner_radius > 0.0 {
        let inner: Vec<u32> = frames
            .iter()
            .map(|f| mesh.ring(f, inner_radius, m))
            .collect();
        for pair in inner.windows(2) {
            mesh.join(pair[0], pair[1], mu, false);
        }
        // Annular caps: the start one faces −z, the end one +z.
        let (i0, i1) = (inner[0], inner[inner.len() - 1]);
        for k in 0..mu {
            let k1 = (k + 1) % mu;
            mesh.triangles.push([o0 + k, i0 + k, o0 + k1]);
            mesh.triangles.push([o0 + k1, i0 + k, i0 + k1]);
            mesh.triangles.push([o1 + k, o1 + k1, i1 + k]);
            mesh.triangles.push([o1 + k1, i1 + k1, i1 + k]);
        }
    } else {
        let c0 = mesh.vertex_index(mesh.vertices.len());
        mesh.vertices.push(Point3::from(first.translation.vector));
        mesh.vertices.push(Point3::from(last.translation.vector));
        let c1 = c0 + 1;
        for k in 0..mu {
            let k1 = (k + 1) % mu;
            mesh.triangles.push([c0, o0 + k1, o0 + k]);
            mesh.triangles.push([c1, o1 + k, o1 + k1]);
        }
    }
    mesh
}

impl ArcChain {
    /// Twist-free frames on [s0, s1] (clamped to the chain) for sweeping: `length_segments`
    /// equal steps (at least 1) plus every arc boundary inside the range, so that no
    /// segment cuts a corner between arcs. Coincident stations are kept once. `out` is
    /// cleared first.
    pub fn frames_between(
        &self,
        s0: f64,
        s1: f64,
        length_segments: usize,
        out: &mut Vec<Isometry3<f64>>,
    ) {
        out.clear();
        let total = self.total_length();
        let (a, b) = (s0.clamp(0.0, total), s1.clamp(0.0, total));
        let (a, b) = (a.min(b), a.max(b));
        let n = length_segments.max(1);
        let tolerance = 1e-12 * total.max(f64::MIN_POSITIVE);
        let mut stations: Vec<f64> = (0..=n)
            .map(|k| a + (b - a) * k as f64 / n as f64)
            .chain(
                (1..self.len())
                    .map(|j| self.arc_start(j))
                    .filter(|&s| s > a && s < b),
            )
            .collect();
        stations.sort_by(f64::total_cmp);
        stations.dedup_by(|x, y| (*x - *y).abs() <= tolerance);
        out.extend(stations.into_iter().map(|s| self.bishop_frame_at(s)));
    }

    /// The mesh of a tube covering [s0, s1] of the backbone: [`Self::frames_between`]
    /// then [`sweep_tube`] (same panics). An empty range gives an empty mesh.
    pub fn tube_mesh(
        &self,
        (s0, s1): (f64, f64),
        length_segments: usize,
        outer_radius: f64,
        inner_radius: f64,
        radial_segments: usize,
    ) -> TriMesh {
        let mut frames = Vec::new();
        self.frames_between(s0, s1, length_segments, &mut frames);
        sweep_tube(&frames, outer_radius, inner_radius, radial_segments)
    }
}
