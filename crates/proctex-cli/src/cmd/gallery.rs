//! `proctex gallery`: every preset baked into a folder, with a contact sheet.

use super::{render_preset, with_threads};
use crate::error::CliError;
use crate::output::{parse_size, png_srgb8, AtomicFile, SizeLimit};
use std::fmt::Write as _;
use std::path::PathBuf;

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
    html.push_str("</div>\n<h2>Scenes (proctex render)</h2>\n<div class=\"g\">\n");
    // The preview scenes, at twice the preset height and the scene's aspect.
    let scenes = proctex_render::scene::presets::all();
    for (i, sp) in scenes.iter().enumerate() {
        if !args.quiet {
            crate::console::note!("[scene {}/{}] {}", i + 1, scenes.len(), sp.name);
        }
        let scene = sp
            .build(proctex::Seed(args.seed))
            .map_err(|e| CliError::Invalid {
                option: "SCENE",
                message: e.to_string(),
            })?;
        let sh = (2 * h).max(2);
        let sw = ((sh as u64 * scene.size.0 as u64) / scene.size.1.max(1) as u64).max(1) as u32;
        let opts = proctex_render::RenderOptions {
            width: sw,
            height: sh,
            spp: 2,
            seed: args.seed,
        };
        let file = format!("scene-{}.png", sp.name);
        let path = args.output.join(&file);
        let out = AtomicFile::create(&path)?;
        let img = with_threads(args.threads, || proctex_render::render(&scene, &opts, None))?
            .map_err(|e| CliError::Invalid {
                option: "SCENE",
                message: e.to_string(),
            })?;
        out.commit_bytes(&png_srgb8(&path, sw, sh, &img.pixels)?)?;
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
            "wrote {} pictures, {} scenes and {}",
            total,
            scenes.len(),
            index.display()
        );
    }
    Ok(())
}
