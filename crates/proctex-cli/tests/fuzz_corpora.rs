//! The fuzz targets on stable: every file of `fuzz/corpus/TARGET/` and a
//! fixed set of deterministic mutations of each (byte flips, truncations,
//! duplications) run through the same target functions libFuzzer runs
//! (`fuzz/targets.rs`). Any panic fails the test with the input's origin.

#[path = "../../../fuzz/targets.rs"]
mod targets;

use std::path::{Path, PathBuf};

fn corpus(target: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/corpus")
        .join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "empty corpus {}", dir.display());
    files
        .into_iter()
        .map(|p| {
            let b = std::fs::read(&p).unwrap();
            (p, b)
        })
        .collect()
}

/// `n` deterministic variants of `data` (xorshift-driven edits).
fn mutations(data: &[u8], n: usize) -> Vec<Vec<u8>> {
    let mut state = 0x9E37_79B9_7F4A_7C15u64 ^ data.len() as u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    (0..n)
        .map(|_| {
            let mut d = data.to_vec();
            if d.is_empty() {
                return vec![(next() & 0xff) as u8];
            }
            for _ in 0..1 + next() % 4 {
                let i = (next() % d.len() as u64) as usize;
                match next() % 5 {
                    0 => d[i] ^= 1 << (next() % 8),
                    1 => d[i] = (next() & 0xff) as u8,
                    2 => d.truncate(i.max(1)),
                    3 => {
                        let j = (next() % d.len() as u64) as usize;
                        let (a, b) = (i.min(j), i.max(j));
                        let chunk = d[a..b].to_vec();
                        d.splice(b..b, chunk);
                    }
                    _ => {
                        d.insert(i, b"0123456789.-=[]{}\"e\n"[(next() % 20) as usize]);
                    }
                }
            }
            d
        })
        .collect()
}

fn replay(target: &str, run: fn(&[u8]), per_file: usize) {
    for (path, data) in corpus(target) {
        let cases = std::iter::once(data.clone()).chain(mutations(&data, per_file));
        for (k, case) in cases.enumerate() {
            let ok = std::panic::catch_unwind(|| run(&case));
            assert!(
                ok.is_ok(),
                "{target}: {} mutation {k} panicked (input: {:?})",
                path.display(),
                String::from_utf8_lossy(&case)
            );
        }
    }
}

#[test]
fn parse_corpus() {
    replay("parse", targets::parse, 20);
}

#[test]
fn set_corpus() {
    replay("set", targets::set, 100);
}

#[test]
fn scene_corpus() {
    replay("scene", targets::scene, 50);
}

#[test]
fn image_corpus() {
    replay("image", targets::image, 100);
}

#[test]
fn obj_corpus() {
    replay("obj", targets::obj, 200);
}
