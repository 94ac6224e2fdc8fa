//! Small edges of the command line's input: negative numbers reach each option's range check instead of
//! the parser, a missing robot file is named once, `--t-end` of a study is named as the flag, and
//! `--q0`/`--qd0` cannot silently contradict a prescribed joint's profile.

mod cli_support;
use cli_support::*;

fn run_args(args: &[&str]) -> (Option<i32>, String, String) {
    let out = flexrobot().args(args).output().unwrap();
    (out.status.code(), text(&out.stdout), text(&out.stderr))
}

/// A negative number is a value, checked by the option's own range check (exit 2 naming the option),
/// never the parser's "unexpected argument".
#[test]
fn negative_numbers_reach_the_range_checks() {
    let rig = rig();
    let rig = rig.to_str().unwrap();
    let maneuver = [
        "--prescribe",
        "motor=cycloidal:0.3,1",
        "--metric",
        "peak_error",
    ];
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["linearize", rig, "--dt", "-1"],
            "--dt: discretization: sample time = -1e0 is out of range",
        ),
        (
            [
                &["size", rig, "--t-end", "1", "--require", "-1"][..],
                &maneuver,
            ]
            .concat(),
            "--require -1: must be positive and finite",
        ),
        (
            [
                &["sweep", rig, "--param", "zeta_L=0:0.1", "--grid", "2"][..],
                &["--t-end", "-1"],
                &maneuver,
            ]
            .concat(),
            "--t-end -1: must be positive and finite",
        ),
        (
            vec!["simulate", rig, "--t-end", "-1"],
            "--t-end -1: must be positive and finite",
        ),
        (
            vec!["paper", "--out", "unused", "--t-end", "-1"],
            "--t-end -1",
        ),
    ];
    for (args, expected) in cases {
        let (code, stdout, stderr) = run_args(&args);
        assert_eq!(code, Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
        assert!(
            !stderr.contains("unexpected argument"),
            "{args:?}: {stderr}"
        );
        assert!(stdout.is_empty(), "{args:?}");
    }
    assert!(!std::path::Path::new("unused").exists());
}

/// A value starting with `-inf` or `-nan`, a list starting with one, a signed exponent and a range with
/// a negative start are values too (clap alone would read them as flags): each reaches its option's
/// check; plain negative values after a list option stay values.
#[test]
fn infinities_and_signed_exponents_reach_the_checks() {
    let rig = rig();
    let rig = rig.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["simulate", rig, "--t-end", "1", "--qd0", "-inf,0,0,0,0"],
            "--qd0: `-inf` is not finite",
        ),
        (
            vec![
                "simulate", rig, "--t-end", "1", "--q0", "-NaN", "0", "0", "0", "0",
            ],
            "--q0: `-NaN` is not finite",
        ),
        (
            vec!["simulate", rig, "--t-end", "-inf"],
            "--t-end -inf: must be positive and finite",
        ),
        (
            vec!["simulate", rig, "--t-end", "1", "--atol", "-1e-3"],
            "--atol -0.001: must be positive and finite",
        ),
        (
            vec!["simulate", rig, "--t-end", "1", "--q0", "-1", "-2", "-3"],
            "--q0 has 3 value(s), expected 5",
        ),
    ];
    for (args, expected) in cases {
        let (code, stdout, stderr) = run_args(&args);
        assert_eq!(code, Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
        assert!(
            !stderr.contains("unexpected argument"),
            "{args:?}: {stderr}"
        );
        assert!(stdout.is_empty(), "{args:?}");
    }
}

/// `--torque motor=step:0.2,0.05`: the drive torque column is 0 before t = 0.05 s and 0.2 from it on
/// (the profile's definition); `step:0.2` is 0.2 from the first row, as `const:0.2`.
#[test]
fn a_step_at_a_given_time_drives_from_that_time() {
    let dir = TempDir::new("step-at");
    let rig = rig();
    let tau = |profile: &str| {
        let csv = dir.0.join("step.csv");
        let spec = format!("motor={profile}");
        let (code, _, stderr) = run_args(&[
            "simulate",
            rig.to_str().unwrap(),
            "--t-end",
            "0.1",
            "--dt-out",
            "0.01",
            "--torque",
            &spec,
            "--out",
            csv.to_str().unwrap(),
        ]);
        assert_eq!(code, Some(0), "{stderr}");
        let rows = csv_rows(&csv);
        rows.iter()
            .map(|r| (r[0], *r.last().unwrap()))
            .collect::<Vec<_>>()
    };
    for (t, v) in tau("step:0.2,0.05") {
        let want = if t < 0.05 { 0.0 } else { 0.2 };
        assert_eq!(v, want, "t = {t}");
    }
    assert_eq!(tau("step:0.2"), tau("const:0.2"));
}

/// A robot file that does not exist: its path appears once in the message.
#[test]
fn a_missing_robot_file_is_named_once() {
    let missing = std::env::temp_dir().join("flexrobot-no-such-robot.urdf");
    let (code, _, stderr) = run_args(&["simulate", missing.to_str().unwrap(), "--t-end", "1"]);
    assert_eq!(code, Some(2));
    assert_eq!(
        stderr.matches("flexrobot-no-such-robot.urdf").count(),
        1,
        "{stderr}"
    );
}

/// The rig's motor prescribed by a cycloid (which starts at rest at 0): a `--q0` or `--qd0` entry for it
/// other than 0 is refused naming the coordinate; 0 there, and any value for the free beam coordinates,
/// are accepted.
#[test]
fn q0_cannot_contradict_a_prescribed_joint() {
    let rig = rig();
    let base = [
        "simulate",
        rig.to_str().unwrap(),
        "--t-end",
        "0.01",
        "--prescribe",
        "motor=cycloidal:0.1,0.01",
    ];
    for (option, values) in [("--q0", "0.5,0,0,0,0"), ("--qd0", "-1,0,0,0,0")] {
        let (code, _, stderr) = run_args(&[&base[..], &[option, values]].concat());
        assert_eq!(code, Some(2), "{option}: {stderr}");
        assert!(
            stderr.contains(&format!(
                "{option}: `motor` = {} for the prescribed joint `motor`, whose profile starts at 0",
                values.split(',').next().unwrap()
            )),
            "{stderr}"
        );
    }
    let (code, _, stderr) = run_args(&[&base[..], &["--q0", "0,0.001,0,0,0"]].concat());
    assert_eq!(code, Some(0), "{stderr}");
}
