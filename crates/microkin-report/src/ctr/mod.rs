//! The reports and figures of the concentric-tube robot commands (`microkin ctr …`): each
//! wraps a library result of [`ctr_kinematics`] or [`ctr_mechanics`] with what a person
//! reads ([`crate::text::Report::human`]), its JSON form (serde, SPEC.md's keys, mostly the
//! library type's own) and its SVG figure (three orthographic views of the backbone in
//! millimetres, [`views`]).
//!
//! ```
//! use ctr_mechanics::{Configuration, ModelKind, Options, Tube, solve_shape};
//! use microkin_report::ctr::ShapeReport;
//! use microkin_report::text::Report;
//! let tube = Tube { outer_diameter: 1e-3, inner_diameter: 0.8e-3, youngs_modulus: 60e9,
//!     poisson_ratio: 0.3, straight_length: 0.05, curved_length: 0.05, curvature: 10.0,
//!     density: None };
//! let config = Configuration { tubes: vec![tube], rotations: vec![0.0], translations: vec![-0.02] };
//! let (robot, actuation) = config.validate().unwrap();
//! let shape = solve_shape(&robot, &actuation, &ModelKind::Bending, &Options::default()).unwrap();
//! let report = ShapeReport::new(&shape, None);
//! let mut text = String::new();
//! report.human(&mut text);
//! assert!(text.starts_with("bending-only (torsionally rigid) model: 2 sections, length 0.0800000 m"));
//! assert!(report.svg("one tube").contains("x–z view"));
//! ```

mod arcs;
mod design;
mod ik;
mod jacobian;
mod shape;
mod stability;
pub mod views;
mod workspace;

pub use arcs::ArcsReport;
pub use design::DesignSummary;
pub use ik::{IkReport, PathReport, SolutionReport};
pub use jacobian::JacobianReport;
pub use shape::{BatchReport, ShapeReport};
pub use stability::StabilityReport;
pub use workspace::{MAX_PLOTTED, WorkspaceReport, duration};
