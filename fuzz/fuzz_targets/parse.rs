//! Fuzz the description parser, checker and compiler: any input must parse
//! or fail with located problems, and a compiled program must evaluate a
//! small image, without panicking.
//!
//! Run: `cargo +nightly fuzz run parse -- -max_total_time=60`

#![no_main]

use libfuzzer_sys::fuzz_target;
use proctex_graph::bake::{frame, Bake};
use proctex_graph::{Graph, Options, Program};

fuzz_target!(|data: &[u8]| {
    let Ok(src) = std::str::from_utf8(data) else { return };
    match Graph::parse("fuzz.toml", src, &[]) {
        Ok(g) => {
            // Reaction-diffusion runs are valid but can take minutes
            // (steps up to 10^7 on grids up to 4096^2): fuzz their parsing
            // and checking, not their simulation.
            if g.nodes.iter().any(|n| matches!(n.spec.name, "gray_scott" | "turing")) {
                return;
            }
            for o in &g.outputs {
                if let Ok(p) = Program::compile(&g, Some(&o.name), Options::default()) {
                    let _ = Bake::new(&p, 3, 2, frame(g.scale, 3, 2)).image_rgb();
                }
            }
        }
        Err(e) => {
            assert!(!e.problems.is_empty());
            let _ = e.report(false);
        }
    }
});
