//! Output files, written whole or not at all: the bytes go to a fresh temporary file beside the target,
//! which is synced and then renamed over the target (a rename within one directory replaces the target
//! atomically). On failure the temporary file is removed and the target is untouched. The library crates
//! compute and write onto any [`std::io::Write`]; only this crate touches files.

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
    /// The target path.
    pub path: PathBuf,
    /// The underlying error.
    pub source: io::Error,
}

/// Writes the file `path` whole or not at all with `fill`, which writes its content onto a buffered
/// writer (module docs).
///
/// # Errors
/// [`WriteError`] naming `path`: not a file name, the temporary file not creatable, `fill`'s error, the
/// sync or the rename.
pub fn write_atomically(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), WriteError> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let error = |source| WriteError {
        path: path.to_owned(),
        source,
    };
    let name = path.file_name().ok_or_else(|| {
        error(io::Error::new(
            io::ErrorKind::InvalidInput,
            "not a file name",
        ))
    })?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(format!(
        ".tmp-{}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let tmp = dir.join(tmp_name);
    // `create_new`: never truncate a file that is not ours (and so never remove one either).
    let file = fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&tmp)
        .map_err(error)?;
    let result = (|| {
        let mut w = BufWriter::new(file);
        fill(&mut w)?;
        let file = w.into_inner().map_err(io::IntoInnerError::into_error)?;
        file.sync_all()?;
        drop(file);
        fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        // Best effort: the temporary file is ours; it is gone already if the rename half-happened.
        let _ = fs::remove_file(&tmp);
        error(e)
    })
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
}
