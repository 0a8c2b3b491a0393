//! Textures by name or description, as scene files and preset scenes refer
//! to them.
//!
//! 2D names: the renderer's own (`uv-grid`, `checker` (box-filtered over the
//! footprint), `checker-unfiltered`) and every `proctex list` preset. Solid
//! (3D) names ([`solid_names`]): the renderer's own filtered 3D fractals
//! (`turbulence`, `fbm`, which drop octaves finer than the footprint) and 3D
//! clouds, then every preset with a description file, evaluated at 3D points
//! ([`proctex_presets::Preset::instantiate_solid`]), so `wood` and `marble`
//! take the same path as 2D presets. Unknown names fail with the closest
//! existing name.
//!
//! Descriptions (a texture TOML file, or a graph embedded in a scene) become
//! textures through [`graph_2d`] and [`graph_3d`]: the compiled
//! [`proctex_graph::Program`] as a 2D field, or as a solid
//! ([`proctex_graph::Solid`]).

use super::{
    ColorTex2, ColorTex3, FilteredChecker, Luminance, PointSampled, ScalarTex2, ScalarTex3, UvGrid,
};

use glam::{DVec2, Vec3};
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

/// Why a texture name did not resolve.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LookupError {
    /// No texture has this name.
    #[error("{message}")]
    Unknown {
        /// What went wrong (naming the available textures where useful).
        message: String,
        /// The closest known name.
        suggestion: Option<String>,
    },
    /// The preset exists but does not build.
    #[error(transparent)]
    Build(#[from] proctex_presets::PresetError),
}

impl LookupError {
    /// The closest known name, for an unknown one.
    #[must_use]
    pub fn suggestion(&self) -> Option<&str> {
        match self {
            LookupError::Unknown { suggestion, .. } => suggestion.as_deref(),
            LookupError::Build(_) => None,
        }
    }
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

/// Every solid texture name: the renderer's own, then the presets that
/// have a description file.
#[must_use]
pub fn solid_names() -> Vec<&'static str> {
    let own = super::solids::NAMES;
    let mut v = own.to_vec();
    v.extend(
        proctex_presets::all()
            .iter()
            .map(|p| p.name)
            .filter(|n| proctex_presets::source(n).is_some() && !own.contains(n)),
    );
    v
}

/// The outputs a description texture shows: `output` (or the default
/// output, `color` if present, else the first) as colour; as scalar the
/// same output when `output` is given, else the first scalar output, else
/// the colour's luminance.
fn graph_outputs<'g>(
    graph: &'g proctex_graph::Graph,
    output: Option<&'g str>,
) -> (Option<&'g str>, Option<&'g str>) {
    let scalar = output.or_else(|| {
        graph
            .outputs
            .iter()
            .find(|o| o.ty == proctex_graph::ValueType::Scalar)
            .map(|o| o.name.as_str())
    });
    (output, scalar)
}

fn compile(
    graph: &proctex_graph::Graph,
    output: Option<&str>,
    seed: Seed,
) -> Result<proctex_graph::Program, proctex_graph::GraphError> {
    let opts = proctex_graph::Options { seed, tile: None };
    proctex_graph::Program::compile(graph, output, opts)
}

/// A checked description as a 2D texture (see the module docs for which
/// outputs it shows), sampled at the footprint's centre.
///
/// # Errors
/// The graph's [`proctex_graph::GraphError`] (unknown `output`, a node
/// whose parameters the library rejects), with locations in the graph's
/// file.
pub fn graph_2d(
    graph: &proctex_graph::Graph,
    output: Option<&str>,
    seed: Seed,
) -> Result<Tex2, proctex_graph::GraphError> {
    let (c, s) = graph_outputs(graph, output);
    let color = Arc::new(PointSampled(compile(graph, c, seed)?));
    let scalar: Arc<dyn ScalarTex2> = match s {
        Some(s) => Arc::new(PointSampled(compile(graph, Some(s), seed)?)),
        None => Arc::new(Luminance(ArcColor(color.clone()))),
    };
    Ok(Tex2 { color, scalar })
}

/// A checked description as a solid texture: its nodes see the 3D point
/// (see [`proctex_graph::Solid`]); outputs as [`graph_2d`].
///
/// # Errors
/// As [`graph_2d`].
pub fn graph_3d(
    graph: &proctex_graph::Graph,
    output: Option<&str>,
    seed: Seed,
) -> Result<Tex3, proctex_graph::GraphError> {
    let (c, s) = graph_outputs(graph, output);
    let color = Arc::new(PointSampled(proctex_graph::Solid(compile(graph, c, seed)?)));
    let scalar: Arc<dyn ScalarTex3> = match s {
        Some(s) => Arc::new(PointSampled(proctex_graph::Solid(compile(
            graph,
            Some(s),
            seed,
        )?))),
        None => Arc::new(super::solids::LuminanceSolid(color.clone())),
    };
    Ok(Tex3 { color, scalar })
}

fn checker(filtered: bool) -> Tex2 {
    let c = FilteredChecker::new(Vec3::splat(0.8), Vec3::splat(0.05), filtered);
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
        LookupError::Unknown {
            message: format!("unknown texture '{name}'"),
            suggestion: proctex_presets::closest(name, &names).map(str::to_owned),
        }
    })?;
    let built = preset.instantiate(&proctex_presets::BuildCtx { seed })?;
    let color: Arc<PointSampled<Box<dyn proctex::ColorField<DVec2>>>> =
        Arc::new(PointSampled(built.color));
    let scalar: Arc<dyn ScalarTex2> = match built.scalar {
        Some(s) => Arc::new(PointSampled(s)),
        None => Arc::new(Luminance(ArcColor(color.clone()))),
    };
    Ok(Tex2 { color, scalar })
}

/// A solid texture by name, built with `seed`: the renderer's own solids
/// first, then presets with a description file.
///
/// # Errors
/// [`LookupError`] for an unknown name, a preset with no solid form, or one
/// that fails to build.
pub fn lookup_3d(name: &str, seed: Seed) -> Result<Tex3, LookupError> {
    if let Some(t) = super::solids::build(name, seed) {
        return Ok(t);
    }
    let names = solid_names();
    let preset = proctex_presets::find(name).map_err(|_| LookupError::Unknown {
        message: format!(
            "unknown solid texture '{name}'; available: {}",
            names.join(", ")
        ),
        suggestion: proctex_presets::closest(name, &names).map(str::to_owned),
    })?;
    let built = preset.instantiate_solid(&proctex_presets::BuildCtx { seed })?;
    let color = Arc::new(PointSampled(built.color));
    let scalar: Arc<dyn ScalarTex3> = match built.scalar {
        Some(s) => Arc::new(PointSampled(s)),
        None => Arc::new(super::solids::LuminanceSolid(color.clone())),
    };
    Ok(Tex3 { color, scalar })
}

struct ArcColor<T: ?Sized>(Arc<T>);

impl<T: ColorTex2 + ?Sized> ColorTex2 for ArcColor<T> {
    fn color(&self, tc: &super::TexCoord2) -> Vec3 {
        self.0.color(tc)
    }
    fn color_batch(&self, tcs: &[super::TexCoord2], out: &mut [Vec3]) {
        self.0.color_batch(tcs, out);
    }
}

#[cfg(test)]
mod tests {
    use super::super::{TexCoord2, TexCoord3};
    use super::*;
    use glam::{DVec2, DVec3};

    #[test]
    fn names_resolve_and_misspellings_suggest() {
        assert!(lookup_2d("uv-grid", Seed(0)).is_ok());
        assert!(lookup_2d("checker", Seed(0)).is_ok());
        let e = lookup_2d("uv-gird", Seed(0)).err().unwrap();
        assert_eq!(e.suggestion(), Some("uv-grid"));
        assert!(lookup_3d("no-such-solid", Seed(0)).is_err());
        let e = lookup_3d("marbel", Seed(0)).err().unwrap();
        assert_eq!(e.suggestion(), Some("marble"));
    }

    #[test]
    fn wood_and_marble_solids_are_the_core_solids() {
        use proctex::ColorField;
        for (name, core) in [
            (
                "wood",
                Box::new(proctex::solid::wood::Wood::classic(Seed(5)))
                    as Box<dyn ColorField<DVec3>>,
            ),
            (
                "marble",
                Box::new(proctex::solid::marble::Marble::classic(Seed(5))),
            ),
        ] {
            let t = lookup_3d(name, Seed(5)).unwrap();
            for p in [DVec3::new(0.2, -0.7, 1.3), DVec3::new(-2.0, 0.5, 0.25)] {
                let tc = TexCoord3 {
                    p,
                    ..TexCoord3::default()
                };
                assert_eq!(t.color.color(&tc), core.color(p), "{name} at {p}");
            }
        }
    }

    const RINGS: &str = r#"
version = 1
[output]
color = "shade"
height = "d"
[nodes.d]
type = "axis_distance"
point = [0, 0, 0]
direction = [0, 0, 1]
[nodes.shade]
type = "grey"
input = "d"
scale = 1.0
offset = 0.0
"#;

    #[test]
    fn descriptions_as_2d_and_solid_textures() {
        let g = proctex_graph::Graph::parse("rings.toml", RINGS, &[]).unwrap();
        // 2D: the image plane z = 0, distance from the z axis.
        let t = graph_2d(&g, None, Seed(0)).unwrap();
        let tc = TexCoord2 {
            st: DVec2::new(3.0, 4.0),
            ..TexCoord2::default()
        };
        assert!((t.scalar.value(&tc) - 5.0).abs() < 1e-5);
        assert!((t.color.color(&tc) - Vec3::splat(5.0)).abs().max_element() < 1e-5);
        // Solid: distance from the z axis at a 3D point (z does not matter
        // for this axis; x and y do).
        let s = graph_3d(&g, Some("height"), Seed(0)).unwrap();
        let p = TexCoord3 {
            p: DVec3::new(0.6, 0.8, 7.0),
            ..TexCoord3::default()
        };
        assert!((s.scalar.value(&p) - 1.0).abs() < 1e-5);
        let e = graph_2d(&g, Some("heigth"), Seed(0)).err().unwrap();
        assert!(e.plain().contains("heigth"), "{}", e.plain());
    }
}
