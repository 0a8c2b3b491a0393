//! [`Args`]: the arguments of the node being built, as its build function
//! reads them (slots of inputs, constants, the node's seed).

use super::Slot;
use crate::error::BuildError;
use crate::parse::{Arg, Node};
use crate::spec::ParamKind;
use glam::{DVec3, Vec3};
use proctex::Seed;

/// A resolved argument, as build functions see it.
#[derive(Clone, Debug)]
pub(super) enum Resolved {
    Slot(Slot),
    Plain,
}

/// The arguments of the node being built.
pub struct Args<'a> {
    pub(super) node: &'a Node,
    pub(super) resolved: Vec<Resolved>,
    /// Per-node seed (bake seed derived with the node's `seed`).
    pub(super) seed: Seed,
}

impl Args<'_> {
    /// The index of parameter `name`, asserting that the node type declares
    /// it with a kind `ok` accepts: a build function reading an undeclared
    /// parameter, or reading one as the wrong kind (a vec3 as a colour), is
    /// a bug, and fails loudly in every test that builds the node instead
    /// of silently reading a default.
    pub(super) fn idx(&self, name: &str, ok: impl Fn(&ParamKind) -> bool) -> usize {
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
