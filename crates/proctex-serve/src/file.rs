//! File mode: the served description file, watched for external edits and
//! saved atomically.
//!
//! The file is polled (size, modification time and inode, and a SHA-256
//! of the content when any of them changes or the file was modified within
//! two seconds of the last read): simple, portable and cheap for one small
//! file; a new content hash increments [`Snapshot::version`]. Saving writes
//! a temporary file in the same folder (`tempfile::NamedTempFile`), syncs
//! it and renames it over the target, so a failed save leaves the old file
//! whole; it is refused when the file on disk is not the one the browser
//! loaded (its hash differs from the one the browser sends).

use serde::Serialize;
use sha2::{Digest, Sha256};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::SystemTime;

/// The hash reported for a file that does not exist (or cannot be read).
pub const MISSING: &str = "missing";

/// What the browser is told about the file on disk.
#[derive(Clone, Debug, Serialize, PartialEq, Eq)]
pub struct Snapshot {
    /// Increments each time the content on disk changes.
    pub version: u64,
    /// SHA-256 of the content (hex), or [`MISSING`].
    pub hash: String,
    /// The content (None when the file is missing or not UTF-8).
    pub text: Option<String>,
    /// Why there is no text, if there is none.
    pub error: Option<String>,
}

struct State {
    snap: Snapshot,
    /// The file's stamp when it was last read.
    stamp: Option<Stamp>,
    /// When it was last read.
    read_at: SystemTime,
}

/// What a poll compares before reading the file again: its size,
/// modification time and (on Unix) inode, so an editor that saves by
/// renaming a new file over the old one is seen even when size and time
/// agree.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Stamp {
    len: u64,
    modified: SystemTime,
    ino: u64,
}

/// A file modified less than this before it was read may have been
/// written again within the same timestamp tick (coarse file-system
/// clocks), unseen by its stamp: it is read again, as Git does with
/// "racily clean" entries.
const RACY: std::time::Duration = std::time::Duration::from_secs(2);

/// A description file being served.
pub struct Watched {
    path: PathBuf,
    dir: PathBuf,
    display: String,
    state: Mutex<State>,
}

/// Why a save failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SaveError {
    /// The file changed on disk since the browser loaded it.
    #[error(
        "the file changed on disk since it was loaded; reload it or overwrite it deliberately"
    )]
    Conflict(Snapshot),
    /// Writing failed (the file on disk is unchanged).
    #[error("cannot save '{path}': {source} (the file on disk is unchanged)")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
}

/// SHA-256 of `bytes` in hex.
#[must_use]
pub fn hash(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

fn stamp(path: &Path) -> Option<Stamp> {
    let m = std::fs::metadata(path).ok()?;
    #[cfg(unix)]
    let ino = std::os::unix::fs::MetadataExt::ino(&m);
    #[cfg(not(unix))]
    let ino = 0;
    Some(Stamp {
        len: m.len(),
        modified: m.modified().ok()?,
        ino,
    })
}

fn read(path: &Path) -> (String, Option<String>, Option<String>) {
    match std::fs::read(path) {
        Ok(b) => {
            let h = hash(&b);
            match String::from_utf8(b) {
                Ok(t) => (h, Some(t), None),
                Err(_) => (h, None, Some("the file is not UTF-8 text".into())),
            }
        }
        Err(e) => (
            MISSING.into(),
            None,
            Some(format!("cannot read the file: {e}")),
        ),
    }
}

impl Watched {
    /// Opens `path` for serving: it must exist and be UTF-8 text. Symlinks
    /// are resolved, so saving writes the file the link points to.
    ///
    /// # Errors
    /// An I/O error naming the path, or invalid data for a non-UTF-8 file.
    pub fn open(path: &Path) -> std::io::Result<Watched> {
        let canonical = path.canonicalize()?;
        let dir = canonical
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("/"));
        let stamp = stamp(&canonical);
        let read_at = SystemTime::now();
        let (h, text, error) = read(&canonical);
        if let Some(e) = error {
            return Err(std::io::Error::new(std::io::ErrorKind::InvalidData, e));
        }
        Ok(Watched {
            display: path.display().to_string(),
            path: canonical,
            dir,
            state: Mutex::new(State {
                snap: Snapshot {
                    version: 1,
                    hash: h,
                    text,
                    error: None,
                },
                stamp,
                read_at,
            }),
        })
    }

    /// The canonical path of the file.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The canonical folder of the file (relative paths resolve here).
    #[must_use]
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The path as given on the command line (for messages and commands).
    #[must_use]
    pub fn display(&self) -> &str {
        &self.display
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Looks at the file on disk and returns the current snapshot (a new
    /// version if the content changed).
    pub fn poll(&self) -> Snapshot {
        let mut st = self.lock();
        Self::refresh(&self.path, &mut st);
        st.snap.clone()
    }

    fn refresh(path: &Path, st: &mut State) {
        let now = stamp(path);
        let settled = |s: &Stamp| s.modified + RACY < st.read_at;
        if now.is_some() && now == st.stamp && now.as_ref().is_some_and(settled) {
            return;
        }
        st.stamp = now;
        st.read_at = SystemTime::now();
        let (h, text, error) = read(path);
        if h != st.snap.hash || error != st.snap.error {
            st.snap = Snapshot {
                version: st.snap.version + 1,
                hash: h,
                text,
                error,
            };
        }
    }

    /// Writes `text` atomically if the file on disk still has hash `base`.
    ///
    /// # Errors
    /// [`SaveError::Conflict`] (with the current snapshot) when the file
    /// changed; [`SaveError::Io`] when writing fails, leaving the old file.
    pub fn save(&self, text: &str, base: &str) -> Result<Snapshot, SaveError> {
        self.save_with(text, base, |f, bytes| f.write_all(bytes))
    }

    /// [`Watched::save`] with the temporary file's content written by
    /// `write` (the tests make it fail half-way).
    fn save_with(
        &self,
        text: &str,
        base: &str,
        write: impl FnOnce(&mut std::fs::File, &[u8]) -> std::io::Result<()>,
    ) -> Result<Snapshot, SaveError> {
        let mut st = self.lock();
        // Look at the disk itself, not at the last poll: an edit between two
        // polls must still be noticed.
        st.stamp = None;
        Self::refresh(&self.path, &mut st);
        if st.snap.hash != base {
            return Err(SaveError::Conflict(st.snap.clone()));
        }
        let io = |source| SaveError::Io {
            path: self.display.clone(),
            source,
        };
        let name = self
            .path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let mut tmp = tempfile::Builder::new()
            .prefix(&format!(".{name}."))
            .suffix(".tmp")
            .tempfile_in(&self.dir)
            .map_err(io)?;
        write(tmp.as_file_mut(), text.as_bytes()).map_err(io)?;
        if let Ok(meta) = std::fs::metadata(&self.path) {
            // Keep the file's permissions (the temporary file is 0600).
            tmp.as_file()
                .set_permissions(meta.permissions())
                .map_err(io)?;
        }
        tmp.as_file().sync_all().map_err(io)?;
        tmp.persist(&self.path).map_err(|e| io(e.error))?;
        st.stamp = stamp(&self.path);
        st.read_at = SystemTime::now();
        let h = hash(text.as_bytes());
        if h != st.snap.hash || st.snap.error.is_some() {
            st.snap = Snapshot {
                version: st.snap.version + 1,
                hash: h,
                text: Some(text.to_owned()),
                error: None,
            };
        }
        Ok(st.snap.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn external_edits_bump_the_version() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a.toml");
        std::fs::write(&p, "one").unwrap();
        let w = Watched::open(&p).unwrap();
        let s1 = w.poll();
        assert_eq!(s1.text.as_deref(), Some("one"));
        std::fs::write(&p, "two!").unwrap();
        let s2 = w.poll();
        assert_eq!(s2.text.as_deref(), Some("two!"));
        assert_eq!(s2.version, s1.version + 1);
        // Nothing changed: the same version.
        assert_eq!(w.poll().version, s2.version);
    }

    #[test]
    fn a_same_size_rewrite_within_one_clock_tick_is_seen() {
        // Written, read and rewritten with the same size within
        // microseconds: size and modification time may both agree.
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a.toml");
        std::fs::write(&p, "one").unwrap();
        let w = Watched::open(&p).unwrap();
        std::fs::write(&p, "two").unwrap();
        assert_eq!(w.poll().text.as_deref(), Some("two"));
        std::fs::write(&p, "six").unwrap();
        assert_eq!(w.poll().text.as_deref(), Some("six"));
    }

    #[test]
    fn an_editor_that_saves_by_renaming_is_seen() {
        // vim, VS Code and most editors write a new file and rename it
        // over the old one: the path is watched, not the inode.
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a.toml");
        std::fs::write(&p, "one").unwrap();
        let w = Watched::open(&p).unwrap();
        let v = w.poll().version;
        let tmp = d.path().join("a.toml~");
        std::fs::write(&tmp, "two").unwrap();
        std::fs::rename(&tmp, &p).unwrap();
        let s = w.poll();
        assert_eq!((s.text.as_deref(), s.version), (Some("two"), v + 1));
        // And saving afterwards writes the renamed-in file.
        w.save("three", &s.hash).unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "three");
    }

    #[test]
    fn save_is_atomic_and_checks_the_base() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a.toml");
        std::fs::write(&p, "one").unwrap();
        let w = Watched::open(&p).unwrap();
        let base = w.poll().hash;
        let s = w.save("saved", &base).unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "saved");
        assert_eq!(s.hash, hash(b"saved"));
        // A stale base is refused and the file is left alone.
        std::fs::write(&p, "external").unwrap();
        match w.save("mine", &s.hash) {
            Err(SaveError::Conflict(now)) => assert_eq!(now.text.as_deref(), Some("external")),
            other => panic!("{other:?}"),
        }
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "external");
        // No temporary file is left behind.
        let names: Vec<_> = std::fs::read_dir(d.path()).unwrap().collect();
        assert_eq!(names.len(), 1);
    }

    #[test]
    fn a_save_that_fails_half_way_leaves_the_file_whole() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a.toml");
        std::fs::write(&p, "the original text").unwrap();
        let w = Watched::open(&p).unwrap();
        let base = w.poll().hash;
        // The disk fills up after a few bytes of the new text.
        let r = w.save_with("a new text, longer than the first", &base, |f, b| {
            f.write_all(&b[..4])?;
            Err(std::io::Error::other("no space left on device"))
        });
        match r {
            Err(e @ SaveError::Io { .. }) => {
                let m = e.to_string();
                assert!(
                    m.contains("no space left") && m.contains("unchanged"),
                    "{m}"
                );
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "the original text");
        let names: Vec<_> = std::fs::read_dir(d.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "the temporary file is removed");
        // The version the browser holds is still the one on disk: a retry
        // with the same base succeeds.
        assert_eq!(w.poll().hash, base);
        w.save("a new text", &base).unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "a new text");
    }

    #[test]
    fn a_deleted_file_is_reported_and_saved_again_only_deliberately() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a.toml");
        std::fs::write(&p, "one").unwrap();
        let w = Watched::open(&p).unwrap();
        let base = w.poll().hash;
        std::fs::remove_file(&p).unwrap();
        let gone = w.poll();
        assert_eq!(gone.hash, MISSING);
        assert!(gone.text.is_none() && gone.error.is_some());
        // Saving on the old base is a conflict (the page asks first) ...
        assert!(matches!(w.save("two", &base), Err(SaveError::Conflict(_))));
        assert!(!p.exists());
        // ... and on the "missing" base it writes the file again.
        let s = w.save("two", MISSING).unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "two");
        assert_eq!((s.hash, s.error), (hash(b"two"), None));
    }

    #[cfg(unix)]
    #[test]
    fn save_keeps_permissions_and_follows_symlinks() {
        use std::os::unix::fs::PermissionsExt;
        let d = tempfile::tempdir().unwrap();
        let real = d.path().join("real.toml");
        std::fs::write(&real, "one").unwrap();
        std::fs::set_permissions(&real, std::fs::Permissions::from_mode(0o640)).unwrap();
        let link = d.path().join("link.toml");
        std::os::unix::fs::symlink(&real, &link).unwrap();
        let w = Watched::open(&link).unwrap();
        w.save("two", &hash(b"one")).unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read_to_string(&real).unwrap(), "two");
        let mode = std::fs::metadata(&real).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640);
    }

    #[test]
    fn a_non_utf8_file_is_refused() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a.toml");
        std::fs::write(&p, [0xff, 0xfe]).unwrap();
        assert!(Watched::open(&p).is_err());
    }
}
