//! The fit commands' reports and figures (`microkin fit circle`, `fit arcs`, `fit image`),
//! built from the results of `geometry-fit`: each report is the JSON of docs/formats.md (serde)
//! and a text for people ([`Report`](crate::text::Report)); each figure an SVG.
//!
//! ```
//! use geometry_fit::{Points, SectionCount, SectionOptions, fit_sections_points};
//! use microkin_report::fit::{ArcsReport, arcs_figure};
//! use microkin_report::text::Report;
//! use nalgebra::Point2;
//! // 20 units straight, then a turn of curvature 0.05
//! let points: Vec<_> = (0..=80)
//!     .map(|i| {
//!         let s = 0.5 * i as f64;
//!         if s <= 20.0 { Point2::new(s, 0.0) } else {
//!             let a = 0.05 * (s - 20.0);
//!             Point2::new(20.0 + a.sin() / 0.05, (1.0 - a.cos()) / 0.05)
//!         }
//!     })
//!     .collect();
//! let options = SectionOptions { count: SectionCount::Fixed(2), ..SectionOptions::default() };
//! let chain = fit_sections_points(&Points::Plane(points), &options).unwrap();
//! let report = ArcsReport::new(&chain, false, 1.0);
//! assert!(report.summary().starts_with("2 sections (κ "));
//! let mut text = String::new();
//! report.human(&mut text);
//! assert!(text.starts_with("fit arcs: 2 sections (as asked) through 81 points"));
//! assert!(arcs_figure("points.csv", &chain).contains("<svg"));
//! ```

mod arcs;
mod circle;
mod image;
mod image_figure;
mod image_human;
mod tube_ron;

use geometry_fit::Circle;
use nalgebra::Point2;

pub use arcs::{ArcsReport, arcs_figure, arcs_plane_warning};
pub use circle::{CircleReport, circle_figure, circle_plane_warning};
pub use image::ImageReport;
pub use image_figure::image_figure;
pub use tube_ron::tube_ron;

/// `count + 1` samples of `curve` between arc coordinates `from` and `to`.
fn sample(curve: &Circle, from: f64, to: f64, count: usize) -> Vec<[f64; 2]> {
    (0..=count)
        .map(|i| {
            let p = curve.point_at(from + (to - from) * i as f64 / count as f64);
            [p.x, p.y]
        })
        .collect()
}

fn xy(p: &Point2<f64>) -> [f64; 2] {
    [p.x, p.y]
}
