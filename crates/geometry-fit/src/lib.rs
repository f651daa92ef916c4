//! Circle and arc fitting: Kåsa, Pratt, Taubin, Hyper and geometric (orthogonal
//! distance) fits in 2-D and 3-D, their uncertainties, robust fitting and piecewise
//! constant-curvature arcs. See MODELS.md §4 (Chernov 2010; Al-Sharadqah & Chernov 2009).

mod trace;
pub use trace::*;
