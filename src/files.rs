//! Files as a command reads and writes them.
//!
//! - Reading an input file whole, safely: only a regular file, and only up to a size bound, checked
//!   before anything is read (a device such as `/dev/zero`, a FIFO or a huge file is refused with
//!   a message instead of filling the memory or blocking).
//! - Writing a command's outputs all or nothing ([`Outputs`]): each file is written under a hidden
//!   temporary name beside it and renamed to its own name only when the whole command has
//!   succeeded, so a command that fails leaves no file that could pass for a result (and an older
//!   result of the same name stays as it was).

use std::io::{ErrorKind, Read};
use std::path::{Path, PathBuf};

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
    read_text_sized(path, what, 0, |_| Ok(max_bytes))
}

/// The text of `path` as [`read_text`] reads it, with the bound in bytes that `bound` gives from
/// the file's first `head` bytes (or all of it, if shorter), before the rest is read: a format
/// whose header says how much follows (a raster's cell count) is bounded by what the header
/// says. An error of `bound` is the message, naming the file.
pub fn read_text_sized(
    path: &Path,
    what: &str,
    head: u64,
    bound: impl FnOnce(&[u8]) -> Result<u64, String>,
) -> Result<String, ReadError> {
    let fail =
        |kind: ErrorKind, why: String| ReadError { kind, message: format!("cannot read {}: {why}", path.display()) };
    let regular = |meta: &std::fs::Metadata| -> Result<(), ReadError> {
        if meta.is_dir() {
            return Err(fail(ErrorKind::IsADirectory, format!("it is a directory, not a {what}")));
        }
        if !meta.is_file() {
            return Err(fail(
                ErrorKind::InvalidInput,
                format!("it is not a regular file (a device, a pipe or a socket): give a {what}"),
            ));
        }
        Ok(())
    };
    let too_large = |max_bytes: u64, len: Option<u64>| {
        let has = len.map_or(String::new(), |n| format!(" {},", bytes(n)));
        fail(ErrorKind::FileTooLarge, format!("it has{has} more than a {what} may have ({})", bytes(max_bytes)))
    };
    // The path's kind first: opening a FIFO would block until something writes to it.
    regular(&std::fs::metadata(path).map_err(|e| fail(e.kind(), e.to_string()))?)?;
    let mut file = std::fs::File::open(path).map_err(|e| fail(e.kind(), e.to_string()))?;
    let meta = file.metadata().map_err(|e| fail(e.kind(), e.to_string()))?;
    regular(&meta)?;
    let mut raw = Vec::new();
    (&mut file).take(head).read_to_end(&mut raw).map_err(|e| fail(e.kind(), e.to_string()))?;
    let max_bytes = bound(&raw).map_err(|why| ReadError { kind: ErrorKind::InvalidData, message: why })?;
    if meta.len() > max_bytes {
        return Err(too_large(max_bytes, Some(meta.len())));
    }
    // A file that grows while it is read is still read no further than the bound.
    let left = (max_bytes + 1).saturating_sub(raw.len() as u64);
    file.take(left).read_to_end(&mut raw).map_err(|e| fail(e.kind(), e.to_string()))?;
    if raw.len() as u64 > max_bytes {
        return Err(too_large(max_bytes, None));
    }
    String::from_utf8(raw).map_err(|e| {
        fail(
            ErrorKind::InvalidData,
            format!("it is not UTF-8 text (byte {} is not): give a {what}", e.utf8_error().valid_up_to()),
        )
    })
}

/// The output files of one command, written under temporary names and renamed to their own
/// names by [`Outputs::commit`] at the end; dropped without a commit (the command failed), the
/// temporary files are removed.
#[derive(Debug, Default)]
pub struct Outputs {
    /// `(final path, temporary path)` in the order the files were asked for.
    files: Vec<(PathBuf, PathBuf)>,
}

impl Outputs {
    pub fn new() -> Self {
        Outputs::default()
    }

    /// The temporary path to write the output `path` into: `.NAME.partial-PID.EXT` in the same
    /// directory, hidden, with the extension kept (the picture encoders choose the format by it).
    /// Any file already there is removed; a directory at `path`, or the same `path` asked for
    /// twice, is an error.
    ///
    /// A `path` that exists and is not a regular file (`/dev/null`, `/dev/stdout`, a pipe) is
    /// written to directly, never replaced: it holds no file that could pass for a result. A
    /// symbolic link is followed: the file it points to is the one replaced, the link stays.
    pub fn file(&mut self, path: &Path) -> Result<PathBuf, String> {
        if path.is_dir() {
            return Err(format!("{} is a directory: give the name of the file to write", path.display()));
        }
        match std::fs::metadata(path) {
            Ok(m) if !m.is_file() => return Ok(path.to_path_buf()),
            _ => {}
        }
        let linked = std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
        let path = if linked {
            &std::fs::canonicalize(path).map_err(|e| format!("cannot write {}: {e}", path.display()))?
        } else {
            path
        };
        if self.files.iter().any(|(p, _)| p == path) {
            return Err(format!("{}: two outputs of the command would go to this one file", path.display()));
        }
        let name = path.file_name().ok_or_else(|| format!("{}: give a file name to write", path.display()))?;
        let name = Path::new(name);
        let stem = name.file_stem().unwrap_or(name.as_os_str()).to_string_lossy();
        let temp_name = match name.extension() {
            Some(ext) => format!(".{stem}.partial-{}.{}", std::process::id(), ext.to_string_lossy()),
            None => format!(".{stem}.partial-{}", std::process::id()),
        };
        let temp = path.with_file_name(temp_name);
        let _ = std::fs::remove_file(&temp);
        self.files.push((path.to_path_buf(), temp.clone()));
        Ok(temp)
    }

    /// Renames every file to its own name; the paths, in order.
    pub fn commit(mut self) -> Result<Vec<PathBuf>, String> {
        let files = std::mem::take(&mut self.files);
        let mut done = Vec::with_capacity(files.len());
        let mut rest = files.into_iter();
        while let Some((path, temp)) = rest.next() {
            if let Err(e) = std::fs::rename(&temp, &path) {
                let _ = std::fs::remove_file(&temp);
                for (_, t) in rest {
                    let _ = std::fs::remove_file(t);
                }
                return Err(format!("cannot write {}: {e}", path.display()));
            }
            done.push(path);
        }
        Ok(done)
    }
}

impl Drop for Outputs {
    fn drop(&mut self) {
        for (_, temp) in &self.files {
            let _ = std::fs::remove_file(temp);
        }
    }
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
    fn outputs_appear_under_their_names_only_when_committed() {
        let dir = std::env::temp_dir().join(format!("avalanche-outputs-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (a, b) = (dir.join("run.csv"), dir.join("peak.png"));
        std::fs::write(&a, "an older result").unwrap();
        let listing = || {
            let mut v: Vec<String> = std::fs::read_dir(&dir)
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect();
            v.sort();
            v
        };
        // A command that fails half-way: its files vanish, the older result stays as it was.
        {
            let mut out = Outputs::new();
            let ta = out.file(&a).unwrap();
            assert_eq!(ta, dir.join(format!(".run.partial-{}.csv", std::process::id())));
            std::fs::write(&ta, "half a").unwrap();
            let tb = out.file(&b).unwrap();
            assert!(tb.extension().unwrap() == "png");
            std::fs::write(&tb, "half b").unwrap();
            assert!(out.file(&a).unwrap_err().contains("two outputs"));
        }
        assert_eq!(listing(), ["run.csv"]);
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "an older result");
        // One that succeeds: both appear, complete.
        let mut out = Outputs::new();
        std::fs::write(out.file(&a).unwrap(), "new a").unwrap();
        std::fs::write(out.file(&b).unwrap(), "new b").unwrap();
        assert_eq!(out.commit().unwrap(), [a.clone(), b.clone()]);
        assert_eq!(listing(), ["peak.png", "run.csv"]);
        assert_eq!(std::fs::read_to_string(&a).unwrap(), "new a");
        std::fs::remove_dir_all(&dir).ok();
    }

    /// A device is written to, never replaced by a renamed file (`run -o /dev/null` replaced the
    /// machine's /dev/null with a regular file); a symbolic link's target is replaced, not the link.
    #[test]
    fn devices_are_written_to_directly_and_links_are_followed() {
        use std::os::unix::fs::FileTypeExt;
        let mut out = Outputs::new();
        assert_eq!(out.file(Path::new("/dev/null")).unwrap(), Path::new("/dev/null"));
        std::fs::write("/dev/null", "written through").unwrap();
        out.commit().unwrap();
        assert!(std::fs::metadata("/dev/null").unwrap().file_type().is_char_device());
        let dir = std::env::temp_dir().join(format!("avalanche-outputs-link-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (target, link) = (dir.join("result.csv"), dir.join("latest.csv"));
        std::fs::write(&target, "old").unwrap();
        std::os::unix::fs::symlink(&target, &link).unwrap();
        let mut out = Outputs::new();
        std::fs::write(out.file(&link).unwrap(), "new").unwrap();
        assert!(out.file(&target).unwrap_err().contains("two outputs"), "the link and its target are one file");
        out.commit().unwrap();
        assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
        std::fs::remove_dir_all(&dir).ok();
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
