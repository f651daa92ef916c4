//! Errors of image tracing.

use std::fmt;

/// What can go wrong while tracing a tube in an image.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum TraceError {
    /// The pixel buffer does not hold width × height values.
    BufferSize {
        /// Image width (pixels).
        width: usize,
        /// Image height (pixels).
        height: usize,
        /// Values in the buffer.
        len: usize,
    },
    /// The image has no pixels.
    EmptyImage,
    /// A waypoint lies outside the image.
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
    TooFewWaypoints {
        /// How many were given.
        given: usize,
    },
    /// No path joins two waypoints.
    NoPath {
        /// Start of the leg.
        from: [f64; 2],
        /// End of the leg.
        to: [f64; 2],
    },
    /// Too few points survived the weak/ambiguous filter.
    TooFewPoints {
        /// Points kept.
        kept: usize,
        /// Points traced before filtering.
        traced: usize,
    },
    /// No long curved ridge was found for the automatic mode.
    NoTubeFound {
        /// Ridge chains examined.
        chains: usize,
        /// Length of the longest chain (pixels).
        longest: f64,
    },
}

impl fmt::Display for TraceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::BufferSize { width, height, len } => write!(
                f,
                "pixel buffer holds {len} values, a {width}×{height} image needs {}",
                width * height
            ),
            Self::EmptyImage => write!(f, "the image has no pixels"),
            Self::PointOutside {
                x,
                y,
                width,
                height,
            } => write!(
                f,
                "point ({x}, {y}) lies outside the {width}×{height} image \
                 (x in 0..{}, y in 0..{})",
                width.saturating_sub(1),
                height.saturating_sub(1)
            ),
            Self::TooFewWaypoints { given } => {
                write!(
                    f,
                    "{given} waypoint(s) given, a trace needs a start and an end"
                )
            }
            Self::NoPath { from, to } => write!(
                f,
                "no path along the image from ({}, {}) to ({}, {})",
                from[0], from[1], to[0], to[1]
            ),
            Self::TooFewPoints { kept, traced } => write!(
                f,
                "only {kept} of {traced} traced points lie on a clear ridge; \
                 check the end points, or try --dark"
            ),
            Self::NoTubeFound { chains, longest } => write!(
                f,
                "no long curved ridge found ({chains} ridge pieces, the longest {longest:.0} px); \
                 give the end points with --from and --to"
            ),
        }
    }
}

impl std::error::Error for TraceError {}
