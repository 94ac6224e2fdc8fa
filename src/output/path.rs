//! [`OutputPath`]: an output path checked before any work is done, so that a run is not computed only to
//! find that its result cannot be written.

use super::{Destination, WriteError, destination, directory_of, scratch_name, write_atomically};
use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// What an output path must name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum OutputKind {
    /// A file (`--out FILE`, `--plot FILE`, `--json FILE`): a regular file or a free name in a writable
    /// directory, a FIFO, a character device, or standard output (`-`).
    File,
    /// A directory (`--out DIR`), created with its missing parents if absent: an existing writable
    /// directory, or a free name whose nearest existing ancestor is a writable directory.
    Directory,
}

/// Why an output path cannot be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputProblem {
    /// The directory that would hold the file does not exist.
    #[error("the directory {} does not exist", .0.display())]
    MissingDirectory(PathBuf),
    /// A path that must be a directory names something else.
    #[error("{} is not a directory", .0.display())]
    NotADirectory(PathBuf),
    /// A file cannot be created in the directory.
    #[error("cannot create a file in {}: {source}", dir.display())]
    NotWritable {
        /// The directory.
        dir: PathBuf,
        /// The operating system's error.
        source: io::Error,
    },
    /// What the path names cannot take the output (a directory where a file is expected, a block device,
    /// a loop of links, a device that cannot be opened for writing).
    #[error("{0}")]
    Unusable(io::Error),
}

/// An output path that cannot be written, naming the option and the path.
#[derive(Debug, thiserror::Error)]
#[error("{option} {}: {problem}", path.display())]
#[non_exhaustive]
pub struct OutputPathError {
    /// The option that gave the path (`--out`, `--plot`, `--json`).
    pub option: &'static str,
    /// The path as given.
    pub path: PathBuf,
    /// What is wrong with it.
    pub problem: OutputProblem,
}

/// An output path given by an option, checked ([`OutputPath::check`]) before the work that fills it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputPath {
    option: &'static str,
    path: PathBuf,
    kind: OutputKind,
    stdout: bool,
}

impl OutputPath {
    /// Checks that `path`, given by `option`, can take an output of `kind` ([`OutputKind`]). A file's
    /// directory is tested by creating and removing a scratch file in it, which also catches a read-only
    /// file system. A FIFO is not opened here (that would wait for a reader).
    ///
    /// # Errors
    /// [`OutputPathError`] naming `option` and `path`, with the [`OutputProblem`].
    pub fn check(
        option: &'static str,
        path: &Path,
        kind: OutputKind,
    ) -> Result<Self, OutputPathError> {
        let error = |problem| OutputPathError {
            option,
            path: path.to_owned(),
            problem,
        };
        let stdout = match kind {
            OutputKind::File => check_file(path).map_err(error)?,
            OutputKind::Directory => {
                check_directory(path).map_err(error)?;
                false
            }
        };
        Ok(Self {
            option,
            path: path.to_owned(),
            kind,
            stdout,
        })
    }

    /// The path as given.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The option that gave the path.
    pub fn option(&self) -> &'static str {
        self.option
    }

    /// What the path must name.
    pub fn kind(&self) -> OutputKind {
        self.kind
    }

    /// `true` if writing replaces a regular file (or takes a free name), atomically; `false` for standard
    /// output, a FIFO or a device, which are written in place ([`super::write_atomically`]).
    pub fn replaces_a_file(&self) -> bool {
        matches!(
            super::destination(&self.path),
            Ok(super::Destination::Replace(_))
        )
    }

    /// `true` if the output goes to standard output (`-`, `/dev/stdout`).
    pub fn is_stdout(&self) -> bool {
        self.stdout
    }

    /// Writes the file with `fill` ([`write_atomically`]).
    ///
    /// # Errors
    /// [`WriteError`] naming the path.
    pub fn write(
        &self,
        fill: impl FnOnce(&mut dyn Write) -> io::Result<()>,
    ) -> Result<(), WriteError> {
        write_atomically(&self.path, fill)
    }
}

/// A file output: returns whether it is standard output.
fn check_file(path: &Path) -> Result<bool, OutputProblem> {
    match destination(path).map_err(OutputProblem::Unusable)? {
        Destination::Stdout => Ok(true),
        Destination::Direct(target) => {
            if !is_fifo(&target) {
                // A device: opening it for writing is harmless and tests the permission.
                fs::OpenOptions::new()
                    .write(true)
                    .open(&target)
                    .map_err(OutputProblem::Unusable)?;
            }
            Ok(false)
        }
        Destination::Replace(target) => {
            let dir = directory_of(&target);
            writable_directory(dir)?;
            Ok(false)
        }
    }
}

/// A directory output: an existing writable directory, or one to be created under a writable ancestor.
fn check_directory(path: &Path) -> Result<(), OutputProblem> {
    let mut at = path;
    loop {
        match fs::metadata(at) {
            Ok(_) => return writable_directory(at),
            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
            Err(e) => return Err(OutputProblem::Unusable(e)),
        }
        at = match at.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
    }
}

/// `dir` exists, is a directory, and a file can be created in it.
fn writable_directory(dir: &Path) -> Result<(), OutputProblem> {
    match fs::metadata(dir) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            return Err(OutputProblem::MissingDirectory(dir.to_owned()));
        }
        Err(e) => return Err(OutputProblem::Unusable(e)),
        Ok(m) if !m.is_dir() => return Err(OutputProblem::NotADirectory(dir.to_owned())),
        Ok(_) => {}
    }
    let not_writable = |source| OutputProblem::NotWritable {
        dir: dir.to_owned(),
        source,
    };
    let probe = scratch_name(&dir.join("output"), "probe").map_err(not_writable)?;
    fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
        .map_err(not_writable)?;
    let _ = fs::remove_file(&probe);
    Ok(())
}

#[cfg(unix)]
fn is_fifo(path: &Path) -> bool {
    use std::os::unix::fs::FileTypeExt;
    fs::metadata(path).is_ok_and(|m| m.file_type().is_fifo())
}

#[cfg(not(unix))]
fn is_fifo(_path: &Path) -> bool {
    false
}
