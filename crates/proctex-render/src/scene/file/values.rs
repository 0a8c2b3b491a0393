//! Plain values: numbers, vectors, colours and the background.

use super::ctx::{Ctx, Res};
use crate::scene::Background;
use glam::{DVec3, Vec3};
use toml::Spanned;

pub(super) fn as_f64(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

pub(super) fn as_vec(v: &toml::Value, n: usize) -> Option<Vec<f64>> {
    let a = v.as_array()?;
    (a.len() == n).then(|| a.iter().map(as_f64).collect::<Option<Vec<_>>>())?
}

pub(super) fn as_vec3(v: &toml::Value) -> Option<DVec3> {
    as_vec(v, 3).map(|a| DVec3::new(a[0], a[1], a[2]))
}

/// A number or a 3-vector.
pub(super) fn as_scale3(v: &toml::Value) -> Option<DVec3> {
    as_f64(v).map(DVec3::splat).or_else(|| as_vec3(v))
}

impl Ctx<'_> {
    pub(super) fn color(&self, v: &Spanned<toml::Value>) -> Res<Vec3> {
        let c = as_f64(v.get_ref())
            .map(DVec3::splat)
            .or_else(|| as_vec3(v.get_ref()))
            .ok_or_else(|| self.err(v.span(), "expected a number or [r, g, b]", None))?
            .as_vec3();
        crate::light::check_color("colour", c).map_err(|e| self.at(v.span(), e))?;
        Ok(c)
    }

    pub(super) fn background(&self, v: &Spanned<toml::Value>) -> Res<Background> {
        if let Some(t) = v.get_ref().as_table() {
            self.check_keys(v.span(), t, &["top", "bottom"])?;
            let get = |k: &str| -> Res<Vec3> {
                let x = t
                    .get(k)
                    .ok_or_else(|| self.err(v.span(), format!("background needs `{k}`"), None))?;
                self.color(&Spanned::new(v.span(), x.clone()))
            };
            Ok(Background {
                top: get("top")?,
                bottom: get("bottom")?,
            })
        } else {
            let c = self.color(v)?;
            Ok(Background { top: c, bottom: c })
        }
    }
}
