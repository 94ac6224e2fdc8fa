//! `flexrobot sweep` and `flexrobot size`: exit codes, output files whole and parseable, plots non-empty,
//! and bad input named with exit 2.

use assert_cmd::Command;
use std::path::PathBuf;

fn rig() -> PathBuf {
    testkit::robots::robot_path("paper_rig_roll0.urdf")
}

fn flexrobot() -> Command {
    Command::new(env!("CARGO_BIN_EXE_flexrobot"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("flexrobot-cli-study-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

#[test]
fn sweep_writes_csv_json_and_plot_and_names_the_worst_case() {
    let (csv, json, png) = (tmp("s.csv"), tmp("s.json"), tmp("s.png"));
    let out = flexrobot()
        .args(["sweep", rig().to_str().unwrap()])
        .args(["--param", "zeta_L=-0.26:0.26", "--grid", "3"])
        .args([
            "--prescribe",
            "motor=cycloidal:0.3,1",
            "--t-end",
            "1.5",
            "--gravity",
            "off",
        ])
        .args(["--metric", "peak_out_of_plane", "--metric", "f1", "-q"])
        .args([
            "--out",
            csv.to_str().unwrap(),
            "--json-file",
            json.to_str().unwrap(),
        ])
        .args(["--plot", png.to_str().unwrap()])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("worst peak_out_of_plane"), "{stdout}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 4);
    assert!(lines[0].starts_with("zeta_L (rad),peak_out_of_plane (m),f1 (Hz)"));
    for row in &lines[1..] {
        let cells: Vec<&str> = row.split(',').collect();
        assert!(cells[..3].iter().all(|c| c.parse::<f64>().is_ok()), "{row}");
    }
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(j["samples"].as_array().unwrap().len(), 3);
    assert_eq!(j["worst"][0]["metric"], "peak_out_of_plane");
    assert_eq!(j["worst"][0]["values"][0].as_f64().unwrap().abs(), 0.26);
    let bytes = std::fs::read(&png).unwrap();
    assert!(bytes.len() > 1000 && bytes.starts_with(b"\x89PNG"));
}

#[test]
fn size_finds_a_section() {
    let json = tmp("size.json");
    let out = flexrobot()
        .args([
            "size",
            rig().to_str().unwrap(),
            "--scale",
            "thickness",
            "--bounds",
            "0.5:4",
        ])
        .args([
            "--prescribe",
            "motor=cycloidal:0.3,1",
            "--t-end",
            "1.5",
            "--gravity",
            "off",
        ])
        .args([
            "--metric",
            "peak_error",
            "--require",
            "0.05",
            "--tolerance",
            "1e-2",
        ])
        .args(["--json-file", json.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(j["value"].as_f64().unwrap() <= 0.05);
    assert!(j["section_m"][0].as_f64().unwrap() > 0.002);
    // Unreachable: exit 1 with the reason.
    let out = flexrobot()
        .args(["size", rig().to_str().unwrap(), "--bounds", "0.5:0.6"])
        .args([
            "--prescribe",
            "motor=cycloidal:0.3,1",
            "--t-end",
            "1",
            "--gravity",
            "off",
        ])
        .args(["--metric", "peak_error", "--require", "1e-6"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no section"));
}

#[test]
fn bad_input_exits_2_with_the_place() {
    let cases: [(&[&str], &str); 7] = [
        (
            &["--param", "thicknes=0.001:0.002"],
            "did you mean `thickness`",
        ),
        (&["--param", "zeta_L@clmp=0:0.1"], "clamp"),
        (&["--param", "width=0.05:0.01"], "FROM must not exceed TO"),
        (
            &["--param", "zeta_L=0:0.1", "--metric", "peak_eror"],
            "peak_error",
        ),
        (
            &["--param", "zeta_L=0:0.1", "--prescribe", "motr=step:1"],
            "motor",
        ),
        // A study option is named by the option that sets it.
        (
            &["--param", "zeta_L=0:0.1", "--residual-from", "3"],
            "--residual-from 3: must lie in [0, t_end]",
        ),
        (
            &["--param", "zeta_L=0:0.1", "--samples", "0"],
            "--samples 0:",
        ),
    ];
    for (args, expect) in cases {
        let mut cmd = flexrobot();
        cmd.args(["sweep", rig().to_str().unwrap(), "--t-end", "1", "-q"])
            .args(args);
        if !args.contains(&"--metric") {
            cmd.args(["--metric", "peak_error"]);
        }
        if !args.contains(&"--prescribe") {
            cmd.args(["--prescribe", "motor=cycloidal:0.3,1"]);
        }
        let out = cmd.output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(expect), "{args:?}: {err}");
    }
}

/// One spelling per thing: `--prescribe` (as in `simulate`), `--json` a flag printing JSON on standard
/// output, `--json-file FILE` for the file; the old `--maneuver` and `--json FILE` are refused.
#[test]
fn study_options_are_spelled_as_elsewhere() {
    let study = |args: &[&str]| {
        flexrobot()
            .args(["sweep", rig().to_str().unwrap(), "--param", "zeta_L=0:0.1"])
            .args(["--grid", "2", "--t-end", "0.2", "--metric", "f1", "-q"])
            .args(args)
            .output()
            .unwrap()
    };
    let out = study(&["--maneuver", "motor=cycloidal:0.3,1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--maneuver"));
    let out = study(&["--prescribe", "motor=cycloidal:0.3,1", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["samples"].as_array().unwrap().len(), 2);
    assert_eq!(j["metrics"][0]["name"], "f1");
    let file = tmp("spelled.json");
    let out = study(&[
        "--prescribe",
        "motor=cycloidal:0.3,1",
        "--json",
        file.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "--json takes no value");
}

/// `--param q:JOINT` sweeps the start angle of the rig's motor. With gravity off, a turn about the
/// vertical motor axis is a symmetry of the rig, so a world-axis error metric is the same at every start
/// angle (to the integrator's tolerance: the joint angle is a state, so the step sequence differs).
#[test]
fn sweep_varies_a_joint_start_angle() {
    let csv = tmp("q.csv");
    let out = flexrobot()
        .args(["sweep", rig().to_str().unwrap()])
        .args(["--param", "q:motor=0:1.5", "--grid", "2"])
        .args(["--prescribe", "motor=cycloidal:0.3,1", "--t-end", "1.2"])
        .args(["--gravity", "off", "--metric", "peak_error", "-q"])
        .args(["--out", csv.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 3, "{text}");
    assert!(
        lines[0].starts_with("q:motor (rad),peak_error (m)"),
        "{text}"
    );
    let row = |i: usize| -> Vec<f64> {
        lines[i]
            .split(',')
            .take(2)
            .map(|c| c.parse().unwrap())
            .collect()
    };
    let (a, b) = (row(1), row(2));
    assert_eq!((a[0], b[0]), (0.0, 1.5));
    assert!(a[1] > 1e-4, "{text}");
    assert!((a[1] - b[1]).abs() < 1e-6 * a[1], "{text}");

    let bad = flexrobot()
        .args(["sweep", rig().to_str().unwrap()])
        .args(["--param", "q:motr=0:1", "--grid", "2"])
        .args(["--prescribe", "motor=cycloidal:0.3,1", "--t-end", "1"])
        .args(["--metric", "peak_error", "-q"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(
        stderr.contains("q:motr") && stderr.contains("`motor`"),
        "{stderr}"
    );
}
