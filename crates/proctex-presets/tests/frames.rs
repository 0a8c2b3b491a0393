//! Golden hashes of frames of the animated presets (the plain golden test
//! pins their time-0 frame): 64x64, seed 0, at a few times, sRGB 8-bit,
//! as `proctex bake NAME --time T` stores them. Regenerate deliberately
//! with `PROCTEX_BLESS=1 cargo test -p proctex-presets --test frames`.
//! A loop's frame N is its frame 0 bit for bit (tested here on the
//! preset, platform-independent; the loop frames use `sin`/`cos`, so only
//! linear-time frames are hashed).

use proctex::encode::Layout;
use proctex::raster::Frame;
use proctex_graph::bake::Bake;
use proctex_graph::time::{time_uses, Frames, Time};
use proctex_graph::{Options, Program};
use sha2::{Digest, Sha256};
use std::path::PathBuf;

const SIZE: u32 = 64;
/// Animated presets and the times whose frames are hashed.
const FRAMES: &[(&str, &[f64])] = &[("fbm-loop", &[0.5, 1.25, -3.0])];

fn program(name: &str) -> Program {
    let p = proctex_presets::find(name).unwrap();
    Program::compile(&p.graph(), None, Options::default()).unwrap()
}

fn frame_bytes(prog: &Program, scale: f64, time: Time) -> Vec<u8> {
    let bake = Bake::new(prog, SIZE, SIZE, Frame::of_image(scale, SIZE, SIZE)).at_time(time);
    let mut out = vec![0u8; (SIZE * SIZE * 3) as usize];
    bake.band_bytes(0, Layout::SRGB8, &mut out);
    out
}

fn hex(b: &[u8]) -> String {
    Sha256::digest(b)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

#[test]
fn animated_frames_match_their_golden_hashes() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden-frames.txt");
    let mut text = String::new();
    for (name, times) in FRAMES {
        let p = proctex_presets::find(name).unwrap();
        assert!(!time_uses(&p.graph()).is_empty(), "{name} reads no time");
        let prog = program(name);
        for t in *times {
            text.push_str(&format!(
                "{name}@{t} {}\n",
                hex(&frame_bytes(&prog, p.scale, Time::at(*t)))
            ));
        }
    }
    if std::env::var_os("PROCTEX_BLESS").is_some() {
        std::fs::write(&path, &text).unwrap();
        return;
    }
    let stored = std::fs::read_to_string(&path).unwrap_or_default();
    assert_eq!(
        stored, text,
        "frame hashes changed (bless with PROCTEX_BLESS=1 if deliberate)"
    );
}

/// The loop preset is seamless: frame N equals frame 0 byte for byte,
/// frames differ, and time 0 without a loop is the plain preset's picture.
#[test]
fn the_loop_preset_loops_exactly() {
    let p = proctex_presets::find("fbm-loop").unwrap();
    let prog = program("fbm-loop");
    let f = Frames {
        t0: 0.0,
        t1: 4.0,
        count: 12,
        looped: true,
    };
    let first = frame_bytes(&prog, p.scale, f.time(0));
    assert_eq!(frame_bytes(&prog, p.scale, f.time(12)), first);
    assert_ne!(frame_bytes(&prog, p.scale, f.time(1)), first);
    assert_ne!(frame_bytes(&prog, p.scale, f.time(11)), first);
    let built = p
        .instantiate(&proctex_presets::BuildCtx::default())
        .unwrap();
    let px = proctex::raster::render_color(
        &*built.color,
        SIZE as usize,
        SIZE as usize,
        Frame::unit(p.scale),
    );
    let mut still = vec![0u8; px.len() * 3];
    Layout::SRGB8.encode_rgb(&px, &mut still);
    assert_eq!(frame_bytes(&prog, p.scale, Time::ZERO), still);
}
