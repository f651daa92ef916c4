//! Concentric-tube robots: the robot file, the model and its load, obstacle meshes and
//! inverse-kinematics targets (`input`), commanded and true actuations (`commanded`), the arc list of `ctr arcs` (`arcs`), the
//! design task of `ctr design` (`design`), the solve of `ctr ik` (`ik`) and the
//! workspace request of `ctr workspace` (`workspace`).

mod arcs;
pub mod calibrate;
mod commanded;
mod design;
mod ik;
mod input;
mod workspace;

pub use arcs::{
    ArcsFile, RADIAL_SEGMENTS, arcs_from_ron, check_mesh_size, check_radii, check_size, encode,
    evaluate, mesh_format, tube_mesh,
};
pub use commanded::{commanded_cloud, commanded_solutions, true_actuation};
pub use design::{TASK_FILE, demo as design_demo, infeasible, options, robot_ron, task_from_ron};
pub use ik::{ClearanceLimit, follow, ik_options, solve_one};
pub use input::{
    LoadFlags, ModelName, RobotInput, parse_direction, parse_obstacles, parse_vector,
    read_obstacles, read_optional_obstacles, read_targets,
};
pub use workspace::{
    MAX_CLOUD_BYTES, MAX_SAMPLES, WorkspaceRequest, check_cloud_size, check_estimate,
    check_resolution, sequence_named,
};
