//! Golden hashes of every preset baked at 64x64 with seed 0.
//!
//! An accidental change to any noise, pattern or solid texture changes a
//! hash here. Regenerating the hashes is deliberate: run
//! `PROCTEX_BLESS=1 cargo test -p proctex-presets --test golden`.
//! On a mismatch the actual image is written to
//! `target/golden-failures/<name>.png` and its path printed.

use proctex::color::linear_rgb_to_srgb8;
use proctex::raster::{render_color, Frame};
use proctex_presets::{all, BuildCtx};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::PathBuf;

const SIZE: usize = 64;

fn golden_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden.txt")
}

#[test]
fn presets_match_their_golden_hashes() {
    let mut actual = BTreeMap::new();
    let mut images = BTreeMap::new();
    for p in all() {
        let built = p.instantiate(&BuildCtx::default()).unwrap();
        let px = render_color(&*built.color, SIZE, SIZE, Frame::unit(p.scale));
        let bytes = linear_rgb_to_srgb8(&px);
        let hash: String = Sha256::digest(&bytes)
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        actual.insert(p.name.to_string(), hash);
        images.insert(p.name.to_string(), bytes);
    }
    let text: String = actual.iter().map(|(k, v)| format!("{k} {v}\n")).collect();
    if std::env::var_os("PROCTEX_BLESS").is_some() {
        std::fs::write(golden_path(), text).unwrap();
        return;
    }
    let stored = std::fs::read_to_string(golden_path()).unwrap_or_default();
    let expected: BTreeMap<String, String> = stored
        .lines()
        .filter_map(|l| {
            l.split_once(' ')
                .map(|(a, b)| (a.to_string(), b.to_string()))
        })
        .collect();
    let fail_dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/golden-failures");
    let mut failures = Vec::new();
    for (name, hash) in &actual {
        if expected.get(name) != Some(hash) {
            std::fs::create_dir_all(&fail_dir).unwrap();
            let path = fail_dir.join(format!("{name}.png"));
            image::save_buffer(
                &path,
                &images[name],
                SIZE as u32,
                SIZE as u32,
                image::ExtendedColorType::Rgb8,
            )
            .unwrap();
            failures.push(format!(
                "{name}: expected {:?}, got {hash}; actual image at {}",
                expected.get(name),
                path.display()
            ));
        }
    }
    for name in expected.keys() {
        if !actual.contains_key(name) {
            failures.push(format!("{name}: in golden.txt but no longer a preset"));
        }
    }
    assert!(
        failures.is_empty(),
        "golden mismatches (rerun with PROCTEX_BLESS=1 if the change is deliberate):\n{}",
        failures.join("\n")
    );
}
