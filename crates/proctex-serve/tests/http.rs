//! The server over real HTTP (raw requests on a TCP socket, so every header
//! is the test's own): the security model, the limits, the API.

use proctex_serve::export::{ExportError, ExportJob, Exporter};
use proctex_serve::{Config, Handle, Limits, Server, Source};
use serde_json::{json, Value};
use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

/// Exports the format's name (the real encoders are the binary's; the CLI
/// tests compare those with `proctex bake`).
struct NameExporter;

impl Exporter for NameExporter {
    fn export(&self, job: &ExportJob) -> Result<Vec<u8>, ExportError> {
        Ok(format!("{:?} {}x{}", job.format, job.width, job.height).into_bytes())
    }
}

struct Running {
    handle: Option<Handle>,
    addr: SocketAddr,
    _dir: Option<tempfile::TempDir>,
    dir: PathBuf,
}

impl Drop for Running {
    fn drop(&mut self) {
        if let Some(h) = self.handle.take() {
            h.stop();
        }
    }
}

fn start(source: Source, limits: Limits) -> Running {
    let mut cfg = Config::new(source, Arc::new(NameExporter));
    cfg.port = Some(0);
    cfg.threads = 2;
    cfg.limits = limits;
    let s = Server::bind(cfg).expect("server starts");
    let addr = s.addr();
    Running {
        handle: Some(s.spawn()),
        addr,
        _dir: None,
        dir: PathBuf::new(),
    }
}

const MARBLE: &str = "version = 1\nscale = 4.0\noutput = \"m\"\n\n# a comment\n[nodes.m]\ntype = \"marble\"\nveins = 1.1\nfrequency = 0.7   # cells\noctaves = 6\n";

/// A server on a description file `a.toml` in a fresh folder, with an
/// image `ok.png`, a subfolder and a secret outside the folder.
fn start_file(limits: Limits) -> (Running, PathBuf) {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("work");
    std::fs::create_dir(&dir).unwrap();
    std::fs::write(dir.join("a.toml"), MARBLE).unwrap();
    std::fs::write(root.path().join("secret.png"), b"secret").unwrap();
    let png = tiny_png();
    std::fs::write(dir.join("ok.png"), &png).unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(root.path().join("secret.png"), dir.join("link.png")).unwrap();
    let mut r = start(Source::File(dir.join("a.toml")), limits);
    r.dir = dir.canonicalize().unwrap();
    r._dir = Some(root);
    let file = r.dir.join("a.toml");
    (r, file)
}

fn tiny_png() -> Vec<u8> {
    let mut out = Vec::new();
    let mut e = png::Encoder::new(&mut out, 2, 2);
    e.set_color(png::ColorType::Rgb);
    e.set_depth(png::BitDepth::Eight);
    let mut w = e.write_header().unwrap();
    w.write_image_data(&[255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255])
        .unwrap();
    w.finish().unwrap();
    out
}

struct Resp {
    status: u16,
    headers: Vec<(String, String)>,
    body: Vec<u8>,
}

impl Resp {
    fn json(&self) -> Value {
        serde_json::from_slice(&self.body)
            .unwrap_or_else(|_| panic!("not JSON: {}", String::from_utf8_lossy(&self.body)))
    }
    fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(k, _)| k.eq_ignore_ascii_case(name))
            .map(|(_, v)| v.as_str())
    }
    /// A binary frame: the JSON header and the pixels.
    fn frame(&self) -> (Value, &[u8]) {
        assert_eq!(self.status, 200, "{}", String::from_utf8_lossy(&self.body));
        let n = u32::from_le_bytes(self.body[..4].try_into().unwrap()) as usize;
        (
            serde_json::from_slice(&self.body[4..4 + n]).unwrap(),
            &self.body[4 + n..],
        )
    }
}

/// Sends a raw request. `headers` replace the defaults of the same name;
/// a header with an empty value is left out.
fn raw(addr: SocketAddr, method: &str, path: &str, headers: &[(&str, &str)], body: &[u8]) -> Resp {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(300))).unwrap();
    let host = format!("127.0.0.1:{}", addr.port());
    let origin = format!("http://{host}");
    let len = body.len().to_string();
    let mut hs: Vec<(&str, &str)> = vec![("Host", &host), ("Connection", "close")];
    if method == "POST" {
        hs.push(("Origin", &origin));
        hs.push(("Content-Type", "application/json"));
        hs.push(("Content-Length", &len));
    }
    for (k, v) in headers {
        hs.retain(|(h, _)| !h.eq_ignore_ascii_case(k));
        if !v.is_empty() {
            hs.push((k, v));
        }
    }
    let mut req = format!("{method} {path} HTTP/1.1\r\n");
    for (k, v) in &hs {
        req.push_str(&format!("{k}: {v}\r\n"));
    }
    req.push_str("\r\n");
    // The server may answer (and close) before the body is sent: ignore
    // write errors and read the answer.
    let _ = s.write_all(req.as_bytes());
    let _ = s.write_all(body);
    let mut buf = Vec::new();
    let _ = s.read_to_end(&mut buf);
    parse(&buf)
}

fn parse(buf: &[u8]) -> Resp {
    let end = buf
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .unwrap_or_else(|| panic!("no response: {}", String::from_utf8_lossy(buf)));
    let head = String::from_utf8_lossy(&buf[..end]).into_owned();
    let mut lines = head.split("\r\n");
    let status: u16 = lines
        .next()
        .and_then(|l| l.split(' ').nth(1))
        .and_then(|c| c.parse().ok())
        .unwrap();
    let headers: Vec<(String, String)> = lines
        .filter_map(|l| l.split_once(':'))
        .map(|(k, v)| (k.trim().to_owned(), v.trim().to_owned()))
        .collect();
    let mut body = buf[end + 4..].to_vec();
    if headers
        .iter()
        .any(|(k, v)| k.eq_ignore_ascii_case("Transfer-Encoding") && v.contains("chunked"))
    {
        let mut out = Vec::new();
        let mut rest = &body[..];
        while let Some(p) = rest.windows(2).position(|w| w == b"\r\n") {
            let n = usize::from_str_radix(String::from_utf8_lossy(&rest[..p]).trim(), 16).unwrap();
            if n == 0 {
                break;
            }
            out.extend_from_slice(&rest[p + 2..p + 2 + n]);
            rest = &rest[p + 4 + n..];
        }
        body = out;
    }
    Resp {
        status,
        headers,
        body,
    }
}

fn get(r: &Running, path: &str) -> Resp {
    raw(r.addr, "GET", path, &[], b"")
}

fn post(r: &Running, path: &str, body: &Value) -> Resp {
    raw(r.addr, "POST", path, &[], body.to_string().as_bytes())
}

fn preview_body(text: &str, side: u32) -> Value {
    json!({"text": text, "width": side, "height": side})
}

fn listing(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            let p = e.path();
            let body = if p.is_file() {
                std::fs::read(&p).unwrap_or_default()
            } else {
                Vec::new()
            };
            (e.file_name().to_string_lossy().into_owned(), body)
        })
        .collect();
    v.sort();
    v
}

// ---- binding and the Host header ------------------------------------------

#[test]
fn it_binds_loopback_unless_told_otherwise() {
    let cfg = Config::new(Source::Preset("marble".into()), Arc::new(NameExporter));
    assert!(cfg.host.is_loopback());
    let r = start(Source::Preset("marble".into()), Limits::default());
    assert!(r.addr.ip().is_loopback());
}

#[test]
fn a_foreign_host_header_is_refused() {
    let r = start(Source::Preset("marble".into()), Limits::default());
    let port = r.addr.port();
    assert_eq!(get(&r, "/api/state").status, 200);
    let localhost = format!("localhost:{port}");
    assert_eq!(
        raw(r.addr, "GET", "/api/state", &[("Host", &localhost)], b"").status,
        200
    );
    // DNS rebinding: the attacker's name resolves to 127.0.0.1, but the
    // browser still sends it as the Host.
    for host in [
        format!("evil.example:{port}"),
        format!("127.0.0.1.evil.example:{port}"),
        format!("127.0.0.1:{}", port.wrapping_add(1)),
        "127.0.0.1".into(),
        String::new(),
    ] {
        let resp = raw(r.addr, "GET", "/api/state", &[("Host", &host)], b"");
        assert_eq!(resp.status, 403, "Host `{host}`");
        assert!(resp.json()["error"].as_str().unwrap().contains("refused"));
        // The page itself is refused too: nothing of it can be read.
        assert_eq!(raw(r.addr, "GET", "/", &[("Host", &host)], b"").status, 403);
    }
}

// ---- cross-origin writes ----------------------------------------------------

#[test]
fn cross_origin_state_changes_are_refused() {
    let (r, file) = start_file(Limits::default());
    let base = proctex_serve::file::hash(MARBLE.as_bytes());
    let body = json!({"text": "version = 1\n# written\n", "base": base}).to_string();
    let refused: [&[(&str, &str)]; 6] = [
        &[("Origin", "http://evil.example")],
        &[("Origin", "null")],
        &[("Origin", "http://localhost:1")],
        &[("Sec-Fetch-Site", "cross-site")],
        // What an HTML form can send cross-site without a preflight.
        &[("Content-Type", "text/plain")],
        &[("Content-Type", "application/x-www-form-urlencoded")],
    ];
    for h in refused {
        let resp = raw(r.addr, "POST", "/api/save", h, body.as_bytes());
        assert!(
            resp.status == 403 || resp.status == 415,
            "{h:?}: {}",
            resp.status
        );
        assert_eq!(std::fs::read_to_string(&file).unwrap(), MARBLE, "{h:?}");
    }
    // Same origin (or no Origin at all: not a browser) is allowed.
    let resp = raw(r.addr, "POST", "/api/save", &[], body.as_bytes());
    assert_eq!(resp.status, 200, "{}", String::from_utf8_lossy(&resp.body));
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        "version = 1\n# written\n"
    );
    let base = proctex_serve::file::hash(b"version = 1\n# written\n");
    let body = json!({"text": MARBLE, "base": base}).to_string();
    let resp = raw(
        r.addr,
        "POST",
        "/api/save",
        &[("Origin", "")],
        body.as_bytes(),
    );
    assert_eq!(resp.status, 200);
    // Other methods are refused.
    assert_eq!(raw(r.addr, "PUT", "/api/save", &[], b"").status, 405);
    assert_eq!(raw(r.addr, "DELETE", "/api/save", &[], b"").status, 405);
}

// ---- limits -------------------------------------------------------------------

#[test]
fn request_bodies_are_capped() {
    let limits = Limits {
        body_bytes: 4096,
        ..Limits::default()
    };
    let r = start(Source::Preset("marble".into()), limits);
    // Announced too large: refused before the body is read.
    let resp = raw(
        r.addr,
        "POST",
        "/api/preview",
        &[("Content-Length", "1000000000")],
        b"",
    );
    assert_eq!(resp.status, 413);
    // Sent too large without a length (chunked): refused after the limit.
    let text = "#".repeat(10_000);
    let body = json!({"text": text}).to_string();
    let mut chunked = Vec::new();
    for c in body.as_bytes().chunks(1000) {
        chunked.extend_from_slice(format!("{:x}\r\n", c.len()).as_bytes());
        chunked.extend_from_slice(c);
        chunked.extend_from_slice(b"\r\n");
    }
    chunked.extend_from_slice(b"0\r\n\r\n");
    let resp = raw(
        r.addr,
        "POST",
        "/api/preview",
        &[("Content-Length", ""), ("Transfer-Encoding", "chunked")],
        &chunked,
    );
    assert_eq!(resp.status, 413);
    // A body within the limit but not JSON.
    assert_eq!(
        raw(r.addr, "POST", "/api/preview", &[], b"{nope").status,
        400
    );
}

#[test]
fn preview_sizes_are_capped() {
    let r = start(Source::Preset("marble".into()), Limits::default());
    for (w, h) in [(4096, 16), (16, 0), (100_000, 100_000)] {
        let resp = post(
            &r,
            "/api/preview",
            &json!({"text": MARBLE, "width": w, "height": h}),
        );
        assert_eq!(resp.status, 400, "{w}x{h}");
        assert!(resp.json()["error"].as_str().unwrap().contains("2048"));
    }
    let resp = post(
        &r,
        "/api/export",
        &json!({"text": MARBLE, "width": 8192, "height": 8192, "format": "png"}),
    );
    assert_eq!(resp.status, 400);
    assert!(resp.json()["error"]
        .as_str()
        .unwrap()
        .contains("command line"));
}

/// Four sparse-convolution noises in 3D at the densest setting, mixed:
/// several microseconds a sample each even optimised, so the 256^2
/// spectrum takes well over the 300 ms limit (one such noise alone came
/// within it once its rows got faster) and a 2048^2 preview minutes.
const SLOW: &str = "version = 1\noutput = \"m\"\n\
[nodes.s1]\ntype = \"sparse\"\ndims = 3\ndensity = 300.0\nradius = 0.05\nseed = 1\n\
[nodes.s2]\ntype = \"sparse\"\ndims = 3\ndensity = 300.0\nradius = 0.05\nseed = 2\n\
[nodes.s3]\ntype = \"sparse\"\ndims = 3\ndensity = 300.0\nradius = 0.05\nseed = 3\n\
[nodes.s4]\ntype = \"sparse\"\ndims = 3\ndensity = 300.0\nradius = 0.05\nseed = 4\n\
[nodes.ab]\ntype = \"mix\"\na = \"s1\"\nb = \"s2\"\n\
[nodes.m]\ntype = \"mix\"\na = \"ab\"\nb = \"s3\"\nt = \"s4\"\n";

#[test]
fn a_render_over_the_time_limit_is_cut_off() {
    let limits = Limits {
        time: Duration::from_millis(300),
        ..Limits::default()
    };
    let r = start(Source::Preset("marble".into()), limits);
    let resp = post(&r, "/api/preview", &preview_body(SLOW, 2048));
    assert_eq!(resp.status, 422, "{}", String::from_utf8_lossy(&resp.body));
    let v = resp.json();
    assert_eq!(v["timeout"], true);
    assert!(v["error"].as_str().unwrap().contains("cut off"));
    // The same for the spectrum and the 3D passes.
    let resp = post(&r, "/api/spectrum", &preview_body(SLOW, 64));
    assert_eq!(resp.status, 422);
    let mut b = preview_body(SLOW, 64);
    b["shape"] = json!("sphere");
    b["mapping"] = json!("solid");
    b["pass"] = json!(3);
    let resp = post(&r, "/api/render3d", &b);
    assert_eq!(resp.status, 422, "{}", String::from_utf8_lossy(&resp.body));
    assert_eq!(resp.json()["timeout"], true);
    // A cheap description still renders.
    assert_eq!(
        post(&r, "/api/preview", &preview_body(MARBLE, 64)).status,
        200
    );
}

#[test]
fn a_reaction_diffusion_too_long_for_the_limit_is_refused_before_it_runs() {
    let r = start(Source::Preset("marble".into()), Limits::default());
    let text = "version = 1\noutput = \"v\"\n[nodes.v]\ntype = \"gray_scott\"\nwidth = 1024\nheight = 1024\nsteps = 10000000\n";
    let resp = post(&r, "/api/preview", &preview_body(text, 64));
    assert_eq!(resp.status, 422);
    let p = &resp.json()["problems"][0];
    assert_eq!(p["kind"], "Serve");
    assert_eq!(p["line"], 7);
    assert!(
        p["message"].as_str().unwrap().contains("cell updates"),
        "{p}"
    );
}

#[test]
fn a_newer_edit_cancels_the_render_in_flight() {
    let limits = Limits {
        time: Duration::from_secs(600),
        ..Limits::default()
    };
    let r = start(Source::Preset("marble".into()), limits);
    let addr = r.addr;
    let slow = std::thread::spawn(move || {
        let mut b = preview_body(SLOW, 2048);
        b["session"] = json!("tab1");
        b["gen"] = json!(1);
        raw(addr, "POST", "/api/preview", &[], b.to_string().as_bytes())
    });
    std::thread::sleep(Duration::from_millis(200));
    let mut b = preview_body(MARBLE, 64);
    b["session"] = json!("tab1");
    b["gen"] = json!(2);
    let fast = post(&r, "/api/preview", &b);
    assert_eq!(fast.status, 200);
    // The slow render (minutes of work) was stopped, not finished.
    let slow = slow.join().unwrap();
    assert_eq!(slow.status, 409);
    assert_eq!(slow.json()["superseded"], true);
    // Another session is not affected by this one's generations.
    let mut b = preview_body(MARBLE, 64);
    b["session"] = json!("tab2");
    b["gen"] = json!(1);
    assert_eq!(post(&r, "/api/preview", &b).status, 200);
}

// ---- files: traversal, image nodes, writes ------------------------------------

#[test]
fn files_are_served_from_the_folder_only() {
    let (r, _) = start_file(Limits::default());
    let ok = get(&r, "/files/ok.png");
    assert_eq!(ok.status, 200);
    assert_eq!(ok.body, tiny_png());
    assert_eq!(ok.header("Content-Type"), Some("image/png"));
    for path in [
        "/files/../secret.png",
        "/files/%2e%2e/secret.png",
        "/files/%2E%2E%2Fsecret.png",
        "/files/..%5csecret.png",
        "/files//etc/passwd.png",
        "/files/%2fetc%2fpasswd.png",
        "/files/link.png",
        "/files/a.toml",
    ] {
        let resp = get(&r, path);
        assert!(
            resp.status == 403 || resp.status == 400,
            "{path}: {} {}",
            resp.status,
            String::from_utf8_lossy(&resp.body)
        );
        assert_ne!(resp.body, b"secret", "{path}");
    }
    assert_eq!(get(&r, "/files/missing.png").status, 404);
    // A preset has no folder.
    let p = start(Source::Preset("marble".into()), Limits::default());
    assert_eq!(get(&p, "/files/ok.png").status, 404);
}

fn image_text(path: &str) -> String {
    format!("version = 1\noutput = \"i\"\n[nodes.i]\ntype = \"image\"\npath = \"{path}\"\n")
}

#[test]
fn image_nodes_read_from_the_folder_only() {
    let (r, _) = start_file(Limits::default());
    let resp = post(&r, "/api/preview", &preview_body(&image_text("ok.png"), 8));
    let (h, px) = resp.frame();
    assert_eq!(h["width"], 8);
    assert_eq!(px.len(), 8 * 8 * 4);
    for bad in [
        "../secret.png",
        "/etc/passwd",
        "link.png",
        "sub/../../secret.png",
    ] {
        let resp = post(&r, "/api/preview", &preview_body(&image_text(bad), 8));
        assert_eq!(resp.status, 422, "{bad}");
        let p = &resp.json()["problems"][0];
        assert_eq!(p["kind"], "Serve", "{bad}: {p}");
        assert_eq!(p["line"], 5, "{bad}");
        // The export path checks the same.
        let mut b = preview_body(&image_text(bad), 8);
        b["format"] = json!("png");
        assert_eq!(post(&r, "/api/export", &b).status, 422, "{bad}");
    }
    // A preset has no folder: no image can be read at all.
    let p = start(Source::Preset("marble".into()), Limits::default());
    let resp = post(
        &p,
        "/api/preview",
        &preview_body(&image_text("/etc/passwd"), 8),
    );
    assert_eq!(resp.status, 422);
}

#[test]
fn no_endpoint_writes_anything_but_the_served_file() {
    let (r, file) = start_file(Limits::default());
    let parent = r.dir.parent().unwrap().to_path_buf();
    let before_dir = listing(&r.dir);
    let before_parent = listing(&parent);
    let text = MARBLE.replace("octaves = 6", "octaves = 5");
    let mut tex = preview_body(&text, 32);
    tex["session"] = json!("s");
    for (path, extra) in [
        ("/api/preview", json!({})),
        ("/api/probe", json!({"x": 3, "y": 4})),
        ("/api/spectrum", json!({})),
        (
            "/api/render3d",
            json!({"shape": "cube", "mapping": "box", "pass": 0}),
        ),
        (
            "/api/export",
            json!({"format": "png", "path": "../evil.png"}),
        ),
        ("/api/export", json!({"format": "exr"})),
        ("/api/command", json!({"format": "npy"})),
    ] {
        let mut b = tex.clone();
        for (k, v) in extra.as_object().unwrap() {
            b[k] = v.clone();
        }
        let resp = post(&r, path, &b);
        assert_eq!(
            resp.status,
            200,
            "{path}: {}",
            String::from_utf8_lossy(&resp.body)
        );
    }
    let resp = post(
        &r,
        "/api/set",
        &json!({"text": text, "node": "m", "param": "veins", "value": 2.0}),
    );
    assert_eq!(resp.status, 200);
    for p in [
        "/api/state",
        "/api/nodes",
        "/api/presets",
        "/api/file",
        "/api/thumb/fbm.png",
        "/",
    ] {
        assert_eq!(get(&r, p).status, 200, "{p}");
    }
    // Nothing changed on disk so far.
    assert_eq!(listing(&r.dir), before_dir);
    assert_eq!(listing(&parent), before_parent);
    // Save writes the served file, and only it, whatever else the body says.
    let base = proctex_serve::file::hash(MARBLE.as_bytes());
    let resp = post(
        &r,
        "/api/save",
        &json!({"text": text, "base": base, "path": "../other.toml", "file": "/tmp/x.toml"}),
    );
    assert_eq!(resp.status, 200);
    assert_eq!(std::fs::read_to_string(&file).unwrap(), text);
    let after: Vec<(String, Vec<u8>)> = listing(&r.dir)
        .into_iter()
        .map(|(n, b)| {
            if n == "a.toml" {
                (n, MARBLE.as_bytes().to_vec())
            } else {
                (n, b)
            }
        })
        .collect();
    assert_eq!(after, before_dir);
    assert_eq!(listing(&parent), before_parent);
}

#[test]
fn save_refuses_when_the_file_changed_on_disk() {
    let (r, file) = start_file(Limits::default());
    let base = proctex_serve::file::hash(MARBLE.as_bytes());
    std::fs::write(&file, "version = 1\n# from another editor\n").unwrap();
    let resp = post(&r, "/api/save", &json!({"text": "mine", "base": base}));
    assert_eq!(resp.status, 409);
    let v = resp.json();
    assert_eq!(v["disk"]["text"], "version = 1\n# from another editor\n");
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        "version = 1\n# from another editor\n"
    );
    // With the new base (the user chose to overwrite) it saves.
    let resp = post(
        &r,
        "/api/save",
        &json!({"text": "mine", "base": v["disk"]["hash"]}),
    );
    assert_eq!(resp.status, 200);
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "mine");
    // A preset has nothing to save.
    let p = start(Source::Preset("marble".into()), Limits::default());
    assert_eq!(
        post(&p, "/api/save", &json!({"text": "x", "base": "y"})).status,
        404
    );
}

#[test]
fn external_edits_show_in_the_file_endpoint() {
    let (r, file) = start_file(Limits::default());
    let v1 = get(&r, "/api/file").json();
    assert_eq!(v1["text"], MARBLE);
    std::fs::write(&file, "version = 1\n").unwrap();
    let v2 = get(&r, "/api/file").json();
    assert_eq!(v2["text"], "version = 1\n");
    assert_eq!(
        v2["version"].as_u64(),
        v1["version"].as_u64().map(|v| v + 1)
    );
    assert_ne!(v2["hash"], v1["hash"]);
    let state = get(&r, "/api/state").json();
    assert_eq!(state["mode"], "file");
    assert_eq!(state["text"], "version = 1\n");
}

// ---- the API ------------------------------------------------------------------

#[test]
fn problems_are_the_bake_diagnostics() {
    let r = start(Source::Preset("marble".into()), Limits::default());
    let text = MARBLE.replace("octaves", "octavs");
    let resp = post(&r, "/api/preview", &preview_body(&text, 32));
    assert_eq!(resp.status, 422);
    let problems = resp.json()["problems"].clone();
    let e = proctex_graph::Graph::parse("marble.toml", &text, &[]).unwrap_err();
    assert_eq!(problems.as_array().unwrap().len(), e.problems.len());
    let p = &problems[0];
    assert_eq!(p["line"], e.problems[0].line);
    assert_eq!(p["line"], 10);
    assert_eq!(p["column"], e.problems[0].column);
    assert_eq!(p["location"], e.problems[0].location);
    assert_eq!(p["help"], "did you mean `octaves`?");
    let (from, to) = (
        p["from"].as_u64().unwrap() as usize,
        p["to"].as_u64().unwrap() as usize,
    );
    assert_eq!(&text[from..to], "octavs");
}

#[test]
fn preview_pixels_are_the_8_bit_bake_and_the_probe_agrees() {
    let r = start(Source::Preset("marble".into()), Limits::default());
    let resp = post(&r, "/api/preview", &preview_body(MARBLE, 48));
    let (h, px) = resp.frame();
    assert_eq!(h["encoding"], "color");
    assert_eq!(h["depth"], 8);
    assert_eq!(h["output"], "color");
    // The same bytes as the 8-bit PNG rows of `proctex bake`.
    let g = proctex_graph::Graph::parse("m.toml", MARBLE, &[]).unwrap();
    let p = proctex_graph::Program::compile(&g, None, proctex_graph::Options::default()).unwrap();
    let bake =
        proctex_graph::bake::Bake::new(&p, 48, 48, proctex::raster::Frame::of_image(4.0, 48, 48));
    let layout = proctex::encode::Layout {
        channels: 3,
        depth: 8,
        srgb: true,
    };
    let mut want = vec![0u8; 48 * 48 * 3];
    bake.band_bytes(0, layout, &mut want);
    let rgb: Vec<u8> = px
        .chunks_exact(4)
        .flat_map(|c| [c[0], c[1], c[2]])
        .collect();
    assert_eq!(rgb, want);
    assert!(px.chunks_exact(4).all(|c| c[3] == 255));
    // The histogram counts every pixel once per channel.
    let bins = h["stats"]["bins"].as_array().unwrap();
    assert_eq!(bins.len(), 3);
    for b in bins {
        let n: u64 = b
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_u64().unwrap())
            .sum();
        assert_eq!(n, 48 * 48);
    }
    assert_eq!(h["stats"]["clipped"], 0);
    // The probe reads the same stored value at a pixel.
    let mut b = preview_body(MARBLE, 48);
    b["x"] = json!(17);
    b["y"] = json!(30);
    let v = post(&r, "/api/probe", &b).json();
    let i = (30 * 48 + 17) * 3;
    assert_eq!(v["stored"], json!([want[i], want[i + 1], want[i + 2]]));
    assert_eq!(v["gradient"], Value::Null, "marble has no scalar output");
    // The panel lists the node with its values.
    assert_eq!(h["panel"]["nodes"][0]["name"], "m");
    let veins = h["panel"]["nodes"][0]["params"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == "veins")
        .unwrap()
        .clone();
    assert_eq!(veins["value"], 1.1);
}

#[test]
fn clipping_is_counted_and_the_probe_gives_the_gradient() {
    let r = start(Source::Preset("marble".into()), Limits::default());
    // x * 2 - 0.5 over [0, 1]: a quarter of the image below 0, a quarter above 1.
    let text = "version = 1\noutput = \"h\"\n[nodes.x]\ntype = \"coordinate\"\n[nodes.h]\ntype = \"add\"\na = { type = \"mul\", a = 2.0, b = \"x\" }\nb = -0.5\n";
    let resp = post(&r, "/api/preview", &preview_body(text, 64));
    let (h, _) = resp.frame();
    assert_eq!(h["encoding"], "scalar");
    assert_eq!(h["depth"], 16);
    assert_eq!(h["stats"]["clipped"], 64 * 32);
    assert_eq!(h["stats"]["clipped_share"], 0.5);
    // Stretched for display: black to white, the statistics unchanged.
    let mut b = preview_body(text, 64);
    b["auto_range"] = json!(true);
    let resp = post(&r, "/api/preview", &b);
    let (h2, px) = resp.frame();
    assert_eq!(h2["auto_range"], true);
    assert_eq!(h2["stats"]["clipped"], 64 * 32);
    assert_eq!((px[0], px[63 * 4]), (0, 255));
    let mut b = preview_body(text, 64);
    b["x"] = json!(32);
    b["y"] = json!(10);
    let v = post(&r, "/api/probe", &b).json();
    let d = v["gradient"]["d"].as_array().unwrap();
    assert!((d[0].as_f64().unwrap() - 2.0).abs() < 1e-3, "{v}");
    assert!(d[1].as_f64().unwrap().abs() < 1e-3, "{v}");
    assert_eq!(v["gradient"]["output"], "color");
}

#[test]
fn the_panel_edit_rewrites_one_value() {
    let r = start(Source::Preset("marble".into()), Limits::default());
    let resp = post(
        &r,
        "/api/set",
        &json!({"text": MARBLE, "node": "m", "param": "frequency", "value": 1.5}),
    );
    assert_eq!(resp.status, 200);
    let out = resp.json()["text"].as_str().unwrap().to_owned();
    assert_eq!(
        out,
        MARBLE.replace("frequency = 0.7   # cells", "frequency = 1.5   # cells")
    );
    let resp = post(
        &r,
        "/api/set",
        &json!({"text": MARBLE, "node": "m", "param": "octaves", "value": "x"}),
    );
    assert_eq!(resp.status, 422);
}

#[test]
fn spectrum_and_3d_frames() {
    let r = start(Source::Preset("marble".into()), Limits::default());
    let fbm = proctex_presets::source("fbm").unwrap();
    let resp = post(&r, "/api/spectrum", &preview_body(fbm, 64));
    let (h, px) = resp.frame();
    assert_eq!(h["width"], 256);
    assert_eq!(px.len(), 256 * 256 * 4);
    assert!(h["summary"]["profile"].as_array().unwrap().len() > 10);
    assert!(h["summary"]["peak"].as_f64().unwrap() > 0.0);
    for (shape, mapping) in [
        ("sphere", "uv"),
        ("plane", "planar"),
        ("cube", "box"),
        ("sphere", "solid"),
    ] {
        let mut b = preview_body(fbm, 64);
        b["shape"] = json!(shape);
        b["mapping"] = json!(mapping);
        b["bump"] = json!(1.0);
        b["pass"] = json!(0);
        let resp = post(&r, "/api/render3d", &b);
        let (h, px) = resp.frame();
        assert_eq!(
            (h["width"].as_u64(), h["height"].as_u64()),
            (Some(120), Some(90))
        );
        // Not a blank image: the object and the backdrop differ.
        let lum: Vec<u32> = px
            .chunks_exact(4)
            .map(|c| u32::from(c[0]) + u32::from(c[1]) + u32::from(c[2]))
            .collect();
        let (lo, hi) = (lum.iter().min().unwrap(), lum.iter().max().unwrap());
        assert!(hi - lo > 100, "{shape} {mapping}: {lo}..{hi}");
    }
    let mut b = preview_body(fbm, 64);
    b["shape"] = json!("torus");
    b["mapping"] = json!("uv");
    assert_eq!(post(&r, "/api/render3d", &b).status, 400);
}

#[test]
fn presets_thumbnails_and_assets() {
    let r = start(Source::Preset("wood".into()), Limits::default());
    let list = get(&r, "/api/presets").json();
    let names: Vec<&str> = list
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert!(names.contains(&"marble") && names.contains(&"reaction-spots"));
    let p = get(&r, "/api/presets/marble").json();
    assert_eq!(p["text"], proctex_presets::source("marble").unwrap());
    let t = get(&r, "/api/thumb/marble.png");
    assert_eq!(t.status, 200);
    assert_eq!(&t.body[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(get(&r, "/api/thumb/nope.png").status, 404);
    assert_eq!(get(&r, "/api/presets/nope").status, 404);
    let state = get(&r, "/api/state").json();
    assert_eq!(state["mode"], "preset");
    assert_eq!(state["name"], "wood");
    assert_eq!(state["text"], proctex_presets::source("wood").unwrap());
    let page = get(&r, "/");
    assert!(page
        .header("Content-Security-Policy")
        .unwrap()
        .contains("default-src 'none'"));
    assert!(String::from_utf8_lossy(&page.body).contains("/app.js"));
    for a in ["/app.js", "/app.css", "/licenses.txt", "/favicon.svg"] {
        let resp = get(&r, a);
        assert_eq!(resp.status, 200, "{a}");
        assert!(resp.body.len() > 100, "{a}");
    }
    assert_eq!(get(&r, "/no/such/page").status, 404);
    assert_eq!(get(&r, "/api/file").status, 404);
}

#[test]
fn export_hands_the_options_to_the_exporter_and_names_the_command() {
    let r = start(Source::Preset("marble".into()), Limits::default());
    let marble = proctex_presets::source("marble").unwrap();
    let mut b = preview_body(marble, 300);
    b["format"] = json!("exr");
    b["seed"] = json!(3);
    let resp = post(&r, "/api/export", &b);
    assert_eq!(resp.status, 200);
    assert_eq!(resp.body, b"Exr 300x300");
    assert_eq!(
        resp.header("Content-Disposition"),
        Some("attachment; filename=\"marble.exr\"")
    );
    assert_eq!(
        resp.header("X-Proctex-Command"),
        Some("proctex bake marble -o marble.exr --size 300x300 --seed 3")
    );
    // Edited text: the command names a file to save it as.
    let mut b = preview_body(&marble.replace("octaves = 6", "octaves = 4"), 64);
    b["format"] = json!("png");
    b["depth"] = json!(16);
    let v = post(&r, "/api/command", &b).json();
    assert_eq!(
        v["command"],
        "proctex bake marble-edited.toml -o marble-edited.png --size 64x64 --depth 16"
    );
    assert!(v["note"].as_str().unwrap().contains("marble-edited.toml"));
    b["format"] = json!("exr");
    assert_eq!(post(&r, "/api/command", &b).status, 400, "EXR has no depth");
}
