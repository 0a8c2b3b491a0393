//! Map sets: several outputs of one description baked in one pass
//! (`proctex bake -o 'stone_{output}.png' --outputs albedo,height,normal`).
//!
//! The outputs are compiled into one program ([`Program::compile_set`]),
//! so a node they share (the height under a colour ramp, a normal map and
//! a roughness remap) is evaluated once per pixel. The image is evaluated
//! in row bands of every map at once ([`Bake::band_set`]); each band is
//! pushed to one writer per map while the next band is evaluated:
//! [`PngStream`] (compressed in parallel segments), [`NpyStream`], or an
//! EXR writer on a thread of its own fed through a one-band channel (the
//! `exr` crate pulls its blocks). Memory is two bands of every map, not
//! the image.
//!
//! Every PNG map counts the pixels its 8/16-bit samples clip (a channel
//! outside [0, 1], or NaN); [`report_clipping`] warns above
//! [`CLIP_WARN`] of the pixels, or fails under `--strict`. `--normalize`
//! maps each scalar output's range onto [0, 1] (measured in a first pass,
//! or given). All files are written to temporaries and renamed only when
//! every map succeeded: a failed set leaves no file.

use crate::error::CliError;
use crate::output::AtomicFile;
use crate::stream::{self, BandSource, Encoding, Format, NpyStream};
use glam::Vec3;
use proctex::encode::{Layout, PngStream};
use proctex_graph::bake::{Bake, Plane};
use proctex_graph::Program;
use rayon::prelude::*;
use std::path::PathBuf;
use std::sync::mpsc;

/// What `-o` replaces by each output's name.
pub const PLACEHOLDER: &str = "{output}";

/// The share of a PNG map's pixels that may clip before a warning (or,
/// with `--strict`, an error): 0.1 %.
pub const CLIP_WARN: f64 = 0.001;

/// Where a map's pixels come from.
#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    /// Output `k` of the program.
    Output(usize),
    /// Scalar outputs packed into the channels of one map
    /// (`--engine`: ORM, mask maps), stored as linear data.
    Packed(Vec<Pack>),
}

/// One channel of a packed map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pack {
    /// Scalar output `k`.
    Out(usize),
    /// One minus scalar output `k`.
    OneMinus(usize),
    /// A constant.
    Const(f32),
}

/// One map of a set: which output, where, and how it is stored.
#[derive(Clone, Debug, PartialEq)]
pub struct Map {
    /// The output's name in the description (or the packed map's name).
    pub name: String,
    /// Its pixels.
    pub source: Source,
    /// The file.
    pub path: PathBuf,
    /// Its format.
    pub format: Format,
    /// How values become samples.
    pub enc: Encoding,
    /// PNG bits per sample (8 or 16; unused for EXR and NPY).
    pub depth: u8,
}

impl Map {
    /// Samples per pixel.
    #[must_use]
    pub fn channels(&self) -> usize {
        match (&self.source, self.enc) {
            (Source::Packed(p), _) => p.len(),
            (_, Encoding::Scalar) => 1,
            _ => 3,
        }
    }
}

/// A band of one map: an output's plane, or packed channels interleaved.
enum Rows<'a> {
    Plane(&'a Plane),
    Packed(&'a [f32], usize),
}

impl Rows<'_> {
    fn pixels(&self) -> usize {
        match self {
            Rows::Plane(Plane::Rgb(v)) => v.len(),
            Rows::Plane(Plane::Scalar(v)) => v.len(),
            Rows::Packed(v, c) => v.len() / (*c).max(1),
        }
    }
}

/// The interleaved channels of a packed map from the band's planes.
fn pack(channels: &[Pack], planes: &[Plane], pixels: usize) -> Vec<f32> {
    let c = channels.len();
    let mut out = vec![0f32; pixels * c];
    let scalar = |k: usize| match &planes[k] {
        Plane::Scalar(v) => v.as_slice(),
        Plane::Rgb(_) => &[],
    };
    out.par_chunks_mut(c.max(1))
        .enumerate()
        .for_each(|(i, px)| {
            for (o, ch) in px.iter_mut().zip(channels) {
                *o = match *ch {
                    Pack::Out(k) => scalar(k).get(i).copied().unwrap_or(0.0),
                    Pack::OneMinus(k) => 1.0 - scalar(k).get(i).copied().unwrap_or(0.0),
                    Pack::Const(v) => v,
                };
            }
        });
    out
}

/// A linear remap of scalar outputs onto [0, 1] (`--normalize`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Normalize {
    /// Leave values as they are.
    Off,
    /// Each scalar output's own range, measured in a first pass.
    Measured,
    /// This range onto [0, 1] for every scalar output (one pass; the same
    /// for every tile of a windowed bake).
    Range(f32, f32),
}

/// What clipped in one PNG map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clip {
    /// Pixels with a channel outside [0, 1] or NaN.
    pub clipped: u64,
    /// Pixels in the map.
    pub pixels: u64,
    /// Smallest and largest finite sample before clipping.
    pub min: f32,
    /// See `min`.
    pub max: f32,
}

impl Clip {
    const EMPTY: Clip = Clip {
        clipped: 0,
        pixels: 0,
        min: f32::INFINITY,
        max: f32::NEG_INFINITY,
    };

    fn join(self, o: Clip) -> Clip {
        Clip {
            clipped: self.clipped + o.clipped,
            pixels: self.pixels + o.pixels,
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }

    /// The share of pixels clipped.
    #[must_use]
    pub fn fraction(&self) -> f64 {
        if self.pixels == 0 {
            0.0
        } else {
            self.clipped as f64 / self.pixels as f64
        }
    }

    fn of_pixel(v: &[f32]) -> Clip {
        let mut c = Clip::EMPTY;
        c.pixels = 1;
        let mut out = false;
        for &x in v {
            if x.is_finite() {
                c.min = c.min.min(x);
                c.max = c.max.max(x);
            }
            out |= !(0.0..=1.0).contains(&x);
        }
        c.clipped = u64::from(out);
        c
    }

    fn of_rows(rows: &Rows) -> Clip {
        match rows {
            Rows::Plane(p) => Clip::of_plane(p),
            Rows::Packed(v, c) => v
                .par_chunks((*c).max(1))
                .map(Clip::of_pixel)
                .reduce(|| Clip::EMPTY, Clip::join),
        }
    }

    /// What linear RGB values clip.
    #[must_use]
    pub fn of_rgb(v: &[Vec3]) -> Clip {
        v.par_iter()
            .map(|c| Clip::of_pixel(&c.to_array()))
            .reduce(|| Clip::EMPTY, Clip::join)
    }

    /// What scalar values clip.
    #[must_use]
    pub fn of_scalars(v: &[f32]) -> Clip {
        v.par_iter()
            .map(|x| Clip::of_pixel(&[*x]))
            .reduce(|| Clip::EMPTY, Clip::join)
    }

    fn of_plane(plane: &Plane) -> Clip {
        match plane {
            Plane::Rgb(v) => Clip::of_rgb(v),
            Plane::Scalar(v) => Clip::of_scalars(v),
        }
    }
}

/// One map's writer (a handful per bake, so the PNG variant's size does
/// not matter).
#[allow(clippy::large_enum_variant)]
enum Sink<'a> {
    Png {
        png: PngStream<&'a mut AtomicFile>,
        path: PathBuf,
        layout: Layout,
        bytes: Vec<u8>,
        clip: Clip,
    },
    Npy(NpyStream<'a>),
    /// The sending end of the EXR writer thread's channel (None once the
    /// thread has stopped).
    Exr(Option<mpsc::SyncSender<(usize, Plane)>>),
}

impl Sink<'_> {
    fn push(&mut self, y0: usize, width: usize, rows: &Rows) -> Result<(), CliError> {
        match self {
            Sink::Png {
                png,
                path,
                layout,
                bytes,
                clip,
            } => {
                *clip = clip.join(Clip::of_rows(rows));
                let stride = width * layout.bytes_per_pixel();
                let n = rows.pixels() / width.max(1);
                bytes.resize(n * stride, 0);
                let l = *layout;
                let out = bytes.par_chunks_mut(stride.max(1));
                match rows {
                    Rows::Plane(Plane::Rgb(v)) => out
                        .zip(v.par_chunks(width.max(1)))
                        .for_each(|(o, s)| l.encode_rgb(s, o)),
                    Rows::Plane(Plane::Scalar(v)) => out
                        .zip(v.par_chunks(width.max(1)))
                        .for_each(|(o, s)| l.encode_scalar(s, o)),
                    Rows::Packed(v, c) => out
                        .zip(v.par_chunks((width * c).max(1)))
                        .for_each(|(o, s)| l.encode_interleaved(s, o)),
                }
                png.push(bytes).map_err(|e| stream::png_error(path, e))
            }
            Sink::Npy(npy) => match rows {
                Rows::Plane(Plane::Rgb(v)) => npy.push_rgb(v),
                Rows::Plane(Plane::Scalar(v)) => npy.push_scalar(v),
                Rows::Packed(..) => Err(CliError::Encode {
                    path: npy.target().to_path_buf(),
                    message: "a packed map is PNG only".into(),
                }),
            },
            Sink::Exr(tx) => {
                // A stopped thread has an error of its own, reported when
                // it is joined.
                if let (Some(t), Rows::Plane(p)) = (tx.as_ref(), rows) {
                    if t.send((y0, (*p).clone())).is_err() {
                        *tx = None;
                    }
                }
                Ok(())
            }
        }
    }
}

/// An EXR writer's source: the bands the driver sends, in order.
struct Received {
    width: usize,
    height: usize,
    rx: std::sync::Mutex<mpsc::Receiver<(usize, Plane)>>,
}

impl Received {
    fn next(&self, y0: usize) -> Option<Plane> {
        let rx = self.rx.lock().ok()?;
        let (y, plane) = rx.recv().ok()?;
        (y == y0).then_some(plane)
    }
}

impl stream::BandSource for Received {
    fn width(&self) -> usize {
        self.width
    }
    fn height(&self) -> usize {
        self.height
    }
    fn band_rgb(&self, y0: usize, out: &mut [Vec3]) {
        match self.next(y0) {
            Some(Plane::Rgb(v)) if v.len() == out.len() => out.copy_from_slice(&v),
            // The driver stopped (its error is reported): NaN makes the
            // writer fail too, so the file is never committed.
            _ => out.fill(Vec3::NAN),
        }
    }
    fn band_scalar(&self, y0: usize, out: &mut [f32]) {
        match self.next(y0) {
            Some(Plane::Scalar(v)) if v.len() == out.len() => out.copy_from_slice(&v),
            _ => out.fill(f32::NAN),
        }
    }
}

/// The result of a set bake: per map, its clip count (PNG maps only).
pub struct Baked {
    /// `(map index, clip)` for every PNG map.
    pub clips: Vec<(usize, Clip)>,
    /// The files, written and closed, waiting to be renamed.
    pub files: Vec<crate::output::PendingFile>,
    /// The range each scalar output (by program output index) was
    /// normalised from (`--normalize`).
    pub normalized: Vec<(usize, f32, f32)>,
}

/// Bakes every map of `maps` (output `k` of `program` is `maps[k]`) over
/// `bake`'s image in one pass, into `files` (one per map, in order).
///
/// # Errors
/// The first map's write, encode or non-finite error (every file is then
/// dropped: nothing is written).
pub fn bake(
    program: &Program,
    bake: &Bake,
    maps: &[Map],
    files: Vec<AtomicFile>,
    normalize: Normalize,
    progress: &indicatif::ProgressBar,
) -> Result<Baked, CliError> {
    let (w, h) = (bake.width(), bake.height());
    let rows = stream::exr_band_rows(w);
    let bands: Vec<(usize, usize)> = (0..h)
        .step_by(rows.max(1))
        .map(|y| (y, rows.min(h - y)))
        .collect();
    let empty: Vec<Plane> = program.outputs().iter().map(Plane::for_output).collect();
    // --normalize: each scalar output's range.
    let scalar: Vec<bool> = program.outputs().iter().map(|o| !o.is_color()).collect();
    let ranges: Vec<Option<(f32, f32)>> = match normalize {
        Normalize::Off => vec![None; scalar.len()],
        Normalize::Range(lo, hi) => scalar.iter().map(|s| s.then_some((lo, hi))).collect(),
        Normalize::Measured => {
            let mut range = vec![(f32::INFINITY, f32::NEG_INFINITY); scalar.len()];
            let mut planes = empty.clone();
            for &(y0, n) in &bands {
                bake.band_set(y0, n, &mut planes);
                progress.inc(n as u64);
                for (r, p) in range.iter_mut().zip(&planes) {
                    if let Plane::Scalar(_) = p {
                        let c = Clip::of_plane(p);
                        *r = (r.0.min(c.min), r.1.max(c.max));
                    }
                }
            }
            scalar
                .iter()
                .zip(range)
                .map(|(s, r)| (*s && r.0 <= r.1).then_some(r))
                .collect()
        }
    };
    let mut files = files;
    let result = std::thread::scope(|scope| -> Result<Vec<Clip>, CliError> {
        let mut sinks = Vec::with_capacity(maps.len());
        let mut threads = Vec::new();
        for (k, (map, file)) in maps.iter().zip(files.iter_mut()).enumerate() {
            let path = map.path.clone();
            sinks.push(match map.format {
                Format::Png => {
                    let layout = Layout {
                        channels: map.channels() as u8,
                        depth: map.depth,
                        srgb: map.enc == Encoding::Color,
                    };
                    let png = PngStream::new(file, w as u32, h as u32, layout)
                        .map_err(|e| stream::png_error(&path, e))?;
                    Sink::Png {
                        png,
                        path,
                        layout,
                        bytes: Vec::new(),
                        clip: Clip::EMPTY,
                    }
                }
                Format::Npy => Sink::Npy(NpyStream::new(file, map.enc, w, h, 1)?),
                Format::Exr => {
                    let (tx, rx) = mpsc::sync_channel(1);
                    let enc = map.enc;
                    threads.push((
                        k,
                        scope.spawn(move || {
                            let src = Received {
                                width: w,
                                height: h,
                                rx: std::sync::Mutex::new(rx),
                            };
                            stream::write_exr(&src, enc, file, &|_| {})
                        }),
                    ));
                    Sink::Exr(Some(tx))
                }
            });
        }
        // Band k is pushed to every sink while band k + 1 is evaluated.
        let eval = |y0: usize, n: usize, planes: &mut Vec<Plane>| {
            bake.band_set(y0, n, planes);
            for (p, r) in planes.iter_mut().zip(&ranges) {
                if let (Plane::Scalar(v), Some((lo, hi))) = (p, r) {
                    let span = hi - lo;
                    let inv = if span > 0.0 { 1.0 / span } else { 0.0 };
                    v.par_iter_mut().for_each(|x| *x = (*x - lo) * inv);
                }
            }
        };
        let mut cur = empty.clone();
        let mut next = empty.clone();
        if let Some(&(y0, n)) = bands.first() {
            eval(y0, n, &mut cur);
        }
        let mut failed = None;
        for (i, &(y0, n)) in bands.iter().enumerate() {
            let following = bands.get(i + 1).copied();
            let (pushed, ()) = rayon::join(
                || -> Result<(), CliError> {
                    for (sink, map) in sinks.iter_mut().zip(maps) {
                        let packed;
                        let rows = match &map.source {
                            Source::Output(o) => Rows::Plane(&cur[*o]),
                            Source::Packed(p) => {
                                packed = pack(p, &cur, n * w);
                                Rows::Packed(&packed, p.len())
                            }
                        };
                        sink.push(y0, w, &rows)?;
                    }
                    Ok(())
                },
                || {
                    if let Some((y1, n1)) = following {
                        eval(y1, n1, &mut next);
                    }
                },
            );
            if let Err(e) = pushed {
                failed = Some(e);
                break;
            }
            progress.inc(n as u64);
            std::mem::swap(&mut cur, &mut next);
        }
        let mut clips = vec![Clip::EMPTY; maps.len()];
        for (k, sink) in sinks.into_iter().enumerate() {
            match sink {
                Sink::Png { png, clip, .. } => {
                    clips[k] = clip;
                    if failed.is_none() {
                        if let Err(e) = png.finish() {
                            failed = Some(stream::png_error(&maps[k].path, e));
                        }
                    }
                }
                Sink::Npy(_) => {}
                // Dropping the sender ends a thread still waiting.
                Sink::Exr(tx) => drop(tx),
            }
        }
        for (k, t) in threads {
            let r = t.join().unwrap_or_else(|_| {
                Err(CliError::Encode {
                    path: maps[k].path.clone(),
                    message: "the EXR writer stopped unexpectedly".into(),
                })
            });
            if let (Err(e), None) = (r, &failed) {
                failed = Some(e);
            }
        }
        match failed {
            Some(e) => Err(e),
            None => Ok(clips),
        }
    });
    let clips = result?;
    let files = files
        .into_iter()
        .map(AtomicFile::into_pending)
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Baked {
        clips: maps
            .iter()
            .enumerate()
            .filter(|(_, m)| m.format == Format::Png)
            .map(|(k, _)| (k, clips[k]))
            .collect(),
        files,
        normalized: ranges
            .iter()
            .enumerate()
            .filter_map(|(k, r)| r.map(|(lo, hi)| (k, lo, hi)))
            .collect(),
    })
}

/// Warns on stderr about every PNG map that clipped more than
/// [`CLIP_WARN`] of its pixels, naming the output, the file and the
/// range; with `strict` that is an error instead.
///
/// # Errors
/// [`CliError::Clipped`] for the first such map under `strict`.
pub fn report_clipping(
    maps: &[Map],
    clips: &[(usize, Clip)],
    strict: bool,
) -> Result<(), CliError> {
    for &(k, c) in clips {
        report_clip(&maps[k].name, &maps[k].path, c, strict)?;
    }
    Ok(())
}

/// [`report_clipping`] for one map (or, for an animation, all its
/// frames together) named `output`, written to `path`.
///
/// # Errors
/// [`CliError::Clipped`] when `c` clipped more than [`CLIP_WARN`] of its
/// pixels under `strict`.
pub fn report_clip(
    output: &str,
    path: &std::path::Path,
    c: Clip,
    strict: bool,
) -> Result<(), CliError> {
    if c.fraction() <= CLIP_WARN {
        return Ok(());
    }
    let range = if c.min <= c.max {
        format!("{}..{}", short(c.min), short(c.max))
    } else {
        "no finite value".to_owned()
    };
    let e = CliError::Clipped {
        output: output.to_owned(),
        path: path.to_path_buf(),
        percent: format!("{:.1}", 100.0 * c.fraction()),
        range,
    };
    if strict {
        return Err(e);
    }
    crate::console::note!("warning: {e} (--strict makes this an error)");
    Ok(())
}

/// A running [`Clip`] count that several threads (or frames) add to.
#[derive(Debug)]
pub struct ClipTotal(std::sync::Mutex<Clip>);

impl Default for ClipTotal {
    fn default() -> Self {
        ClipTotal(std::sync::Mutex::new(Clip::EMPTY))
    }
}

impl ClipTotal {
    /// What was added so far.
    #[must_use]
    pub fn get(&self) -> Clip {
        *self
            .0
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    fn add(&self, c: Clip) {
        let mut m = self
            .0
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        *m = m.join(c);
    }
}

/// A band source that adds what its values clip to a [`ClipTotal`] as
/// they are read: the animation bakes wrap each PNG frame in one, all
/// frames counting into one total. Its bytes are those of the source (the
/// default [`BandSource::band_bytes`] encodes the counted values).
pub struct Counting<'a> {
    src: &'a dyn BandSource,
    total: &'a ClipTotal,
}

impl<'a> Counting<'a> {
    /// Counts what `src` clips into `total`.
    #[must_use]
    pub fn new(src: &'a dyn BandSource, total: &'a ClipTotal) -> Self {
        Counting { src, total }
    }
}

impl BandSource for Counting<'_> {
    fn width(&self) -> usize {
        self.src.width()
    }
    fn height(&self) -> usize {
        self.src.height()
    }
    fn slices(&self) -> usize {
        self.src.slices()
    }
    fn band_rgb(&self, y0: usize, out: &mut [Vec3]) {
        self.src.band_rgb(y0, out);
        self.total.add(Clip::of_rgb(out));
    }
    fn band_scalar(&self, y0: usize, out: &mut [f32]) {
        self.src.band_scalar(y0, out);
        self.total.add(Clip::of_scalars(out));
    }
}

/// `v` with three decimals, trailing zeros dropped (`-0.545`, `6.2`, `1`).
#[must_use]
pub fn short(v: f32) -> String {
    let t = format!("{v:.3}");
    let t = t.trim_end_matches('0').trim_end_matches('.');
    if t == "-0" {
        "0".into()
    } else {
        t.into()
    }
}
