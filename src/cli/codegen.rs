//! `flexrobot codegen`: allocation-free Rust or C for a robot's mass matrix, bias and forward dynamics.

use super::args::Gravity;
use super::common::{Failure, bad, emit, failed, load, output_path};
use flexrobot::output::OutputKind;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use symbolic::{Lang, SymbolicRobot, robot_module, robot_sizes};

/// Examples, for `--help`.
pub const EXAMPLES: &str = "\
Writes, into DIR (created; replaced whole if it holds only files of an earlier run):
  rust: ROBOT.rs  with NQ, mass_matrix(q, out), bias(q, qd, out), forward_dynamics(q, qd, tau, out)
  c:    ROBOT.c and ROBOT.h, the same functions prefixed ROBOT_
Arrays are fixed-size (f64/double), M is row-major; with --keep, every function also takes params[NP].
See `flexrobot equations --help` for the parameters --keep accepts.

Examples:
  flexrobot codegen robots/elbow_roll_arm.urdf --lang rust --out gen
  flexrobot codegen robots/paper_rig_roll15.urdf --lang c --out gen_c --keep EI_z";

/// The target language.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum CodegenLang {
    /// Rust (one file, no dependencies).
    Rust,
    /// C99 (a .c and a .h, needs only <math.h>).
    C,
}

/// A C and Rust identifier from a robot name.
fn identifier(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() || s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, 'r');
    }
    s
}

/// Generate allocation-free Rust or C for the mass matrix, bias and forward dynamics of a robot.
#[derive(clap::Args, Debug)]
#[command(after_long_help = EXAMPLES)]
pub struct CodegenArgs {
    /// The robot file.
    robot: PathBuf,
    #[command(flatten)]
    load: super::args::Loading,
    /// Target language.
    #[arg(long, value_enum)]
    lang: CodegenLang,
    /// Output directory (written whole or not at all).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Keep a parameter as a symbol (an input `params` of every function): NAME or NAME:TARGET.
    #[arg(long, value_name = "PARAM")]
    keep: Vec<String>,
    #[command(flatten)]
    gravity: Gravity,
}

/// Runs the command.
pub fn run(a: &CodegenArgs) -> Result<(), Failure> {
    output_path("--out", Some(&a.out), OutputKind::Directory)?;
    let out = a.out.as_path();
    let robot = load(&a.robot, a.load)?;
    let sym = SymbolicRobot::with_parameters(&robot, a.gravity.vector(), &a.keep)
        .map_err(|e| bad(format!("{}: --keep: {e}", a.robot.display())))?;
    let id = identifier(&sym.name);
    let (lang, files) = match a.lang {
        CodegenLang::Rust => {
            let m = robot_module(&sym, Lang::Rust, &id);
            (m, vec![(format!("{id}.rs"), None)])
        }
        CodegenLang::C => {
            let m = robot_module(&sym, Lang::C, &id);
            (
                m,
                vec![(format!("{id}.c"), None), (format!("{id}.h"), Some(()))],
            )
        }
    };
    let contents: Vec<(String, &str)> = files
        .into_iter()
        .map(|(name, header)| {
            let text = if header.is_some() {
                lang.header.as_str()
            } else {
                lang.source.as_str()
            };
            (name, text)
        })
        .collect();
    write_dir(out, &contents)?;
    let [m, h, a] = robot_sizes(&sym);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "wrote {} ({}) for robot `{}`, {} coordinates",
        out.display(),
        contents
            .iter()
            .map(|c| c.0.as_str())
            .collect::<Vec<_>>()
            .join(", "),
        sym.name,
        sym.nq()
    );
    let _ = writeln!(
        s,
        "operations before / after common-subexpression elimination (temporaries):"
    );
    for ((name, z), t) in [("mass_matrix", m), ("bias", h), ("forward_dynamics", a)]
        .iter()
        .zip(&lang.temporaries)
    {
        let _ = writeln!(
            s,
            "  {name:<17} {:>12.4e} / {:>7} ({t})",
            z.tree_operations, z.dag_operations
        );
    }
    emit(&s);
    Ok(())
}

/// Writes `files` into `dir` whole or not at all: into a fresh sibling directory first, then renamed into
/// place. An existing `dir` is replaced only if it holds nothing but files this command writes.
fn write_dir(dir: &Path, files: &[(String, &str)]) -> Result<(), Failure> {
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let base = dir
        .file_name()
        .ok_or_else(|| bad(format!("--out {}: not a directory name", dir.display())))?
        .to_string_lossy()
        .into_owned();
    if dir.exists() {
        let entries =
            std::fs::read_dir(dir).map_err(|e| bad(format!("--out {}: {e}", dir.display())))?;
        for entry in entries {
            let name = entry
                .map_err(|e| failed(format!("--out {}: {e}", dir.display())))?
                .file_name()
                .to_string_lossy()
                .into_owned();
            let ours = [".rs", ".c", ".h"].iter().any(|x| name.ends_with(x));
            if !ours {
                return Err(bad(format!(
                    "--out {}: the directory exists and holds `{name}`, which codegen did not write; \
                     choose another directory",
                    dir.display()
                )));
            }
        }
    }
    let pid = std::process::id();
    let tmp = parent.join(format!(".{base}.partial-{pid}"));
    let io =
        |e: std::io::Error, what: &Path| failed(format!("cannot write {}: {e}", what.display()));
    std::fs::create_dir_all(&tmp).map_err(|e| io(e, &tmp))?;
    let written = (|| {
        for (name, text) in files {
            let p = tmp.join(name);
            std::fs::write(&p, text).map_err(|e| io(e, &p))?;
        }
        if dir.exists() {
            let old = parent.join(format!(".{base}.old-{pid}"));
            std::fs::rename(dir, &old).map_err(|e| io(e, dir))?;
            if let Err(e) = std::fs::rename(&tmp, dir) {
                let _ = std::fs::rename(&old, dir);
                return Err(io(e, dir));
            }
            let _ = std::fs::remove_dir_all(&old);
        } else {
            std::fs::rename(&tmp, dir).map_err(|e| io(e, dir))?;
        }
        Ok(())
    })();
    if written.is_err() {
        let _ = std::fs::remove_dir_all(&tmp);
    }
    written
}
