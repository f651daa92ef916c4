//! The course guide runs: every `microkin …` command of `docs/course.md` is run with this
//! build's binary, and the output excerpt the guide quotes after it must match the output to
//! the digits shown. The pictures the commands write under `docs/img/` must equal the
//! committed ones (the README's gallery and the guide's figures), so a guide or a gallery
//! that drifts from the code fails CI.
//!
//! Format of the guide (see its "How to read this guide" note):
//! - a ```` ```sh ```` block holds commands, one per line; lines starting with `microkin ` are
//!   run in order (other lines, e.g. `cargo build`, are for the reader only);
//!   ```` ```sh shared ```` marks commands that read `../shared/data` and the section says so;
//! - the next fenced block, when it is ```` ```text ````, is an excerpt of the commands'
//!   output (stdout then stderr, all commands of the block in order): each of its lines must
//!   be a line of the output, in order (lines may be left out; a line `…` marks a gap). A
//!   number in the excerpt matches when the output's number rounds to it (`0.01415` matches
//!   `0.0141545`); the text between numbers must be equal (runs of spaces count as one);
//! - when it is ```` ```json ````, it is a subset of the JSON the block's last command printed:
//!   every key present with the same structure, numbers to the digits shown.
//!
//! The commands run in a sandbox: `repo/` with a link to the project's `fixtures/` and an
//! empty `docs/img/`, and — for the test with real data — `shared/` linked to the project's
//! `../shared`. `guide_runs_without_shared_data` runs every section that does not need
//! `../shared` with no `shared/` beside the sandbox, so those sections cannot depend on it;
//! `guide_runs_with_shared_data` runs the whole guide when `../shared` is present (and says
//! it skipped otherwise). `MICROKIN_BLESS_GALLERY=1` (what `scripts/gallery.sh` sets) copies
//! the regenerated pictures into `docs/img/` instead of comparing them.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// One runnable step of the guide: a command block and the excerpt after it.
#[derive(Debug)]
struct Step {
    /// 1-based line of the command block in the guide.
    line: usize,
    commands: Vec<String>,
    shared: bool,
    expect: Option<Expect>,
}

#[derive(Debug)]
enum Expect {
    Text(String),
    Json(String),
}

/// A fenced block: its info string, body and 1-based starting line, and the nearest
/// heading's section text before it.
struct Fence {
    info: String,
    body: String,
    line: usize,
    section: String,
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `../shared` beside the project, or the folder `MICROKIN_SHARED` names (a missing folder
/// there shows the real-data sections being skipped).
fn shared_dir() -> PathBuf {
    std::env::var_os("MICROKIN_SHARED").map_or_else(|| repo().join("../shared"), PathBuf::from)
}

fn guide() -> String {
    std::fs::read_to_string(repo().join("docs/course.md")).expect("docs/course.md")
}

fn fences(markdown: &str) -> Vec<Fence> {
    let mut fences = Vec::new();
    let mut open: Option<Fence> = None;
    let mut section = String::new();
    for (i, line) in markdown.lines().enumerate() {
        if let Some(fence) = open.as_mut() {
            if line.trim_start() == "```" {
                fences.push(open.take().unwrap());
            } else {
                fence.body.push_str(line);
                fence.body.push('\n');
            }
        } else if let Some(info) = line.trim_start().strip_prefix("```") {
            open = Some(Fence {
                info: info.trim().to_owned(),
                body: String::new(),
                line: i + 1,
                section: section.clone(),
            });
        } else if line.starts_with('#') {
            section = format!("{line}\n");
        } else {
            section.push_str(line);
            section.push('\n');
        }
    }
    assert!(
        open.is_none(),
        "docs/course.md: a fenced block is not closed"
    );
    fences
}

fn steps(markdown: &str) -> Vec<Step> {
    let fences = fences(markdown);
    let mut steps = Vec::new();
    for (k, fence) in fences.iter().enumerate() {
        let mut words = fence.info.split_whitespace();
        if words.next() != Some("sh") {
            continue;
        }
        let shared = words.any(|w| w == "shared");
        let commands: Vec<String> = fence
            .body
            .lines()
            .map(str::trim)
            .filter(|l| l.starts_with("microkin "))
            .map(str::to_owned)
            .collect();
        if commands.is_empty() {
            continue;
        }
        for command in &commands {
            assert!(
                !command.contains(['"', '\'', '\\', '|', '>', '<', '$', '#']),
                "docs/course.md:{}: keep commands plain (no quotes, pipes, redirections or \
                 comments): {command}",
                fence.line
            );
            assert_eq!(
                command.contains("../shared"),
                shared,
                "docs/course.md:{}: a command block that reads ../shared must be marked \
                 ```sh shared (and only such a block): {command}",
                fence.line
            );
        }
        if shared {
            assert!(
                fence.section.contains("Needs `../shared/data`"),
                "docs/course.md:{}: the section of a `sh shared` block must say \
                 \"Needs `../shared/data`\"",
                fence.line
            );
        }
        let expect = fences.get(k + 1).and_then(|next| match next.info.as_str() {
            "text" => Some(Expect::Text(next.body.clone())),
            "json" => Some(Expect::Json(next.body.clone())),
            _ => None,
        });
        steps.push(Step {
            line: fence.line,
            commands,
            shared,
            expect,
        });
    }
    steps
}

/// The sandbox the guide's commands run in.
struct Sandbox {
    root: PathBuf,
}

impl Sandbox {
    fn new(name: &str, with_shared: bool) -> Self {
        let root =
            std::env::temp_dir().join(format!("microkin-guide-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        std::fs::create_dir_all(root.join("repo/docs/img")).unwrap();
        symlink(&repo().join("fixtures"), &root.join("repo/fixtures"));
        if with_shared {
            symlink(&shared_dir(), &root.join("shared"));
        }
        Self { root }
    }

    fn cwd(&self) -> PathBuf {
        self.root.join("repo")
    }

    fn img(&self) -> PathBuf {
        self.root.join("repo/docs/img")
    }
}

impl Drop for Sandbox {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.root);
    }
}

#[cfg(unix)]
fn symlink(target: &Path, link: &Path) {
    std::os::unix::fs::symlink(target.canonicalize().unwrap(), link).unwrap();
}

#[cfg(not(unix))]
fn symlink(_target: &Path, _link: &Path) {
    panic!("the course guide test needs symbolic links (Unix)");
}

fn binary() -> PathBuf {
    std::env::var_os("MICROKIN_BIN").map_or_else(
        || PathBuf::from(env!("CARGO_BIN_EXE_microkin")),
        PathBuf::from,
    )
}

/// Runs a step's commands; returns (stdout + stderr of all, stdout of the last).
fn run(step: &Step, sandbox: &Sandbox) -> (String, String) {
    let mut all = String::new();
    let mut last = String::new();
    for command in &step.commands {
        let args: Vec<&str> = command.split_whitespace().skip(1).collect();
        let output = Command::new(binary())
            .args(&args)
            .current_dir(sandbox.cwd())
            .output()
            .expect("run microkin");
        let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
        let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
        assert!(
            output.status.success(),
            "docs/course.md:{}: `{command}` failed ({}):\n{stderr}",
            step.line,
            output.status
        );
        all.push_str(&stdout);
        all.push_str(&stderr);
        last = stdout;
    }
    (all, last)
}

/// A line split into text and numbers (number tokens keep their text, for the digits).
#[derive(Debug, PartialEq)]
enum Token {
    Text(String),
    Number(String),
}

fn tokens(line: &str) -> Vec<Token> {
    let chars: Vec<char> = line.chars().collect();
    let mut out = Vec::new();
    let mut text = String::new();
    let mut i = 0;
    while i < chars.len() {
        let minus = (chars[i] == '-' || chars[i] == '−')
            && chars.get(i + 1).is_some_and(char::is_ascii_digit)
            && (i == 0 || !chars[i - 1].is_alphanumeric());
        if chars[i].is_ascii_digit() || minus {
            let start = i;
            i += 1;
            while i < chars.len() && chars[i].is_ascii_digit() {
                i += 1;
            }
            if i + 1 < chars.len() && chars[i] == '.' && chars[i + 1].is_ascii_digit() {
                i += 1;
                while i < chars.len() && chars[i].is_ascii_digit() {
                    i += 1;
                }
            }
            if i + 1 < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                let mut j = i + 1;
                if chars[j] == '-' || chars[j] == '+' {
                    j += 1;
                }
                if chars.get(j).is_some_and(char::is_ascii_digit) {
                    i = j;
                    while i < chars.len() && chars[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let normalised = text.split_whitespace().collect::<Vec<_>>().join(" ");
            out.push(Token::Text(normalised));
            text.clear();
            let number: String = chars[start..i].iter().collect();
            out.push(Token::Number(number.replace('−', "-")));
        } else {
            text.push(chars[i]);
            i += 1;
        }
    }
    out.push(Token::Text(
        text.split_whitespace().collect::<Vec<_>>().join(" "),
    ));
    out
}

/// Half a unit of the last digit `shown` has (its rounding interval's half-width).
fn half_unit(shown: &str) -> f64 {
    let (mantissa, exponent) = shown
        .split_once(['e', 'E'])
        .map_or((shown, 0), |(m, e)| (m, e.parse::<i32>().unwrap()));
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len() as i32);
    0.5 * 10f64.powi(exponent - decimals)
}

/// Whether the output's number rounds to the number shown.
fn rounds_to(actual: f64, shown: &str) -> bool {
    let value: f64 = shown.parse().unwrap();
    (actual - value).abs() <= half_unit(shown) * (1.0 + 1e-9) + 1e-300
}

fn line_matches(expected: &str, actual: &str) -> bool {
    let (e, a) = (tokens(expected), tokens(actual));
    e.len() == a.len()
        && e.iter().zip(&a).all(|pair| match pair {
            (Token::Text(x), Token::Text(y)) => x == y,
            (Token::Number(x), Token::Number(y)) => rounds_to(y.parse().unwrap(), x),
            _ => false,
        })
}

/// Every excerpt line found in the output, in order.
fn check_text(step: &Step, excerpt: &str, output: &str) {
    let lines: Vec<&str> = output.lines().collect();
    let mut at = 0;
    for expected in excerpt.lines() {
        if expected.trim().is_empty() || expected.trim() == "…" {
            continue;
        }
        match (at..lines.len()).find(|&j| line_matches(expected, lines[j])) {
            Some(j) => at = j + 1,
            None => panic!(
                "docs/course.md:{}: the excerpt line\n  {expected}\nis not in the output of \
                 {:?} (after the lines already matched); the output was:\n{output}",
                step.line, step.commands
            ),
        }
    }
}

fn check_json(step: &Step, excerpt: &str, output: &str) {
    for token in tokens(excerpt) {
        if let Token::Number(n) = token {
            assert!(
                !(n.contains('.') && !n.contains(['e', 'E']) && n.ends_with('0')),
                "docs/course.md:{}: write JSON excerpt numbers without trailing zeros ({n}): \
                 the digits shown are what is checked",
                step.line
            );
        }
    }
    let expected: serde_json::Value = serde_json::from_str(excerpt)
        .unwrap_or_else(|e| panic!("docs/course.md:{}: excerpt is not JSON: {e}", step.line));
    let actual: serde_json::Value = serde_json::from_str(output).unwrap_or_else(|e| {
        panic!(
            "docs/course.md:{}: {:?} did not print JSON: {e}",
            step.line, step.commands
        )
    });
    if let Err(path) = json_subset(&expected, &actual, String::new()) {
        panic!(
            "docs/course.md:{}: the JSON excerpt differs from the output at `{path}`; the \
             output was:\n{output}",
            step.line
        );
    }
}

fn json_subset(e: &serde_json::Value, a: &serde_json::Value, path: String) -> Result<(), String> {
    use serde_json::Value;
    match (e, a) {
        (Value::Object(e), Value::Object(a)) => e.iter().try_for_each(|(k, v)| {
            let path = format!("{path}.{k}");
            a.get(k)
                .map_or(Err(path.clone()), |w| json_subset(v, w, path))
        }),
        (Value::Array(e), Value::Array(a)) if e.len() == a.len() => e
            .iter()
            .zip(a)
            .enumerate()
            .try_for_each(|(i, (v, w))| json_subset(v, w, format!("{path}[{i}]"))),
        (Value::Number(e), Value::Number(a)) => {
            let shown = e.to_string();
            if rounds_to(a.as_f64().unwrap(), &shown) {
                Ok(())
            } else {
                Err(path)
            }
        }
        _ if e == a => Ok(()),
        _ => Err(path),
    }
}

/// Compares the pictures the commands wrote with the committed ones (or, blessing,
/// replaces the committed ones); `expected` names the pictures these steps must write.
fn check_pictures(sandbox: &Sandbox, expected: &[String]) {
    let bless = std::env::var_os("MICROKIN_BLESS_GALLERY").is_some();
    let committed = repo().join("docs/img");
    let mut problems = Vec::new();
    for name in expected {
        let produced = sandbox.img().join(name);
        let Ok(new) = std::fs::read(&produced) else {
            problems.push(format!("{name}: no command of the guide wrote it"));
            continue;
        };
        if bless {
            std::fs::create_dir_all(&committed).unwrap();
            std::fs::write(committed.join(name), &new).unwrap();
        } else if std::fs::read(committed.join(name)).ok().as_deref() != Some(new.as_slice()) {
            problems.push(format!(
                "docs/img/{name} is not what the guide's command writes now: run \
                 scripts/gallery.sh and commit the result"
            ));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The `docs/img/…` files the commands of `steps` write.
fn pictures(steps: &[&Step]) -> Vec<String> {
    let mut names: Vec<String> = steps
        .iter()
        .flat_map(|s| &s.commands)
        .flat_map(|c| c.split_whitespace())
        .filter_map(|w| w.strip_prefix("docs/img/"))
        .map(str::to_owned)
        .collect();
    names.sort();
    names.dedup();
    names
}

fn run_steps(steps: &[&Step], sandbox: &Sandbox) {
    for step in steps {
        let (all, last) = run(step, sandbox);
        match &step.expect {
            Some(Expect::Text(excerpt)) => check_text(step, excerpt, &all),
            Some(Expect::Json(excerpt)) => check_json(step, excerpt, &last),
            None => {}
        }
    }
}

#[test]
fn guide_runs_without_shared_data() {
    let guide = guide();
    let steps = steps(&guide);
    let own: Vec<&Step> = steps.iter().filter(|s| !s.shared).collect();
    assert!(own.len() >= 20, "only {} runnable steps found", own.len());
    let sandbox = Sandbox::new("own", false);
    run_steps(&own, &sandbox);
    check_pictures(&sandbox, &pictures(&own));
    let skipped = steps.len() - own.len();
    eprintln!(
        "{} steps run without ../shared, {skipped} that need it skipped",
        own.len()
    );
}

#[test]
fn guide_runs_with_shared_data() {
    let guide = guide();
    let steps = steps(&guide);
    let shared: Vec<&Step> = steps.iter().filter(|s| s.shared).collect();
    assert!(!shared.is_empty(), "the guide has no real-data section");
    if !shared_dir().join("data").exists() {
        eprintln!(
            "skipped: ../shared/data absent ({} steps need it)",
            shared.len()
        );
        return;
    }
    // the whole guide in order: real-data steps may use files earlier steps wrote
    let all: Vec<&Step> = steps.iter().collect();
    let sandbox = Sandbox::new("all", true);
    run_steps(&all, &sandbox);
    check_pictures(&sandbox, &pictures(&shared));
}

#[test]
fn pictures_are_plain_svg_and_every_figure_exists() {
    let committed = repo().join("docs/img");
    for entry in std::fs::read_dir(&committed).expect("docs/img") {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        assert!(name.ends_with(".svg"), "docs/img/{name}: only SVG pictures");
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(svg.starts_with("<svg"), "docs/img/{name}: not an SVG");
        let handler = svg.split(" on").skip(1).any(|rest| {
            let name_len = rest.chars().take_while(char::is_ascii_lowercase).count();
            name_len > 0 && rest[name_len..].starts_with("=\"")
        });
        assert!(
            !svg.contains("<script") && !handler && !svg.contains("href=\"http"),
            "docs/img/{name}: scripts, event handlers or external links"
        );
        for family in svg.split("font-family=\"").skip(1) {
            let family = &family[..family.find('"').unwrap()];
            assert!(
                ["sans-serif", "serif", "monospace"]
                    .iter()
                    .any(|g| family.trim_end().ends_with(g)),
                "docs/img/{name}: font family `{family}` does not end with a generic family"
            );
        }
    }
    // no stale picture: every committed one is written by a command of the guide
    let steps = steps(&guide());
    let written = pictures(&steps.iter().collect::<Vec<_>>());
    for entry in std::fs::read_dir(&committed).unwrap() {
        let name = entry.unwrap().file_name().to_string_lossy().into_owned();
        assert!(
            written.contains(&name),
            "docs/img/{name} is written by no command of docs/course.md: remove it"
        );
    }
    // the README's gallery: pictures the guide writes without ../shared, so CI checks them
    let own = pictures(&steps.iter().filter(|s| !s.shared).collect::<Vec<_>>());
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    let gallery: Vec<&str> = readme
        .split("](docs/img/")
        .skip(1)
        .map(|rest| &rest[..rest.find(')').unwrap()])
        .collect();
    assert!(
        gallery.len() >= 5,
        "the README's gallery has {} pictures",
        gallery.len()
    );
    for name in gallery {
        assert!(
            own.iter().any(|n| n == name),
            "README.md shows docs/img/{name}, which no guide command writes without ../shared"
        );
    }
    for (file, prefix) in [("docs/course.md", "img/"), ("README.md", "docs/img/")] {
        let text = std::fs::read_to_string(repo().join(file)).unwrap();
        for link in text.split("](").skip(1) {
            let target = &link[..link.find(')').unwrap_or(0)];
            if let Some(name) = target.strip_prefix(prefix) {
                assert!(
                    committed.join(name).exists(),
                    "{file}: links to docs/img/{name}, which is not committed"
                );
            }
        }
    }
}

#[test]
fn excerpt_numbers_match_to_the_digits_shown() {
    assert!(line_matches(
        "tip (0.01415, -0.0004448)",
        "tip (0.0141545, -0.000444822)"
    ));
    assert!(!line_matches(
        "tip (0.01416, -0.0004448)",
        "tip (0.0141545, -0.000444822)"
    ));
    assert!(!line_matches("tip (0.01415)", "tip [0.01415]"));
    assert!(line_matches("κ −1.2e-3 /px", "κ -0.0012 /px"));
    assert!(line_matches("1.5e-5", "1.46e-5"));
    assert!(!line_matches("1.5e-5", "1.56e-5"));
    assert!(line_matches(
        "  0 0–35   -0.00083825",
        "0    0–35 -0.00083825"
    ));
    assert!(!line_matches("leg 1", "leg 2"));
    assert!((half_unit("0.0012") - 0.5e-4).abs() < 1e-18);
    assert!(
        json_subset(
            &serde_json::json!({"a": [1.25, 2.0]}),
            &serde_json::json!({"a": [1.2549, 2.0], "b": 3}),
            String::new()
        )
        .is_ok()
    );
    assert!(
        json_subset(
            &serde_json::json!({"a": [1.25]}),
            &serde_json::json!({"a": [1.256]}),
            String::new()
        )
        .is_err()
    );
}

#[test]
fn calibration_walkthrough_runs() {
    let text = std::fs::read_to_string(repo().join("docs/ctr-calibration.md"))
        .expect("docs/ctr-calibration.md");
    let steps = steps(&text);
    let all: Vec<&Step> = steps.iter().collect();
    assert!(all.len() >= 3, "only {} runnable steps found", all.len());
    let sandbox = Sandbox::new("calibration", false);
    run_steps(&all, &sandbox);
}
