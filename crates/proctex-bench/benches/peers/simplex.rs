//! The simplex-lattice rows of the peers bench: simplex noise (Perlin 2001),
//! OpenSimplex2 and OpenSimplex2S against noise-rs (`Simplex`,
//! `SuperSimplex`), fastnoise-lite (`OpenSimplex2`, `OpenSimplex2S`) and
//! simdnoise (`gradient`, a simplex noise), on the peers grids plus a 4D
//! grid of 128x128x8x8 (64 `fill_grid` slices of 128x128).

use super::{grid2, grid3, grid4, ours_grid3, ours_grid4, run, simdnoise_grid3};
use noise::NoiseFn;
use proctex::field::Field;
use proctex::glam::DVec2;
use proctex::noise::{OpenSimplex2, OpenSimplex2S, Simplex, SimplexParams};
use proctex_bench::{FREQ, GRID2, GRID3};
use std::hint::black_box;

/// The 4D grid: x, y, z, w sizes.
const GRID4: [usize; 4] = [128, 128, 8, 8];

fn p<const D: usize>() -> SimplexParams<D> {
    SimplexParams {
        frequency: FREQ,
        ..Default::default()
    }
}

pub(super) fn benches(c: &mut criterion::Criterion) {
    let n2 = GRID2 * GRID2;
    let n3 = GRID3.iter().product::<usize>();
    let n4 = GRID4.iter().product::<usize>();
    let mut out = vec![0.0f32; n2];
    let f32q = FREQ as f32;
    let ns = noise::Simplex::new(1);
    let nss = noise::SuperSimplex::new(1);
    let fl = |t| {
        let mut f = fastnoise_lite::FastNoiseLite::with_seed(1);
        f.set_noise_type(Some(t));
        f.set_frequency(Some(f32q));
        f
    };
    let fl2 = fl(fastnoise_lite::NoiseType::OpenSimplex2);
    let fl2s = fl(fastnoise_lite::NoiseType::OpenSimplex2S);

    // ---- 2D
    let s2 = Simplex::<2>::new(p()).unwrap();
    let f2 = OpenSimplex2::<2>::new(p()).unwrap();
    let m2 = OpenSimplex2S::<2>::new(p()).unwrap();
    run(c, "simplex2d", "proctex", n2, || {
        s2.fill_grid(DVec2::ZERO, DVec2::X, DVec2::Y, GRID2, &mut out);
        black_box(&out);
    });
    run(c, "simplex2d", "noise", n2, || {
        grid2(&mut out, |x, y| ns.get([x * FREQ, y * FREQ]) as f32);
        black_box(&out);
    });
    run(c, "simplex2d", "simdnoise", n2, || {
        let v = simdnoise::NoiseBuilder::gradient_2d(GRID2, GRID2)
            .with_freq(f32q)
            .generate()
            .0;
        out.copy_from_slice(&v);
        black_box(&out);
    });
    run(c, "opensimplex2_2d", "proctex", n2, || {
        f2.fill_grid(DVec2::ZERO, DVec2::X, DVec2::Y, GRID2, &mut out);
        black_box(&out);
    });
    run(c, "opensimplex2_2d", "fastnoise-lite", n2, || {
        grid2(&mut out, |x, y| fl2.get_noise_2d(x as f32, y as f32));
        black_box(&out);
    });
    run(c, "opensimplex2s_2d", "proctex", n2, || {
        m2.fill_grid(DVec2::ZERO, DVec2::X, DVec2::Y, GRID2, &mut out);
        black_box(&out);
    });
    run(c, "opensimplex2s_2d", "fastnoise-lite", n2, || {
        grid2(&mut out, |x, y| fl2s.get_noise_2d(x as f32, y as f32));
        black_box(&out);
    });
    run(c, "opensimplex2s_2d", "noise(SuperSimplex)", n2, || {
        grid2(&mut out, |x, y| nss.get([x * FREQ, y * FREQ]) as f32);
        black_box(&out);
    });

    // ---- 3D
    let s3 = Simplex::<3>::new(p()).unwrap();
    let f3 = OpenSimplex2::<3>::new(p()).unwrap();
    let m3 = OpenSimplex2S::<3>::new(p()).unwrap();
    let o3 = &mut out[..n3];
    run(c, "simplex3d", "proctex", n3, || {
        ours_grid3(&s3, o3);
        black_box(&o3);
    });
    run(c, "simplex3d", "noise", n3, || {
        grid3(o3, |x, y, z| ns.get([x * FREQ, y * FREQ, z * FREQ]) as f32);
        black_box(&o3);
    });
    run(c, "simplex3d", "simdnoise", n3, || {
        simdnoise_grid3(o3, f32q);
        black_box(&o3);
    });
    run(c, "opensimplex2_3d", "proctex", n3, || {
        ours_grid3(&f3, o3);
        black_box(&o3);
    });
    run(c, "opensimplex2_3d", "fastnoise-lite", n3, || {
        grid3(o3, |x, y, z| fl2.get_noise_3d(x as f32, y as f32, z as f32));
        black_box(&o3);
    });
    run(c, "opensimplex2s_3d", "proctex", n3, || {
        ours_grid3(&m3, o3);
        black_box(&o3);
    });
    run(c, "opensimplex2s_3d", "fastnoise-lite", n3, || {
        grid3(o3, |x, y, z| {
            fl2s.get_noise_3d(x as f32, y as f32, z as f32)
        });
        black_box(&o3);
    });
    run(c, "opensimplex2s_3d", "noise(SuperSimplex)", n3, || {
        grid3(o3, |x, y, z| nss.get([x * FREQ, y * FREQ, z * FREQ]) as f32);
        black_box(&o3);
    });

    // ---- 4D
    let s4 = Simplex::<4>::new(p()).unwrap();
    let f4 = OpenSimplex2::<4>::new(p()).unwrap();
    let m4 = OpenSimplex2S::<4>::new(p()).unwrap();
    let o4 = &mut out[..n4];
    run(c, "simplex4d", "proctex", n4, || {
        ours_grid4(GRID4, &s4, o4);
        black_box(&o4);
    });
    run(c, "simplex4d", "noise", n4, || {
        grid4(GRID4, o4, |x, y, z, w| {
            ns.get([x * FREQ, y * FREQ, z * FREQ, w * FREQ]) as f32
        });
        black_box(&o4);
    });
    run(c, "opensimplex2_4d", "proctex", n4, || {
        ours_grid4(GRID4, &f4, o4);
        black_box(&o4);
    });
    run(c, "opensimplex2s_4d", "proctex", n4, || {
        ours_grid4(GRID4, &m4, o4);
        black_box(&o4);
    });
}
