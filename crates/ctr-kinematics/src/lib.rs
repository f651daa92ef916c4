//! Arc-parameter (constant-curvature) kinematics of continuum robots, the
//! `f_independent` map of Webster & Jones, "Design and kinematic modeling of
//! constant curvature continuum robots: a review", IJRR 2010.
//!
//! A robot backbone is a chain of circular [`Arc`]s. Each arc has a curvature κ (1/m),
//! a bending direction φ (rad, measured in the x–y plane of the arc's start frame,
//! φ = 0 bends toward +x) and a length ℓ (m). The frame at the start of the chain has z
//! along the insertion direction. One arc maps its start frame to its end frame by
//!
//! ```text
//! T(κ, φ, ℓ) = [ Rz(φ)·Ry(κℓ)   Rz(φ)·p ],   p = [ (1 − cos κℓ)/κ, 0, sin κℓ / κ ]
//! ```
//!
//! evaluated with a series when κℓ is small, so that κ = 0 is exact and nothing is ever
//! divided by a vanishing curvature.
//!
//! Two conventions chain arcs ([`Directions`]): *relative* bending directions, each
//! measured in the end frame of the previous arc (the product Π T(κ_j, φ_j, ℓ_j) of
//! Webster & Jones), and *absolute* bending directions, measured in twist-free (Bishop)
//! frames, where each arc contributes Rz(φ)·Ry(κℓ)·Rz(−φ). Both give the same positions
//! and tangents; the end frames differ by Rz(Φ), Φ the accumulated direction.
//!
//! Along a chain: [`ArcChain::sample_into`] fills a reused buffer with backbone samples
//! (arc length, point, tangent, Bishop frame) by an in-plane recurrence;
//! [`ArcChain::point_at`]/[`ArcChain::bishop_frame_at`] evaluate one arc length and
//! [`ArcChain::project`] finds the arc length nearest to a point; [`sweep_tube`] meshes a
//! hollow or solid tube along any twist-free frames, and [`TriMesh`] writes OBJ and STL.
//!
//! ```
//! use ctr_kinematics::{Arc, ArcChain, Directions};
//! let arcs = [Arc::new(10.0, 0.0, 0.1), Arc::new(0.0, 1.0, 0.01)];
//! let chain = ArcChain::new(&arcs, Directions::Relative).unwrap();
//! let tip = chain.tip();
//! assert!((tip.translation.vector.x - (0.0459698 + 0.01 * 0.8414710)).abs() < 1e-6);
//! ```
#![warn(missing_docs)]

mod arc;
mod backbone;
mod chain;
mod error;
mod frame;
mod lookup;
mod mesh;
mod mesh_io;
mod trig;

pub use crate::arc::*;
pub use crate::backbone::*;
pub use crate::chain::*;
pub use crate::error::*;
pub use crate::frame::Frame;
pub use crate::lookup::*;
pub use crate::mesh::*;
pub use crate::mesh_io::MeshFormat;
