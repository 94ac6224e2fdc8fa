//! `flexrobot info` and `flexrobot check` on the beam bases (docs/urdf-extension.md, `basis` and
//! `corrections`): the captured static tip compliance, the highest basis frequency and the truncation
//! warning.

use std::path::Path;
use std::process::Command;

fn flexrobot(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_flexrobot"))
        .args(args)
        .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")))
        .output()
        .unwrap()
}

#[test]
fn info_reports_the_captured_tip_compliance_and_the_highest_frequency() {
    // Reference: the Rayleigh-Ritz fraction φ(L)ᵀK⁻¹φ(L)/(L³/3EI) of the clamped-free modes, by the closed
    // form Σ_j 3·φ_j(L)²/(λ_j⁴·L⁻³·μ/ρA) = Σ_j 12/λ_j⁴ for φ_j(L) = ±1 and μ = ρAL/4 (docs/model.md §3.4):
    // 2 modes 12(1/1.875104⁴ + 1/4.694091⁴) = 0.99513; the moment fraction Σ 4φ'(L)²L/… is below 0.95.
    // With the tip corrections both are 1 (docs/model.md §3.8). The paper rigs keep 2 bare modes.
    let out = flexrobot(&["info", "robots/paper_rig_roll0.urdf", "--json"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let beam = v["links"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["name"] == "beam")
        .unwrap()["beam"]
        .clone();
    assert_eq!(beam["basis"], "clamped-free");
    assert_eq!(beam["corrections"], "none");
    let w = &beam["truncation_w"];
    let expect = 12.0 * (1.875104068711961f64.powi(-4) + 4.694091132974175f64.powi(-4));
    let got = w["tip_force_captured"].as_f64().unwrap();
    assert!((got - expect).abs() < 1e-9, "{got} vs {expect}");
    assert!(w["tip_moment_captured"].as_f64().unwrap() < 0.95);
    // The highest basis frequency is the second clamped-free mode's, as listed in frequencies_w_hz.
    let f2 = beam["frequencies_w_hz"][1].as_f64().unwrap();
    assert!((w["highest_frequency_hz"].as_f64().unwrap() - f2).abs() < 1e-9 * f2);
    assert_eq!(w["shapes"], 2);

    // The elbow-roll arm's beams have no `basis` and take the default one, loaded by the housings and the
    // outboard arm at their tips: 2 shapes per plane that capture all but < 2 % of the tip compliance, and
    // whose highest frequency lies below the bare beam's second mode.
    let text = std::fs::read_to_string("robots/elbow_roll_arm.urdf").unwrap();
    assert!(
        !text.contains("basis="),
        "the shipped elbow-roll arm pins a basis"
    );
    let default = Path::new("robots/elbow_roll_arm.urdf");
    let out = flexrobot(&["info", default.to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for l in v["links"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|l| !l["beam"].is_null())
    {
        let b = &l["beam"];
        assert_eq!(b["basis"], "clamped-tip-mass");
        assert_eq!(b["corrections"], "none");
        assert!(!b["tip_joints"].as_array().unwrap().is_empty());
        for (plane, bare) in [
            ("truncation_w", "frequencies_w_hz"),
            ("truncation_v", "frequencies_v_hz"),
        ] {
            let t = &b[plane];
            assert_eq!(t["shapes"], 2);
            for k in ["tip_force_captured", "tip_moment_captured"] {
                let c = t[k].as_f64().unwrap();
                assert!(
                    c > 0.98 && c <= 1.0 + 1e-12,
                    "{} {plane} {k} {c}",
                    l["name"]
                );
            }
            assert!(t["highest_frequency_hz"].as_f64().unwrap() < b[bare][1].as_f64().unwrap());
        }
    }
    let text = flexrobot(&["info", default.to_str().unwrap()]);
    let s = String::from_utf8(text.stdout).unwrap();
    assert!(
        s.contains("basis clamped-tip-mass, corrections none"),
        "{s}"
    );
}

#[test]
fn check_warns_when_a_loaded_tip_is_truncated() {
    // The two-link arm keeps 2 modes loaded by its tip bodies: on link 1 (which carries the elbow, link 2
    // and the payload) they capture 99.96 % of the tip-moment compliance, on link 2 (a 0.2 kg payload of
    // small rotary inertia) 88.7 % (docs/model.md §3.8), so `check` warns on stderr for link 2 alone and
    // still succeeds; the paper rig, whose tip carries nothing, passes silently.
    let out = flexrobot(&["check", "robots/two_link_arm.urdf"]);
    assert!(out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("warning: link `link2`, plane w") && !err.contains("link `link1`"),
        "{err}"
    );
    for quiet in [
        "robots/paper_rig_roll15.urdf",
        "robots/paper_rig_roll0.urdf",
    ] {
        let out = flexrobot(&["check", quiet]);
        assert!(out.status.success());
        assert!(
            out.stderr.is_empty(),
            "{quiet}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn bad_corrections_name_the_attribute_and_line() {
    let dir = std::env::temp_dir().join(format!("flexrobot-cli-bases-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.urdf");
    let text = std::fs::read_to_string("robots/paper_rig_roll0.urdf")
        .unwrap()
        .replace(r#"corrections="none""#, r#"corrections="tips""#);
    // The line of the <flex:beam> element that carries the attribute.
    let line = 1 + text[..text.find(r#"corrections="tips""#).unwrap()]
        .rfind("<flex:beam")
        .map(|at| text[..at].matches('\n').count())
        .unwrap();
    std::fs::write(&path, text).unwrap();
    let out = flexrobot(&["check", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("corrections")
            && err.contains("tips")
            && err.contains(&format!("line {line}:")),
        "line {line}: {err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
