//! `proctex gallery`: every preset baked into a folder, with a contact sheet.
//!
//! Material presets (those with `albedo`, `normal` and `roughness` outputs,
//! the `mat-*` sets) get two more pictures: `NAME-tile.png`, the albedo
//! baked with `--tileable` at half size and repeated 2 x 2 (a seam would
//! show as a cross through the middle), and `NAME-sphere.png`, a sphere
//! rendered from `NAME-sphere.toml` (written beside it) whose material
//! reads the set: colour from `albedo`, kd/ks/shininess from `roughness`,
//! the normal map from `normal` and, when the set has one, `ao` on the
//! ambient term.

use super::{render_preset, with_threads};
use crate::error::CliError;
use crate::output::{parse_size, png_srgb8, AtomicFile, SizeLimit};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Arguments of `proctex gallery`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output folder (created if missing).
    #[arg(short = 'o', long = "out", alias = "output", default_value = "gallery")]
    pub output: PathBuf,
    /// Size of each picture, WxH or N.
    #[arg(long, default_value = "256x256", allow_hyphen_values = true)]
    pub size: String,
    /// Seed for every preset.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// No progress lines.
    #[arg(short, long)]
    pub quiet: bool,
    /// Worker threads (0 = all cores).
    #[arg(long, default_value_t = 0, value_parser = super::parse_threads)]
    pub threads: usize,
}

/// Bakes every preset and writes `index.html`.
pub fn run(args: Args) -> Result<(), CliError> {
    let (w, h) = parse_size(&args.size, &SizeLimit::IN_MEMORY)?;
    std::fs::create_dir_all(&args.output).map_err(|source| CliError::Write {
        path: args.output.clone(),
        source,
    })?;
    let mut html = String::from(
        "<!doctype html>\n<meta charset=\"utf-8\">\n<title>proctex gallery</title>\n<style>\
         body{font-family:sans-serif;background:#222;color:#eee}\
         .g{display:flex;flex-wrap:wrap;gap:16px}figure{margin:0;width:min-content}\
         code{font-size:11px;color:#9cf;display:block;white-space:pre-wrap;word-break:break-all}</style>\n\
         <h1>proctex gallery</h1>\n<div class=\"g\">\n",
    );
    let presets = proctex_presets::all();
    let total = presets.len();
    for (i, p) in presets.iter().enumerate() {
        let file = format!("{}.png", p.name);
        let path = args.output.join(&file);
        if !args.quiet {
            crate::console::note!("[{}/{}] {}", i + 1, total, p.name);
        }
        let out = AtomicFile::create(&path)?;
        let pixels = with_threads(args.threads, || render_preset(p, args.seed, w, h, None))??;
        out.commit_bytes(&png_srgb8(&path, w, h, &pixels)?)?;
        let _ = writeln!(
            html,
            "<figure><img src=\"{file}\" width=\"{w}\" height=\"{h}\" alt=\"{name}\"><figcaption><b>{name}</b>: {summary}\
             <code>proctex bake {name} -o {file} --size {w}x{h} --seed {seed}</code></figcaption></figure>",
            name = p.name,
            summary = p.summary,
            seed = args.seed
        );
    }
    html.push_str("</div>\n<h2>Materials: 2x2 tile and sphere</h2>\n<div class=\"g\">\n");
    let materials: Vec<_> = presets.iter().filter(|p| is_material(p)).collect();
    for (i, p) in materials.iter().enumerate() {
        if !args.quiet {
            crate::console::note!("[material {}/{}] {}", i + 1, materials.len(), p.name);
        }
        let tile = format!("{}-tile.png", p.name);
        let path = args.output.join(&tile);
        let out = AtomicFile::create(&path)?;
        let (hw, hh) = ((w / 2).max(1), (h / 2).max(1));
        let pixels = with_threads(args.threads, || albedo_tile(p, args.seed, hw, hh))??;
        out.commit_bytes(&png_srgb8(&path, 2 * hw, 2 * hh, &pixels)?)?;
        let scene_file = format!("{}-sphere.toml", p.name);
        let src = material_scene(p, w, h);
        let scene_path = args.output.join(&scene_file);
        AtomicFile::create(&scene_path)?.commit_bytes(src.as_bytes())?;
        let scene = proctex_render::scene::file::parse(&src, &scene_file, &args.output)
            .map_err(scene_error)?;
        let sphere = format!("{}-sphere.png", p.name);
        render_png(&scene, &args, (w, h), 4, &args.output.join(&sphere))?;
        let _ = writeln!(
            html,
            "<figure><img src=\"{tile}\" width=\"{tw}\" height=\"{th}\" alt=\"{name} tiled\">\
             <img src=\"{sphere}\" width=\"{w}\" height=\"{h}\" alt=\"{name} sphere\"><figcaption><b>{name}</b>: {summary}\
             <code>proctex bake {name} -o '{name}_{{output}}.png' --tileable --seed {seed}\n\
             proctex render {scene_file} -o {sphere} --spp 4 --seed {seed}</code></figcaption></figure>",
            tw = 2 * hw,
            th = 2 * hh,
            name = p.name,
            summary = p.summary,
            seed = args.seed
        );
    }
    html.push_str("</div>\n<h2>Scenes (proctex render)</h2>\n<div class=\"g\">\n");
    // The preview scenes, at twice the preset height and the scene's aspect.
    let scenes = proctex_render::scene::presets::all();
    for (i, sp) in scenes.iter().enumerate() {
        if !args.quiet {
            crate::console::note!("[scene {}/{}] {}", i + 1, scenes.len(), sp.name);
        }
        let scene = sp.build(proctex::Seed(args.seed)).map_err(scene_error)?;
        let sh = (2 * h).max(2);
        let sw = ((sh as u64 * scene.size.0 as u64) / scene.size.1.max(1) as u64).max(1) as u32;
        let file = format!("scene-{}.png", sp.name);
        render_png(&scene, &args, (sw, sh), 2, &args.output.join(&file))?;
        let _ = writeln!(
            html,
            "<figure><img src=\"{file}\" width=\"{sw}\" height=\"{sh}\" alt=\"{name}\"><figcaption><b>{name}</b>: {summary}\
             <code>proctex render {name} -o {file} --size {sw}x{sh} --spp 2 --seed {seed}</code></figcaption></figure>",
            name = sp.name,
            summary = sp.summary,
            seed = args.seed
        );
    }
    html.push_str("</div>\n");
    let index = args.output.join("index.html");
    AtomicFile::create(&index)?.commit_bytes(html.as_bytes())?;
    if !args.quiet {
        crate::console::note!(
            "wrote {} pictures, {} materials, {} scenes and {}",
            total,
            materials.len(),
            scenes.len(),
            index.display()
        );
    }
    Ok(())
}

/// A scene that does not parse, build or render, as the CLI reports it.
fn scene_error(e: proctex_render::RenderError) -> CliError {
    CliError::Invalid {
        option: "SCENE",
        message: e.to_string(),
    }
}

/// Renders `scene` at `size` with `spp` samples a pixel (the gallery's
/// seed and threads) into the sRGB PNG `path`.
fn render_png(
    scene: &proctex_render::Scene,
    args: &Args,
    (width, height): (u32, u32),
    spp: u32,
    path: &Path,
) -> Result<(), CliError> {
    let opts = proctex_render::RenderOptions {
        width,
        height,
        spp,
        seed: args.seed,
    };
    let out = AtomicFile::create(path)?;
    let img = with_threads(args.threads, || proctex_render::render(scene, &opts, None))?
        .map_err(scene_error)?;
    out.commit_bytes(&png_srgb8(path, width, height, &img.pixels)?)
}

/// Whether `p` is a material set: it has `albedo`, `normal` and
/// `roughness` outputs (`height` and `ao` are optional for the pictures).
#[must_use]
pub fn is_material(p: &proctex_presets::Preset) -> bool {
    let g = p.graph();
    ["albedo", "normal", "roughness"]
        .iter()
        .all(|n| g.outputs.iter().any(|o| o.name == *n))
}

/// The preset's `albedo` baked with `--tileable` at `w x h` over its
/// domain, repeated 2 x 2 into a `2w x 2h` picture (linear RGB, rows top
/// down).
fn albedo_tile(
    p: &proctex_presets::Preset,
    seed: u64,
    w: u32,
    h: u32,
) -> Result<Vec<glam::Vec3>, CliError> {
    let frame = proctex::raster::Frame::of_image(super::check_scale(p.scale)?, w, h);
    let program = crate::texture::compile(&p.graph(), Some("albedo"), seed, Some(frame.size))?;
    let one = proctex::raster::render_color(&program, w as usize, h as usize, frame);
    let (w, h) = (w as usize, h as usize);
    Ok((0..2 * h)
        .flat_map(|y| (0..2 * w).map(move |x| (x % w, y % h)))
        .map(|(x, y)| one[y * w + x])
        .collect())
}

/// The scene of a material's sphere picture: a unit sphere seen from the
/// front (the spherical mapping's seam faces away), its material reading
/// the set through the spherical mapping: the preset's domain square (its
/// `scale`) once around and half of it from pole to pole, so features keep
/// their shape and no lookup leaves `[0, scale)^2` (outside `--tileable`
/// a table such as `mat-terrain`'s eroded grid does not repeat); a key
/// light above left, a dim fill, some ambient light for the AO to darken.
#[must_use]
pub fn material_scene(p: &proctex_presets::Preset, w: u32, h: u32) -> String {
    let has_ao = p.graph().outputs.iter().any(|o| o.name == "ao");
    let (ss, st) = (p.scale, 0.5 * p.scale);
    let tex = |out: &str| {
        format!(
            "{{ texture = \"{}\", output = \"{out}\", mapping = \"spherical\", scale = [{ss}, {st}] }}",
            p.name
        )
    };
    let ao = if has_ao {
        format!("material.ao = {}\n", tex("ao"))
    } else {
        String::new()
    };
    format!(
        "# The sphere picture of material preset `{name}` (written by `proctex gallery`):\n\
         #   proctex render {name}-sphere.toml -o {name}-sphere.png --spp 4\n\
         [camera]\nposition = [0, 0.35, 3.3]\nlook_at = [0, 0, 0]\nfov = 38\n\n\
         [render]\nsize = [{w}, {h}]\nspp = 4\nambient = 0.3\nbackground = [0.12, 0.12, 0.13]\n\n\
         [[light]]\ntype = \"point\"\nposition = [-3, 3.5, 4]\nintensity = 30\n\n\
         [[light]]\ntype = \"directional\"\ndirection = [1, -0.2, -0.6]\nintensity = 0.25\n\n\
         [[object]]\nname = \"{name}\"\nshape = {{ type = \"sphere\", radius = 1 }}\n\
         material.color = {color}\nmaterial.roughness = {rough}\n{ao}material.normal_map = {normal}\n",
        name = p.name,
        color = tex("albedo"),
        rough = tex("roughness"),
        normal = tex("normal"),
    )
}
