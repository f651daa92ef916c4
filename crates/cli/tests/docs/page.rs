//! The pages of the documentation and their runnable steps.

use std::path::{Path, PathBuf};

/// The repository's root.
pub(crate) fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A page of the documentation: `README.md` or `docs/NAME.md`.
pub(crate) struct Page {
    /// The page's path relative to the repository, e.g. `docs/ctr.md`.
    pub(crate) name: String,
    pub(crate) text: String,
}

/// `README.md` and every `docs/*.md`, in name order.
pub(crate) fn pages() -> Vec<Page> {
    let mut names = vec!["README.md".to_owned()];
    let mut docs: Vec<String> = std::fs::read_dir(repo().join("docs"))
        .expect("docs/")
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".md"))
        .map(|n| format!("docs/{n}"))
        .collect();
    docs.sort();
    names.extend(docs);
    names
        .into_iter()
        .map(|name| {
            let text = std::fs::read_to_string(repo().join(&name))
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            Page { name, text }
        })
        .collect()
}

/// One runnable step of a page: a command block and the excerpt after it.
#[derive(Debug)]
pub(crate) struct Step {
    /// `PAGE:LINE` of the command block.
    pub(crate) place: String,
    pub(crate) commands: Vec<String>,
    /// The block reads the course's real data (`sh shared`).
    pub(crate) shared: bool,
    /// The exit status every command of the block must have (`sh exit=N`; default 0).
    pub(crate) status: i32,
    pub(crate) expect: Option<Expect>,
}

#[derive(Debug)]
pub(crate) enum Expect {
    Text(String),
    Json(String),
}

/// A fenced block: its info string, body and 1-based starting line, and the nearest
/// heading's section text before it.
pub(crate) struct Fence {
    pub(crate) info: String,
    pub(crate) body: String,
    pub(crate) line: usize,
    pub(crate) section: String,
}

pub(crate) fn fences(page: &Page) -> Vec<Fence> {
    let mut fences = Vec::new();
    let mut open: Option<Fence> = None;
    let mut section = String::new();
    for (i, line) in page.text.lines().enumerate() {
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
        "{}: a fenced block is not closed",
        page.name
    );
    fences
}

/// A command line of a shell block without its trailing comment (`  # …`).
fn command(line: &str) -> &str {
    line.find(" #").map_or(line, |at| &line[..at]).trim_end()
}

/// The runnable steps of a page: every `microkin …` line of its `sh` blocks.
pub(crate) fn steps(page: &Page) -> Vec<Step> {
    let fences = fences(page);
    let mut steps = Vec::new();
    for (k, fence) in fences.iter().enumerate() {
        let mut words = fence.info.split_whitespace();
        if words.next() != Some("sh") {
            continue;
        }
        let place = format!("{}:{}", page.name, fence.line);
        let (mut shared, mut status) = (false, 0);
        for word in words {
            match word {
                "shared" => shared = true,
                _ => {
                    status = word
                        .strip_prefix("exit=")
                        .and_then(|s| s.parse().ok())
                        .unwrap_or_else(|| panic!("{place}: unknown block option `{word}`"));
                }
            }
        }
        let commands: Vec<String> = fence
            .body
            .lines()
            .map(str::trim)
            .filter(|l| l.starts_with("microkin "))
            .map(|l| command(l).to_owned())
            .collect();
        if commands.is_empty() {
            continue;
        }
        for command in &commands {
            assert!(
                !command.contains(['"', '\'', '\\', '|', '>', '<', '$', '#', ';', '&']),
                "{place}: keep commands plain (no quotes, pipes, redirections, variables or \
                 continuations): {command}"
            );
            assert_eq!(
                command.contains("../shared"),
                shared,
                "{place}: a command block that reads ../shared must be marked ```sh shared \
                 (and only such a block): {command}"
            );
        }
        if shared {
            assert!(
                fence.section.contains("Needs `../shared/data`"),
                "{place}: the section of a `sh shared` block must say \"Needs `../shared/data`\""
            );
        }
        let expect = fences.get(k + 1).and_then(|next| match next.info.as_str() {
            "text" => Some(Expect::Text(next.body.clone())),
            "json" => Some(Expect::Json(next.body.clone())),
            _ => None,
        });
        steps.push(Step {
            place,
            commands,
            shared,
            status,
            expect,
        });
    }
    steps
}

/// The `docs/img/…` files the commands of `steps` write.
pub(crate) fn pictures(steps: &[&Step]) -> Vec<String> {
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
