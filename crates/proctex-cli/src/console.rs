//! Writing to standard output and standard error without panicking.
//!
//! `print!` and `eprint!` panic when the write fails (a closed pipe, a full
//! disk). Here a command's output goes through [`out`], which returns the
//! failure as [`CliError::Stdout`]; `main` ends quietly with exit code 0
//! when the reader closed the pipe (as `ls | head` ends, without the
//! `SIGPIPE` status that would fail a `pipefail` script) and with exit code
//! 2 for any other failure. Messages on standard error (progress, warnings,
//! the error report itself) go through [`note!`], which ignores a failed
//! write: there is nowhere left to report it.

use crate::error::CliError;
use std::io::Write;

/// Writes `text` to standard output and flushes it.
///
/// # Errors
/// [`CliError::Stdout`] with the cause.
pub fn out(text: &str) -> Result<(), CliError> {
    let mut o = std::io::stdout().lock();
    o.write_all(text.as_bytes())
        .and_then(|()| o.flush())
        .map_err(CliError::Stdout)
}

/// Writes a line to standard error, ignoring failure.
macro_rules! note {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr().lock(), $($arg)*);
    }};
}
pub(crate) use note;

/// Writes `text` to standard error as it is, ignoring failure.
pub fn err_text(text: &str) {
    let _ = std::io::stderr().lock().write_all(text.as_bytes());
}

/// Whether messages on standard error may use colour: it is a terminal
/// and `NO_COLOR` is unset or empty (<https://no-color.org>).
pub fn color_stderr() -> bool {
    use std::io::IsTerminal;
    std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty())
}

/// Whether `e` means the reader of standard output went away.
pub fn is_closed_pipe(e: &std::io::Error) -> bool {
    e.kind() == std::io::ErrorKind::BrokenPipe
}
