//! Every CLI command on every shipped robot: check, info, dynamics, simulate, linearize, modes,
//! equations, codegen and sweep exit 0 with output files present, parseable and consistent with the
//! library's model (dimensions, names), plots non-empty PNGs. (`paper` is the rig's own study:
//! tests/paper.rs.)

use assert_cmd::Command;
use flexrobot::chain::{self, ChainModel};
use std::path::{Path, PathBuf};
use testkit::robots::robot_files;

fn tmp(robot: &Path, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "flexrobot-cli-robots-{}-{}",
        std::process::id(),
        robot.file_stem().unwrap().to_string_lossy()
    ));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn ok(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_flexrobot"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: exit {:?}\n{}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn png(path: &Path) {
    let bytes = std::fs::read(path).unwrap();
    assert!(
        bytes.len() > 1000 && bytes.starts_with(b"\x89PNG"),
        "{path:?}"
    );
}

#[test]
fn every_command_runs_on_every_shipped_robot() {
    for file in robot_files() {
        let f = file.to_str().unwrap();
        let robot = chain::from_file(&file).unwrap();
        let model = ChainModel::new(&robot, [0.0, 0.0, -9.81]).unwrap();
        let nq = model.nq();
        let joint = robot
            .joints()
            .iter()
            .find(|j| j.kind.is_actuated())
            .map(|j| j.name.clone())
            .unwrap();

        ok(&["check", f]);

        let info: serde_json::Value = serde_json::from_str(&ok(&["info", f, "--json"])).unwrap();
        assert_eq!(info["coordinates"].as_array().unwrap().len(), nq, "{f}");

        let dy: serde_json::Value = serde_json::from_str(&ok(&["dynamics", f, "--json"])).unwrap();
        let m = dy["mass_matrix"].as_array().unwrap();
        assert_eq!(m.len(), nq);
        assert!(m.iter().all(|r| r.as_array().unwrap().len() == nq));
        assert_eq!(dy["bias"].as_array().unwrap().len(), nq);

        // A short, gentle move of the first moving joint.
        let (csv, plot) = (tmp(&file, "run.csv"), tmp(&file, "run.png"));
        let drive = format!("{joint}=cycloidal:0.05,0.05");
        ok(&[
            "simulate",
            f,
            "--t-end",
            "0.05",
            "--prescribe",
            &drive,
            "--gravity",
            "off",
            "--dt-out",
            "0.005",
            "--out",
            csv.to_str().unwrap(),
            "--plot",
            plot.to_str().unwrap(),
            "-q",
        ]);
        let text = std::fs::read_to_string(&csv).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(header[0], "t");
        assert!(
            header.contains(&format!("q:{joint}").as_str()),
            "{header:?}"
        );
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|c| c.parse::<f64>().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), 11, "{f}");
        assert!(
            rows.iter()
                .all(|r| r.len() == header.len() && r.iter().all(|v| v.is_finite()))
        );
        png(&plot);

        // Linearization about rest (default inputs: each joint's motor voltage or torque): A is 2nq (+ motor
        // currents) square, B has one column per input.
        let lin: serde_json::Value =
            serde_json::from_str(&ok(&["linearize", f, "--json", "--gravity", "off"])).unwrap();
        let a = lin["A"].as_array().unwrap();
        let nx = lin["states"].as_array().unwrap().len();
        assert!(nx >= 2 * nq && a.len() == nx, "{f}");
        assert_eq!(lin["B"].as_array().unwrap().len(), nx);
        // Modes with every joint held, then with the first joint free.
        let held: serde_json::Value = serde_json::from_str(&ok(&["modes", f, "--json"])).unwrap();
        let free: serde_json::Value =
            serde_json::from_str(&ok(&["modes", f, "--free", &joint, "--json"])).unwrap();
        let flexible = model
            .bodies()
            .iter()
            .filter(|b| b.flexible.is_some())
            .count();
        assert_eq!(
            held["modes"].as_array().unwrap().is_empty(),
            flexible == 0,
            "{f}"
        );
        assert!(free["modes"].as_array().unwrap().len() > held["modes"].as_array().unwrap().len());
        // Symbolic equations and generated C.
        let eq = ok(&["equations", f]);
        assert!(eq.lines().count() >= nq, "{f}");
        let generated = tmp(&file, "gen");
        let _ = std::fs::remove_dir_all(&generated);
        ok(&[
            "codegen",
            f,
            "--lang",
            "c",
            "--out",
            generated.to_str().unwrap(),
            "-q",
        ]);
        let sources = std::fs::read_dir(&generated).unwrap().count();
        assert!(sources >= 2, "{f}: {sources} files");

        // A two-sample tilt tolerance of the same joint: every robot has one.
        let (scsv, splot) = (tmp(&file, "sweep.csv"), tmp(&file, "sweep.png"));
        let param = format!("zeta_A@{joint}=0:0.05");
        let out = ok(&[
            "sweep",
            f,
            "--param",
            &param,
            "--grid",
            "2",
            "--prescribe",
            &drive,
            "--t-end",
            "0.05",
            "--metric",
            "peak_error",
            "--out",
            scsv.to_str().unwrap(),
            "--plot",
            splot.to_str().unwrap(),
            "-q",
        ]);
        assert!(out.contains("worst peak_error"), "{out}");
        assert_eq!(std::fs::read_to_string(&scsv).unwrap().lines().count(), 3);
        png(&splot);
    }
}

/// `flexrobot modes --sweep-spin` (the Campbell diagram) writes a CSV with one row per speed and a plot.
#[test]
fn campbell_diagram_from_the_command_line() {
    let file = testkit::robots::robot_path("rotating_beam.urdf");
    let (csv, plot) = (tmp(&file, "campbell.csv"), tmp(&file, "campbell.png"));
    let out = ok(&[
        "modes",
        file.to_str().unwrap(),
        "--sweep-spin",
        "hub_joint=0:6:1.5",
        "--gravity",
        "off",
        "--out",
        csv.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert!(out.contains("Campbell diagram"), "{out}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 5);
    assert!(rows.iter().all(|r| r.len() == 9));
    assert_eq!(rows[4][0], 6.0);
    png(&plot);
    // A bad range is bad input.
    let bad = Command::new(env!("CARGO_BIN_EXE_flexrobot"))
        .args([
            "modes",
            file.to_str().unwrap(),
            "--sweep-spin",
            "hub_joint=5:1:1",
        ])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    // So is a range with more speeds than the cap, even one whose count overflows an integer (a tiny
    // step or a huge range): a typed error, not an arithmetic panic (exit 101).
    for range in [
        "hub_joint=0:1:1e-300",
        "hub_joint=0:1e300:1",
        "hub_joint=0:1:1e-4",
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_flexrobot"))
            .args(["modes", file.to_str().unwrap(), "--sweep-spin", range])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{range}: {err}");
        assert!(err.contains("at most 10000"), "{range}: {err}");
    }
}
