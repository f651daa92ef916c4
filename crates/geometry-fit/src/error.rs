//! The crate's one error type: why a fit, a trace or a grid could not be computed.
//!
//! [`FitError::is_bad_input`] sorts the variants into what the caller gave wrongly (bad
//! input: fix the data or the options) and what the numerics could not do with valid input
//! (a numerical failure: try other options).

/// Why a fit, a trace or a grid measurement could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FitError {
    /// Fewer points than the model has parameters.
    #[error("{found} points given, at least {needed} needed")]
    TooFewPoints {
        /// Points given.
        found: usize,
        /// Points needed.
        needed: usize,
    },
    /// A coordinate of point `index` (0-based) is NaN or infinite.
    #[error("point {index} has a coordinate that is not a finite number")]
    NonFinite {
        /// 0-based index of the point.
        index: usize,
    },
    /// Fewer distinct locations among the points than the model has parameters (points
    /// closer than [`crate::DISTINCT`] of the points' RMS spread count as one).
    #[error(
        "the points lie at only {found} distinct places, at least {needed} needed (points \
         closer than 1e-9 of the points' spread count as one)"
    )]
    TooFewDistinct {
        /// Distinct locations found (counting stops at `needed`).
        found: usize,
        /// Distinct locations needed.
        needed: usize,
    },
    /// The points are not in order along the curve: point `index` (0-based) lies `behind`
    /// (the points' unit) before a point that precedes it.
    #[error(
        "the points are not in order along the curve: point {index} (0-based) lies \
         {behind:.3e} behind an earlier point; give the points in order from one end of the \
         curve to the other"
    )]
    Unordered {
        /// 0-based index of the point.
        index: usize,
        /// How far behind (along the fitted curve).
        behind: f64,
    },
    /// The points do not determine the model (all equal, or too few distinct points).
    #[error("the points do not determine a fit: {reason}")]
    Degenerate {
        /// What is degenerate.
        reason: &'static str,
    },
    /// The points are collinear and the method cannot represent a straight line (Kåsa).
    #[error(
        "the points are collinear and the {method} fit cannot represent a straight line; use \
         the geometric, Pratt, Taubin or Hyper fit"
    )]
    Collinear {
        /// The method that failed.
        method: &'static str,
    },
    /// An iterative fit did not converge.
    #[error("the {what} did not converge in {iterations} iterations (RMS residual {rms:e})")]
    NotConverged {
        /// What was being fitted.
        what: &'static str,
        /// Iterations done.
        iterations: usize,
        /// RMS residual reached.
        rms: f64,
    },
    /// An option is outside its valid range.
    #[error("{name}: expected {expected}, got {value}")]
    InvalidOption {
        /// The option's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is valid.
        expected: &'static str,
    },
    /// A pixel buffer does not hold width × height values.
    #[error("pixel buffer holds {len} values, a {width}×{height} image needs {}", .width * .height)]
    BufferSize {
        /// Image width (pixels).
        width: usize,
        /// Image height (pixels).
        height: usize,
        /// Values in the buffer.
        len: usize,
    },
    /// The image has no pixels.
    #[error("the image has no pixels")]
    EmptyImage,
    /// A waypoint lies outside the image.
    #[error(
        "point ({x}, {y}) lies outside the {width}×{height} image (x in 0..{}, y in 0..{})",
        .width.saturating_sub(1),
        .height.saturating_sub(1)
    )]
    PointOutside {
        /// The point's x (pixels).
        x: f64,
        /// The point's y (pixels).
        y: f64,
        /// Image width (pixels).
        width: usize,
        /// Image height (pixels).
        height: usize,
    },
    /// Fewer than two waypoints were given.
    #[error("{given} waypoint(s) given, a trace needs a start and an end")]
    TooFewWaypoints {
        /// How many were given.
        given: usize,
    },
    /// Two consecutive waypoints are the same pixel: the trace between them has no length.
    #[error(
        "waypoints {} and {index} are the same point ({}, {}): a trace needs a start and an \
         end at different places",
        .index - 1,
        .point[0],
        .point[1]
    )]
    CoincidentWaypoints {
        /// 0-based index of the second of the two waypoints.
        index: usize,
        /// The point (pixels).
        point: [f64; 2],
    },
    /// No path joins two waypoints.
    #[error("no path along the image from ({}, {}) to ({}, {})", .from[0], .from[1], .to[0], .to[1])]
    NoPath {
        /// Start of the leg.
        from: [f64; 2],
        /// End of the leg.
        to: [f64; 2],
    },
    /// Too few traced points lie on a clear ridge.
    #[error(
        "only {kept} of {traced} traced points lie on a clear ridge; check the end points, or \
         try --dark"
    )]
    WeakRidge {
        /// Points kept.
        kept: usize,
        /// Points traced before filtering.
        traced: usize,
    },
    /// No long curved ridge was found for the automatic mode.
    #[error(
        "no tube found: no long, clear, curved ridge ({chains} ridge pieces, the longest \
         {longest:.0} px); give the end points with --from and --to"
    )]
    NoTubeFound {
        /// Ridge pieces examined.
        chains: usize,
        /// Length of the longest piece (pixels).
        longest: f64,
    },
    /// No background grid was found.
    #[error(
        "no background grid found ({} vertical and {} horizontal lines, at least 2 of each \
         needed); give the scale with --reference x1,y1,x2,y2,D instead, or leave out \
         --grid-pitch for results in pixels",
        .lines[0],
        .lines[1]
    )]
    NoGrid {
        /// Grid lines found along x (vertical lines) and along y (horizontal lines).
        lines: [usize; 2],
    },
}

impl FitError {
    /// Whether the error is the caller's input (exit status 2 in the CLI): data that do not
    /// determine the model, invalid options, points outside the image, no grid where one
    /// was asked for. `false` for numerical failures on valid input (status 1): no
    /// convergence, no path, a ridge too weak to trace, no tube found.
    ///
    /// ```
    /// use geometry_fit::{fit_circle, FitError, Method};
    /// use nalgebra::Point2;
    /// let same = [Point2::new(1.1, 2.2); 20];
    /// let err = fit_circle(&same, Method::Kasa).unwrap_err();
    /// assert!(err.is_bad_input());
    /// assert!(err.to_string().contains("all points are equal"));
    /// assert!(!FitError::NoPath { from: [0.0, 0.0], to: [5.0, 5.0] }.is_bad_input());
    /// ```
    pub fn is_bad_input(&self) -> bool {
        match self {
            Self::TooFewPoints { .. }
            | Self::TooFewDistinct { .. }
            | Self::Unordered { .. }
            | Self::NonFinite { .. }
            | Self::Degenerate { .. }
            | Self::InvalidOption { .. }
            | Self::BufferSize { .. }
            | Self::EmptyImage
            | Self::PointOutside { .. }
            | Self::TooFewWaypoints { .. }
            | Self::CoincidentWaypoints { .. }
            | Self::NoGrid { .. } => true,
            Self::Collinear { .. }
            | Self::NotConverged { .. }
            | Self::NoPath { .. }
            | Self::WeakRidge { .. }
            | Self::NoTubeFound { .. } => false,
        }
    }

    /// The input the error is about, as a path with 0-based indices (`points[3]`,
    /// `waypoints[1]`, an option's name), or `None` when it is about no one input.
    ///
    /// ```
    /// use geometry_fit::FitError;
    /// assert_eq!(FitError::NonFinite { index: 3 }.field_path().as_deref(), Some("points[3]"));
    /// ```
    pub fn field_path(&self) -> Option<String> {
        match self {
            Self::NonFinite { index } | Self::Unordered { index, .. } => {
                Some(format!("points[{index}]"))
            }
            Self::TooFewPoints { .. } | Self::TooFewDistinct { .. } | Self::Degenerate { .. } => {
                Some("points".to_owned())
            }
            Self::CoincidentWaypoints { index, .. } => Some(format!("waypoints[{index}]")),
            Self::TooFewWaypoints { .. } => Some("waypoints".to_owned()),
            Self::InvalidOption { name, .. } => Some((*name).to_owned()),
            _ => None,
        }
    }
}
