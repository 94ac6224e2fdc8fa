//! Output files of the command line: what each kind of path receives (a regular file replaced whole, a
//! FIFO or device written in place, a symbolic link followed, `-` for standard output), and that every
//! output path is checked before the run (exit 2 naming the option and the path) while a failing write
//! is exit 1 naming the path with no "wrote" line.

mod cli_support;
use cli_support::*;
use std::path::Path;

/// A short simulation of the rig (t_end = 0.01 s, the default 500 intervals: 501 rows) with `extra`
/// options.
fn simulate(extra: &[&str]) -> std::process::Output {
    flexrobot()
        .args(["simulate", rig().to_str().unwrap(), "--t-end", "0.01"])
        .args([
            "--prescribe",
            "motor=cycloidal:0.1,0.01",
            "--gravity",
            "off",
        ])
        .args(extra)
        .output()
        .unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The CSV the rig's run writes: the header and one line per output time.
fn assert_rig_csv(text: &str) {
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(RIG_CSV_HEADER));
    assert_eq!(lines.count(), 501, "one row per output time, 0..=500");
}

/// A regular file is replaced whole: the old content is gone and no temporary file is left beside it.
#[test]
fn a_regular_file_is_replaced_and_nothing_else_is_left() {
    let dir = TempDir::new("out-regular");
    let path = dir.0.join("run.csv");
    std::fs::write(&path, "old").unwrap();
    let out = simulate(&["--out", s(&path)]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_rig_csv(&std::fs::read_to_string(&path).unwrap());
    assert_eq!(std::fs::read_dir(&dir.0).unwrap().count(), 1);
    assert!(text(&out.stdout).contains(&format!("wrote {} (501 rows, 19 columns)", s(&path))));
}

/// `--out -`: the CSV is standard output, and the summary and the "wrote" note go to standard error.
#[test]
fn out_dash_writes_the_csv_to_stdout_and_the_summary_to_stderr() {
    let out = simulate(&["--out", "-"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_rig_csv(&text(&out.stdout));
    let err = text(&out.stderr);
    assert!(err.contains("simulated `paper_rig_roll15`"), "{err}");
    assert!(err.contains("wrote - (501 rows"), "{err}");
}

/// A symbolic link stays a link; the file it points to (in another directory) receives the CSV.
#[cfg(unix)]
#[test]
fn a_symlink_is_followed_and_kept() {
    let dir = TempDir::new("out-symlink");
    std::fs::create_dir(dir.0.join("sub")).unwrap();
    let link = dir.0.join("link.csv");
    std::os::unix::fs::symlink("sub/target.csv", &link).unwrap();
    let out = simulate(&["--out", s(&link)]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_rig_csv(&std::fs::read_to_string(dir.0.join("sub/target.csv")).unwrap());
    // The temporary file lived in the target's directory and is gone.
    assert_eq!(std::fs::read_dir(dir.0.join("sub")).unwrap().count(), 1);
    assert_eq!(std::fs::read_dir(&dir.0).unwrap().count(), 2);
}

/// A FIFO is written in place (a reader receives the whole CSV) and stays a FIFO.
#[cfg(unix)]
#[test]
fn a_fifo_is_written_in_place() {
    use std::os::unix::fs::FileTypeExt;
    let dir = TempDir::new("out-fifo");
    let fifo = dir.0.join("pipe");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let out = simulate(&["--out", s(&fifo)]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_rig_csv(&reader.join().unwrap());
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
}

/// `/dev/null` is written and stays a device; `/dev/full` (every write fails with ENOSPC) is exit 1
/// naming the path, with no "wrote" line, and stays a device too.
#[cfg(target_os = "linux")]
#[test]
fn devices_are_written_in_place_and_a_full_one_fails() {
    use std::os::unix::fs::FileTypeExt;
    let out = simulate(&["--out", "/dev/null"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("wrote /dev/null (501 rows"));
    let out = simulate(&["--out", "/dev/full"]);
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(err.contains("cannot write /dev/full"), "{err}");
    assert!(!text(&out.stdout).contains("wrote"));
    for dev in ["/dev/null", "/dev/full"] {
        let kind = std::fs::metadata(dev).unwrap().file_type();
        assert!(kind.is_char_device(), "{dev} was replaced");
    }
}

/// A bad output path is exit 2 naming the option and the path, before the run: no summary is printed
/// and no other output is written (a good `--out` with a bad `--plot` leaves no CSV).
#[test]
fn bad_output_paths_are_refused_before_the_run() {
    let dir = TempDir::new("out-bad");
    let missing = dir.0.join("missing").join("run.csv");
    let good = dir.0.join("run.csv");
    let bad_plot = dir.0.join("missing").join("run.png");
    let blocker = dir.0.join("a-file");
    std::fs::write(&blocker, "x").unwrap();
    let under_a_file = blocker.join("x.csv");
    // A path that ends with a separator names a directory, existing or not (found by tests/cli_fuzz.rs).
    let slashed = format!("{}/", s(&dir.0.join("run.svg")));
    let cases: [(Vec<&str>, &str); 5] = [
        (
            vec!["--out", s(&missing)],
            &format!("--out {}: the directory", s(&missing)),
        ),
        (
            vec!["--out", s(&good), "--plot", s(&bad_plot)],
            &format!("--plot {}: the directory", s(&bad_plot)),
        ),
        (
            vec!["--out", s(&dir.0)],
            &format!("--out {}: is a directory", s(&dir.0)),
        ),
        (
            vec!["--out", s(&under_a_file)],
            &format!("{} is not a directory", s(&blocker)),
        ),
        (
            vec!["--out", s(&good), "--plot", &slashed],
            &format!("--plot {slashed}: ends with a separator"),
        ),
    ];
    for (args, expected) in cases {
        let out = simulate(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = text(&out.stderr);
        assert!(err.contains(expected), "{args:?}: {err}");
        assert!(text(&out.stdout).is_empty(), "{args:?}: the run started");
        assert!(!good.exists(), "{args:?}: wrote the CSV");
    }
}

/// The study commands and the directory outputs check their paths first too.
#[test]
fn every_command_checks_its_output_paths_first() {
    let dir = TempDir::new("out-commands");
    let file = dir.0.join("file");
    std::fs::write(&file, "x").unwrap();
    let missing = dir.0.join("missing").join("r.json");
    let rig = rig();
    let maneuver = ["--prescribe", "motor=cycloidal:0.3,1", "--t-end", "1"];
    let sweep = [
        "sweep",
        s(&rig),
        "--param",
        "zeta_L=-0.2:0.2",
        "--grid",
        "2",
    ];
    let cases: Vec<(Vec<&str>, String)> = vec![
        (
            [
                &sweep[..],
                &maneuver,
                &["--metric", "peak_error", "--json-file", s(&missing)],
            ]
            .concat(),
            format!("--json-file {}", s(&missing)),
        ),
        (
            [
                &["size", s(&rig), "--bounds", "0.5:4", "--require", "1"][..],
                &maneuver,
                &["--metric", "peak_error", "--json-file", s(&missing)],
            ]
            .concat(),
            format!("--json-file {}", s(&missing)),
        ),
        (
            [
                &sweep[..],
                &maneuver,
                &["--metric", "peak_error", "--out", "-", "--json-file", "-"],
            ]
            .concat(),
            "--json-file -: another output already goes to standard output".into(),
        ),
        (
            vec!["paper", "--out", s(&file)],
            format!("--out {}: {} is not a directory", s(&file), s(&file)),
        ),
        (
            vec!["codegen", s(&rig), "--lang", "c", "--out", s(&file)],
            format!("--out {}: {} is not a directory", s(&file), s(&file)),
        ),
        (
            vec![
                "modes",
                s(&rig),
                "--sweep-spin",
                "motor=0:1:1",
                "--out",
                s(&missing),
            ],
            format!("--out {}", s(&missing)),
        ),
    ];
    for (args, expected) in cases {
        let out = flexrobot().args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = text(&out.stderr);
        assert!(err.contains(&expected), "{args:?}: {err}");
        assert!(text(&out.stdout).is_empty(), "{args:?}: the run started");
    }
}
