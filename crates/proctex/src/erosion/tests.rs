use super::*;
use crate::hash::to_signed_unit;

/// A rough periodic-looking test terrain: hashed heights smoothed twice.
fn terrain(side: usize, seed: u32) -> Vec<f32> {
    let mut h: Vec<f32> = (0..side * side)
        .map(|i| to_signed_unit(hash2(seed, (i % side) as i32, (i / side) as i32)))
        .collect();
    let g = Grid {
        side,
        periodic: true,
    };
    for _ in 0..2 {
        let s: Vec<f32> = (0..side * side)
            .map(|i| {
                let (x, y) = ((i % side) as i64, (i / side) as i64);
                let mut a = h[i];
                for (dx, dy) in NEIGHBOURS {
                    a += h[g.index(x + dx, y + dy).unwrap()];
                }
                a / 9.0
            })
            .collect();
        h = s;
    }
    h
}

fn thermal(iterations: u32, talus: f64) -> Erosion {
    Erosion {
        droplets: 0,
        thermal_iterations: iterations,
        talus,
        ..Erosion::DEFAULT
    }
}

/// The largest `h_i - h_j - talus L` over neighbour pairs.
fn max_excess(h: &[f32], side: usize, periodic: bool, talus: f32) -> f32 {
    let g = Grid { side, periodic };
    let mut m = f32::MIN;
    for y in 0..side as i64 {
        for x in 0..side as i64 {
            for (dx, dy) in NEIGHBOURS {
                if let Some(j) = g.index(x + dx, y + dy) {
                    let l = if dx != 0 && dy != 0 { 2f32.sqrt() } else { 1.0 };
                    m = m.max(h[(y * side as i64 + x) as usize] - h[j] - talus * l);
                }
            }
        }
    }
    m
}

fn run(e: &Erosion, h: &[f32], side: usize, periodic: bool, seed: u64) -> Vec<f32> {
    let mut h = h.to_vec();
    e.run(&mut h, side, periodic, Seed(seed), &|_| {}).unwrap();
    h
}

#[test]
fn thermal_erosion_conserves_mass_and_relaxes_slopes_to_the_talus() {
    let side = 48;
    let h0 = terrain(side, 7);
    let talus = 0.02;
    for periodic in [true, false] {
        let before = max_excess(&h0, side, periodic, talus);
        assert!(before > 0.1, "{before}");
        let h = run(&thermal(200, f64::from(talus)), &h0, side, periodic, 0);
        let sum = |v: &[f32]| v.iter().map(|&x| f64::from(x)).sum::<f64>();
        let scale: f64 = h0.iter().map(|&x| f64::from(x.abs())).sum();
        assert!(
            (sum(&h) - sum(&h0)).abs() < 1e-5 * scale,
            "{} vs {}",
            sum(&h),
            sum(&h0)
        );
        let after = max_excess(&h, side, periodic, talus);
        assert!(after < 0.1 * before, "{periodic}: {before} -> {after}");
        // Extremes only move inward.
        let (lo, hi) = h0
            .iter()
            .fold((f32::MAX, f32::MIN), |a, &v| (a.0.min(v), a.1.max(v)));
        assert!(h.iter().all(|&v| v >= lo - 1e-6 && v <= hi + 1e-6));
    }
}

#[test]
fn a_grid_within_the_talus_is_left_exactly_alone() {
    let side = 16;
    // A gentle periodic wave: slopes at most 2 pi 0.05 / 16 < 0.02.
    let h0: Vec<f32> = (0..side * side)
        .map(|i| 0.05 * (std::f32::consts::TAU * (i % side) as f32 / side as f32).sin())
        .collect();
    assert!(max_excess(&h0, side, true, 0.02) < 0.0);
    assert_eq!(run(&thermal(30, 0.02), &h0, side, true, 0), h0);
}

#[test]
fn erosion_is_deterministic_for_any_thread_count_and_seed_dependent() {
    let side = 64;
    let h0 = terrain(side, 3);
    let e = Erosion {
        droplets: 3000,
        thermal_iterations: 10,
        ..Erosion::DEFAULT
    };
    let in_pool = |threads: usize, seed: u64| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| run(&e, &h0, side, true, seed))
    };
    let bits = |v: Vec<f32>| v.into_iter().map(f32::to_bits).collect::<Vec<_>>();
    let a = bits(in_pool(1, 5));
    assert_eq!(a, bits(in_pool(3, 5)));
    assert_ne!(a, bits(in_pool(2, 6)), "the seed changed nothing");
    assert_ne!(a, bits(h0.clone()), "erosion changed nothing");
}

/// Drops carve: the eroded terrain is lower on its slopes and its
/// valleys are filled, heights stay finite and near the input's range.
#[test]
fn hydraulic_erosion_moves_material_downhill() {
    let side = 64;
    // A cone: high in the middle.
    let h0: Vec<f32> = (0..side * side)
        .map(|i| {
            let (x, y) = ((i % side) as f32 - 31.5, (i / side) as f32 - 31.5);
            1.0 - (x * x + y * y).sqrt() / 45.0
        })
        .collect();
    let e = Erosion {
        droplets: 5000,
        thermal_iterations: 0,
        ..Erosion::DEFAULT
    };
    for periodic in [false, true] {
        let h = run(&e, &h0, side, periodic, 1);
        assert!(h.iter().all(|v| v.is_finite()));
        let changed = h.iter().zip(&h0).filter(|(a, b)| a != b).count();
        assert!(changed > side * side / 4, "{changed}");
        // Material moved outward: less mass in the inner disc.
        let inner = |v: &[f32]| -> f64 {
            (0..side * side)
                .filter(|i| {
                    let (x, y) = ((i % side) as f32 - 31.5, (i / side) as f32 - 31.5);
                    x * x + y * y < 15.0 * 15.0
                })
                .map(|i| f64::from(v[i]))
                .sum()
        };
        assert!(inner(&h) < inner(&h0), "{periodic}");
        let (lo, hi) = h0
            .iter()
            .fold((f32::MAX, f32::MIN), |a, &v| (a.0.min(v), a.1.max(v)));
        assert!(h.iter().all(|&v| v > lo - 0.2 && v < hi + 0.05));
    }
}

#[test]
fn bad_parameters_and_non_finite_heights() {
    let e = Erosion {
        inertia: 1.5,
        ..Erosion::DEFAULT
    };
    let err = e.validate().unwrap_err().to_string();
    assert!(err.contains("inertia") && err.contains("[0, 1]"), "{err}");
    let mut h = vec![0.0; 9];
    let err = Erosion::DEFAULT
        .run(&mut h, 3, true, Seed(0), &|_| {})
        .unwrap_err()
        .to_string();
    assert!(err.contains("size"), "{err}");
    let mut h = vec![0.5; 16];
    h[5] = f32::NAN;
    h[6] = f32::INFINITY;
    thermal(3, 0.0)
        .run(&mut h, 4, true, Seed(0), &|_| {})
        .unwrap();
    assert!(h.iter().all(|v| v.is_finite()));
}

#[test]
fn progress_counts_drops_and_sweeps() {
    let e = Erosion {
        droplets: 2500,
        thermal_iterations: 4,
        ..Erosion::DEFAULT
    };
    let seen = std::sync::Mutex::new(Vec::new());
    let mut h = terrain(16, 1);
    e.run(&mut h, 16, true, Seed(0), &|d| seen.lock().unwrap().push(d))
        .unwrap();
    assert_eq!(
        seen.into_inner().unwrap(),
        [1000, 2000, 2500, 2501, 2502, 2503, 2504]
    );
    assert_eq!(e.work(), 2504);
}
