//! Links of a page: every relative link and image must name a file of the repository, and
//! an anchor into a page must name one of its headings.

use std::path::{Component, Path, PathBuf};

use crate::page::{Page, fences};

/// The targets of every `[text](target)` and `![alt](target)` outside code blocks and
/// inline code, with their 1-based lines.
pub(crate) fn links(page: &Page) -> Vec<(usize, String)> {
    let code_lines: Vec<(usize, usize)> = fences(page)
        .iter()
        .map(|f| (f.line, f.line + f.body.lines().count() + 1))
        .collect();
    let mut out = Vec::new();
    for (i, line) in page.text.lines().enumerate() {
        let number = i + 1;
        if code_lines.iter().any(|&(a, b)| (a..=b).contains(&number)) {
            continue;
        }
        // inline code spans hold no links
        let prose: String = line
            .split('`')
            .enumerate()
            .filter(|(k, _)| k % 2 == 0)
            .map(|(_, s)| s)
            .collect::<Vec<_>>()
            .join(" ");
        for rest in prose.split("](").skip(1) {
            if let Some(end) = rest.find(')') {
                out.push((number, rest[..end].trim().to_owned()));
            }
        }
    }
    out
}

/// GitHub's anchor of a heading: lower case, letters, digits, `-` and `_` kept, spaces
/// to `-`, everything else dropped.
pub(crate) fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// The anchors of a page's headings (a repeated one gets `-1`, `-2`, … as on GitHub).
pub(crate) fn anchors(text: &str) -> Vec<String> {
    let mut seen: Vec<String> = Vec::new();
    let mut in_code = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            in_code = !in_code;
        }
        if in_code || !line.starts_with('#') {
            continue;
        }
        let base = slug(line.trim_start_matches('#'));
        let mut anchor = base.clone();
        let mut k = 0;
        while seen.contains(&anchor) {
            k += 1;
            anchor = format!("{base}-{k}");
        }
        seen.push(anchor);
    }
    seen
}

/// `path` with `.` and `..` resolved lexically, relative to the repository.
fn normalise(path: &Path) -> Option<PathBuf> {
    let mut out = PathBuf::new();
    for part in path.components() {
        match part {
            Component::ParentDir => {
                if !out.pop() {
                    return None;
                }
            }
            Component::CurDir => {}
            other => out.push(other),
        }
    }
    Some(out)
}

/// What is wrong with a link of `page` (None when it resolves).
pub(crate) fn problem(repo: &Path, page: &Page, target: &str) -> Option<String> {
    if target.is_empty() {
        return Some("empty link".to_owned());
    }
    if target.contains("://") || target.starts_with("mailto:") {
        return None;
    }
    let (file, anchor) = target.split_once('#').unwrap_or((target, ""));
    let file = file.split_whitespace().next().unwrap_or("");
    let dir = Path::new(&page.name).parent().unwrap_or(Path::new(""));
    let relative = if file.is_empty() {
        PathBuf::from(&page.name)
    } else {
        let Some(path) = normalise(&dir.join(file)) else {
            return Some(format!("`{target}` leaves the repository"));
        };
        path
    };
    let path = repo.join(&relative);
    if !path.exists() {
        return Some(format!("`{target}`: {} does not exist", relative.display()));
    }
    if !anchor.is_empty() && relative.extension().is_some_and(|e| e == "md") {
        let text = std::fs::read_to_string(&path).unwrap();
        if !anchors(&text).iter().any(|a| a == anchor) {
            return Some(format!(
                "`{target}`: {} has no heading with the anchor #{anchor}",
                relative.display()
            ));
        }
    }
    None
}
