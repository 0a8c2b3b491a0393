//! Multi-output programs ([`Program::compile_set`], [`Bake::band_set`]):
//! several maps from one evaluation equal their single-output bakes bit for
//! bit, a node shared by several outputs is built once, and a bad output
//! list is an error naming the file's outputs.
#![allow(clippy::result_large_err)] // GraphError: see the crate root

use proctex::raster::Frame;
use proctex::Seed;
use proctex_graph::bake::{Bake, Plane};
use proctex_graph::{ErrorKind, Graph, Options, Program};

/// A material: a shared height feeds a colour, a normal map and a scalar
/// remap (the CLI's set tests bake the same file).
const MATERIAL: &str = include_str!("material.toml");

fn opts() -> Options {
    Options {
        seed: Seed(7),
        tile: None,
    }
}

#[test]
fn a_set_equals_its_single_bakes_bit_for_bit() {
    let g = Graph::parse("m.toml", MATERIAL, &[]).unwrap();
    let names = ["roughness", "albedo", "normal", "height"];
    let set = Program::compile_set(&g, &names, opts()).unwrap();
    assert_eq!(
        set.outputs()
            .iter()
            .map(|o| o.name.as_str())
            .collect::<Vec<_>>(),
        names
    );
    assert!(set.outputs()[2].data && !set.outputs()[1].data);
    let (w, h) = (37u32, 23u32);
    let frame = Frame::of_image(2.0, w, h);
    let bake = Bake::new(&set, w, h, frame);
    let mut planes: Vec<Plane> = set.outputs().iter().map(Plane::for_output).collect();
    // Two bands, the second ragged.
    let mut got: Vec<Plane> = planes.clone();
    bake.band_set(0, 10, &mut planes);
    for (g, p) in got.iter_mut().zip(&planes) {
        *g = p.clone();
    }
    bake.band_set(10, 13, &mut planes);
    for (g, p) in got.iter_mut().zip(&planes) {
        match (g, p) {
            (Plane::Rgb(a), Plane::Rgb(b)) => a.extend_from_slice(b),
            (Plane::Scalar(a), Plane::Scalar(b)) => a.extend_from_slice(b),
            _ => panic!("plane kinds differ"),
        }
    }
    for (k, name) in names.iter().enumerate() {
        let one = Program::compile(&g, Some(name), opts()).unwrap();
        let single = Bake::new(&one, w, h, frame);
        match &got[k] {
            Plane::Rgb(v) => {
                let want = single.image_rgb();
                assert_eq!(v.len(), want.len());
                assert!(
                    v.iter()
                        .zip(&want)
                        .all(|(a, b)| a.to_array().map(f32::to_bits)
                            == b.to_array().map(f32::to_bits)),
                    "{name}"
                );
            }
            Plane::Scalar(v) => {
                let want = single.image_scalar();
                assert_eq!(
                    v.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                    want.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                    "{name}"
                );
            }
        }
    }
    // The shared height is built once: the set has fewer ops than the
    // four programs together.
    let apart: usize = names
        .iter()
        .map(|n| Program::compile(&g, Some(n), opts()).unwrap().len())
        .sum();
    assert!(set.len() < apart, "{} ops vs {apart}", set.len());
    let fbm_ops = Program::compile(&g, Some("height"), opts()).unwrap().len();
    assert!(
        set.len() <= apart - 3 * fbm_ops + 3,
        "{} vs {apart}",
        set.len()
    );
}

#[test]
fn a_set_with_an_unknown_or_no_output_is_an_error_listing_the_outputs() {
    let g = Graph::parse("m.toml", MATERIAL, &[]).unwrap();
    for names in [&["albedo", "heigth"][..], &[][..]] {
        let Err(e) = Program::compile_set(&g, names, opts()) else {
            panic!("{names:?} compiled");
        };
        assert_eq!(e.problems[0].kind, ErrorKind::NoOutput);
        let text = e.problems[0].help.clone().unwrap_or_default();
        assert!(text.contains("albedo, height, normal, roughness"), "{text}");
    }
}
