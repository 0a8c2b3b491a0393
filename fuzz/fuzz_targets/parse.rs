//! Fuzz target `parse`: see `fuzz/targets.rs` for what it checks.
//!
//! Run: `cargo +nightly fuzz run parse fuzz/corpus/parse -- -max_total_time=60`

#![no_main]

#[path = "../targets.rs"]
mod targets;

libfuzzer_sys::fuzz_target!(|data: &[u8]| targets::parse(data));
