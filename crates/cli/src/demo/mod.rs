//! `microkin demo [--out DIR]`: runs every capability on the bundled fixtures, prints a
//! short summary and writes the plots and meshes into DIR (default `microkin-demo/`).
//!
//! The demo is a table of [`ENTRIES`]: each calls the functions its command calls (on a
//! bundled fixture), adds its summary lines and stages its files. Nothing is written
//! unless every entry succeeded.

mod ctr;
mod fit;
mod hexapod;

use std::path::PathBuf;

use clap::Args;

use microkin_app::Failure;
use microkin_app::outputs::Outputs;

/// Arguments of `demo`.
#[derive(Debug, Args)]
pub(crate) struct DemoArgs {
    /// Folder for the plots and meshes (created if missing).
    #[arg(long, default_value = "microkin-demo")]
    pub(crate) out: PathBuf,
}

/// What the demo has done so far: summary lines and files to write (all at the end).
pub(crate) struct Demo {
    dir: PathBuf,
    lines: Vec<String>,
    files: Vec<PathBuf>,
    outputs: Outputs,
}

impl Demo {
    /// Stages the file `name` in the demo folder.
    fn write(&mut self, name: &str, contents: &[u8]) -> Result<(), Failure> {
        let path = self.dir.join(name);
        self.outputs.add(&path, contents.to_vec());
        self.files.push(path);
        Ok(())
    }
}

/// One entry of the demo.
type Entry = fn(&mut Demo) -> Result<(), Failure>;

/// Every entry, in the order of the summary.
const ENTRIES: [Entry; 11] = [
    ctr::arcs,
    ctr::shapes_and_stability,
    ctr::ik,
    ctr::workspace,
    ctr::loaded,
    ctr::design,
    fit::points,
    fit::image,
    hexapod::kinematics,
    hexapod::motion,
    hexapod::calibration,
];

/// Runs the demo.
pub(crate) fn run(args: DemoArgs) -> Result<(), Failure> {
    let mut demo = Demo {
        dir: args.out.clone(),
        lines: Vec::new(),
        files: Vec::new(),
        outputs: Outputs::default(),
    };
    for entry in ENTRIES {
        entry(&mut demo)?;
    }
    let dir = args.out.display();
    std::fs::create_dir_all(&args.out)
        .map_err(|err| Failure::input(format!("{dir}: cannot create the demo folder: {err}")))?;
    std::mem::take(&mut demo.outputs).commit()?;
    println!("microkin demo: every model on the bundled fixtures\n");
    for line in &demo.lines {
        println!("  {line}");
    }
    println!("\nwrote {} files into {dir}:", demo.files.len());
    for file in &demo.files {
        println!("  {}", file.display());
    }
    Ok(())
}
