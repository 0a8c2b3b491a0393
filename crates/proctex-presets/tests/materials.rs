//! The material presets (`mat-*`): each is a set of exactly the five maps
//! `albedo`, `height`, `normal`, `roughness`, `ao`; under `--tileable`
//! every map repeats with the preset's domain square and stays in [0, 1];
//! the normal map faces up; and no map is flat.

use glam::{DVec2, Vec3};
use proctex::{ColorField, Field, Seed};
use proctex_graph::{Options, Program, ValueType};

const MAPS: [(&str, ValueType); 5] = [
    ("albedo", ValueType::Color),
    ("height", ValueType::Scalar),
    ("normal", ValueType::Color),
    ("roughness", ValueType::Scalar),
    ("ao", ValueType::Scalar),
];

fn materials() -> Vec<proctex_presets::Preset> {
    proctex_presets::all()
        .into_iter()
        .filter(|p| p.name.starts_with("mat-"))
        .collect()
}

/// `n x n` points spread over `[0, s)^2`, off the lattice lines (n = 13 is
/// prime to the tile counts, so the points also fall near joints).
fn grid(n: usize, s: f64) -> Vec<DVec2> {
    (0..n * n)
        .map(|i| {
            let (x, y) = ((i % n) as f64 + 0.37, (i / n) as f64 + 0.61);
            DVec2::new(x, y) * (s / n as f64)
        })
        .collect()
}

#[test]
fn there_are_twelve_materials_with_the_five_maps() {
    let m = materials();
    assert_eq!(
        m.len(),
        12,
        "{:?}",
        m.iter().map(|p| p.name).collect::<Vec<_>>()
    );
    for p in &m {
        let g = p.graph();
        let outs: Vec<(&str, ValueType)> =
            g.outputs.iter().map(|o| (o.name.as_str(), o.ty)).collect();
        assert_eq!(outs, MAPS, "{}", p.name);
    }
}

#[test]
fn every_map_tiles_stays_in_range_and_varies() {
    for p in materials() {
        let g = p.graph();
        let s = p.scale;
        let opts = Options {
            seed: Seed(0),
            tile: Some(DVec2::splat(s)),
        };
        let pts = grid(13, s);
        let shifts = [
            DVec2::new(s, 0.0),
            DVec2::new(0.0, s),
            DVec2::new(-s, 2.0 * s),
        ];
        for (name, ty) in MAPS {
            let prog = Program::compile(&g, Some(name), opts)
                .unwrap_or_else(|e| panic!("{} {name}: {}", p.name, e.plain()));
            let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
            for &q in &pts {
                let at = |q: DVec2| -> Vec3 {
                    match ty {
                        ValueType::Scalar => Vec3::splat(prog.sample64(q)),
                        _ => prog.color(q),
                    }
                };
                let v = at(q);
                assert!(
                    v.min_element() >= 0.0 && v.max_element() <= 1.0,
                    "{} {name} at {q}: {v} outside [0, 1]",
                    p.name
                );
                for d in shifts {
                    let w = at(q + d);
                    assert!(
                        (w - v).abs().max_element() < 2e-3,
                        "{} {name}: {v} at {q} but {w} at {} (does not tile)",
                        p.name,
                        q + d
                    );
                }
                if name == "normal" {
                    // 0.5 n + 0.5 with n.z > 0: the surface faces the viewer.
                    assert!(v.z > 0.5, "{} normal at {q}: {v}", p.name);
                }
                let y = v.dot(Vec3::new(0.2126, 0.7152, 0.0722));
                lo = lo.min(y);
                hi = hi.max(y);
            }
            assert!(hi - lo > 0.02, "{} {name} is flat: [{lo}, {hi}]", p.name);
        }
    }
}
