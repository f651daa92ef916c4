//! `microkin demo [--out DIR]`: runs every capability on the bundled fixtures, prints a
//! short summary and writes the plots and meshes into DIR (default `microkin-demo/`).

use std::path::{Path, PathBuf};

use clap::Args;

use crate::failure::Failure;
use crate::fixtures;
use crate::outputs::write_atomically;
use crate::{ctr, printer::num};

/// Arguments of `demo`.
#[derive(Debug, Args)]
pub(crate) struct DemoArgs {
    /// Folder for the plots and meshes (created if missing).
    #[arg(long, default_value = "microkin-demo")]
    pub(crate) out: PathBuf,
}

/// What the demo has done so far: summary lines and files written.
struct Demo {
    dir: PathBuf,
    lines: Vec<String>,
    files: Vec<PathBuf>,
}

impl Demo {
    fn write(&mut self, name: &str, contents: &[u8]) -> Result<(), Failure> {
        let path = self.dir.join(name);
        write_atomically(&path, contents)?;
        self.files.push(path);
        Ok(())
    }
}

/// Runs the demo.
pub(crate) fn run(args: DemoArgs) -> Result<(), Failure> {
    std::fs::create_dir_all(&args.out).map_err(|err| {
        Failure::input(format!(
            "{}: cannot create the demo folder: {err}",
            args.out.display()
        ))
    })?;
    let mut demo = Demo {
        dir: args.out.clone(),
        lines: Vec::new(),
        files: Vec::new(),
    };
    arcs(&mut demo)?;
    ctr_mechanics(&mut demo)?;
    println!("microkin demo: every model on the bundled fixtures\n");
    for line in &demo.lines {
        println!("  {line}");
    }
    println!(
        "\nwrote {} files into {}:",
        demo.files.len(),
        display(&demo.dir)
    );
    for file in &demo.files {
        println!("  {}", display(file));
    }
    Ok(())
}

fn display(path: &Path) -> String {
    path.display().to_string()
}

fn arcs(demo: &mut Demo) -> Result<(), Failure> {
    let fixture = fixtures::ARCS_THREE;
    let chain = ctr::arcs_from_ron(fixture.name, fixture.text)?;
    let evaluation = ctr::evaluate_arcs(&chain, 40, &format!("ctr arcs: {}", fixture.name));
    let tip = chain.tip().translation.vector;
    // A 1 mm rod with a 0.6 mm bore, swept along the backbone.
    let mesh = ctr::tube_mesh(&evaluation.samples, 0.5e-3, 0.3e-3);
    demo.lines.push(format!(
        "ctr arcs     {}: {} arcs, tip at ({}, {}, {}) mm; tube mesh of {} triangles",
        fixture.name,
        chain.len(),
        num(tip.x * 1e3, 5),
        num(tip.y * 1e3, 5),
        num(tip.z * 1e3, 5),
        mesh.triangles.len()
    ));
    demo.write("ctr-arcs.svg", evaluation.svg.as_bytes())?;
    demo.write("ctr-arcs.obj", &ctr::MeshFormat::Obj.encode(&mesh)?)
}

fn ctr_mechanics(demo: &mut Demo) -> Result<(), Failure> {
    let samples = 30;
    for (fixture, model, file) in [
        (
            fixtures::CTR_TWO_TUBE,
            ctr::Model::Bending,
            "ctr-shape-bending.svg",
        ),
        (
            fixtures::CTR_THREE_TUBE,
            ctr::Model::Torsion,
            "ctr-shape-torsion.svg",
        ),
    ] {
        let (robot, actuation) = ctr::robot_from_ron(fixture.name, fixture.text)?;
        let report = match model {
            ctr::Model::Bending => ctr::bending_report(&robot, &actuation, samples)?,
            ctr::Model::Torsion => ctr::torsion_report(&robot, &actuation, samples)?,
        };
        let tip = report.tip.position;
        demo.lines.push(format!(
            "ctr shape    {}: {} model, tip at ({}, {}, {}) mm{}",
            fixture.name,
            if model == ctr::Model::Bending {
                "bending-only"
            } else {
                "torsion"
            },
            num(tip[0] * 1e3, 5),
            num(tip[1] * 1e3, 5),
            num(tip[2] * 1e3, 5),
            report
                .stability
                .map_or_else(String::new, |s| format!(", S = {}", num(s, 4)))
        ));
        let svg = ctr::shape_svg(&report, &format!("ctr shape: {}", fixture.name), samples);
        demo.write(file, svg.as_bytes())?;
        if model == ctr::Model::Torsion {
            let mesh = ctr::shape_mesh(&report, &robot, &actuation);
            demo.write(
                "ctr-shape-torsion.obj",
                &ctr::MeshFormat::Obj.encode(&mesh)?,
            )?;
        }
    }
    let fixture = fixtures::CTR_SNAPPING;
    let (robot, actuation) = ctr::robot_from_ron(fixture.name, fixture.text)?;
    let (report, curve) = ctr::stability_report(&robot, &actuation, Some(360))?;
    if let Some(curve) = curve {
        let svg = ctr::sweep_svg(
            &curve,
            &report,
            &actuation,
            &format!("ctr stability: {}", fixture.name),
        );
        demo.write("ctr-stability-sweep.svg", svg.as_bytes())?;
    }
    demo.lines.push(format!(
        "ctr stability {}: snap-free {}, {} equilibria at its rotations",
        fixture.name,
        if report.snap_free {
            "yes"
        } else {
            "no (the S-curve folds)"
        },
        report.equilibria
    ));
    Ok(())
}
