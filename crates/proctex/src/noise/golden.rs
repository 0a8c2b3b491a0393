//! Golden hashes pinning every lattice kernel bit for bit.
use crate::field::Field;
use crate::interp::Interp;
use crate::noise::{improved::*, perlin::*, value::*, white::*};
use crate::seed::Seed;
use glam::{DVec2, DVec3};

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
    out
}

/// FNV-1a hashes of the bits above. They pin every kernel bit for bit
/// (the reference a SIMD port must reproduce). Regenerating them is a
/// deliberate act: run with `PROCTEX_PRINT_NOISE_GOLDEN=1 -- --nocapture`
/// and paste the printed table.
const EXPECTED: [(&str, u64); 20] = [
    ("white2", 0x0ca50c7208e70bd0),
    ("table2", 0xb2c9abdc92900d85),
    ("value2 nearest", 0x3b9dafa03136d963),
    ("value2 linear", 0x388c1f6eb2f4a821),
    ("value2 smoothstep", 0x488ddb4f610c1d72),
    ("value2 quintic", 0x933f3de4b9b3dbcf),
    ("value2 catmull-rom", 0x310483df20cbaa54),
    ("value2 bspline", 0x748685b400c28f56),
    ("perlin2", 0x923993846f9930f3),
    ("improved2", 0x016008a415bd5f09),
    ("white3", 0x79fd673743d529c0),
    ("table3", 0x7d06fdd02259f088),
    ("value3 nearest", 0xf8096cc963c9169c),
    ("value3 linear", 0x22d85ab7fbea04ac),
    ("value3 smoothstep", 0x836daf9bd02d9438),
    ("value3 quintic", 0x8d170021861d1ee7),
    ("value3 catmull-rom", 0xb0d6d3835aa1232a),
    ("value3 bspline", 0xcbe42441fc3b9c70),
    ("perlin3", 0x3fa8bb9a00abe4bb),
    ("improved3", 0x7d026fb8f067f317),
];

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
    if std::env::var_os("PROCTEX_PRINT_NOISE_GOLDEN").is_some() {
        for (n, h) in &got {
            println!("(\"{n}\", 0x{h:016x}),");
        }
    }
    assert_eq!(got.len(), EXPECTED.len());
    for ((n, h), (en, eh)) in got.iter().zip(EXPECTED) {
        assert_eq!((n.as_str(), *h), (en, eh), "noise {n} changed");
    }
}
