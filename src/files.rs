//! Reading an input file whole, safely: only a regular file, and only up to a size bound, checked
//! before anything is read (a device such as `/dev/zero`, a FIFO or a huge file is refused with a
//! message instead of filling the memory or blocking).

use std::io::{ErrorKind, Read};
use std::path::Path;

/// An input file that could not be read: the OS error's kind (a missing file, a directory, no
/// permission, not a regular file, too large) and a message naming the file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReadError {
    pub kind: ErrorKind,
    pub message: String,
}

impl std::fmt::Display for ReadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ReadError {}

/// A byte count for a message: `4 MB` for whole megabytes, else bytes.
fn bytes(n: u64) -> String {
    if n >= 1 << 20 && n.is_multiple_of(1 << 20) { format!("{} MB", n >> 20) } else { format!("{n} bytes") }
}

/// The text of `path`, a regular file (a symbolic link to one is fine) of at most `max_bytes`
/// bytes of UTF-8; `what` names it in messages ("scenario file").
pub fn read_text(path: &Path, max_bytes: u64, what: &str) -> Result<String, ReadError> {
    let fail =
        |kind: ErrorKind, why: String| ReadError { kind, message: format!("cannot read {}: {why}", path.display()) };
    let checked = |meta: std::fs::Metadata| -> Result<(), ReadError> {
        if meta.is_dir() {
            return Err(fail(ErrorKind::IsADirectory, format!("it is a directory, not a {what}")));
        }
        if !meta.is_file() {
            return Err(fail(
                ErrorKind::InvalidInput,
                format!("it is not a regular file (a device, a pipe or a socket): give a {what}"),
            ));
        }
        if meta.len() > max_bytes {
            return Err(fail(
                ErrorKind::FileTooLarge,
                format!("it has {}, more than a {what} may have ({})", bytes(meta.len()), bytes(max_bytes)),
            ));
        }
        Ok(())
    };
    // The path's kind first: opening a FIFO would block until something writes to it.
    checked(std::fs::metadata(path).map_err(|e| fail(e.kind(), e.to_string()))?)?;
    let file = std::fs::File::open(path).map_err(|e| fail(e.kind(), e.to_string()))?;
    checked(file.metadata().map_err(|e| fail(e.kind(), e.to_string()))?)?;
    // A file that grows while it is read is still read no further than the bound.
    let mut raw = Vec::new();
    file.take(max_bytes + 1).read_to_end(&mut raw).map_err(|e| fail(e.kind(), e.to_string()))?;
    if raw.len() as u64 > max_bytes {
        return Err(fail(
            ErrorKind::FileTooLarge,
            format!("it has more than a {what} may have ({})", bytes(max_bytes)),
        ));
    }
    String::from_utf8(raw).map_err(|e| {
        fail(
            ErrorKind::InvalidData,
            format!("it is not UTF-8 text (byte {} is not): give a {what}", e.utf8_error().valid_up_to()),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str, bytes: &[u8]) -> std::path::PathBuf {
        let p = std::env::temp_dir().join(format!("avalanche-files-{}-{name}", std::process::id()));
        std::fs::write(&p, bytes).unwrap();
        p
    }

    #[test]
    fn a_regular_file_within_the_bound_is_read() {
        let p = tmp("ok.toml", b"[run]\nt_end = 1\n");
        assert_eq!(read_text(&p, 16, "scenario file").unwrap(), "[run]\nt_end = 1\n");
        std::fs::remove_file(p).ok();
    }

    #[test]
    fn devices_directories_missing_large_and_binary_files_are_refused_before_reading() {
        let e = read_text(Path::new("/dev/zero"), 1 << 22, "scenario file").unwrap_err();
        assert_eq!(e.kind, ErrorKind::InvalidInput);
        assert!(e.message.contains("/dev/zero") && e.message.contains("not a regular file"), "{e}");
        let e = read_text(Path::new("/tmp"), 1 << 22, "scenario file").unwrap_err();
        assert_eq!(e.kind, ErrorKind::IsADirectory);
        let e = read_text(Path::new("/nonexistent/x.toml"), 1 << 22, "scenario file").unwrap_err();
        assert_eq!(e.kind, ErrorKind::NotFound);
        let p = tmp("big.toml", &[b'#'; 5 << 20]);
        let e = read_text(&p, 4 << 20, "scenario file").unwrap_err();
        assert_eq!(e.kind, ErrorKind::FileTooLarge);
        assert!(e.message.contains("5 MB") && e.message.contains("(4 MB)"), "{e}");
        std::fs::remove_file(p).ok();
        let p = tmp("binary.toml", &[b'a', 0xff, b'b']);
        let e = read_text(&p, 16, "scenario file").unwrap_err();
        assert_eq!(e.kind, ErrorKind::InvalidData);
        assert!(e.message.contains("byte 1"), "{e}");
        std::fs::remove_file(p).ok();
    }
}
