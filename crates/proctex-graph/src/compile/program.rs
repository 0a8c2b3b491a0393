//! [`Program`]: a compiled graph, evaluated over rows, windows and
//! arbitrary points; [`Solid`], the same program read as a 3D field.

use super::builder::Builder;
use super::{Op, Options, Rows, Slot};
use crate::error::BuildError;
use crate::error::{Diags, ErrorKind, GraphError};
use crate::parse::{Graph, Output};
use crate::spec::ValueType;
use crate::time::Time;
use glam::{DVec2, DVec3, Vec2, Vec3};
use proctex::field::Line;

/// A compiled graph: evaluates rows of outputs.
pub struct Program {
    pub(super) ops: Vec<(Box<dyn Op>, bool)>,
    pub(super) n_s: usize,
    pub(super) n_c: usize,
    pub(super) n_p: usize,
    pub(super) s_grad: Vec<usize>,
    pub(super) p_grad: Vec<usize>,
    pub(super) consts: Vec<(usize, f32)>,
    pub(super) const_colors: Vec<(usize, Vec3)>,
    /// The output's slot (the first of [`Program::outputs`]).
    pub output: Slot,
    /// The output's name.
    pub output_name: String,
    /// Domain extent shown by the image height.
    pub scale: f64,
    pub(super) data: bool,
    /// Every output this program computes, the first being `output`
    /// (several for [`Program::compile_set`]).
    pub(super) outputs: Vec<ProgramOutput>,
    /// Unique per compilation: keys this program's one-sample scratch in
    /// the per-thread cache of [`Program::with_point_scratch`].
    pub(super) id: u64,
}

/// Source of [`Program`] ids (never reused, so a cached scratch can never
/// be handed to another program).
pub(super) static NEXT_PROGRAM_ID: std::sync::atomic::AtomicU64 =
    std::sync::atomic::AtomicU64::new(0);

/// How many programs' one-sample scratches each thread keeps (a scene's
/// materials sample a handful of programs in turn).
const POINT_SCRATCHES: usize = 8;

thread_local! {
    /// One-sample scratches of the programs this thread sampled most
    /// recently, most recent first, keyed by [`Program::id`].
    static POINT_SCRATCH: std::cell::RefCell<Vec<(u64, Rows)>> =
        const { std::cell::RefCell::new(Vec::new()) };
}

impl Program {
    /// Compiles output `output` (None: `color` if present, else the first)
    /// of `graph`.
    ///
    /// # Errors
    /// [`GraphError`] with every node that failed to build (library
    /// parameter errors, `--tileable` on a node with no periodic form, an
    /// unknown output name).
    pub fn compile(
        graph: &Graph,
        output: Option<&str>,
        opts: Options,
    ) -> Result<Program, GraphError> {
        Program::compile_volume(graph, output, opts, None)
    }

    /// [`Program::compile`] for a volume bake whose z extent `depth` must
    /// tile as well under `--tileable` (`opts.tile`): 3D and 4D lattice
    /// nodes reading the base coordinates get the z period `frequency x
    /// depth` (a whole number of cells, or an error naming the node).
    /// `depth` None (or no `opts.tile`) is [`Program::compile`].
    ///
    /// # Errors
    /// As [`Program::compile`].
    pub fn compile_volume(
        graph: &Graph,
        output: Option<&str>,
        opts: Options,
        depth: Option<f64>,
    ) -> Result<Program, GraphError> {
        let Some(out) = find_output(graph, output) else {
            return Err(no_output(graph, output.unwrap_or("")));
        };
        Program::compile_outputs(graph, &[out], opts, depth)
    }

    /// Compiles the outputs `names` of `graph` into one program that
    /// computes all of them in one pass: a node several outputs share is
    /// evaluated once per sample. Read output `k` (in the order of
    /// `names`) with [`Program::row_rgb_of`] / [`Program::row_scalar_of`]
    /// after [`Program::run_row`]; the first is also [`Program::output`].
    ///
    /// # Errors
    /// As [`Program::compile`]; an empty `names` or an unknown name is a
    /// [`ErrorKind::NoOutput`] error listing the file's outputs.
    pub fn compile_set(
        graph: &Graph,
        names: &[&str],
        opts: Options,
    ) -> Result<Program, GraphError> {
        let mut outs = Vec::with_capacity(names.len());
        for name in names {
            match graph.outputs.iter().find(|o| o.name == *name) {
                Some(o) => outs.push(o),
                None => return Err(no_output(graph, name)),
            }
        }
        if outs.is_empty() {
            return Err(no_output(graph, ""));
        }
        Program::compile_outputs(graph, &outs, opts, None)
    }

    fn compile_outputs(
        graph: &Graph,
        outs: &[&crate::parse::Output],
        opts: Options,
        depth: Option<f64>,
    ) -> Result<Program, GraphError> {
        let mut d = Diags::new(&graph.file, &graph.src);
        let mut b = Builder::new(graph, opts, 0, 0, depth);
        let results: Vec<_> = outs.iter().map(|o| b.node(o.node)).collect();
        if results.iter().any(Result::is_err) || !b.errors.is_empty() {
            let mut seen = std::collections::HashSet::new();
            for (n, kind, e) in std::mem::take(&mut b.errors) {
                let node = &graph.nodes[n];
                // An error at a key points at that key's value.
                let at = match &e {
                    BuildError::InputFailed => continue,
                    BuildError::At { key, source } => node.spec.param(key).and_then(|(pi, _)| {
                        let sp = node.arg_spans.get(pi).cloned().flatten()?;
                        Some((sp, format!("this `{key}`"), chain(source)))
                    }),
                    _ => None,
                };
                let (span, label, m) =
                    at.unwrap_or_else(|| (node.span.clone(), "this node".to_owned(), chain(&e)));
                if !seen.insert((span.start, m.clone())) {
                    continue;
                }
                d.push(
                    kind,
                    span,
                    format!("node `{}` ({}): {m}", node.name, node.spec.name),
                    label,
                    None,
                );
            }
            if d.is_empty() {
                let failed = outs
                    .iter()
                    .zip(&results)
                    .find(|(_, r)| r.is_err())
                    .map_or(outs[0], |(o, _)| *o);
                d.push(
                    ErrorKind::Build,
                    failed.span.clone(),
                    "the output could not be built",
                    "this output",
                    None,
                );
            }
            return Err(d.into_error());
        }
        let outputs: Vec<ProgramOutput> = outs
            .iter()
            .zip(results)
            .map(|(o, r)| ProgramOutput {
                name: o.name.clone(),
                slot: r.unwrap_or(Slot {
                    ty: ValueType::Scalar,
                    idx: 0,
                }),
                data: graph.nodes[o.node].spec.name == "normal_map",
            })
            .collect();
        let first = outputs[0].clone();
        let mut p = b.into_program(first.slot, first.name, first.data);
        p.outputs = outputs;
        Ok(p)
    }

    /// Scratch buffers for rows of `len` samples.
    #[must_use]
    pub fn scratch(&self, len: usize) -> Rows {
        let mut r = Rows {
            len,
            s: vec![vec![0.0; len]; self.n_s],
            c: vec![vec![Vec3::ZERO; len]; self.n_c],
            p: vec![vec![DVec3::ZERO; len]; self.n_p],
            sg: vec![Vec::new(); self.n_s],
            pj: vec![Vec::new(); self.n_p],
            x0: 0.0,
            dx: 0.0,
            y: 0.0,
            z: None,
            base: Vec::new(),
            time: Time::ZERO,
            shift: DVec2::ZERO,
        };
        for &i in &self.s_grad {
            r.sg[i] = vec![Vec2::ZERO; len];
        }
        for &i in &self.p_grad {
            r.pj[i] = vec![[DVec3::ZERO; 2]; len];
        }
        for &(i, v) in &self.consts {
            r.s[i].fill(v);
        }
        for &(i, v) in &self.const_colors {
            r.c[i].fill(v);
        }
        r
    }

    /// Evaluates one row: samples at `(x0 + i * dx, y)`, `i < rows.len`.
    /// Read the result from `rows.s[output.idx]` or `rows.c[output.idx]`.
    pub fn run_row(&self, rows: &mut Rows, x0: f64, dx: f64, y: f64) {
        rows.x0 = x0;
        rows.dx = dx;
        rows.y = y;
        for (op, g) in &self.ops {
            if *g {
                op.run_grad(rows);
            } else {
                op.run(rows);
            }
        }
    }

    /// Evaluates one row and writes linear RGB (scalars as grey) into `out`.
    pub fn row_rgb(&self, rows: &mut Rows, x0: f64, dx: f64, y: f64, out: &mut [Vec3]) {
        self.run_row(rows, x0, dx, y);
        self.read_rgb(rows, out);
    }

    /// Evaluates one row of a scalar output (colours give their luminance).
    pub fn row_scalar(&self, rows: &mut Rows, x0: f64, dx: f64, y: f64, out: &mut [f32]) {
        self.run_row(rows, x0, dx, y);
        self.read_scalar(rows, out);
    }

    /// Evaluates the program at arbitrary base points (`(x, y)` of each
    /// point; `z` too when `solid`) in chunks through a per-thread scratch,
    /// and writes linear RGB (scalars as grey). Equals evaluating each point
    /// alone bit for bit.
    pub fn points_rgb(&self, points: &[DVec3], solid: bool, out: &mut [Vec3]) {
        self.points_with(points, solid, None, Program::read_rgb, out);
    }

    /// [`Program::points_rgb`] for a scalar output (colours give their
    /// luminance).
    pub fn points_scalar(&self, points: &[DVec3], solid: bool, out: &mut [f32]) {
        self.points_with(points, solid, None, Program::read_scalar, out);
    }

    /// [`Program::points_rgb`] with `z` taken from every point (as for a
    /// solid) and the rows evaluated at `time` (an op evaluating an input
    /// program at points it computes passes its own row's time on).
    pub fn points_rgb_at(&self, points: &[DVec3], time: Time, out: &mut [Vec3]) {
        self.points_with(points, true, Some(time), Program::read_rgb, out);
    }

    /// [`Program::points_rgb_at`] for a scalar output.
    pub fn points_scalar_at(&self, points: &[DVec3], time: Time, out: &mut [f32]) {
        self.points_with(points, true, Some(time), Program::read_scalar, out);
    }

    /// Evaluates rows of `n = out.len() / shifts.len()` samples at
    /// `((x0 + i dx) + shift.x, y + shift.y)` for each shift in turn (row
    /// `k` into `out[k n..(k + 1) n]`), with `z` and `time`: the same bits
    /// as [`Program::points_scalar_at`] at the points `p_i + shift` where
    /// `p_i = ((x0 + i dx) + 0.0, y + 0.0, z)`, through the row kernels.
    /// For ops that read their input around their own row
    /// (`nodes/derived.rs`).
    pub fn rows_scalar_shifted(
        &self,
        row: (f64, f64, f64),
        z: f64,
        time: Time,
        shifts: &[DVec2],
        out: &mut [f32],
    ) {
        let n = out.len() / shifts.len().max(1);
        self.with_scratch(n, Some(z), |r| {
            let before = r.time;
            r.time = time;
            r.base.clear();
            for (s, o) in shifts.iter().zip(out.chunks_mut(n)) {
                r.shift = *s;
                self.run_row(r, row.0, row.1, row.2);
                self.read_scalar(r, o);
            }
            r.shift = DVec2::ZERO;
            r.time = before;
        });
    }

    /// [`Program::rows_scalar_shifted`] for a colour output, one row
    /// without a shift.
    pub fn row_rgb_at(&self, row: (f64, f64, f64), z: f64, time: Time, out: &mut [Vec3]) {
        self.with_scratch(out.len(), Some(z), |r| {
            let before = r.time;
            r.time = time;
            r.base.clear();
            self.run_row(r, row.0, row.1, row.2);
            self.read_rgb(r, out);
            r.time = before;
        });
    }

    /// The program at base `points` in chunks through a per-thread
    /// scratch, `z` from the points when `solid`, at `time` when given (the
    /// scratch's own time otherwise), read out through `read`.
    fn points_with<T>(
        &self,
        points: &[DVec3],
        solid: bool,
        time: Option<Time>,
        read: impl Fn(&Program, &Rows, &mut [T]),
        out: &mut [T],
    ) {
        const CHUNK: usize = 256;
        for (pts, out) in points.chunks(CHUNK).zip(out.chunks_mut(CHUNK)) {
            self.with_scratch(pts.len(), solid.then_some(0.0), |r| {
                let before = r.time;
                if let Some(time) = time {
                    r.time = time;
                }
                r.base.clear();
                r.base.extend_from_slice(pts);
                self.run_row(r, 0.0, 0.0, 0.0);
                read(self, r, out);
                r.base.clear();
                r.time = before;
            });
        }
    }

    fn read_rgb(&self, rows: &Rows, out: &mut [Vec3]) {
        read_rgb(self.output, rows, out);
    }

    fn read_scalar(&self, rows: &Rows, out: &mut [f32]) {
        read_scalar(self.output, rows, out);
    }

    /// The outputs this program computes, in the order they were asked
    /// for ([`Program::compile_set`]; one for [`Program::compile`]).
    #[must_use]
    pub fn outputs(&self) -> &[ProgramOutput] {
        &self.outputs
    }

    /// Output `k` of the row last run ([`Program::run_row`]) as linear RGB
    /// (scalars as grey).
    ///
    /// # Panics
    /// If `k` is not below `outputs().len()`.
    pub fn row_rgb_of(&self, k: usize, rows: &Rows, out: &mut [Vec3]) {
        read_rgb(self.outputs[k].slot, rows, out);
    }

    /// Output `k` of the row last run as scalars (colours give their
    /// luminance).
    ///
    /// # Panics
    /// If `k` is not below `outputs().len()`.
    pub fn row_scalar_of(&self, k: usize, rows: &Rows, out: &mut [f32]) {
        read_scalar(self.outputs[k].slot, rows, out);
    }

    /// Runs `f` on a one-sample scratch of this program with `z` set (see
    /// [`Program::with_scratch`]).
    fn with_point_scratch<T>(&self, z: Option<f64>, f: impl FnOnce(&mut Rows) -> T) -> T {
        self.with_scratch(1, z, f)
    }

    /// Runs `f` on a `len`-sample scratch of this program with `z` set,
    /// reused from a per-thread cache instead of allocated per call
    /// (single-point and point-batch sampling: the renderer, the Python
    /// API). A scratch is only ever reused by the program that made it, for
    /// the same length, and every op overwrites its output slot in full, so
    /// the results equal those of a fresh [`Program::scratch`].
    fn with_scratch<T>(&self, len: usize, z: Option<f64>, f: impl FnOnce(&mut Rows) -> T) -> T {
        // Take the scratch out (no borrow is held while `f` runs, so a
        // program sampling another program inside an op stays sound).
        let cached = POINT_SCRATCH.with(|c| {
            let mut c = c.try_borrow_mut().ok()?;
            let k = c
                .iter()
                .position(|(id, r)| *id == self.id && r.len == len)?;
            Some(c.remove(k).1)
        });
        let mut r = cached.unwrap_or_else(|| self.scratch(len));
        r.z = z;
        let v = f(&mut r);
        POINT_SCRATCH.with(|c| {
            if let Ok(mut c) = c.try_borrow_mut() {
                c.truncate(POINT_SCRATCHES - 1);
                c.insert(0, (self.id, r));
            }
        });
        v
    }

    /// Whether the output is colour *data* (a normal map), stored linearly
    /// rather than as sRGB.
    #[must_use]
    pub fn is_data(&self) -> bool {
        self.data
    }

    /// Whether the output is a colour (else a scalar).
    #[must_use]
    pub fn is_color(&self) -> bool {
        self.output.ty == ValueType::Color
    }

    /// How a file stores the output ([`Program::output`]).
    #[must_use]
    pub fn encoding(&self) -> Encoding {
        Encoding::of(self.is_color(), self.data)
    }

    /// Number of ops (for diagnostics and tests).
    #[must_use]
    pub fn len(&self) -> usize {
        self.ops.len()
    }

    /// Whether the program has no ops.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }
}

/// One output of a [`Program`]: its name, slot and whether it is colour
/// data (a normal map, stored linearly).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ProgramOutput {
    /// The output's name in the description.
    pub name: String,
    /// Where its values are in a row's scratch.
    pub slot: Slot,
    /// Colour data (a normal map) rather than a colour or a scalar.
    pub data: bool,
}

impl ProgramOutput {
    /// Whether the output is a colour (else a scalar).
    #[must_use]
    pub fn is_color(&self) -> bool {
        self.slot.ty == ValueType::Color
    }

    /// How a file stores this output.
    #[must_use]
    pub fn encoding(&self) -> Encoding {
        Encoding::of(self.is_color(), self.data)
    }
}

/// How an output's values are stored in a file: the one rule `proctex
/// bake`, its windows, volumes, frames, material sets and the playground's
/// exports share.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    /// Linear RGB stored as sRGB (PNG) or linear (EXR, NPY); 8-bit PNG by
    /// default.
    Color,
    /// Colour data (normal maps): stored linearly everywhere; 16-bit PNG
    /// by default.
    Data,
    /// A scalar (height, mask): one channel, stored linearly; 16-bit PNG
    /// by default.
    Scalar,
}

impl Encoding {
    fn of(color: bool, data: bool) -> Encoding {
        match (color, data) {
            (false, _) => Encoding::Scalar,
            (true, true) => Encoding::Data,
            (true, false) => Encoding::Color,
        }
    }

    /// The lower-case name (`color`, `data`, `scalar`; the playground's
    /// JSON).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Encoding::Color => "color",
            Encoding::Data => "data",
            Encoding::Scalar => "scalar",
        }
    }

    /// The PNG bit depth a bake writes when `--depth` is not given.
    #[must_use]
    pub fn default_depth(self) -> u8 {
        if self == Encoding::Color {
            8
        } else {
            16
        }
    }
}

/// The "no output named ..." error, listing the file's outputs.
fn no_output(graph: &Graph, name: &str) -> GraphError {
    let mut d = Diags::new(&graph.file, &graph.src);
    let names: Vec<&str> = graph.outputs.iter().map(|o| o.name.as_str()).collect();
    d.push(
        ErrorKind::NoOutput,
        0..0,
        format!("no output named `{name}`"),
        "outputs are declared under [output]",
        Some(format!("this file's outputs: {}", names.join(", "))),
    );
    d.into_error()
}

fn read_rgb(slot: Slot, rows: &Rows, out: &mut [Vec3]) {
    match slot.ty {
        ValueType::Color => out.copy_from_slice(&rows.c[slot.idx][..out.len()]),
        _ => {
            for (o, v) in out.iter_mut().zip(&rows.s[slot.idx]) {
                *o = Vec3::splat(*v);
            }
        }
    }
}

fn read_scalar(slot: Slot, rows: &Rows, out: &mut [f32]) {
    match slot.ty {
        ValueType::Color => {
            for (o, c) in out.iter_mut().zip(&rows.c[slot.idx]) {
                *o = crate::nodes::color::luminance(*c);
            }
        }
        _ => out.copy_from_slice(&rows.s[slot.idx][..out.len()]),
    }
}

/// The output `name` of `graph`; without a name its `color` output, else
/// its first. `None` when there is no such output.
pub(crate) fn find_output<'g>(graph: &'g Graph, name: Option<&str>) -> Option<&'g Output> {
    match name {
        Some(name) => graph.outputs.iter().find(|o| o.name == name),
        None => graph
            .outputs
            .iter()
            .find(|o| o.name == "color")
            .or_else(|| graph.outputs.first()),
    }
}

/// A line the program's rows take exactly: along x with no scale or
/// offset (the row formula `(x0 + i dx) + 0.0` equals the per-point
/// `(p.x + 0.0) + 0.0` of its points bit for bit).
fn row_line(line: &Line<DVec2>) -> Option<(f64, f64, f64)> {
    (line.is_along_x() && line.pre == 1.0 && line.scale == 1.0 && line.offset_is_none())
        .then_some((line.origin.x, line.step.x, line.origin.y))
}

impl Program {
    /// The output along `line` through `read`: one run of the op list when
    /// the line is a plain row ([`row_line`]), the point batch otherwise.
    fn line_with<T>(
        &self,
        line: &Line<DVec2>,
        read: impl Fn(&Program, &Rows, &mut [T]),
        out: &mut [T],
    ) {
        if let Some((x0, dx, y)) = row_line(line) {
            let mut r = self.scratch(out.len());
            self.run_row(&mut r, x0, dx, y);
            read(self, &r, out);
        } else {
            let pts: Vec<DVec3> = (0..out.len()).map(|i| line.point(i).extend(0.0)).collect();
            self.points_with(&pts, false, None, read, out);
        }
    }

    /// The output at 2D `points` (as many as `out` holds) through `read`.
    fn points2_with<T>(
        &self,
        points: &[DVec2],
        read: impl Fn(&Program, &Rows, &mut [T]),
        out: &mut [T],
    ) {
        let pts: Vec<DVec3> = points.iter().map(|p| p.extend(0.0)).collect();
        let n = out.len().min(pts.len());
        self.points_with(&pts[..n], false, None, read, &mut out[..n]);
    }
}

/// A compiled program is a colour field (scalar outputs as grey): rows are
/// evaluated through the op list, other lines and point sets through the
/// point batch ([`Program::points_rgb`]).
impl proctex::ColorField<DVec2> for Program {
    fn color(&self, p: DVec2) -> Vec3 {
        let mut out = [Vec3::ZERO];
        self.with_point_scratch(None, |r| self.row_rgb(r, p.x, 0.0, p.y, &mut out));
        out[0]
    }
    fn color_line(&self, line: &Line<DVec2>, out: &mut [Vec3]) {
        self.line_with(line, Program::read_rgb, out);
    }
    fn color_points(&self, points: &[DVec2], out: &mut [Vec3]) {
        self.points2_with(points, Program::read_rgb, out);
    }
}

/// A compiled program is a scalar field (colour outputs give luminance).
impl proctex::Field<DVec2> for Program {
    fn sample(&self, p: glam::Vec2) -> f32 {
        self.sample64(p.as_dvec2())
    }
    fn sample64(&self, p: DVec2) -> f32 {
        let mut out = [0.0];
        self.with_point_scratch(None, |r| self.row_scalar(r, p.x, 0.0, p.y, &mut out));
        out[0]
    }
    fn sample_line(&self, line: &Line<DVec2>, out: &mut [f32]) {
        self.line_with(line, Program::read_scalar, out);
    }
    fn sample_points(&self, points: &[DVec2], out: &mut [f32]) {
        self.points2_with(points, Program::read_scalar, out);
    }
    /// The default central difference, over the point batch.
    fn sample_points_grad(&self, points: &[DVec2], out: &mut [proctex::ValueGrad2]) {
        proctex::field::central_difference_points(self, points, out);
    }
}

/// A compiled program used as a solid (3D) texture: the base coordinates
/// that the description's nodes see are the 3D point itself, so the file's
/// `z` (the slicing plane of an image bake) is ignored. Nodes that only read
/// `(x, y)` (2D noises, 2D patterns) give a texture that is constant along
/// z; 3D nodes (`perlin` with `dims = 3`, `wood`, `marble`, distances) vary
/// in all three axes, so an object looks carved from the block (lecture 3).
///
/// Outputs as for [`Program`]: colour outputs in linear RGB, scalar outputs
/// as grey ([`proctex::ColorField`]); the scalar view ([`proctex::Field`])
/// gives a scalar output's value, or a colour's Rec. 709 luminance.
/// Gradients are central differences (step [`proctex::field::FD_STEP`]).
/// Lines and point sets go through the point batch.
pub struct Solid(pub Program);

impl Solid {
    fn eval<T>(&self, p: DVec3, f: impl FnOnce(&Program, &mut Rows) -> T) -> T {
        self.0.with_point_scratch(Some(p.z), |r| f(&self.0, r))
    }
}

impl proctex::ColorField<DVec3> for Solid {
    fn color(&self, p: DVec3) -> Vec3 {
        let mut out = [Vec3::ZERO];
        self.eval(p, |prog, r| prog.row_rgb(r, p.x, 0.0, p.y, &mut out));
        out[0]
    }
    fn color_line(&self, line: &Line<DVec3>, out: &mut [Vec3]) {
        let pts: Vec<DVec3> = (0..out.len()).map(|i| line.point(i)).collect();
        self.0.points_rgb(&pts, true, out);
    }
    fn color_points(&self, points: &[DVec3], out: &mut [Vec3]) {
        let n = out.len().min(points.len());
        self.0.points_rgb(&points[..n], true, &mut out[..n]);
    }
}

impl proctex::Field<DVec3> for Solid {
    fn sample(&self, p: Vec3) -> f32 {
        self.sample64(p.as_dvec3())
    }
    fn sample64(&self, p: DVec3) -> f32 {
        let mut out = [0.0];
        self.eval(p, |prog, r| prog.row_scalar(r, p.x, 0.0, p.y, &mut out));
        out[0]
    }
    fn sample_line(&self, line: &Line<DVec3>, out: &mut [f32]) {
        let pts: Vec<DVec3> = (0..out.len()).map(|i| line.point(i)).collect();
        self.0.points_scalar(&pts, true, out);
    }
    fn sample_points(&self, points: &[DVec3], out: &mut [f32]) {
        let n = out.len().min(points.len());
        self.0.points_scalar(&points[..n], true, &mut out[..n]);
    }
    /// The default central difference, over the point batch.
    fn sample_points_grad(&self, points: &[DVec3], out: &mut [proctex::ValueGrad3]) {
        proctex::field::central_difference_points(self, points, out);
    }
}

/// An error's message followed by those of its sources that add something
/// (a library error wrapping an I/O error names both).
fn chain(e: &(dyn std::error::Error + 'static)) -> String {
    let mut m = e.to_string();
    let mut src = e.source();
    while let Some(s) = src {
        let t = s.to_string();
        if !m.contains(&t) {
            m.push_str(": ");
            m.push_str(&t);
        }
        src = s.source();
    }
    m
}

#[cfg(test)]
mod solid_tests {
    use super::*;
    use crate::Graph;
    use proctex::{ColorField, Field};

    const SRC: &str = r#"
version = 1
z = 0.25
output = "g"
[nodes.p]
type = "coordinate"
axis = "z"
[nodes.g]
type = "grey"
input = "p"
"#;

    #[test]
    fn solid_programs_read_the_point_z() {
        let g = Graph::parse("z.toml", SRC, &[]).unwrap();
        let prog = Program::compile(&g, None, Options::default()).unwrap();
        // The image bake sees the file's z ...
        let mut r = prog.scratch(1);
        let mut out = [0.0f32];
        prog.row_scalar(&mut r, 0.3, 0.0, 0.4, &mut out);
        assert_eq!(out[0], 0.25);
        // ... the solid sees the point's.
        let s = Solid(prog);
        assert_eq!(s.sample64(DVec3::new(0.3, 0.4, -1.5)), -1.5);
        assert_eq!(s.color(DVec3::new(0.3, 0.4, 0.75)), Vec3::splat(0.75));
    }

    /// Point sampling through the per-thread scratch cache equals a fresh
    /// scratch per call, with programs interleaved (more than the cache
    /// holds), the solid and planar views of one program alternating (the
    /// solid's `z` must not leak into the image view), and a nested call.
    #[test]
    fn point_sampling_reuses_scratch_without_changing_results() {
        use proctex::{ColorField, Field};
        let marble = crate::Graph::parse(
            "m.toml",
            "version = 1\noutput = \"m\"\nz = 0.25\n[nodes.m]\ntype = \"marble\"\n",
            &[],
        )
        .unwrap();
        let g = Graph::parse("z.toml", SRC, &[]).unwrap();
        let progs: Vec<Program> = (0..POINT_SCRATCHES + 3)
            .map(|k| {
                let src = if k % 2 == 0 { &marble } else { &g };
                Program::compile(src, None, Options::default()).unwrap()
            })
            .collect();
        let fresh = |p: &Program, q: DVec2| {
            let mut r = p.scratch(1);
            let mut out = [Vec3::ZERO];
            p.row_rgb(&mut r, q.x, 0.0, q.y, &mut out);
            out[0]
        };
        for k in 0..200 {
            let q = DVec2::new(f64::from(k) * 0.037 - 2.0, f64::from(k % 13) * 0.29);
            let p = &progs[k as usize * 7 % progs.len()];
            assert_eq!(p.color(q), fresh(p, q));
            let mut r = p.scratch(1);
            let mut v = [0.0f32];
            p.row_scalar(&mut r, q.x, 0.0, q.y, &mut v);
            assert_eq!(Field::<DVec2>::sample64(p, q).to_bits(), v[0].to_bits());
        }
        let s = Solid(Program::compile(&g, None, Options::default()).unwrap());
        assert_eq!(s.sample64(DVec3::new(0.3, 0.4, -1.5)), -1.5);
        assert_eq!(s.0.color(DVec2::new(0.3, 0.4)), Vec3::splat(0.25));
        assert_eq!(s.sample64(DVec3::new(0.3, 0.4, 2.0)), 2.0);
        // A nested point sample (the outer scratch is out of the cache).
        let inner = &progs[1];
        let v =
            s.0.with_point_scratch(Some(1.0), |_| inner.color(DVec2::new(0.1, 0.2)));
        assert_eq!(v, Vec3::splat(0.25));
    }
}
