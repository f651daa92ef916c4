//! Issue 20: garbage in → exit 2 or 1, never a panic. Malformed files are generated for
//! each loader from its fixture (tokens inserted, spans cut or replaced, truncation, bytes
//! flipped) and loaded in-process through `inputs::Loader` (many cases), then a few through
//! the binary's commands (exit status and `error:` message checked).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod common;

use common::{TestEnv, fixture};
use microkin_app::inputs::Loader;
use proptest::prelude::*;

/// A valid input of each loader, the seed of its malformed files.
fn seed(loader: Loader) -> Vec<u8> {
    let read = |name: &str| std::fs::read(fixture(name)).expect("fixture");
    match loader {
        Loader::Robot => read("ctr-three-tube.ron"),
        Loader::Arcs => read("arcs-three.ron"),
        Loader::HexapodGeometry => read("hexapod-h811.ron"),
        Loader::Points => read("arc-points.csv"),
        Loader::Measurements => read("hexapod-calib-measurements.csv"),
        Loader::Obj => read("ctr-obstacle.obj"),
        Loader::Image => include_bytes!("common/seeds/grad.png").to_vec(),
        Loader::DesignTask => read("ctr-design-two-tube.ron"),
    }
}

/// Pieces that break parsers and validators.
const TOKENS: &[&str] = &[
    "",
    "1e308",
    "-1e308",
    "1e-320",
    "NaN",
    "inf",
    "-",
    ",",
    ",,",
    "(",
    ")",
    "[",
    "]",
    "{",
    "}",
    ":",
    "\"",
    "'",
    "\r\n",
    "\r",
    "\n",
    "#",
    "//",
    "/*",
    "0",
    "-0",
    "99999999999999999999",
    "Some(",
    "x",
    "é",
    "\u{0}",
    "v 1e308 0 0",
    "f 1 2 3",
    "f 1 1 1",
    "f -9 2 3",
    "x,y",
    "\u{feff}",
];

/// One edit of a file.
#[derive(Debug, Clone)]
enum Edit {
    Insert(usize, usize),
    Replace(usize, usize, usize),
    Truncate(usize),
    Flip(usize, u8),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), 0..TOKENS.len()).prop_map(|(at, t)| Edit::Insert(at, t)),
        (any::<usize>(), 0..24_usize, 0..TOKENS.len())
            .prop_map(|(at, n, t)| Edit::Replace(at, n, t)),
        any::<usize>().prop_map(Edit::Truncate),
        (any::<usize>(), any::<u8>()).prop_map(|(at, b)| Edit::Flip(at, b)),
    ]
}

fn apply(mut bytes: Vec<u8>, edits: &[Edit]) -> Vec<u8> {
    for edit in edits {
        let len = bytes.len().max(1);
        match *edit {
            Edit::Insert(at, t) => {
                let at = at % len;
                bytes.splice(at.min(bytes.len())..at.min(bytes.len()), TOKENS[t].bytes());
            }
            Edit::Replace(at, n, t) => {
                let at = (at % len).min(bytes.len());
                let end = (at + n).min(bytes.len());
                bytes.splice(at..end, TOKENS[t].bytes());
            }
            Edit::Truncate(at) => bytes.truncate(at % len),
            Edit::Flip(at, b) => {
                if let Some(byte) = bytes.get_mut(at % len) {
                    *byte ^= b | 1;
                }
            }
        }
    }
    bytes
}

fn check(loader: Loader, bytes: &[u8]) -> Result<(), TestCaseError> {
    if let Err(rejection) = loader.load(bytes) {
        prop_assert!(
            matches!(rejection.status, 1 | 2),
            "{loader:?}: {rejection:?}"
        );
        prop_assert!(
            rejection.message.starts_with(loader.file_name()),
            "{loader:?}: the message does not name the file: {rejection:?}"
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn malformed_files_are_rejected_never_a_panic(
        which in 0..Loader::ALL.len(),
        edits in prop::collection::vec(edit(), 1..6),
    ) {
        let loader = Loader::ALL[which];
        check(loader, &apply(seed(loader), &edits))?;
    }

    #[test]
    fn random_bytes_are_rejected_never_a_panic(
        which in 0..Loader::ALL.len(),
        bytes in prop::collection::vec(any::<u8>(), 0..256),
    ) {
        let loader = Loader::ALL[which];
        check(loader, &bytes)?;
    }
}

/// The command that reads a `loader` file at `path`, and the file's extension.
fn command(loader: Loader, path: &str) -> Vec<String> {
    let fx = |name: &str| fixture(name).display().to_string();
    let args: Vec<String> = match loader {
        Loader::Robot => vec!["ctr".into(), "shape".into(), path.into()],
        Loader::Arcs => vec!["ctr".into(), "arcs".into(), path.into()],
        Loader::HexapodGeometry => {
            let pose = "0,0,0,0,0,0";
            vec![
                "hexapod".into(),
                "ik".into(),
                path.into(),
                "--pose".into(),
                pose.into(),
            ]
        }
        Loader::Points => vec!["fit".into(), "circle".into(), path.into()],
        Loader::Measurements => {
            let nominal = fx("hexapod-calib-nominal.ron");
            vec!["hexapod".into(), "calibrate".into(), nominal, path.into()]
        }
        Loader::Obj => {
            let robot = fx("ctr-two-tube.ron");
            let rest = ["--samples", "16", "--obstacles", path];
            ["ctr", "workspace", robot.as_str()]
                .into_iter()
                .chain(rest)
                .map(str::to_owned)
                .collect()
        }
        Loader::Image => vec!["fit".into(), "image".into(), path.into()],
        Loader::DesignTask => [
            "ctr",
            "design",
            path,
            "--population",
            "8",
            "--generations",
            "1",
        ]
        .into_iter()
        .map(str::to_owned)
        .collect(),
    };
    args
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3, ..ProptestConfig::default() })]

    #[test]
    fn malformed_files_exit_2_or_1_through_the_commands(
        edits in prop::collection::vec(edit(), 1..4),
    ) {
        let env = TestEnv::new();
        for loader in Loader::ALL {
            let name = loader.file_name();
            env.write(name, apply(seed(loader), &edits));
            let out = env.run(&command(loader, name));
            prop_assert!(!out.stderr.contains("panicked"), "{loader:?}: {out:?}");
            if out.status != 0 {
                prop_assert!(matches!(out.status, 1 | 2), "{loader:?}: {out:?}");
                prop_assert!(out.stderr.starts_with("error: "), "{loader:?}: {out:?}");
            }
        }
    }
}
