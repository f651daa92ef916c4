//! A progress bar on stderr for long batch computations, drawn only when stderr is a
//! terminal (hidden otherwise, so pipes and tests see nothing).

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A bar counting `len` items called `unit` (e.g. "samples"); clone it into parallel
/// workers and call `inc(1)` per item, `finish_and_clear()` at the end.
pub(crate) fn progress_bar(len: u64, unit: &str) -> ProgressBar {
    bar(
        len,
        &format!("{{bar:40}} {{pos}}/{{len}} {unit}, {{eta}} left"),
    )
}

/// [`progress_bar`] with a message after the count (`set_message`), e.g. what the item
/// running is doing.
pub(crate) fn progress_bar_with_message(len: u64, unit: &str) -> ProgressBar {
    bar(
        len,
        &format!("{{bar:40}} {{pos}}/{{len}} {unit} ({{msg}}), {{eta}} left"),
    )
}

fn bar(len: u64, template: &str) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template(template) {
        bar.set_style(style);
    }
    bar
}
