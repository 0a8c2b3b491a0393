//! Compiling a [`Graph`] into a [`Program`]: a flat list of ops over typed
//! slot indices, evaluated one image row at a time into scratch buffers
//! ([`Rows`]). No map look-ups or strings happen per sample; constants live
//! in slots filled once per scratch.
//!
//! Gradients (with respect to the image-plane domain coordinates x, y) are
//! compiled on request: a node's *grad variant* runs every op's analytic
//! `run_grad`; when any op on the path has no analytic gradient, the value
//! is compiled four more times on shifted coordinates and a central
//! difference (step [`proctex::field::FD_STEP`]) is used instead.

use crate::error::BuildError;
use crate::error::{Diags, ErrorKind, GraphError};
use crate::parse::{Arg, Graph, Node, Output};
use crate::spec::{ParamKind, ValueType};
use crate::time::Time;
use glam::{DVec2, DVec3, Vec2, Vec3};
use proctex::field::Line;
use proctex::{Period, Seed};
use std::collections::HashMap;
use std::sync::Arc;

/// A typed slot: index into the scalar, colour or point pool.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Slot {
    /// Value type.
    pub ty: ValueType,
    /// Index into that type's pool.
    pub idx: usize,
}

/// Scratch buffers for one row: every slot's values (and gradients where
/// compiled), plus the row's geometry.
#[derive(Clone, Debug)]
pub struct Rows {
    /// Samples in the row.
    pub len: usize,
    /// Scalar slots.
    pub s: Vec<Vec<f32>>,
    /// Colour slots (linear RGB).
    pub c: Vec<Vec<Vec3>>,
    /// Point slots.
    pub p: Vec<Vec<DVec3>>,
    /// Scalar gradients d/dx, d/dy (empty for slots without gradients).
    pub sg: Vec<Vec<Vec2>>,
    /// Point Jacobians [dp/dx, dp/dy] (empty for slots without gradients).
    pub pj: Vec<Vec<[DVec3; 2]>>,
    /// Domain x of the first sample.
    pub x0: f64,
    /// Domain step between samples.
    pub dx: f64,
    /// Domain y of the row.
    pub y: f64,
    /// Domain z of the row: `None` for the file's `z` (image bakes), `Some`
    /// when the program is evaluated at 3D points ([`Solid`]).
    pub z: Option<f64>,
    /// Explicit base points (arbitrary-point evaluation): when not empty,
    /// sample `i` is at `base[i]` instead of `(x0 + i dx, y)`, its `z`
    /// taken from the point when `z` is `Some` (solids).
    pub base: Vec<DVec3>,
    /// The time the row is evaluated at (`time` nodes, 4D `w = "time"`).
    pub time: Time,
    /// Added to a row's base coordinates (`(x0 + i dx) + shift.x`, `y +
    /// shift.y`) before any finite-difference offset: zero except in rows
    /// an op evaluates at offsets of its own row
    /// ([`Program::rows_scalar_shifted`]).
    pub shift: DVec2,
}

impl Rows {
    /// A row over the point slot 0 = `p` with base step `dx`, no other
    /// slot, at time zero (tests fill in the slots they need).
    #[cfg(test)]
    pub(crate) fn at_points(p: Vec<DVec3>, dx: f64) -> Rows {
        Rows {
            len: p.len(),
            s: vec![],
            c: vec![],
            p: vec![p],
            sg: vec![],
            pj: vec![],
            x0: 0.0,
            dx,
            y: 0.0,
            z: None,
            base: Vec::new(),
            time: Time::ZERO,
            shift: DVec2::ZERO,
        }
    }
    /// Takes scalar slot `i` out (to write it while reading others).
    #[inline]
    pub fn take_s(&mut self, i: usize) -> Vec<f32> {
        std::mem::take(&mut self.s[i])
    }
    /// Takes colour slot `i` out.
    #[inline]
    pub fn take_c(&mut self, i: usize) -> Vec<Vec3> {
        std::mem::take(&mut self.c[i])
    }
    /// Takes point slot `i` out.
    #[inline]
    pub fn take_p(&mut self, i: usize) -> Vec<DVec3> {
        std::mem::take(&mut self.p[i])
    }
    /// Takes scalar gradient slot `i` out.
    #[inline]
    pub fn take_sg(&mut self, i: usize) -> Vec<Vec2> {
        std::mem::take(&mut self.sg[i])
    }
    /// Takes point Jacobian slot `i` out.
    #[inline]
    pub fn take_pj(&mut self, i: usize) -> Vec<[DVec3; 2]> {
        std::mem::take(&mut self.pj[i])
    }
}

/// One step of a program: reads some slots, writes one.
pub trait Op: Send + Sync {
    /// Computes values for the whole row.
    fn run(&self, r: &mut Rows);
    /// Computes values and analytic gradients (only called when
    /// [`Op::analytic`] is true).
    fn run_grad(&self, r: &mut Rows) {
        self.run(r);
    }
    /// Whether `run_grad` is analytic.
    fn analytic(&self) -> bool {
        false
    }
}

/// Options of a compilation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// The bake's `--seed`; each node's own `seed` is derived from it.
    pub seed: Seed,
    /// `Some(extent)` for `--tileable`: the domain rectangle
    /// `[0, extent.x] x [0, extent.y]` must tile.
    pub tile: Option<DVec2>,
}

impl std::default::Default for Options {
    fn default() -> Self {
        Options {
            seed: Seed(0),
            tile: None,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Variant {
    Plain,
    Grad,
    Offset(u8),
}

const OFFSETS: [DVec2; 4] = [
    DVec2::new(proctex::field::FD_STEP, 0.0),
    DVec2::new(-proctex::field::FD_STEP, 0.0),
    DVec2::new(0.0, proctex::field::FD_STEP),
    DVec2::new(0.0, -proctex::field::FD_STEP),
];

/// A resolved argument, as build functions see it.
#[derive(Clone, Debug)]
enum Resolved {
    Slot(Slot),
    Plain,
}

/// The arguments of the node being built.
pub struct Args<'a> {
    node: &'a Node,
    resolved: Vec<Resolved>,
    /// Per-node seed (bake seed derived with the node's `seed`).
    seed: Seed,
}

impl Args<'_> {
    /// The index of parameter `name`, asserting that the node type declares
    /// it with a kind `ok` accepts: a build function reading an undeclared
    /// parameter, or reading one as the wrong kind (a vec3 as a colour), is
    /// a bug, and fails loudly in every test that builds the node instead
    /// of silently reading a default.
    fn idx(&self, name: &str, ok: impl Fn(&ParamKind) -> bool) -> usize {
        let spec = self.node.spec;
        match spec.param(name) {
            Some((i, p)) if ok(&p.kind) => i,
            Some((_, p)) => panic!(
                "internal: node type `{}` reads parameter `{name}` as the wrong kind (declared {:?})",
                spec.name, p.kind
            ),
            None => panic!(
                "internal: node type `{}` reads parameter `{name}`, which its spec does not declare",
                spec.name
            ),
        }
    }
    fn arg(&self, name: &str, ok: impl Fn(&ParamKind) -> bool) -> Option<&Arg> {
        self.node.args.get(self.idx(name, ok))
    }
    /// The node's name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.node.name
    }
    /// The node's type name.
    #[must_use]
    pub fn type_name(&self) -> &'static str {
        self.node.spec.name
    }
    /// Whether the file (or a `--set`) gives parameter `name` (false when
    /// it takes its default).
    #[must_use]
    pub fn is_given(&self, name: &str) -> bool {
        let i = self.idx(name, |_| true);
        self.node.arg_spans.get(i).is_some_and(Option::is_some)
    }
    /// Whether a parameter was left absent.
    #[must_use]
    pub fn is_absent(&self, name: &str) -> bool {
        matches!(self.arg(name, |_| true), Some(Arg::Absent) | None)
    }
    /// The slot of a scalar/colour/domain parameter (constants get a slot
    /// filled once).
    ///
    /// # Errors
    /// When the parameter is not a slot (a bug in a node's spec).
    pub fn slot(&self, name: &str) -> Result<usize, BuildError> {
        let i = self.idx(name, |k| {
            matches!(
                k,
                ParamKind::Number { .. } | ParamKind::Color | ParamKind::Input(_)
            )
        });
        match self.resolved.get(i) {
            Some(Resolved::Slot(s)) => Ok(s.idx),
            _ => Err(BuildError::Invalid(format!(
                "internal: parameter `{name}` has no slot"
            ))),
        }
    }
    /// The constant value of a number parameter (None when a node drives it).
    #[must_use]
    pub fn constant(&self, name: &str) -> Option<f64> {
        match self.arg(name, |k| {
            matches!(k, ParamKind::Number { .. } | ParamKind::Int { .. })
        }) {
            Some(Arg::Num(x)) => Some(*x),
            Some(Arg::Int(x)) => Some(*x as f64),
            _ => None,
        }
    }
    /// A constant number parameter.
    ///
    /// # Errors
    /// When a node drives it.
    pub fn num(&self, name: &str) -> Result<f64, BuildError> {
        self.constant(name)
            .ok_or_else(|| BuildError::Invalid(format!("`{name}` must be a constant here")))
    }
    /// An integer parameter.
    #[must_use]
    pub fn int(&self, name: &str) -> i64 {
        match self.arg(name, |k| matches!(k, ParamKind::Int { .. })) {
            Some(Arg::Int(x)) => *x,
            Some(Arg::Num(x)) => *x as i64,
            _ => 0,
        }
    }
    /// A boolean parameter.
    #[must_use]
    pub fn flag(&self, name: &str) -> bool {
        matches!(
            self.arg(name, |k| matches!(k, ParamKind::Bool)),
            Some(Arg::Bool(true))
        )
    }
    /// A choice or text parameter.
    #[must_use]
    pub fn text(&self, name: &str) -> &str {
        match self.arg(name, |k| {
            matches!(k, ParamKind::Choice(_) | ParamKind::Text)
        }) {
            Some(Arg::Text(s)) => s,
            _ => "",
        }
    }
    /// A constant colour parameter (None when a node drives it).
    #[must_use]
    pub fn color_const(&self, name: &str) -> Option<Vec3> {
        match self.arg(name, |k| matches!(k, ParamKind::Color)) {
            Some(Arg::Color(c)) => Some(Vec3::from_array(*c)),
            _ => None,
        }
    }
    /// A vector parameter.
    #[must_use]
    pub fn vec3(&self, name: &str) -> DVec3 {
        match self.arg(name, |k| matches!(k, ParamKind::Vec3)) {
            Some(Arg::Vec3(v)) => DVec3::from_array(*v),
            _ => DVec3::ZERO,
        }
    }
    /// A matrix parameter (row-major).
    #[must_use]
    pub fn mat3(&self, name: &str) -> [f64; 9] {
        match self.arg(name, |k| matches!(k, ParamKind::Mat3)) {
            Some(Arg::Mat3(m)) => *m,
            _ => [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        }
    }
    /// Ramp stops.
    #[must_use]
    pub fn stops(&self, name: &str) -> Vec<[f32; 4]> {
        match self.arg(name, |k| matches!(k, ParamKind::Stops)) {
            Some(Arg::Stops(s)) => s.clone(),
            _ => Vec::new(),
        }
    }
    /// The node's seed: the bake seed derived with the node's `seed` key.
    #[must_use]
    pub fn seed(&self) -> Seed {
        self.seed
    }
}

/// Builds a [`Program`]; node build functions push ops through it.
pub struct Builder<'g> {
    graph: &'g Graph,
    opts: Options,
    ops: Vec<(Box<dyn Op>, bool)>,
    n_s: usize,
    n_c: usize,
    n_p: usize,
    s_grad: Vec<usize>,
    p_grad: Vec<usize>,
    consts: Vec<(usize, f32)>,
    const_colors: Vec<(usize, Vec3)>,
    /// Built nodes by (node, variant, seed shift).
    memo: HashMap<(usize, Variant, u64), Slot>,
    base: HashMap<Variant, usize>,
    variant: Variant,
    depth: usize,
    /// Tile extent of each point slot (None: not periodic).
    p_extent: Vec<Option<DVec2>>,
    errors: Vec<(usize, ErrorKind, BuildError)>,
    current: usize,
    /// Tables computed at compile time, per node (see [`Builder::cached`]).
    cache: HashMap<(usize, u64), Arc<dyn std::any::Any + Send + Sync>>,
    /// Added to every seed while a `seed_offset` node builds its input
    /// ([`Builder::input_reseeded`]).
    seed_shift: u64,
    /// The z extent that must tile (a tileable volume), if any.
    tile_depth: Option<f64>,
    /// Input programs built by [`Builder::input_field`], by (node,
    /// gradient, seed shift): one per compilation, whatever the variant.
    fields: HashMap<(usize, bool, u64), Arc<Program>>,
}

/// Inputs that their node compiles itself (via [`Builder::gradient_of`]).
const LAZY: &[(&str, &str)] = &[
    ("normal_map", "height"),
    ("gradient", "height"),
    ("cellular", "lookup"),
    ("seed_offset", "input"),
    ("slope", "height"),
    ("curvature", "height"),
    ("ambient_occlusion", "height"),
    ("blur", "input"),
    ("erosion", "height"),
];

/// Deepest reference chain accepted.
const MAX_DEPTH: usize = 512;

impl<'g> Builder<'g> {
    /// The compilation options.
    #[must_use]
    pub fn options(&self) -> Options {
        self.opts
    }

    /// Whether the node being built must produce analytic gradients.
    #[must_use]
    pub fn grad_mode(&self) -> bool {
        self.variant == Variant::Grad
    }

    /// A new scalar slot.
    pub fn scalar(&mut self) -> usize {
        self.n_s += 1;
        if self.grad_mode() {
            self.s_grad.push(self.n_s - 1);
        }
        self.n_s - 1
    }
    /// A new colour slot.
    pub fn color(&mut self) -> usize {
        self.n_c += 1;
        self.n_c - 1
    }
    /// A new point slot with the given tile extent.
    pub fn points(&mut self, extent: Option<DVec2>) -> usize {
        self.n_p += 1;
        self.p_extent.push(extent);
        if self.grad_mode() {
            self.p_grad.push(self.n_p - 1);
        }
        self.n_p - 1
    }
    /// A scalar slot holding `v` everywhere (zero gradient).
    pub fn constant(&mut self, v: f32) -> usize {
        let s = self.scalar();
        self.consts.push((s, v));
        s
    }
    /// A colour slot holding `c` everywhere.
    pub fn constant_color(&mut self, c: Vec3) -> usize {
        let s = self.color();
        self.const_colors.push((s, c));
        s
    }
    /// Appends an op (run in this build's variant).
    pub fn push(&mut self, op: impl Op + 'static) {
        let g = self.grad_mode();
        self.ops.push((Box::new(op), g));
    }
    /// The tile extent of point slot `p` under `--tileable` (None when not
    /// tiling or when the domain is not periodic).
    #[must_use]
    pub fn extent(&self, p: usize) -> Option<DVec2> {
        self.p_extent.get(p).copied().flatten()
    }
    /// The tile extent of point slot `p` ([`Builder::extent`]) for a node
    /// that must be periodic.
    ///
    /// # Errors
    /// [`BuildError::NotTileable`] when the domain is not periodic (or
    /// the compilation is not tiling).
    pub fn periodic_extent(&self, p: usize) -> Result<DVec2, BuildError> {
        self.extent(p).ok_or_else(|| {
            BuildError::NotTileable(
                "its domain is not periodic (a rotation, matrix or non-periodic warp feeds it)"
                    .into(),
            )
        })
    }
    /// Whether this compilation is for `--tileable`.
    #[must_use]
    pub fn tiling(&self) -> bool {
        self.opts.tile.is_some()
    }

    /// The lattice period for a sampling node reading domain `p` at constant
    /// frequency `freq` under `--tileable` (`Period::NONE` otherwise).
    ///
    /// # Errors
    /// When the domain is not periodic, the frequency varies, or
    /// `frequency * extent` is not an integer.
    pub fn period2(&self, args: &Args, p: usize) -> Result<Period<2>, BuildError> {
        if !self.tiling() {
            return Ok(Period::NONE);
        }
        let ext = self.periodic_extent(p)?;
        let Some(f) = args.constant("frequency") else {
            return Err(BuildError::NotTileable(
                "its frequency varies in space, so it cannot be periodic".into(),
            ));
        };
        Ok(Period([whole_cells(f, ext.x)?, whole_cells(f, ext.y)?]))
    }

    /// Like [`Builder::period2`] for 3D lattices: z is periodic only in a
    /// tileable volume ([`Program::compile_volume`]), with the volume's
    /// depth as its extent; an image is the plane z = const.
    ///
    /// # Errors
    /// As [`Builder::period2`]; in a tileable volume also when the node's
    /// domain is not the volume's own coordinates (its z extent is then
    /// unknown).
    pub fn period3(&self, args: &Args, p: usize) -> Result<Period<3>, BuildError> {
        let p2 = self.period2(args, p)?;
        Ok(Period([p2.0[0], p2.0[1], self.period_z(args, p)?]))
    }

    /// The z period of a lattice node in a tileable volume (0 otherwise).
    ///
    /// # Errors
    /// As [`Builder::period3`].
    pub fn period_z(&self, args: &Args, p: usize) -> Result<u32, BuildError> {
        let (Some(depth), true) = (self.tile_depth, self.tiling()) else {
            return Ok(0);
        };
        if !self.base.values().any(|&b| b == p) {
            return Err(BuildError::NotTileable(
                "a tileable volume repeats in z only for nodes that read the volume's own coordinates (its domain is transformed)".into(),
            ));
        }
        let f = args.constant("frequency").ok_or_else(|| {
            BuildError::NotTileable(
                "its frequency varies in space, so it cannot be periodic".into(),
            )
        })?;
        whole_cells(f, depth)
    }

    /// Whether parameter `name` of the node being built is the bake's time
    /// (a reference to a `time` node), which a 4D node reads as the circle
    /// of a seamless loop ([`crate::time`]).
    #[must_use]
    pub fn reads_time(&self, args: &Args, name: &str) -> bool {
        let i = args.idx(name, |_| true);
        matches!(args.node.args.get(i), Some(Arg::Ref(t)) if self.graph.nodes[*t].spec.name == crate::time::NODE)
    }

    /// The folder relative paths are resolved against ([`Graph::base_dir`]).
    #[must_use]
    pub fn base_dir(&self) -> Option<&std::path::Path> {
        self.graph.base_dir.as_deref()
    }

    /// The value `make` computes for the node being built, computed once
    /// per compilation: a node is built once per evaluation variant (plain,
    /// analytic gradient, four finite-difference offsets), and expensive
    /// tables (reaction-diffusion runs, loaded images) must not be
    /// recomputed for each.
    ///
    /// # Errors
    /// What `make` returns (not cached, so every variant reports it; the
    /// duplicates are merged when reported).
    pub fn cached<T: Send + Sync + 'static, E: Into<BuildError>>(
        &mut self,
        make: impl FnOnce() -> Result<T, E>,
    ) -> Result<Arc<T>, BuildError> {
        if let Some(v) = self.cache.get(&(self.current, self.seed_shift)) {
            if let Ok(t) = Arc::clone(v).downcast::<T>() {
                return Ok(t);
            }
        }
        let t = Arc::new(make().map_err(Into::into)?);
        self.cache
            .insert((self.current, self.seed_shift), t.clone());
        Ok(t)
    }

    /// Fails under `--tileable` (for nodes that have no periodic form).
    ///
    /// # Errors
    /// Under `--tileable`.
    pub fn not_tileable(&self, why: &str) -> Result<(), BuildError> {
        if self.tiling() {
            Err(BuildError::NotTileable(format!(
                "this node cannot be periodic ({why})"
            )))
        } else {
            Ok(())
        }
    }

    /// The base coordinates of the current variant.
    fn coordinates(&mut self) -> usize {
        if let Some(&p) = self.base.get(&self.variant) {
            return p;
        }
        let off = match self.variant {
            Variant::Offset(k) => OFFSETS[k as usize],
            _ => DVec2::ZERO,
        };
        let p = self.points(self.opts.tile);
        self.push(BaseOp {
            out: p,
            off,
            z: self.graph.z,
        });
        self.base.insert(self.variant, p);
        p
    }

    fn node(&mut self, n: usize) -> Result<Slot, ()> {
        if let Some(&s) = self.memo.get(&(n, self.variant, self.seed_shift)) {
            return Ok(s);
        }
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            self.errors.push((
                n,
                ErrorKind::Build,
                BuildError::Invalid(format!("references nest deeper than {MAX_DEPTH} nodes")),
            ));
            self.depth -= 1;
            return Err(());
        }
        let r = self.node_inner(n);
        self.depth -= 1;
        let s = r?;
        self.memo.insert((n, self.variant, self.seed_shift), s);
        Ok(s)
    }

    fn node_inner(&mut self, n: usize) -> Result<Slot, ()> {
        let graph = self.graph;
        let node = &graph.nodes[n];
        let mut resolved = Vec::with_capacity(node.args.len());
        let mut failed = false;
        for (a, ps) in node.args.iter().zip(node.spec.params) {
            // Inputs a node compiles itself with gradients are not resolved here.
            if LAZY.contains(&(node.spec.name, ps.name)) {
                resolved.push(Resolved::Plain);
                continue;
            }
            let r = match a {
                Arg::Ref(t) => match self.node(*t) {
                    Ok(s) => Resolved::Slot(s),
                    Err(()) => {
                        failed = true;
                        Resolved::Plain
                    }
                },
                Arg::Coordinates => Resolved::Slot(Slot {
                    ty: ValueType::Points,
                    idx: self.coordinates(),
                }),
                Arg::Num(x) if matches!(ps.kind, crate::spec::ParamKind::Number { .. }) => {
                    Resolved::Slot(Slot {
                        ty: ValueType::Scalar,
                        idx: self.constant(*x as f32),
                    })
                }
                Arg::Color(c) => Resolved::Slot(Slot {
                    ty: ValueType::Color,
                    idx: self.constant_color(Vec3::from_array(*c)),
                }),
                _ => Resolved::Plain,
            };
            resolved.push(r);
        }
        if failed {
            return Err(());
        }
        let node_seed = node
            .spec
            .param("seed")
            .map_or(0, |(i, _)| match node.args[i] {
                Arg::Int(s) => s as u64,
                _ => 0,
            });
        let args = Args {
            node,
            resolved,
            seed: Seed(
                self.opts
                    .seed
                    .0
                    .wrapping_add(self.seed_shift)
                    .wrapping_add(node_seed),
            ),
        };
        let prev = self.current;
        self.current = n;
        let r = (node.spec.build)(self, &args);
        self.current = prev;
        match r {
            Ok(idx) => Ok(Slot {
                ty: node.spec.output,
                idx,
            }),
            Err(e) => {
                // A refusal located at a parameter (`.at(key)`) keeps its kind.
                let kind = match &e {
                    BuildError::NotTileable(_) => ErrorKind::NotTileable,
                    BuildError::At { source, .. }
                        if matches!(**source, BuildError::NotTileable(_)) =>
                    {
                        ErrorKind::NotTileable
                    }
                    _ => ErrorKind::Build,
                };
                self.errors.push((n, kind, e));
                Err(())
            }
        }
    }

    /// Compiles `n` with gradients: analytic when every op supports it,
    /// else central differences. Returns a scalar slot whose `sg` is filled.
    fn node_with_gradient(&mut self, n: usize) -> Result<(usize, bool), ()> {
        // Try the analytic variant, rolling back if any op is not analytic.
        let snap = (
            self.ops.len(),
            self.n_s,
            self.n_c,
            self.n_p,
            self.s_grad.len(),
            self.p_grad.len(),
            self.consts.len(),
            self.const_colors.len(),
            self.p_extent.len(),
            self.errors.len(),
        );
        let memo = self.memo.clone();
        let base = self.base.clone();
        let prev = self.variant;
        self.variant = Variant::Grad;
        let r = self.node(n);
        self.variant = prev;
        if let Ok(s) = r {
            if self.ops[snap.0..]
                .iter()
                .all(|(op, g)| !*g || op.analytic())
                && s.ty == ValueType::Scalar
            {
                return Ok((s.idx, true));
            }
        }
        self.ops.truncate(snap.0);
        self.n_s = snap.1;
        self.n_c = snap.2;
        self.n_p = snap.3;
        self.s_grad.truncate(snap.4);
        self.p_grad.truncate(snap.5);
        self.consts.truncate(snap.6);
        self.const_colors.truncate(snap.7);
        self.p_extent.truncate(snap.8);
        self.errors.truncate(snap.9);
        self.memo = memo;
        self.base = base;
        // Central differences over four shifted copies.
        let v = self.node(n)?;
        let mut sh = [0usize; 4];
        for (k, s) in sh.iter_mut().enumerate() {
            self.variant = Variant::Offset(k as u8);
            let r = self.node(n);
            self.variant = prev;
            *s = r?.idx;
        }
        self.variant = Variant::Grad;
        let out = self.scalar();
        self.variant = prev;
        self.ops.push((
            Box::new(FdOp {
                v: v.idx,
                sh,
                out,
                h: proctex::field::FD_STEP,
            }),
            true,
        ));
        Ok((out, false))
    }

    /// The slot of a scalar input with its gradient (`rows.sg[slot]`):
    /// analytic when the whole path supports it, else central differences.
    /// The flag tells which.
    ///
    /// # Errors
    /// When the input fails to build (reported against its node).
    pub fn gradient_of(&mut self, args: &Args, name: &str) -> Result<(usize, bool), BuildError> {
        let i = args.idx(name, |k| {
            matches!(
                k,
                ParamKind::Number { .. } | ParamKind::Input(ValueType::Scalar)
            )
        });
        match args.node.args.get(i) {
            Some(Arg::Ref(t)) => self
                .node_with_gradient(*t)
                .map_err(|()| BuildError::InputFailed),
            Some(Arg::Num(x)) => {
                let prev = self.variant;
                self.variant = Variant::Grad;
                let s = self.constant(*x as f32);
                self.variant = prev;
                Ok((s, true))
            }
            _ => Err(BuildError::Invalid(format!(
                "internal: `{name}` is not a scalar input"
            ))),
        }
    }
}

impl<'g> Builder<'g> {
    /// An empty builder for `graph`: `depth` is the input nesting it starts
    /// at, `seed_shift` the `seed_offset` shift in force, `tile_depth` the z
    /// extent that must tile.
    fn new(
        graph: &'g Graph,
        opts: Options,
        depth: usize,
        seed_shift: u64,
        tile_depth: Option<f64>,
    ) -> Self {
        Builder {
            graph,
            opts,
            ops: Vec::new(),
            n_s: 0,
            n_c: 0,
            n_p: 0,
            s_grad: Vec::new(),
            p_grad: Vec::new(),
            consts: Vec::new(),
            const_colors: Vec::new(),
            memo: HashMap::new(),
            base: HashMap::new(),
            variant: Variant::Plain,
            depth,
            p_extent: Vec::new(),
            errors: Vec::new(),
            current: usize::MAX,
            cache: HashMap::new(),
            seed_shift,
            tile_depth,
            fields: HashMap::new(),
        }
    }

    /// The program of the ops built so far, with `output` as its result.
    fn into_program(self, output: Slot, output_name: String, data: bool) -> Program {
        Program {
            ops: self.ops,
            n_s: self.n_s,
            n_c: self.n_c,
            n_p: self.n_p,
            s_grad: self.s_grad,
            p_grad: self.p_grad,
            consts: self.consts,
            const_colors: self.const_colors,
            outputs: vec![ProgramOutput {
                name: output_name.clone(),
                slot: output,
                data,
            }],
            output,
            output_name,
            scale: self.graph.scale,
            data,
            id: NEXT_PROGRAM_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
        }
    }
}

impl Builder<'_> {
    /// A program of its own for input `name` of the node being built (None
    /// when the input is absent), for ops that evaluate it at points they
    /// compute (`cellular`'s lookup at feature points). It is compiled
    /// without `--tileable`: the caller makes its points periodic.
    ///
    /// # Errors
    /// When the input fails to build (its problems are reported against
    /// its own nodes).
    pub fn input_program(
        &mut self,
        args: &Args,
        name: &str,
    ) -> Result<Option<Program>, BuildError> {
        let i = args.idx(name, |k| matches!(k, ParamKind::Input(_)));
        let Some(Arg::Ref(t)) = args.node.args.get(i) else {
            return Ok(None);
        };
        let graph = self.graph;
        let mut b = Builder::new(
            graph,
            Options {
                tile: None,
                ..self.opts
            },
            self.depth,
            self.seed_shift,
            None,
        );
        let r = b.node(*t);
        if r.is_err() || !b.errors.is_empty() {
            self.errors.append(&mut b.errors);
            return Err(BuildError::InputFailed);
        }
        let slot = r.unwrap_or(Slot {
            ty: ValueType::Scalar,
            idx: 0,
        });
        Ok(Some(b.into_program(
            slot,
            graph.nodes[*t].name.clone(),
            false,
        )))
    }

    /// A program of its own for scalar input `name` of the node being
    /// built, for ops that evaluate it at offset points (the derived maps
    /// of `nodes/derived.rs`). Unlike [`Builder::input_program`] it keeps
    /// the compilation's options, `--tileable` included, so the offset
    /// samples come from the periodic input; it shares this compilation's
    /// table cache and is built once per compilation (every evaluation
    /// variant of the node gets the same program). With `gradient`, the
    /// program's output is the colour `(dh/dx, dh/dy, 0)`, analytic where
    /// the input supports it, else central differences (as
    /// [`Builder::gradient_of`]). None when the input is absent.
    ///
    /// # Errors
    /// When the input fails to build (its problems are reported against
    /// its own nodes).
    pub fn input_field(
        &mut self,
        args: &Args,
        name: &str,
        gradient: bool,
    ) -> Result<Option<Arc<Program>>, BuildError> {
        let i = args.idx(name, |k| matches!(k, ParamKind::Input(_)));
        let Some(Arg::Ref(t)) = args.node.args.get(i) else {
            return Ok(None);
        };
        let key = (*t, gradient, self.seed_shift);
        if let Some(p) = self.fields.get(&key) {
            return Ok(Some(Arc::clone(p)));
        }
        let graph = self.graph;
        let mut b = Builder::new(
            graph,
            self.opts,
            self.depth,
            self.seed_shift,
            self.tile_depth,
        );
        b.cache = std::mem::take(&mut self.cache);
        b.fields = std::mem::take(&mut self.fields);
        let slot = if gradient {
            b.node_with_gradient(*t).map(|(h, _)| {
                let out = b.color();
                b.push(GradientRgb { h, out });
                Slot {
                    ty: ValueType::Color,
                    idx: out,
                }
            })
        } else {
            b.node(*t)
        };
        self.cache = std::mem::take(&mut b.cache);
        self.fields = std::mem::take(&mut b.fields);
        if slot.is_err() || !b.errors.is_empty() {
            self.errors.append(&mut b.errors);
            return Err(BuildError::InputFailed);
        }
        let slot = slot.unwrap_or(Slot {
            ty: ValueType::Scalar,
            idx: 0,
        });
        let p = Arc::new(b.into_program(slot, graph.nodes[*t].name.clone(), false));
        self.fields.insert(key, Arc::clone(&p));
        Ok(Some(p))
    }

    /// The slot of scalar input `name` built with every seed in its
    /// subgraph shifted by `offset` (the `seed_offset` node): the input is
    /// compiled again for each shift, so the same node inside and outside
    /// the shifted subgraph gives two fields.
    ///
    /// # Errors
    /// When the input fails to build (reported against its node).
    pub fn input_reseeded(
        &mut self,
        args: &Args,
        name: &str,
        offset: u64,
    ) -> Result<usize, BuildError> {
        let i = args.idx(name, |k| {
            matches!(
                k,
                ParamKind::Number { .. } | ParamKind::Input(ValueType::Scalar)
            )
        });
        match args.node.args.get(i) {
            Some(Arg::Ref(t)) => {
                let prev = self.seed_shift;
                self.seed_shift = prev.wrapping_add(offset);
                let r = self.node(*t);
                self.seed_shift = prev;
                r.map(|s| s.idx).map_err(|()| BuildError::InputFailed)
            }
            Some(Arg::Num(x)) => Ok(self.constant(*x as f32)),
            _ => Err(BuildError::Invalid(format!(
                "internal: `{name}` is not a scalar input"
            ))),
        }
    }
}

/// `f * e` lattice cells as a whole number (the period of a lattice node at
/// frequency `f` over a tile extent `e`).
fn whole_cells(f: f64, e: f64) -> Result<u32, BuildError> {
    let cells = f * e;
    let r = cells.round();
    if (cells - r).abs() > 1e-6 * r.max(1.0) || !(1.0..=f64::from(u32::MAX)).contains(&r) {
        return Err(BuildError::NotTileable(format!(
            "frequency {f} x domain extent {e} = {cells} lattice cells is not a whole number; choose a frequency that makes it one"
        )));
    }
    Ok(r as u32)
}

struct BaseOp {
    out: usize,
    off: DVec2,
    z: f64,
}

impl Op for BaseOp {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_p(self.out);
        if r.base.is_empty() {
            // With `shift` zero these are `(x0 + i dx) + off.x` and `y +
            // off.y` bit for bit (adding 0.0 only turns -0.0 into 0.0).
            let y = (r.y + r.shift.y) + self.off.y;
            let z = r.z.unwrap_or(self.z);
            for (i, p) in o.iter_mut().enumerate() {
                let x = (r.x0 + i as f64 * r.dx) + r.shift.x;
                *p = DVec3::new(x + self.off.x, y, z);
            }
        } else {
            // The one-sample row at `q` (`x0 = q.x`, `dx = 0`), point by
            // point: `(q.x + 0 * 0) + off.x`, bit for bit.
            let solid = r.z.is_some();
            for (p, q) in o.iter_mut().zip(&r.base) {
                let z = if solid { q.z } else { self.z };
                *p = DVec3::new((q.x + 0.0) + self.off.x, q.y + self.off.y, z);
            }
        }
        r.p[self.out] = o;
    }
    fn run_grad(&self, r: &mut Rows) {
        self.run(r);
        for j in &mut r.pj[self.out] {
            *j = [DVec3::X, DVec3::Y];
        }
    }
    fn analytic(&self) -> bool {
        true
    }
}

struct FdOp {
    v: usize,
    sh: [usize; 4],
    out: usize,
    h: f64,
}

impl Op for FdOp {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_s(self.out);
        o.copy_from_slice(&r.s[self.v]);
        r.s[self.out] = o;
        let mut g = r.take_sg(self.out);
        let inv = (0.5 / self.h) as f32;
        let [xp, xm, yp, ym] = self.sh.map(|k| &r.s[k]);
        for (i, gi) in g.iter_mut().enumerate() {
            *gi = Vec2::new((xp[i] - xm[i]) * inv, (yp[i] - ym[i]) * inv);
        }
        r.sg[self.out] = g;
    }
    fn run_grad(&self, r: &mut Rows) {
        self.run(r);
    }
    fn analytic(&self) -> bool {
        true
    }
}

/// `(dh/dx, dh/dy, 0)` of a scalar slot with gradients, as a colour (the
/// output of a gradient [`Builder::input_field`]).
struct GradientRgb {
    h: usize,
    out: usize,
}

impl Op for GradientRgb {
    fn run(&self, r: &mut Rows) {
        let mut o = r.take_c(self.out);
        for (v, g) in o.iter_mut().zip(&r.sg[self.h]) {
            *v = Vec3::new(g.x, g.y, 0.0);
        }
        r.c[self.out] = o;
    }
}

/// A compiled graph: evaluates rows of outputs.
pub struct Program {
    ops: Vec<(Box<dyn Op>, bool)>,
    n_s: usize,
    n_c: usize,
    n_p: usize,
    s_grad: Vec<usize>,
    p_grad: Vec<usize>,
    consts: Vec<(usize, f32)>,
    const_colors: Vec<(usize, Vec3)>,
    /// The output's slot (the first of [`Program::outputs`]).
    pub output: Slot,
    /// The output's name.
    pub output_name: String,
    /// Domain extent shown by the image height.
    pub scale: f64,
    data: bool,
    /// Every output this program computes, the first being `output`
    /// (several for [`Program::compile_set`]).
    outputs: Vec<ProgramOutput>,
    /// Unique per compilation: keys this program's one-sample scratch in
    /// the per-thread cache of [`Program::with_point_scratch`].
    id: u64,
}

/// Source of [`Program`] ids (never reused, so a cached scratch can never
/// be handed to another program).
static NEXT_PROGRAM_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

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
    fn sample_points_grad(&self, points: &[DVec2], out: &mut [proctex::Grad2]) {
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
    fn sample_points_grad(&self, points: &[DVec3], out: &mut [proctex::Grad3]) {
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
