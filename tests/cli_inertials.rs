//! `flexrobot check` on flexible links' standard `<inertial>`s (docs/urdf-extension.md, "The standard
//! `<inertial>` of a flexible link"): the warning for a link without one, the error for one lighter than its
//! beam, and `--fix-inertials`, which rewrites them in place by byte range.
//!
//! References: the shipped rig itself (its beam's `<inertial>` is the beam's rigid limit, so removing it
//! and fixing the file must give the file back byte for byte), and the clamp-body reading of an
//! `<inertial>` (docs/urdf-extension.md, "Migration"): the same rigid body as a child link on a fixed joint at
//! the beam link's origin, whose model the fixed file must reproduce to rounding.

mod cli_support;

use chain::{ChainModel, ChainWorkspace, from_str, mass_matrix};
use cli_support::*;

const BEAM_INERTIAL: &str = r#"    <inertial>
      <origin xyz="0.6 0 0" rpy="0 0 0"/>
      <mass value="0.25920000000000004"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.031104000000000007" iyz="0" izz="0.031104000000000007"/>
    </inertial>
"#;

/// A 0.1 kg block at the clamp, written as the clamp-body reading wrote it, with a comment inside.
const CLAMP_BODY: &str = r#"    <inertial>
      <!-- clamp block, 0.1 kg -->
      <origin xyz="0.01 0 0" rpy="0 0 0.3"/>
      <mass value="0.1"/>
      <inertia ixx="2e-5" ixy="1e-6" ixz="0" iyy="3e-5" iyz="0" izz="4e-5"/>
    </inertial>
"#;

fn shipped_rig() -> String {
    std::fs::read_to_string(rig()).unwrap()
}

#[test]
fn a_flexible_link_without_inertial_is_the_beam_alone_with_a_warning_and_fixing_restores_the_file()
{
    let shipped = shipped_rig();
    let bare = broken_rig(BEAM_INERTIAL, "");
    let file = TempRobot::new("bare-beam", &bare);
    let out = run(&["check".as_ref(), file.0.as_os_str()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stderr = text(&out.stderr);
    let line = line_of(&bare, "<link name=\"beam\">");
    assert!(
        stderr.contains(&format!(
            "warning: line {line}: flexible link `beam` has no <inertial>"
        )) && stderr.contains("massless"),
        "{stderr}"
    );
    // The beam alone: the same model as the shipped file.
    let (a, b) = (from_str(&bare).unwrap(), from_str(&shipped).unwrap());
    assert!(a.link("beam").unwrap().inertial.is_none());
    assert_eq!(a.mass(), b.mass());

    let out = run(&[
        "check".as_ref(),
        "--fix-inertials".as_ref(),
        file.0.as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let fixed = std::fs::read_to_string(&file.0).unwrap();
    assert_eq!(
        fixed, shipped,
        "the fix writes the shipped <inertial> back, byte for byte"
    );
    assert!(
        !text(&out.stderr).contains("warning: line"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn fixing_a_consistent_file_changes_no_byte() {
    for path in testkit::robots::robot_files() {
        let before = std::fs::read(&path).unwrap();
        let name = path.file_name().unwrap().to_str().unwrap().to_string();
        let file = TempRobot::new(
            &format!("consistent-{name}"),
            std::str::from_utf8(&before).unwrap(),
        );
        let out = run(&[
            "check".as_ref(),
            "--fix-inertials".as_ref(),
            file.0.as_os_str(),
        ]);
        assert_eq!(out.status.code(), Some(0), "{name}: {}", text(&out.stderr));
        assert_eq!(std::fs::read(&file.0).unwrap(), before, "{name}");
    }
}

#[test]
fn a_clamp_body_inertial_is_refused_and_fixing_keeps_its_body_and_comments() {
    let old = broken_rig(BEAM_INERTIAL, CLAMP_BODY);
    let file = TempRobot::new("clamp-body", &old);
    let out = run(&["check".as_ref(), file.0.as_os_str()]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    let line = line_of(&old, "<mass value=\"0.1\"/>");
    assert!(
        stderr.contains(&format!("line {line}: <inertial> in link `beam`")),
        "{stderr}"
    );
    assert!(stderr.contains("negative mass"), "{stderr}");
    assert!(stderr.contains("--fix-inertials"), "the hint: {stderr}");

    let out = run(&[
        "check".as_ref(),
        "--fix-inertials".as_ref(),
        file.0.as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let fixed = std::fs::read_to_string(&file.0).unwrap();
    assert!(fixed.contains("<!-- clamp block, 0.1 kg -->"), "{fixed}");
    // Everything outside the <inertial>'s attribute values is kept.
    let outside = |t: &str| {
        let (a, rest) = t.split_once("<link name=\"beam\">").unwrap();
        let (_, b) = rest.split_once("</inertial>").unwrap();
        format!("{a}{b}")
    };
    assert_eq!(outside(&fixed), outside(&old));
    // Fixing again changes nothing.
    let out = run(&[
        "check".as_ref(),
        "--fix-inertials".as_ref(),
        file.0.as_os_str(),
    ]);
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(std::fs::read_to_string(&file.0).unwrap(), fixed);

    // The clamp body as its own link on a fixed joint at the beam's origin: the same robot.
    let block = CLAMP_BODY.replace("    <inertial>", "<link name=\"block\"><inertial>");
    let block = block.replace("    </inertial>\n", "</inertial></link>");
    let separate = broken_rig(BEAM_INERTIAL, "").replace(
        "</robot>",
        &format!(
            "{block}<joint name=\"block_mount\" type=\"fixed\"><parent link=\"beam\"/>\
             <child link=\"block\"/><origin xyz=\"0 0 0\" rpy=\"0 0 0\"/></joint></robot>"
        ),
    );
    let g = [0.0, 0.0, -9.81];
    let m1 = ChainModel::new(&from_str(&fixed).unwrap(), g).unwrap();
    let m2 = ChainModel::new(&from_str(&separate).unwrap(), g).unwrap();
    assert_eq!(m1.coordinate_names(), m2.coordinate_names());
    let q = [0.3, 0.01, -0.02, 0.003, 0.004];
    let a = mass_matrix(&m1, &mut ChainWorkspace::new(&m1), &q).clone();
    let b = mass_matrix(&m2, &mut ChainWorkspace::new(&m2), &q).clone();
    let scale = b.amax();
    let worst = (&a - &b).amax() / scale;
    assert!(
        worst < 1e-14,
        "mass matrices differ by {worst:e} of their largest entry"
    );
}
