//! `flexrobot simulate --columns`: the kept columns are the full CSV's own bytes, whether or not the rows
//! evaluate the dynamics; names that match nothing, and a selection without --out, are refused (exit 2).

mod cli_support;

use cli_support::*;
use std::ffi::OsStr;
use std::path::{Path, PathBuf};

fn robot(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("robots")
        .join(name)
}

/// Runs `simulate ROBOT ARGS --out FILE [--columns LIST]` and returns the CSV's lines split at commas,
/// with the summary.
fn simulate(
    dir: &TempDir,
    tag: &str,
    robot: &Path,
    args: &[&str],
    columns: Option<&str>,
) -> (Vec<Vec<String>>, String) {
    let csv = dir.0.join(format!("{tag}.csv"));
    let mut all: Vec<&OsStr> = vec!["simulate".as_ref(), robot.as_os_str()];
    all.extend(args.iter().map(OsStr::new));
    all.extend(["--out".as_ref(), csv.as_os_str()]);
    if let Some(c) = columns {
        all.extend(["--columns".as_ref(), OsStr::new(c)]);
    }
    let out = run(&all);
    assert_eq!(out.status.code(), Some(0), "{tag}: {}", text(&out.stderr));
    let contents = std::fs::read_to_string(&csv).unwrap();
    let lines = contents
        .lines()
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (lines, text(&out.stdout))
}

/// The selection `list` of the run keeps exactly `expected` columns, each the same text as in the full
/// CSV of the same run, on every row.
fn same_columns(tag: &str, robot: &Path, args: &[&str], list: &str, expected: &[&str]) -> String {
    let dir = TempDir::new(&format!("columns_{tag}"));
    let (full, _) = simulate(&dir, "full", robot, args, None);
    let (kept, summary) = simulate(&dir, "kept", robot, args, Some(list));
    assert_eq!(kept[0], expected, "{tag}: the kept header");
    assert_eq!(kept.len(), full.len(), "{tag}: rows");
    let index: Vec<usize> = kept[0]
        .iter()
        .map(|c| full[0].iter().position(|f| f == c).expect("a full column"))
        .collect();
    for (k, (f, s)) in full.iter().zip(&kept).enumerate() {
        let picked: Vec<&String> = index.iter().map(|&i| &f[i]).collect();
        assert_eq!(
            picked,
            s.iter().collect::<Vec<_>>(),
            "{tag}: row {k} differs from the full CSV's columns"
        );
    }
    summary
}

#[test]
fn kept_columns_are_the_full_csvs_bytes_without_the_dynamics() {
    // The two-link arm with both joints prescribed (RODAS4): tip deflections and the end point in the
    // plane, what the Exudyn comparison reads; no kept column needs the rows' dynamics.
    let summary = same_columns(
        "two_link",
        &robot("two_link_arm.urdf"),
        &[
            "--t-end",
            "0.3",
            "--prescribe",
            "shoulder=cycloidal:1.2,0.3",
            "--prescribe",
            "elbow=cycloidal:0.8,0.2",
            "--gravity",
            "off",
            "--method",
            "rodas",
            "--rtol",
            "1e-4",
            "--atol",
            "1e-6",
            "--dt-out",
            "0.005",
        ],
        "tip_w:*,ee_x,ee_y,t",
        &["t", "tip_w:link1", "tip_w:link2", "ee_x", "ee_y"],
    );
    assert!(
        summary.contains("driving torque of `shoulder` not computed"),
        "{summary}"
    );
    // The twisting elbow arm under gravity (DOP853, free joints): q, q̇, the tip twists, the modes, the
    // end point's deviation and orientation error.
    same_columns(
        "elbow_twist",
        &robot("elbow_roll_arm_twist.urdf"),
        &["--t-end", "0.05", "--method", "dop853", "--dt-out", "0.005"],
        "q:elbow_roll,qd:*,tip_t:*,forearm.t*,ee_d?,ee_r?",
        &[
            "t",
            "q:elbow_roll",
            "qd:base_yaw",
            "qd:shoulder_pitch",
            "qd:elbow_pitch",
            "qd:elbow_roll",
            "qd:wrist_pitch",
            "tip_t:upper_arm",
            "tip_t:forearm",
            "forearm.t1",
            "ee_dx",
            "ee_dy",
            "ee_dz",
            "ee_rx",
            "ee_ry",
            "ee_rz",
        ],
    );
    // The rig under gravity by ROS34PW2, the end point at a section along the beam.
    same_columns(
        "rig_rosw",
        &rig(),
        &[
            "--t-end",
            "0.1",
            "--method",
            "rosw",
            "--end-point",
            "beam@0.3",
            "--dt-out",
            "0.01",
        ],
        "ee_*,beam.*",
        &[
            "t", "beam.w1", "beam.w2", "beam.v1", "beam.v2", "ee_x", "ee_y", "ee_z", "ee_dx",
            "ee_dy", "ee_dz", "ee_rx", "ee_ry", "ee_rz",
        ],
    );
}

#[test]
fn kept_dynamics_columns_are_the_full_csvs_bytes() {
    // A prescribed hub (generalized-α): its driving torque is kept, so the rows evaluate the dynamics,
    // and the summary reports the torque's peak as without the option.
    let summary = same_columns(
        "rig_torque",
        &rig(),
        &[
            "--t-end",
            "0.1",
            "--prescribe",
            "motor=cycloidal:0.05,0.1",
            "--method",
            "galpha",
            "--fixed-step",
            "1e-3",
            "--dt-out",
            "0.01",
        ],
        "tau:motor,tip_w:beam",
        &["t", "tip_w:beam", "tau:motor"],
    );
    assert!(
        summary.contains("max |driving torque| of `motor`"),
        "{summary}"
    );
    // The rig's DC motor fed with a voltage (fixed-step RK4): its current.
    same_columns(
        "rig_voltage",
        &rig(),
        &[
            "--t-end",
            "0.02",
            "--voltage",
            "motor=step:2",
            "--fixed-step",
            "1e-4",
            "--dt-out",
            "0.002",
        ],
        "i:*,q:*",
        &["t", "q:motor", "i:motor"],
    );
}

#[test]
fn unknown_columns_and_a_selection_without_a_file_are_refused() {
    let dir = TempDir::new("columns_errors");
    let csv = dir.0.join("x.csv");
    let rig = rig();
    let case = |columns: &str, out: bool| {
        let mut args: Vec<&OsStr> = vec![
            "simulate".as_ref(),
            rig.as_os_str(),
            "--t-end".as_ref(),
            "0.01".as_ref(),
            "--columns".as_ref(),
            OsStr::new(columns),
        ];
        if out {
            args.extend(["--out".as_ref(), csv.as_os_str()]);
        }
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{columns}: {}", text(&o.stderr));
        text(&o.stderr)
    };
    // A misspelt name: the option, the name, and the nearest valid columns.
    let e = case("t,tip_x:beam", true);
    assert!(
        e.contains("--columns") && e.contains("`tip_x:beam` matches no column"),
        "{e}"
    );
    assert!(e.contains("nearest: `tip_"), "{e}");
    // A glob that matches nothing (the rig has no motor current column without --voltage).
    let e = case("i:*", true);
    assert!(e.contains("`i:*` matches no column"), "{e}");
    let e = case("t,,ee_x", true);
    assert!(e.contains("empty column name"), "{e}");
    let e = case("ee_x", false);
    assert!(e.contains("--columns") && e.contains("needs --out"), "{e}");
    assert!(!csv.exists(), "a refused run writes no file");
}

#[test]
fn a_plot_beside_a_selection_still_reports_the_driving_torque() {
    // --plot holds the whole trajectory, torques included, so the rows evaluate the dynamics and the
    // summary reports the prescribed joint's peak torque though the CSV keeps no tau:* column.
    let dir = TempDir::new("columns_plot");
    let csv = dir.0.join("run.csv");
    let png = dir.0.join("run.png");
    let rig = rig();
    let out = run(&[
        "simulate".as_ref(),
        rig.as_os_str(),
        "--t-end".as_ref(),
        "0.05".as_ref(),
        "--prescribe".as_ref(),
        "motor=cycloidal:0.02,0.05".as_ref(),
        "--dt-out".as_ref(),
        "0.005".as_ref(),
        "--columns".as_ref(),
        "tip_w:beam".as_ref(),
        "--out".as_ref(),
        csv.as_os_str(),
        "--plot".as_ref(),
        png.as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let summary = text(&out.stdout);
    assert!(
        summary.contains("max |driving torque| of `motor`"),
        "{summary}"
    );
    assert!(png.is_file());
    let header = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(header.lines().next(), Some("t,tip_w:beam"));
}
