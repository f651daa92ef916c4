//! A progress bar on stderr for long batch computations, drawn only when stderr is a
//! terminal (hidden otherwise, so pipes and tests see nothing).

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A bar counting `len` items called `unit` (e.g. "samples"); clone it into parallel
/// workers and call `inc(1)` per item, `finish_and_clear()` at the end.
pub(crate) fn progress_bar(len: u64, unit: &str) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template(&format!("{{bar:40}} {{pos}}/{{len}} {unit}, {{eta}} left"))
    {
        bar.set_style(style);
    }
    bar
}

/// A spinner saying `message` for a computation of unknown length (hidden when stderr is
/// not a terminal).
pub(crate) fn spinner(message: &str) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new_spinner();
    bar.set_message(message.to_owned());
    bar.enable_steady_tick(std::time::Duration::from_millis(120));
    bar
}
