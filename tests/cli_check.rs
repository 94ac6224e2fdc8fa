//! `flexrobot check` and the command line's argument handling: `check` exits 0 on every shipped robot and 2
//! (never 101) with the place on stderr for a broken one; bad arguments exit 2; `--help` lists the commands.

mod cli_support;

use cli_support::*;
use testkit::robots::robot_files;

#[test]
fn check_accepts_every_robot_file() {
    let files = robot_files();
    assert!(files.len() >= 5, "the five robot files: {files:?}");
    for path in files {
        let out = run(&["check".as_ref(), path.as_os_str()]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}: {}",
            path.display(),
            text(&out.stderr)
        );
        let stdout = text(&out.stdout);
        assert!(stdout.contains(": ok: robot `"), "{stdout}");
        // The only stderr output is the truncation warning (the two-link benchmark arms keep bare modes).
        let stderr = text(&out.stderr);
        assert!(
            stderr.lines().all(|l| l.contains(": warning: link `")),
            "{stderr}"
        );
    }
}

#[test]
fn check_rejects_a_broken_file_with_exit_2_and_the_line() {
    let contents = broken_rig(r#"<flex:beam length="1.2""#, r#"<flex:beam length="-1.2""#);
    let line = line_of(&contents, "<flex:beam");
    let file = TempRobot::new("negative-length", &contents);
    let out = run(&["check".as_ref(), file.0.as_os_str()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty(), "{}", text(&out.stdout));
    let stderr = text(&out.stderr);
    assert!(stderr.starts_with("error: "), "{stderr}");
    assert!(
        stderr.contains(&file.0.display().to_string()),
        "names the file: {stderr}"
    );
    assert!(
        stderr.contains(&format!("line {line}:")),
        "names line {line}: {stderr}"
    );
    assert!(stderr.contains("<flex:beam> in link `beam`"), "{stderr}");
    assert!(stderr.contains("`length`"), "{stderr}");

    // `info` fails the same way.
    let out = run(&["info".as_ref(), file.0.as_os_str()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains(&format!("line {line}:")));

    // A file that does not exist.
    let missing = std::env::temp_dir().join("flexrobot-cli-test-does-not-exist.urdf");
    let out = run(&["check".as_ref(), missing.as_os_str()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("does-not-exist.urdf"));
}

#[test]
fn broken_files_never_crash_the_cli() {
    let cases: Vec<(&str, String)> = vec![
        ("truncated", {
            let t = std::fs::read_to_string(rig()).unwrap();
            t[..t.len() / 2].to_string()
        }),
        ("empty", String::new()),
        ("not-xml", "this is not a robot".into()),
        (
            "nan-density",
            broken_rig(r#"density="2700""#, r#"density="NaN""#),
        ),
        (
            "huge-modulus",
            broken_rig(r#"youngs_modulus="70e9""#, r#"youngs_modulus="1e400""#),
        ),
        (
            "beem",
            broken_rig("<flex:beam ", "<flex:beem ").replacen("</flex:beam>", "</flex:beem>", 1),
        ),
        (
            "unknown-parent",
            broken_rig(r#"<parent link="hub"/>"#, r#"<parent link="hbu"/>"#),
        ),
        (
            "planar",
            broken_rig(r#"type="continuous""#, r#"type="planar""#),
        ),
        (
            "hinge",
            broken_rig(r#"type="continuous""#, r#"type="hinge""#),
        ),
        (
            "mass-abc",
            broken_rig(r#"<mass value="0.8"/>"#, r#"<mass value="abc"/>"#),
        ),
        (
            "gauge-off-beam",
            broken_rig(r#"station="0.596" face="+y""#, r#"station="1.3" face="+y""#),
        ),
        (
            "namespace-v2",
            broken_rig("urn:flexrobot:urdf:1", "urn:flexrobot:urdf:2"),
        ),
        (
            "too-many-modes",
            broken_rig(r#"modes="2""#, r#"modes="1000""#),
        ),
    ];
    for (tag, contents) in cases {
        let file = TempRobot::new(tag, &contents);
        for cmd in ["check", "info"] {
            let out = run(&[cmd.as_ref(), file.0.as_os_str()]);
            assert_ne!(
                out.status.code(),
                Some(101),
                "{cmd} {tag} panicked: {}",
                text(&out.stderr)
            );
            assert_eq!(
                out.status.code(),
                Some(2),
                "{cmd} {tag}: {}",
                text(&out.stderr)
            );
            let stderr = text(&out.stderr);
            assert!(
                stderr.starts_with("error: ") && stderr.len() > 10,
                "{cmd} {tag}: {stderr}"
            );
        }
    }
}

#[test]
/// Regression: a tab in a link name is a typed load error (exit 2), not a loader panic (exit 101).
fn a_tab_in_a_name_does_not_crash_the_cli() {
    let contents = broken_rig(r#"<link name="base"/>"#, "<link name=\"ba\tse\"/>");
    let file = TempRobot::new("tab-in-name", &contents);
    let out = run(&["check".as_ref(), file.0.as_os_str()]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
}

#[test]
fn help_lists_the_subcommands() {
    let out = run(&["--help".as_ref()]);
    assert_eq!(out.status.code(), Some(0));
    let stdout = text(&out.stdout);
    assert!(stdout.contains("check"), "{stdout}");
    assert!(stdout.contains("info"), "{stdout}");
    for sub in ["check", "info"] {
        let out = run(&[sub.as_ref(), "--help".as_ref()]);
        assert_eq!(out.status.code(), Some(0), "{sub} --help");
    }
    let out = run(&["--version".as_ref()]);
    assert_eq!(out.status.code(), Some(0));
}

#[test]
fn bad_arguments_exit_2() {
    let out = run(&["frobnicate".as_ref()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("frobnicate"),
        "{}",
        text(&out.stderr)
    );
    // No subcommand, a missing robot argument, an unknown flag.
    for args in [&[][..], &["check"][..], &["info", "--yaml"][..]] {
        let args: Vec<&std::ffi::OsStr> = args.iter().map(|a| a.as_ref()).collect();
        let out = run(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(!out.stderr.is_empty());
    }
    flexrobot().arg("frobnicate").assert().code(2);
}

/// A plain URDF arm whose rigid link has a non-physical inertia (1 + 1 < 3 breaks the triangle inequality)
/// and viscous joint friction b = 0.5 N·m·s/rad (`<dynamics damping>`).
const WARNED_ARM: &str = r#"<robot name="arm">
  <link name="base"/>
  <link name="arm">
    <inertial>
      <origin xyz="0.2 0 0"/>
      <mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="3"/>
    </inertial>
  </link>
  <joint name="shoulder" type="continuous">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="0.5"/>
  </joint>
</robot>
"#;

#[test]
fn load_warnings_go_to_stderr_and_strict_makes_them_errors() {
    // Reference: docs/urdf-extension.md, "Loading existing URDF files": a rigid link's non-physical tensor
    // is a warning naming the link and the line, an error with --strict.
    let file = TempRobot::new("warned-arm", WARNED_ARM);
    let line = line_of(WARNED_ARM, "<inertia ");
    for command in ["check", "info"] {
        let out = run(&[command.as_ref(), file.0.as_os_str()]);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        let stderr = text(&out.stderr);
        assert!(
            stderr.contains(&format!(": warning: line {line}: <inertia> in link `arm`"))
                && stderr.contains("triangle inequality")
                && stderr.contains("kept as written"),
            "{command}: {stderr}"
        );
        let out = run(&[command.as_ref(), file.0.as_os_str(), "--strict".as_ref()]);
        assert_eq!(out.status.code(), Some(2), "{command} --strict");
        let stderr = text(&out.stderr);
        assert!(
            stderr.starts_with("error: ")
                && stderr.contains(&format!(": line {line}: <inertia> in link `arm`")),
            "{command} --strict: {stderr}"
        );
    }
    let out = run(&["check".as_ref(), file.0.as_os_str()]);
    assert!(
        text(&out.stdout).contains("1 load warning"),
        "{}",
        text(&out.stdout)
    );
}

#[test]
fn joint_dynamics_off_drops_the_urdf_friction_torque() {
    // At q̈ = 0 about a vertical axis the torque is the viscous one alone, b·q̇ = 0.5 · 2 = 1 N·m; with the
    // joint dynamics off it is 0 (Pinocchio's reading of the file).
    let file = TempRobot::new("damped-arm", WARNED_ARM);
    let torque = |dynamics: &str| {
        let out = run(&[
            "dynamics".as_ref(),
            file.0.as_os_str(),
            "--q".as_ref(),
            "0.3".as_ref(),
            "--qd".as_ref(),
            "2".as_ref(),
            "--qdd".as_ref(),
            "0".as_ref(),
            "--joint-dynamics".as_ref(),
            dynamics.as_ref(),
            "--json".as_ref(),
        ]);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
        v["tau"][0].as_f64().unwrap_or_else(|| panic!("tau in {v}"))
    };
    assert!((torque("on") - 1.0).abs() < 1e-12);
    assert!(torque("off").abs() < 1e-12);
}
