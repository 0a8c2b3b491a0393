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

    /// `Err(response)` when a request with this method and these headers
    /// must be refused.
    ///
    /// # Errors
    /// 403 for a foreign `Host` or a cross-origin state-changing request,
    /// 405 for other methods, 415 for a non-JSON body, 413 for a body
    /// announced over the limit.
    pub fn admit(&self, method: &hyper::Method, headers: &hyper::HeaderMap) -> Result<(), Resp> {
        let header = |name: &str| -> Option<String> {
            headers
                .get(name)
                .map(|v| String::from_utf8_lossy(v.as_bytes()).into_owned())
        };
        let host = header("host").unwrap_or_default();
        if !self.host_ok(&host) {
            return Err(Resp::error(
                403,
                format!(
                    "refused: Host `{host}` is not this server (proctex serve answers only to {})",
                    self.hosts.join(", ")
                ),
            ));
        }
        use hyper::Method;
        match *method {
            Method::GET | Method::HEAD => return Ok(()),
            Method::POST => {}
            ref m => return Err(Resp::error(405, format!("method {m} is not allowed"))),
        }
        if let Some(origin) = header("origin") {
            if !origin.eq_ignore_ascii_case(&format!("http://{}", host.trim())) {
                return Err(Resp::error(
                    403,
                    format!(
                        "refused: a request from origin `{origin}` may not change anything here"
                    ),
                ));
            }
        }
        if let Some(site) = header("sec-fetch-site") {
            if site != "same-origin" && site != "none" {
                return Err(Resp::error(
                    403,
                    format!("refused: a {site} request may not change anything here"),
                ));
            }
        }
        let json = header("content-type").is_some_and(|c| {
            c.split(';')
                .next()
                .unwrap_or("")
                .trim()
                .eq_ignore_ascii_case("application/json")
        });
        if !json {
            return Err(Resp::error(415, "a request body must be application/json"));
        }
        let announced = header("content-length").and_then(|n| n.trim().parse::<u64>().ok());
        if announced.is_some_and(|n| n > self.body_limit as u64) {
            return Err(self.too_large());
        }
        Ok(())
    }

    /// The 413 answer.
    #[must_use]
    pub fn too_large(&self) -> Resp {
        Resp::error(
            413,
            format!("request body over the limit of {} bytes", self.body_limit),
        )
    }
}

/// `r` as a hyper response, with the headers every response carries. A
/// header value that HTTP cannot carry (a control character) is left out.
#[must_use]
pub fn to_hyper(r: Resp) -> hyper::Response<http_body_util::Full<bytes::Bytes>> {
    use hyper::header::{HeaderName, HeaderValue};
    let mut resp = hyper::Response::new(http_body_util::Full::new(bytes::Bytes::from(r.body)));
    *resp.status_mut() =
        hyper::StatusCode::from_u16(r.status).unwrap_or(hyper::StatusCode::INTERNAL_SERVER_ERROR);
    let h = resp.headers_mut();
    let fixed = [
        ("content-type", r.content_type.as_str()),
        ("x-content-type-options", "nosniff"),
        ("x-frame-options", "DENY"),
        ("referrer-policy", "no-referrer"),
        ("cross-origin-resource-policy", "same-origin"),
        ("cache-control", "no-store"),
    ];
    for (k, v) in fixed
        .iter()
        .copied()
        .chain(r.headers.iter().map(|(k, v)| (k.as_str(), v.as_str())))
    {
        if let (Ok(k), Ok(v)) = (
            HeaderName::try_from(k),
            HeaderValue::from_bytes(v.as_bytes()),
        ) {
            // Later values (a response's own Cache-Control) replace defaults.
            h.insert(k, v);
        }
    }
    resp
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
