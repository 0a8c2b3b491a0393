//! Tile-exact windows for every preset: cutting a virtual image into a grid
//! of windows and baking each on its own gives the full bake's pixels bit
//! for bit, plain and `--tileable` (where the preset can tile), on a
//! square power-of-two image and on a non-square, non-dyadic one (whose
//! domain extent `scale * W / H` and tile period depend on the image size).

use proctex_graph::bake::Bake;
use proctex_graph::window::{virtual_frame, Window};
use proctex_graph::{ErrorKind, Options, Program};

fn bits(v: &[glam::Vec3]) -> Vec<[u32; 3]> {
    v.iter().map(|c| c.to_array().map(f32::to_bits)).collect()
}

#[test]
fn every_preset_window_equals_the_full_bake() {
    let mut checked = 0;
    for preset in proctex_presets::all() {
        let graph = preset.graph();
        for (vw, vh) in [(64u32, 64u32), (53, 38)] {
            for tileable in [false, true] {
                let frame = virtual_frame(graph.scale, vw, vh);
                let opts = Options {
                    seed: proctex::Seed(7),
                    tile: tileable.then_some(frame.size),
                };
                let program = match Program::compile(&graph, None, opts) {
                    Ok(p) => p,
                    Err(e) if tileable && e.has(ErrorKind::NotTileable) => continue,
                    Err(e) => panic!("{}: {}", preset.name, e.plain()),
                };
                let full = Bake::new(&program, vw, vh, frame);
                let (rgb, grey) = (bits(&full.image_rgb()), full.image_scalar());
                // A 3 x 3 grid of uneven tiles covering the image.
                let cuts = |n: u32| [0, n / 3, n / 3 + n / 4 + 1, n];
                let (xs, ys) = (cuts(vw), cuts(vh));
                for ty in 0..3 {
                    for tx in 0..3 {
                        let win = Window {
                            x0: xs[tx],
                            y0: ys[ty],
                            width: xs[tx + 1] - xs[tx],
                            height: ys[ty + 1] - ys[ty],
                        };
                        let b = Bake::window(&program, vw, vh, frame, win).unwrap();
                        let (wr, wg) = (bits(&b.image_rgb()), b.image_scalar());
                        let w = win.width as usize;
                        for (k, (c, s)) in wr.iter().zip(&wg).enumerate() {
                            let (i, j) = (win.x0 as usize + k % w, win.y0 as usize + k / w);
                            let f = j * vw as usize + i;
                            assert_eq!(
                                (*c, s.to_bits()),
                                (rgb[f], grey[f].to_bits()),
                                "{} {vw}x{vh} tileable={tileable} {win:?} pixel ({i}, {j})",
                                preset.name
                            );
                        }
                    }
                }
                checked += 1;
            }
        }
    }
    // Every preset on both sizes plain, and the tileable ones too.
    assert!(checked >= 2 * proctex_presets::all().len(), "{checked}");
}
