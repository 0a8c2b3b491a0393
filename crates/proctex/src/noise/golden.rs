//! Golden hashes pinning every lattice kernel bit for bit.
use crate::field::Field;
use crate::interp::Interp;
use crate::noise::{improved::*, perlin::*, value::*, white::*};
use crate::seed::Seed;
use glam::{DVec2, DVec3, DVec4};

/// Bits of each noise at three points (value, then gradient components),
/// seed 7, frequency 1.5, default parameters otherwise.
fn all() -> Vec<(String, Vec<u32>)> {
    let pts2 = [
        DVec2::new(0.3, 0.7),
        DVec2::new(-12.25, 3.1),
        DVec2::new(1e6 + 0.4, -7.9),
    ];
    let pts3 = [
        DVec3::new(0.3, 0.7, 0.2),
        DVec3::new(-12.25, 3.1, 5.5),
        DVec3::new(1e6 + 0.4, -7.9, 2.2),
    ];
    let mut out = Vec::new();
    let mut push2 = |name: String, f: &dyn Field<DVec2>| {
        let mut v = Vec::new();
        for p in pts2 {
            let g = f.sample_grad64(p);
            v.extend([g.value.to_bits(), g.grad.x.to_bits(), g.grad.y.to_bits()]);
        }
        out.push((name, v));
    };
    let s = Seed(7);
    let f = 1.5;
    push2(
        "white2".into(),
        &WhiteNoise2::new(WhiteParams {
            seed: s,
            frequency: f,
            ..Default::default()
        })
        .unwrap(),
    );
    push2(
        "table2".into(),
        &TableWhiteNoise2::new(WhiteParams {
            seed: s,
            frequency: f,
            ..Default::default()
        })
        .unwrap(),
    );
    for k in Interp::ALL {
        push2(
            format!("value2 {}", k.name()),
            &ValueNoise2::new(ValueParams {
                seed: s,
                frequency: f,
                interp: k,
                ..Default::default()
            })
            .unwrap(),
        );
    }
    push2(
        "perlin2".into(),
        &Perlin2::new(PerlinParams {
            seed: s,
            frequency: f,
            value_amplitude: 0.5,
            ..Default::default()
        })
        .unwrap(),
    );
    push2(
        "improved2".into(),
        &ImprovedPerlin2::new(ImprovedParams {
            seed: s,
            frequency: f,
            ..Default::default()
        })
        .unwrap(),
    );
    let mut push3 = |name: String, f: &dyn Field<DVec3>| {
        let mut v = Vec::new();
        for p in pts3 {
            let g = f.sample_grad64(p);
            v.extend([
                g.value.to_bits(),
                g.grad.x.to_bits(),
                g.grad.y.to_bits(),
                g.grad.z.to_bits(),
            ]);
        }
        out.push((name, v));
    };
    push3(
        "white3".into(),
        &WhiteNoise3::new(WhiteParams {
            seed: s,
            frequency: f,
            ..Default::default()
        })
        .unwrap(),
    );
    push3(
        "table3".into(),
        &TableWhiteNoise3::new(WhiteParams {
            seed: s,
            frequency: f,
            ..Default::default()
        })
        .unwrap(),
    );
    for k in Interp::ALL {
        push3(
            format!("value3 {}", k.name()),
            &ValueNoise3::new(ValueParams {
                seed: s,
                frequency: f,
                interp: k,
                ..Default::default()
            })
            .unwrap(),
        );
    }
    push3(
        "perlin3".into(),
        &Perlin3::new(PerlinParams {
            seed: s,
            frequency: f,
            value_amplitude: 0.5,
            ..Default::default()
        })
        .unwrap(),
    );
    push3(
        "improved3".into(),
        &ImprovedPerlin3::new(ImprovedParams {
            seed: s,
            frequency: f,
            ..Default::default()
        })
        .unwrap(),
    );
    let pts4 = [
        DVec4::new(0.3, 0.7, 0.2, 0.9),
        DVec4::new(-12.25, 3.1, 5.5, -2.6),
        DVec4::new(1e6 + 0.4, -7.9, 2.2, 1e6 - 0.3),
    ];
    let mut push4 = |name: String, f: &dyn Field<DVec4>| {
        let mut v = Vec::new();
        for p in pts4 {
            let g = f.sample_grad64(p);
            v.push(g.value.to_bits());
            v.extend(g.grad.to_array().map(f32::to_bits));
        }
        out.push((name, v));
    };
    push4(
        "white4".into(),
        &WhiteNoise4::new(WhiteParams {
            seed: s,
            frequency: f,
            ..Default::default()
        })
        .unwrap(),
    );
    for k in Interp::ALL {
        push4(
            format!("value4 {}", k.name()),
            &ValueNoise4::new(ValueParams {
                seed: s,
                frequency: f,
                interp: k,
                ..Default::default()
            })
            .unwrap(),
        );
    }
    push4(
        "perlin4".into(),
        &Perlin4::new(PerlinParams {
            seed: s,
            frequency: f,
            value_amplitude: 0.5,
            ..Default::default()
        })
        .unwrap(),
    );
    push4(
        "improved4".into(),
        &ImprovedPerlin4::new(ImprovedParams {
            seed: s,
            frequency: f,
            ..Default::default()
        })
        .unwrap(),
    );
    out
}

/// FNV-1a hashes of the bits above, one `name<TAB>hash` line per kernel in
/// `golden.txt`. They pin every kernel bit for bit (the reference a SIMD
/// port must reproduce). Regenerating them is a deliberate act: run with
/// `PROCTEX_BLESS=1`, which rewrites the file.
const EXPECTED: &str = include_str!("golden.txt");

#[test]
fn kernels_are_pinned_bit_for_bit() {
    let got: Vec<(String, u64)> = all()
        .into_iter()
        .map(|(n, v)| {
            let h = v.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
                (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
            });
            (n, h)
        })
        .collect();
    let text: String = got
        .iter()
        .map(|(n, h)| format!("{n}\t{h:016x}\n"))
        .collect();
    if std::env::var_os("PROCTEX_BLESS").is_some() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/src/noise/golden.txt");
        std::fs::write(path, &text).unwrap();
        return;
    }
    let expected: Vec<(&str, &str)> = EXPECTED
        .lines()
        .filter_map(|l| l.split_once('\t'))
        .collect();
    assert_eq!(
        got.len(),
        expected.len(),
        "kernels added or removed: bless on purpose"
    );
    for ((n, h), (en, eh)) in got.iter().zip(expected) {
        assert_eq!(
            (n.as_str(), format!("{h:016x}")),
            (en, eh.to_owned()),
            "noise {n} changed"
        );
    }
}
