//! Every CLI command on every shipped robot (issue 7): exit code 0, output files present, parseable and
//! consistent with the library's model (dimensions, names), plots non-empty PNGs.

use assert_cmd::Command;
use flexrobot::chain::{self, ChainModel};
use std::path::{Path, PathBuf};

fn robot_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "urdf"))
        .collect();
    files.sort();
    assert!(files.len() >= 5, "{files:?}");
    files
}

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
            .joints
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
            "--maneuver",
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
