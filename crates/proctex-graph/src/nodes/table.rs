//! Table-texture nodes (lecture 4.1, 5, and 4 "mixed methods"): a table of
//! texels computed or loaded once when the graph is compiled, then sampled
//! at the node's `domain` with a filter and a wrap mode
//! ([`proctex::table::TableTexture`]).
//!
//! - `image`: an image file (PNG, JPEG, OpenEXR), path relative to the
//!   description file's folder;
//! - `random_table`: a seeded table of random colours (the table-* presets'
//!   demonstration table);
//! - `gray_scott`, `turing` (`nodes/reaction.rs`) sample their
//!   reaction-diffusion runs through [`sample`] too.
//!
//! Every table covers the domain square `[0, 1)^2` once (texel `i` covers
//! `[i / n, (i + 1) / n)`; `v = 0` is the image's top row, since baked
//! images have y down); use a `scale` domain node to change that. Under
//! `--tileable` a table with `repeat` wrap is periodic with period 1, so the
//! image must show whole tiles (the domain extent a whole number on each
//! axis); any other wrap makes `--tileable` fail naming the node.

use super::field::Sample2;
use crate::compile::{Args, Builder, Op, Rows};
use crate::error::BuildError;
use crate::spec::{p, DefaultValue, NodeSpec, ParamKind, ParamSpec, Tiling, ValueType};
use glam::{DVec2, Vec4};
use proctex::color::srgb_to_linear;
use proctex::hash::{hash3, to_unit};
use proctex::table::texture::expand_rgba;
use proctex::table::{ColorSpace, Filter, TableTexture, Texture, Wrap, WrapMode};
use proctex::Seed;
use std::path::Path;
use std::sync::{Arc, Mutex, PoisonError, Weak};

/// The filter names (as [`proctex::table::FILTER_NAMES`]).
pub const FILTERS: &[&str] = &[
    "nearest",
    "bilinear",
    "bicubic",
    "bspline",
    "bspline-approx",
];
/// The wrap names (as [`proctex::table::WRAP_NAMES`]).
pub const WRAPS: &[&str] = &["repeat", "clamp", "mirror", "border"];

pub(super) const fn filter(default: &'static str) -> ParamSpec {
    p::choice(
        "filter",
        FILTERS,
        default,
        "interpolation: nearest (blocky), bilinear (C0), bicubic (Keys a = -0.5, C1), bspline (interpolating cubic B-spline, C2), bspline-approx (B-spline on raw texels, C2, smoothing)",
    )
}

pub(super) const WRAP: ParamSpec = p::choice(
    "wrap",
    WRAPS,
    "repeat",
    "outside [0, 1): repeat (tiles; the only one allowed under --tileable), clamp (edge texel), mirror (period 2), border (the `border` colour)",
);

pub(super) const BORDER: ParamSpec = p::color(
    "border",
    [0.0, 0.0, 0.0],
    "what wrap = \"border\" reads outside the table (linear RGB)",
);

fn parse_filter(a: &Args) -> Filter {
    a.text("filter").parse().unwrap_or(Filter::Bilinear)
}

fn wrap_mode(a: &Args) -> WrapMode {
    let w: Wrap = a.text("wrap").parse().unwrap_or_default();
    let b = a.color_const("border").unwrap_or(glam::Vec3::ZERO);
    WrapMode::uniform(w).with_border(b.extend(1.0))
}

/// Under `--tileable`: the table must repeat and the domain show whole
/// tiles of side 1.
fn check_tiles(b: &Builder, a: &Args, wrap: WrapMode) -> Result<(), BuildError> {
    if !b.tiling() {
        return Ok(());
    }
    if wrap.u != Wrap::Repeat {
        return Err(BuildError::NotTileable(format!(
            "wrap = \"{}\" is not periodic; use wrap = \"repeat\" or bake without --tileable",
            wrap.u
        )));
    }
    let Some(ext) = b.extent(a.slot("domain")?) else {
        return Err(BuildError::NotTileable("its domain is not periodic (a rotation, matrix, mapping or non-periodic warp feeds it)".into()));
    };
    for e in [ext.x, ext.y] {
        let r = e.round();
        if (e - r).abs() > 1e-6 * r.max(1.0) || r < 1.0 {
            return Err(BuildError::NotTileable(format!(
                "domain extent {e} is not a whole number of table tiles (the table has period 1); scale the domain so it is"
            )));
        }
    }
    Ok(())
}

/// Samples the table `make` computes (once per compilation, see
/// [`Builder::cached`]) with the node's filter and wrap: as a colour, or for
/// `scalar` its first channel. With a `share` key (the full parameters of an
/// expensive run) the sampled table is also shared with other compilations
/// alive in the process ([`shared`]).
pub(super) fn sample(
    b: &mut Builder,
    a: &Args,
    scalar: bool,
    share: Option<String>,
    make: impl FnOnce() -> Result<Texture, BuildError>,
) -> Result<usize, BuildError> {
    let wrap = wrap_mode(a);
    check_tiles(b, a, wrap)?;
    let filter = parse_filter(a);
    let build = || Ok(TableTexture::new(make()?, filter, wrap));
    let tt: Arc<TableTexture> = match share {
        Some(key) => {
            let key = format!("{key} {filter:?} {wrap:?}");
            Arc::clone(&*b.cached(|| shared(key, build))?)
        }
        None => b.cached(build)?,
    };
    let pts = a.slot("domain")?;
    let (out, grad) = if scalar {
        let out = b.scalar();
        let grad = Sample2 {
            field: Box::new(Arc::clone(&tt)),
            pts,
            freq: None,
            out,
        };
        (out, Some(grad))
    } else {
        (b.color(), None)
    };
    b.push(SampleTable {
        table: tt,
        pts,
        out,
        grad,
    });
    Ok(out)
}

/// Samples a table at a row of domain points `(p.x, p.y)` through
/// [`TableTexture::sample_many`] (the batch sampler: the same bits as one
/// [`TableTexture::sample`] per point). Colour: the RGB of
/// [`TableTexture::sample_rgba`]; scalar (`grad` set): the first channel,
/// with analytic gradients from the per-point [`Sample2`].
struct SampleTable {
    table: Arc<TableTexture>,
    pts: usize,
    out: usize,
    grad: Option<Sample2>,
}

/// Points per batch call (stack buffers).
const CHUNK: usize = 256;

impl SampleTable {
    /// Calls `f(i, sample(p[i]))` for every point of the row.
    fn each(&self, p: &[glam::DVec3], mut f: impl FnMut(usize, Vec4)) {
        let mut uv = [DVec2::ZERO; CHUNK];
        let mut v = [Vec4::ZERO; CHUNK];
        for (c, p) in p.chunks(CHUNK).enumerate() {
            let n = p.len();
            for (d, q) in uv.iter_mut().zip(p) {
                *d = q.truncate();
            }
            self.table.sample_many(&uv[..n], &mut v[..n]);
            for (i, v) in v[..n].iter().enumerate() {
                f(c * CHUNK + i, *v);
            }
        }
    }
}

impl Op for SampleTable {
    fn run(&self, r: &mut Rows) {
        if self.grad.is_some() {
            let mut o = r.take_s(self.out);
            self.each(&r.p[self.pts], |i, v| o[i] = v.x);
            r.s[self.out] = o;
        } else {
            let channels = self.table.texels().channels();
            let mut o = r.take_c(self.out);
            self.each(&r.p[self.pts], |i, v| {
                o[i] = expand_rgba(v, channels).truncate();
            });
            r.c[self.out] = o;
        }
    }
    fn run_grad(&self, r: &mut Rows) {
        match &self.grad {
            Some(g) => g.run_grad(r),
            None => self.run(r),
        }
    }
    fn analytic(&self) -> bool {
        self.grad.is_some()
    }
}

/// The `random_table` texels: `side x side` random colours drawn uniformly
/// in sRGB (so they look evenly spread) from `seed`, stored linear, alpha 1.
/// Texel `(x, y)` channel `k` is `srgb_to_linear(to_unit(hash3(seed.hash32(),
/// x, y, k)))`.
///
/// # Errors
/// When `side` is not a valid table size.
pub fn random_table(seed: Seed, side: usize) -> Result<Texture, proctex::table::TableError> {
    let s = seed.hash32();
    Texture::from_fn(side, side, 3, |x, y| {
        let c = |k: i32| srgb_to_linear(to_unit(hash3(s, x as i32, y as i32, k)));
        Vec4::new(c(0), c(1), c(2), 1.0)
    })
}

fn build_random(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let side = usize::try_from(a.int("size")).unwrap_or(16);
    let seed = a.seed();
    sample(b, a, false, None, || Ok(random_table(seed, side)?))
}

/// Resolves an image `path` against the description's folder.
///
/// # Errors
/// A relative path when the description has no folder (a string or an
/// embedded preset).
fn resolve(base: Option<&Path>, path: &str) -> Result<std::path::PathBuf, BuildError> {
    let p = Path::new(path);
    if p.is_absolute() {
        return Ok(p.to_path_buf());
    }
    match base {
        Some(dir) => Ok(dir.join(p)),
        None => Err(BuildError::Invalid(format!(
            "relative image path '{path}' but this description has no folder to resolve it against (it was not read from a file); use an absolute path"
        ))
        .at("path")),
    }
}

fn build_image(b: &mut Builder, a: &Args) -> Result<usize, BuildError> {
    let path = resolve(b.base_dir(), a.text("path"))?;
    let space = match a.text("space") {
        "srgb" => Some(ColorSpace::Srgb),
        "linear" => Some(ColorSpace::Linear),
        _ => None,
    };
    sample(b, a, false, None, || {
        proctex::table::load(&path, space)
            .map(|img| img.texture)
            .map_err(|e| BuildError::from(e).at("path"))
    })
}

/// Sampled reaction-diffusion tables alive in this process, by
/// parameters, seed, filter and wrap. Entries are weak: a table lives as
/// long as a compiled program uses it, and compiling the same node again
/// meanwhile (a preset's colour and height outputs are two compilations)
/// reuses it instead of running the simulation again.
static RUNS: Mutex<Vec<(String, Weak<TableTexture>)>> = Mutex::new(Vec::new());

/// The table described by `key` (everything it depends on, in full),
/// computed by `make` unless a live one exists.
fn shared(
    key: String,
    make: impl FnOnce() -> Result<TableTexture, BuildError>,
) -> Result<Arc<TableTexture>, BuildError> {
    let live = |runs: &mut Vec<(String, Weak<TableTexture>)>| {
        runs.retain(|(_, w)| w.strong_count() > 0);
        runs.iter()
            .find(|(k, _)| *k == key)
            .and_then(|(_, w)| w.upgrade())
    };
    if let Some(t) = live(&mut RUNS.lock().unwrap_or_else(PoisonError::into_inner)) {
        return Ok(t);
    }
    // The lock is not held while simulating: two threads compiling the same
    // node at once may both run it (with the same, deterministic result).
    let t = Arc::new(make()?);
    RUNS.lock()
        .unwrap_or_else(PoisonError::into_inner)
        .push((key, Arc::downgrade(&t)));
    Ok(t)
}

/// The table node types.
pub const SPECS: &[NodeSpec] = &[
    NodeSpec {
        name: "image",
        category: "table",
        summary: "an image file (PNG 8/16-bit, JPEG, OpenEXR) as a table texture covering [0, 1)^2, loaded once at compile time",
        output: ValueType::Color,
        params: &[
            p::DOMAIN,
            ParamSpec {
                name: "path",
                kind: ParamKind::Text,
                default: DefaultValue::Required,
                doc: "the image file; a relative path is relative to the description file's folder",
            },
            filter("bilinear"),
            WRAP,
            BORDER,
            p::choice(
                "space",
                &["auto", "srgb", "linear"],
                "auto",
                "how the file's values are decoded: srgb (colour images), linear (data: heights, normals), auto (JPEG sRGB; PNG as its sRGB/gAMA chunk says, else linear for 16-bit or grey and sRGB for 8-bit colour; EXR and NPY linear)",
            ),
        ],
        tiling: Tiling::Variant,
        build: build_image,
    },
    NodeSpec {
        name: "random_table",
        category: "table",
        summary: "a size x size table of random colours (uniform in sRGB, stored linear) covering [0, 1)^2; the table-* presets magnify it with each filter",
        output: ValueType::Color,
        params: &[
            p::DOMAIN,
            p::SEED,
            p::int("size", 1, 4096, 16, "table side in texels"),
            filter("bilinear"),
            WRAP,
            BORDER,
        ],
        tiling: Tiling::Variant,
        build: build_random,
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_match_the_library() {
        let f: Vec<&str> = Filter::ALL.iter().map(|f| f.name()).collect();
        assert_eq!(f, FILTERS);
        let w: Vec<&str> = Wrap::ALL.iter().map(|w| w.name()).collect();
        assert_eq!(w, WRAPS);
    }

    #[test]
    fn live_runs_are_shared_and_dropped_ones_recomputed() {
        let calls = std::cell::Cell::new(0);
        let make = || {
            calls.set(calls.get() + 1);
            Ok(TableTexture::new(
                random_table(Seed(1), 2)?,
                Filter::Nearest,
                WrapMode::default(),
            ))
        };
        let a = shared("test-key".into(), make).unwrap();
        let b = shared("test-key".into(), make).unwrap();
        assert!(Arc::ptr_eq(&a, &b));
        assert_eq!(calls.get(), 1, "the live table is reused");
        let c = shared("test-key-2".into(), make).unwrap();
        assert!(!Arc::ptr_eq(&a, &c));
        assert_eq!(calls.get(), 2, "another key is another run");
        drop((a, b, c));
        let _d = shared("test-key".into(), make).unwrap();
        assert_eq!(calls.get(), 3, "a dropped table is not kept alive");
    }

    #[test]
    fn relative_paths_need_a_folder() {
        assert!(matches!(
            resolve(None, "a.png").unwrap_err(),
            BuildError::At { key: "path", .. }
        ));
        assert_eq!(
            resolve(Some(Path::new("dir")), "a.png").unwrap(),
            Path::new("dir/a.png")
        );
        assert_eq!(resolve(None, "/x/a.png").unwrap(), Path::new("/x/a.png"));
    }
}
