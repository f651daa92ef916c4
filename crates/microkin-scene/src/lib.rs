//! microkin's 3-D scenes: results of the concentric-tube robot and hexapod models as glTF
//! 2.0 documents (binary `.glb` or JSON `.gltf`), with animations, and a self-contained
//! HTML viewer that embeds one.
//!
//! Conventions: lengths in metres in the scene; the robots' base frames are z-up and glTF
//! is y-up, so the scene root maps a base-frame point (x, y, z) to (x, z, −y); data in
//! millimetres (hexapod geometries) are scaled by the root ([`LengthUnit`]). Named nodes:
//! `base` (the base frame, with its axes), `tip` (a concentric-tube robot's tip frame),
//! `platform` (a hexapod's platform frame), `tube 0`… (outermost first) and `leg 1`…`leg 6`.
//! Materials carry the SVG figures' colours ([`microkin_report::figure::PALETTE`]).
//!
//! ```
//! use microkin_scene::{LengthUnit, Scene, Trs};
//! use nalgebra::Point3;
//! let mut scene = Scene::new(LengthUnit::Metre);
//! let black = scene.material("backbone", "#000000");
//! let line = scene
//!     .polyline("backbone", &[Point3::origin(), Point3::new(0.0, 0.0, 0.1)], black)
//!     .unwrap();
//! scene.node(Some("backbone"), None, &Trs::identity(), Some(line)).unwrap();
//! let glb = scene.to_glb().unwrap();
//! assert_eq!(&glb[..4], b"glTF");
//! ```

mod builder;
mod ctr;
mod ctr_cloud;
mod ctr_motion;
mod encode;
mod error;
mod hexapod;
pub mod html;
pub mod shapes;

pub use builder::{
    Interpolation, LengthUnit, MaterialId, MeshId, NodeId, Scene, Track, Trs, linear_rgb,
};
pub use ctr::{RADIAL_SEGMENTS, RED, arcs_scene, shape_scene};
pub use ctr_cloud::workspace_scene as ctr_workspace_scene;
pub use ctr_motion::{fold_and_landing, stability_scene, targets_scene};
pub use encode::{Document, SceneFormat};
pub use error::SceneError;
pub use hexapod::{move_scene, pose_scene, workspace_scene as hexapod_workspace_scene};
