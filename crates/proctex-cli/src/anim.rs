//! Animation bakes: `proctex bake NAME --frames N --time T0..T1 -o
//! 'frame_{:04}.png'` (an image sequence), `-o anim.png` (an animated PNG),
//! `--loop` (a seamless loop) and `--time T` (one frame at time T).
//!
//! Frame `i` of `N` is at `T0 + (T1 - T0) * i / N`: the end is excluded, so
//! `N` frames of a loop over `T0..T1` are one period and frame `N` (the next
//! loop's first) equals frame 0 exactly ([`proctex_graph::time`]). Every
//! frame of a sequence is written to a temporary file beside its target,
//! and only when all are complete are they renamed into place: a failed
//! bake leaves no partial set.

use crate::error::CliError;
use crate::output::{AtomicFile, PendingFile};
use crate::stream::Format;
use proctex_graph::time::{time_uses, Frames};
use proctex_graph::Graph;
use std::path::{Path, PathBuf};

/// The most frames one bake writes (files of a sequence, or APNG frames).
pub const MAX_FRAMES: u32 = 100_000;
/// Default frames per second of an animated PNG.
pub const DEFAULT_FPS: f64 = 30.0;

/// What the animation options ask for, checked.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The frames and their times.
    pub frames: Frames,
    /// Where they go.
    pub output: Output,
}

/// Where the frames of a [`Plan`] go.
#[derive(Clone, Debug, PartialEq)]
pub enum Output {
    /// One image file (one frame).
    Single(PathBuf),
    /// One file a frame, named by a template.
    Sequence(Template),
    /// An animated PNG with this frame delay (seconds as `num / den`).
    Apng(PathBuf, (u16, u16)),
}

/// The animation options as given on the command line.
#[derive(Clone, Debug, Default)]
pub struct Options<'a> {
    /// `--frames N`.
    pub frames: Option<u32>,
    /// `--time T` or `--time T0..T1`.
    pub time: Option<&'a str>,
    /// `--loop`.
    pub looped: bool,
    /// `--fps F`.
    pub fps: Option<f64>,
}

impl Options<'_> {
    /// Whether any animation option is given (else a plain bake).
    #[must_use]
    pub fn any(&self) -> bool {
        self.frames.is_some() || self.time.is_some() || self.looped || self.fps.is_some()
    }
}

fn bad(option: &'static str, message: impl Into<String>) -> CliError {
    CliError::Invalid {
        option,
        message: message.into(),
    }
}

/// `--time`: `T` or `T0..T1` (finite, `T0 < T1`).
fn parse_time(s: &str) -> Result<(f64, Option<f64>), CliError> {
    let num = |t: &str| -> Result<f64, CliError> {
        let v: f64 = t.trim().parse().map_err(|_| {
            bad(
                "--time",
                format!("'{s}' is not T or T0..T1 (numbers, e.g. 0..2.5)"),
            )
        })?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(bad("--time", format!("'{s}': times must be finite")))
        }
    };
    match s.split_once("..") {
        None => Ok((num(s)?, None)),
        Some((a, b)) => {
            let (t0, t1) = (num(a)?, num(b)?);
            if t1 <= t0 {
                return Err(bad(
                    "--time",
                    format!(
                        "'{s}': the range is {} (T1 must be greater than T0)",
                        if t1 == t0 { "empty" } else { "inverted" }
                    ),
                ));
            }
            if !(t1 - t0).is_finite() {
                return Err(bad("--time", format!("'{s}': the range is too wide")));
            }
            Ok((t0, Some(t1)))
        }
    }
}

/// `--fps` as an APNG frame delay `(num, den)` seconds: `1 / fps` exactly
/// for whole fps, else to a thousandth of a frame per second.
fn frame_delay(fps: f64) -> Result<(u16, u16), CliError> {
    if !(0.001..=1000.0).contains(&fps) {
        return Err(bad(
            "--fps",
            format!("{fps} is not in [0.001, 1000] frames per second"),
        ));
    }
    if fps.fract() == 0.0 {
        return Ok((1, fps as u16));
    }
    let (num, den) = if fps * 1000.0 <= 65_535.0 {
        (1000, (fps * 1000.0).round())
    } else {
        (100, (fps * 100.0).round())
    };
    Ok((num, den.max(1.0) as u16))
}

/// Checks the animation options against the output path and the
/// description (which must read the time for several frames or a loop, and
/// may read it only as a 4D node's `w` for a loop).
///
/// # Errors
/// [`CliError::Invalid`] naming the option: `--frames 0` or too many, a
/// malformed, non-finite, empty or inverted `--time`, a single time with
/// several frames or a loop, `--fps` without an animated PNG, several
/// frames into a non-PNG file without a `{}` template, a bad template, a
/// description without a time input, a loop over a plain scalar time use.
pub fn plan(opts: &Options, out: &Path, graph: &Graph) -> Result<Plan, CliError> {
    let count = opts.frames.unwrap_or(1);
    if count == 0 {
        return Err(bad("--frames", "0 frames: give at least 1"));
    }
    if count > MAX_FRAMES {
        return Err(bad(
            "--frames",
            format!("{count} frames: at most {MAX_FRAMES}"),
        ));
    }
    let (t0, t1) = match opts.time.map(parse_time).transpose()? {
        None => (0.0, Some(1.0)),
        Some(t) => t,
    };
    let t1 = match t1 {
        Some(t1) => t1,
        None if count > 1 => {
            return Err(bad(
                "--time",
                format!("{count} frames need a time range T0..T1, not a single time"),
            ))
        }
        None if opts.looped => {
            return Err(bad(
                "--loop",
                "a loop needs a time range T0..T1 (its period), not a single time",
            ))
        }
        // One frame: T0 itself (the range end is never sampled).
        None => t0 + 1.0,
    };
    let frames = Frames {
        t0,
        t1,
        count,
        looped: opts.looped,
    };
    let uses = time_uses(graph);
    if (count > 1 || opts.looped) && uses.is_empty() {
        return Err(bad(
            if opts.looped { "--loop" } else { "--frames" },
            format!(
                "'{}' has no time input, so every frame would be the same; give a noise node `w = \"time\"`",
                graph.file
            ),
        ));
    }
    if opts.looped {
        if let Some(u) = uses.iter().find(|u| !u.as_w) {
            return Err(bad(
                "--loop",
                format!(
                    "node `{}` reads the time at `{}`: only a noise node's `w` can loop (the time goes round a circle through (z, w)); use `w = \"time\"` there or bake without --loop",
                    u.node, u.key
                ),
            ));
        }
    }
    let template = Template::parse(out)?;
    let apng = template.is_none() && count > 1;
    if opts.fps.is_some() && !apng {
        return Err(bad(
            "--fps",
            "only an animated PNG has a frame rate (-o NAME.png without {} and --frames above 1)",
        ));
    }
    let output = match template {
        Some(t) => Output::Sequence(t),
        None if apng => {
            if Format::of(out)? != Format::Png {
                return Err(bad(
                    "-o",
                    format!(
                        "'{}': {count} frames need a file name template with {{}} (e.g. frame_{{:04}}.exr), or an animated .png",
                        out.display()
                    ),
                ));
            }
            Output::Apng(
                out.to_path_buf(),
                frame_delay(opts.fps.unwrap_or(DEFAULT_FPS))?,
            )
        }
        None => Output::Single(out.to_path_buf()),
    };
    Ok(Plan { frames, output })
}

/// An output file name with one frame-number placeholder: `{}` (the
/// number) or `{:0N}` (zero-padded to `N` digits, `N` 1..=9) in the file
/// name (not the folder).
#[derive(Clone, Debug, PartialEq)]
pub struct Template {
    dir: PathBuf,
    before: String,
    after: String,
    width: usize,
}

impl Template {
    /// The template in `path`, or None when its file name has no `{` or
    /// `}`.
    ///
    /// # Errors
    /// [`CliError::Invalid`] naming `-o` for a placeholder other than `{}`
    /// / `{:0N}`, several placeholders, or braces in the folder.
    pub fn parse(path: &Path) -> Result<Option<Template>, CliError> {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        if dir.to_string_lossy().contains(['{', '}']) {
            return Err(bad(
                "-o",
                format!(
                    "'{}': the frame number {{}} belongs in the file name, not the folder",
                    path.display()
                ),
            ));
        }
        if !name.contains(['{', '}']) {
            return Ok(None);
        }
        let invalid = || {
            bad(
                "-o",
                format!(
                    "'{}': a frame template has one {{}} or {{:0N}} (N digits, 1 to 9), e.g. frame_{{:04}}.png",
                    path.display()
                ),
            )
        };
        let (before, rest) = name.split_once('{').ok_or_else(invalid)?;
        let (spec, after) = rest.split_once('}').ok_or_else(invalid)?;
        if before.contains('}') || after.contains(['{', '}']) {
            return Err(invalid());
        }
        let width = match spec {
            "" => 0,
            s => {
                let digits = s.strip_prefix(":0").ok_or_else(invalid)?;
                match digits.parse::<usize>() {
                    Ok(n) if (1..=9).contains(&n) && digits.len() == 1 => n,
                    _ => return Err(invalid()),
                }
            }
        };
        let t = Template {
            dir,
            before: before.to_owned(),
            after: after.to_owned(),
            width,
        };
        Format::of(&t.path(0))?;
        Ok(Some(t))
    }

    /// The template itself, as given (`out/frame_{:04}.png`), for messages.
    #[must_use]
    pub fn path_pattern(&self) -> PathBuf {
        let spec = if self.width == 0 {
            String::new()
        } else {
            format!(":0{}", self.width)
        };
        self.dir
            .join(format!("{}{{{spec}}}{}", self.before, self.after))
    }

    /// The file of frame `i`.
    #[must_use]
    pub fn path(&self, i: u32) -> PathBuf {
        self.dir.join(format!(
            "{}{:0w$}{}",
            self.before,
            i,
            self.after,
            w = self.width
        ))
    }
}

/// Writes `count` files: `write(i, file)` fills frame `i`'s temporary file.
/// When every frame succeeded, the synced temporaries are returned for the
/// caller to rename ([`PendingFile::rename`]) once its last checks pass;
/// on an error (or when the caller drops them) every temporary file is
/// removed and no target is touched.
///
/// # Errors
/// The first error of `write` or of creating or syncing a file.
pub fn write_sequence(
    template: &Template,
    count: u32,
    mut write: impl FnMut(u32, &mut AtomicFile) -> Result<(), CliError>,
) -> Result<Vec<PendingFile>, CliError> {
    // A target that can never be renamed over (a folder) fails before any
    // frame is evaluated, so the renames at the end cannot stop halfway.
    for i in 0..count {
        let p = template.path(i);
        if p.is_dir() {
            return Err(CliError::Write {
                path: p,
                source: std::io::Error::other("is a folder"),
            });
        }
    }
    let mut done: Vec<PendingFile> = Vec::with_capacity(count as usize);
    for i in 0..count {
        let mut f = AtomicFile::create(&template.path(i))?;
        write(i, &mut f)?;
        done.push(f.into_pending()?);
    }
    Ok(done)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn templates_name_frames() {
        let t = Template::parse(Path::new("out/frame_{:04}.png"))
            .unwrap()
            .unwrap();
        assert_eq!(t.path(7), Path::new("out/frame_0007.png"));
        assert_eq!(t.path(12345), Path::new("out/frame_12345.png"));
        assert_eq!(t.path_pattern(), Path::new("out/frame_{:04}.png"));
        let t = Template::parse(Path::new("f{}.exr")).unwrap().unwrap();
        assert_eq!(t.path(3), Path::new("f3.exr"));
        assert_eq!(t.path_pattern(), Path::new("f{}.exr"));
        assert!(Template::parse(Path::new("anim.png")).unwrap().is_none());
        for bad in [
            "f{x}.png",
            "f{:4}.png",
            "f{:010}.png",
            "f{}{}.png",
            "f{.png",
            "f}.png",
            "d{}/f{}.png",
            "f{}.txt",
        ] {
            assert!(Template::parse(Path::new(bad)).is_err(), "{bad}");
        }
    }

    #[test]
    fn times_and_rates_are_checked() {
        assert_eq!(parse_time("0..2.5").unwrap(), (0.0, Some(2.5)));
        assert_eq!(parse_time("-1").unwrap(), (-1.0, None));
        assert_eq!(parse_time("-2..-1").unwrap(), (-2.0, Some(-1.0)));
        for s in ["1..0", "1..1", "nan..1", "0..inf", "x", "0..", "..1", ""] {
            assert!(parse_time(s).is_err(), "{s}");
        }
        assert_eq!(frame_delay(30.0).unwrap(), (1, 30));
        assert_eq!(frame_delay(29.97).unwrap(), (1000, 29_970));
        assert_eq!(frame_delay(0.5).unwrap(), (1000, 500));
        assert_eq!(frame_delay(120.5).unwrap(), (100, 12_050));
        for f in [0.0, -1.0, f64::NAN, 1e4] {
            assert!(frame_delay(f).is_err(), "{f}");
        }
    }
}
