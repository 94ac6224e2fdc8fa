//! `flexrobot info`: the coordinates and the beam frequencies, as text and as JSON.

mod cli_support;

use cli_support::*;
use flexrobot::flexlink::Plane;
use testkit::robots::robot_files;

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
        let path = testkit::robots::robot_path(file);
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
