//! The HTTP edge: which requests are let in, how bodies are read and how
//! responses are sent.
//!
//! Every request passes [`Policy::admit`] before any handler runs:
//!
//! - the `Host` header must name the address the server is bound to (a
//!   loopback server also answers to `localhost`), which defeats DNS
//!   rebinding: a page on `evil.example` that rebinds its name to 127.0.0.1
//!   still sends `Host: evil.example`;
//! - a request that is not `GET`/`HEAD` must be same-origin: its `Origin`,
//!   if sent, must be `http://` + the request's `Host`, its
//!   `Sec-Fetch-Site`, if sent, `same-origin` or `none`, and its body JSON
//!   (`Content-Type: application/json`, which no HTML form can send
//!   cross-site without a CORS preflight, and the server answers no
//!   preflight);
//! - a body larger than the limit is refused before it is read.

use serde_json::Value;
use std::io::Read;
use std::net::{IpAddr, SocketAddr};

/// A response waiting to be sent.
pub struct Resp {
    /// HTTP status.
    pub status: u16,
    /// `Content-Type`.
    pub content_type: String,
    /// The body.
    pub body: Vec<u8>,
    /// Extra headers.
    pub headers: Vec<(String, String)>,
}

impl Resp {
    /// A JSON response.
    #[must_use]
    pub fn json(status: u16, v: &Value) -> Resp {
        Resp {
            status,
            content_type: "application/json".into(),
            body: serde_json::to_vec(v).unwrap_or_default(),
            headers: Vec::new(),
        }
    }

    /// `{"error": message}` with `status`.
    #[must_use]
    pub fn error(status: u16, message: impl Into<String>) -> Resp {
        Resp::json(status, &serde_json::json!({ "error": message.into() }))
    }

    /// Raw bytes of `content_type`.
    #[must_use]
    pub fn bytes(status: u16, content_type: &str, body: Vec<u8>) -> Resp {
        Resp {
            status,
            content_type: content_type.into(),
            body,
            headers: Vec::new(),
        }
    }

    /// A binary frame: a little-endian `u32` header length, the JSON
    /// header, then the payload (pixels).
    #[must_use]
    pub fn frame(header: &Value, payload: &[u8]) -> Resp {
        let h = serde_json::to_vec(header).unwrap_or_default();
        let mut body = Vec::with_capacity(4 + h.len() + payload.len());
        body.extend_from_slice(&(h.len() as u32).to_le_bytes());
        body.extend_from_slice(&h);
        body.extend_from_slice(payload);
        Resp::bytes(200, "application/octet-stream", body)
    }

    /// Adds a header.
    #[must_use]
    pub fn with(mut self, name: &str, value: impl Into<String>) -> Resp {
        self.headers.push((name.into(), value.into()));
        self
    }
}

/// Which hosts and origins the server accepts.
#[derive(Clone, Debug)]
pub struct Policy {
    /// Accepted `Host` values, lowercase (`127.0.0.1:7878`, ...).
    hosts: Vec<String>,
    /// Bound to an unspecified address (`0.0.0.0`, `::`): any IP literal
    /// with the right port is accepted (a rebinding attack always uses a
    /// name, never a literal).
    any_ip: bool,
    port: u16,
    /// Largest accepted request body, in bytes.
    pub body_limit: usize,
}

impl Policy {
    /// The policy of a server bound to `addr`.
    #[must_use]
    pub fn new(addr: SocketAddr, body_limit: usize) -> Policy {
        let port = addr.port();
        let ip = addr.ip();
        let lit = match ip {
            IpAddr::V4(v) => v.to_string(),
            IpAddr::V6(v) => format!("[{v}]"),
        };
        let mut hosts = vec![format!("{lit}:{port}")];
        if ip.is_loopback() {
            hosts.push(format!("localhost:{port}"));
        }
        Policy {
            hosts,
            any_ip: ip.is_unspecified(),
            port,
            body_limit,
        }
    }

    /// Whether `host` (a `Host` header value) names this server.
    #[must_use]
    pub fn host_ok(&self, host: &str) -> bool {
        let host = host.trim().to_ascii_lowercase();
        if self.hosts.contains(&host) {
            return true;
        }
        if self.any_ip {
            if let Ok(a) = host.parse::<SocketAddr>() {
                return a.port() == self.port;
            }
            if host == format!("localhost:{}", self.port) {
                return true;
            }
        }
        false
    }

    /// `Err(response)` when `rq` must be refused.
    ///
    /// # Errors
    /// 403 for a foreign `Host` or a cross-origin state-changing request,
    /// 405 for other methods, 415 for a non-JSON body, 413 for a body over
    /// the limit.
    pub fn admit(&self, rq: &tiny_http::Request) -> Result<(), Resp> {
        let header = |name: &str| -> Option<String> {
            rq.headers()
                .iter()
                .find(|h| h.field.as_str().as_str().eq_ignore_ascii_case(name))
                .map(|h| h.value.as_str().to_owned())
        };
        let host = header("Host").unwrap_or_default();
        if !self.host_ok(&host) {
            return Err(Resp::error(
                403,
                format!(
                    "refused: Host `{host}` is not this server (proctex serve answers only to {})",
                    self.hosts.join(", ")
                ),
            ));
        }
        use tiny_http::Method;
        match rq.method() {
            Method::Get | Method::Head => return Ok(()),
            Method::Post => {}
            m => return Err(Resp::error(405, format!("method {m} is not allowed"))),
        }
        if let Some(origin) = header("Origin") {
            if !origin.eq_ignore_ascii_case(&format!("http://{}", host.trim())) {
                return Err(Resp::error(
                    403,
                    format!("refused: a request from origin `{origin}` may not change anything here"),
                ));
            }
        }
        if let Some(site) = header("Sec-Fetch-Site") {
            if site != "same-origin" && site != "none" {
                return Err(Resp::error(403, format!("refused: a {site} request may not change anything here")));
            }
        }
        let json = header("Content-Type")
            .map(|c| c.split(';').next().unwrap_or("").trim().eq_ignore_ascii_case("application/json"))
            .unwrap_or(false);
        if !json {
            return Err(Resp::error(415, "a request body must be application/json"));
        }
        if rq.body_length().is_some_and(|n| n > self.body_limit) {
            return Err(self.too_large());
        }
        Ok(())
    }

    fn too_large(&self) -> Resp {
        Resp::error(
            413,
            format!("request body over the limit of {} bytes", self.body_limit),
        )
    }

    /// The request's body as JSON.
    ///
    /// # Errors
    /// 413 over the limit, 400 for a body that is not JSON.
    pub fn read_json(&self, rq: &mut tiny_http::Request) -> Result<Value, Resp> {
        let mut body = Vec::new();
        rq.as_reader()
            .take(self.body_limit as u64 + 1)
            .read_to_end(&mut body)
            .map_err(|e| Resp::error(400, format!("cannot read the request body: {e}")))?;
        if body.len() > self.body_limit {
            return Err(self.too_large());
        }
        serde_json::from_slice(&body).map_err(|e| Resp::error(400, format!("the body is not valid JSON: {e}")))
    }
}

/// Sends `r` with the headers every response carries.
pub fn send(rq: tiny_http::Request, r: Resp) {
    let mut resp = tiny_http::Response::from_data(r.body).with_status_code(r.status);
    let mut add = |k: &str, v: &str| {
        if let Ok(h) = tiny_http::Header::from_bytes(k.as_bytes(), v.as_bytes()) {
            resp.add_header(h);
        }
    };
    add("Content-Type", &r.content_type);
    add("X-Content-Type-Options", "nosniff");
    add("X-Frame-Options", "DENY");
    add("Referrer-Policy", "no-referrer");
    add("Cross-Origin-Resource-Policy", "same-origin");
    let mut cache = false;
    for (k, v) in &r.headers {
        cache |= k.eq_ignore_ascii_case("Cache-Control");
        add(k, v);
    }
    if !cache {
        add("Cache-Control", "no-store");
    }
    // A client that went away (an aborted preview) is not an error.
    let _ = rq.respond(resp);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loopback_hosts() {
        let p = Policy::new("127.0.0.1:7878".parse().unwrap(), 10);
        assert!(p.host_ok("127.0.0.1:7878"));
        assert!(p.host_ok("LOCALHOST:7878"));
        assert!(!p.host_ok("localhost:7879"));
        assert!(!p.host_ok("evil.example:7878"));
        assert!(!p.host_ok("127.0.0.1"));
        assert!(!p.host_ok(""));
        let p6 = Policy::new("[::1]:80".parse().unwrap(), 10);
        assert!(p6.host_ok("[::1]:80"));
        assert!(p6.host_ok("localhost:80"));
    }

    #[test]
    fn an_unspecified_bind_accepts_ip_literals_only() {
        let p = Policy::new("0.0.0.0:7878".parse().unwrap(), 10);
        assert!(p.host_ok("192.168.1.20:7878"));
        assert!(p.host_ok("[fe80::1]:7878"));
        assert!(p.host_ok("localhost:7878"));
        assert!(!p.host_ok("192.168.1.20:80"));
        assert!(!p.host_ok("rebind.evil.example:7878"));
    }
}
