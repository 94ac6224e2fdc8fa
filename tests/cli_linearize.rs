//! `flexrobot linearize` and `flexrobot modes` on the shipped robots: exit codes (0 ok, 2 bad input with a
//! "did you mean"), JSON that parses with the right dimensions, and the documented state order.

use assert_cmd::Command;
use std::path::PathBuf;
use std::process::Output;

fn robot(name: &str) -> PathBuf {
    testkit::robots::robot_path(name)
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_flexrobot"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn json(out: &Output) -> serde_json::Value {
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

fn dims(v: &serde_json::Value) -> (usize, usize) {
    let rows = v.as_array().unwrap();
    (
        rows.len(),
        rows.first().map_or(0, |r| r.as_array().unwrap().len()),
    )
}

#[test]
fn linearize_the_rig_with_its_motor_and_sensors() {
    let rig = robot("paper_rig_roll0.urdf");
    let out = run(&[
        "linearize",
        rig.to_str().unwrap(),
        "--outputs",
        "q:motor,qd:motor,theta_e:beam,sg_w1,sg_w2",
        "--dt",
        "0.001",
        "--json",
    ]);
    let v = json(&out);
    let states: Vec<&str> = v["states"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    // q then q̇ of the 5 coordinates, then the motor current (L > 0).
    assert_eq!(states.len(), 11);
    assert_eq!(
        (states[0], states[5], states[10]),
        ("q:motor", "qd:motor", "i:motor")
    );
    assert_eq!(v["inputs"], serde_json::json!(["u:motor"]));
    assert_eq!(dims(&v["A"]), (11, 11));
    assert_eq!(dims(&v["B"]), (11, 1));
    assert_eq!(dims(&v["C"]), (5, 11));
    assert_eq!(dims(&v["D"]), (5, 1));
    assert_eq!(dims(&v["Phi"]), (11, 11));
    assert_eq!(dims(&v["Gamma"]), (11, 1));
    assert_eq!(dims(&v["second_order"]["M"]), (5, 5));
}

#[test]
fn linearize_every_shipped_robot_by_default_and_at_a_state_file() {
    for (file, nx) in [
        ("paper_rig_roll15.urdf", 11),
        ("elbow_roll_arm.urdf", 26),
        ("rotating_beam.urdf", 18),
        ("ur5.urdf", 12),
    ] {
        let v = json(&run(&[
            "linearize",
            robot(file).to_str().unwrap(),
            "--json",
        ]));
        assert_eq!(dims(&v["A"]).0, nx, "{file}");
    }
    let state = std::env::temp_dir().join(format!("flexrobot-lin-{}.json", std::process::id()));
    std::fs::write(
        &state,
        r#"{"qd": {"hub_joint": 4.0}, "q": {"beam.w1": 0.01}}"#,
    )
    .unwrap();
    let out = run(&[
        "linearize",
        robot("rotating_beam.urdf").to_str().unwrap(),
        "--prescribe",
        "hub_joint",
        "--at",
        state.to_str().unwrap(),
        "--json",
    ]);
    let v = json(&out);
    assert_eq!(dims(&v["A"]), (16, 16)); // the spinning hub is prescribed: no state
    std::fs::write(&state, r#"{"qd": {"hub_jiont": 4.0}}"#).unwrap();
    let out = run(&[
        "linearize",
        robot("rotating_beam.urdf").to_str().unwrap(),
        "--at",
        state.to_str().unwrap(),
    ]);
    let _ = std::fs::remove_file(&state);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("did you mean `hub_joint`"));
}

#[test]
fn linearize_at_value_lists_matches_the_library() {
    // The peer-comparison interface (bench/compare/rigid_peers.py): --q --qd --tau, A and B in coordinate
    // order; B of the torques equals M⁻¹ (chain::mass_matrix, nalgebra's inverse).
    let ur5 = robot("ur5.urdf");
    let v = json(&run(&[
        "linearize",
        ur5.to_str().unwrap(),
        "--q",
        "0.1,-1.0,1.2,-0.4,0.9,0.3",
        "--qd",
        "0.5,-0.2,0.3,1.0,-0.7,0.2",
        "--tau",
        "1,-20,5,0,0.5,0",
        "--json",
    ]));
    assert_eq!(dims(&v["A"]), (12, 12));
    assert_eq!(dims(&v["B"]), (12, 6));
    let r = chain::from_file(&ur5).unwrap();
    let m = chain::ChainModel::new(&r, [0.0, 0.0, -9.81]).unwrap();
    let mut ws = chain::ChainWorkspace::<f64>::new(&m);
    let q = [0.1, -1.0, 1.2, -0.4, 0.9, 0.3];
    let minv = chain::mass_matrix(&m, &mut ws, &q)
        .clone()
        .try_inverse()
        .unwrap();
    for i in 0..6 {
        for j in 0..6 {
            let b = v["B"][6 + i][j].as_f64().unwrap();
            assert!((b - minv[(i, j)]).abs() < 1e-12 * minv.amax());
        }
    }
    let out = run(&[
        "linearize",
        robot("paper_rig_roll0.urdf").to_str().unwrap(),
        "--tau",
        "0,1,0,0,0",
    ]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn bad_names_exit_2_with_a_suggestion() {
    let rig = robot("paper_rig_roll15.urdf");
    for (args, hint) in [
        (
            vec!["linearize", rig.to_str().unwrap(), "--outputs", "sg_w9"],
            "did you mean",
        ),
        (
            vec!["linearize", rig.to_str().unwrap(), "--inputs", "tau:motr"],
            "did you mean `motor`",
        ),
        (
            vec!["linearize", rig.to_str().unwrap(), "--outputs", "tip_w:bem"],
            "did you mean `beam`",
        ),
        (
            vec!["linearize", rig.to_str().unwrap(), "--inputs", "taw:motor"],
            "did you mean `tau:motor`",
        ),
        (
            vec!["linearize", rig.to_str().unwrap(), "--inputs", "a_base:w"],
            "did you mean `a_base:x|y|z`",
        ),
        (
            vec!["linearize", rig.to_str().unwrap(), "--inputs", "tau"],
            "did you mean `tau:JOINT`",
        ),
        (
            vec!["modes", rig.to_str().unwrap(), "--free", "motr"],
            "did you mean `motor`",
        ),
        (
            vec!["modes", rig.to_str().unwrap(), "--spin", "motor"],
            "JOINT=RAD_PER_S",
        ),
    ] {
        let out = run(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(hint), "{args:?}: {err}");
    }
}

#[test]
fn modes_report_frequencies_damping_and_where_each_mode_lives() {
    let v = json(&run(&[
        "modes",
        robot("paper_rig_roll0.urdf").to_str().unwrap(),
        "--json",
    ]));
    let modes = v["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 4); // hub held: two modes per plane
    // The rig's URDF numbers: 1.142 Hz in w, 22.85 Hz in v (clamped-free), damping 1 % and 0.5 %.
    let f0 = modes[0]["frequency_hz"].as_f64().unwrap();
    assert!((f0 - 1.142).abs() < 5e-4, "{f0}");
    assert_eq!(modes[0]["dominant"]["plane"], "w");
    assert_eq!(modes[2]["dominant"]["plane"], "v");
    assert!((modes[0]["damping_ratio"].as_f64().unwrap() - 0.01).abs() < 1e-6);
    let v = json(&run(&[
        "modes",
        robot("rotating_beam.urdf").to_str().unwrap(),
        "--spin",
        "hub_joint=4",
        "--gravity",
        "off",
        "--json",
    ]));
    assert_eq!(v["modes"].as_array().unwrap().len(), 8);
    assert_eq!(v["method"], "symmetric");
    let out = run(&[
        "modes",
        robot("paper_rig_roll0.urdf").to_str().unwrap(),
        "--free",
        "motor",
    ]);
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stdout).contains("rigid body"));
}

/// `linearize --end-point`: `ee_x, ee_y, ee_z` are the end point's world position, by default the last
/// link's end (the rig's beam tip, 1.25 m from the axis at rest: clamp 0.05 m plus L = 1.2 m), or the
/// named one (`origin:beam`, the clamp at 0.05 m); `ee_x:SPEC` names its own; bad specs are refused
/// naming the option and the nearest name.
#[test]
fn linearize_end_point_outputs() {
    let rig = robot("paper_rig_roll0.urdf");
    let rig = rig.to_str().unwrap();
    let y0 = |extra: &[&str]| {
        let mut args = vec!["linearize", rig, "--json", "--gravity", "off"];
        args.extend(extra);
        let v = json(&run(&args));
        let names: Vec<String> = v["outputs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|n| n.as_str().unwrap().to_string())
            .collect();
        let values: Vec<f64> = v["y0"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        (names, values)
    };
    let (names, values) = y0(&["--outputs", "ee_x,ee_y,ee_z,ee_x:origin:beam"]);
    assert_eq!(names, ["ee_x", "ee_y", "ee_z", "ee_x:origin:beam"]);
    assert_eq!(values, [0.05 + 1.2, 0.0, 0.0, 0.05]);
    let (_, values) = y0(&["--outputs", "ee_x", "--end-point", "origin:beam"]);
    assert_eq!(values, [0.05]);
    let (_, values) = y0(&["--outputs", "ee_x", "--end-point", "beam@0.6"]);
    assert_eq!(values, [0.05 + 0.6]);
    for (spec, expect) in [
        ("tip:bem", "did you mean `beam`"),
        ("beam@-1", "not on the beam"),
    ] {
        let out = run(&["linearize", rig, "--outputs", "ee_x", "--end-point", spec]);
        assert_eq!(out.status.code(), Some(2), "{spec}");
        let e = String::from_utf8_lossy(&out.stderr);
        assert!(
            e.contains("--end-point") && e.contains(expect),
            "{spec}: {e}"
        );
    }
}
