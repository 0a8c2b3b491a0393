//! Temporary output files removed when the process is told to stop.
//!
//! Every [`crate::output::AtomicFile`] registers its temporary file here
//! while it is pending. [`install`] starts a thread that waits for SIGINT,
//! SIGTERM or SIGHUP (through `signal-hook`, so nothing runs in signal
//! context), removes every pending temporary file and exits with
//! `128 + signal` (130, 143, 129), as a shell reports a process killed by
//! that signal. A commit holds the same lock while it renames its file into
//! place, so a signal either finds the temporary file and removes it, or
//! finds it already renamed: never half of each. SIGKILL cannot be caught;
//! a temporary file it leaves behind has an unpredictable `.proctex-*.tmp`
//! name and never the target's.

use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};

/// Pending temporary files, by registration id.
static PENDING: Mutex<Vec<(u64, PathBuf)>> = Mutex::new(Vec::new());
static NEXT: AtomicU64 = AtomicU64::new(0);

/// The pending list, also after a panic elsewhere poisoned it.
pub fn lock() -> MutexGuard<'static, Vec<(u64, PathBuf)>> {
    PENDING.lock().unwrap_or_else(|e| e.into_inner())
}

/// Registers a temporary file; returns the id to [`unregister`] it with.
pub fn register(path: PathBuf) -> u64 {
    let id = NEXT.fetch_add(1, Ordering::Relaxed);
    lock().push((id, path));
    id
}

/// Removes a registration from a list obtained with [`lock`].
pub fn unregister_locked(list: &mut Vec<(u64, PathBuf)>, id: u64) {
    list.retain(|(i, _)| *i != id);
}

/// Removes a registration (the file itself is the caller's).
pub fn unregister(id: u64) {
    unregister_locked(&mut lock(), id);
}

/// Starts the signal thread (once, from `main`). A failure to install the
/// handlers is not fatal: the command then runs with the default signal
/// behaviour.
pub fn install() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
        return;
    };
    let _ = std::thread::Builder::new()
        .name("proctex-signals".into())
        .spawn(move || {
            if let Some(sig) = signals.forever().next() {
                // Held until exit: no commit can rename after this point.
                let list = lock();
                for (_, path) in list.iter() {
                    let _ = std::fs::remove_file(path);
                }
                std::process::exit(128 + sig);
            }
        });
}
