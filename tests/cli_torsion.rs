//! The twist through the command line (docs/urdf-extension.md, `modes_t`): the tip twist in `simulate`'s CSV,
//! the `twist:LINK` linearization output, twist modes named by link and field, `info`'s twist frequencies and
//! `--keep GJ` in the equations, on the shipped twisting arm and a small twisting rig.

mod cli_support;

use cli_support::{TempDir, TempRobot, flexrobot, text};

const ARM: &str = "elbow_roll_arm_twist.urdf";

fn arm() -> String {
    testkit::robots::robot_path(ARM)
        .to_string_lossy()
        .into_owned()
}

fn ok(args: &[&str]) -> String {
    let out = flexrobot().args(args).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
    text(&out.stdout)
}

#[test]
fn simulate_writes_the_tip_twist_of_each_twisting_link() {
    // The elbow roll's acceleration drives the forearm's twist through ρI_p ω̇₁∫χ and the wrist's rotary
    // inertia (docs/model.md §9.2, §9.6): a roll move must twist the forearm, and the column is its tip
    // twist χ(L)ᵀr, here the one twist coordinate times the loaded shape's constant χ(L).
    let dir = TempDir::new("twist-simulate");
    let csv = dir.0.join("run.csv");
    ok(&[
        "simulate",
        &arm(),
        "--t-end",
        "0.3",
        "--prescribe",
        "elbow_roll=cycloidal:1.0,0.2",
        "--gravity",
        "off",
        "--method",
        "rodas",
        "--dt-out",
        "0.01",
        "--out",
        csv.to_str().unwrap(),
        "-q",
    ]);
    let body = std::fs::read_to_string(&csv).unwrap();
    let mut lines = body.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
    };
    let (tip, coordinate) = (col("tip_t:forearm"), col("forearm.t1"));
    assert_eq!(col("tip_t:upper_arm"), col("tip_v:upper_arm") + 1);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    let peak = rows.iter().map(|r| r[tip].abs()).fold(0.0, f64::max);
    assert!(peak > 1e-7 && peak < 0.05, "peak forearm twist {peak} rad");
    let k = rows
        .iter()
        .max_by(|a, b| a[coordinate].abs().total_cmp(&b[coordinate].abs()))
        .map(|r| r[tip] / r[coordinate])
        .unwrap();
    assert!(k.abs() > 0.01 && k.abs() <= 1.0, "χ(L) = {k}");
    for r in &rows {
        assert!(
            (r[tip] - k * r[coordinate]).abs() <= 1e-12 * peak.max(1.0),
            "{r:?}"
        );
    }
}

#[test]
fn linearize_outputs_the_tip_twist_and_refuses_it_on_a_link_that_does_not_twist() {
    let out = ok(&[
        "linearize",
        &arm(),
        "--outputs",
        "twist:forearm,twist:upper_arm",
        "--gravity",
        "off",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(
        v["outputs"],
        serde_json::json!(["twist:forearm", "twist:upper_arm"])
    );
    // C reads the twist coordinate alone, with its shape's tip value χ(L).
    let states: Vec<&str> = v["states"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    let t1 = states.iter().position(|s| *s == "q:forearm.t1").unwrap();
    let c = v["C"][0].as_array().unwrap();
    for (i, x) in c.iter().enumerate() {
        let x = x.as_f64().unwrap();
        assert_eq!(x != 0.0, i == t1, "C[0][{i}] = {x}");
    }
    let plain = testkit::robots::robot_path("elbow_roll_arm.urdf");
    let out = flexrobot()
        .args([
            "linearize",
            plain.to_str().unwrap(),
            "--outputs",
            "twist:forearm",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let msg = text(&out.stderr);
    assert!(
        msg.contains("forearm") && msg.contains("does not twist"),
        "{msg}"
    );
}

#[test]
fn modes_and_info_name_the_twist() {
    let v: serde_json::Value =
        serde_json::from_str(&ok(&["modes", &arm(), "--gravity", "off", "--json"])).unwrap();
    let twist_modes: Vec<&serde_json::Value> = v["modes"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| m["energy"][0]["plane"] == "t")
        .collect();
    assert_eq!(twist_modes.len(), 2, "one twist mode per tube: {v}");
    assert!(twist_modes.iter().all(|m| {
        m["energy"][0]["group"]
            .as_str()
            .unwrap()
            .ends_with("twist (about x)")
    }));
    let info = ok(&["info", &arm()]);
    assert!(
        info.contains("forearm.t1") && info.contains("twist (rad)"),
        "{info}"
    );
    assert!(info.contains("t (twist, GJ):"), "{info}");
}

/// A hub and a twisting aluminium strip.
const TWIST_RIG: &str = r#"<robot name="twist_rig" xmlns:flex="urn:flexrobot:urdf:1">
  <link name="base"/>
  <link name="hub"><inertial><mass value="0.8"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.04"/></inertial></link>
  <link name="beam">
    <flex:beam length="0.9" modes="1" modes_t="1" basis="clamped-free">
      <flex:material youngs_modulus="70e9" density="2700" shear_modulus="26e9"/>
      <flex:rectangle along_y="0.004" along_z="0.030"/>
      <flex:damping w="0.01" v="0.01" t="0.02"/>
    </flex:beam>
  </link>
  <joint name="motor" type="continuous"><parent link="base"/><child link="hub"/><axis xyz="0 0 1"/></joint>
  <joint name="clamp" type="fixed"><parent link="hub"/><child link="beam"/><origin xyz="0.05 0 0" rpy="0.3 0 0"/></joint>
</robot>"#;

#[test]
fn equations_keep_the_torsional_stiffness_as_a_symbol() {
    // Reference: the twist's stiffness is K_t = GJ∫χ'χ'ᵀ and its damping 2ζωμ_t with ω ∝ √GJ
    // (docs/model.md §9.3), so GJ appears linearly and as √GJ, and nowhere else.
    let rig = TempRobot::new("twist-rig", TWIST_RIG);
    let s = ok(&["equations", rig.0.to_str().unwrap(), "--keep", "GJ"]);
    assert!(s.contains("kept parameters: GJ"), "{s}");
    assert!(s.contains("GJ"), "{s}");
    let out = flexrobot()
        .args([
            "equations",
            testkit::robots::robot_path("paper_rig_roll15.urdf")
                .to_str()
                .unwrap(),
            "--keep",
            "GJ",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "no link of the rig twists");
}
