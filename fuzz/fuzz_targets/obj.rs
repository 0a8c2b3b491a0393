//! Fuzz target `obj`: see `fuzz/targets.rs` for what it checks.
//!
//! Run: `cargo +nightly fuzz run obj fuzz/corpus/obj -- -max_total_time=60`

#![no_main]

#[path = "../targets.rs"]
mod targets;

libfuzzer_sys::fuzz_target!(|data: &[u8]| targets::obj(data));
