//! The routes: the embedded page, the JSON API and the binary image
//! frames. See `docs/serve.md` for the API.

use crate::cancel::{Channel, Stop, Token};
use crate::diag::Diagnostic;
use crate::export::{self, ExportError, ExportJob, Exporter, Format, JobOptions};
use crate::file::{SaveError, Watched};
use crate::http::{Policy, Resp};
use crate::texture::{self, Cache, Context, Encoding, Failure, NormalReq, TexReq};
use crate::{assets, edit, nodes, paths, preview, render3d, spectrum, Limits};
use serde::Deserialize;
use serde_json::{json, Value};
use std::collections::HashMap;
use std::net::SocketAddr;
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// What is served.
pub enum Doc {
    /// A preset: its name and description text.
    Preset {
        /// The preset's name.
        name: String,
        /// Its description file.
        text: String,
    },
    /// A watched file.
    File(Watched),
}

/// The 3D textures of one session's last edit.
type Tex3dEntry = (String, Arc<render3d::Textures>);

/// One browser tab.
#[derive(Default)]
struct Session {
    channels: Mutex<HashMap<&'static str, Arc<Channel>>>,
    cache: Cache,
    tex3d: Mutex<Option<Tex3dEntry>>,
}

/// Sessions kept at most (a new one past this drops the others).
const MAX_SESSIONS: usize = 64;

/// The server's state.
pub struct App {
    doc: Doc,
    file_name: String,
    pool: rayon::ThreadPool,
    limits: Limits,
    exporter: Arc<dyn Exporter>,
    policy: Policy,
    sessions: Mutex<HashMap<String, Arc<Session>>>,
    thumbs: Mutex<HashMap<String, Arc<Vec<u8>>>>,
    addr: SocketAddr,
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

fn bad(e: impl std::fmt::Display) -> Resp {
    Resp::error(400, e.to_string())
}

fn parse_body<T: serde::de::DeserializeOwned>(v: Value) -> Result<T, Resp> {
    serde_json::from_value(v).map_err(|e| bad(format!("bad request: {e}")))
}

fn stopped(s: Stop) -> Resp {
    match s {
        Stop::Superseded => Resp::json(409, &json!({"superseded": true, "error": s.to_string()})),
        Stop::TimedOut(_) => Resp::json(
            422,
            &json!({"timeout": true, "error": s.to_string(), "problems": []}),
        ),
    }
}

fn failure(f: Failure) -> Resp {
    match f {
        Failure::Problems(p) => Resp::json(422, &json!({ "problems": p })),
    }
}

fn ms(t: Instant) -> f64 {
    (t.elapsed().as_secs_f64() * 1e4).round() / 10.0
}

#[derive(Deserialize)]
struct ProbeReq {
    #[serde(flatten)]
    tex: TexReq,
    x: u32,
    y: u32,
}

#[derive(Deserialize)]
struct Render3dReq {
    #[serde(flatten)]
    tex: TexReq,
    #[serde(flatten)]
    opts: render3d::Options3d,
}

#[derive(Deserialize)]
struct ExportReq {
    #[serde(flatten)]
    tex: TexReq,
    format: Format,
    #[serde(default)]
    depth: Option<u8>,
}

#[derive(Deserialize)]
struct SetReq {
    text: String,
    node: String,
    param: String,
    value: Value,
}

#[derive(Deserialize)]
struct SaveReq {
    text: String,
    base: String,
}

impl App {
    pub fn new(
        doc: Doc,
        pool: rayon::ThreadPool,
        limits: Limits,
        exporter: Arc<dyn Exporter>,
        addr: SocketAddr,
    ) -> App {
        let file_name = match &doc {
            Doc::Preset { name, .. } => format!("{name}.toml"),
            Doc::File(w) => w.display().to_owned(),
        };
        App {
            doc,
            file_name,
            pool,
            limits,
            exporter,
            policy: Policy::new(addr, limits.body_bytes),
            sessions: Mutex::new(HashMap::new()),
            thumbs: Mutex::new(HashMap::new()),
            addr,
        }
    }

    fn ctx(&self) -> Context<'_> {
        Context {
            file: &self.file_name,
            dir: match &self.doc {
                Doc::File(w) => Some(w.dir()),
                Doc::Preset { .. } => None,
            },
            time_limit: self.limits.time.as_secs_f64(),
        }
    }

    /// The session named by the page (None for requests without one: curl).
    fn session(&self, id: Option<&str>) -> Option<Arc<Session>> {
        let id = id?;
        if id.is_empty()
            || id.len() > 64
            || !id
                .bytes()
                .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_')
        {
            return None;
        }
        let mut s = lock(&self.sessions);
        if !s.contains_key(id) && s.len() >= MAX_SESSIONS {
            s.clear();
        }
        Some(s.entry(id.to_owned()).or_default().clone())
    }

    /// A token for `req` on `channel` (a newer generation cancels it).
    fn token(
        &self,
        req: &TexReq,
        channel: &'static str,
    ) -> Result<(Option<Arc<Session>>, Token), Resp> {
        let s = self.session(req.session.as_deref());
        let t = match (&s, req.gen) {
            (Some(s), Some(gen)) => {
                let ch = lock(&s.channels).entry(channel).or_default().clone();
                ch.begin(gen, self.limits.time).map_err(stopped)?
            }
            _ => Token::timed(self.limits.time),
        };
        Ok((s, t))
    }

    fn compiled(
        &self,
        s: &Option<Arc<Session>>,
        req: &TexReq,
        w: u32,
        h: u32,
    ) -> Result<Arc<texture::Compiled>, Failure> {
        let ctx = self.ctx();
        match s {
            Some(s) => s.cache.get(&ctx, req, w, h),
            None => texture::compile(&ctx, req, w, h).map(Arc::new),
        }
    }

    /// The request policy (Host, Origin, body size).
    pub fn policy(&self) -> &Policy {
        &self.policy
    }

    /// Answers one admitted request: `body` is the POST body (already
    /// within the size limit).
    pub fn route(&self, method: &hyper::Method, path: &str, body: Option<&[u8]>) -> Resp {
        let t0 = Instant::now();
        let resp = match body {
            Some(b) if *method == hyper::Method::POST => match serde_json::from_slice(b) {
                Ok(v) => self.post(path, v),
                Err(e) => bad(format!("the body is not valid JSON: {e}")),
            },
            _ => self.get(path),
        };
        if std::env::var_os("PROCTEX_SERVE_LOG").is_some() {
            eprintln!(
                "{method} {path} -> {} ({} bytes, {:.1} ms)",
                resp.status,
                resp.body.len(),
                t0.elapsed().as_secs_f64() * 1e3
            );
        }
        resp
    }

    fn get(&self, path: &str) -> Resp {
        if let Some(a) = assets::find(path) {
            let r = Resp::bytes(200, a.mime, a.body.to_vec()).with("Cache-Control", "no-cache");
            return if a.path == "/" {
                r.with("Content-Security-Policy", assets::CSP)
            } else {
                r
            };
        }
        match path {
            "/api/state" => self.state(),
            "/api/nodes" => Resp::json(200, &nodes::all_specs()),
            "/api/presets" => {
                let list: Vec<Value> = proctex_presets::all()
                    .iter()
                    .filter(|p| proctex_presets::source(p.name).is_some())
                    .map(|p| json!({"name": p.name, "summary": p.summary}))
                    .collect();
                Resp::json(200, &Value::Array(list))
            }
            "/api/file" => match &self.doc {
                Doc::File(w) => Resp::json(200, &json!(w.poll())),
                Doc::Preset { .. } => Resp::error(404, "serving a preset: there is no file"),
            },
            _ => {
                if let Some(name) = path.strip_prefix("/api/presets/") {
                    return match proctex_presets::source(name) {
                        Some(text) => Resp::json(200, &json!({"name": name, "text": text})),
                        None => Resp::error(404, format!("no preset `{name}`")),
                    };
                }
                if let Some(name) = path
                    .strip_prefix("/api/thumb/")
                    .and_then(|n| n.strip_suffix(".png"))
                {
                    return self.thumbnail(name);
                }
                if let Some(rel) = path.strip_prefix("/files/") {
                    return self.file(rel);
                }
                Resp::error(404, format!("no such page: {path}"))
            }
        }
    }

    fn post(&self, path: &str, body: Value) -> Resp {
        let r = match path {
            "/api/preview" => parse_body(body).map(|b| self.preview(b)),
            "/api/probe" => parse_body(body).map(|b| self.probe(b)),
            "/api/spectrum" => parse_body(body).map(|b| self.spectrum(b)),
            "/api/render3d" => parse_body(body).map(|b| self.render3d(b)),
            "/api/set" => parse_body(body).map(|b| self.set(b)),
            "/api/save" => parse_body(body).map(|b| self.save(b)),
            "/api/export" => parse_body(body).map(|b| self.export(b)),
            "/api/command" => parse_body(body).map(|b| self.command(b)),
            _ => Ok(Resp::error(404, format!("no such endpoint: {path}"))),
        };
        r.unwrap_or_else(|e| e)
    }

    fn state(&self) -> Resp {
        let (mode, name, text, snap) = match &self.doc {
            Doc::Preset { name, text } => ("preset", name.clone(), text.clone(), None),
            Doc::File(w) => {
                let s = w.poll();
                (
                    "file",
                    w.display().to_owned(),
                    s.text.clone().unwrap_or_default(),
                    Some(s),
                )
            }
        };
        Resp::json(
            200,
            &json!({
                "mode": mode,
                "name": name,
                "file": self.file_name,
                "text": text,
                "disk": snap,
                "limits": {
                    "preview_side": self.limits.preview_side,
                    "export_side": self.limits.export_side,
                    "time": self.limits.time.as_secs_f64(),
                    "export_time": self.limits.export_time.as_secs_f64(),
                    "body_bytes": self.limits.body_bytes,
                },
                "threads": self.pool.current_num_threads(),
                "version": env!("CARGO_PKG_VERSION"),
                "address": self.addr.to_string(),
            }),
        )
    }

    fn preview(&self, req: TexReq) -> Resp {
        let t0 = Instant::now();
        if let Err(m) = texture::check_frame(&req, self.limits.preview_side) {
            return bad(m);
        }
        let (s, token) = match self.token(&req, "preview") {
            Ok(x) => x,
            Err(r) => return r,
        };
        let (w, h) = (req.width, req.height);
        self.pool.install(|| {
            let c = match self.compiled(&s, &req, w, h) {
                Ok(c) => c,
                Err(f) => return failure(f),
            };
            let t1 = Instant::now();
            let compile_ms = (t1 - t0).as_secs_f64() * 1e3;
            let auto = req.auto_range && c.encoding == Encoding::Scalar;
            let pv = match preview::render(&c, w, h, &token, auto) {
                Ok(p) => p,
                Err(stop) => return stopped(stop),
            };
            let header = json!({
                "width": pv.width,
                "height": pv.height,
                "gen": req.gen,
                "output": c.program.output_name,
                "encoding": c.encoding.name(),
                "depth": c.encoding.default_depth(),
                "stats": pv.stats,
                "scale": c.scale,
                "auto_range": auto,
                "panel": nodes::panel(&c.graph),
                "ms": {"compile": (compile_ms * 10.0).round() / 10.0, "render": ms(t1), "total": ms(t0)},
            });
            Resp::frame(&header, &pv.rgba)
        })
    }

    fn probe(&self, req: ProbeReq) -> Resp {
        let tex = &req.tex;
        if let Err(m) = texture::check_frame(tex, self.limits.preview_side) {
            return bad(m);
        }
        if req.x >= tex.width || req.y >= tex.height {
            return bad(format!(
                "pixel ({}, {}) is outside the {}x{} image",
                req.x, req.y, tex.width, tex.height
            ));
        }
        let s = self.session(tex.session.as_deref());
        let (w, h) = (tex.width, tex.height);
        self.pool.install(|| {
            let c = match self.compiled(&s, tex, w, h) {
                Ok(c) => c,
                Err(f) => return failure(f),
            };
            let (value, stored) = preview::probe(&c, w, h, req.x, req.y);
            // The gradient of the height under the cursor: the shown scalar,
            // the normal map's height, else the `height` output. Recovered
            // from the normal map at strength 1 (analytic where the nodes
            // allow, as `proctex normalmap` computes it).
            let height = match (&tex.normal, c.encoding) {
                (Some(n), _) => n.height.clone(),
                (None, Encoding::Scalar) => Some(c.program.output_name.clone()),
                _ => None,
            };
            let greq = TexReq {
                output: None,
                normal: Some(NormalReq {
                    height: height.clone(),
                    strength: 1.0,
                    convention: "opengl".into(),
                }),
                ..tex.clone()
            };
            let gradient = self.compiled(&s, &greq, w, h).ok().map(|g| {
                let (n, _) = preview::probe(&g, w, h, req.x, req.y);
                let n: Vec<f64> = n.iter().map(|&v| 2.0 * f64::from(v) - 1.0).collect();
                let name = g
                    .program
                    .output_name
                    .strip_suffix(".normal")
                    .unwrap_or(&g.program.output_name)
                    .to_owned();
                json!({"output": name, "d": [-n[0] / n[2], n[1] / n[2]]})
            });
            Resp::json(
                200,
                &json!({
                    "x": req.x, "y": req.y,
                    "point": preview::pixel_point(&c, w, h, req.x, req.y),
                    "output": c.program.output_name,
                    "encoding": c.encoding.name(),
                    "value": value,
                    "stored": stored,
                    "gradient": gradient,
                }),
            )
        })
    }

    fn spectrum(&self, req: TexReq) -> Resp {
        if let Err(m) = texture::check_frame(&req, self.limits.preview_side) {
            return bad(m);
        }
        let (s, token) = match self.token(&req, "spectrum") {
            Ok(x) => x,
            Err(r) => return r,
        };
        let n = spectrum::SIZE as u32;
        self.pool.install(|| {
            let c = match self.compiled(&s, &req, n, n) {
                Ok(c) => c,
                Err(f) => return failure(f),
            };
            match spectrum::analyse(&c, &token) {
                Ok((rgba, sum)) => Resp::frame(
                    &json!({"width": n, "height": n, "gen": req.gen, "summary": sum, "output": c.program.output_name}),
                    &rgba,
                ),
                Err(stop) => stopped(stop),
            }
        })
    }

    fn render3d(&self, req: Render3dReq) -> Resp {
        let t0 = Instant::now();
        let tex = &req.tex;
        if let Err(m) = texture::check_frame(tex, self.limits.preview_side) {
            return bad(m);
        }
        if !(req.opts.repeat.is_finite() && req.opts.repeat > 0.0 && req.opts.repeat <= 1e3) {
            return bad("repeat must be in (0, 1000]");
        }
        if !(req.opts.bump.is_finite() && (0.0..=1e3).contains(&req.opts.bump)) {
            return bad("bump must be in [0, 1000]");
        }
        if req.opts.pass >= render3d::PASSES.len() {
            return bad(format!("pass must be below {}", render3d::PASSES.len()));
        }
        let (s, token) = match self.token(tex, "render3d") {
            Ok(x) => x,
            Err(r) => return r,
        };
        self.pool.install(|| {
            let graph = match texture::parse(&self.ctx(), &tex.text) {
                Ok(g) => g,
                Err(p) => return Resp::json(422, &json!({ "problems": p })),
            };
            let solid = req.opts.mapping == render3d::MapKind::Solid;
            let height = graph
                .outputs
                .iter()
                .find(|o| o.name == "height" && o.ty == proctex_graph::ValueType::Scalar)
                .or_else(|| {
                    graph
                        .outputs
                        .iter()
                        .find(|o| o.ty == proctex_graph::ValueType::Scalar)
                })
                .map(|o| o.name.clone());
            let key = format!(
                "{}\u{0}{:?}\u{0}{:?}\u{0}{}\u{0}{solid}",
                tex.text, tex.output, height, tex.seed
            );
            let cached = s.as_ref().and_then(|s| {
                lock(&s.tex3d)
                    .as_ref()
                    .filter(|(k, _)| *k == key)
                    .map(|(_, t)| t.clone())
            });
            let textures = match cached {
                Some(t) => t,
                None => {
                    match render3d::textures(
                        &graph,
                        tex.output.as_deref(),
                        height.as_deref(),
                        tex.seed,
                        solid,
                    ) {
                        Ok(t) => {
                            let t = Arc::new(t);
                            if let Some(s) = &s {
                                *lock(&s.tex3d) = Some((key, t.clone()));
                            }
                            t
                        }
                        Err(m) => return Resp::json(422, &json!({"error": m, "problems": []})),
                    }
                }
            };
            let scale = tex.scale.unwrap_or(graph.scale);
            match render3d::render_pass(&textures, &req.opts, scale, &token) {
                Ok(p) => Resp::frame(
                    &json!({
                        "width": p.width, "height": p.height, "gen": tex.gen, "pass": req.opts.pass,
                        "last": req.opts.pass + 1 == render3d::PASSES.len(),
                        "ms": ms(t0),
                    }),
                    &p.rgba,
                ),
                Err(render3d::PassError::Stopped(stop)) => stopped(stop),
                Err(render3d::PassError::Scene(m)) => {
                    Resp::json(422, &json!({"error": m, "problems": []}))
                }
            }
        })
    }

    fn set(&self, req: SetReq) -> Resp {
        match edit::set_param(&req.text, &req.node, &req.param, &req.value) {
            Ok(text) => Resp::json(200, &json!({ "text": text })),
            Err(e) => Resp::error(422, e.to_string()),
        }
    }

    fn save(&self, req: SaveReq) -> Resp {
        let Doc::File(w) = &self.doc else {
            return Resp::error(
                404,
                "serving a preset: there is no file to save (download the text instead)",
            );
        };
        match w.save(&req.text, &req.base) {
            Ok(s) => Resp::json(200, &json!({"version": s.version, "hash": s.hash})),
            Err(SaveError::Conflict(now)) => Resp::json(
                409,
                &json!({
                    "error": "the file changed on disk since it was loaded",
                    "disk": now,
                }),
            ),
            Err(e) => Resp::error(500, e.to_string()),
        }
    }

    /// The command-line source and a note on how it relates to the text.
    fn command_source(&self, text: &str) -> (String, String, Option<String>) {
        match &self.doc {
            Doc::Preset { name, .. } => {
                // Any preset's own text (the browser may have opened another).
                let same = proctex_presets::all()
                    .iter()
                    .find(|p| proctex_presets::source(p.name) == Some(text))
                    .map(|p| p.name.to_owned());
                if let Some(p) = same {
                    (p.clone(), p, None)
                } else {
                    let f = format!("{name}-edited.toml");
                    (
                        f.clone(),
                        format!("{name}-edited"),
                        Some(format!(
                            "the text differs from the preset: download it as {f} (Download .toml) and run the command in its folder"
                        )),
                    )
                }
            }
            Doc::File(w) => {
                let stem = w
                    .path()
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "texture".into());
                let snap = w.poll();
                let note = (snap.text.as_deref() != Some(text)).then(|| {
                    "the editor has unsaved changes: save first, or the command bakes the file as it is on disk".to_owned()
                });
                (w.display().to_owned(), stem, note)
            }
        }
    }

    fn options<'a>(req: &'a ExportReq) -> JobOptions<'a> {
        JobOptions {
            output: req
                .tex
                .output
                .as_deref()
                .or_else(|| req.tex.normal.as_ref().and_then(|n| n.height.as_deref())),
            normal: req.tex.normal.as_ref(),
            width: req.tex.width,
            height: req.tex.height,
            seed: req.tex.seed,
            scale: req.tex.scale,
            tileable: req.tex.tileable,
            format: req.format,
            depth: req.depth,
        }
    }

    fn check_export(&self, req: &ExportReq) -> Result<(), Resp> {
        texture::check_frame(&req.tex, self.limits.export_side).map_err(|m| {
            bad(format!(
                "{m}; bake larger images with the command line shown"
            ))
        })?;
        match (req.format, req.depth) {
            (_, None) | (Format::Png, Some(8 | 16)) => Ok(()),
            (Format::Png, Some(d)) => Err(bad(format!("PNG depth {d} is not 8 or 16"))),
            (_, Some(_)) => Err(bad(
                "only PNG output has a bit depth (EXR and NPY are 32-bit float)",
            )),
        }
    }

    fn command(&self, req: ExportReq) -> Resp {
        if let Err(r) = self.check_export(&req) {
            return r;
        }
        let (source, stem, note) = self.command_source(&req.tex.text);
        let o = Self::options(&req);
        let name = export::file_name(&stem, &o);
        Resp::json(
            200,
            &json!({
                "command": export::command_line(&source, &name, &o),
                "file_name": name,
                "note": note,
            }),
        )
    }

    fn export(&self, req: ExportReq) -> Resp {
        if let Err(r) = self.check_export(&req) {
            return r;
        }
        let graph = match texture::parse(&self.ctx(), &req.tex.text) {
            Ok(g) => g,
            Err(p) => return Resp::json(422, &json!({ "problems": p })),
        };
        let (source, stem, _) = self.command_source(&req.tex.text);
        let o = Self::options(&req);
        let name = export::file_name(&stem, &o);
        let command = export::command_line(&source, &name, &o);
        let job = ExportJob {
            graph,
            output: o.output.map(str::to_owned),
            normal: req.tex.normal.clone(),
            width: req.tex.width,
            height: req.tex.height,
            seed: req.tex.seed,
            scale: req.tex.scale,
            tileable: req.tex.tileable,
            format: req.format,
            depth: req.depth,
            token: Token::timed(self.limits.export_time),
        };
        match self.pool.install(|| self.exporter.export(&job)) {
            Ok(bytes) => Resp::bytes(200, req.format.mime(), bytes)
                .with(
                    "Content-Disposition",
                    format!("attachment; filename=\"{name}\""),
                )
                .with("X-Proctex-Command", command),
            Err(ExportError::Graph(e)) => Resp::json(
                422,
                &json!({ "problems": crate::diag::of_graph_error(&e, &req.tex.text) }),
            ),
            Err(ExportError::Stopped(s)) => stopped(s),
            Err(e) => Resp::error(422, e.to_string()),
        }
    }

    fn thumbnail(&self, name: &str) -> Resp {
        if let Some(png) = lock(&self.thumbs).get(name) {
            return Resp::bytes(200, "image/png", png.to_vec()).with("Cache-Control", "no-cache");
        }
        let Some(text) = proctex_presets::source(name) else {
            return Resp::error(404, format!("no preset `{name}`"));
        };
        const SIDE: u32 = 96;
        let req = TexReq {
            session: None,
            gen: None,
            text: text.into(),
            output: None,
            normal: None,
            width: SIDE,
            height: SIDE,
            seed: 0,
            scale: None,
            tileable: false,
            auto_range: false,
        };
        let ctx = Context {
            file: "preset.toml",
            dir: None,
            time_limit: self.limits.time.as_secs_f64(),
        };
        let token = Token::timed(self.limits.time);
        let png = self.pool.install(|| -> Result<Vec<u8>, String> {
            let c = texture::compile(&ctx, &req, SIDE, SIDE).map_err(|f| format!("{f:?}"))?;
            let pv = preview::render(&c, SIDE, SIDE, &token, false).map_err(|s| s.to_string())?;
            let mut out = Vec::new();
            let mut enc = png::Encoder::new(&mut out, SIDE, SIDE);
            enc.set_color(png::ColorType::Rgba);
            enc.set_depth(png::BitDepth::Eight);
            let mut w = enc.write_header().map_err(|e| e.to_string())?;
            w.write_image_data(&pv.rgba).map_err(|e| e.to_string())?;
            w.finish().map_err(|e| e.to_string())?;
            Ok(out)
        });
        match png {
            Ok(png) => {
                lock(&self.thumbs).insert(name.to_owned(), Arc::new(png.clone()));
                Resp::bytes(200, "image/png", png).with("Cache-Control", "no-cache")
            }
            Err(m) => Resp::error(500, m),
        }
    }

    fn file(&self, rel: &str) -> Resp {
        let Some(rel) = paths::percent_decode(rel) else {
            return Resp::error(400, "malformed path");
        };
        let dir = match &self.doc {
            Doc::File(w) => w.dir(),
            Doc::Preset { .. } => {
                return Resp::error(404, paths::PathError::NoFolder(rel).to_string());
            }
        };
        let mime = match rel
            .rsplit('.')
            .next()
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("png") => "image/png",
            Some("jpg" | "jpeg") => "image/jpeg",
            Some("exr") => "image/x-exr",
            _ => return Resp::error(403, "only images (.png, .jpg, .jpeg, .exr) are served"),
        };
        match paths::resolve_in(dir, &rel) {
            Ok(p) => match std::fs::read(&p) {
                Ok(b) => Resp::bytes(200, mime, b),
                Err(e) => Resp::error(404, format!("cannot read '{rel}': {e}")),
            },
            Err(e @ paths::PathError::NotFound(_)) => Resp::error(404, e.to_string()),
            Err(e) => Resp::error(403, e.to_string()),
        }
    }
}

impl std::fmt::Debug for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Problems(p) => {
                let m: Vec<&str> = p.iter().map(|d: &Diagnostic| d.message.as_str()).collect();
                write!(f, "{}", m.join("; "))
            }
        }
    }
}
