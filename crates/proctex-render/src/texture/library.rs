//! Textures by name, as scene files and preset scenes refer to them.
//!
//! 2D names: the renderer's own (`uv-grid`, `checker` (box-filtered over the
//! footprint), `checker-unfiltered`) and every `proctex list` preset. Solid
//! (3D) names: [`solid_names`]. Unknown names fail with the closest
//! existing name.

use super::{
    ColorTex2, ColorTex3, FilteredChecker, Luminance, PointSampled, ScalarTex2, ScalarTex3, UvGrid,
};
use glam::Vec3;
use proctex::Seed;
use std::sync::Arc;

/// A 2D texture as both colour and scalar.
#[derive(Clone)]
pub struct Tex2 {
    /// The colour output.
    pub color: Arc<dyn ColorTex2>,
    /// The scalar output (the preset's scalar field, else luminance).
    pub scalar: Arc<dyn ScalarTex2>,
}

/// A solid texture as both colour and scalar.
#[derive(Clone)]
pub struct Tex3 {
    /// The colour output.
    pub color: Arc<dyn ColorTex3>,
    /// The scalar output.
    pub scalar: Arc<dyn ScalarTex3>,
}

/// Why a name did not resolve: the message, with a suggestion if one is
/// close.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LookupError {
    /// What went wrong.
    pub message: String,
    /// The closest known name.
    pub suggestion: Option<String>,
}

const OWN_2D: [&str; 3] = ["uv-grid", "checker", "checker-unfiltered"];

/// Every 2D texture name.
#[must_use]
pub fn names_2d() -> Vec<&'static str> {
    let mut v: Vec<&'static str> = OWN_2D.to_vec();
    v.extend(
        proctex_presets::all()
            .iter()
            .map(|p| p.name)
            .filter(|n| !OWN_2D.contains(n)),
    );
    v
}

/// Every solid texture name.
#[must_use]
pub fn solid_names() -> Vec<&'static str> {
    super::solids::NAMES.to_vec()
}

fn checker(filtered: bool) -> Tex2 {
    let c = FilteredChecker {
        a: Vec3::splat(0.8),
        b: Vec3::splat(0.05),
        filtered,
    };
    Tex2 {
        color: Arc::new(c),
        scalar: Arc::new(c),
    }
}

/// A 2D texture by name, built with `seed`.
///
/// # Errors
/// [`LookupError`] for an unknown name or a preset that fails to build.
pub fn lookup_2d(name: &str, seed: Seed) -> Result<Tex2, LookupError> {
    match name {
        "uv-grid" => {
            return Ok(Tex2 {
                color: Arc::new(PointSampled(UvGrid)),
                scalar: Arc::new(Luminance(PointSampled(UvGrid))),
            })
        }
        "checker" => return Ok(checker(true)),
        "checker-unfiltered" => return Ok(checker(false)),
        _ => {}
    }
    let preset = proctex_presets::find(name).map_err(|_| {
        let names = names_2d();
        LookupError {
            message: format!("unknown texture '{name}'"),
            suggestion: proctex_presets::closest(name, &names).map(str::to_owned),
        }
    })?;
    let built = preset
        .instantiate(&proctex_presets::BuildCtx { seed })
        .map_err(|e| LookupError {
            message: e.to_string(),
            suggestion: None,
        })?;
    let color: Arc<PointSampled<Box<dyn proctex::ColorField2>>> =
        Arc::new(PointSampled(built.color));
    let scalar: Arc<dyn ScalarTex2> = match built.scalar {
        Some(s) => Arc::new(PointSampled(s)),
        None => Arc::new(Luminance(ArcColor(color.clone()))),
    };
    Ok(Tex2 { color, scalar })
}

/// A solid texture by name, built with `seed`.
///
/// # Errors
/// [`LookupError`] for an unknown name.
pub fn lookup_3d(name: &str, seed: Seed) -> Result<Tex3, LookupError> {
    super::solids::build(name, seed).ok_or_else(|| {
        let names = solid_names();
        LookupError {
            message: if names.is_empty() {
                format!("unknown solid texture '{name}' (no solid textures are available yet)")
            } else {
                format!(
                    "unknown solid texture '{name}'; available: {}",
                    names.join(", ")
                )
            },
            suggestion: proctex_presets::closest(name, &names).map(str::to_owned),
        }
    })
}

struct ArcColor<T: ?Sized>(Arc<T>);

impl<T: ColorTex2 + ?Sized> ColorTex2 for ArcColor<T> {
    fn color(&self, tc: &super::TexCoord2) -> Vec3 {
        self.0.color(tc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_resolve_and_misspellings_suggest() {
        assert!(lookup_2d("uv-grid", Seed(0)).is_ok());
        assert!(lookup_2d("checker", Seed(0)).is_ok());
        let e = lookup_2d("uv-gird", Seed(0)).err().unwrap();
        assert_eq!(e.suggestion.as_deref(), Some("uv-grid"));
        assert!(lookup_3d("no-such-solid", Seed(0)).is_err());
    }
}
