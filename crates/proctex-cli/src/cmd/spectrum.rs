//! `proctex spectrum`: the spectrum analyser's picture and CSV.
//!
//! For every preset named, one row: the `N x N` sample (the preset's own
//! colours), its log power spectrum (Hann window, DC at the centre, the
//! field's x to the right and y downward, the border at +-Nyquist; magma
//! colour map over 6 decades below the maximum) and a log-log plot of the
//! radially averaged power with labelled axes, the main band (central 80 % of
//! the power) shaded, and the band's anisotropy (coefficient of variation of
//! power over 16 angular sectors) printed. With several names the rows stack
//! into one comparison picture.
//!
//! `--csv` writes, per preset, comment lines with the main band and the
//! anisotropy, then `preset,frequency,power,count` rows of the radial profile
//! (frequency in cycles per field unit, power per FFT bin).

use super::with_threads;
use crate::error::CliError;
use crate::output::{check_png_path, AtomicFile};
use proctex::color::linear_rgb_to_srgb8;
use proctex::raster::{render_color, render_scalar};
use proctex::spectral::analysis::{PowerSpectrum, RadialBin, Window};
use proctex_presets::BuildCtx;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Smallest and largest `--size`.
const SIZE_RANGE: (u32, u32) = (16, 2048);
/// Angular sectors of the anisotropy measure.
const SECTORS: usize = 16;

/// Arguments of `proctex spectrum`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Preset names (see `proctex list`) or description files
    /// (FILE.toml, as for `proctex bake`); several give one row each.
    #[arg(required = true)]
    pub names: Vec<String>,
    /// Output picture (.png).
    #[arg(short = 'o', long = "out", alias = "output")]
    pub output: PathBuf,
    /// Side N of the analysed N x N sample, 16..=2048.
    #[arg(long, default_value_t = 256)]
    pub size: u32,
    /// Also write the radial profile and anisotropy as CSV.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Seed of the presets.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Domain extent of the sample (default: each preset's own).
    #[arg(long)]
    pub scale: Option<f64>,
    /// Most work allowed, in samples, over all rows (as for `proctex bake
    /// --budget`): a positive number or `none`.
    #[arg(long, default_value = "1e11", value_parser = proctex_graph::cost::parse_budget)]
    pub budget: f64,
    /// Worker threads (0 = all cores). The output does not depend on it.
    #[arg(long, default_value_t = 0, value_parser = super::parse_threads)]
    pub threads: usize,
    /// No progress bars or notes on stderr.
    #[arg(short, long)]
    pub quiet: bool,
}

/// What one preset's analysis produced.
struct Analysis {
    name: String,
    scale: f64,
    rgb: Vec<u8>,
    spectrum: PowerSpectrum,
    profile: Vec<RadialBin>,
    band: (f64, f64),
    anisotropy: f64,
}

/// Runs `proctex spectrum`.
pub fn run(args: Args) -> Result<(), CliError> {
    if !(SIZE_RANGE.0..=SIZE_RANGE.1).contains(&args.size) {
        return Err(CliError::Invalid {
            option: "--size",
            message: format!(
                "{} is not in {}..={}",
                args.size, SIZE_RANGE.0, SIZE_RANGE.1
            ),
        });
    }
    check_png_path(&args.output)?;
    let subjects = args
        .names
        .iter()
        .map(|n| Subject::load(n, args.quiet))
        .collect::<Result<Vec<_>, _>>()?;
    // The budget over every row: the sample, plus the scalar and colour
    // passes (three evaluations a pixel at most).
    let pixels = f64::from(args.size) * f64::from(args.size);
    let total: f64 = subjects
        .iter()
        .filter_map(|s| proctex_graph::cost::estimate(&s.graph, None, pixels))
        .map(|c| 3.0 * c.per_pixel * pixels + c.once)
        .sum();
    if total > args.budget {
        return Err(CliError::Invalid {
            option: "--budget",
            message: format!(
                "{} rows of {n}x{n} would take about {} samples, above the budget of {}; \
                 use fewer names or a smaller --size, or allow it with --budget none",
                subjects.len(),
                proctex::param::fmt_num(total),
                proctex::param::fmt_num(args.budget),
                n = args.size
            ),
        });
    }
    if let Some(csv) = &args.csv {
        crate::output::distinct_outputs(&[("-o", &args.output), ("--csv", csv)])?;
    }
    let png_file = AtomicFile::create(&args.output)?;
    let csv_file = args.csv.as_deref().map(AtomicFile::create).transpose()?;
    let n = args.size as usize;
    let analyses = with_threads(args.threads, || {
        subjects
            .iter()
            .map(|s| analyse(s, &args, n))
            .collect::<Result<Vec<_>, CliError>>()
    })??;
    let canvas = compose(&analyses, n);
    let png = crate::output::png_rgb8(&args.output, canvas.w as u32, canvas.h as u32, &canvas.rgb)?;
    if let Some(f) = csv_file {
        f.commit_bytes(csv_text(&analyses, &args).as_bytes())?;
    }
    png_file.commit_bytes(&png)
}

/// What one row analyses: a preset or a description file.
struct Subject {
    name: String,
    graph: proctex_graph::Graph,
    preset: Option<proctex_presets::Preset>,
}

impl Subject {
    fn load(name: &str, quiet: bool) -> Result<Subject, CliError> {
        crate::texture::announce_shadowing(name, quiet);
        if crate::texture::is_file(name) {
            let graph = crate::texture::load_file(name, &[])?;
            Ok(Subject {
                name: name.to_owned(),
                graph,
                preset: None,
            })
        } else {
            let preset = proctex_presets::find(name)?;
            Ok(Subject {
                name: preset.name.to_owned(),
                graph: preset.graph(),
                preset: Some(preset),
            })
        }
    }

    /// The colour output and first scalar output: a preset's own
    /// instantiation, or a file's compiled outputs.
    fn build(&self, seed: u64) -> Result<proctex_presets::Built, CliError> {
        if let Some(p) = &self.preset {
            return Ok(p.instantiate(&BuildCtx {
                seed: proctex::Seed(seed),
            })?);
        }
        let color = crate::texture::compile(&self.graph, None, seed, None)?;
        let scalar = match self
            .graph
            .outputs
            .iter()
            .find(|o| o.ty == proctex_graph::spec::ValueType::Scalar)
        {
            Some(o) => Some(crate::texture::compile(
                &self.graph,
                Some(&o.name),
                seed,
                None,
            )?),
            None => None,
        };
        Ok(proctex_presets::Built {
            color: Box::new(color),
            scalar: scalar.map(|s| Box::new(s) as Box<dyn proctex::Field<glam::DVec2>>),
        })
    }
}

fn analyse(subject: &Subject, args: &Args, n: usize) -> Result<Analysis, CliError> {
    let built = subject.build(args.seed)?;
    let scale = super::check_scale(args.scale.unwrap_or(subject.graph.scale))?;
    let frame = proctex::raster::Frame::of_image(scale, n as u32, n as u32);
    let colors = render_color(&*built.color, n, n, frame);
    // The analysed signal: the scalar field, or the colour's luminance.
    let samples = match &built.scalar {
        Some(s) => render_scalar(&**s, n, n, frame),
        None => colors
            .iter()
            .map(|&c| proctex::color::luminance(c))
            .collect(),
    };
    let spectrum = PowerSpectrum::from_samples(&samples, n, scale / n as f64, Window::Hann)
        .map_err(|e| CliError::Invalid {
            option: "--size",
            message: e.to_string(),
        })?;
    let band = spectrum.main_band();
    let anisotropy = spectrum.anisotropy(band.0, band.1, SECTORS);
    let rgb = linear_rgb_to_srgb8(&colors);
    Ok(Analysis {
        name: subject.name.clone(),
        scale,
        rgb,
        profile: spectrum.radial_profile(),
        spectrum,
        band,
        anisotropy,
    })
}

fn csv_text(analyses: &[Analysis], args: &Args) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# proctex spectrum: size {}, seed {}, Hann window, {SECTORS} sectors",
        args.size, args.seed
    );
    for a in analyses {
        let _ = writeln!(
            s,
            "# {}: scale {}, main_band_lo {:.6}, main_band_hi {:.6}, anisotropy {:.6}",
            a.name, a.scale, a.band.0, a.band.1, a.anisotropy
        );
    }
    s.push_str("preset,frequency,power,count\n");
    for a in analyses {
        for b in &a.profile {
            let _ = writeln!(
                s,
                "{},{:.6},{:.6e},{}",
                a.name, b.frequency, b.power, b.count
            );
        }
    }
    s
}

// ---------------------------------------------------------------------------
// Drawing: a plain RGB canvas, an 8x8 bitmap font, lines and rectangles.

const WHITE: [u8; 3] = [255, 255, 255];
const INK: [u8; 3] = [20, 20, 20];
const GRID: [u8; 3] = [225, 225, 225];
const BAND: [u8; 3] = [255, 238, 200];
const CURVE: [u8; 3] = [30, 90, 200];
const PAD: usize = 8;
const TITLE_H: usize = 16;
const LABEL_H: usize = 14;

struct Canvas {
    w: usize,
    h: usize,
    rgb: Vec<u8>,
}

impl Canvas {
    fn new(w: usize, h: usize) -> Self {
        Canvas {
            w,
            h,
            rgb: vec![255; w * h * 3],
        }
    }

    fn set(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as usize) < self.w && (y as usize) < self.h {
            let i = (y as usize * self.w + x as usize) * 3;
            self.rgb[i..i + 3].copy_from_slice(&c);
        }
    }

    fn rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, c: [u8; 3]) {
        for y in y0.min(y1)..=y0.max(y1) {
            for x in x0.min(x1)..=x0.max(x1) {
                self.set(x, y, c);
            }
        }
    }

    fn line(&mut self, (x0, y0): (i64, i64), (x1, y1): (i64, i64), c: [u8; 3]) {
        // Bresenham.
        let (dx, dy) = ((x1 - x0).abs(), -(y1 - y0).abs());
        let (sx, sy) = (if x0 < x1 { 1 } else { -1 }, if y0 < y1 { 1 } else { -1 });
        let (mut x, mut y, mut err) = (x0, y0, dx + dy);
        loop {
            self.set(x, y, c);
            if x == x1 && y == y1 {
                break;
            }
            let e2 = 2 * err;
            if e2 >= dy {
                err += dy;
                x += sx;
            }
            if e2 <= dx {
                err += dx;
                y += sy;
            }
        }
    }

    /// Draws `text` with its top-left corner at `(x, y)`; returns its width.
    fn text(&mut self, x: i64, y: i64, text: &str, c: [u8; 3]) -> i64 {
        for (i, ch) in text.chars().enumerate() {
            let code = ch as usize;
            let glyph = if code < 128 {
                font8x8::legacy::BASIC_LEGACY[code]
            } else {
                font8x8::legacy::BASIC_LEGACY[b'?' as usize]
            };
            for (row, bits) in glyph.iter().enumerate() {
                for col in 0..8 {
                    if bits & (1 << col) != 0 {
                        self.set(x + i as i64 * 8 + col, y + row as i64, c);
                    }
                }
            }
        }
        text.chars().count() as i64 * 8
    }

    fn blit(&mut self, x0: usize, y0: usize, w: usize, rgb: &[u8]) {
        for (j, row) in rgb.chunks(w * 3).enumerate() {
            let i = ((y0 + j) * self.w + x0) * 3;
            self.rgb[i..i + row.len()].copy_from_slice(row);
        }
    }
}

/// Magma-like colour map of `t` in `[0, 1]`.
fn magma(t: f32) -> [u8; 3] {
    const STOPS: [[f32; 3]; 6] = [
        [0.0, 0.0, 4.0],
        [59.0, 15.0, 112.0],
        [140.0, 41.0, 129.0],
        [222.0, 73.0, 104.0],
        [254.0, 159.0, 109.0],
        [252.0, 253.0, 191.0],
    ];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f32;
    let i = (t as usize).min(STOPS.len() - 2);
    let f = t - i as f32;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    [0, 1, 2].map(|k| (a[k] + f * (b[k] - a[k])).round() as u8)
}

/// The spectrum panel: log10 power over 6 decades below its maximum.
fn spectrum_rgb(s: &PowerSpectrum) -> Vec<u8> {
    let img = s.log_image();
    let max = img.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    img.iter()
        .flat_map(|&v| magma((v - (max - 6.0)) / 6.0))
        .collect()
}

/// Size of the plot panel for an `n x n` sample.
fn plot_size(n: usize) -> (usize, usize) {
    (n.max(240) + 40, n.max(200))
}

fn compose(analyses: &[Analysis], n: usize) -> Canvas {
    let (pw, ph) = plot_size(n);
    let row_h = TITLE_H + ph.max(n) + LABEL_H + PAD;
    let w = PAD + n + PAD + n + PAD + pw + PAD;
    let mut c = Canvas::new(w, PAD + row_h * analyses.len());
    for (r, a) in analyses.iter().enumerate() {
        let y0 = PAD + r * row_h;
        let peak = a.spectrum.peak_frequency();
        c.text(
            PAD as i64,
            y0 as i64 + 2,
            &format!(
                "{}: {} x {} units, peak {} c/u",
                a.name,
                num(a.scale),
                num(a.scale),
                num(peak)
            ),
            INK,
        );
        let yi = y0 + TITLE_H;
        c.blit(PAD, yi, n, &a.rgb);
        let xs = PAD + n + PAD;
        c.blit(xs, yi, n, &spectrum_rgb(&a.spectrum));
        let under = (yi + n + 3) as i64;
        c.text(PAD as i64, under, "sample", INK);
        c.text(
            xs as i64,
            under,
            &format!("log P, +-{} c/u", num(a.spectrum.nyquist())),
            INK,
        );
        plot(&mut c, xs + n + PAD, yi, pw, ph, a);
    }
    c
}

/// A short decimal for labels: 3 significant digits, no trailing zeros.
fn num(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = (2 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

/// The log-log radial profile plot in the box `(x0, y0, w, h)`.
fn plot(c: &mut Canvas, x0: usize, y0: usize, w: usize, h: usize, a: &Analysis) {
    let (left, right, top, bottom) = (48i64, 8i64, 14i64, 30i64);
    let (x0, y0, w, h) = (x0 as i64, y0 as i64, w as i64, h as i64);
    let (px0, px1, py0, py1) = (x0 + left, x0 + w - right, y0 + top, y0 + h - bottom);
    let pts: Vec<(f64, f64)> = a
        .profile
        .iter()
        .filter(|b| b.power > 0.0 && b.count > 0)
        .map(|b| (b.frequency.log10(), b.power.log10()))
        .collect();
    c.rect(x0, y0, x0 + w - 1, y0 + h - 1, WHITE);
    c.text(px0, y0, "radial power per bin (log-log)", INK);
    if pts.is_empty() {
        c.text(px0 + 4, (py0 + py1) / 2, "no power (constant sample)", INK);
        return;
    }
    let fx0 = a.spectrum.bin_frequency().log10();
    let fx1 = a.spectrum.nyquist().log10().max(fx0 + 0.1);
    let ymax = pts
        .iter()
        .map(|p| p.1)
        .fold(f64::NEG_INFINITY, f64::max)
        .ceil();
    let ymin = pts
        .iter()
        .map(|p| p.1)
        .fold(f64::INFINITY, f64::min)
        .floor()
        .max(ymax - 8.0)
        .min(ymax - 1.0);
    let sx = |f: f64| px0 + ((f - fx0) / (fx1 - fx0) * (px1 - px0) as f64).round() as i64;
    let sy = |p: f64| py1 - ((p - ymin) / (ymax - ymin) * (py1 - py0) as f64).round() as i64;
    // Main band.
    let (blo, bhi) = a.band;
    if blo > 0.0 && bhi > blo {
        let (bx0, bx1) = (sx(blo.log10().max(fx0)), sx(bhi.log10().min(fx1)));
        c.rect(bx0, py0, bx1, py1, BAND);
    }
    // Grid and ticks: decades and 2, 5 multiples on x; decades on y.
    let mut k = fx0.floor() as i32;
    while k as f64 <= fx1 {
        for m in [1.0, 2.0, 5.0] {
            let f = m * 10f64.powi(k);
            let lf = f.log10();
            if lf < fx0 - 1e-9 || lf > fx1 + 1e-9 {
                continue;
            }
            let x = sx(lf);
            c.line((x, py0), (x, py1), GRID);
            c.line((x, py1), (x, py1 + 3), INK);
            let label = num(f);
            c.text(x - label.len() as i64 * 4, py1 + 5, &label, INK);
        }
        k += 1;
    }
    let mut d = ymin as i32;
    while d as f64 <= ymax {
        let y = sy(d as f64);
        c.line((px0, y), (px1, y), GRID);
        c.line((px0 - 3, y), (px0, y), INK);
        let label = format!("1e{d}");
        c.text(px0 - 5 - label.len() as i64 * 8, y - 4, &label, INK);
        d += 1;
    }
    // Axes.
    c.line((px0, py0), (px0, py1), INK);
    c.line((px0, py1), (px1, py1), INK);
    let xlabel = "frequency (cycles/unit)";
    c.text(
        (px0 + px1) / 2 - xlabel.len() as i64 * 4,
        py1 + 17,
        xlabel,
        INK,
    );
    // The profile.
    let mut prev: Option<(i64, i64)> = None;
    for &(f, p) in &pts {
        let q = (sx(f), sy(p.max(ymin)));
        if let Some(pq) = prev {
            c.line(pq, q, CURVE);
            c.line((pq.0, pq.1 + 1), (q.0, q.1 + 1), CURVE);
        }
        prev = Some(q);
    }
    let note = format!("anisotropy {:.3}", a.anisotropy);
    c.text(px1 - note.len() as i64 * 8 - 2, py0 + 2, &note, INK);
    let note = format!("band {}..{}", num(blo), num(bhi));
    c.text(px1 - note.len() as i64 * 8 - 2, py0 + 12, &note, INK);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_are_short() {
        assert_eq!(num(0.5), "0.5");
        assert_eq!(num(128.0), "128");
        assert_eq!(num(0.03126), "0.0313");
        assert_eq!(num(2.0), "2");
    }

    #[test]
    fn magma_ends() {
        assert_eq!(magma(0.0), [0, 0, 4]);
        assert_eq!(magma(1.0), [252, 253, 191]);
        assert_eq!(magma(-3.0), magma(0.0));
    }

    #[test]
    fn text_draws_ink() {
        let mut c = Canvas::new(40, 10);
        assert_eq!(c.text(0, 0, "A1", INK), 16);
        assert!(c.rgb.chunks(3).any(|p| p == INK));
    }
}
