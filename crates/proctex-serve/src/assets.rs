//! The page, embedded in the binary: the committed build of `web/`
//! (`web/dist/`, rebuilt by `npm run build` and checked by CI), so the
//! server needs no files and no network at run time.

macro_rules! dist {
    ($name:literal) => {
        include_bytes!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../web/dist/",
            $name
        ))
    };
}

/// One embedded file.
pub struct Asset {
    /// URL path.
    pub path: &'static str,
    /// `Content-Type`.
    pub mime: &'static str,
    /// The bytes.
    pub body: &'static [u8],
}

/// Every embedded file.
pub const ASSETS: &[Asset] = &[
    Asset {
        path: "/",
        mime: "text/html; charset=utf-8",
        body: dist!("index.html"),
    },
    Asset {
        path: "/app.js",
        mime: "text/javascript; charset=utf-8",
        body: dist!("app.js"),
    },
    Asset {
        path: "/app.css",
        mime: "text/css; charset=utf-8",
        body: dist!("app.css"),
    },
    Asset {
        path: "/licenses.txt",
        mime: "text/plain; charset=utf-8",
        body: dist!("licenses.txt"),
    },
    Asset {
        path: "/favicon.svg",
        mime: "image/svg+xml",
        body: dist!("favicon.svg"),
    },
];

/// The page's Content-Security-Policy: only its own scripts, styles,
/// images and API; no framing, no forms, no plugins.
pub const CSP: &str = "default-src 'none'; script-src 'self'; style-src 'self' 'unsafe-inline'; \
img-src 'self' data: blob:; connect-src 'self'; font-src 'self'; base-uri 'none'; \
form-action 'none'; frame-ancestors 'none'";

/// The asset at URL `path` (`/index.html` is `/`).
#[must_use]
pub fn find(path: &str) -> Option<&'static Asset> {
    let path = if path == "/index.html" { "/" } else { path };
    ASSETS.iter().find(|a| a.path == path)
}
