//! Bounds on work and memory, refused before a run with a typed message: a trajectory that would not fit
//! in memory, a shape count beyond flexlink's verified cap, a robot with nothing to simulate.

mod cli_support;
use cli_support::*;

/// `--dt-out 1.1e-8` over 1 s is 9.1e7 rows (under the 1e8 cap of output times) of about 400 bytes each
/// on the rig: with `--plot`, which holds the whole trajectory, refused at once (exit 2) naming
/// `--dt-out`, the estimate and the limit, instead of aborting out of memory. (Without a plot the rows
/// stream and the run starts: tests/cli_interrupt.rs.)
#[test]
fn a_trajectory_too_large_for_memory_is_refused_before_the_run() {
    let started = std::time::Instant::now();
    let plot = std::env::temp_dir().join(format!("flexrobot-bounds-{}.png", std::process::id()));
    let out = flexrobot()
        .args(["simulate", rig().to_str().unwrap(), "--t-end", "1"])
        .args(["--dt-out", "1.1e-8", "--plot", plot.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(
        err.contains("--dt-out 1.1e-8: 90909092 output rows"),
        "{err}"
    );
    assert!(err.contains("over the limit of 4096 MiB"), "{err}");
    assert!(text(&out.stdout).is_empty(), "the run started");
    assert!(!plot.exists());
    // The refusal costs no integration: well under the seconds a million rows take.
    assert!(started.elapsed().as_secs_f64() < 5.0);
}

/// The rig's beam with `modes` per plane: 100 (flexlink's `MAX_MODES`, where its shapes are verified)
/// loads, 101 is refused naming the link, the attribute the file gave, its line and the reason.
#[test]
fn the_shape_count_is_capped_where_the_basis_is_verified() {
    let at_cap = TempRobot::new(
        "modes-100",
        &broken_rig(r#"modes="2" basis"#, r#"modes="100" basis"#),
    );
    let out = flexrobot()
        .args(["info", at_cap.0.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", text(&out.stderr));
    // 1 motor + 100 + 100 modal coordinates.
    assert!(
        text(&out.stdout).contains("beam.w100"),
        "{}",
        text(&out.stdout)
    );

    let rig_text = broken_rig(r#"modes="2" basis"#, r#"modes="101" basis"#);
    let line = line_of(&rig_text, r#"modes="101""#);
    let beyond = TempRobot::new("modes-101", &rig_text);
    let out = flexrobot()
        .args(["check", beyond.0.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(err.contains(&format!("line {line}: <flex:beam>")), "{err}");
    assert!(err.contains("`beam`"), "{err}");
    assert!(err.contains(r#"attribute `modes` = "101""#), "{err}");
    assert!(err.contains("at most 100 modes per plane"), "{err}");
    assert!(err.contains("verified"), "{err}");
    // A plane's own attribute is named when it is the one given.
    let own = TempRobot::new(
        "modes-v-101",
        &broken_rig(r#"modes="2" basis"#, r#"modes="2" modes_v="101" basis"#),
    );
    let out = flexrobot()
        .args(["check", own.0.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(text(&out.stderr).contains(r#"attribute `modes_v` = "101""#));
}

/// A robot of one fixed link has no coordinate: `simulate` says there is nothing to simulate (exit 2)
/// rather than reporting a collapsed step size.
#[test]
fn a_robot_with_nothing_to_simulate_says_so() {
    let robot = TempRobot::new(
        "nothing",
        r#"<robot name="plate">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </link>
</robot>
"#,
    );
    let out = flexrobot()
        .args(["simulate", robot.0.to_str().unwrap(), "--t-end", "1"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    let err = text(&out.stderr);
    assert!(
        err.contains("robot `plate` has nothing to simulate: no moving joint and no flexible link"),
        "{err}"
    );
    assert!(!err.contains("collapsed"), "{err}");
}
