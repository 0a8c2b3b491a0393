//! Writing images atomically: encode into a temporary file in the target's
//! folder, then rename it over the target. A failed or interrupted run leaves
//! no partial file under the requested name.

use crate::error::CliError;
use glam::Vec3;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Size limits of one kind of output, for [`parse_size`].
///
/// One rule for every command: a side is 1..=`max_side` pixels and the
/// pixel count at most `max_pixels`; a refused size is reported with the
/// memory (or file size) it would need, `bytes_per_pixel` per pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SizeLimit {
    /// Largest accepted width or height, in pixels.
    pub max_side: u32,
    /// Largest accepted `width * height`.
    pub max_pixels: u64,
    /// Bytes per pixel the output needs (memory for in-memory outputs, file
    /// bytes for streamed ones); only used in the error message.
    pub bytes_per_pixel: u64,
    /// Why the limit exists, completing "the limit is ... because ...".
    pub reason: &'static str,
}

impl SizeLimit {
    /// Images built whole in memory as f32 RGB (gallery, render, resample):
    /// each side at most 16384, at most 2^27 pixels (1.5 GiB of f32 RGB,
    /// which keeps a run under ~1.6 GiB of working memory).
    pub const IN_MEMORY: SizeLimit = SizeLimit {
        max_side: 16_384,
        max_pixels: 1 << 27,
        bytes_per_pixel: 12,
        reason: "the image is held in memory as 32-bit float RGB",
    };
    /// Images evaluated and encoded in row bands (bake and normalmap to PNG
    /// or NPY): each side at most 65536, at most 2^32 pixels; memory does not
    /// grow with the size, so the message states the uncompressed file size
    /// (16-bit RGB).
    pub const STREAMED: SizeLimit = SizeLimit {
        max_side: 65_536,
        max_pixels: 1 << 32,
        bytes_per_pixel: 6,
        reason: "the uncompressed 16-bit RGB data alone takes",
    };
}

/// Parses `WxH` (or a single `N` for a square, `x` or `X` as separator,
/// spaces around the numbers allowed) and checks it against `limit`.
///
/// # Errors
/// [`CliError::Invalid`] naming `--size` when the text is not two positive
/// integers, a side is 0, or the size exceeds `limit` (the message states the
/// limits and the bytes the size would need).
pub fn parse_size(s: &str, limit: &SizeLimit) -> Result<(u32, u32), CliError> {
    let bad = |m: String| CliError::Invalid {
        option: "--size",
        message: m,
    };
    let (w, h) = s.split_once(['x', 'X']).unwrap_or((s, s));
    let parse = |t: &str| -> Result<u64, CliError> {
        let t = t.trim();
        // Digits only (no sign); very long numbers are "too large", not malformed.
        if t.is_empty() || !t.bytes().all(|b| b.is_ascii_digit()) {
            return Err(bad(format!(
                "'{s}' is not WxH with positive integers (e.g. 512x512)"
            )));
        }
        Ok(t.parse::<u64>().unwrap_or(u64::MAX))
    };
    let (w, h) = (parse(w)?, parse(h)?);
    if w == 0 || h == 0 {
        return Err(bad(format!("'{s}': width and height must be at least 1")));
    }
    let side = u64::from(limit.max_side);
    let px = w.saturating_mul(h);
    if w > side || h > side || px > limit.max_pixels {
        let need = proctex::input::human_bytes(px.saturating_mul(limit.bytes_per_pixel));
        return Err(bad(format!(
            "'{s}' is too large: each side at most {} and at most {} pixels in all ({}: {need} at this size)",
            limit.max_side, limit.max_pixels, limit.reason
        )));
    }
    // Both fit in u32: max_side is a u32.
    Ok((w as u32, h as u32))
}

/// An output file written atomically: bytes go to a temporary file in the
/// target's folder (so the rename cannot cross file systems), created by
/// `tempfile` with an unpredictable name (`.proctex-XXXXXX.tmp`, short
/// whatever the target's name) and `O_EXCL`, so a file or symlink planted
/// there is never opened, followed or truncated. [`commit`](Self::commit)
/// syncs it and renames it over the target (replacing a symlink at the
/// target, not writing through it; an existing target's permissions are
/// kept). Dropping it uncommitted (an error, a panic) removes the
/// temporary file, and so does SIGINT/SIGTERM/SIGHUP ([`crate::cleanup`]),
/// so a failed or interrupted run leaves no partial file and an existing
/// file under the requested name untouched.
///
/// Used by every command: streamed bakes write through
/// [`writer`](Self::writer) band by band, in-memory encoders hand over their
/// bytes with [`commit_bytes`](Self::commit_bytes).
pub struct AtomicFile {
    target: PathBuf,
    /// `Some` until `commit` takes it.
    file: Option<Sink>,
    /// Where an in-memory output's bytes go on commit.
    memory: Option<MemoryOutput>,
    /// The registration of the temporary file with [`crate::cleanup`].
    pending: Option<u64>,
}

/// Where the bytes of an [`AtomicFile`] go: its temporary file, or memory
/// (`proctex serve` exports: the same encoders, no file written).
pub enum Sink {
    /// The buffered temporary file (removed when dropped).
    File(BufWriter<tempfile::NamedTempFile>),
    /// A growing buffer.
    Memory(std::io::Cursor<Vec<u8>>),
}

impl Write for Sink {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        match self {
            Sink::File(f) => f.write(b),
            Sink::Memory(m) => m.write(b),
        }
    }
    fn flush(&mut self) -> std::io::Result<()> {
        match self {
            Sink::File(f) => f.flush(),
            Sink::Memory(m) => m.flush(),
        }
    }
}

impl std::io::Seek for Sink {
    fn seek(&mut self, pos: std::io::SeekFrom) -> std::io::Result<u64> {
        match self {
            Sink::File(f) => f.seek(pos),
            Sink::Memory(m) => m.seek(pos),
        }
    }
}

/// The bytes an in-memory [`AtomicFile`] committed.
#[derive(Clone, Default)]
pub struct MemoryOutput(std::sync::Arc<std::sync::Mutex<Option<Vec<u8>>>>);

impl MemoryOutput {
    /// The committed bytes (None if the output was never committed).
    pub fn take(&self) -> Option<Vec<u8>> {
        self.0.lock().ok()?.take()
    }
}

/// The folder a target is written in (`.` for a bare file name).
fn folder_of(target: &Path) -> PathBuf {
    match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

impl AtomicFile {
    /// Creates the temporary file for `target`.
    ///
    /// # Errors
    /// [`CliError::Write`] when `target` has no file name, is a folder, or
    /// its folder does not exist or is not writable: found before any
    /// expensive work.
    pub fn create(target: &Path) -> Result<Self, CliError> {
        let fail = |source| CliError::Write {
            path: target.to_path_buf(),
            source,
        };
        let invalid = |m: &str| fail(std::io::Error::new(std::io::ErrorKind::InvalidInput, m));
        if target.file_name().is_none() {
            return Err(invalid("not a file name"));
        }
        if target.is_dir() {
            return Err(invalid("is a folder"));
        }
        let mut builder = tempfile::Builder::new();
        builder.prefix(".proctex-").suffix(".tmp");
        #[cfg(unix)]
        builder.permissions(new_file_permissions(target));
        let tmp = builder.tempfile_in(folder_of(target)).map_err(fail)?;
        let pending = Some(crate::cleanup::register(tmp.path().to_path_buf()));
        Ok(AtomicFile {
            target: target.to_path_buf(),
            file: Some(Sink::File(BufWriter::with_capacity(1 << 20, tmp))),
            memory: None,
            pending,
        })
    }

    /// An output kept in memory: the same writers and checks as a file
    /// named `target` (used in messages), but [`commit`](Self::commit) hands
    /// the bytes to the returned [`MemoryOutput`] and nothing is written to
    /// disk.
    pub fn in_memory(target: &Path) -> (Self, MemoryOutput) {
        let mem = MemoryOutput::default();
        (
            AtomicFile {
                target: target.to_path_buf(),
                file: Some(Sink::Memory(std::io::Cursor::new(Vec::new()))),
                memory: Some(mem.clone()),
                pending: None,
            },
            mem,
        )
    }

    /// The final path.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// The (buffered) writer of the temporary file (or the memory buffer).
    pub fn writer(&mut self) -> &mut Sink {
        // `file` is only taken by `commit`, which consumes `self`.
        self.file
            .as_mut()
            .expect("AtomicFile writer is present until commit")
    }

    /// A [`CliError::Write`] for this target.
    pub fn err(&self, source: std::io::Error) -> CliError {
        CliError::Write {
            path: self.target.clone(),
            source,
        }
    }

    /// Flushes and syncs the temporary file and renames it over the target.
    ///
    /// # Errors
    /// [`CliError::Write`] if flushing, syncing or renaming fails (the
    /// temporary file is then removed).
    pub fn commit(mut self) -> Result<(), CliError> {
        match self.file.take() {
            Some(Sink::File(f)) => {
                let tmp = f.into_inner().map_err(|e| self.err(e.into_error()))?;
                tmp.as_file().sync_all().map_err(|e| self.err(e))?;
                // Under the cleanup lock: a signal either removes the
                // temporary file or sees it renamed, never half of each.
                let mut list = crate::cleanup::lock();
                let persisted = tmp.persist(&self.target);
                if let Some(id) = self.pending.take() {
                    crate::cleanup::unregister_locked(&mut list, id);
                }
                drop(list);
                // A failed persist hands the file back; dropping it removes it.
                persisted.map_err(|e| self.err(e.error))?;
            }
            Some(Sink::Memory(m)) => {
                if let Some(Ok(mut slot)) = self.memory.as_ref().map(|o| o.0.lock()) {
                    *slot = Some(m.into_inner());
                }
            }
            None => {}
        }
        Ok(())
    }

    /// Writes `bytes` and commits.
    ///
    /// # Errors
    /// As [`commit`](Self::commit), or if writing fails.
    pub fn commit_bytes(mut self, bytes: &[u8]) -> Result<(), CliError> {
        if let Err(e) = self.writer().write_all(bytes) {
            return Err(self.err(e));
        }
        self.commit()
    }
}

/// A finished temporary file waiting to be renamed over its target
/// ([`AtomicFile::into_pending`]): a set of outputs (the frames of an
/// animation) is written in full, each closed, before any appears. Dropped
/// without [`rename`](Self::rename), the temporary file is removed.
pub struct PendingFile {
    target: PathBuf,
    /// The closed, synced temporary file (removed when dropped).
    tmp: Option<tempfile::NamedTempFile>,
    /// Its registration with [`crate::cleanup`].
    pending: Option<u64>,
}

impl PendingFile {
    /// Renames the temporary file over the target.
    ///
    /// # Errors
    /// [`CliError::Write`] if renaming fails (the temporary file is then
    /// removed).
    pub fn rename(mut self) -> Result<(), CliError> {
        if let Some(tmp) = self.tmp.take() {
            // As in `AtomicFile::commit`: under the cleanup lock.
            let mut list = crate::cleanup::lock();
            let persisted = tmp.persist(&self.target);
            if let Some(id) = self.pending.take() {
                crate::cleanup::unregister_locked(&mut list, id);
            }
            drop(list);
            persisted.map_err(|e| CliError::Write {
                path: self.target.clone(),
                source: e.error,
            })?;
        }
        Ok(())
    }
}

impl Drop for PendingFile {
    fn drop(&mut self) {
        // The `NamedTempFile` removes itself when dropped.
        self.tmp = None;
        if let Some(id) = self.pending.take() {
            crate::cleanup::unregister(id);
        }
    }
}

impl AtomicFile {
    /// Flushes, syncs and closes the temporary file without renaming it
    /// (a file of a set; see [`PendingFile`]).
    ///
    /// # Errors
    /// [`CliError::Write`] if flushing or syncing fails (the temporary file
    /// is then removed), or for an in-memory output (never part of a set).
    pub fn into_pending(mut self) -> Result<PendingFile, CliError> {
        match self.file.take() {
            Some(Sink::File(f)) => {
                let tmp = f.into_inner().map_err(|e| self.err(e.into_error()))?;
                tmp.as_file().sync_all().map_err(|e| self.err(e))?;
                Ok(PendingFile {
                    target: self.target.clone(),
                    tmp: Some(tmp),
                    pending: self.pending.take(),
                })
            }
            _ => Err(self.err(std::io::Error::new(
                std::io::ErrorKind::Unsupported,
                "an in-memory output cannot be one of a set of files",
            ))),
        }
    }
}

/// Writing into the temporary file (for encoders that own their writer,
/// such as [`proctex::encode::PngStream`] over a `&mut AtomicFile`).
impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.writer().write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.writer().flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        // The `NamedTempFile` removes itself when dropped (uncommitted).
        self.file = None;
        if let Some(id) = self.pending.take() {
            crate::cleanup::unregister(id);
        }
    }
}

/// The permissions the output gets: an existing target's (an overwrite
/// keeps its mode), else those of a new file (`0o666` less the umask).
#[cfg(unix)]
fn new_file_permissions(target: &Path) -> std::fs::Permissions {
    use std::os::unix::fs::PermissionsExt;
    match std::fs::metadata(target) {
        Ok(m) if m.is_file() => std::fs::Permissions::from_mode(m.permissions().mode() & 0o7777),
        // `open` applies the umask to this mode.
        _ => std::fs::Permissions::from_mode(0o666),
    }
}

/// Refuses two outputs of one command that name the same file (after
/// resolving their folders, so `a.png` and `./a.png` are one file): the
/// later rename would silently replace the earlier output.
///
/// # Errors
/// [`CliError::Invalid`] naming both options and the path.
pub fn distinct_outputs(outputs: &[(&'static str, &Path)]) -> Result<(), CliError> {
    let resolve = |p: &Path| -> PathBuf {
        match (std::fs::canonicalize(folder_of(p)), p.file_name()) {
            (Ok(dir), Some(name)) => dir.join(name),
            _ => p.to_path_buf(),
        }
    };
    for (i, (opt_a, a)) in outputs.iter().enumerate() {
        for (opt_b, b) in &outputs[..i] {
            if resolve(a) == resolve(b) {
                return Err(CliError::Invalid {
                    option: opt_a,
                    message: format!(
                        "'{}' is the same file as {opt_b} '{}'; give each output its own path",
                        a.display(),
                        b.display()
                    ),
                });
            }
        }
    }
    Ok(())
}

/// A linear-RGB image as an 8-bit sRGB PNG in memory (renders, galleries),
/// through the one PNG writer, [`proctex::encode`].
pub fn png_srgb8(
    path: &Path,
    width: u32,
    height: u32,
    pixels: &[Vec3],
) -> Result<Vec<u8>, CliError> {
    proctex::encode::png_srgb8(width, height, pixels).map_err(|e| encode_error(path, e))
}

/// 8-bit RGB samples that are already sRGB (pictures with text drawn into
/// them) as a PNG in memory.
pub fn png_rgb8(path: &Path, width: u32, height: u32, rgb: &[u8]) -> Result<Vec<u8>, CliError> {
    proctex::encode::png_bytes(width, height, proctex::encode::Layout::SRGB8, rgb)
        .map_err(|e| encode_error(path, e))
}

fn encode_error(path: &Path, e: png::EncodingError) -> CliError {
    CliError::Encode {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Checks that `path` names a PNG (for the commands that only write PNG;
/// `bake` accepts more, see `stream::Format::of`).
pub fn check_png_path(path: &Path) -> Result<(), CliError> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("png") => Ok(()),
        other => Err(CliError::Invalid {
            option: "-o",
            message: format!(
                "'{}': unsupported output format {}; allowed: .png",
                path.display(),
                other
                    .map(|e| format!("'.{e}'"))
                    .unwrap_or_else(|| "(no extension)".into())
            ),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: SizeLimit = SizeLimit {
        max_side: 100,
        max_pixels: 5_000,
        bytes_per_pixel: 4,
        reason: "test",
    };

    #[test]
    fn sizes_parse_both_forms() {
        assert_eq!(
            parse_size("64x32", &SizeLimit::IN_MEMORY).unwrap(),
            (64, 32)
        );
        assert_eq!(
            parse_size("64X32", &SizeLimit::IN_MEMORY).unwrap(),
            (64, 32)
        );
        assert_eq!(
            parse_size(" 8 x 9 ", &SizeLimit::IN_MEMORY).unwrap(),
            (8, 9)
        );
        assert_eq!(
            parse_size("128", &SizeLimit::IN_MEMORY).unwrap(),
            (128, 128)
        );
        assert_eq!(parse_size("1x1", &SMALL).unwrap(), (1, 1));
    }

    #[test]
    fn zero_and_malformed_sizes_are_refused() {
        for s in [
            "0", "0x5", "5x0", "", "x", "5x", "x5", "axb", "-4x4", "+4x4", "4.0x4", "4x4x4", "0x0",
        ] {
            let e = parse_size(s, &SizeLimit::STREAMED).unwrap_err().to_string();
            assert!(
                e.contains("--size") && e.contains(&format!("'{s}'")),
                "{s}: {e}"
            );
        }
        assert!(parse_size("0x5", &SMALL)
            .unwrap_err()
            .to_string()
            .contains("at least 1"));
    }

    #[test]
    fn limits_are_the_parameter() {
        // Each side and the pixel count, exactly at and one past the limit.
        assert!(parse_size("100x50", &SMALL).is_ok());
        assert!(parse_size("101x1", &SMALL).is_err());
        assert!(parse_size("50x101", &SMALL).is_err());
        assert!(parse_size("100x51", &SMALL).is_err());
        let m = SizeLimit::IN_MEMORY;
        assert!(parse_size("16384x8192", &m).is_ok());
        assert!(parse_size("16384x16384", &m).is_err());
        assert!(parse_size("16385x1", &m).is_err());
        let s = SizeLimit::STREAMED;
        assert_eq!(parse_size("65536", &s).unwrap(), (65_536, 65_536));
        assert!(parse_size("65537x1", &s).is_err());
        assert!(parse_size("32768x32768", &s).is_ok());
    }

    #[test]
    fn huge_sizes_are_too_large_not_malformed_and_state_the_memory() {
        for s in [
            "99999999999999999999999x2",
            "4294967296x1",
            "18446744073709551615",
        ] {
            let e = parse_size(s, &SizeLimit::STREAMED).unwrap_err().to_string();
            assert!(
                e.contains("too large") && e.contains("iB at this size"),
                "{s}: {e}"
            );
        }
        let e = parse_size("20000x20000", &SizeLimit::IN_MEMORY)
            .unwrap_err()
            .to_string();
        // 4e8 pixels * 12 bytes = 4.47 GiB.
        assert!(
            e.contains("32-bit float RGB: 4.5 GiB at this size") && e.contains("16384"),
            "{e}"
        );
        // A side over the limit of a small image: its real size, not "0.0 GiB".
        let e = parse_size("65537x1", &SizeLimit::STREAMED)
            .unwrap_err()
            .to_string();
        assert!(e.contains("384 KiB at this size"), "{e}");
    }

    #[test]
    fn committed_file_appears_whole() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("a.bin");
        let mut f = AtomicFile::create(&target).unwrap();
        f.writer().write_all(b"hello ").unwrap();
        f.writer().write_all(b"world").unwrap();
        assert!(!target.exists(), "nothing under the name before commit");
        f.commit().unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"hello world");
        AtomicFile::create(&target)
            .unwrap()
            .commit_bytes(b"new")
            .unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"new");
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "no temporary left"
        );
    }

    #[test]
    fn an_error_leaves_no_half_written_file_and_keeps_the_old_one() {
        let dir = tempfile::tempdir().unwrap();
        let fresh = dir.path().join("fresh.png");
        let old = dir.path().join("old.png");
        std::fs::write(&old, b"previous").unwrap();
        // A writer that fails half way: the error drops the file uncommitted.
        let half = |target: &Path| -> Result<(), CliError> {
            let mut f = AtomicFile::create(target)?;
            f.writer()
                .write_all(&[7u8; 3 << 20])
                .map_err(|e| f.err(e))?;
            Err(f.err(std::io::Error::other("encoder failed")))
        };
        assert!(half(&fresh).is_err());
        assert!(half(&old).is_err());
        assert!(!fresh.exists());
        assert_eq!(std::fs::read(&old).unwrap(), b"previous");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["old.png"], "temporary files removed");
    }

    #[test]
    fn a_missing_folder_fails_at_create() {
        let dir = tempfile::tempdir().unwrap();
        let e = AtomicFile::create(&dir.path().join("no/such/x.png"))
            .err()
            .unwrap();
        assert!(matches!(e, CliError::Write { .. }), "{e}");
        assert!(AtomicFile::create(Path::new("/")).is_err(), "no file name");
    }

    #[test]
    fn an_in_memory_output_writes_no_file() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("x.exr");
        let (mut f, mem) = AtomicFile::in_memory(&target);
        f.writer().write_all(b"abcd").unwrap();
        std::io::Seek::seek(f.writer(), std::io::SeekFrom::Start(1)).unwrap();
        f.writer().write_all(b"X").unwrap();
        f.commit().unwrap();
        assert_eq!(mem.take().as_deref(), Some(&b"aXcd"[..]));
        assert!(!target.exists());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
        // Not committed: no bytes.
        let (f, mem) = AtomicFile::in_memory(&target);
        drop(f);
        assert_eq!(mem.take(), None);
    }
    #[cfg(unix)]
    #[test]
    fn planted_symlinks_are_never_followed() {
        let dir = tempfile::tempdir().unwrap();
        let victim = dir.path().join("victim");
        std::fs::write(&victim, b"precious").unwrap();
        let target = dir.path().join("a.png");
        // Every name the old scheme (`.NAME.PID.tmp`) could have used for
        // nearby process ids, and the new prefix with common suffixes.
        let me = std::process::id();
        let mut planted = Vec::new();
        for pid in me.saturating_sub(50)..me + 50 {
            planted.push(dir.path().join(format!(".a.png.{pid}.tmp")));
        }
        for tail in ["", "000000", "aaaaaa", "XXXXXX"] {
            planted.push(dir.path().join(format!(".proctex-{tail}.tmp")));
        }
        for p in &planted {
            std::os::unix::fs::symlink(&victim, p).unwrap();
        }
        let mut f = AtomicFile::create(&target).unwrap();
        f.writer().write_all(b"pixels").unwrap();
        f.commit().unwrap();
        assert_eq!(std::fs::read(&victim).unwrap(), b"precious");
        assert_eq!(std::fs::read(&target).unwrap(), b"pixels");
        for p in &planted {
            assert!(p.symlink_metadata().unwrap().file_type().is_symlink());
        }
        // A symlink at the target is replaced, not written through.
        let link = dir.path().join("link.png");
        std::os::unix::fs::symlink(&victim, &link).unwrap();
        AtomicFile::create(&link)
            .unwrap()
            .commit_bytes(b"new")
            .unwrap();
        assert_eq!(std::fs::read(&victim).unwrap(), b"precious");
        assert!(!link.symlink_metadata().unwrap().file_type().is_symlink());
        assert_eq!(std::fs::read(&link).unwrap(), b"new");
    }

    #[test]
    fn a_250_byte_name_works() {
        let dir = tempfile::tempdir().unwrap();
        let name = format!("{}.png", "n".repeat(246));
        assert_eq!(name.len(), 250);
        let target = dir.path().join(&name);
        AtomicFile::create(&target)
            .unwrap()
            .commit_bytes(b"x")
            .unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"x");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn pending_temporaries_are_registered_until_commit_or_drop() {
        let dir = tempfile::tempdir().unwrap();
        let pending = |d: &Path| {
            crate::cleanup::lock()
                .iter()
                .filter(|(_, p)| p.starts_with(d))
                .count()
        };
        let f = AtomicFile::create(&dir.path().join("a.png")).unwrap();
        let g = AtomicFile::create(&dir.path().join("b.png")).unwrap();
        assert_eq!(pending(dir.path()), 2);
        // The registered path is the temporary file itself.
        for (_, p) in crate::cleanup::lock().iter() {
            if p.starts_with(dir.path()) {
                assert!(p.is_file(), "{}", p.display());
            }
        }
        f.commit_bytes(b"a").unwrap();
        assert_eq!(pending(dir.path()), 1);
        drop(g);
        assert_eq!(pending(dir.path()), 0);
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["a.png"]);
    }

    #[cfg(unix)]
    #[test]
    fn an_overwrite_keeps_the_mode_and_a_new_file_gets_the_default() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let old = dir.path().join("old.png");
        std::fs::write(&old, b"x").unwrap();
        std::fs::set_permissions(&old, std::fs::Permissions::from_mode(0o640)).unwrap();
        AtomicFile::create(&old)
            .unwrap()
            .commit_bytes(b"y")
            .unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&old), 0o640);
        // A new file: what `File::create` would give (0o666 less the umask).
        let plain = dir.path().join("plain");
        std::fs::File::create(&plain).unwrap();
        let fresh = dir.path().join("fresh.png");
        AtomicFile::create(&fresh)
            .unwrap()
            .commit_bytes(b"z")
            .unwrap();
        assert_eq!(mode(&fresh), mode(&plain));
    }

    #[test]
    fn a_folder_is_not_an_output() {
        let dir = tempfile::tempdir().unwrap();
        let e = AtomicFile::create(dir.path()).err().unwrap().to_string();
        assert!(e.contains("folder"), "{e}");
    }

    #[test]
    fn two_outputs_naming_one_file_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.png");
        let same = dir.path().join(".").join("a.png");
        let e = distinct_outputs(&[("-o", &a), ("--csv", &same)])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("--csv") && e.contains("-o") && e.contains("same file"),
            "{e}"
        );
        let b = dir.path().join("b.csv");
        distinct_outputs(&[("-o", &a), ("--csv", &b)]).unwrap();
        distinct_outputs(&[("-o", Path::new("x.png")), ("--csv", Path::new("./x.png"))])
            .unwrap_err();
    }
}
