//! The documentation runs: every `microkin …` command in a shell block of `README.md` and
//! `docs/*.md` is run with this build's binary, and the output excerpt the page quotes after
//! it must match the output to the digits shown. The pictures the commands write under
//! `docs/img/` must equal the committed ones, and every relative link and image of those
//! pages must resolve, so a page that drifts from the code fails CI.
//!
//! Format of a page:
//! - a ```` ```sh ```` block holds commands, one per line; lines starting with `microkin ` are
//!   run in order (other lines, e.g. `cargo build`, are for the reader only; a trailing
//!   `  # comment` is not part of the command). ```` ```sh shared ```` marks commands that
//!   read `../shared/data`, and the section says so (only the course guide has them);
//!   ```` ```sh exit=N ```` says that every command of the block exits with status N;
//! - the next fenced block, when it is ```` ```text ````, is an excerpt of the commands'
//!   output (stdout then stderr, all commands of the block in order): each of its lines must
//!   be a line of the output, in order (lines may be left out; a line `…` marks a gap). A
//!   number in the excerpt matches when the output's number rounds to it (`0.01415` matches
//!   `0.0141545`); the text between numbers must be equal (runs of spaces count as one);
//! - when it is ```` ```json ````, it is a subset of the JSON the block's last command printed:
//!   every key present with the same structure, numbers to the digits shown.
//!
//! Each page's commands run in order in a sandbox of their own: `repo/` with a link to the
//! project's `fixtures/` and an empty `docs/img/`, and — for the test with real data —
//! `shared/` linked to the project's `../shared`. `pages_run_without_shared_data` runs every
//! block that does not need `../shared`, with no `shared/` beside the sandbox;
//! `pages_run_with_shared_data` runs the pages that have such blocks whole when `../shared`
//! is present (and says it skipped otherwise). `MICROKIN_BLESS_GALLERY=1` (what
//! `scripts/gallery.sh` sets) copies the regenerated pictures into `docs/img/` instead of
//! comparing them. `MICROKIN_DOCS=docs/ctr.md` runs one page only.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

mod excerpt;
mod links;
mod page;

use std::path::{Path, PathBuf};
use std::process::Command;

use excerpt::{check_json, check_text};
use page::{Expect, Page, Step, pages, pictures, repo, steps};

/// `../shared` beside the project, or the folder `MICROKIN_SHARED` names (a missing folder
/// there shows the real-data sections being skipped).
fn shared_dir() -> PathBuf {
    std::env::var_os("MICROKIN_SHARED").map_or_else(|| repo().join("../shared"), PathBuf::from)
}

/// The pages to run: all, or the one `MICROKIN_DOCS` names.
fn selected() -> Vec<Page> {
    let only = std::env::var("MICROKIN_DOCS").ok();
    pages()
        .into_iter()
        .filter(|p| only.as_deref().is_none_or(|o| o == p.name))
        .collect()
}

/// The sandbox a page's commands run in.
struct Sandbox {
    root: PathBuf,
}

impl Sandbox {
    fn new(name: &str, with_shared: bool) -> Self {
        let tag: String = name
            .chars()
            .map(|c| if c.is_alphanumeric() { c } else { '-' })
            .collect();
        // The tests with and without the shared data run the same pages at the same time:
        // each has its own sandbox.
        let kind = if with_shared { "shared" } else { "plain" };
        let root =
            std::env::temp_dir().join(format!("microkin-docs-{tag}-{kind}-{}", std::process::id()));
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
    panic!("the documentation test needs symbolic links (Unix)");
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
        assert_eq!(
            output.status.code(),
            Some(step.status),
            "{}: `{command}` exited with {} (the page says {}):\n{stderr}",
            step.place,
            output.status,
            step.status
        );
        all.push_str(&stdout);
        all.push_str(&stderr);
        last = stdout;
    }
    (all, last)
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

/// Compares the pictures the commands wrote with the committed ones (or, blessing,
/// replaces the committed ones); `expected` names the pictures these steps must write.
fn check_pictures(sandbox: &Sandbox, expected: &[String]) {
    let bless = std::env::var_os("MICROKIN_BLESS_GALLERY").is_some();
    let committed = repo().join("docs/img");
    let mut problems = Vec::new();
    for name in expected {
        let produced = sandbox.img().join(name);
        let Ok(new) = std::fs::read(&produced) else {
            problems.push(format!("{name}: no command of the pages wrote it"));
            continue;
        };
        if bless {
            std::fs::create_dir_all(&committed).unwrap();
            std::fs::write(committed.join(name), &new).unwrap();
        } else if std::fs::read(committed.join(name)).ok().as_deref() != Some(new.as_slice()) {
            problems.push(format!(
                "docs/img/{name} is not what the pages' command writes now: run \
                 scripts/gallery.sh and commit the result"
            ));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn pages_run_without_shared_data() {
    let mut run_count = 0;
    for page in selected() {
        let steps = steps(&page);
        let own: Vec<&Step> = steps.iter().filter(|s| !s.shared).collect();
        if own.is_empty() {
            continue;
        }
        let sandbox = Sandbox::new(&page.name, false);
        run_steps(&own, &sandbox);
        check_pictures(&sandbox, &pictures(&own));
        run_count += own.len();
        eprintln!(
            "{}: {} steps run without ../shared, {} that need it skipped",
            page.name,
            own.len(),
            steps.len() - own.len()
        );
    }
    assert!(run_count >= 20, "only {run_count} runnable steps found");
}

#[test]
fn pages_run_with_shared_data() {
    for page in selected() {
        let steps = steps(&page);
        let shared: Vec<&Step> = steps.iter().filter(|s| s.shared).collect();
        if shared.is_empty() {
            continue;
        }
        if !shared_dir().join("data").exists() {
            eprintln!(
                "{}: skipped: ../shared/data absent ({} steps need it)",
                page.name,
                shared.len()
            );
            continue;
        }
        // the whole page in order: real-data steps may use files earlier steps wrote
        let all: Vec<&Step> = steps.iter().collect();
        let sandbox = Sandbox::new(&page.name, true);
        run_steps(&all, &sandbox);
        check_pictures(&sandbox, &pictures(&shared));
    }
}

#[test]
fn course_guide_has_real_data_sections() {
    let pages = pages();
    let guide = pages.iter().find(|p| p.name == "docs/course.md").unwrap();
    assert!(steps(guide).iter().any(|s| s.shared));
    for page in &pages {
        if page.name != "docs/course.md" {
            assert!(
                !page.text.contains("../shared"),
                "{}: only the course guide names ../shared (the course's own data)",
                page.name
            );
        }
    }
}

/// An SVG picture must be plain: no scripts, event handlers or external links, and every
/// font family ending with a generic one.
fn check_svg(name: &str, svg: &str) {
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

#[test]
fn pictures_are_current_and_used() {
    let pages = pages();
    let all_steps: Vec<Step> = pages.iter().flat_map(steps).collect();
    let written = pictures(&all_steps.iter().collect::<Vec<_>>());
    let own = pictures(&all_steps.iter().filter(|s| !s.shared).collect::<Vec<_>>());
    let linked: Vec<String> = pages
        .iter()
        .flat_map(|p| {
            let dir = Path::new(&p.name).parent().unwrap().to_owned();
            links::links(p)
                .into_iter()
                .map(move |(_, t)| dir.join(t).to_string_lossy().replace("\\", "/"))
        })
        .collect();
    let committed = repo().join("docs/img");
    for entry in std::fs::read_dir(&committed).expect("docs/img") {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if name.ends_with(".svg") {
            check_svg(&name, &std::fs::read_to_string(&path).unwrap());
            // no stale picture: every committed SVG is written by a command of the pages
            assert!(
                written.contains(&name),
                "docs/img/{name} is written by no command of the pages: remove it"
            );
        } else {
            // screenshots (PNG) are made by hand: each must be shown by a page
            assert!(
                name.ends_with(".png"),
                "docs/img/{name}: only SVG pictures and PNG screenshots"
            );
            let shown = linked.iter().any(|l| {
                l.trim_start_matches("./")
                    .ends_with(&format!("docs/img/{name}"))
                    || l.ends_with(&format!("/img/{name}"))
            });
            assert!(shown, "docs/img/{name} is shown by no page: remove it");
        }
    }
    // the README's gallery: SVGs the pages write without ../shared, so CI checks them
    let readme = pages.iter().find(|p| p.name == "README.md").unwrap();
    let gallery: Vec<&str> = readme
        .text
        .split("](docs/img/")
        .skip(1)
        .map(|rest| &rest[..rest.find(')').unwrap()])
        .filter(|name| name.ends_with(".svg"))
        .collect();
    assert!(
        gallery.len() >= 5,
        "the README's gallery has {} pictures",
        gallery.len()
    );
    for name in gallery {
        assert!(
            own.iter().any(|n| n == name),
            "README.md shows docs/img/{name}, which no command writes without ../shared"
        );
    }
}

#[test]
fn every_relative_link_and_image_resolves() {
    let mut problems = Vec::new();
    for page in pages() {
        for (line, target) in links::links(&page) {
            if let Some(problem) = links::problem(&repo(), &page, &target) {
                problems.push(format!("{}:{line}: {problem}", page.name));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn anchors_are_those_of_github() {
    assert_eq!(
        links::slug(" Torsion at scale: certified, continued"),
        "torsion-at-scale-certified-continued"
    );
    assert_eq!(
        links::slug(" `microkin ctr arcs FILE.ron`"),
        "microkin-ctr-arcs-fileron"
    );
    assert_eq!(
        links::slug(" 3b. External loads (Rucker, Jones, Webster 2010)"),
        "3b-external-loads-rucker-jones-webster-2010"
    );
    assert_eq!(
        links::anchors("# A\n## A\n```\n# not a heading\n```\n"),
        ["a", "a-1"]
    );
}

#[test]
fn a_broken_link_is_found() {
    let page = Page {
        name: "docs/x.md".to_owned(),
        text: "see [a](missing.md), [b](../README.md#no-such-heading), `[c](ignored)`, \
               [d](https://example.org/x) and [e](course.md)\n```text\n[f](in-code)\n```\n"
            .to_owned(),
    };
    let found: Vec<String> = links::links(&page).into_iter().map(|(_, t)| t).collect();
    assert_eq!(
        found,
        [
            "missing.md",
            "../README.md#no-such-heading",
            "https://example.org/x",
            "course.md"
        ]
    );
    let problems: Vec<bool> = found
        .iter()
        .map(|t| links::problem(&repo(), &page, t).is_some())
        .collect();
    assert_eq!(problems, [true, true, false, false]);
}

#[test]
fn excerpt_numbers_match_to_the_digits_shown() {
    use excerpt::{half_unit, json_subset, line_matches};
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
