//! `proctex serve`: the live playground (the `proctex-serve` crate), with
//! this binary's own encoders behind its export buttons, so a download is
//! byte for byte the file `proctex bake` / `proctex normalmap` writes.

use super::check_scale;
use crate::error::CliError;
use crate::output::AtomicFile;
use crate::stream::{BandSource, Format};
use crate::texture;
use glam::Vec3;
use proctex::encode::Layout;
use proctex_serve::cancel::Token;
use proctex_serve::export::{ExportError, ExportJob, Exporter};
use proctex_serve::{Config, Limits, ServeError, Server, Source};
use std::net::IpAddr;
use std::path::Path;
use std::sync::Arc;
use std::time::Duration;

/// Arguments of `proctex serve`.
///
/// Starts a local web app: the description in an editor, the preview
/// updated as you type, errors inline, a parameter panel, histogram, pixel
/// probe, spectrum and 3D views, presets and exports. With a FILE.toml the
/// file is watched (edits saved by another editor reload the page) and
/// Save writes it atomically. Everything the page needs is in the binary;
/// nothing is fetched from the network. Stop it with Ctrl-C.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A description file (FILE.toml: watched and saved in place) or a
    /// preset name (see `proctex list`; nothing is written). Default:
    /// marble.
    pub name: Option<String>,
    /// Port to listen on (default 7878, or the next free one up to 7898;
    /// 0: any free port). A port given here must be free.
    #[arg(long)]
    pub port: Option<u16>,
    /// Address to listen on. Anything but a loopback address makes the
    /// page, and the file it can save, reachable from the network (a
    /// warning is printed).
    #[arg(long, default_value = "127.0.0.1")]
    pub host: String,
    /// Open the page in the system browser.
    #[arg(long)]
    pub open: bool,
    /// Render threads (0 = all cores).
    #[arg(long, default_value_t = 0, value_parser = super::parse_threads)]
    pub threads: usize,
    /// Seconds allowed per preview render; a description that takes longer
    /// is cut off with a message (exports get six times as long).
    #[arg(long, default_value_t = 10.0)]
    pub time_limit: f64,
}

/// A bake that stops early (fills zeros) once its token stops, checking
/// every few rows, so an export past the time limit ends quickly.
struct Stoppable<'a> {
    bake: &'a proctex_graph::bake::Bake<'a>,
    token: &'a Token,
}

/// Rows evaluated between two checks of the token.
const CHECK_ROWS: usize = 16;

impl Stoppable<'_> {
    fn bands<T: Default + Clone>(
        &self,
        y0: usize,
        out: &mut [T],
        stride: usize,
        f: impl Fn(usize, &mut [T]),
    ) {
        for (k, chunk) in out.chunks_mut(CHECK_ROWS * stride.max(1)).enumerate() {
            if self.token.stop().is_some() {
                chunk.fill(T::default());
            } else {
                f(y0 + k * CHECK_ROWS, chunk);
            }
        }
    }
}

impl BandSource for Stoppable<'_> {
    fn width(&self) -> usize {
        self.bake.width()
    }
    fn height(&self) -> usize {
        self.bake.height()
    }
    fn band_rgb(&self, y0: usize, out: &mut [Vec3]) {
        self.bands(y0, out, self.width(), |y, o| self.bake.band_rgb(y, o));
    }
    fn band_scalar(&self, y0: usize, out: &mut [f32]) {
        self.bands(y0, out, self.width(), |y, o| self.bake.band_scalar(y, o));
    }
    fn band_bytes(&self, y0: usize, layout: Layout, out: &mut [u8]) {
        let stride = self.width() * layout.bytes_per_pixel();
        self.bands(y0, out, stride, |y, o| self.bake.band_bytes(y, layout, o));
    }
}

/// Exports through `bake`'s own path: the same graph preparation,
/// compilation and writer as `bake::run` and `normalmap::run`, into memory.
struct CliExporter;

fn failed(e: CliError) -> ExportError {
    match e {
        CliError::Graph(g) => ExportError::Graph(g),
        other => ExportError::Failed(other.chain_message()),
    }
}

impl Exporter for CliExporter {
    fn export(&self, job: &ExportJob) -> Result<Vec<u8>, ExportError> {
        let format = match job.format {
            proctex_serve::export::Format::Png => Format::Png,
            proctex_serve::export::Format::Exr => Format::Exr,
            proctex_serve::export::Format::Npy => Format::Npy,
        };
        let mut graph = job.graph.clone();
        let output = match &job.normal {
            Some(n) => Some(
                graph
                    .add_normal_map(job.output.as_deref(), n.strength, n.convention == "opengl")
                    .map_err(|e| ExportError::Graph(Box::new(e)))?,
            ),
            None => job.output.clone(),
        };
        let scale = check_scale(job.scale.unwrap_or(graph.scale)).map_err(failed)?;
        let frame = proctex::raster::Frame::of_image(scale, job.width, job.height);
        let program = texture::compile(
            &graph,
            output.as_deref(),
            job.seed,
            job.tileable.then_some(frame.size),
        )
        .map_err(failed)?;
        let name = format!("export.{}", job.format.ext());
        let (out, mem) = AtomicFile::in_memory(Path::new(&name));
        let bake = proctex_graph::bake::Bake::new(&program, job.width, job.height, frame);
        let src = Stoppable {
            bake: &bake,
            token: &job.token,
        };
        super::bake::write(&src, program.encoding(), format, job.depth, out, true)
            .map_err(failed)?;
        if let Some(stop) = job.token.stop() {
            return Err(ExportError::Stopped(stop));
        }
        mem.take()
            .ok_or_else(|| ExportError::Failed("the export produced no file".into()))
    }
}

fn open_browser(url: &str) {
    let cmd = if cfg!(target_os = "macos") {
        std::process::Command::new("open").arg(url).spawn()
    } else if cfg!(windows) {
        std::process::Command::new("cmd")
            .args(["/C", "start", "", url])
            .spawn()
    } else {
        std::process::Command::new("xdg-open").arg(url).spawn()
    };
    if let Err(e) = cmd {
        crate::console::note!("warning: cannot open a browser ({e}); open {url} yourself");
    }
}

/// Starts the server and answers requests until the process is stopped.
pub fn run(args: Args) -> Result<(), CliError> {
    let name = args.name.unwrap_or_else(|| "marble".into());
    let host: IpAddr = if args.host.eq_ignore_ascii_case("localhost") {
        IpAddr::from([127, 0, 0, 1])
    } else {
        args.host.parse().map_err(|_| CliError::Invalid {
            option: "--host",
            message: format!(
                "'{}' is not an IP address (e.g. 127.0.0.1 or ::1)",
                args.host
            ),
        })?
    };
    if !(args.time_limit.is_finite() && args.time_limit > 0.0 && args.time_limit <= 86_400.0) {
        return Err(CliError::Invalid {
            option: "--time-limit",
            message: format!("{} is not in (0, 86400] seconds", args.time_limit),
        });
    }
    let source = if texture::is_file(&name) {
        if !Path::new(&name).exists() {
            return Err(CliError::Invalid {
                option: "FILE",
                message: format!(
                    "'{name}' does not exist; start from a preset with `proctex show marble > {name}`"
                ),
            });
        }
        Source::File(name.clone().into())
    } else {
        Source::Preset(name.clone())
    };
    let time = Duration::from_secs_f64(args.time_limit);
    let cfg = Config {
        source,
        host,
        port: args.port,
        threads: args.threads,
        limits: Limits {
            time,
            export_time: time * 6,
            ..Limits::default()
        },
        exporter: Arc::new(CliExporter),
    };
    let server = Server::bind(cfg).map_err(|e| match e {
        ServeError::Preset(p) => CliError::Preset(p),
        ServeError::Open { path, source } => CliError::Read { path, source },
        ServeError::Bind { .. } => CliError::Invalid {
            option: "--port",
            message: e.to_string(),
        },
        other => CliError::Invalid {
            option: "--threads",
            message: other.to_string(),
        },
    })?;
    let url = server.url();
    if !host.is_loopback() {
        crate::console::note!(
            "warning: listening on {}: anyone who can reach this address can use the page{}",
            server.addr(),
            if texture::is_file(&name) {
                format!(" and overwrite '{name}'")
            } else {
                String::new()
            }
        );
    }
    crate::console::out(&format!("proctex serve: {url} ({name}; Ctrl-C to stop)\n"))?;
    if args.open {
        open_browser(&url);
    }
    server.run();
    Ok(())
}
