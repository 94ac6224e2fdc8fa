//! `flexrobot simulate` and `flexrobot dynamics`: the documented CSV, the integrators against each other,
//! plots, the named mass matrix, profiles, equilibrium starts and argument errors.

mod cli_support;

use cli_support::*;

#[test]
fn simulate_writes_the_documented_csv() {
    // The rig's motor follows a cycloid through 1 rad in 0.4 s; the CSV has the documented header, one row
    // per output time, and the motor column follows the profile (θ = A(τ − sin 2πτ/2π)).
    let dir = TempDir::new("simulate");
    let csv = dir.0.join("run.csv");
    let out = run(&[
        "simulate".as_ref(),
        rig().as_os_str(),
        "--t-end".as_ref(),
        "0.5".as_ref(),
        "--prescribe".as_ref(),
        "motor=cycloidal:1,0.4".as_ref(),
        "--dt-out".as_ref(),
        "0.01".as_ref(),
        "--out".as_ref(),
        csv.as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("simulated `paper_rig_roll15` to t = 0.5 s"),
        "{stdout}"
    );
    assert!(
        stdout.contains("max |driving torque| of `motor`"),
        "{stdout}"
    );
    assert!(stdout.contains("wrote "), "{stdout}");
    let contents = std::fs::read_to_string(&csv).unwrap();
    let mut lines = contents.lines();
    assert_eq!(lines.next().unwrap(), RIG_CSV_HEADER);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|f| f.parse::<f64>().expect(f)).collect())
        .collect();
    assert_eq!(rows.len(), 51);
    for r in &rows {
        assert_eq!(r.len(), 19);
        assert!(r.iter().all(|v| v.is_finite()));
        let tau = (r[0] / 0.4).min(1.0);
        let want = tau - (std::f64::consts::TAU * tau).sin() / std::f64::consts::TAU;
        assert!((r[1] - want).abs() < 1e-12, "q:motor at t = {}", r[0]);
    }
    assert_eq!(rows[50][0], 0.5);
    // The beam deflects during the manoeuvre and the motor needs a torque.
    assert!(rows.iter().any(|r| r[3].abs() > 1e-3));
    assert!(rows.iter().any(|r| r[18].abs() > 0.1));
    // The end point is the beam's tip: its rigid pose p − d is the undeformed tip, 1.25 m off the axis
    // at the motor angle (the clamp at 0.05 m plus L = 1.2 m).
    for r in &rows {
        assert!(
            (r[9] - r[12] - 1.25 * r[1].cos()).abs() < 1e-12,
            "t = {}",
            r[0]
        );
        assert!(
            (r[10] - r[13] - 1.25 * r[1].sin()).abs() < 1e-12,
            "t = {}",
            r[0]
        );
    }
    assert!(rows.iter().any(|r| r[13].abs() > 1e-3));
    // Only the CSV is in the directory: no temporary file left behind.
    assert_eq!(std::fs::read_dir(&dir.0).unwrap().count(), 1);
}

#[test]
fn simulate_with_rodas_and_exponential_agrees_with_the_default_integrator() {
    // Three different integrators (DOP853, order 8; RODAS4 and EXPRB43, order 4) at rtol 1e-8 must give
    // the same trajectory to well within the tolerance-driven error (chain/tests/simulate_methods.rs
    // measure 1.5e-11 m and 6e-10 m on the rig at this tolerance): a check that `--method rodas` and
    // `--method exponential` reach their paths.
    let dir = TempDir::new("simulate-rodas");
    let csv = |method: &str| {
        let path = dir.0.join(format!("{method}.csv"));
        let out = run(&[
            "simulate".as_ref(),
            rig().as_os_str(),
            "--t-end".as_ref(),
            "0.5".as_ref(),
            "--prescribe".as_ref(),
            "motor=cycloidal:1,0.4".as_ref(),
            "--dt-out".as_ref(),
            "0.05".as_ref(),
            "--method".as_ref(),
            method.as_ref(),
            "--out".as_ref(),
            path.as_os_str(),
        ]);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        csv_rows(&path)
    };
    let dop = csv("dop853");
    assert_eq!(dop.len(), 11);
    for method in ["rodas", "exponential"] {
        let other = csv(method);
        assert_eq!(dop.len(), other.len());
        let mut worst = 0.0_f64;
        for (a, b) in dop.iter().zip(&other) {
            for (x, y) in a.iter().zip(b) {
                worst = worst.max((x - y).abs() / x.abs().max(1.0));
            }
        }
        assert!(worst < 1e-6, "DOP853 and {method} differ by {worst:e}");
    }
    // --method and --fixed-step exclude each other.
    let out = run(&[
        "simulate".as_ref(),
        rig().as_os_str(),
        "--t-end".as_ref(),
        "0.1".as_ref(),
        "--method".as_ref(),
        "rodas".as_ref(),
        "--fixed-step".as_ref(),
        "0.001".as_ref(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(
        text(&out.stderr).contains("--method"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn simulate_plots_when_asked() {
    let dir = TempDir::new("plot");
    let png = dir.0.join("tip.png");
    let out = run(&[
        "simulate".as_ref(),
        rig().as_os_str(),
        "--t-end".as_ref(),
        "0.2".as_ref(),
        "--torque".as_ref(),
        "motor=step:0.5".as_ref(),
        "--gravity".as_ref(),
        "off".as_ref(),
        "--plot".as_ref(),
        png.as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn dynamics_prints_the_named_mass_matrix() {
    let q = "0.3,0.01,0,0.001,0";
    let out = run(&[
        "dynamics".as_ref(),
        rig().as_os_str(),
        "--q".as_ref(),
        q.as_ref(),
        "--qd".as_ref(),
        "1".as_ref(),
        "0".as_ref(),
        "0".as_ref(),
        "0".as_ref(),
        "0".as_ref(),
        "--qdd".as_ref(),
        "2,0,0,0,0".as_ref(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let lines: Vec<&str> = stdout.lines().collect();
    let at = lines
        .iter()
        .position(|l| *l == "mass matrix M(q):")
        .unwrap_or_else(|| panic!("{stdout}"));
    let heads: Vec<&str> = lines[at + 1].split_whitespace().collect();
    assert_eq!(heads, RIG_COORDINATES);
    for (i, name) in RIG_COORDINATES.iter().enumerate() {
        let row: Vec<&str> = lines[at + 2 + i].split_whitespace().collect();
        assert_eq!(row[0], *name);
        assert_eq!(row.len(), 6);
        assert!(
            row[1..].iter().all(|v| v.parse::<f64>().is_ok()),
            "{}",
            lines[at + 2 + i]
        );
    }
    assert!(stdout.contains("bias h(q, qd):"), "{stdout}");
    assert!(
        stdout.contains("inverse dynamics tau = M qdd + h:"),
        "{stdout}"
    );

    // JSON: M symmetric with a positive diagonal, and τ from --tau round-trips through FD then ID.
    let out = run(&[
        "dynamics".as_ref(),
        rig().as_os_str(),
        "--q".as_ref(),
        "-0.2 0.01 0 0.001 0".as_ref(),
        "--tau".as_ref(),
        "0.5,0,0,0,0".as_ref(),
        "--json".as_ref(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
    assert_eq!(v["coordinates"], serde_json::json!(RIG_COORDINATES));
    let m: Vec<Vec<f64>> = serde_json::from_value(v["mass_matrix"].clone()).unwrap();
    for (i, row) in m.iter().enumerate() {
        assert!(row[i] > 0.0);
        for (j, mij) in row.iter().enumerate() {
            assert!((mij - m[j][i]).abs() <= 1e-14 * row[i].abs().max(1.0));
        }
    }
    let qdd: Vec<f64> = serde_json::from_value(v["qdd"].clone()).unwrap();
    let h: Vec<f64> = serde_json::from_value(v["bias"].clone()).unwrap();
    let tau = [0.5, 0.0, 0.0, 0.0, 0.0];
    for (i, row) in m.iter().enumerate() {
        let r: f64 = row.iter().zip(&qdd).map(|(a, b)| a * b).sum::<f64>() + h[i];
        assert!((r - tau[i]).abs() < 1e-9, "row {i}: M qdd + h = {r}");
    }
}

#[test]
fn simulate_and_dynamics_reject_bad_arguments_with_exit_2() {
    let rig = rig();
    let cases: Vec<(Vec<&std::ffi::OsStr>, &str)> = vec![
        (
            vec![
                "dynamics".as_ref(),
                rig.as_os_str(),
                "--q".as_ref(),
                "1,2,3".as_ref(),
            ],
            "expected 5 (one per coordinate: motor, beam.w1, beam.w2, beam.v1, beam.v2)",
        ),
        (
            vec![
                "dynamics".as_ref(),
                rig.as_os_str(),
                "--qd".as_ref(),
                "-1,0,abc,0,0".as_ref(),
            ],
            "`abc` is not a number",
        ),
        (
            vec![
                "dynamics".as_ref(),
                rig.as_os_str(),
                "--q".as_ref(),
                "nan,0,0,0,0".as_ref(),
            ],
            "not finite",
        ),
        (
            vec![
                "simulate".as_ref(),
                rig.as_os_str(),
                "--t-end".as_ref(),
                "1".as_ref(),
                "--prescribe".as_ref(),
                "motr=cycloidal:1,1".as_ref(),
            ],
            "did you mean `motor`",
        ),
        (
            vec![
                "simulate".as_ref(),
                rig.as_os_str(),
                "--t-end".as_ref(),
                "1".as_ref(),
                "--prescribe".as_ref(),
                "motor=cycloid:1,1".as_ref(),
            ],
            "did you mean `cycloidal`",
        ),
        (
            vec![
                "simulate".as_ref(),
                rig.as_os_str(),
                "--t-end".as_ref(),
                "1".as_ref(),
                "--torque".as_ref(),
                "motor=quintic:1".as_ref(),
            ],
            "quintic:ANGLE,DURATION",
        ),
        (
            vec![
                "simulate".as_ref(),
                rig.as_os_str(),
                "--t-end".as_ref(),
                "1".as_ref(),
                "--torque".as_ref(),
                "motor".as_ref(),
            ],
            "expected JOINT=PROFILE",
        ),
        (
            vec![
                "simulate".as_ref(),
                rig.as_os_str(),
                "--t-end".as_ref(),
                "1".as_ref(),
                "--torque".as_ref(),
                "motor=step:1".as_ref(),
                "--prescribe".as_ref(),
                "motor=step:1".as_ref(),
            ],
            "already has a drive",
        ),
        (
            vec![
                "simulate".as_ref(),
                rig.as_os_str(),
                "--t-end".as_ref(),
                "-1".as_ref(),
            ],
            "--t-end -1: must be positive",
        ),
        (
            vec![
                "simulate".as_ref(),
                rig.as_os_str(),
                "--t-end".as_ref(),
                "1".as_ref(),
                "--plot".as_ref(),
                "x.jpg".as_ref(),
            ],
            ".png or .svg",
        ),
        (
            vec![
                "simulate".as_ref(),
                rig.as_os_str(),
                "--t-end".as_ref(),
                "1".as_ref(),
                "--prescribe".as_ref(),
                "motor=csv:/nonexistent/motion.csv".as_ref(),
            ],
            "/nonexistent/motion.csv",
        ),
        (vec!["simulate".as_ref(), rig.as_os_str()], "--t-end"),
        (
            vec![
                "simulate".as_ref(),
                "/nonexistent/robot.urdf".as_ref(),
                "--t-end".as_ref(),
                "1".as_ref(),
            ],
            "/nonexistent/robot.urdf",
        ),
    ];
    for (args, needle) in cases {
        let out = run(&args);
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains(needle),
            "{args:?}: `{needle}` not in {stderr}"
        );
        assert!(stderr.starts_with("error"), "{args:?}: {stderr}");
    }
}

#[test]
fn simulate_reads_a_csv_profile_and_names_a_bad_line() {
    let dir = TempDir::new("csv-profile");
    let good = dir.0.join("motion.csv");
    std::fs::write(&good, "t,theta\n0,0\n0.1,0.05\n0.2,0.2\n0.3,0.3\n").unwrap();
    let bad = dir.0.join("bad.csv");
    std::fs::write(&bad, "t,theta\n0,0\n0.1,oops\n").unwrap();
    let spec = format!("motor=csv:{}", good.display());
    let out = run(&[
        "simulate".as_ref(),
        rig().as_os_str(),
        "--t-end".as_ref(),
        "0.3".as_ref(),
        "--prescribe".as_ref(),
        spec.as_ref(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let spec = format!("motor=csv:{}", bad.display());
    let out = run(&[
        "simulate".as_ref(),
        rig().as_os_str(),
        "--t-end".as_ref(),
        "0.3".as_ref(),
        "--prescribe".as_ref(),
        spec.as_ref(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("line 3, column 2: `oops` is not a number"),
        "{stderr}"
    );
}

#[test]
fn help_documents_simulate_and_dynamics_with_examples() {
    let out = run(&["--help".as_ref()]);
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("simulate") && stdout.contains("dynamics"),
        "{stdout}"
    );
    for (sub, needle) in [
        (
            "simulate",
            "flexrobot simulate robots/paper_rig_roll15.urdf",
        ),
        ("simulate", "spinup:OMEGA,DURATION"),
        (
            "dynamics",
            "flexrobot dynamics robots/paper_rig_roll15.urdf",
        ),
    ] {
        let out = run(&[sub.as_ref(), "--help".as_ref()]);
        assert_eq!(out.status.code(), Some(0), "{sub} --help");
        assert!(
            text(&out.stdout).contains(needle),
            "{sub} --help lacks {needle}"
        );
    }
}

#[test]
fn simulate_from_equilibrium_starts_and_stays_in_the_deflected_shape() {
    // Reference: Euler-Bernoulli's cantilever under its weight, w(L) = −g sin ζ ρA L⁴/(8 E I_z) on the rig
    // (ζ = 15°, ρA = 0.216 kg/m, L = 1.2 m, E I_z = 1.8667 N·m²): −7.6153e-2 m, which the rig's two modes
    // meet within their truncation bound |δ₃ − δ₂| = 1.07e-3 relative (chain/tests/static_equilibrium.rs).
    // An equilibrium is a fixed point, so the free rig stays there; without the flag it starts straight.
    let dir = TempDir::new("simulate-equilibrium");
    let robot = rig();
    let csv = |flag: Option<&str>| {
        let path = dir.0.join("run.csv");
        let mut args: Vec<&std::ffi::OsStr> = vec![
            "simulate".as_ref(),
            robot.as_os_str(),
            "--t-end".as_ref(),
            "0.5".as_ref(),
            "--dt-out".as_ref(),
            "0.05".as_ref(),
            "--method".as_ref(),
            "exponential".as_ref(),
            "--out".as_ref(),
            path.as_os_str(),
        ];
        args.extend(flag.map(std::ffi::OsStr::new));
        let out = run(&args);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        csv_rows(&path)
    };
    let ei_z = 70e9 * 0.04 * 0.002_f64.powi(3) / 12.0;
    let closed =
        -9.81 * (std::f64::consts::PI / 12.0).sin() * 0.216 * 1.2_f64.powi(4) / (8.0 * ei_z);
    let rows = csv(Some("--from-equilibrium"));
    assert_eq!(rows.len(), 11);
    let w0 = rows[0][3]; // tip_w:beam
    assert!(
        ((w0 - closed) / closed).abs() < 1.07e-3,
        "w(L) = {w0:e}, closed form {closed:e}"
    );
    for r in &rows {
        assert!((r[3] - w0).abs() <= 1e-12 * w0.abs(), "t = {}", r[0]);
    }
    let straight = csv(None);
    assert_eq!(straight[0][3], 0.0);
    assert!(straight.iter().any(|r| r[3].abs() > 0.5 * closed.abs()));
}

/// `--end-point` in `simulate`: one spelling (the old `--end-effector` is gone), any end point, bad ones
/// refused naming the option with the nearest name; a rigid robot's deviation and orientation error are
/// exactly zero (no modal coordinate: the pose is its rigid pose).
#[test]
fn simulate_end_point_option() {
    let dir = TempDir::new("simulate_end_point");
    let csv = dir.0.join("run.csv");
    let base = |extra: &[&str]| {
        let mut args: Vec<std::ffi::OsString> = vec![
            "simulate".into(),
            rig().into(),
            "--t-end".into(),
            "0.2".into(),
            "--prescribe".into(),
            "motor=cycloidal:1,0.2".into(),
            "--out".into(),
            csv.clone().into(),
        ];
        args.extend(extra.iter().map(Into::into));
        let refs: Vec<&std::ffi::OsStr> = args.iter().map(|a| a.as_os_str()).collect();
        run(&refs)
    };
    for (spec, expect) in [
        ("tip:bem", "did you mean `beam`"),
        ("tip:hub", "`hub` is rigid"),
        ("beam@2", "not on the beam"),
        ("top:beam", "tip:LINK"),
    ] {
        let out = base(&["--end-point", spec]);
        assert_eq!(out.status.code(), Some(2), "{spec}");
        let e = text(&out.stderr);
        assert!(
            e.contains("--end-point") && e.contains(expect),
            "{spec}: {e}"
        );
    }
    assert_eq!(base(&["--end-effector", "beam"]).status.code(), Some(2));
    // origin:beam is the clamp, which no modal coordinate moves.
    let out = base(&["--end-point", "origin:beam"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let contents = std::fs::read_to_string(&csv).unwrap();
    for row in contents.lines().skip(1) {
        let r: Vec<f64> = row.split(',').map(|f| f.parse().unwrap()).collect();
        assert!((r[9] - 0.05 * r[1].cos()).abs() < 1e-15, "{row}");
        assert!(r[12..18].iter().all(|v| *v == 0.0), "{row}");
    }
    let ur5 = run(&[
        "simulate".as_ref(),
        testkit::robots::robot_path("ur5.urdf").as_os_str(),
        "--t-end".as_ref(),
        "0.1".as_ref(),
        "--prescribe".as_ref(),
        "shoulder_pan_joint=cycloidal:0.5,0.1".as_ref(),
        "--out".as_ref(),
        csv.as_os_str(),
    ]);
    assert_eq!(ur5.status.code(), Some(0), "{}", text(&ur5.stderr));
    let contents = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = contents.lines().next().unwrap().split(',').collect();
    let dx = header.iter().position(|h| *h == "ee_dx").unwrap();
    assert_eq!(
        header[dx..dx + 6],
        ["ee_dx", "ee_dy", "ee_dz", "ee_rx", "ee_ry", "ee_rz"]
    );
    for row in contents.lines().skip(1) {
        let r: Vec<f64> = row.split(',').map(|f| f.parse().unwrap()).collect();
        assert!(r[dx..dx + 6].iter().all(|v| *v == 0.0), "{row}");
    }
}

/// `simulate` on the rig without gravity with the motor's cycloidal move of `angle` rad in 1 s, for 2 s
/// with rows every 0.01 s, and `out` for `--out`.
fn rig_move(angle: &str, out: &std::ffi::OsStr) -> std::process::Output {
    run(&[
        "simulate".as_ref(),
        rig().as_os_str(),
        "--t-end".as_ref(),
        "2".as_ref(),
        "--prescribe".as_ref(),
        format!("motor=cycloidal:{angle},1").as_ref(),
        "--gravity".as_ref(),
        "off".as_ref(),
        "--dt-out".as_ref(),
        "0.01".as_ref(),
        "--out".as_ref(),
        out,
    ])
}

#[test]
fn simulate_warns_on_standard_error_when_a_tip_leaves_the_measured_range() {
    // Reference: the README's rig manoeuvre (0.3 rad in 1 s) deflects the tip about 14 % of the beam's
    // length, beyond the 5 % the second-order model was measured to (docs/model.md §6.9); a tenth of the
    // move stays far inside. The warning goes to standard error only: the CSV on standard output is the
    // file's, byte for byte, and the run exits 0.
    let dir = TempDir::new("simulate-warning");
    let csv = dir.0.join("run.csv");
    let to_file = rig_move("0.3", csv.as_os_str());
    assert_eq!(to_file.status.code(), Some(0), "{}", text(&to_file.stderr));
    let to_stdout = rig_move("0.3", "-".as_ref());
    assert_eq!(to_stdout.status.code(), Some(0));
    let stderr = text(&to_stdout.stderr);
    let warning = format!(
        "{}: warning: flexible link `beam`: the tip deflected ",
        rig().display()
    );
    let lines: Vec<&str> = stderr.lines().filter(|l| l.contains("warning:")).collect();
    assert_eq!(lines.len(), 1, "{stderr}");
    assert!(lines[0].starts_with(&warning), "{stderr}");
    assert!(lines[0].contains("§6.9"), "{stderr}");
    assert!(text(&to_file.stderr).contains(&warning));
    assert!(to_stdout.stdout == std::fs::read(&csv).unwrap());
    assert!(!text(&to_stdout.stdout).contains("warning"));

    let small = rig_move("0.03", dir.0.join("small.csv").as_os_str());
    assert_eq!(small.status.code(), Some(0));
    assert!(
        !text(&small.stderr).contains("warning"),
        "{}",
        text(&small.stderr)
    );
}
