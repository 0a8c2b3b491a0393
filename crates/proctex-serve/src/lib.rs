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
use std::sync::Arc;
use std::time::Duration;

/// The port tried first when none is given.
pub const DEFAULT_PORT: u16 = 7878;
/// How many ports after [`DEFAULT_PORT`] are tried when it is taken.
pub const PORT_TRIES: u16 = 20;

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
    listener: TcpListener,
    addr: SocketAddr,
}

/// A server running on a background thread (see [`Server::spawn`]).
pub struct Handle {
    stop: Arc<tokio::sync::Notify>,
    thread: Option<std::thread::JoinHandle<()>>,
    addr: SocketAddr,
}

fn bind(host: IpAddr, port: Option<u16>) -> Result<TcpListener, ServeError> {
    match port {
        Some(p) => bind_first(host, &[p]),
        None => bind_first(host, &ports_from(DEFAULT_PORT)),
    }
}

/// `first` and the [`PORT_TRIES`] ports after it (as far as `u16` goes).
fn ports_from(first: u16) -> Vec<u16> {
    (0..=PORT_TRIES)
        .filter_map(|k| first.checked_add(k))
        .collect()
}

/// The first of `ports` that can be bound.
fn bind_first(host: IpAddr, ports: &[u16]) -> Result<TcpListener, ServeError> {
    let mut last = None;
    for &p in ports {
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
                let text = p.source;
                api::Doc::Preset {
                    name: p.name.into(),
                    text: text.into(),
                }
            }
            Source::File(path) => {
                api::Doc::File(
                    file::Watched::open(path).map_err(|source| ServeError::Open {
                        path: path.clone(),
                        source,
                    })?,
                )
            }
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
        listener
            .set_nonblocking(true)
            .map_err(|source| ServeError::Bind {
                addr: addr.to_string(),
                source,
            })?;
        let app = api::App::new(doc, pool, cfg.limits, cfg.exporter, addr);
        Ok(Server {
            app: Arc::new(app),
            listener,
            addr,
        })
    }

    /// The bound address.
    #[must_use]
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// The page's URL (`http://127.0.0.1:7878/`); a server bound to every
    /// interface (`0.0.0.0`, `::`) is given by its loopback address.
    #[must_use]
    pub fn url(&self) -> String {
        let host = match self.addr.ip() {
            IpAddr::V6(v) if v.is_unspecified() => "[::1]".to_owned(),
            IpAddr::V6(v) => format!("[{v}]"),
            IpAddr::V4(v) if v.is_unspecified() => Ipv4Addr::LOCALHOST.to_string(),
            IpAddr::V4(v) => v.to_string(),
        };
        format!("http://{host}:{}/", self.addr.port())
    }

    /// Answers requests until the process ends.
    pub fn run(self) {
        let mut h = self.spawn();
        if let Some(t) = h.thread.take() {
            let _ = t.join();
        }
    }

    /// Answers requests on a background thread (an I/O runtime with two
    /// threads; each request's work runs on a blocking thread, renders on
    /// the rayon pool).
    #[must_use]
    pub fn spawn(self) -> Handle {
        let stop = Arc::new(tokio::sync::Notify::new());
        let (app, listener, addr) = (self.app, self.listener, self.addr);
        let notified = stop.clone();
        let thread = std::thread::Builder::new()
            .name("proctex-http".into())
            .spawn(move || {
                let rt = tokio::runtime::Builder::new_multi_thread()
                    .worker_threads(IO_THREADS)
                    .thread_name("proctex-http")
                    .enable_all()
                    .build();
                match rt {
                    Ok(rt) => rt.block_on(serve(app, listener, notified)),
                    Err(e) => eprintln!("error: cannot start the HTTP runtime: {e}"),
                }
            })
            .expect("spawning the HTTP thread");
        Handle {
            stop,
            thread: Some(thread),
            addr,
        }
    }
}

/// Threads of the I/O runtime.
const IO_THREADS: usize = 2;
/// Time a client has to send a request's headers.
const HEADER_TIMEOUT: Duration = Duration::from_secs(30);

async fn serve(app: Arc<api::App>, listener: TcpListener, stop: Arc<tokio::sync::Notify>) {
    let listener = match tokio::net::TcpListener::from_std(listener) {
        Ok(l) => l,
        Err(e) => return eprintln!("error: cannot listen: {e}"),
    };
    loop {
        let stream = tokio::select! {
            _ = stop.notified() => return,
            r = listener.accept() => match r {
                Ok((s, _)) => s,
                // Out of file descriptors and the like: wait and go on.
                Err(_) => {
                    tokio::time::sleep(Duration::from_millis(50)).await;
                    continue;
                }
            },
        };
        let app = app.clone();
        tokio::spawn(async move {
            let svc = hyper::service::service_fn(move |rq| {
                let app = app.clone();
                async move { Ok::<_, std::convert::Infallible>(answer(app, rq).await) }
            });
            let _ = hyper::server::conn::http1::Builder::new()
                .timer(hyper_util::rt::TokioTimer::new())
                .header_read_timeout(HEADER_TIMEOUT)
                .serve_connection(hyper_util::rt::TokioIo::new(stream), svc)
                .await;
        });
    }
}

/// One request: admitted or refused by the policy, its body read within
/// the limit, then routed on a blocking thread.
async fn answer(
    app: Arc<api::App>,
    rq: hyper::Request<hyper::body::Incoming>,
) -> hyper::Response<http_body_util::Full<bytes::Bytes>> {
    use http_body_util::BodyExt;
    let (parts, body) = rq.into_parts();
    if let Err(r) = app.policy().admit(&parts.method, &parts.headers) {
        return http::to_hyper(r);
    }
    let body = if parts.method == hyper::Method::POST {
        let limit = app.policy().body_limit;
        match http_body_util::Limited::new(body, limit).collect().await {
            Ok(b) => Some(b.to_bytes()),
            Err(e)
                if e.downcast_ref::<http_body_util::LengthLimitError>()
                    .is_some() =>
            {
                return http::to_hyper(app.policy().too_large());
            }
            Err(e) => {
                return http::to_hyper(http::Resp::error(
                    400,
                    format!("cannot read the request body: {e}"),
                ))
            }
        }
    } else {
        None
    };
    let path = parts.uri.path().to_owned();
    let method = parts.method;
    let r = tokio::task::spawn_blocking(move || app.route(&method, &path, body.as_deref()))
        .await
        .unwrap_or_else(|_| http::Resp::error(500, "internal error"));
    http::to_hyper(r)
}

impl Handle {
    /// The bound address.
    #[must_use]
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Stops accepting connections and waits for the server thread.
    pub fn stop(mut self) {
        self.stop.notify_one();
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_taken_port_moves_on_to_the_next_free_one() {
        let lo = IpAddr::V4(Ipv4Addr::LOCALHOST);
        // A port the system just gave out is taken; the one after it is
        // usually free (try a few starting points in case it is not).
        for _ in 0..20 {
            let busy = TcpListener::bind((lo, 0)).unwrap();
            let first = busy.local_addr().unwrap().port();
            if first >= u16::MAX - PORT_TRIES {
                continue;
            }
            let got = bind_first(lo, &ports_from(first)).unwrap();
            let port = got.local_addr().unwrap().port();
            assert!(
                port > first && port <= first + PORT_TRIES,
                "{first} -> {port}"
            );
            return;
        }
        panic!("no usable port range");
    }

    #[test]
    fn every_port_taken_is_an_error_naming_the_last() {
        let lo = IpAddr::V4(Ipv4Addr::LOCALHOST);
        let busy: Vec<TcpListener> = (0..3)
            .map(|_| TcpListener::bind((lo, 0)).unwrap())
            .collect();
        let ports: Vec<u16> = busy
            .iter()
            .map(|l| l.local_addr().unwrap().port())
            .collect();
        match bind_first(lo, &ports) {
            Err(ServeError::Bind { addr, .. }) => {
                assert_eq!(addr, format!("127.0.0.1:{}", ports[2]))
            }
            other => panic!("{:?}", other.map(|l| l.local_addr())),
        }
    }

    #[test]
    fn the_default_ports_are_a_fixed_run() {
        assert_eq!(ports_from(DEFAULT_PORT), (7878..=7898).collect::<Vec<_>>());
        assert_eq!(ports_from(u16::MAX - 1), vec![u16::MAX - 1, u16::MAX]);
    }
}
