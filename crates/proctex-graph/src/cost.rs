//! The work a bake will do, estimated from the graph before anything runs,
//! so a description whose parameters are each in range but whose product is
//! hours of work (a 4096^2 reaction-diffusion for 10^7 steps, a Mandelbrot
//! with 10^6 iterations a pixel) is refused up front instead of running.
//!
//! The unit is one **sample**: about one lattice-noise evaluation at one
//! point (10^8 to 10^9 a second per core on current hardware). A node costs
//! a number of samples per pixel, or a one-off number for table nodes
//! computed at compile time:
//!
//! | node | per pixel | once |
//! |---|---|---|
//! | `fbm`, `turbulence`, `ridged` | `octaves` (x 1.5 for `dims = 3`) | |
//! | `sparse`, `gabor` | 16 | |
//! | `mandelbrot`, `julia` | `max_iter` (the worst case: a pixel inside the set) | |
//! | `gray_scott`, `turing` | 1 | `steps x width x height` (x 2 for `turing`) |
//! | `fourier` | 1 | `4 x size^2 x log2(size)` |
//! | `random_table`, `white_table` | 1 | `size^2` (`white_table`: none) |
//! | `erosion` | 1 | `9 size^2 thermal_iterations + droplets lifetime (4 + (2 radius - 1)^2)`, plus its input's per-pixel cost x `size^2` |
//! | `slope` | 2 x its input | |
//! | `curvature` | 9 x its input | |
//! | `ambient_occlusion` | `(1 + directions x steps)` x its input | |
//! | `blur` | `(2 taps + 1)^2` x its input | |
//! | any other node | 1 | |
//!
//! The derived maps (`nodes/derived.rs`) evaluate their input, compiled as
//! a program of its own, at that many points per pixel, so the input's
//! whole per-pixel cost is multiplied (nested derived maps multiply
//! again); its tables still count once.
//!
//! Only the nodes the chosen output reads count. [`DEFAULT_BUDGET`] is
//! 10^11 samples: minutes on a few cores at worst; a 65536 x 65536 bake of
//! a 16-octave fBm (6.9 x 10^10) fits, a 512 x 512 Mandelbrot at 10^6
//! iterations (2.6 x 10^11) does not.

use crate::parse::{Arg, Graph};

/// Samples a command accepts without a larger `--budget`: 10^11.
pub const DEFAULT_BUDGET: f64 = 1e11;

/// The estimated work of baking one output of a graph.
#[derive(Clone, Debug, PartialEq)]
pub struct Cost {
    /// Samples per pixel (summed over the nodes the output reads).
    pub per_pixel: f64,
    /// Samples done once, at compile time (table nodes).
    pub once: f64,
    /// The node contributing most (its name and type), for messages.
    pub dominant: Option<(String, &'static str)>,
}

impl Cost {
    /// The total for `pixels` pixels.
    #[must_use]
    pub fn total(&self, pixels: f64) -> f64 {
        self.per_pixel * pixels + self.once
    }
}

fn int(graph: &Graph, node: usize, key: &str) -> Option<f64> {
    let n = &graph.nodes[node];
    n.spec
        .params
        .iter()
        .position(|p| p.name == key)
        .and_then(|i| match n.args[i] {
            Arg::Int(v) => Some(v as f64),
            Arg::Num(v) => Some(v),
            _ => None,
        })
}

/// The cost of the output named `output` (default: `color`, else the first,
/// as [`crate::Program::compile`] picks), or `None` if there is no such
/// output. `pixels` only decides which node is reported as dominant.
#[must_use]
pub fn estimate(graph: &Graph, output: Option<&str>, pixels: f64) -> Option<Cost> {
    let out = crate::compile::find_output(graph, output)?;
    let mut cost = Cost {
        per_pixel: 0.0,
        once: 0.0,
        dominant: None,
    };
    let mut worst = -1.0;
    let mut tables = vec![false; graph.nodes.len()];
    walk(
        graph,
        out.node,
        1.0,
        pixels,
        &mut tables,
        &mut cost,
        &mut worst,
    );
    Some(cost)
}

/// Adds the cost of every node `root` reads (each once) to `cost`, per
/// pixel times `times`; a derived map's input is walked again with its
/// tap count as the factor. `tables` marks nodes whose once-cost counted.
fn walk(
    graph: &Graph,
    root: usize,
    times: f64,
    pixels: f64,
    tables: &mut [bool],
    cost: &mut Cost,
    worst: &mut f64,
) {
    let mut seen = vec![false; graph.nodes.len()];
    let mut stack = vec![root];
    while let Some(i) = stack.pop() {
        if i >= seen.len() || std::mem::replace(&mut seen[i], true) {
            continue;
        }
        let node = &graph.nodes[i];
        let get = |k: &str| int(graph, i, k).unwrap_or(1.0).max(1.0);
        let refs = node.args.iter().filter_map(|a| match a {
            Arg::Ref(r) => Some(*r),
            _ => None,
        });
        if node.spec.name == "erosion" {
            // The input is evaluated once per grid texel, at compile time.
            let mut grid = Cost {
                per_pixel: 0.0,
                once: 0.0,
                dominant: None,
            };
            let mut w = -1.0;
            for (n, r) in refs.enumerate() {
                if n == 0 {
                    walk(graph, r, 1.0, pixels, tables, &mut grid, &mut w);
                } else {
                    stack.push(r);
                }
            }
            cost.once += grid.per_pixel * get("size") * get("size") + grid.once;
        } else if let Some(k) = crate::nodes::derived::taps(node.spec.name, get) {
            // The input (its first parameter) is a program of its own,
            // evaluated k times per pixel; the domain is read once.
            for (n, r) in refs.enumerate() {
                if n == 0 {
                    walk(graph, r, times * k, pixels, tables, cost, worst);
                } else {
                    stack.push(r);
                }
            }
        } else {
            stack.extend(refs);
        }
        let (px, once) = match node.spec.name {
            "fbm" | "turbulence" | "ridged" => {
                let dims = if get("dims") >= 3.0 { 1.5 } else { 1.0 };
                (get("octaves") * dims, 0.0)
            }
            "sparse" | "gabor" => (16.0, 0.0),
            "mandelbrot" | "julia" => (get("max_iter"), 0.0),
            "gray_scott" => (1.0, get("steps") * get("width") * get("height")),
            "turing" => (1.0, 2.0 * get("steps") * get("width") * get("height")),
            "fourier" => {
                let n = get("size");
                (1.0, 4.0 * n * n * n.log2().max(1.0))
            }
            "random_table" => (1.0, get("size") * get("size")),
            "erosion" => {
                let r = 2.0 * get("radius") - 1.0;
                let n = get("size");
                (
                    1.0,
                    9.0 * n * n * int(graph, i, "thermal_iterations").unwrap_or(0.0)
                        + int(graph, i, "droplets").unwrap_or(0.0)
                            * get("lifetime")
                            * (4.0 + r * r),
                )
            }
            _ => (1.0, 0.0),
        };
        let once = if std::mem::replace(&mut tables[i], true) {
            0.0
        } else {
            once
        };
        let px = px * times;
        cost.per_pixel += px;
        cost.once += once;
        let here = px * pixels + once;
        if here > *worst {
            *worst = here;
            cost.dominant = Some((node.name.clone(), node.spec.name));
        }
    }
}

/// Parses a `--budget` value: a positive number of samples (`1e12`,
/// `250000000000`) or `none` for no limit.
///
/// # Errors
/// A message naming the value and the accepted forms.
pub fn parse_budget(s: &str) -> Result<f64, String> {
    let t = s.trim();
    if t.eq_ignore_ascii_case("none") {
        return Ok(f64::INFINITY);
    }
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!(
            "'{s}' is not a positive number of samples (e.g. 1e12) or `none`"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn graph(nodes: &str) -> Graph {
        Graph::parse(
            "t.toml",
            &format!("version = 1\noutput = \"o\"\n{nodes}"),
            &[],
        )
        .unwrap()
    }

    #[test]
    fn costs_follow_the_documented_table() {
        let g = graph("[nodes.o]\ntype = \"fbm\"\noctaves = 8\n");
        let c = estimate(&g, None, 100.0).unwrap();
        assert_eq!((c.per_pixel, c.once), (8.0, 0.0));
        let g = graph("[nodes.o]\ntype = \"mandelbrot\"\nmax_iter = 1000000\n");
        let c = estimate(&g, None, 512.0 * 512.0).unwrap();
        assert_eq!(c.per_pixel, 1e6);
        assert!(c.total(512.0 * 512.0) > DEFAULT_BUDGET);
        let g = graph(
            "[nodes.o]\ntype = \"gray_scott\"\nsteps = 10000000\nwidth = 4096\nheight = 4096\n",
        );
        let c = estimate(&g, None, 1.0).unwrap();
        assert_eq!(c.once, 1e7 * 4096.0 * 4096.0);
        assert_eq!(c.dominant, Some(("o".into(), "gray_scott")));
        // A 16-octave fBm at the largest streamed size fits the default.
        let g = graph("[nodes.o]\ntype = \"fbm\"\noctaves = 16\n");
        let c = estimate(&g, None, 65536.0 * 65536.0).unwrap();
        assert!(c.total(65536.0 * 65536.0) < DEFAULT_BUDGET);
    }

    #[test]
    fn only_the_nodes_the_output_reads_count_and_each_once() {
        let g = graph(
            "[nodes.big]\ntype = \"mandelbrot\"\nmax_iter = 1000000\n\
             [nodes.n]\ntype = \"perlin\"\n\
             [nodes.o]\ntype = \"add\"\na = \"n\"\nb = \"n\"\n",
        );
        let c = estimate(&g, None, 1.0).unwrap();
        // `add` and `perlin` (read twice, counted once); not `big`.
        assert_eq!(c.per_pixel, 2.0);
        assert!(estimate(&g, Some("nope"), 1.0).is_none());
    }

    #[test]
    fn budgets_parse() {
        assert_eq!(parse_budget("1e12"), Ok(1e12));
        assert_eq!(parse_budget("none"), Ok(f64::INFINITY));
        for bad in ["0", "-5", "nan", "inf", "x", ""] {
            assert!(parse_budget(bad).is_err(), "{bad}");
        }
    }
}
