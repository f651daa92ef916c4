//! microkin's reports and figures, shared by every front end (the `microkin` CLI and the
//! Python package): a result's human-readable text ([`text::Report`], [`text::Table`],
//! [`text::num`]) and its SVG figure ([`figure::Figure`], panels of 2-D axes in data units).
//! Its JSON form is the result's `serde::Serialize` with the keys of docs/formats.md.
//!
//! ```
//! use microkin_report::figure::{Figure, Panel, Shape, colour};
//! use microkin_report::text::num;
//!
//! let mut panel = Panel::new("two points", "x (mm)", "y (mm)");
//! panel.markers(vec![[0.0, 0.0], [1.0, 1.0]], Shape::Dot, colour(0), Some("points"));
//! let mut figure = Figure::new("a figure", 1, 400.0, 300.0);
//! figure.panel(panel);
//! assert!(figure.render().contains("<svg"));
//! assert_eq!(num(0.012345, 3), "0.0123");
//! ```
#![warn(missing_docs)]

pub mod ctr;
pub mod figure;
pub mod fit;
pub mod hexapod;
pub mod text;
