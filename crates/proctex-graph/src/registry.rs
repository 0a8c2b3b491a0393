//! The node registry: every node type's [`NodeSpec`], in reference order.

use crate::nodes;
use crate::spec::NodeSpec;
use std::sync::LazyLock;

static ALL: LazyLock<Vec<&'static NodeSpec>> = LazyLock::new(|| {
    let mut v: Vec<&'static NodeSpec> = Vec::new();
    for group in nodes::GROUPS {
        v.extend(group.iter());
    }
    v
});

/// Every node type, grouped by category.
#[must_use]
pub fn all() -> &'static [&'static NodeSpec] {
    &ALL
}

/// The node type called `name`.
#[must_use]
pub fn find(name: &str) -> Option<&'static NodeSpec> {
    all().iter().copied().find(|s| s.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::{DefaultValue, ParamKind};

    #[test]
    fn names_unique_and_specs_consistent() {
        let mut names: Vec<&str> = all().iter().map(|s| s.name).collect();
        let n = names.len();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), n, "duplicate node type names");
        for s in all() {
            assert!(!s.summary.is_empty(), "{}", s.name);
            let mut keys: Vec<&str> = s.params.iter().map(|p| p.name).collect();
            let k = keys.len();
            keys.sort_unstable();
            keys.dedup();
            assert_eq!(keys.len(), k, "{}: duplicate keys", s.name);
            for p in s.params {
                assert_ne!(p.name, "type", "{}", s.name);
                assert!(!p.doc.is_empty(), "{}.{}", s.name, p.name);
                // Defaults lie inside the documented range.
                match (p.kind, p.default) {
                    (ParamKind::Number { range, .. }, DefaultValue::Num(x)) => {
                        assert!(range.contains(x), "{}.{}", s.name, p.name)
                    }
                    (ParamKind::Int { min, max }, DefaultValue::Int(x)) => {
                        assert!(x >= min && x <= max, "{}.{}", s.name, p.name)
                    }
                    (ParamKind::Choice(o), DefaultValue::Text(t)) => {
                        assert!(o.contains(&t), "{}.{}", s.name, p.name)
                    }
                    _ => {}
                }
            }
        }
    }
}
