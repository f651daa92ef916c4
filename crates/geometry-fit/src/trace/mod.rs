//! Measuring a thin tube in a camera image: the centreline as ordered sub-pixel points, its
//! appearance and junctions, the background grid, and the sections.
//!
//! The pipeline, one file per stage:
//!
//! 1. [`contrast_map`] (`contrast.rs`): the colour image becomes one feature image in which
//!    the tube is a bright line whatever lies behind it: a morphological top-hat (Serra 1982)
//!    of luminance (bright or, [`Polarity::Dark`], dark structures narrower than the
//!    structuring element) combined with top-hats of both signs of two opponent-colour
//!    channels (a yellow tube over a white plate is darker, but differently coloured).
//!    Steps and wide regions (plates, bands) vanish; lines narrower than the element remain.
//! 2. [`ridge_map`] (`ridge.rs`): scale-normalised Hessian of the feature image over a few
//!    Gaussian scales (Lindeberg 1998); the response is σ²·max(0, −λ₁), with λ₁ ≤ λ₂ the
//!    Hessian eigenvalues, its normal the eigenvector of λ₁, and the anisotropy |λ₂|/|λ₁|
//!    that is ≈ 0 on a line and ≈ 1 where two lines cross.
//! 3. [`MinimalPath`] (`path.rs`): Dijkstra on the 8-connected pixel grid with the cost
//!    1/(ε + r/r_ref) per unit length between waypoints.
//! 4. [`trace_centreline`] (`refine.rs`): each path pixel is moved across the ridge to the
//!    response maximum (parabola through the logarithm of three samples along the normal),
//!    points where the ridge is weak or ambiguous (crossing lines, a normal at odds with the
//!    path) are dropped, and the kept runs are resampled at equal arc-length spacing.
//! 5. [`find_tube`] (`auto.rs`): without waypoints, the longest coherent curved ridge;
//!    [`follow_tube`] (`follow.rs`) follows it to the whole visible tube.
//! 6. [`sample_appearance`] (`appearance.rs`): the tube's width and colour along the
//!    centreline; [`find_junctions`] (`junctions.rs`): the steps where one tube ends and
//!    the next emerges.
//! 7. [`detect_grid`] (`grid/`: the lines in `mod.rs`, the pitch combs and perspective in
//!    `comb.rs`): the background grid, the scale bar.
//! 8. [`measure_tube`] (`measure.rs`): all of the above and the sections
//!    ([`crate::fit_sections`]) in one call.
//!
//! [`TubeScene`] (`synthetic.rs`) renders synthetic images of known tubes for tests,
//! benchmarks and the demo.
//!
//! Image coordinates are pixels: x to the right, y down, pixel centres at integer
//! coordinates.

mod appearance;
mod auto;
mod bands;
mod blur;
mod contrast;
mod follow;
mod grid;
mod image;
mod junctions;
mod measure;
mod morph;
mod path;
mod refine;
mod ridge;
mod synthetic;

pub use appearance::*;
pub use auto::*;
pub use contrast::*;
pub use grid::*;
pub use image::*;
pub use junctions::*;
pub use measure::*;
pub use path::*;
pub use refine::*;
pub use ridge::*;
pub use synthetic::*;

#[cfg(test)]
mod tests;
