//! [`Builder`]: compiles nodes into ops over slots (memoised per node,
//! variant and seed shift), with the plain, gradient and finite-difference
//! variants.

use super::args::{Args, Resolved};
use super::ops::{BaseOp, FdOp, GradientRgb};
use super::program::{Program, ProgramOutput, NEXT_PROGRAM_ID};
use super::{Op, Options, Slot};
use crate::error::BuildError;
use crate::error::ErrorKind;
use crate::parse::{Arg, Graph};
use crate::spec::{ParamKind, ValueType};
use glam::{DVec2, Vec3};
use proctex::{Period, Seed};
use std::collections::HashMap;
use std::sync::Arc;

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
    pub(super) errors: Vec<(usize, ErrorKind, BuildError)>,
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

    pub(super) fn node(&mut self, n: usize) -> Result<Slot, ()> {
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
    pub(super) fn new(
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
    pub(super) fn into_program(self, output: Slot, output_name: String, data: bool) -> Program {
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
