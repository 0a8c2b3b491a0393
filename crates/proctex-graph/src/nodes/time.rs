//! The `time` node: the bake's time (`proctex bake --time`, `--frames`) as
//! a scalar. As the `w` of a noise node (`w = "time"` names it without
//! declaring it) it moves the texture through 4D noise, and under `--loop`
//! puts the frames on a circle through `(z, w)` ([`crate::time`]).

use crate::compile::{Args, Builder, Op, Rows};
use crate::error::BuildError;
use crate::spec::{NodeSpec, Tiling, ValueType};
use glam::Vec2;

struct TimeOp {
    out: usize,
}

impl Op for TimeOp {
    fn run(&self, r: &mut Rows) {
        let t = r.time.t as f32;
        r.s[self.out].fill(t);
    }
    fn run_grad(&self, r: &mut Rows) {
        self.run(r);
        r.sg[self.out].fill(Vec2::ZERO);
    }
    fn analytic(&self) -> bool {
        true
    }
}

fn build_time(b: &mut Builder, _a: &Args) -> Result<usize, BuildError> {
    let out = b.scalar();
    b.push(TimeOp { out });
    Ok(out)
}

/// The time node type.
pub const SPECS: &[NodeSpec] = &[NodeSpec {
    name: crate::time::NODE,
    category: "input",
    summary: "the bake's time (--time, --frames; 0 otherwise) as a scalar; as a noise node's `w` (w = \"time\", no declaration needed) it animates through 4D and can loop (--loop)",
    output: ValueType::Scalar,
    params: &[],
    tiling: Tiling::Transparent,
    build: build_time,
}];

#[cfg(test)]
mod tests {
    use crate::bake::Bake;
    use crate::time::{time_uses, Frames, Time};
    use crate::{Graph, Options, Program};
    use proctex::raster::Frame;

    const SRC: &str = r#"
version = 1
output = "g"
[nodes.n]
type = "improved"
frequency = 4
w = "time"
[nodes.g]
type = "grey"
input = "n"
"#;

    fn bake(src: &str, time: Time) -> Vec<f32> {
        let g = Graph::parse("t.toml", src, &[]).unwrap();
        let p = Program::compile(&g, None, Options::default()).unwrap();
        Bake::new(&p, 24, 16, Frame::of_image(1.0, 24, 16))
            .at_time(time)
            .image_scalar()
    }

    /// `w = "time"` needs no declaration; frames differ, the same time is
    /// the same picture, and a loop's frame N is its frame 0 bit for bit.
    #[test]
    fn time_animates_and_loops_exactly() {
        let g = Graph::parse("t.toml", SRC, &[]).unwrap();
        let uses = time_uses(&g);
        assert_eq!(uses.len(), 1);
        assert_eq!(
            (uses[0].node.as_str(), uses[0].key.as_str(), uses[0].as_w),
            ("n", "w", true)
        );
        let a = bake(SRC, Time::at(0.0));
        let b = bake(SRC, Time::at(0.25));
        assert_ne!(a, b);
        assert_eq!(a, bake(SRC, Time::ZERO));
        let f = Frames {
            t0: 0.0,
            t1: 2.0,
            count: 6,
            looped: true,
        };
        let bits = |v: Vec<f32>| v.into_iter().map(f32::to_bits).collect::<Vec<_>>();
        assert_eq!(bits(bake(SRC, f.time(6))), bits(bake(SRC, f.time(0))));
        assert_eq!(
            bits(bake(SRC, Time::looped(0.0, 2.0, 2.0))),
            bits(bake(SRC, f.time(0)))
        );
        assert_ne!(bake(SRC, f.time(1)), bake(SRC, f.time(0)));
        // The loop's last step (frame N-1 -> 0) is about as large as the
        // others: seamless, no jump.
        let diff = |a: &[f32], b: &[f32]| {
            a.iter().zip(b).map(|(x, y)| (x - y).abs()).sum::<f32>() / a.len() as f32
        };
        let frames: Vec<Vec<f32>> = (0..=6).map(|i| bake(SRC, f.time(i))).collect();
        let steps: Vec<f32> = frames.windows(2).map(|w| diff(&w[0], &w[1])).collect();
        let mean = steps.iter().sum::<f32>() / steps.len() as f32;
        assert!(
            steps.iter().all(|s| *s > 0.3 * mean && *s < 3.0 * mean),
            "{steps:?}"
        );
    }

    /// A time node outputs the time; a plain scalar use is listed as such
    /// (it cannot loop).
    #[test]
    fn the_time_node_is_a_scalar() {
        let src = "version = 1\noutput = \"t\"\n[nodes.t]\ntype = \"time\"\n";
        assert!(bake(src, Time::at(0.75)).iter().all(|&v| v == 0.75));
        let uses = time_uses(&Graph::parse("t.toml", src, &[]).unwrap());
        assert_eq!(uses.len(), 1);
        assert!(!uses[0].as_w);
        assert_eq!(uses[0].key, "output");
        let src = "version = 1\noutput = \"g\"\n[nodes.g]\ntype = \"grey\"\ninput = \"time\"\n";
        let uses = time_uses(&Graph::parse("t.toml", src, &[]).unwrap());
        assert_eq!(
            (uses.len(), uses[0].key.as_str(), uses[0].as_w),
            (1, "input", false)
        );
    }
}
