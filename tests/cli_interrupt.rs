//! SIGINT and SIGTERM during the long commands: the exit status is 128 + the signal's number (130, 143,
//! the shells' convention for a process a signal ended) and no output file, partial or temporary, is left.
#![cfg(unix)]

mod cli_support;

use cli_support::{TempDir, rig};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `true` once the process catches both SIGINT and SIGTERM (Linux: the `SigCgt` mask of
/// /proc/PID/status, bit n − 1 for signal n); elsewhere after a fixed wait.
fn handlers_installed(child: &Child, since: Instant) -> bool {
    match std::fs::read_to_string(format!("/proc/{}/status", child.id())) {
        Ok(status) => status
            .lines()
            .find_map(|l| l.strip_prefix("SigCgt:"))
            .and_then(|m| u64::from_str_radix(m.trim(), 16).ok())
            .is_some_and(|mask| mask & (1 << 1) != 0 && mask & (1 << 14) != 0),
        Err(_) => since.elapsed() > Duration::from_secs(2),
    }
}

/// Runs `flexrobot ARGS`, sends `signal` once its handlers are in place and its run has gone on for a
/// moment, and returns its exit code and standard error. Its standard output must be empty: a loop that
/// polls the stop flag stops before its results, which a command that ran to its end would print.
fn interrupted(args: &[&str], signal: libc::c_int) -> (Option<i32>, String) {
    let since = Instant::now();
    let (code, stderr, stdout) = signalled(args, signal, &|| {
        since.elapsed() > Duration::from_millis(300)
    });
    assert!(
        stdout.is_empty(),
        "flexrobot {} printed results after the signal: {stdout}",
        args.join(" ")
    );
    (code, stderr)
}

/// [`interrupted`] with the signal once `ready()` (polled after the handlers are in place), standard
/// output unchecked.
fn interrupted_when(
    args: &[&str],
    signal: libc::c_int,
    ready: &dyn Fn() -> bool,
) -> (Option<i32>, String) {
    let (code, stderr, _) = signalled(args, signal, ready);
    (code, stderr)
}

/// Runs `flexrobot ARGS`, sends `signal` once its handlers are in place and `ready()`, and returns its
/// exit code, standard error and standard output.
fn signalled(
    args: &[&str],
    signal: libc::c_int,
    ready: &dyn Fn() -> bool,
) -> (Option<i32>, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_flexrobot"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let started = Instant::now();
    while !handlers_installed(&child, started) {
        assert!(
            child.try_wait().unwrap().is_none(),
            "flexrobot {} ended before its handlers were installed",
            args.join(" ")
        );
        assert!(started.elapsed() < Duration::from_secs(60), "no handlers");
        std::thread::sleep(Duration::from_millis(10));
    }
    // Into the computation (loading and checking the robot takes milliseconds).
    while !ready() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "flexrobot {} finished before the signal; make its run longer",
            args.join(" ")
        );
        assert!(started.elapsed() < Duration::from_secs(60), "never ready");
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(
        child.try_wait().unwrap().is_none(),
        "flexrobot {} finished before the signal; make its run longer",
        args.join(" ")
    );
    let pid = libc::pid_t::try_from(child.id()).unwrap();
    // SAFETY: `kill` on our own child's id; no memory is involved.
    assert_eq!(unsafe { libc::kill(pid, signal) }, 0);
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        started.elapsed() < Duration::from_secs(120),
        "the run did not stop promptly: {stderr}"
    );
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    (out.status.code(), stderr, stdout)
}

/// What is left in `dir` (nothing, for an interrupted run).
fn left_in(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .map(|d| {
            d.map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn simulate_stops_on_sigint_and_sigterm_without_output() {
    for (signal, code, name) in [
        (libc::SIGINT, 130, "SIGINT"),
        (libc::SIGTERM, 143, "SIGTERM"),
    ] {
        let dir = TempDir::new(&format!("interrupt-simulate-{name}"));
        let (csv, png) = (dir.0.join("run.csv"), dir.0.join("run.png"));
        let rig = rig();
        let (status, stderr) = interrupted(
            &[
                "simulate",
                s(&rig),
                "--t-end",
                "100000",
                "--voltage",
                "motor=step:2",
                "--out",
                s(&csv),
                "--plot",
                s(&png),
            ],
            signal,
        );
        assert_eq!(status, Some(code), "{name}: {stderr}");
        assert_eq!(stderr.trim(), format!("error: interrupted by {name}"));
        assert_eq!(left_in(&dir.0), Vec::<String>::new(), "{name}");
    }
}

#[test]
fn sweep_and_size_stop_on_a_signal_without_output() {
    let dir = TempDir::new("interrupt-studies");
    let rig = rig();
    let (csv, json) = (dir.0.join("sweep.csv"), dir.0.join("sweep.json"));
    let maneuver = ["--prescribe", "motor=cycloidal:0.3,1", "--t-end", "2000"];
    let sweep = [
        &[
            "sweep",
            s(&rig),
            "--param",
            "zeta_L=-0.2:0.2",
            "--samples",
            "8",
        ][..],
        &maneuver,
        &[
            "--metric",
            "peak_error",
            "--out",
            s(&csv),
            "--json-file",
            s(&json),
        ],
    ]
    .concat();
    let (status, stderr) = interrupted(&sweep, libc::SIGTERM);
    assert_eq!(status, Some(143), "{stderr}");
    assert_eq!(stderr.trim(), "error: interrupted by SIGTERM");
    assert_eq!(left_in(&dir.0), Vec::<String>::new());

    let size = [
        &["size", s(&rig), "--bounds", "0.5:4", "--require", "1e-3"][..],
        &maneuver,
        &["--metric", "peak_error", "--json-file", s(&json)],
    ]
    .concat();
    let (status, stderr) = interrupted(&size, libc::SIGINT);
    assert_eq!(status, Some(130), "{stderr}");
    assert_eq!(stderr.trim(), "error: interrupted by SIGINT");
    assert_eq!(left_in(&dir.0), Vec::<String>::new());
}

#[test]
fn paper_stops_on_sigint_without_output() {
    let dir = TempDir::new("interrupt-paper");
    let out = dir.0.join("paper");
    let (status, stderr) = interrupted(
        &["paper", "--out", s(&out), "--t-end", "5000"],
        libc::SIGINT,
    );
    assert_eq!(status, Some(130), "{stderr}");
    assert_eq!(stderr.trim(), "error: interrupted by SIGINT");
    assert_eq!(left_in(&out), Vec::<String>::new());
}

/// `compare` polls the stop flag in each design's run, as sweep and size do: SIGINT and SIGTERM end it
/// with 130 and 143 and leave neither its CSV nor its plot.
#[test]
fn compare_stops_on_a_signal_without_output() {
    let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots");
    let (a, b) = (
        robots.join("paper_rig_roll0.urdf"),
        robots.join("paper_rig_roll15.urdf"),
    );
    for (signal, code, name) in [
        (libc::SIGINT, 130, "SIGINT"),
        (libc::SIGTERM, 143, "SIGTERM"),
    ] {
        let dir = TempDir::new(&format!("interrupt-compare-{name}"));
        let (csv, png) = (dir.0.join("compare.csv"), dir.0.join("compare.png"));
        let (status, stderr) = interrupted(
            &[
                "compare",
                s(&a),
                s(&b),
                "--prescribe",
                "motor=cycloidal:0.3,1",
                "--t-end",
                "100000",
                "--out",
                s(&csv),
                "--plot",
                s(&png),
            ],
            signal,
        );
        assert_eq!(status, Some(code), "{name}: {stderr}");
        assert_eq!(stderr.trim(), format!("error: interrupted by {name}"));
        assert_eq!(left_in(&dir.0), Vec::<String>::new(), "{name}");
    }
}

/// `modes --sweep-spin` polls the stop flag before each speed's analysis: SIGINT ends a 10 000-speed
/// Campbell diagram (about 5 s in a debug build) with 130 before its table is printed, leaving neither
/// its CSV nor its plot.
#[test]
fn a_campbell_sweep_stops_on_sigint_without_output() {
    let dir = TempDir::new("interrupt-campbell");
    let (csv, png) = (dir.0.join("campbell.csv"), dir.0.join("campbell.png"));
    let arm = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/elbow_roll_arm.urdf");
    let (status, stderr) = interrupted(
        &[
            "modes",
            s(&arm),
            "--gravity",
            "off",
            "--sweep-spin",
            "base_yaw=0:9999:1",
            "--out",
            s(&csv),
            "--plot",
            s(&png),
        ],
        libc::SIGINT,
    );
    assert_eq!(status, Some(130), "{stderr}");
    assert_eq!(stderr.trim(), "error: interrupted by SIGINT");
    assert_eq!(left_in(&dir.0), Vec::<String>::new());
}

/// A sweep with a journal keeps the samples finished before Ctrl-C, and the same command then finishes
/// it with the files of an uninterrupted sweep.
#[test]
fn an_interrupted_sweep_is_finished_from_its_journal() {
    let dir = TempDir::new("interrupt-resume");
    let p = |name: &str| dir.0.join(name);
    let rig = rig();
    let study = |out: &Path, journal: &Path| -> Vec<String> {
        [
            "sweep",
            s(&rig),
            "--param",
            "zeta_L=-0.2:0.2",
            "--samples",
            "48",
            "--seed",
            "2",
            "--prescribe",
            "motor=cycloidal:0.3,1",
            "--t-end",
            "2",
            "--metric",
            "peak_error",
            "--out",
            s(out),
            "--resume",
            s(journal),
        ]
        .map(String::from)
        .to_vec()
    };
    let args = study(&p("resumed.csv"), &p("run.journal"));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    // Ctrl-C once a few samples are in the journal (three header lines, then one per sample).
    let journal_lines =
        || std::fs::read_to_string(p("run.journal")).map_or(0, |t| t.matches('\n').count());
    let (status, stderr) = interrupted_when(&args, libc::SIGINT, &|| journal_lines() >= 3 + 4);
    assert_eq!(status, Some(130), "{stderr}");
    assert_eq!(left_in(&dir.0), vec!["run.journal".to_string()]);
    let journal = std::fs::read_to_string(p("run.journal")).unwrap();
    let finished = journal.lines().count() - 3;
    assert!(
        (4..48).contains(&finished) && journal.ends_with('\n'),
        "{journal}"
    );

    let resumed = Command::new(env!("CARGO_BIN_EXE_flexrobot"))
        .args(&args)
        .output()
        .unwrap();
    assert_eq!(
        resumed.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    if finished > 0 {
        let stdout = String::from_utf8_lossy(&resumed.stdout);
        assert!(
            stdout.contains(&format!("{finished} samples taken from the journal")),
            "{stdout}"
        );
    }
    let whole = study(&p("whole.csv"), &p("whole.journal"));
    let whole = Command::new(env!("CARGO_BIN_EXE_flexrobot"))
        .args(&whole)
        .output()
        .unwrap();
    assert_eq!(whole.status.code(), Some(0));
    assert_eq!(
        std::fs::read(p("resumed.csv")).unwrap(),
        std::fs::read(p("whole.csv")).unwrap()
    );
}

/// The resident memory (kB, `VmRSS` of /proc/PID/status) of a running process.
fn resident_kb(pid: u32) -> Option<u64> {
    std::fs::read_to_string(format!("/proc/{pid}/status"))
        .ok()?
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
}

/// The size of the temporary file a streamed CSV grows in (`.run.csv.tmp-…`), 0 before it has one.
fn streamed_bytes(dir: &Path) -> u64 {
    std::fs::read_dir(dir)
        .map(|d| {
            d.filter_map(Result::ok)
                .filter(|e| e.file_name().to_string_lossy().starts_with(".run.csv.tmp"))
                .filter_map(|e| e.metadata().ok())
                .map(|m| m.len())
                .sum()
        })
        .unwrap_or(0)
}

/// Without `--plot` a simulation's rows stream to the CSV as they are computed: the 9.1e7 rows of
/// `--dt-out 1.1e-8` (which a plot refuses, tests/cli_bounds.rs) start at once; the rows reach the
/// temporary file while the run goes on, the process's resident memory stays flat while 30 MB of rows
/// are written (held, those rows would take about 440 bytes each in memory, src/bounds.rs: over 40 MB),
/// and SIGINT still leaves no file, partial or temporary.
#[cfg(target_os = "linux")]
#[test]
fn a_streamed_simulation_holds_no_rows_and_leaves_no_partial_file() {
    let dir = TempDir::new("interrupt-stream");
    let csv = dir.0.join("run.csv");
    let rig = rig();
    let mut child = Command::new(env!("CARGO_BIN_EXE_flexrobot"))
        .args(["simulate", s(&rig), "--t-end", "1", "--dt-out", "1.1e-8"])
        .args(["--prescribe", "motor=cycloidal:1,0.5", "--out", s(&csv)])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let started = Instant::now();
    let wait_for = |bytes: u64, child: &mut Child| {
        while streamed_bytes(&dir.0) < bytes {
            assert!(child.try_wait().unwrap().is_none(), "the run ended early");
            assert!(started.elapsed() < Duration::from_secs(300), "too slow");
            std::thread::sleep(Duration::from_millis(5));
        }
        resident_kb(child.id()).expect("a running process has a status")
    };
    let early = wait_for(2 << 20, &mut child);
    let late = wait_for(32 << 20, &mut child);
    assert!(
        late < early + 4096,
        "resident memory grew from {early} kB to {late} kB while 30 MB of rows were written"
    );
    let pid = libc::pid_t::try_from(child.id()).unwrap();
    // SAFETY: `kill` on our own child's id; no memory is involved.
    assert_eq!(unsafe { libc::kill(pid, libc::SIGINT) }, 0);
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert_eq!(stderr.trim(), "error: interrupted by SIGINT");
    assert_eq!(left_in(&dir.0), Vec::<String>::new());
}

/// `simulate --keep-partial`: an interrupted run leaves `--out`'s file absent and the rows so far in
/// FILE.partial, between a `# partial` first line and a `# stopped` last line naming the signal and the
/// time; every row between is whole. A run that finishes writes FILE byte for byte as without the option
/// and removes FILE.partial. The option needs a regular file.
#[test]
fn simulate_keeps_the_rows_of_an_interrupted_run_when_asked() {
    let dir = TempDir::new("interrupt-keep-partial");
    let csv = dir.0.join("run.csv");
    let partial = dir.0.join("run.csv.partial");
    let rig = rig();
    let long = [
        "simulate",
        s(&rig),
        "--t-end",
        "100000",
        "--voltage",
        "motor=step:2",
        "--dt-out",
        "0.001",
        "--keep-partial",
        "--out",
        s(&csv),
    ];
    let (status, stderr) = interrupted_when(&long, libc::SIGINT, &|| {
        std::fs::metadata(&partial).is_ok_and(|m| m.len() > 20_000)
    });
    assert_eq!(status, Some(130), "{stderr}");
    assert!(stderr.contains("kept the rows computed so far"), "{stderr}");
    assert_eq!(left_in(&dir.0), ["run.csv.partial"]);
    let text = std::fs::read_to_string(&partial).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].starts_with("# partial: "), "{}", lines[0]);
    let last = lines[lines.len() - 1];
    assert!(
        last.starts_with("# stopped: interrupted by SIGINT at t = "),
        "{last}"
    );
    let columns = lines[1].split(',').count();
    assert!(lines[1].starts_with("t,"), "{}", lines[1]);
    assert!(lines.len() > 10, "{} lines", lines.len());
    for row in &lines[2..lines.len() - 1] {
        let cells: Vec<&str> = row.split(',').collect();
        assert_eq!(cells.len(), columns, "{row}");
        assert!(cells.iter().all(|c| c.parse::<f64>().is_ok()), "{row}");
    }

    // A finished run: FILE as without the option, no FILE.partial.
    let plain = dir.0.join("plain.csv");
    let short = |out: &Path, keep: bool| {
        let mut args = vec![
            "simulate",
            s(&rig),
            "--t-end",
            "0.5",
            "--voltage",
            "motor=step:2",
            "--out",
            s(out),
        ];
        if keep {
            args.push("--keep-partial");
        }
        let o = Command::new(env!("CARGO_BIN_EXE_flexrobot"))
            .args(&args)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    short(&plain, false);
    short(&csv, true);
    assert_eq!(std::fs::read(&csv).unwrap(), std::fs::read(&plain).unwrap());
    assert!(!partial.exists());

    for out in ["-", "/dev/null"] {
        let o = Command::new(env!("CARGO_BIN_EXE_flexrobot"))
            .args([
                "simulate",
                s(&rig),
                "--t-end",
                "0.1",
                "--keep-partial",
                "--out",
                out,
            ])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "--out {out}");
        assert!(
            String::from_utf8_lossy(&o.stderr).contains("--keep-partial needs --out FILE"),
            "--out {out}"
        );
    }
}
