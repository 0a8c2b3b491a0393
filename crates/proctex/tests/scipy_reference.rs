//! Table filters against SciPy's `ndimage.map_coordinates` (the fixture and
//! its generator: `scripts/scipy_map_coordinates_reference.py`).
//!
//! bilinear = order 1, bspline (interpolating, prefiltered) = order 3;
//! `repeat` = mode `grid-wrap`, `mirror` = mode `reflect`. Tolerance 2.5e-7
//! (f32 rounding of the texels and weights; measured: bilinear 9.7e-8,
//! B-spline 2.4e-7).

use proctex::table::{Filter, TableTexture, Texture, Wrap, WrapMode};

const FIXTURE: &str = include_str!("fixtures/map_coordinates_32x32.txt");

struct Reference {
    table: Texture,
    /// (row, col, wrap1, wrap3, reflect1, reflect3)
    points: Vec<[f64; 6]>,
}

fn parse() -> Reference {
    let mut rows: Vec<Vec<f64>> = FIXTURE
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.split_whitespace().map(|t| t.parse().unwrap()).collect())
        .collect();
    let points: Vec<[f64; 6]> = rows
        .split_off(32)
        .into_iter()
        .map(|r| r.try_into().unwrap())
        .collect();
    assert!(FIXTURE.starts_with("# scipy "));
    let data: Vec<f32> = rows.into_iter().flatten().map(|v| v as f32).collect();
    Reference {
        table: Texture::from_grey(32, 32, data).unwrap(),
        points,
    }
}

fn compare(filter: Filter, wrap: Wrap, column: usize) {
    let r = parse();
    assert_eq!(r.points.len(), 400);
    let tt = TableTexture::new(r.table, filter, WrapMode::uniform(wrap));
    let mut worst = 0.0f64;
    for p in &r.points {
        // SciPy sample i sits at i; proctex texel centre at i + 0.5.
        let got = tt.interpolate(p[1] + 0.5, p[0] + 0.5).x as f64;
        worst = worst.max((got - p[column]).abs());
    }
    println!("{filter} {wrap}: max |proctex - scipy| = {worst:.2e}");
    assert!(worst < 2.5e-7, "{filter} {wrap}: max error {worst}");
}

#[test]
fn bilinear_matches_order_1_grid_wrap() {
    compare(Filter::Bilinear, Wrap::Repeat, 2);
}

#[test]
fn bspline_matches_order_3_grid_wrap() {
    compare(Filter::BSpline, Wrap::Repeat, 3);
}

#[test]
fn bilinear_matches_order_1_reflect() {
    compare(Filter::Bilinear, Wrap::Mirror, 4);
}

#[test]
fn bspline_matches_order_3_reflect() {
    compare(Filter::BSpline, Wrap::Mirror, 5);
}
