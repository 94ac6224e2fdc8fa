//! `flexrobot compare`: the table and its JSON agree, the outputs are whole, and bad input is exit 2,
//! named, before any run.

use assert_cmd::Command;
use std::path::PathBuf;

fn robot(name: &str) -> String {
    testkit::robots::robot_path(name)
        .to_str()
        .unwrap()
        .to_string()
}

fn flexrobot() -> Command {
    Command::new(env!("CARGO_BIN_EXE_flexrobot"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("flexrobot-cli-compare-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// The wrist study's two designs under a short yaw move, roll joints turned by 90°.
fn study() -> Command {
    let mut c = flexrobot();
    c.arg("compare")
        .args([
            robot("conventional_wrist_arm.urdf"),
            robot("elbow_roll_arm.urdf"),
        ])
        .args(["--prescribe", "base_yaw=cycloidal:0.5,0.5"])
        .args(["--prescribe", "wrist_roll=const:1.5707963267948966"])
        .args(["--prescribe", "elbow_roll=const:1.5707963267948966"])
        .args(["--t-end", "0.8", "--gravity", "off"]);
    c
}

#[test]
fn compare_prints_one_column_per_design_and_the_same_figures_as_json() {
    let out = study().output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = String::from_utf8(out.stdout).unwrap();
    for row in [
        "total mass (kg)",
        "moving mass (kg)",
        "f1 (Hz)",
        "f2 (Hz)",
        "peak error horizontal (mm)",
        "residual error z (vertical) (mm)",
        "peak |tau| base_yaw (N m)",
        "peak |tau| wrist_roll (N m)",
        "peak |tau| elbow_roll (N m)",
    ] {
        assert!(table.contains(row), "{row} missing from\n{table}");
    }
    let json = study().arg("--json").output().unwrap();
    assert!(json.status.success());
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    let designs = v["designs"].as_array().unwrap();
    assert_eq!(designs.len(), 2);
    assert_eq!(designs[0]["robot"], "conventional_wrist_arm");
    assert_eq!(designs[1]["robot"], "elbow_roll_arm");
    // Each design performs the drives of the joints it has.
    assert_eq!(
        designs[0]["driven"],
        serde_json::json!(["base_yaw", "wrist_roll"])
    );
    assert_eq!(
        designs[1]["driven"],
        serde_json::json!(["base_yaw", "elbow_roll"])
    );
    // The table's millimetres are the JSON's metres.
    let peak = designs[1]["peak_error"]["horizontal"].as_f64().unwrap();
    let line = table
        .lines()
        .find(|l| l.starts_with("peak error horizontal (mm)"))
        .unwrap();
    let shown: f64 = line.split_whitespace().last().unwrap().parse().unwrap();
    assert!(
        (shown - peak * 1e3).abs() <= 5e-4,
        "{shown} mm against {peak} m"
    );
    // The elbow-roll design has no wrist roll: its cell is a dash and its JSON has no such joint.
    assert!(designs[1]["peak_torques"].get("wrist_roll").is_none());
}

#[test]
fn compare_writes_the_histories_and_the_plot_whole() {
    let (csv, png) = (tmp("h.csv"), tmp("h.png"));
    let out = study()
        .args(["--out", csv.to_str().unwrap()])
        .args(["--plot", png.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 1 + 2 * 3);
    assert_eq!(header[0], "t");
    assert!(header[1].starts_with("ee_dx:") && header[1].ends_with("conventional_wrist_arm.urdf"));
    // 1000 samples over the run, and t = 0 (the maneuver's default resolution).
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 1001);
    assert!(rows.iter().all(|r| r.len() == header.len()));
    // At t = 0 the arm is undeformed: no deviation.
    assert!(rows[0][1..].iter().all(|&d| d == 0.0), "{:?}", rows[0]);
    let png = std::fs::read(&png).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn bad_input_is_exit_2_naming_it_before_any_run() {
    // A joint in no design.
    let out = flexrobot()
        .args(["compare", &robot("elbow_roll_arm.urdf")])
        .args(["--prescribe", "base_yw=cycloidal:0.5,0.5", "--t-end", "0.5"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("`base_yw`") && err.contains("base_yaw"),
        "{err}"
    );
    // An output directory that does not exist.
    let out = study()
        .args(["--plot", "/nonexistent-dir/c.png"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--plot"));
    // No frequency to list.
    let out = study().args(["--frequencies", "0"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--frequencies"));
}
