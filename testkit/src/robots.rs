//! The shipped robot files (`robots/` at the workspace root).

use std::fmt::Display;
use std::path::{Path, PathBuf};

/// The `robots/` directory.
pub fn robots_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
}

/// The path of a shipped robot file, e.g. `robot_path("ur5.urdf")`.
pub fn robot_path(file: &str) -> PathBuf {
    robots_dir().join(file)
}

/// Every `*.urdf` in `robots/`, sorted.
pub fn robot_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(robots_dir())
        .expect("robots/ exists")
        .map(|e| e.expect("readable directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "urdf"))
        .collect();
    files.sort();
    files
}

/// The text of a shipped robot file.
///
/// # Panics
/// If the file cannot be read, naming it.
pub fn robot_text(file: &str) -> String {
    let path = robot_path(file);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A shipped robot file parsed by `parse` (e.g. `chain::from_file`).
///
/// # Panics
/// If `parse` fails, naming the file and the error.
pub fn load<T, E: Display>(file: &str, parse: impl FnOnce(PathBuf) -> Result<T, E>) -> T {
    let path = robot_path(file);
    parse(path.clone()).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}
