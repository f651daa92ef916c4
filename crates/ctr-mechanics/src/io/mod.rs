//! Results and inputs as files and serde values: the serde forms of the results (`serialize`
//! and, for a design, `design`), obstacle meshes read from Wavefront OBJ (`obj`) and a
//! workspace's tip cloud written as CSV or PLY (`cloud`, [`CloudFormat`]).

mod cloud;
mod cloud_format;
mod design;
mod obj;
mod serialize;

pub use cloud::{write_cloud_csv, write_cloud_ply};
pub use cloud_format::CloudFormat;
