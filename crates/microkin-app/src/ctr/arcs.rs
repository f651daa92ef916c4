//! `ctr arcs`: the arc list file and the arc-parameter model of SPEC.md. Bending directions in
//! the file are relative to the previous arc's end frame. The backbone is sampled at
//! `--samples` points per arc with twist-free frames; `--mesh` sweeps a rod of `--radius`
//! (a bare arc list has no tube sizes; default 0.5 mm) along those frames.

use std::path::Path;

use ctr_kinematics::{
    Arc, ArcChain, BackboneSample, Directions, MAX_MESH_TRIANGLES, MeshFormat, TriMesh, sweep_tube,
    swept_triangles,
};
use ctr_mechanics::{MAX_DIAMETER, MIN_DIAMETER};
use microkin_report::ctr::ArcsReport;
use nalgebra::Isometry3;
use serde::Deserialize;

use crate::failure::Failure;
use crate::load;

/// The arc list file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArcsFile {
    /// The arcs, from the base.
    arcs: Vec<Arc>,
}

/// The mesh format of `--mesh PATH`, from its extension.
pub fn mesh_format(path: &Path) -> Result<MeshFormat, Failure> {
    MeshFormat::from_path(path).ok_or_else(|| {
        Failure::input(format!(
            "--mesh {}: unknown mesh format; expected a file name ending in .obj or .stl",
            path.display()
        ))
    })
}

/// `mesh` encoded in `format`: a mesh the format cannot hold (coordinates beyond f32 in
/// STL) is bad input, naming `--mesh`.
pub fn encode(mesh: &TriMesh, format: MeshFormat) -> Result<Vec<u8>, Failure> {
    mesh.encode(format).map_err(|err| match err.kind() {
        std::io::ErrorKind::InvalidInput => Failure::input(format!(
            "--mesh: {err}; write a .obj (64-bit coordinates) or use sizes of a physical \
             magnitude (m)"
        )),
        _ => Failure::numerical(format!("cannot encode the mesh: {err}")),
    })
}

/// Radial segments of each meshed tube (`ctr arcs` and `ctr shape`).
pub const RADIAL_SEGMENTS: usize = 24;

/// Backbone points `ctr arcs` holds at most: each costs about 130 bytes in memory (sample,
/// report, SVG) and 60 in the JSON, so the limit is about 0.4 GB.
const MAX_BACKBONE_POINTS: u64 = 2_000_000;

/// Refuses, before any work, a backbone or mesh too large to hold in memory.
pub fn check_size(arcs: usize, per_arc: u32, mesh: bool, hollow: bool) -> Result<(), Failure> {
    let arcs = arcs as u64;
    let points = arcs * u64::from(per_arc) + 1;
    if points > MAX_BACKBONE_POINTS {
        return Err(Failure::input(format!(
            "--samples {per_arc}: {arcs} arcs × {per_arc} samples = {points} backbone points, \
             more than the {MAX_BACKBONE_POINTS} ctr arcs holds in memory (about 200 bytes \
             each); use --samples {} or fewer",
            ((MAX_BACKBONE_POINTS - 1) / arcs).max(1)
        )));
    }
    if !mesh {
        return Ok(());
    }
    check_mesh_size(
        u64::from(per_arc),
        |s| arcs * s + 1,
        |points| swept_triangles(points, hollow, RADIAL_SEGMENTS),
    )
}

/// Refuses a `--mesh` of more than [`MAX_MESH_TRIANGLES`] at `--samples samples`: a
/// mesh of `triangles(points)` triangles through `points(samples)` backbone points (both
/// affine in their argument), with the largest `--samples` within the limit. The one
/// mesh bound of `ctr arcs` and `ctr shape`.
pub fn check_mesh_size(
    samples: u64,
    points: impl Fn(u64) -> u64,
    triangles: impl Fn(u64) -> u64,
) -> Result<(), Failure> {
    let at = |s: u64| triangles(points(s));
    let count = at(samples);
    if count <= MAX_MESH_TRIANGLES {
        return Ok(());
    }
    let most = MAX_MESH_TRIANGLES.saturating_sub(at(0)) / (at(1) - at(0)).max(1);
    Err(Failure::input(format!(
        "--mesh: {} backbone points give a mesh of about {count} triangles, more than the \
         {MAX_MESH_TRIANGLES} (250 MB of STL) microkin writes; use --samples {} or fewer",
        points(samples),
        most.max(1)
    )))
}

/// Checks the tube radii given on the command line: those of a tube file's diameters
/// (`ctr shape`), so that meshes keep a physical size and fit binary STL.
pub fn check_radii(radius: f64, inner: f64) -> Result<(), Failure> {
    let (least, most) = (0.5 * MIN_DIAMETER, 0.5 * MAX_DIAMETER);
    if !(radius.is_finite() && (least..=most).contains(&radius)) {
        return Err(Failure::input(format!(
            "--radius: expected a finite tube radius from {least:e} to {most} m, got {radius}"
        )));
    }
    if !(inner.is_finite() && inner >= 0.0 && inner < radius) {
        return Err(Failure::input(format!(
            "--inner-radius: expected a radius ≥ 0 and below --radius {radius} (m), got {inner}"
        )));
    }
    Ok(())
}

/// Parses an arc list from RON text.
pub fn arcs_from_ron(name: &str, text: &str) -> Result<ArcChain, Failure> {
    let file: ArcsFile = load::ron_str(name, text, "an arc list `( arcs: [...] )`")?;
    if file.arcs.is_empty() {
        let message = "arcs: expected at least one arc, got an empty list";
        return Err(microkin_io::ron::at_field(name, text, Some("arcs"), message).into());
    }
    ArcChain::new(&file.arcs, Directions::Relative)
        .map_err(|err| Failure::input(load::located(name, text, &err)))
}

/// The report of a chain sampled at `per_arc` samples per arc, and the samples (for a
/// mesh).
pub fn evaluate(chain: &ArcChain, per_arc: usize) -> (ArcsReport, Vec<BackboneSample>) {
    let mut samples = Vec::new();
    chain.sample_into(per_arc, &mut samples);
    (ArcsReport::new(chain, &samples, per_arc), samples)
}

/// A tube of `radius` (and `inner`, 0 for solid) swept along the sampled backbone.
pub fn tube_mesh(samples: &[BackboneSample], radius: f64, inner: f64) -> TriMesh {
    let frames: Vec<Isometry3<f64>> = samples.iter().map(BackboneSample::frame).collect();
    sweep_tube(&frames, radius, inner, RADIAL_SEGMENTS)
}
