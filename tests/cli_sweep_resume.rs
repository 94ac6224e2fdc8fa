//! `sweep --resume FILE`: each finished sample is recorded as it completes, and a sweep resumed from a
//! journal that holds part of its samples ends with the same files, byte for byte, as the uninterrupted
//! sweep (the sampling is seeded, and the journal keeps numbers in their shortest round-trip form).

mod cli_support;

use cli_support::{TempDir, rig, text};
use std::path::Path;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The study: two parameters, six seeded Latin-hypercube samples, a simulated and a modal metric.
fn sweep(seed: &str, extra: &[&str]) -> std::process::Output {
    let rig = rig();
    let args = [
        &[
            "sweep",
            s(&rig),
            "--param",
            "zeta_L=-0.2:0.2",
            "--param",
            "payload=0:0.1",
            "--samples",
            "6",
            "--seed",
            seed,
            "--prescribe",
            "motor=cycloidal:0.3,0.3",
            "--t-end",
            "0.4",
            "--metric",
            "peak_error",
            "--metric",
            "f1",
        ][..],
        extra,
    ]
    .concat();
    cli_support::run(&args.iter().map(std::ffi::OsStr::new).collect::<Vec<_>>())
}

#[test]
fn a_resumed_sweep_equals_the_uninterrupted_one() {
    let dir = TempDir::new("sweep-resume");
    let p = |name: &str| dir.0.join(name);
    let full = sweep(
        "5",
        &[
            "--out",
            s(&p("full.csv")),
            "--json-file",
            s(&p("full.json")),
            "--resume",
            s(&p("full.journal")),
        ],
    );
    assert_eq!(full.status.code(), Some(0), "{}", text(&full.stderr));
    let journal = std::fs::read_to_string(p("full.journal")).unwrap();
    let lines: Vec<&str> = journal.lines().collect();
    // Three header lines, then one line per sample.
    assert_eq!(lines.len(), 3 + 6, "{journal}");
    assert!(
        lines[0].contains("partial until all 6 are in"),
        "{}",
        lines[0]
    );
    assert_eq!(
        lines[2],
        "index,zeta_L (rad),payload (kg),peak_error (m),f1 (Hz),error"
    );

    // A sweep stopped after two samples, the third half written.
    let partial = format!(
        "{}\n{}",
        lines[..5].join("\n"),
        &lines[5][..lines[5].len() / 2]
    );
    std::fs::write(p("partial.journal"), &partial).unwrap();
    let resumed = sweep(
        "5",
        &[
            "--out",
            s(&p("resumed.csv")),
            "--json-file",
            s(&p("resumed.json")),
            "--resume",
            s(&p("partial.journal")),
        ],
    );
    assert_eq!(resumed.status.code(), Some(0), "{}", text(&resumed.stderr));
    assert!(
        text(&resumed.stdout).contains("2 samples taken from the journal"),
        "{}",
        text(&resumed.stdout)
    );
    for (a, b) in [("full.csv", "resumed.csv"), ("full.json", "resumed.json")] {
        assert_eq!(
            std::fs::read(p(a)).unwrap(),
            std::fs::read(p(b)).unwrap(),
            "{a} and {b} differ"
        );
    }
    // The resumed journal is complete: the same lines, in another completion order, and no fragment.
    let completed = std::fs::read_to_string(p("partial.journal")).unwrap();
    let mut got: Vec<&str> = completed.lines().collect();
    let mut want = lines.clone();
    got[3..].sort_unstable();
    want[3..].sort_unstable();
    assert_eq!(got, want);

    // Another seed is another study: its journal is refused, before any run.
    let other = sweep("6", &["--resume", s(&p("full.journal"))]);
    assert_eq!(other.status.code(), Some(2), "{}", text(&other.stderr));
    let err = text(&other.stderr);
    assert!(
        err.contains("full.journal")
            && err.contains("journal line 2: not the journal of this study"),
        "{err}"
    );
}
