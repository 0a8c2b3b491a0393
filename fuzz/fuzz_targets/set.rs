//! Fuzz target `set`: see `fuzz/targets.rs` for what it checks.
//!
//! Run: `cargo +nightly fuzz run set fuzz/corpus/set -- -max_total_time=60`

#![no_main]

#[path = "../targets.rs"]
mod targets;

libfuzzer_sys::fuzz_target!(|data: &[u8]| targets::set(data));
