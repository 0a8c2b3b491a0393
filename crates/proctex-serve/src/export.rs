//! Export: the bytes `proctex bake` (or `proctex normalmap`) would write,
//! and the command line that writes them.
//!
//! The encoders live with the command (`proctex-cli`), so the server does
//! not encode exports itself: the binary hands it an [`Exporter`] that runs
//! the command's own code path on the parsed description. The page offers
//! the download and shows [`command_line`] beside it.

use crate::cancel::{Stop, Token};
use crate::texture::NormalReq;
use proctex_graph::{Graph, GraphError};

/// An export file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Format {
    /// PNG, 8 or 16 bits a channel.
    Png,
    /// OpenEXR, 32-bit float, linear.
    Exr,
    /// NumPy `.npy`, f32, linear.
    Npy,
}

impl Format {
    /// The file extension (without the dot).
    #[must_use]
    pub fn ext(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Exr => "exr",
            Format::Npy => "npy",
        }
    }

    /// The MIME type of the download.
    #[must_use]
    pub fn mime(self) -> &'static str {
        match self {
            Format::Png => "image/png",
            Format::Exr => "image/x-exr",
            Format::Npy => "application/octet-stream",
        }
    }
}

/// One export, as the options of `proctex bake` / `proctex normalmap`.
pub struct ExportJob {
    /// The checked description (its `base_dir` set in file mode).
    pub graph: Graph,
    /// `--output` (for a normal map: the height output).
    pub output: Option<String>,
    /// A normal map of a height output instead (`proctex normalmap`).
    pub normal: Option<NormalReq>,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `--seed`.
    pub seed: u64,
    /// `--scale` (None: the description's own).
    pub scale: Option<f64>,
    /// `--tileable`.
    pub tileable: bool,
    /// The file format.
    pub format: Format,
    /// `--depth` for PNG (None: the command's default).
    pub depth: Option<u8>,
    /// Stops the export (time limit).
    pub token: Token,
}

/// Why an export failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExportError {
    /// The description does not compile for these options.
    #[error("{}", .0.summary())]
    Graph(Box<GraphError>),
    /// Stopped by the time limit.
    #[error("{0}")]
    Stopped(Stop),
    /// Anything else (an encoder error, a bad option), as a message.
    #[error("{0}")]
    Failed(String),
}

/// Writes exports. The `proctex` binary implements it with its own
/// encoders, so a download equals the file `proctex bake` writes.
pub trait Exporter: Send + Sync {
    /// The file's bytes.
    ///
    /// # Errors
    /// [`ExportError`].
    fn export(&self, job: &ExportJob) -> Result<Vec<u8>, ExportError>;
}

/// A file name made of safe characters only (`[A-Za-z0-9._-]`).
fn safe(s: &str) -> String {
    let t: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') {
                c
            } else {
                '-'
            }
        })
        .collect();
    let t = t.trim_matches(['.', '-']).to_owned();
    if t.is_empty() {
        "texture".into()
    } else {
        t
    }
}

/// The download's file name: the description's stem, the output and the
/// kind (`marble.png`, `rock-height.exr`, `rock-height-normal.png`).
#[must_use]
pub fn file_name(stem: &str, job: &JobOptions<'_>) -> String {
    let mut n = safe(stem);
    if let Some(o) = job.output {
        n.push('-');
        n.push_str(&safe(o));
    }
    if job.normal.is_some() {
        n.push_str("-normal");
    }
    format!("{n}.{}", job.format.ext())
}

/// The options that shape a command line (a view of [`ExportJob`]).
#[derive(Clone, Copy, Debug)]
pub struct JobOptions<'a> {
    /// `--output`.
    pub output: Option<&'a str>,
    /// A normal map.
    pub normal: Option<&'a NormalReq>,
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// Seed.
    pub seed: u64,
    /// `--scale`.
    pub scale: Option<f64>,
    /// `--tileable`.
    pub tileable: bool,
    /// Format.
    pub format: Format,
    /// `--depth`.
    pub depth: Option<u8>,
}

/// `s` quoted for a POSIX shell when it needs it.
#[must_use]
pub fn shell_quote(s: &str) -> String {
    let plain = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "._/=:,+-@%".contains(c));
    if plain {
        s.to_owned()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

/// The `proctex` command that writes `out` from `source` (a file path or a
/// preset name) with these options.
#[must_use]
pub fn command_line(source: &str, out: &str, o: &JobOptions<'_>) -> String {
    let mut a: Vec<String> = vec!["proctex".into()];
    a.push(
        if o.normal.is_some() {
            "normalmap"
        } else {
            "bake"
        }
        .into(),
    );
    a.push(shell_quote(source));
    a.push("-o".into());
    a.push(shell_quote(out));
    a.push("--size".into());
    a.push(format!("{}x{}", o.width, o.height));
    if o.seed != 0 {
        a.push("--seed".into());
        a.push(o.seed.to_string());
    }
    if let Some(s) = o.scale {
        a.push("--scale".into());
        a.push(s.to_string());
    }
    if o.tileable {
        a.push("--tileable".into());
    }
    if let Some(out) = o.output {
        a.push("--output-name".into());
        a.push(shell_quote(out));
    }
    if let Some(n) = o.normal {
        if n.strength != 1.0 {
            a.push("--strength".into());
            a.push(n.strength.to_string());
        }
        if n.convention != "opengl" {
            a.push("--convention".into());
            a.push(shell_quote(&n.convention));
        }
    }
    if let (Format::Png, Some(d)) = (o.format, o.depth) {
        a.push("--depth".into());
        a.push(d.to_string());
    }
    a.join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts() -> JobOptions<'static> {
        JobOptions {
            output: None,
            normal: None,
            width: 512,
            height: 256,
            seed: 0,
            scale: None,
            tileable: false,
            format: Format::Png,
            depth: None,
        }
    }

    #[test]
    fn the_minimal_command() {
        assert_eq!(
            command_line("marble", "marble.png", &opts()),
            "proctex bake marble -o marble.png --size 512x256"
        );
    }

    #[test]
    fn every_option_appears() {
        let n = NormalReq {
            height: None,
            strength: 2.5,
            convention: "directx".into(),
        };
        let o = JobOptions {
            output: Some("height"),
            normal: Some(&n),
            seed: 7,
            scale: Some(0.5),
            tileable: true,
            depth: Some(8),
            ..opts()
        };
        assert_eq!(
            command_line("my dir/rock.toml", "rock-height-normal.png", &o),
            "proctex normalmap 'my dir/rock.toml' -o rock-height-normal.png --size 512x256 --seed 7 --scale 0.5 --tileable --output-name height --strength 2.5 --convention directx --depth 8"
        );
        assert_eq!(file_name("rock", &o), "rock-height-normal.png");
    }

    #[test]
    fn quoting_and_names() {
        assert_eq!(shell_quote("it's"), r"'it'\''s'");
        assert_eq!(shell_quote(""), "''");
        assert_eq!(safe("../../etc/x y"), "etc-x-y");
        assert_eq!(safe("///"), "texture");
        assert_eq!(
            file_name(
                "marble",
                &JobOptions {
                    format: Format::Exr,
                    ..opts()
                }
            ),
            "marble.exr"
        );
    }
}
