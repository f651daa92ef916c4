//! Concentric-tube robots: the robot file, the model and its load, obstacle meshes and
//! inverse-kinematics targets ([`input`]), the arc list of `ctr arcs` ([`arcs`]) and the
//! design task of `ctr design` ([`design`]).

mod arcs;
mod design;
mod input;

pub use arcs::{
    ArcsFile, RADIAL_SEGMENTS, arcs_from_ron, check_mesh_size, check_radii, check_size, encode,
    evaluate, mesh_format, tube_mesh,
};
pub use design::{TASK_FILE, demo as design_demo, infeasible, options, robot_ron, task_from_ron};
pub use input::{
    LoadFlags, ModelName, RobotInput, parse_direction, parse_obstacles, parse_vector,
    read_obstacles, read_targets,
};
