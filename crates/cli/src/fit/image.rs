//! `microkin fit image IMAGE`: a tube measured in a camera image — the arguments, the
//! application's measurement and the outputs.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use geometry_fit::BreakAt;
use microkin_app::fit::{
    ImageRequest, Sections, measure_image, parse_sections, svg, tube_ron_checked,
};
use microkin_app::outputs::Outputs;
use microkin_app::{Failure, Files, load};

use crate::printer::{self, OutputArgs};

/// `--break-at`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum BreakAtArg {
    /// Only at junctions seen in the image, where the curvature agrees.
    Junctions,
    /// Only where the curvature says so.
    Curvature,
    /// At junctions where the curvature agrees, and where the curvature alone says so.
    Both,
}

impl From<BreakAtArg> for BreakAt {
    fn from(b: BreakAtArg) -> Self {
        match b {
            BreakAtArg::Junctions => Self::Junctions,
            BreakAtArg::Curvature => Self::Curvature,
            BreakAtArg::Both => Self::Both,
        }
    }
}

/// Arguments of `fit image`.
#[derive(Debug, Args)]
pub(crate) struct ImageArgs {
    /// PNG, JPEG or BMP image of the tube.
    pub(crate) file: PathBuf,
    /// Start of the tube (its base) in pixels; without --from/--to the whole visible tube
    /// is found automatically.
    #[arg(long, value_name = "x,y", requires = "to", allow_hyphen_values = true)]
    pub(crate) from: Option<String>,
    /// End of the tube (its tip) in pixels.
    #[arg(
        long,
        value_name = "x,y",
        requires = "from",
        allow_hyphen_values = true
    )]
    pub(crate) to: Option<String>,
    /// A point the trace must pass through (repeatable, in order from --from to --to).
    #[arg(
        long,
        value_name = "x,y",
        requires = "from",
        allow_hyphen_values = true
    )]
    pub(crate) via: Vec<String>,
    /// Two image points a known distance D (millimetres) apart: results in mm and m.
    #[arg(
        long,
        value_name = "x1,y1,x2,y2,D",
        allow_hyphen_values = true,
        conflicts_with = "grid_pitch"
    )]
    pub(crate) reference: Option<String>,
    /// The background grid's pitch with its unit (e.g. `5mm`, `0.5cm`, `200um`): the
    /// grid's lines are the scale bar; results in that unit.
    #[arg(long, value_name = "LENGTH", allow_hyphen_values = true)]
    pub(crate) grid_pitch: Option<String>,
    /// Number of sections, or `auto` to choose 1–4 (significant and least BIC).
    #[arg(long, default_value = "auto", value_parser = parse_sections)]
    pub(crate) sections: Sections,
    /// Where sections may break.
    #[arg(long, value_enum, default_value_t = BreakAtArg::Both)]
    pub(crate) break_at: BreakAtArg,
    /// The tube is darker than its background (default: brighter or differently coloured).
    #[arg(long)]
    pub(crate) dark: bool,
    /// Widest tube section (pixels); wider structures are treated as background.
    #[arg(long, value_name = "W", default_value_t = 12.0)]
    pub(crate) max_width: f64,
    /// Write the image with the trace, junctions, grid and fitted sections to this SVG file.
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    /// Write the kept points as CSV `x,y` (pixels), readable by `fit arcs`.
    #[arg(long, value_name = "P.csv")]
    pub(crate) points_out: Option<PathBuf>,
    /// Write the sections as tube entries of a CTR configuration `ctr shape` reads
    /// (curvature in 1/m, lengths in m; needs --grid-pitch or --reference).
    #[arg(long, value_name = "OUT.ron")]
    pub(crate) tube_ron: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

impl ImageArgs {
    /// The application's request, its points parsed from their `x,y` text.
    fn request(&self) -> Result<ImageRequest, Failure> {
        let point = |option: &str, text: &String| load::numbers::<2>(option, text);
        Ok(ImageRequest {
            file: self.file.clone(),
            from: self.from.as_ref().map(|t| point("--from", t)).transpose()?,
            to: self.to.as_ref().map(|t| point("--to", t)).transpose()?,
            via: self
                .via
                .iter()
                .map(|t| point("--via", t))
                .collect::<Result<_, _>>()?,
            reference: self
                .reference
                .as_ref()
                .map(|t| load::numbers("--reference", t))
                .transpose()?,
            grid_pitch: self.grid_pitch.clone(),
            sections: self.sections,
            break_at: self.break_at.into(),
            dark: self.dark,
            max_width: self.max_width,
            tube_ron: self.tube_ron.is_some(),
        })
    }
}

/// Runs `fit image`.
pub(crate) fn run(args: &ImageArgs, files: &Files) -> Result<(), Failure> {
    let name = args.file.display().to_string();
    let (report, rgb, tube) = measure_image(files, &args.request()?)?;
    let mut outputs = Outputs::default();
    if let Some(path) = &args.points_out {
        let mut csv = String::from("x,y\n");
        for p in &tube.sections.points {
            csv.push_str(&format!("{},{}\n", p.x, p.y));
        }
        outputs.add(path, csv.into_bytes());
    }
    if let Some(path) = &args.svg {
        outputs.add(path, svg(&name, &rgb, &report, &tube)?.into_bytes());
    }
    if let Some(path) = &args.tube_ron {
        outputs.add(path, tube_ron_checked(&name, &report, &tube)?.into_bytes());
    }
    outputs.commit(files)?;
    printer::print_stdout(&report, args.output.json)
}
