//! Confining file access to the description's folder.
//!
//! A relative path from a request or from the description (an `image`
//! node's `path`) is accepted only if it is relative, has no `..`
//! component, and its canonical form (symlinks resolved) lies inside the
//! folder's canonical form. Everything else is refused before the file is
//! opened.

use std::path::{Component, Path, PathBuf};

/// Why a path was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum PathError {
    /// Empty, or contains a NUL byte.
    #[error("'{0}' is not a file name")]
    Malformed(String),
    /// Absolute (or with a drive or root prefix).
    #[error("'{0}' is absolute; only paths relative to the description's folder are allowed")]
    Absolute(String),
    /// Has a `..` component.
    #[error("'{0}' leaves the description's folder (`..`)")]
    Parent(String),
    /// Resolves (through a symlink) to a file outside the folder.
    #[error("'{0}' resolves to a file outside the description's folder")]
    Escapes(String),
    /// Does not exist (or cannot be resolved).
    #[error("'{0}' does not exist in the description's folder")]
    NotFound(String),
    /// There is no folder: the served description is a preset.
    #[error("'{0}': a preset has no folder; serve a description file (proctex serve FILE.toml) to read files")]
    NoFolder(String),
}

/// The canonical path of `rel` inside the canonical folder `dir`.
///
/// # Errors
/// [`PathError`] when the path is malformed, absolute, has `..`, does not
/// exist, or resolves outside `dir`.
pub fn resolve_in(dir: &Path, rel: &str) -> Result<PathBuf, PathError> {
    if rel.is_empty() || rel.contains('\0') {
        return Err(PathError::Malformed(rel.into()));
    }
    // Both separators count, whatever the platform: a request names the
    // same file on every system.
    if rel.starts_with(['/', '\\']) || rel.get(1..2) == Some(":") {
        return Err(PathError::Absolute(rel.into()));
    }
    let normalised = rel.replace('\\', "/");
    let p = Path::new(&normalised);
    for c in p.components() {
        match c {
            Component::Normal(_) | Component::CurDir => {}
            Component::ParentDir => return Err(PathError::Parent(rel.into())),
            Component::RootDir | Component::Prefix(_) => {
                return Err(PathError::Absolute(rel.into()))
            }
        }
    }
    let joined = dir.join(p);
    let canonical = joined
        .canonicalize()
        .map_err(|_| PathError::NotFound(rel.into()))?;
    if !canonical.starts_with(dir) {
        return Err(PathError::Escapes(rel.into()));
    }
    Ok(canonical)
}

/// Decodes `%XX` escapes of a URL path segment; `None` for a malformed
/// escape or a result that is not UTF-8.
#[must_use]
pub fn percent_decode(s: &str) -> Option<String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = s.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_paths_inside_resolve() {
        let d = tempfile::tempdir().unwrap();
        let dir = d.path().canonicalize().unwrap();
        std::fs::create_dir(dir.join("sub")).unwrap();
        std::fs::write(dir.join("sub/a.png"), b"x").unwrap();
        assert_eq!(
            resolve_in(&dir, "sub/a.png").unwrap(),
            dir.join("sub/a.png")
        );
        assert_eq!(
            resolve_in(&dir, "./sub/a.png").unwrap(),
            dir.join("sub/a.png")
        );
    }

    #[test]
    fn traversal_is_refused() {
        let d = tempfile::tempdir().unwrap();
        let dir = d.path().canonicalize().unwrap();
        std::fs::create_dir(dir.join("sub")).unwrap();
        assert!(matches!(
            resolve_in(&dir, "../x"),
            Err(PathError::Parent(_))
        ));
        assert!(matches!(
            resolve_in(&dir, "sub/../../x"),
            Err(PathError::Parent(_))
        ));
        assert!(matches!(
            resolve_in(&dir, "sub\\..\\..\\x"),
            Err(PathError::Parent(_))
        ));
        assert!(matches!(
            resolve_in(&dir, "/etc/passwd"),
            Err(PathError::Absolute(_))
        ));
        assert!(matches!(
            resolve_in(&dir, "C:/x"),
            Err(PathError::Absolute(_))
        ));
        assert!(matches!(resolve_in(&dir, ""), Err(PathError::Malformed(_))));
        assert!(matches!(
            resolve_in(&dir, "a\0b"),
            Err(PathError::Malformed(_))
        ));
        assert!(matches!(
            resolve_in(&dir, "missing.png"),
            Err(PathError::NotFound(_))
        ));
    }

    #[cfg(unix)]
    #[test]
    fn symlinks_out_of_the_folder_are_refused() {
        let outside = tempfile::tempdir().unwrap();
        std::fs::write(outside.path().join("secret.png"), b"x").unwrap();
        let d = tempfile::tempdir().unwrap();
        let dir = d.path().canonicalize().unwrap();
        std::os::unix::fs::symlink(outside.path().join("secret.png"), dir.join("link.png"))
            .unwrap();
        std::os::unix::fs::symlink(outside.path(), dir.join("linkdir")).unwrap();
        assert!(matches!(
            resolve_in(&dir, "link.png"),
            Err(PathError::Escapes(_))
        ));
        assert!(matches!(
            resolve_in(&dir, "linkdir/secret.png"),
            Err(PathError::Escapes(_))
        ));
    }

    #[test]
    fn percent_decoding() {
        assert_eq!(percent_decode("a%2e%2E/b").as_deref(), Some("a../b"));
        assert_eq!(percent_decode("%zz"), None);
        assert_eq!(percent_decode("%4"), None);
        assert_eq!(percent_decode("plain").as_deref(), Some("plain"));
    }
}
