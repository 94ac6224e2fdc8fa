//! The command line's shape: every command answers `--help`, `-h` and `help COMMAND` with its own usage and
//! an example; `src/main.rs` only parses and dispatches, and the command files in `src/cli/` import what
//! they share from `src/cli/`, never from `main.rs`.

use std::path::Path;
use std::process::Command;

/// The commands, in the order `flexrobot --help` lists them.
const COMMANDS: [&str; 12] = [
    "check",
    "info",
    "simulate",
    "dynamics",
    "linearize",
    "modes",
    "sweep",
    "size",
    "compare",
    "paper",
    "equations",
    "codegen",
];

fn help(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_flexrobot"))
        .args(args)
        .output()
        .expect("the binary runs");
    assert_eq!(out.status.code(), Some(0), "flexrobot {}", args.join(" "));
    assert!(out.stderr.is_empty(), "flexrobot {}", args.join(" "));
    String::from_utf8(out.stdout).expect("help is UTF-8")
}

#[test]
fn the_top_level_help_lists_every_command_in_order() {
    let top = help(&["--help"]);
    let listed: Vec<&str> = top
        .lines()
        .skip_while(|l| *l != "Commands:")
        .skip(1)
        .take_while(|l| !l.is_empty())
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .collect();
    assert_eq!(listed, COMMANDS, "{top}");
}

#[test]
fn every_command_has_a_short_and_a_long_help_with_an_example() {
    for c in COMMANDS {
        let long = help(&[c, "--help"]);
        let short = help(&[c, "-h"]);
        let usage = format!("Usage: flexrobot {c} ");
        assert!(long.contains(&usage), "{c} --help:\n{long}");
        assert!(short.contains(&usage), "{c} -h:\n{short}");
        // The long help adds the description or the examples to the summary.
        assert!(
            short.len() < long.len(),
            "{c}: -h is not shorter than --help"
        );
        assert!(
            long.lines()
                .any(|l| l.trim_start().starts_with(&format!("flexrobot {c} "))
                    || l.starts_with(&format!("Example: flexrobot {c} "))),
            "{c} --help has no example of `flexrobot {c}`:\n{long}"
        );
        assert_eq!(help(&["help", c]), long, "help {c} differs from {c} --help");
    }
}

#[test]
fn main_only_parses_and_dispatches() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let main = std::fs::read_to_string(src.join("main.rs")).expect("src/main.rs");
    let functions: Vec<&str> = main
        .lines()
        .filter(|l| l.starts_with("fn ") || l.starts_with("pub fn "))
        .collect();
    assert_eq!(
        functions,
        ["fn main() -> ExitCode {", "fn run() -> ExitCode {"]
    );
    // One dispatch line per command, straight into its file's `run`.
    for c in COMMANDS {
        let variant = format!("{}{}", c[..1].to_uppercase(), &c[1..]);
        let line = format!("Command::{variant}(a) => {c}::run(a),");
        assert!(main.contains(&line), "main.rs lacks `{line}`");
    }
    for model in ["chain::", "serde_json", "flexrobot::", "emit("] {
        assert!(!main.contains(model), "main.rs uses `{model}`");
    }
}

#[test]
fn the_command_files_share_nothing_through_main() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/cli");
    let mut files = 0;
    for entry in std::fs::read_dir(&dir).expect("src/cli") {
        let path = entry.expect("an entry").path();
        let text = std::fs::read_to_string(&path).expect("a source file");
        assert!(
            !text.contains("crate::"),
            "{} reaches into main.rs through `crate::`",
            path.display()
        );
        files += 1;
    }
    // The twelve commands (sweep, size and compare share `maneuver.rs`, linearize and modes `pose.rs`,
    // simulate keeps a stopped run's rows with `partial.rs` and selects its CSV's columns with
    // `columns.rs`), `common.rs`, `args.rs` and `mod.rs`.
    assert_eq!(files, COMMANDS.len() + 7);
    for c in COMMANDS {
        assert!(dir.join(format!("{c}.rs")).is_file(), "src/cli/{c}.rs");
    }
}

/// `--gravity` reads the same in every command that takes it: one shared option, one description.
#[test]
fn gravity_is_described_one_way() {
    let mut descriptions = std::collections::BTreeSet::new();
    let mut with_gravity = Vec::new();
    for c in COMMANDS {
        let long = help(&[c, "--help"]);
        let mut lines = long
            .lines()
            .skip_while(|l| !l.trim_start().starts_with("--gravity"));
        if lines.next().is_none() {
            continue;
        }
        with_gravity.push(c);
        let text: Vec<&str> = lines
            .take_while(|l| !l.trim_start().starts_with("--") && !l.trim_start().starts_with("-q"))
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect();
        descriptions.insert(text.join(" "));
    }
    assert!(
        with_gravity.len() >= 8,
        "commands with --gravity: {with_gravity:?}"
    );
    assert_eq!(descriptions.len(), 1, "{descriptions:#?}");
}

/// The guide's command table has a row for every command (and for `compare`).
#[test]
fn the_guide_lists_every_command() {
    let guide =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/guide.md"))
            .expect("docs/guide.md");
    let rows: Vec<&str> = guide
        .lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .filter_map(|l| l.split([' ', '`']).next())
        .collect();
    for c in &COMMANDS {
        assert!(
            rows.contains(c),
            "docs/guide.md has no row for `{c}`: {rows:?}"
        );
    }
}
