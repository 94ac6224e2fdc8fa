//! `flexrobot simulate` with the stiff methods: `--method rosw`, `--method galpha` with `--fixed-step` and
//! `--rho-inf`, `--method auto`, and their bad-input errors (exit 2, naming the flag).

use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_flexrobot"))
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR")))
        .output()
        .expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `simulate` on the two-link arm's benchmark manoeuvre to 0.3 s, gravity off, with `extra` options.
fn two_link(extra: &[&str]) -> Output {
    let mut args = vec![
        "simulate",
        "robots/two_link_arm.urdf",
        "--t-end",
        "0.3",
        "--gravity",
        "off",
        "--prescribe",
        "shoulder=cycloidal:1.2,1.6",
        "--prescribe",
        "elbow=cycloidal:0.8,0.8",
    ];
    args.extend_from_slice(extra);
    run(&args)
}

/// The peak |tip w| of link2 from the summary (m).
fn peak_tip(o: &Output) -> f64 {
    let out = String::from_utf8_lossy(&o.stdout);
    let line = out
        .lines()
        .find(|l| l.starts_with("max |tip w| of `link2`"))
        .expect("a tip line");
    line.split(": ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .expect("a number")
}

#[test]
fn simulate_runs_the_stiff_methods_and_refuses_bad_options() {
    // The peak tip deflection of link 2 by DOP853 at rtol 1e-10 (the reference), ROS34PW2 at rtol 1e-6
    // and generalized-α at 0.5 ms agree to the methods' accuracy (`chain/tests/simulate_stiff.rs`).
    let reference = two_link(&["--rtol", "1e-10", "--atol", "1e-12"]);
    assert!(reference.status.success(), "{}", stderr(&reference));
    let reference = peak_tip(&reference);
    let rosw = two_link(&["--method", "rosw", "--rtol", "1e-6", "--atol", "1e-8"]);
    assert!(rosw.status.success(), "{}", stderr(&rosw));
    assert!((peak_tip(&rosw) / reference - 1.0).abs() < 1e-3);
    let galpha = two_link(&[
        "--method",
        "galpha",
        "--fixed-step",
        "5e-4",
        "--rho-inf",
        "0.9",
    ]);
    assert!(galpha.status.success(), "{}", stderr(&galpha));
    assert!((peak_tip(&galpha) / reference - 1.0).abs() < 1e-2);
    // auto: the 4-mode arm's bound t_end·ω_max/3.3 ≈ 250 steps keeps DOP853; with a fixed step,
    // generalized-α; the choice is reported.
    let auto = two_link(&["--method", "auto"]);
    let out = String::from_utf8_lossy(&auto.stdout);
    assert!(
        auto.status.success() && out.contains("--method auto: dop853"),
        "{out}"
    );
    let auto = two_link(&["--method", "auto", "--fixed-step", "1e-3"]);
    assert!(auto.status.success(), "{}", stderr(&auto));
    // The elbow-roll arm's manoeuvre (README.md): t_end·ω_max/3.3 ≈ 1140 steps (ω_max = 2π·398 Hz) keeps
    // DOP853 at the default rtol 1e-8 (the tight-tolerance bound 3000) and takes ROS34PW2 at rtol 1e-4.
    for (rtol, chosen) in [("1e-8", "dop853"), ("1e-4", "rosw")] {
        let auto = run(&[
            "simulate",
            "robots/elbow_roll_arm.urdf",
            "--t-end",
            "1.5",
            "--gravity",
            "off",
            "--prescribe",
            "base_yaw=cycloidal:0.5,1",
            "--prescribe",
            "shoulder_pitch=cycloidal:0.8,1",
            "--prescribe",
            "elbow_pitch=const:0",
            "--prescribe",
            "elbow_roll=const:0",
            "--prescribe",
            "wrist_pitch=const:0",
            "--method",
            "auto",
            "--rtol",
            rtol,
            "--atol",
            "1e-10",
        ]);
        let out = String::from_utf8_lossy(&auto.stdout);
        assert!(
            auto.status.success() && out.contains(&format!("--method auto: {chosen}")),
            "rtol {rtol}: {out}"
        );
    }
    // Bad input: exit 2, naming the flag.
    for (args, flag) in [
        (&["--method", "galpha"][..], "--method galpha"),
        (
            &[
                "--method",
                "galpha",
                "--fixed-step",
                "1e-3",
                "--rho-inf",
                "1.5",
            ][..],
            "--rho-inf",
        ),
        (
            &["--method", "rosw", "--fixed-step", "1e-3"][..],
            "--fixed-step",
        ),
        (&["--method", "rosw", "--rtol", "0"][..], "--rtol"),
    ] {
        let out = two_link(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains(flag), "{args:?}: {}", stderr(&out));
    }
}
