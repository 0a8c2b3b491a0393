//! # proctex-serve: the live playground behind `proctex serve`
//!
//! A local web app: a description in a code editor, its preview updated as
//! you type, errors underlined where `proctex bake` would report them, a
//! parameter panel built from the node metadata, histogram, probe,
//! spectrum and 3D views, presets, export and (in file mode) a watched,
//! atomically saved file.
//!
//! Stages of one edit: the page sends the text and options
//! ([`texture::TexReq`]) with its session and an edit generation →
//! [`texture::parse`] (the graph crate's checked parser plus the server's
//! own checks) → [`texture::Cache`] (compiled [`proctex_graph::Program`]s of
//! the session's last edits) → [`preview::render`] (rows in parallel, each
//! row checking its [`cancel::Token`]) → RGBA and statistics back to the
//! page. [`http::Policy`] admits requests first; see its docs for the
//! security model.
//!
//! ```no_run
//! use proctex_serve::{Config, Server, Source};
//! # struct NoExport;
//! # impl proctex_serve::export::Exporter for NoExport {
//! #     fn export(&self, _: &proctex_serve::export::ExportJob)
//! #         -> Result<Vec<u8>, proctex_serve::export::ExportError> {
//! #         Err(proctex_serve::export::ExportError::Failed("no exports".into()))
//! #     }
//! # }
//! let server = Server::bind(Config::new(Source::Preset("marble".into()), std::sync::Arc::new(NoExport)))?;
//! println!("{}", server.url());
//! server.run();
//! # Ok::<(), proctex_serve::ServeError>(())
//! ```

#![warn(missing_docs)]

mod api;
pub mod assets;
pub mod cancel;
pub mod diag;
pub mod edit;
pub mod export;
pub mod file;
pub mod http;
pub mod nodes;
pub mod paths;
pub mod preview;
pub mod render3d;
pub mod spectrum;
pub mod texture;

use std::net::{IpAddr, Ipv4Addr, SocketAddr, TcpListener};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// The port tried first when none is given.
pub const DEFAULT_PORT: u16 = 7878;
/// How many ports after [`DEFAULT_PORT`] are tried when it is taken.
pub const PORT_TRIES: u16 = 20;
/// Threads that take requests (renders run on the rayon pool).
const WORKERS: usize = 8;

/// What the server shows.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Source {
    /// A built-in preset (nothing is written anywhere).
    Preset(String),
    /// A description file: watched and saved in place.
    File(PathBuf),
}

/// The server's limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Largest request body, in bytes.
    pub body_bytes: usize,
    /// Largest preview side, in pixels.
    pub preview_side: u32,
    /// Largest export side, in pixels (bigger images: the shown command).
    pub export_side: u32,
    /// Time allowed per preview render (2D, 3D pass, spectrum, probe).
    pub time: Duration,
    /// Time allowed per export.
    pub export_time: Duration,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            body_bytes: 1 << 20,
            preview_side: 2048,
            export_side: 4096,
            time: Duration::from_secs(10),
            export_time: Duration::from_secs(60),
        }
    }
}

/// How to start the server.
#[derive(Clone)]
pub struct Config {
    /// The description shown at start.
    pub source: Source,
    /// The address to bind (default 127.0.0.1).
    pub host: IpAddr,
    /// The port (None: [`DEFAULT_PORT`] or the next free one; Some(0): any
    /// free port).
    pub port: Option<u16>,
    /// Render threads (0: all cores).
    pub threads: usize,
    /// Limits.
    pub limits: Limits,
    /// Writes exports (the `proctex` binary's encoders).
    pub exporter: Arc<dyn export::Exporter>,
}

impl Config {
    /// Loopback, the default port, all cores, default limits.
    #[must_use]
    pub fn new(source: Source, exporter: Arc<dyn export::Exporter>) -> Config {
        Config {
            source,
            host: IpAddr::V4(Ipv4Addr::LOCALHOST),
            port: None,
            threads: 0,
            limits: Limits::default(),
            exporter,
        }
    }
}

/// Why the server could not start.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ServeError {
    /// No such preset.
    #[error(transparent)]
    Preset(#[from] proctex_presets::PresetError),
    /// The description file cannot be served.
    #[error("cannot serve '{}': {source}", path.display())]
    Open {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The address cannot be bound.
    #[error("cannot listen on {addr}: {source}")]
    Bind {
        /// The address (the last one tried).
        addr: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The thread pool cannot be built.
    #[error("cannot start {threads} render threads: {message}")]
    Threads {
        /// Threads asked for.
        threads: usize,
        /// The cause.
        message: String,
    },
}

/// A bound server, not yet answering.
pub struct Server {
    app: Arc<api::App>,
    http: Arc<tiny_http::Server>,
    addr: SocketAddr,
}

/// A server running in background threads (see [`Server::spawn`]).
pub struct Handle {
    http: Arc<tiny_http::Server>,
    stop: Arc<AtomicBool>,
    threads: Vec<std::thread::JoinHandle<()>>,
    addr: SocketAddr,
}

fn bind(host: IpAddr, port: Option<u16>) -> Result<TcpListener, ServeError> {
    let ports: Vec<u16> = match port {
        Some(p) => vec![p],
        None => (0..=PORT_TRIES)
            .filter_map(|k| DEFAULT_PORT.checked_add(k))
            .collect(),
    };
    let mut last = None;
    for p in ports {
        match TcpListener::bind(SocketAddr::new(host, p)) {
            Ok(l) => return Ok(l),
            Err(e) => last = Some((SocketAddr::new(host, p), e)),
        }
    }
    let (addr, source) = last.unwrap_or_else(|| {
        (
            SocketAddr::new(host, DEFAULT_PORT),
            std::io::Error::other("no port to try"),
        )
    });
    Err(ServeError::Bind {
        addr: addr.to_string(),
        source,
    })
}

impl Server {
    /// Loads the source and binds the address.
    ///
    /// # Errors
    /// [`ServeError`] for an unknown preset, an unreadable file, a port in
    /// use (or all the default ports in use), or a thread-pool failure.
    pub fn bind(cfg: Config) -> Result<Server, ServeError> {
        let doc = match &cfg.source {
            Source::Preset(name) => {
                let p = proctex_presets::find(name)?;
                let text = proctex_presets::source(p.name).ok_or_else(|| {
                    proctex_presets::PresetError::Build {
                        name: p.name.into(),
                        message: "has no description file".into(),
                    }
                })?;
                api::Doc::Preset {
                    name: p.name.into(),
                    text: text.into(),
                }
            }
            Source::File(path) => api::Doc::File(file::Watched::open(path).map_err(|source| {
                ServeError::Open {
                    path: path.clone(),
                    source,
                }
            })?),
        };
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(cfg.threads)
            .thread_name(|i| format!("proctex-render-{i}"))
            .build()
            .map_err(|e| ServeError::Threads {
                threads: cfg.threads,
                message: e.to_string(),
            })?;
        let listener = bind(cfg.host, cfg.port)?;
        let addr = listener.local_addr().map_err(|source| ServeError::Bind {
            addr: cfg.host.to_string(),
            source,
        })?;
        let http = tiny_http::Server::from_listener(listener, None).map_err(|e| ServeError::Bind {
            addr: addr.to_string(),
            source: std::io::Error::other(e.to_string()),
        })?;
        let app = api::App::new(doc, pool, cfg.limits, cfg.exporter, addr);
        Ok(Server {
            app: Arc::new(app),
            http: Arc::new(http),
            addr,
        })
    }

    /// The bound address.
    #[must_use]
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// The page's URL (`http://127.0.0.1:7878/`).
    #[must_use]
    pub fn url(&self) -> String {
        let host = match self.addr.ip() {
            IpAddr::V6(v) => format!("[{v}]"),
            IpAddr::V4(v) => v.to_string(),
        };
        format!("http://{host}:{}/", self.addr.port())
    }

    /// Answers requests until the process ends.
    pub fn run(self) {
        let h = self.spawn();
        for t in h.threads {
            let _ = t.join();
        }
    }

    /// Answers requests on background threads.
    #[must_use]
    pub fn spawn(self) -> Handle {
        let stop = Arc::new(AtomicBool::new(false));
        let threads = (0..WORKERS)
            .map(|i| {
                let (http, app, stop) = (self.http.clone(), self.app.clone(), stop.clone());
                std::thread::Builder::new()
                    .name(format!("proctex-http-{i}"))
                    .spawn(move || {
                        while !stop.load(Ordering::SeqCst) {
                            match http.recv() {
                                Ok(rq) => app.handle(rq),
                                Err(_) => break,
                            }
                        }
                    })
                    .expect("spawning a request thread")
            })
            .collect();
        Handle {
            http: self.http,
            stop,
            threads,
            addr: self.addr,
        }
    }
}

impl Handle {
    /// The bound address.
    #[must_use]
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Stops answering and waits for the request threads.
    pub fn stop(self) {
        self.stop.store(true, Ordering::SeqCst);
        for _ in &self.threads {
            self.http.unblock();
        }
        for t in self.threads {
            let _ = t.join();
        }
    }
}
