//! Gough–Stewart hexapods: the geometry file, pose and leg options, CSV columns and loads
//! (`input`), the calibration measurements and per-leg calibration (`calibrate`) and the
//! calibration pose-set design (`plan`).

mod calibrate;
mod input;
mod plan;

pub use calibrate::{
    MEASUREMENT_COLUMNS, calib_failure, calibrate_files, calibrated_geometry, load_measurements,
    measurements_from_table,
};
pub use input::{
    csv_rows, geometry_from_ron, geometry_to_ron, leg_diameter, load_geometry, model_failure,
    parse_load, parse_pose, parse_six, pose_rows,
};
pub use plan::{PlanRequest, plan_poses, poses_csv};
