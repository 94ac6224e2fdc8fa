//! Output files, written whole or not at all. What a path names decides how ([`write_atomically`]):
//!
//! * a regular file (or a name not yet taken): the bytes go to a fresh temporary file beside it, which is
//!   synced and then renamed over it (a rename within one directory replaces the target atomically). On
//!   failure the temporary file is removed and the target is untouched;
//! * a symbolic link: followed; the link stays and its final target is replaced as above, in the
//!   target's directory;
//! * a FIFO or a character device (`/dev/null`, a terminal), or a link into the process's file
//!   descriptors (`/dev/fd/N`): opened and written directly, never replaced;
//! * `-` or `/dev/stdout`: standard output.
//!
//! Once a stop is requested ([`crate::interrupt`]), every write fails and a temporary file is removed,
//! never renamed into place.
//!
//! [`OutputPath`] checks a path before any work is done (its directory exists and is writable, it is not
//! a directory where a file is expected). The library crates compute and write onto any
//! [`std::io::Write`]; only this crate touches files.

mod path;

pub use path::{OutputKind, OutputPath, OutputPathError, OutputProblem};

use crate::interrupt::{self, Checked};
use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// An output file that could not be written; the operating system's error is the [`source`].
///
/// [`source`]: std::error::Error::source
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}: {source}", path.display())]
#[non_exhaustive]
pub struct WriteError {
    /// The target path, as given.
    pub path: PathBuf,
    /// The underlying error.
    pub source: io::Error,
}

/// How the bytes for a path are written (module docs).
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum Destination {
    /// Standard output.
    Stdout,
    /// Opened and written in place: a FIFO, a character device, a file descriptor's link.
    Direct(PathBuf),
    /// Replaced atomically: a regular file or a free name (the final target of any symbolic links).
    Replace(PathBuf),
}

/// Symbolic links followed before giving up (the usual limit of the operating system).
const MAX_LINKS: usize = 40;

/// `true` for `-` and `/dev/stdout`, the names of standard output.
pub(crate) fn names_stdout(path: &Path) -> bool {
    path.as_os_str() == "-" || path == Path::new("/dev/stdout")
}

/// Where the bytes for `path` go (module docs).
///
/// # Errors
/// A directory, a block device or socket, a loop of symbolic links, or the operating system's error
/// reading what the path names.
pub(crate) fn destination(path: &Path) -> io::Result<Destination> {
    if names_stdout(path) {
        return Ok(Destination::Stdout);
    }
    // `out.svg/` names a directory whether or not it exists: no file can be written there.
    if path
        .as_os_str()
        .to_string_lossy()
        .ends_with(std::path::is_separator)
    {
        return Err(io::Error::new(
            io::ErrorKind::IsADirectory,
            "ends with a separator, so it names a directory; a file is expected",
        ));
    }
    let mut at = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        let meta = match fs::symlink_metadata(&at) {
            Ok(m) => m,
            // A free name (or one under a non-directory, which the write then reports).
            Err(e)
                if matches!(
                    e.kind(),
                    io::ErrorKind::NotFound | io::ErrorKind::NotADirectory
                ) =>
            {
                return Ok(Destination::Replace(at));
            }
            Err(e) => return Err(e),
        };
        let kind = meta.file_type();
        if kind.is_symlink() {
            let target = fs::read_link(&at)?;
            let next = match at.parent() {
                Some(dir) if target.is_relative() => dir.join(&target),
                _ => target,
            };
            // `/dev/fd/N` and `/proc/self/fd/N` name open descriptors, not files to replace.
            if next.starts_with("/proc") {
                return Ok(Destination::Direct(path.to_path_buf()));
            }
            at = next;
        } else if kind.is_file() {
            return Ok(Destination::Replace(at));
        } else if kind.is_dir() {
            return Err(io::Error::new(
                io::ErrorKind::IsADirectory,
                "is a directory; a file is expected",
            ));
        } else if is_stream(&kind) {
            return Ok(Destination::Direct(at));
        } else {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                "is neither a regular file, a FIFO nor a character device",
            ));
        }
    }
    Err(io::Error::new(
        io::ErrorKind::InvalidInput,
        format!("more than {MAX_LINKS} symbolic links"),
    ))
}

/// A FIFO or a character device: written in place.
#[cfg(unix)]
fn is_stream(kind: &fs::FileType) -> bool {
    use std::os::unix::fs::FileTypeExt;
    kind.is_fifo() || kind.is_char_device()
}

/// Anything that is neither a file nor a directory nor a link (a device) is written in place.
#[cfg(not(unix))]
fn is_stream(_kind: &fs::FileType) -> bool {
    true
}

/// Writes `path` with `fill`, which writes its content onto a buffered writer: a regular file whole or not
/// at all, a FIFO, device or standard output in place (module docs). A closed standard output (`| head`)
/// is not an error.
///
/// # Errors
/// [`WriteError`] naming `path`: what it names cannot be written ([`destination`]), the temporary file
/// not creatable, `fill`'s error (a full disk), the flush, the sync or the rename.
pub fn write_atomically(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), WriteError> {
    let error = |source| WriteError {
        path: path.to_owned(),
        source,
    };
    match destination(path).map_err(error)? {
        Destination::Stdout => {
            let mut w = BufWriter::new(Checked(io::stdout().lock()));
            match fill(&mut w).and_then(|()| w.flush()) {
                Err(e) if e.kind() != io::ErrorKind::BrokenPipe => Err(error(e)),
                _ => Ok(()),
            }
        }
        Destination::Direct(target) => {
            let file = fs::OpenOptions::new()
                .write(true)
                .open(&target)
                .map_err(error)?;
            let mut w = BufWriter::new(Checked(file));
            fill(&mut w).and_then(|()| w.flush()).map_err(error)
        }
        Destination::Replace(target) => replace(&target, fill).map_err(error),
    }
}

/// A name beside `target` that no one else uses: `.NAME.TAG-PID-N`.
pub(crate) fn scratch_name(target: &Path, tag: &str) -> io::Result<PathBuf> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let name = target
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "not a file name"))?;
    let mut scratch = std::ffi::OsString::from(".");
    scratch.push(name);
    scratch.push(format!(
        ".{tag}-{}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    Ok(directory_of(target).join(scratch))
}

/// The directory holding `path` (`.` for a bare name).
pub(crate) fn directory_of(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// Writes a temporary file beside `target` and renames it over `target`.
fn replace(target: &Path, fill: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> io::Result<()> {
    let tmp = scratch_name(target, "tmp")?;
    // `create_new`: never truncate a file that is not ours (and so never remove one either).
    let file = fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&tmp)?;
    let result = (|| {
        let mut w = BufWriter::new(Checked(file));
        fill(&mut w)?;
        let Checked(file) = w.into_inner().map_err(io::IntoInnerError::into_error)?;
        file.sync_all()?;
        drop(file);
        // An interrupted process abandons the file rather than completing it.
        interrupt::check().map_err(io::Error::other)?;
        fs::rename(&tmp, target)
    })();
    if result.is_err() {
        // Best effort: the temporary file is ours; it is gone already if the rename half-happened.
        let _ = fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::error::Error;

    fn scratch_dir(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("flexrobot-output-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// The file holds what was written and nothing else is left in the directory.
    #[test]
    fn writes_the_whole_file_and_leaves_no_temporary() {
        let dir = scratch_dir("whole");
        let path = dir.join("a.csv");
        fs::write(&path, "old").unwrap();
        write_atomically(&path, |w| w.write_all(b"x,y\n1,2\n")).unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "x,y\n1,2\n");
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 1);
        fs::remove_dir_all(&dir).unwrap();
    }

    /// A failing writer leaves the old file as it was and no temporary file; the error names the path and
    /// carries the writer's error as its source.
    #[test]
    fn a_failure_leaves_the_target_untouched() {
        let dir = scratch_dir("fail");
        let path = dir.join("a.csv");
        fs::write(&path, "old").unwrap();
        let e = write_atomically(&path, |w| {
            w.write_all(b"partial")?;
            Err(io::Error::other("disk full"))
        })
        .unwrap_err();
        assert_eq!(fs::read_to_string(&path).unwrap(), "old");
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 1);
        assert!(e.to_string().contains("a.csv"), "{e}");
        assert_eq!(e.source().unwrap().to_string(), "disk full");
        // A directory that does not exist: an error naming the path, nothing written.
        let missing = dir.join("missing").join("a.csv");
        let e = write_atomically(&missing, |w| w.write_all(b"x")).unwrap_err();
        assert!(e.to_string().contains("missing"), "{e}");
        assert_eq!(
            e.source()
                .unwrap()
                .downcast_ref::<io::Error>()
                .unwrap()
                .kind(),
            io::ErrorKind::NotFound
        );
        fs::remove_dir_all(&dir).unwrap();
    }

    /// A dangling link resolves to its (free) target, relative to the link's directory; a loop of links is
    /// an error; `-` and `/dev/stdout` are standard output.
    #[cfg(unix)]
    #[test]
    fn destinations_follow_links_and_stop_at_loops() {
        let dir = scratch_dir("links");
        let link = dir.join("a.csv");
        std::os::unix::fs::symlink("b.csv", &link).unwrap();
        assert_eq!(
            destination(&link).unwrap(),
            Destination::Replace(dir.join("b.csv"))
        );
        std::os::unix::fs::symlink("a.csv", dir.join("b.csv")).unwrap();
        let e = destination(&link).unwrap_err();
        assert!(e.to_string().contains("symbolic links"), "{e}");
        assert_eq!(destination(Path::new("-")).unwrap(), Destination::Stdout);
        assert_eq!(
            destination(Path::new("/dev/stdout")).unwrap(),
            Destination::Stdout
        );
        assert_eq!(
            destination(&dir).unwrap_err().kind(),
            io::ErrorKind::IsADirectory
        );
        fs::remove_dir_all(&dir).unwrap();
    }
}
