//! The application layer of microkin, between a file on disk and a library call: the
//! loaders (RON configurations, CSV tables with their column layouts, OBJ meshes,
//! images), the validated requests of each command family, the library calls that turn
//! them into the reports the commands print, and the all-or-nothing staged writes of
//! their output files.
//!
//! The command line (`crates/cli`) parses its arguments into these requests and prints
//! the reports; the Python package (`crates/python`) builds the same requests from
//! keyword arguments and converts the same reports; the fuzz targets and the benches call
//! the loaders of [`inputs`] on bytes. Every failure is a [`Failure`]: bad input (exit
//! status 2 of the command line) or a numerical failure (exit status 1).

pub mod ctr;
pub mod failure;
pub mod fit;
pub mod hexapod;
pub mod inputs;
pub mod load;
pub mod outputs;
pub mod reports;

pub use failure::Failure;
