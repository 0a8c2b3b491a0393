//! Helpers shared by the CLI's test binaries; each binary uses a few of
//! them, so the others are dead code there.
#![allow(dead_code)]

use assert_cmd::Command;
use std::path::Path;

/// The `proctex` binary under test.
pub fn proctex() -> Command {
    Command::cargo_bin("proctex").unwrap()
}

/// The path of the `proctex` binary under test (for `std::process`).
pub fn bin() -> std::path::PathBuf {
    assert_cmd::cargo::cargo_bin("proctex")
}

/// The names of the files in `dir`, sorted.
pub fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Exactly the files `keep` are left in `dir` (no other output, no
/// temporary or partial file).
pub fn only_files(dir: &Path, keep: &[&str]) {
    let mut keep: Vec<String> = keep.iter().map(|s| s.to_string()).collect();
    keep.sort();
    assert_eq!(files(dir), keep);
}
