//! Operating points of `modes` and `linearize` (`--q`, `--at`, `--from-equilibrium`), the report of the
//! distance from equilibrium, `sweep --from-equilibrium`, and how `modes` shows its non-oscillating modes.

mod cli_support;

use cli_support::*;
use std::process::Output;

fn ok_json(out: &Output) -> serde_json::Value {
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

fn run_str(args: &[&str]) -> Output {
    flexrobot().args(args).output().expect("the binary runs")
}

/// A uniform beam (EI = ρA = L = 1, one clamped-free mode per plane) on a joint `pitch` about y.
fn pitched_beam() -> String {
    testkit::fixtures::unit_beam_on_hub("pitched_beam", "pitch", "0 1 0", 1.0, 1)
}

/// ω² (rad²/s²) of the w-plane mode in a `modes --json` report.
fn w_omega_sq(v: &serde_json::Value) -> f64 {
    let m = v["modes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["dominant"]["plane"] == "w")
        .unwrap();
    (m["frequency_hz"].as_f64().unwrap() * std::f64::consts::TAU).powi(2)
}

#[test]
fn modes_at_a_pose_given_by_q_or_at_take_the_pose_s_gravity_stiffness() {
    // Reference (Rayleigh-Ritz with the exact clamped-free mode, as chain/tests/modes_pose.rs): pitched by
    // θ about y, the beam carries the axial weight ρA g sin θ (L − x), and its w-plane mode has
    // ω² = β⁴ + g sin θ ∫(1 − x) φ'² / ∫ φ² = 12.3624 + 1.570878 g sin θ (EI = ρA = L = 1; the ratio by
    // composite Simpson on 4000 intervals).
    let robot = TempRobot::new("pitched-beam", &pitched_beam());
    let dir = TempDir::new("poses-at");
    let at = dir.0.join("pose.json");
    std::fs::write(&at, r#"{"q": {"pitch": 1.2}}"#).unwrap();
    let path = robot.0.to_str().unwrap();
    let by_q = ok_json(&run_str(&["modes", path, "--q", "1.2,0,0", "--json"]));
    let by_at = ok_json(&run_str(&[
        "modes",
        path,
        "--at",
        at.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(by_q["modes"], by_at["modes"]);
    let beta4 = 1.875_104_068_711_961_f64.powi(4);
    let want = beta4 + 1.570_878_189_994_265 * 9.81 * 1.2_f64.sin();
    let got = w_omega_sq(&by_q);
    assert!(
        (got - want).abs() <= 1e-6 * want,
        "ω² = {got}, closed form {want}"
    );
    let rest = ok_json(&run_str(&["modes", path, "--json"]));
    assert!((w_omega_sq(&rest) - beta4).abs() <= 1e-6 * beta4);
    // The rest pose with gravity is no equilibrium (the beam's weight is transverse at θ = 0), and the
    // report says so; the text report prints the same line as `linearize`.
    assert_eq!(rest["equilibrium"]["is_equilibrium"], false);
    let out = run_str(&["modes", path]);
    assert_eq!(out.status.code(), Some(0));
    assert!(text(&out.stdout).contains("max |f(x0, u0)| = "));
    assert!(text(&out.stderr).contains("warning: the operating point is not an equilibrium"));
}

#[test]
fn from_equilibrium_linearizes_at_the_static_sag_and_reports_an_equilibrium() {
    // Reference: chain::static_equilibrium (Newton on h_η(q, 0) = 0, docs/model.md §6); at that point every
    // state derivative vanishes to round-off, while at the undeflected rest the beam's weight gives modal
    // accelerations of the order of g.
    let rig = testkit::robots::robot_path("paper_rig_roll0.urdf");
    let path = rig.to_str().unwrap();
    let plain = run_str(&["linearize", path, "--json"]);
    assert!(
        text(&plain.stderr).contains("not an equilibrium"),
        "{}",
        text(&plain.stderr)
    );
    let plain = ok_json(&plain);
    assert_eq!(plain["equilibrium"]["is_equilibrium"], false);
    assert!(plain["equilibrium"]["max_abs_xdot"].as_f64().unwrap() > 0.1);
    assert!(
        plain["equilibrium"]["state"]
            .as_str()
            .unwrap()
            .starts_with("qd:beam.v")
    );
    let settled = run_str(&["linearize", path, "--from-equilibrium", "--json"]);
    assert!(
        !text(&settled.stderr).contains("warning"),
        "{}",
        text(&settled.stderr)
    );
    let settled = ok_json(&settled);
    assert_eq!(settled["equilibrium"]["is_equilibrium"], true);
    assert!(settled["equilibrium"]["max_abs_xdot"].as_f64().unwrap() < 1e-9);
    let robot = flexrobot::chain::from_file(&rig).unwrap();
    let model = flexrobot::chain::ChainModel::new(&robot, [0.0, 0.0, -9.81]).unwrap();
    let eq = flexrobot::chain::static_equilibrium(
        &model,
        &vec![0.0; model.nq()],
        &flexrobot::chain::EquilibriumOptions::default(),
    )
    .unwrap();
    let states = settled["states"].as_array().unwrap();
    let x0 = settled["x0"].as_array().unwrap();
    for (c, name) in model.coordinate_names().iter().enumerate() {
        if let Some(i) = states.iter().position(|s| *s == format!("q:{name}")) {
            assert_eq!(x0[i].as_f64().unwrap(), eq.q[c], "{name}");
        }
    }
    let modes = ok_json(&run_str(&["modes", path, "--from-equilibrium", "--json"]));
    assert_eq!(modes["equilibrium"]["is_equilibrium"], true);
    // Without gravity a moving point is no equilibrium either, but no static deflection would help.
    let moving = run_str(&[
        "linearize",
        path,
        "--qd",
        "2,0,0,0,0",
        "--gravity",
        "off",
        "--json",
    ]);
    let warning = text(&moving.stderr);
    assert!(warning.contains("not an equilibrium"), "{warning}");
    assert!(!warning.contains("--from-equilibrium"), "{warning}");
    assert_eq!(ok_json(&moving)["equilibrium"]["is_equilibrium"], false);
}

#[test]
fn modes_free_shows_the_overdamped_motor_mode_as_a_decay_and_no_negative_share() {
    // The rig's free hub with its DC motor: the back-EMF damping gives a real eigenvalue λ < 0 (a decay
    // with time constant −1/λ), which is not a vibration of 0.00896 Hz with ζ = 1.
    let rig = testkit::robots::robot_path("paper_rig_roll0.urdf");
    let path = rig.to_str().unwrap();
    let v = ok_json(&run_str(&["modes", path, "--free", "motor", "--json"]));
    let modes = v["modes"].as_array().unwrap();
    let decay: Vec<&serde_json::Value> =
        modes.iter().filter(|m| m["kind"] == "overdamped").collect();
    assert_eq!(decay.len(), 1);
    let lambda = decay[0]["eigenvalue"][0].as_f64().unwrap();
    assert!(lambda < 0.0 && decay[0]["eigenvalue"][1].as_f64().unwrap() == 0.0);
    assert_eq!(modes[0]["kind"], "rigid_body");
    let out = run_str(&["modes", path, "--free", "motor"]);
    assert_eq!(out.status.code(), Some(0));
    let t = text(&out.stdout);
    let row = t.lines().find(|l| l.contains("overdamped")).unwrap();
    assert!(
        row.contains("1/s") && row.contains("time constant"),
        "{row}"
    );
    assert!(!row.contains("1.0000"), "{row}");
    let tau = -1.0 / lambda;
    assert!(row.contains(&format!("{tau:.5e}")), "{row}: τ = {tau}");
    assert!(!t.contains("-0.0 %") && !t.contains("-0 %"), "{t}");
}

#[test]
fn modes_names_the_eigenproblem_eigen_and_refuses_method() {
    let rig = testkit::robots::robot_path("paper_rig_roll0.urdf");
    let path = rig.to_str().unwrap();
    let v = ok_json(&run_str(&[
        "modes",
        path,
        "--eigen",
        "general",
        "--gravity",
        "off",
        "--json",
    ]));
    assert_eq!(v["method"], "general");
    let out = run_str(&["modes", path, "--eigen", "qr"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("--eigen `qr`"));
    let out = run_str(&["modes", path, "--method", "general"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn sweep_from_equilibrium_starts_each_run_at_rest_in_the_sagged_shape() {
    // Reference: a lightly damped structure released from its undeflected shape swings about the static
    // sag to 1 + exp(−πζ/√(1 − ζ²)) times it (ζ = 0.5 % for the rig's v plane: 1.984); started in the sag
    // it stays there, so its end-point error (against the rigid pose) is the sag itself, constant in time.
    let dir = TempDir::new("poses-sweep");
    let rig = testkit::robots::robot_path("paper_rig_roll0.urdf");
    let peak = |extra: &[&str]| {
        let json = dir.0.join(format!("s{}.json", extra.len()));
        let out = flexrobot()
            .args(["sweep", rig.to_str().unwrap(), "-q"])
            .args(["--param", "zeta_L=0:0", "--samples", "1"])
            .args(["--prescribe", "motor=const:0", "--t-end", "0.3"])
            .args(["--metric", "peak_error", "--metric", "residual_error"])
            .args(["--json-file", json.to_str().unwrap()])
            .args(extra)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        let m = v["samples"][0]["metrics"].as_array().unwrap().clone();
        (m[0].as_f64().unwrap(), m[1].as_f64().unwrap())
    };
    let (released, _) = peak(&[]);
    let (settled, settled_residual) = peak(&["--from-equilibrium"]);
    assert!(settled > 1e-4, "the rig sags by {settled} m");
    assert!(
        (settled - settled_residual).abs() <= 1e-6 * settled,
        "{settled} against {settled_residual}"
    );
    let ratio = released / settled;
    assert!((1.9..=2.05).contains(&ratio), "released/settled = {ratio}");
}

#[test]
fn a_bad_at_state_is_bad_input_naming_the_file_and_the_member() {
    // The messages of `flexrobot::run::operating_point_from_state`, after the file's path; a name the
    // model lacks is the linearization's own message.
    let robot = TempRobot::new("pitched-beam-at", &pitched_beam());
    let dir = TempDir::new("poses-bad-at");
    let path = robot.0.to_str().unwrap();
    for (state, message) in [
        (
            r#"{"q": {"pitch": 0.1}, "bogus": 1}"#,
            "unknown member `bogus` (expected q, qd, inputs, currents)",
        ),
        (r#"{"qd": [1]}"#, "`qd` must map names to numbers"),
        (
            r#"{"q": {"pitch": "x"}}"#,
            "`q.pitch` is not a finite number",
        ),
        (r#"[1]"#, "expected a JSON object"),
    ] {
        let at = dir.0.join("state.json");
        std::fs::write(&at, state).unwrap();
        for command in ["linearize", "modes"] {
            let out = run_str(&[command, path, "--at", at.to_str().unwrap()]);
            assert_eq!(out.status.code(), Some(2), "{command} {state}");
            let err = text(&out.stderr);
            assert!(
                err.contains(&format!("{}: {message}", at.display())),
                "{command} {state}: {err}"
            );
        }
    }
    let at = dir.0.join("names.json");
    std::fs::write(&at, r#"{"q": {"pich": 0.1}}"#).unwrap();
    let out = run_str(&["linearize", path, "--at", at.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("no coordinate `pich`"),
        "{}",
        text(&out.stderr)
    );
}
