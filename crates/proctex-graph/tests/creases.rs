//! Straight, lattice-aligned creases in normal maps of ridged sums.
//!
//! A crease is a line where the height's gradient jumps. Ridges sit on the
//! zero set of the basis noise, which is curved, so a crease crosses any one
//! column (or row) of the image for a few pixels only. Classic gradient
//! noise (zero at every node) has its lowest variance along the lattice
//! lines, and on an edge whose two gradients are nearly perpendicular to it
//! the zero set hugs the edge for a whole cell: a straight crease, one cell
//! (here 128 px) long, exactly along a column or row.
//! `docs/examples/rock-height.toml` showed one at column 128 of a 512 px
//! normal map; the `ridged` node's default node values (`value_amplitude =
//! 0.5`) remove them.

use glam::Vec3;
use proctex::raster::Frame;
use proctex_graph::bake::Bake;
use proctex_graph::{gradient::add_gradient, Graph, Options, Program};

const ROCK: &str = include_str!("../../../docs/examples/rock-height.toml");
const SIZE: usize = 512;

/// The gradient image (x, y slope per pixel) of the description's height.
fn gradients(src: &str, tileable: bool) -> Vec<Vec3> {
    let mut g = Graph::parse("rock-height.toml", src, &[]).unwrap();
    let name = add_gradient(&mut g, Some("height")).unwrap();
    let frame = Frame::of_image(g.scale, SIZE as u32, SIZE as u32);
    let opts = Options {
        tile: tileable.then_some(frame.size),
        ..Options::default()
    };
    let p = Program::compile(&g, Some(&name), opts).unwrap();
    Bake::new(&p, SIZE as u32, SIZE as u32, frame).image_rgb()
}

/// The longest straight crease along a column or a row, in pixels: the
/// longest run of consecutive rows (columns) in which the gradient jumps by
/// more than 6 times the median jump between the same column pair (within
/// one pixel to either side).
fn longest_straight_crease(img: &[Vec3]) -> usize {
    let n = SIZE;
    let at = |x: usize, y: usize| img[y * n + x].truncate();
    let mut longest = 0;
    for transpose in [false, true] {
        // jump[c][r]: the gradient change across column pair (c, c + 1) in
        // row r (or across row pair c, c + 1 in column r when transposed).
        let jump: Vec<Vec<f32>> = (0..n - 1)
            .map(|c| {
                (0..n)
                    .map(|r| {
                        let (a, b) = if transpose {
                            (at(r, c), at(r, c + 1))
                        } else {
                            (at(c, r), at(c + 1, r))
                        };
                        (b - a).length()
                    })
                    .collect()
            })
            .collect();
        let mut all: Vec<f32> = jump.iter().flatten().copied().collect();
        all.sort_by(f32::total_cmp);
        let limit = 6.0 * all[all.len() / 2];
        for c in 1..n - 2 {
            let mut run = 0;
            let near = &jump[c - 1..=c + 1];
            for r in 0..n {
                if near.iter().any(|col| col[r] > limit) {
                    run += 1;
                    longest = longest.max(run);
                } else {
                    run = 0;
                }
            }
        }
    }
    longest
}

/// No crease of the rock height map runs straight along a column or a row
/// for more than 3/4 of a lattice cell (96 px), tiled or not; with classic
/// gradient noise as the ridged basis (node values 0) the detector finds
/// the straight crease (149 px). The window of one pixel to either side
/// also accepts gently curved ridges over some length: measured 69 px
/// (57 px tiled) at node values 0.5, slanted and curved when looked at.
#[test]
fn rock_height_normal_map_has_no_straight_creases() {
    for tileable in [false, true] {
        let run = longest_straight_crease(&gradients(ROCK, tileable));
        eprintln!("tileable={tileable}: longest straight crease {run} px");
        assert!(
            run <= 96,
            "tileable={tileable}: a straight crease of {run} px"
        );
    }
    let classic = ROCK.replace(
        "ridge_offset = 0.7",
        "ridge_offset = 0.7\nvalue_amplitude = 0",
    );
    assert_ne!(classic, ROCK);
    let run = longest_straight_crease(&gradients(&classic, false));
    eprintln!("classic gradient noise: longest straight crease {run} px");
    assert!(
        run > 64,
        "the detector misses the classic basis' crease ({run} px)"
    );
}
