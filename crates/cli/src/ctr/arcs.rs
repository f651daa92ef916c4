//! `microkin ctr arcs FILE.ron`: the arc-parameter model of SPEC.md. Bending directions in
//! the file are relative to the previous arc's end frame. The backbone is sampled at
//! `--samples` points per arc with twist-free frames; `--mesh` sweeps a rod of `--radius`
//! (a bare arc list has no tube sizes; default 0.5 mm) along those frames.

use std::path::PathBuf;

use clap::Args;
use microkin_app::Failure;
use microkin_app::ctr::{
    arcs_from_ron, check_radii, check_size, encode, evaluate, mesh_format, tube_mesh,
};
use microkin_app::load;
use microkin_app::outputs::Outputs;

use crate::printer::{self, OutputArgs};

/// Arguments of `ctr arcs`.
#[derive(Debug, Args)]
pub(crate) struct ArcsArgs {
    /// RON file with `arcs: [(curvature, bending_direction, length), …]` (SI units).
    pub(crate) file: PathBuf,
    /// Backbone points per arc, 1 to 10000 (the base point is added once).
    #[arg(long, default_value_t = 20, allow_negative_numbers = true, value_parser = clap::value_parser!(u32).range(1..=10_000))]
    pub(crate) samples: u32,
    /// Write the backbone in three orthographic views to this SVG file.
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    /// Write a tube swept along the backbone to this mesh file (`.obj` or binary `.stl`;
    /// coordinates in metres). Its rings sit at the backbone samples.
    #[arg(long)]
    pub(crate) mesh: Option<PathBuf>,
    /// Outer radius of the meshed tube (m); keep it below the smallest radius of
    /// curvature 1/|κ|, or the surface folds over itself.
    #[arg(long, default_value_t = 0.5e-3, allow_hyphen_values = true)]
    pub(crate) radius: f64,
    /// Inner radius of the meshed tube (m); 0 meshes a solid rod.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub(crate) inner_radius: f64,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

/// Runs `ctr arcs`.
pub(crate) fn run(args: &ArcsArgs) -> Result<(), Failure> {
    let mesh_format = args.mesh.as_deref().map(mesh_format).transpose()?;
    if args.mesh.is_some() {
        check_radii(args.radius, args.inner_radius)?;
    }
    let chain = arcs_from_ron(
        &args.file.display().to_string(),
        &load::read_text(&args.file, "an arc list")?,
    )?;
    check_size(
        chain.len(),
        args.samples,
        args.mesh.is_some(),
        args.inner_radius > 0.0,
    )?;
    let (mut report, samples) = evaluate(&chain, args.samples as usize);
    if !samples
        .iter()
        .all(|p| p.position.coords.iter().all(|c| c.is_finite()))
    {
        return Err(Failure::numerical(format!(
            "{}: the backbone overflowed (non-finite points); use lengths and curvatures of \
             a physical size (m, 1/m)",
            args.file.display()
        )));
    }
    let mut outputs = Outputs::default();
    if let Some(path) = &args.svg {
        let title = format!("ctr arcs: {}", args.file.display());
        outputs.add(path, report.svg(&title).into_bytes());
    }
    if let (Some(path), Some(format)) = (&args.mesh, mesh_format) {
        let mesh = tube_mesh(&samples, args.radius, args.inner_radius);
        outputs.add(path, encode(&mesh, format)?);
        report = report.with_mesh(&path.display().to_string(), &mesh);
    }
    outputs.commit()?;
    printer::print_stdout(&report, args.output.json)
}
