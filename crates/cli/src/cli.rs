//! The command line: one subcommand family per module (`ctr`, `fit`, `hexapod`, `demo`).

use clap::{Parser, Subcommand};

use crate::{ctr, demo, fit, hexapod};

/// Modelling of micro-robots: concentric-tube robots, circle fitting, hexapods.
#[derive(Debug, Parser)]
#[command(name = "microkin", version, about, long_about = None)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

/// The command families.
#[derive(Debug, Subcommand)]
pub(crate) enum Command {
    /// Concentric-tube robots: arc chains, shapes, stability.
    #[command(subcommand)]
    Ctr(ctr::CtrCommand),
    /// Circle and arc fitting: curvature from measured points.
    #[command(subcommand)]
    Fit(fit::FitCommand),
    /// Hexapods (Gough–Stewart): inverse and direct models, Jacobian, workspace.
    #[command(subcommand)]
    Hexapod(hexapod::HexapodCommand),
    /// Run every model on the bundled fixtures and write plots and meshes.
    Demo(demo::DemoArgs),
}
