//! The `flexrobot` command line: `check` exits 0 on every shipped robot and 2 (never 101) with the place on
//! stderr for a broken one; `info` prints the coordinates and the beam frequencies, as text and as JSON.

use assert_cmd::Command;
use flexrobot::flexlink::{FlexibleLink, LinkParams, Plane};
use std::f64::consts::TAU;
use std::path::{Path, PathBuf};
use std::process::Output;

const RIG_COORDINATES: [&str; 5] = ["motor", "beam.w1", "beam.w2", "beam.v1", "beam.v2"];

fn robots_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("robots")
}

fn robot_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(robots_dir())
        .expect("robots/ exists")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "urdf"))
        .collect();
    files.sort();
    files
}

fn rig() -> PathBuf {
    robots_dir().join("paper_rig_roll15.urdf")
}

fn flexrobot() -> Command {
    Command::new(env!("CARGO_BIN_EXE_flexrobot"))
}

fn run(args: &[&std::ffi::OsStr]) -> Output {
    flexrobot().args(args).output().expect("the binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A robot file in the temp directory, removed on drop.
struct TempRobot(PathBuf);

impl TempRobot {
    fn new(tag: &str, contents: &str) -> Self {
        let path = std::env::temp_dir().join(format!(
            "flexrobot-cli-test-{}-{tag}.urdf",
            std::process::id()
        ));
        std::fs::write(&path, contents).unwrap();
        Self(path)
    }
}

impl Drop for TempRobot {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// The rig with `old` (which must occur exactly once) replaced by `new`.
fn broken_rig(old: &str, new: &str) -> String {
    let t = std::fs::read_to_string(rig()).unwrap();
    assert_eq!(
        t.matches(old).count(),
        1,
        "`{old}` must occur once in the rig"
    );
    t.replacen(old, new, 1)
}

/// The data rows of a CSV file written by the CLI (the header skipped), as numbers.
fn csv_rows(path: &std::path::Path) -> Vec<Vec<f64>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|f| f.parse::<f64>().expect(f)).collect())
        .collect()
}

fn line_of(text: &str, needle: &str) -> usize {
    1 + text[..text.find(needle).unwrap()].matches('\n').count()
}

/// The rig's beam frequencies (Hz) from flexlink's own paper rig.
fn reference_hz(plane: Plane) -> Vec<f64> {
    FlexibleLink::new(LinkParams::paper_rig())
        .unwrap()
        .basis_frequencies(plane)
        .iter()
        .map(|w| w / TAU)
        .collect()
}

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
        assert!(out.stderr.is_empty(), "{}", text(&out.stderr));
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
fn info_prints_coordinates_and_frequencies() {
    let out = run(&["info".as_ref(), rig().as_os_str()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(stdout.starts_with("robot `paper_rig_roll15`"), "{stdout}");
    // Coordinates in the documented order, one per line, numbered.
    let listed: Vec<&str> = stdout
        .lines()
        .skip_while(|l| !l.starts_with("coordinates:"))
        .skip(1)
        .take_while(|l| !l.trim().is_empty())
        .map(|l| l.split_whitespace().nth(1).unwrap())
        .collect();
    assert_eq!(listed, RIG_COORDINATES, "{stdout}");
    // Frequencies as printed ({:.4}) equal flexlink's, and are the docs/model.md §5.2 values.
    for (plane, label, notes) in [
        (Plane::W, "w (along y", [1.142, 7.159]),
        (Plane::V, "v (along z", [22.85, 143.2]),
    ] {
        let line = stdout
            .lines()
            .find(|l| l.trim_start().starts_with(label))
            .unwrap_or_else(|| panic!("no {label} line: {stdout}"));
        let list = &line[line.find('[').unwrap() + 1..line.find(']').unwrap()];
        let shown: Vec<f64> = list.split(", ").map(|f| f.parse().unwrap()).collect();
        let want = reference_hz(plane);
        assert_eq!(shown.len(), want.len(), "{line}");
        for ((s, w), n) in shown.iter().zip(&want).zip(notes) {
            assert_eq!(format!("{s:.4}"), format!("{w:.4}"), "{line}");
            assert!(
                (s - n).abs() <= 5e-4 * n,
                "{s} Hz vs docs/model.md §5.2 {n} Hz"
            );
        }
    }
    assert!(stdout.contains("flexible link `beam`"));
    assert!(stdout.contains("sensors: "));
}

#[test]
fn info_json_parses_and_its_frequencies_equal_flexlinks() {
    for file in ["paper_rig_roll0.urdf", "paper_rig_roll15.urdf"] {
        let path = robots_dir().join(file);
        let out = run(&["info".as_ref(), path.as_os_str(), "--json".as_ref()]);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
        assert_eq!(v["name"], file.trim_end_matches(".urdf"));
        let coords: Vec<&str> = v["coordinates"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c["name"].as_str().unwrap())
            .collect();
        assert_eq!(coords, RIG_COORDINATES);
        assert_eq!(v["coordinates"][0]["kind"], "joint");
        assert_eq!(v["coordinates"][1]["kind"], "modal");
        let beam = v["links"]
            .as_array()
            .unwrap()
            .iter()
            .find(|l| l["name"] == "beam")
            .expect("link beam");
        assert_eq!(beam["beam"]["length"], 1.2);
        for (key, plane) in [
            ("frequencies_w_hz", Plane::W),
            ("frequencies_v_hz", Plane::V),
        ] {
            let got: Vec<f64> = beam["beam"][key]
                .as_array()
                .unwrap()
                .iter()
                .map(|f| f.as_f64().unwrap())
                .collect();
            let want = reference_hz(plane);
            assert_eq!(got.len(), want.len(), "{key}");
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).abs() <= 1e-12 * w, "{file} {key}: {g} vs {w}");
            }
        }
        let sensors: Vec<&str> = v["sensors"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s.as_str().unwrap())
            .collect();
        for s in ["sg_w1", "sg_w2", "sg_v1", "sg_v2", "pot", "tacho"] {
            assert!(sensors.contains(&s), "{s} in {sensors:?}");
        }
    }
}

#[test]
fn info_json_works_for_every_robot() {
    for path in robot_files() {
        let out = run(&["info".as_ref(), path.as_os_str(), "--json".as_ref()]);
        assert_eq!(out.status.code(), Some(0), "{}", path.display());
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
        assert!(v["coordinates"].as_array().is_some_and(|c| !c.is_empty()));
        assert!(
            v["total_mass"]
                .as_f64()
                .is_some_and(|m| m.is_finite() && m > 0.0)
        );
    }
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

/// A temporary directory, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        let path = std::env::temp_dir().join(format!("flexrobot-cli-{}-{tag}", std::process::id()));
        std::fs::create_dir_all(&path).unwrap();
        Self(path)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

const RIG_CSV_HEADER: &str = "t,q:motor,qd:motor,tip_w:beam,tip_v:beam,beam.w1,beam.w2,beam.v1,beam.v2,ee_x,ee_y,ee_z,tau:motor";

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
        assert_eq!(r.len(), 13);
        assert!(r.iter().all(|v| v.is_finite()));
        let tau = (r[0] / 0.4).min(1.0);
        let want = tau - (std::f64::consts::TAU * tau).sin() / std::f64::consts::TAU;
        assert!((r[1] - want).abs() < 1e-12, "q:motor at t = {}", r[0]);
    }
    assert_eq!(rows[50][0], 0.5);
    // The beam deflects during the manoeuvre and the motor needs a torque.
    assert!(rows.iter().any(|r| r[3].abs() > 1e-3));
    assert!(rows.iter().any(|r| r[12].abs() > 0.1));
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
            "t_end",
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
