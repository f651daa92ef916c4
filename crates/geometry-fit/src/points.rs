//! One circle, or one chain of sections, through points in the plane or in space: the
//! front door of `microkin fit circle` and `fit arcs`.
//!
//! Space points are fitted in their least-squares plane ([`Plane`], by SVD): projected to
//! the plane's `(u, v)` coordinates, fitted there, and lifted back, `p = o + a u + b v`.
//! A robust circle fit ([`CircleRecipe::Robust`], [`fit_circle_robust`]) then refits the
//! plane on the inliers alone and the circle geometrically on their projections, so that
//! an outlier off the plane tilts neither. The centre's per-axis σ in space is
//! `σ_k = √((u_k σ_a)² + (v_k σ_b)²)` (the in-plane correlation and the plane's own tilt
//! neglected); a straight line's direction is `t_a u + t_b v`. Units are the points'.

use nalgebra::{Point2, Point3};

use crate::{
    CircleFit, FitError, Method, Plane, RobustOptions, SectionFit, SectionOptions, fit_circle,
    fit_circle_robust, fit_sections,
};

/// Points in the plane or in space.
#[derive(Debug, Clone, PartialEq)]
pub enum Points {
    /// `(x, y)` points.
    Plane(Vec<Point2<f64>>),
    /// `(x, y, z)` points.
    Space(Vec<Point3<f64>>),
}

impl Points {
    /// The number of points.
    pub fn len(&self) -> usize {
        match self {
            Self::Plane(p) => p.len(),
            Self::Space(p) => p.len(),
        }
    }

    /// Whether there are no points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The points in fit coordinates: themselves in the plane; in space, their projections
    /// on their least-squares plane, with the plane.
    pub fn flatten(&self) -> Result<(Vec<Point2<f64>>, Option<Plane>), FitError> {
        match self {
            Self::Plane(p) => Ok((p.clone(), None)),
            Self::Space(p) => {
                let plane = Plane::fit(p)?;
                Ok((p.iter().map(|q| plane.project(q)).collect(), Some(plane)))
            }
        }
    }
}

/// How [`fit_circle_points`] fits the circle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CircleRecipe {
    /// Every point, by this method.
    Method(Method),
    /// Ignoring gross outliers: LMedS, MAD threshold and a geometric refit on the inliers.
    Robust(RobustOptions),
}

/// A circle (or line) fitted to points in the plane or in space.
#[derive(Debug, Clone, PartialEq)]
pub struct PointsCircleFit {
    /// The fit in fit coordinates: `(x, y)`, or the plane's `(u, v)` in space.
    pub fit: CircleFit,
    /// The plane of space points (refitted on the inliers of a robust fit).
    pub plane: Option<Plane>,
    /// 0-based indices of the outliers of a robust fit, ascending; `None` otherwise.
    pub outliers: Option<Vec<usize>>,
    /// Every input point in fit coordinates (outliers included).
    pub projected: Vec<Point2<f64>>,
}

impl PointsCircleFit {
    /// Every input point, outliers included.
    pub fn input_points(&self) -> usize {
        self.fit.points + self.outliers.as_ref().map_or(0, Vec::len)
    }

    /// A point of fit coordinates in the input's coordinates (2 or 3 of them).
    pub fn lift(&self, p: &Point2<f64>) -> Vec<f64> {
        match &self.plane {
            Some(plane) => plane.lift(p).coords.iter().copied().collect(),
            None => vec![p.x, p.y],
        }
    }

    /// The centre in the input's coordinates; `None` for a straight line.
    pub fn center(&self) -> Option<Vec<f64>> {
        self.fit.center.as_ref().map(|c| self.lift(c))
    }

    /// Per-axis σ of the centre in the input's coordinates (see the module docs).
    pub fn center_std(&self) -> Option<Vec<f64>> {
        let [su, sv] = self.fit.std.as_ref()?.center?;
        Some(match &self.plane {
            Some(plane) => (0..3)
                .map(|k| (plane.u[k] * su).hypot(plane.v[k] * sv))
                .collect(),
            None => vec![su, sv],
        })
    }

    /// A straight line's point and unit direction in the input's coordinates; `None` for a
    /// circle.
    pub fn line(&self) -> Option<(Vec<f64>, Vec<f64>)> {
        if !self.fit.is_line() {
            return None;
        }
        let t = self.fit.curve.tangent();
        let direction = match &self.plane {
            Some(plane) => (plane.u * t.x + plane.v * t.y).iter().copied().collect(),
            None => vec![t.x, t.y],
        };
        Some((self.lift(&self.fit.curve.anchor), direction))
    }
}

/// Fits one circle (or line) to `points` as `recipe` says: see the module docs.
///
/// ```
/// use geometry_fit::{CircleRecipe, Points, RobustOptions, fit_circle_points};
/// use nalgebra::Point3;
/// // radius 2 about (0, 5, 1) in the plane y = 5, one bad click 1 unit outward
/// let mut points: Vec<_> = (0..16)
///     .map(|i| { let a = 0.2 * i as f64; Point3::new(2.0 * a.cos(), 5.0, 1.0 + 2.0 * a.sin()) })
///     .collect();
/// let outward = 0.5 * (points[4] - Point3::new(0.0, 5.0, 1.0));
/// points[4] += outward;
/// let recipe = CircleRecipe::Robust(RobustOptions::default());
/// let found = fit_circle_points(&Points::Space(points), &recipe).unwrap();
/// assert_eq!(found.outliers, Some(vec![4]));
/// assert!((found.fit.radius.unwrap() - 2.0).abs() < 1e-9);
/// assert!((found.plane.unwrap().normal.y - 1.0).abs() < 1e-9);
/// let c = found.center().unwrap();
/// assert!(c[0].abs() < 1e-9 && (c[1] - 5.0).abs() < 1e-9 && (c[2] - 1.0).abs() < 1e-9);
/// ```
pub fn fit_circle_points(
    points: &Points,
    recipe: &CircleRecipe,
) -> Result<PointsCircleFit, FitError> {
    let (projected, plane) = points.flatten()?;
    let (fit, outliers) = match recipe {
        CircleRecipe::Robust(options) => {
            let robust = fit_circle_robust(&projected, options)?;
            (robust.fit, Some(robust.outliers))
        }
        CircleRecipe::Method(method) => (fit_circle(&projected, *method)?, None),
    };
    match (points, &outliers) {
        (Points::Space(p), Some(out)) if !out.is_empty() => {
            let kept: Vec<Point3<f64>> = p
                .iter()
                .enumerate()
                .filter(|(i, _)| !out.contains(i))
                .map(|(_, q)| *q)
                .collect();
            let plane = Plane::fit(&kept)?;
            let kept_flat: Vec<_> = kept.iter().map(|q| plane.project(q)).collect();
            Ok(PointsCircleFit {
                fit: fit_circle(&kept_flat, Method::Geometric)?,
                plane: Some(plane),
                outliers,
                projected: p.iter().map(|q| plane.project(q)).collect(),
            })
        }
        _ => Ok(PointsCircleFit {
            fit,
            plane,
            outliers,
            projected,
        }),
    }
}

/// A chain of sections fitted to ordered points in the plane or in space.
#[derive(Debug, Clone, PartialEq)]
pub struct PointsSectionFit {
    /// The sections in fit coordinates (`found.points`: the kept points, projected).
    pub found: SectionFit,
    /// The plane of space points.
    pub plane: Option<Plane>,
}

/// Fits the sections `options` asks for ([`fit_sections`]) to ordered points, in their
/// plane for space points.
///
/// ```
/// use geometry_fit::{Points, SectionCount, SectionOptions, fit_sections_points};
/// use nalgebra::Point3;
/// // a quarter turn of radius 10 in the plane z = 2
/// let points: Vec<_> = (0..=40)
///     .map(|i| { let a = 0.04 * i as f64; Point3::new(10.0 * a.sin(), 10.0 - 10.0 * a.cos(), 2.0) })
///     .collect();
/// let options = SectionOptions { count: SectionCount::Fixed(1), ..SectionOptions::default() };
/// let chain = fit_sections_points(&Points::Space(points), &options).unwrap();
/// assert!((chain.found.fit.sections[0].curvature.abs() - 0.1).abs() < 1e-9);
/// assert!((chain.plane.unwrap().normal.z - 1.0).abs() < 1e-9);
/// ```
pub fn fit_sections_points(
    points: &Points,
    options: &SectionOptions,
) -> Result<PointsSectionFit, FitError> {
    let (flat, plane) = points.flatten()?;
    Ok(PointsSectionFit {
        found: fit_sections(&flat, options)?,
        plane,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SplitMix64;
    use nalgebra::Vector3;

    /// `n` points on a circle of radius `r` about `c` in the plane spanned by `a`, `b`
    /// (orthonormal), over 2 rad, with seeded radial noise of ±0.01.
    fn space_arc(
        c: Point3<f64>,
        a: Vector3<f64>,
        b: Vector3<f64>,
        r: f64,
        n: usize,
    ) -> Vec<Point3<f64>> {
        let mut rng = SplitMix64::new(11);
        (0..n)
            .map(|i| {
                let t = 2.0 * i as f64 / n as f64;
                let rr = r + 0.02 * (rng.next_f64() - 0.5);
                c + rr * (t.cos() * a + t.sin() * b)
            })
            .collect()
    }

    #[test]
    fn plane_points_match_the_two_dimensional_fit() {
        let p: Vec<_> = (0..9)
            .map(|i| Point2::new(3.0 * (0.2 * i as f64).cos(), 3.0 * (0.2 * i as f64).sin()))
            .collect();
        let found = fit_circle_points(
            &Points::Plane(p.clone()),
            &CircleRecipe::Method(Method::Hyper),
        )
        .unwrap();
        assert_eq!(found.fit, fit_circle(&p, Method::Hyper).unwrap());
        assert!(found.plane.is_none() && found.outliers.is_none());
        assert_eq!(found.center().unwrap().len(), 2);
        assert_eq!(
            found.center_std().unwrap(),
            found.fit.std.unwrap().center.unwrap().to_vec()
        );
    }

    #[test]
    fn a_robust_space_fit_refits_the_plane_on_the_inliers() {
        let s = 0.5_f64.sqrt();
        let (a, b) = (Vector3::new(s, s, 0.0), Vector3::new(0.0, 0.0, 1.0));
        let c = Point3::new(1.0, -2.0, 3.0);
        let mut p = space_arc(c, a, b, 4.0, 30);
        let normal = a.cross(&b);
        let radial = (p[10] - c).normalize();
        p[10] += 1.0 * radial + 0.5 * normal; // a bad point, partly off the plane
        let found = fit_circle_points(
            &Points::Space(p.clone()),
            &CircleRecipe::Robust(RobustOptions::default()),
        )
        .unwrap();
        assert_eq!(found.outliers, Some(vec![10]));
        let plane = found.plane.unwrap();
        assert!(
            plane.normal.cross(&normal).norm() < 5e-3,
            "{:?}",
            plane.normal
        );
        let centre = found.center().unwrap();
        assert!((Point3::new(centre[0], centre[1], centre[2]) - c).norm() < 1e-2);
        assert!((found.fit.radius.unwrap() - 4.0).abs() < 1e-2);
        assert_eq!(found.projected.len(), 30);
        assert_eq!(found.input_points(), 30);
        // the plane fitted to every point is tilted more by the outlier
        let tilt = |n: Vector3<f64>| n.cross(&normal).norm();
        assert!(tilt(Plane::fit(&p).unwrap().normal) > 2.0 * tilt(plane.normal));
        // lifted σ: the in-plane σ along the plane's axes, per space axis
        let [su, sv] = found.fit.std.unwrap().center.unwrap();
        let lifted = found.center_std().unwrap();
        for (k, sigma) in lifted.iter().enumerate() {
            let expected = ((plane.u[k] * su).powi(2) + (plane.v[k] * sv).powi(2)).sqrt();
            assert!((sigma - expected).abs() <= 1e-12 * expected.max(1e-300));
        }
    }

    #[test]
    fn straight_space_points_give_a_line_along_them() {
        let d = Vector3::new(1.0, 2.0, 2.0) / 3.0;
        let mut p: Vec<_> = (0..10)
            .map(|i| Point3::new(1.0, 0.0, -1.0) + i as f64 * d)
            .collect();
        p[3].x += 1e-9; // not exactly collinear, so that a plane exists
        p[6].y -= 1e-9;
        let found =
            fit_circle_points(&Points::Space(p), &CircleRecipe::Method(Method::Geometric)).unwrap();
        let (_, direction) = found.line().unwrap();
        let dir = Vector3::new(direction[0], direction[1], direction[2]);
        assert!(dir.cross(&d).norm() < 1e-6, "{dir:?}");
        assert!(found.center().is_none());
    }

    #[test]
    fn too_few_or_bad_points_are_bad_input() {
        let two = Points::Space(vec![Point3::origin(), Point3::new(1.0, 0.0, 0.0)]);
        assert!(
            fit_circle_points(&two, &CircleRecipe::Method(Method::Kasa))
                .unwrap_err()
                .is_bad_input()
        );
        let nan = Points::Plane(vec![
            Point2::new(f64::NAN, 0.0),
            Point2::origin(),
            Point2::new(1.0, 1.0),
        ]);
        assert!(
            fit_circle_points(&nan, &CircleRecipe::Method(Method::Kasa))
                .unwrap_err()
                .is_bad_input()
        );
        let empty = Points::Plane(Vec::new());
        assert!(empty.is_empty());
        assert!(fit_sections_points(&empty, &SectionOptions::default()).is_err());
    }
}
