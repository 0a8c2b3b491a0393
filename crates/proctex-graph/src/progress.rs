//! Progress bars of the long table computations a compile may run
//! (reaction-diffusion steps, erosion drops and sweeps), drawn on stderr.
//!
//! A bar is drawn only when stderr is a terminal and bars are shown
//! ([`set_shown`], on by default). The setting is process-wide because the
//! bars share the process's stderr: the CLI turns it off for `-q/--quiet`
//! and for `proctex serve`, an embedding program calls
//! `set_shown(false)` once. It changes only what stderr shows, never a
//! result.

use std::sync::atomic::{AtomicBool, Ordering};

static SHOWN: AtomicBool = AtomicBool::new(true);

/// Shows (`true`, the default) or hides the progress bars of every later
/// table computation in this process.
pub fn set_shown(shown: bool) {
    SHOWN.store(shown, Ordering::Relaxed);
}

/// Whether progress bars are shown (see [`set_shown`]).
#[must_use]
pub fn shown() -> bool {
    SHOWN.load(Ordering::Relaxed)
}

/// A bar of `len` units labelled `name` with `unit` after the count
/// (`"steps"`), hidden unless bars are shown and stderr is a terminal.
pub(crate) fn bar(name: &str, len: u64, unit: &str) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    let bar = if shown() && std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(len)
    } else {
        indicatif::ProgressBar::hidden()
    };
    let template = format!("{{msg}} {{bar:30}} {{pos}}/{{len}} {unit}");
    if let Ok(style) = indicatif::ProgressStyle::with_template(&template) {
        bar.set_style(style);
    }
    bar.set_message(name.to_owned());
    bar
}
