//! Circle and arc fitting: Kåsa, Pratt, Taubin, Hyper and geometric (orthogonal
//! distance) fits in 2-D and 3-D, their uncertainties, robust fitting and piecewise
//! constant-curvature arcs. See MODELS.md §4 (Chernov 2010; Al-Sharadqah & Chernov 2009).

mod algebraic;
mod arcs;
mod circle;
mod error;
mod fit;
mod frame;
mod geometric;
mod plane;
mod rng;
mod robust;

pub use crate::arcs::*;
pub use crate::circle::*;
pub use crate::error::*;
pub use crate::fit::*;
pub use crate::plane::*;
pub use crate::rng::*;
pub use crate::robust::*;
