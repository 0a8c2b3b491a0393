//! Bounded input: every file proctex reads (descriptions, scenes, images,
//! meshes) is read through [`read_capped`], and every image decode is
//! checked against a [`MemoryBudget`] before anything is allocated.
//!
//! - **Only regular files.** A folder, FIFO, socket or device (`/dev/zero`,
//!   `/dev/stdin`) is refused before it is read: a FIFO would block and a
//!   device can be endless. The check is made on the path and again on the
//!   opened file (opened non-blocking on Linux, so a FIFO swapped in
//!   between cannot block the open).
//! - **A size cap per kind of file** ([`TEXT_CAP`], [`MESH_CAP`], the image
//!   cap is the memory budget): a larger file is an error naming it, its
//!   size and the cap, found from its metadata before reading and enforced
//!   while reading (a file that grows is cut off, not read on).
//! - **A memory budget per image decode** ([`MemoryBudget`]): the file's
//!   bytes, the decoder's buffer and the `f32` table together. The default
//!   is [`MemoryBudget::DEFAULT`] (2 GiB); the environment variable
//!   `PROCTEX_MAX_MEMORY` (bytes, or with a `K`/`M`/`G`/`T` suffix, binary
//!   units: `8G`, `512MiB`) replaces it for the process.

use std::io::Read;
use std::path::Path;

/// Largest description or scene file (TOML text): 64 MiB.
pub const TEXT_CAP: u64 = 64 << 20;
/// Largest mesh file (OBJ): 512 MiB.
pub const MESH_CAP: u64 = 512 << 20;

/// `bytes` for messages: `3.8 GiB`, `512 MiB`, `700 bytes` (binary units,
/// one decimal below 10, none above).
#[must_use]
pub fn human_bytes(bytes: u64) -> String {
    const UNITS: [&str; 5] = ["KiB", "MiB", "GiB", "TiB", "PiB"];
    if bytes < 1024 {
        return format!("{bytes} bytes");
    }
    let mut v = bytes as f64 / 1024.0;
    let mut unit = 0;
    while v >= 1024.0 && unit + 1 < UNITS.len() {
        v /= 1024.0;
        unit += 1;
    }
    if v < 9.95 {
        format!("{v:.1} {}", UNITS[unit])
    } else {
        format!("{v:.0} {}", UNITS[unit])
    }
}

/// Why a file is not a regular file, if it is not.
fn not_regular(ft: std::fs::FileType) -> Option<&'static str> {
    if ft.is_file() {
        return None;
    }
    if ft.is_dir() {
        return Some("a folder");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if ft.is_fifo() {
            return Some("a FIFO (named pipe)");
        }
        if ft.is_socket() {
            return Some("a socket");
        }
        if ft.is_char_device() || ft.is_block_device() {
            return Some("a device");
        }
    }
    Some("not a regular file")
}

fn refuse(what: &str) -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::InvalidInput,
        format!("it is {what}; only regular files are read"),
    )
}

fn too_big(size: u64, cap: u64, kind: &str) -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::FileTooLarge,
        format!(
            "{} is larger than the {} limit for {kind}",
            if size > cap {
                human_bytes(size)
            } else {
                "the file".to_owned()
            },
            human_bytes(cap)
        ),
    )
}

/// Reads a whole regular file of at most `cap` bytes; `kind` names the kind
/// of file in the message (`image files`).
///
/// # Errors
/// An `io::Error` (for the caller's "cannot read 'PATH'" error) when the
/// file cannot be opened or read, is not a regular file (kind
/// `InvalidInput`), or is larger than `cap` (kind `FileTooLarge`; the
/// message states both sizes).
pub fn read_capped(path: &Path, cap: u64, kind: &str) -> std::io::Result<Vec<u8>> {
    if let Some(what) = not_regular(std::fs::metadata(path)?.file_type()) {
        return Err(refuse(what));
    }
    let mut opts = std::fs::OpenOptions::new();
    opts.read(true);
    #[cfg(target_os = "linux")]
    {
        use std::os::unix::fs::OpenOptionsExt;
        opts.custom_flags(libc::O_NONBLOCK);
    }
    let file = opts.open(path)?;
    let meta = file.metadata()?;
    if let Some(what) = not_regular(meta.file_type()) {
        return Err(refuse(what));
    }
    if meta.len() > cap {
        return Err(too_big(meta.len(), cap, kind));
    }
    let mut bytes = Vec::new();
    bytes
        .try_reserve_exact(meta.len() as usize)
        .map_err(|_| std::io::Error::from(std::io::ErrorKind::OutOfMemory))?;
    file.take(cap.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > cap {
        return Err(too_big(bytes.len() as u64, cap, kind));
    }
    Ok(bytes)
}

/// [`read_capped`] for UTF-8 text.
///
/// # Errors
/// As [`read_capped`], and kind `InvalidData` for text that is not UTF-8.
pub fn read_text_capped(path: &Path, cap: u64, kind: &str) -> std::io::Result<String> {
    String::from_utf8(read_capped(path, cap, kind)?).map_err(|_| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        )
    })
}

/// The memory one image decode may use: the file's bytes, the decoder's
/// buffer and the `f32` table together (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MemoryBudget {
    /// Bytes allowed.
    pub bytes: u64,
}

impl MemoryBudget {
    /// 2 GiB: a 16384 x 16384 8-bit RGB image fits (kept at its native
    /// depth, see [`crate::table::texture`]), as does a 8192 x 8192 16-bit
    /// RGBA one; more needs `PROCTEX_MAX_MEMORY`.
    pub const DEFAULT: MemoryBudget = MemoryBudget { bytes: 2 << 30 };
    /// The environment variable that replaces [`MemoryBudget::DEFAULT`].
    pub const ENV: &'static str = "PROCTEX_MAX_MEMORY";

    /// The process's budget: `PROCTEX_MAX_MEMORY` if set and valid (read
    /// once), else [`MemoryBudget::DEFAULT`]. An invalid value is ignored
    /// here; [`MemoryBudget::from_env_checked`] reports it.
    #[must_use]
    pub fn from_env() -> MemoryBudget {
        static BUDGET: std::sync::OnceLock<MemoryBudget> = std::sync::OnceLock::new();
        *BUDGET.get_or_init(|| {
            MemoryBudget::from_env_checked()
                .ok()
                .unwrap_or(MemoryBudget::DEFAULT)
        })
    }

    /// The budget `PROCTEX_MAX_MEMORY` sets (the default when unset).
    ///
    /// # Errors
    /// The message for a value that is not a byte count.
    pub fn from_env_checked() -> Result<MemoryBudget, String> {
        match std::env::var(Self::ENV) {
            Err(_) => Ok(MemoryBudget::DEFAULT),
            Ok(v) => parse_bytes(&v)
                .map(|bytes| MemoryBudget { bytes })
                .ok_or_else(|| {
                    format!(
                        "{}='{v}' is not a byte count (e.g. 4G, 512MiB, 1073741824)",
                        Self::ENV
                    )
                }),
        }
    }
}

/// Parses `123`, `4G`, `4GiB`, `4gb`, `512M`, `1.5G` (binary units, at
/// least 1 byte).
#[must_use]
pub fn parse_bytes(text: &str) -> Option<u64> {
    let t = text.trim();
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(t.len());
    let (num, unit) = t.split_at(split);
    let mult: u64 = match unit.trim().to_ascii_lowercase().as_str() {
        "" | "b" => 1,
        "k" | "kb" | "kib" => 1 << 10,
        "m" | "mb" | "mib" => 1 << 20,
        "g" | "gb" | "gib" => 1 << 30,
        "t" | "tb" | "tib" => 1 << 40,
        _ => return None,
    };
    let v: f64 = num.parse().ok()?;
    let bytes = v * mult as f64;
    (bytes.is_finite() && bytes >= 1.0 && bytes < u64::MAX as f64).then_some(bytes as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn human_bytes_reads_well() {
        assert_eq!(human_bytes(0), "0 bytes");
        assert_eq!(human_bytes(1023), "1023 bytes");
        assert_eq!(human_bytes(1024), "1.0 KiB");
        assert_eq!(human_bytes(3 << 30), "3.0 GiB");
        assert_eq!(human_bytes(4_800_000_000), "4.5 GiB");
        assert_eq!(human_bytes(512 << 20), "512 MiB");
        assert_eq!(human_bytes(u64::MAX), "16384 PiB");
    }

    #[test]
    fn byte_counts_parse() {
        assert_eq!(parse_bytes("123"), Some(123));
        assert_eq!(parse_bytes("4G"), Some(4 << 30));
        assert_eq!(parse_bytes(" 4 GiB "), Some(4 << 30));
        assert_eq!(parse_bytes("512mb"), Some(512 << 20));
        assert_eq!(parse_bytes("1.5K"), Some(1536));
        for bad in ["", "G", "-1", "0", "4X", "1e3", "nan", "99999999999T"] {
            assert_eq!(parse_bytes(bad), None, "{bad}");
        }
    }

    #[test]
    fn regular_files_are_read_up_to_the_cap() {
        let dir = std::env::temp_dir().join(format!("proctex-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("a.txt");
        std::fs::write(&f, b"0123456789").unwrap();
        assert_eq!(read_capped(&f, 10, "test files").unwrap(), b"0123456789");
        let e = read_capped(&f, 9, "test files").unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::FileTooLarge);
        assert!(
            e.to_string().contains("9 bytes limit for test files"),
            "{e}"
        );
        let e = read_capped(&dir, 100, "test files").unwrap_err();
        assert!(e.to_string().contains("a folder"), "{e}");
        std::fs::write(&f, [0xff, 0xfe]).unwrap();
        assert!(read_text_capped(&f, 10, "t").is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn devices_are_refused_without_reading() {
        // `/dev/zero` would never end; `/dev/null` is empty but no file.
        for dev in ["/dev/zero", "/dev/null", "/dev/urandom"] {
            let e = read_capped(Path::new(dev), 1 << 30, "t").unwrap_err();
            assert!(e.to_string().contains("a device"), "{dev}: {e}");
        }
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_fifo_is_refused_without_blocking() {
        let dir = std::env::temp_dir().join(format!("proctex-fifo-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fifo = dir.join("f.png");
        // coreutils' mkfifo (no `unsafe` outside the kernel layer).
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        assert!(made.is_ok_and(|s| s.success()), "mkfifo failed");
        let e = read_capped(&fifo, 1 << 20, "t").unwrap_err();
        assert!(e.to_string().contains("FIFO"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
