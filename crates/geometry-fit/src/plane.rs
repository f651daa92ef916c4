//! Circles in space: the plane of the points by the SVD of the centred N×3 coordinates
//! (the eigenvectors of their 3×3 scatter matrix), a 2-D fit in that plane, lifted back.
//!
//! With singular values σ₁ ≥ σ₂ ≥ σ₃, the normal is the direction of σ₃; the plane is
//! ill-defined when the points are nearly straight (σ₂ ≤ 10⁻⁶ σ₁) or their out-of-plane
//! scatter is not small against their in-plane bend (σ₃ > 0.1 σ₂).

use nalgebra::{Matrix3, Point2, Point3, SymmetricEigen, Vector3};

use crate::FitError;
use crate::fit::{CircleFit, Method, fit_circle};

/// The least-squares plane of a set of points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// The centroid.
    pub origin: Point3<f64>,
    /// In-plane axis along the largest spread.
    pub u: Vector3<f64>,
    /// In-plane axis `normal × u`.
    pub v: Vector3<f64>,
    /// Unit normal (sign chosen so that its largest component is positive).
    pub normal: Vector3<f64>,
    /// Singular values of the centred coordinates, descending.
    pub singular_values: [f64; 3],
    /// RMS distance of the points from the plane.
    pub rms_distance: f64,
}

impl Plane {
    /// The plane of `points` (at least 3, finite, not all equal).
    pub fn fit(points: &[Point3<f64>]) -> Result<Self, FitError> {
        if points.len() < 3 {
            return Err(FitError::TooFewPoints {
                found: points.len(),
                needed: 3,
            });
        }
        if let Some(index) = points
            .iter()
            .position(|p| !p.coords.iter().all(|c| c.is_finite()))
        {
            return Err(FitError::NonFinite { index });
        }
        let n = points.len() as f64;
        let origin = Point3::from(points.iter().map(|p| p.coords).sum::<Vector3<f64>>() / n);
        let scatter = points.iter().fold(Matrix3::zeros(), |s, p| {
            let d = p - origin;
            s + d * d.transpose()
        });
        if scatter.trace().is_nan() || scatter.trace() <= 0.0 {
            return Err(FitError::Degenerate {
                reason: "all points are equal",
            });
        }
        let eigen = SymmetricEigen::new(scatter);
        let mut order = [0, 1, 2];
        order.sort_by(|&a, &b| eigen.eigenvalues[b].total_cmp(&eigen.eigenvalues[a]));
        let axis = |k: usize| eigen.eigenvectors.column(order[k]).into_owned();
        let mut normal = axis(2);
        if normal
            .iter()
            .fold(0.0_f64, |m, c| if c.abs() > m.abs() { *c } else { m })
            < 0.0
        {
            normal = -normal;
        }
        let u = axis(0);
        let v = normal.cross(&u);
        let singular_values = order.map(|k| eigen.eigenvalues[k].max(0.0).sqrt());
        let rms_distance = (points
            .iter()
            .map(|p| (p - origin).dot(&normal).powi(2))
            .sum::<f64>()
            / n)
            .sqrt();
        Ok(Self {
            origin,
            u,
            v,
            normal,
            singular_values,
            rms_distance,
        })
    }

    /// Whether the plane is poorly determined by the points (see the module docs).
    pub fn is_ill_defined(&self) -> bool {
        let [s1, s2, s3] = self.singular_values;
        s2 <= 1e-6 * s1 || s3 > 0.1 * s2
    }

    /// In-plane coordinates of `p` (projected onto the plane).
    pub fn project(&self, p: &Point3<f64>) -> Point2<f64> {
        let d = p - self.origin;
        Point2::new(d.dot(&self.u), d.dot(&self.v))
    }

    /// The space point of in-plane coordinates `q`.
    pub fn lift(&self, q: &Point2<f64>) -> Point3<f64> {
        self.origin + q.x * self.u + q.y * self.v
    }
}

/// A circle fitted to points in space.
#[derive(Debug, Clone, PartialEq)]
pub struct SpaceCircleFit {
    /// The plane of the points.
    pub plane: Plane,
    /// The fit in the plane's (u, v) coordinates.
    pub fit: CircleFit,
    /// The centre in space; `None` for a straight line.
    pub center: Option<Point3<f64>>,
}

/// Fits a circle to 3-D points: plane by SVD, `method` in the plane.
///
/// ```
/// use geometry_fit::{fit_circle_3d, Method};
/// use nalgebra::Point3;
/// let points: Vec<_> = (0..8)
///     .map(|i| { let a = 0.3 * i as f64; Point3::new(2.0 * a.cos(), 5.0, 1.0 + 2.0 * a.sin()) })
///     .collect();
/// let fit = fit_circle_3d(&points, Method::Geometric).unwrap();
/// assert!((fit.fit.radius.unwrap() - 2.0).abs() < 1e-9);
/// assert!((fit.plane.normal.y - 1.0).abs() < 1e-9);
/// assert!((fit.center.unwrap() - Point3::new(0.0, 5.0, 1.0)).norm() < 1e-9);
/// ```
pub fn fit_circle_3d(points: &[Point3<f64>], method: Method) -> Result<SpaceCircleFit, FitError> {
    let plane = Plane::fit(points)?;
    let flat: Vec<Point2<f64>> = points.iter().map(|p| plane.project(p)).collect();
    let fit = fit_circle(&flat, method)?;
    let center = fit.center.map(|c| plane.lift(&c));
    Ok(SpaceCircleFit { plane, fit, center })
}
