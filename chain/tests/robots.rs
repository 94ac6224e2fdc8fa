//! The robot files in `robots/`: every one loads; every extension value round-trips into the description
//! exactly as written; coordinates follow the documented order; the paper rig's beam has the frequencies
//! of docs/model.md §5 and of flexlink's own `LinkParams::paper_rig()`.

use chain::flexlink::{FlexibleLink, LinkParams, Plane};
use chain::{
    Actuator, CoordinateKind, Face, JointKind, RobotDescription, SectionSpec, Sensor, from_file,
};
use std::collections::HashMap;
use std::f64::consts::{PI, TAU};
use std::path::{Path, PathBuf};

const NS: &str = "urn:flexrobot:urdf:1";

/// The files the repository must ship.
const EXPECTED: &[&str] = &[
    "paper_rig_roll0.urdf",
    "paper_rig_roll15.urdf",
    "rotating_beam.urdf",
    "elbow_roll_arm.urdf",
    "two_link_arm.urdf",
    "two_link_arm_roll30.urdf",
    "ur5.urdf",
];

fn robots_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
}

/// Every `*.urdf` in `robots/`, sorted.
fn robot_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(robots_dir())
        .expect("robots/ exists")
        .map(|e| e.expect("readable directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "urdf"))
        .collect();
    files.sort();
    files
}

fn load(name: &str) -> RobotDescription {
    let path = robots_dir().join(name);
    from_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn coordinate_names(r: &RobotDescription) -> Vec<&str> {
    r.graph
        .coordinates()
        .iter()
        .map(|c| c.name.as_str())
        .collect()
}

#[track_caller]
fn assert_rel(a: f64, b: f64, tol: f64, what: &str) {
    assert!(
        (a - b).abs() <= tol * b.abs().max(f64::MIN_POSITIVE),
        "{what}: {a} vs {b} (relative tolerance {tol})"
    );
}

#[test]
fn every_robot_file_loads() {
    let files = robot_files();
    let names: Vec<String> = files
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    for expected in EXPECTED {
        assert!(
            names.iter().any(|n| n == expected),
            "robots/{expected} is missing (found {names:?})"
        );
    }
    for path in &files {
        let r = from_file(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(!r.links.is_empty(), "{}", path.display());
        assert!(!r.graph.coordinates().is_empty(), "{}", path.display());
    }
}

// ---------------------------------------------------------------------------------------------------------
// Round trip of every file, checked against the XML itself (read here with roxmltree, independently).
// ---------------------------------------------------------------------------------------------------------

fn flex_children<'a, 'i>(
    n: roxmltree::Node<'a, 'i>,
    name: &'a str,
) -> impl Iterator<Item = roxmltree::Node<'a, 'i>> {
    n.children().filter(move |c| {
        c.is_element() && c.tag_name().namespace() == Some(NS) && c.tag_name().name() == name
    })
}

fn flex_child<'a, 'i>(
    n: roxmltree::Node<'a, 'i>,
    name: &'a str,
) -> Option<roxmltree::Node<'a, 'i>> {
    flex_children(n, name).next()
}

fn std_child<'a, 'i>(n: roxmltree::Node<'a, 'i>, name: &str) -> Option<roxmltree::Node<'a, 'i>> {
    n.children().find(|c| {
        c.is_element() && c.tag_name().namespace().is_none() && c.tag_name().name() == name
    })
}

fn num(n: roxmltree::Node, attr: &str) -> Option<f64> {
    n.attribute(attr).map(|t| {
        t.trim()
            .parse()
            .unwrap_or_else(|_| panic!("{attr}=\"{t}\" is a number"))
    })
}

fn vec3(n: Option<roxmltree::Node>, attr: &str) -> [f64; 3] {
    n.and_then(|n| n.attribute(attr)).map_or([0.0; 3], |t| {
        let v: Vec<f64> = t.split_whitespace().map(|x| x.parse().unwrap()).collect();
        [v[0], v[1], v[2]]
    })
}

/// Checks one file's description against its XML; returns the coordinates the documented rule gives.
fn check_round_trip(path: &Path) {
    let text = std::fs::read_to_string(path).unwrap();
    let r = from_file(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let doc = roxmltree::Document::parse(&text).unwrap();
    let robot = doc.root_element();
    let file = path.file_name().unwrap().to_string_lossy();
    assert_eq!(
        r.name,
        robot.attribute("name").unwrap(),
        "{file}: robot name"
    );

    let links: Vec<roxmltree::Node> = robot
        .children()
        .filter(|n| {
            n.is_element() && n.tag_name().namespace().is_none() && n.tag_name().name() == "link"
        })
        .collect();
    let joints: Vec<roxmltree::Node> = robot
        .children()
        .filter(|n| {
            n.is_element() && n.tag_name().namespace().is_none() && n.tag_name().name() == "joint"
        })
        .collect();
    assert_eq!(r.links.len(), links.len(), "{file}: link count");
    assert_eq!(r.joints.len(), joints.len(), "{file}: joint count");

    let mut expected_sensors: Vec<(String, Sensor)> = Vec::new();
    let mut modes_of: HashMap<&str, (usize, usize)> = HashMap::new();
    for (ln, ld) in links.iter().zip(&r.links) {
        let name = ln.attribute("name").unwrap();
        assert_eq!(ld.name, name, "{file}: links in file order");
        let line = doc.text_pos_at(ln.range().start).row;
        assert_eq!(ld.line, line, "{file}: line of link `{name}`");

        // The rigid body.
        match std_child(*ln, "inertial") {
            None => assert!(ld.inertial.is_none(), "{file}: `{name}` has no inertial"),
            Some(i) => {
                let got = ld.inertial.expect("inertial read");
                let mass = std_child(i, "mass").unwrap();
                assert_eq!(
                    got.mass,
                    num(mass, "value").unwrap(),
                    "{file}: mass of `{name}`"
                );
                let inertia = std_child(i, "inertia").unwrap();
                let want =
                    ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"].map(|a| num(inertia, a).unwrap());
                assert_eq!(got.inertia, want, "{file}: inertia of `{name}`");
                let origin = std_child(i, "origin");
                assert_eq!(
                    got.origin.xyz,
                    vec3(origin, "xyz"),
                    "{file}: inertial origin of `{name}`"
                );
                assert_eq!(
                    got.origin.rpy,
                    vec3(origin, "rpy"),
                    "{file}: inertial rpy of `{name}`"
                );
            }
        }

        // The beam.
        match flex_child(*ln, "beam") {
            None => {
                assert!(
                    ld.beam.is_none() && ld.flexible.is_none(),
                    "{file}: `{name}` is rigid"
                );
                assert!(flex_child(*ln, "strain_gauge").is_none());
            }
            Some(b) => {
                let got = ld.beam.as_ref().expect("beam read");
                let flex = ld.flexible.as_ref().expect("flexible model built");
                assert_eq!(
                    got.length,
                    num(b, "length").unwrap(),
                    "{file}: `{name}` length"
                );
                let modes = num(b, "modes").map_or(2, |m| m as usize);
                let mw = num(b, "modes_w").map_or(modes, |m| m as usize);
                let mv = num(b, "modes_v").map_or(modes, |m| m as usize);
                assert_eq!(
                    (got.modes_w, got.modes_v),
                    (mw, mv),
                    "{file}: `{name}` modes"
                );
                assert_eq!((flex.modes_w(), flex.modes_v()), (mw, mv));
                modes_of.insert(name, (mw, mv));
                let basis = match b.attribute("basis").unwrap_or("clamped-free") {
                    "clamped-free" => chain::flexlink::BasisKind::ClampedFree,
                    "clamped-tip-mass" => chain::flexlink::BasisKind::ClampedTipMass,
                    other => panic!("basis {other}"),
                };
                assert_eq!(got.basis, basis);

                let m = flex_child(b, "material").unwrap();
                assert_eq!(got.youngs_modulus, num(m, "youngs_modulus").unwrap());
                assert_eq!(got.density, num(m, "density").unwrap());
                assert_eq!(flex.params().youngs_modulus, got.youngs_modulus);
                assert_eq!(flex.params().density, got.density);
                assert_eq!(flex.params().length, got.length);

                if let Some(rect) = flex_child(b, "rectangle") {
                    let (y, z) = (num(rect, "along_y").unwrap(), num(rect, "along_z").unwrap());
                    assert_eq!(
                        got.section,
                        SectionSpec::Rectangle {
                            along_y: y,
                            along_z: z
                        }
                    );
                    let s = flex.params().section;
                    assert_rel(s.area, y * z, 1e-15, "rectangle area");
                    assert_rel(s.i_z, z * y.powi(3) / 12.0, 1e-15, "rectangle I_z");
                    assert_rel(s.i_y, y * z.powi(3) / 12.0, 1e-15, "rectangle I_y");
                } else {
                    let sec = flex_child(b, "section").expect("a section element");
                    let want = SectionSpec::General {
                        area: num(sec, "area").unwrap(),
                        i_y: num(sec, "i_y").unwrap(),
                        i_z: num(sec, "i_z").unwrap(),
                        torsion: num(sec, "torsion"),
                    };
                    assert_eq!(got.section, want, "{file}: `{name}` section");
                    let s = flex.params().section;
                    assert_eq!(
                        SectionSpec::General {
                            area: s.area,
                            i_y: s.i_y,
                            i_z: s.i_z,
                            torsion: s.torsion
                        },
                        want
                    );
                }

                let ratios = |attr: &str, n: usize| -> Vec<f64> {
                    let Some(t) = flex_child(b, "damping").and_then(|d| d.attribute(attr)) else {
                        return vec![0.0; n];
                    };
                    let v: Vec<f64> = t.split_whitespace().map(|x| x.parse().unwrap()).collect();
                    if v.len() == 1 { vec![v[0]; n] } else { v }
                };
                assert_eq!(got.damping_w, ratios("w", mw), "{file}: `{name}` damping w");
                assert_eq!(got.damping_v, ratios("v", mv), "{file}: `{name}` damping v");

                for g in flex_children(*ln, "strain_gauge") {
                    let face = match g.attribute("face").unwrap() {
                        "+y" => Face::PlusY,
                        "-y" => Face::MinusY,
                        "+z" => Face::PlusZ,
                        "-z" => Face::MinusZ,
                        other => panic!("face {other}"),
                    };
                    let offset = num(g, "offset").unwrap_or_else(|| match got.section {
                        SectionSpec::Rectangle { along_y, along_z } => {
                            if matches!(face, Face::PlusY | Face::MinusY) {
                                along_y / 2.0
                            } else {
                                along_z / 2.0
                            }
                        }
                        SectionSpec::General { .. } => panic!("a general section needs an offset"),
                    });
                    let gname = g.attribute("name").unwrap().to_string();
                    expected_sensors.push((
                        gname.clone(),
                        Sensor::StrainGauge {
                            name: gname,
                            link: name.to_string(),
                            station: num(g, "station").unwrap(),
                            face,
                            offset,
                            gauge_factor: num(g, "gauge_factor").unwrap_or(2.0),
                        },
                    ));
                }
            }
        }
    }

    for (jn, jd) in joints.iter().zip(&r.joints) {
        let name = jn.attribute("name").unwrap();
        assert_eq!(jd.name, name, "{file}: joints in file order");
        assert_eq!(
            jd.line,
            doc.text_pos_at(jn.range().start).row,
            "{file}: line of `{name}`"
        );
        let kind = match jn.attribute("type").unwrap() {
            "revolute" => JointKind::Revolute,
            "continuous" => JointKind::Continuous,
            "prismatic" => JointKind::Prismatic,
            "fixed" => JointKind::Fixed,
            other => panic!("{file}: joint type {other}"),
        };
        assert_eq!(jd.kind, kind, "{file}: `{name}` type");
        assert_eq!(
            jd.parent,
            std_child(*jn, "parent").unwrap().attribute("link").unwrap()
        );
        assert_eq!(
            jd.child,
            std_child(*jn, "child").unwrap().attribute("link").unwrap()
        );
        let origin = std_child(*jn, "origin");
        assert_eq!(
            jd.origin.xyz,
            vec3(origin, "xyz"),
            "{file}: `{name}` origin xyz"
        );
        assert_eq!(
            jd.origin.rpy,
            vec3(origin, "rpy"),
            "{file}: `{name}` origin rpy"
        );
        if let Some(axis) = std_child(*jn, "axis") {
            let a = vec3(Some(axis), "xyz");
            let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
            for (got, want) in jd.axis.iter().zip(a) {
                assert!((got - want / n).abs() < 1e-15, "{file}: `{name}` axis");
            }
        }
        let limited = matches!(kind, JointKind::Revolute | JointKind::Prismatic);
        if !limited {
            assert_eq!(jd.limits, None, "{file}: `{name}` has no limits");
        } else if let Some(l) = std_child(*jn, "limit")
            && let (Some(lo), Some(hi)) = (num(l, "lower"), num(l, "upper"))
        {
            assert_eq!(jd.limits, Some((lo, hi)), "{file}: `{name}` limits");
        }
        let dyn_ = std_child(*jn, "dynamics");
        let act = flex_child(*jn, "actuator");
        let (v0, c0) = (
            dyn_.and_then(|d| num(d, "damping")).unwrap_or(0.0),
            dyn_.and_then(|d| num(d, "friction")).unwrap_or(0.0),
        );
        let (v1, c1) = (
            act.and_then(|a| num(a, "viscous_friction")).unwrap_or(0.0),
            act.and_then(|a| num(a, "coulomb_friction")).unwrap_or(0.0),
        );
        assert_eq!(
            jd.viscous_friction,
            v0 + v1,
            "{file}: `{name}` viscous friction"
        );
        assert_eq!(
            jd.coulomb_friction,
            c0 + c1,
            "{file}: `{name}` Coulomb friction"
        );
        match act {
            None => assert_eq!(jd.actuator, None, "{file}: `{name}` has no actuator"),
            Some(a) => {
                let want = match a.attribute("type").unwrap() {
                    "torque" => Actuator::Torque,
                    "dc_motor" => Actuator::DcMotor {
                        torque_constant: num(a, "torque_constant").unwrap(),
                        resistance: num(a, "resistance").unwrap(),
                        inductance: num(a, "inductance").unwrap_or(0.0),
                        rotor_inertia: num(a, "rotor_inertia").unwrap_or(0.0),
                        gear_ratio: num(a, "gear_ratio").unwrap_or(1.0),
                    },
                    other => panic!("actuator type {other}"),
                };
                assert_eq!(jd.actuator, Some(want), "{file}: `{name}` actuator");
            }
        }
        for s in jn
            .children()
            .filter(|c| c.is_element() && c.tag_name().namespace() == Some(NS))
        {
            let sname = || s.attribute("name").unwrap().to_string();
            let gain = num(s, "gain").unwrap_or(1.0);
            let sensor = match s.tag_name().name() {
                "angle_sensor" => Sensor::Angle {
                    name: sname(),
                    joint: name.into(),
                    gain,
                },
                "tachometer" => Sensor::Tachometer {
                    name: sname(),
                    joint: name.into(),
                    gain,
                },
                _ => continue,
            };
            expected_sensors.push((sname(), sensor));
        }
    }

    // Sensors: the same set (the loader lists link sensors, then joint sensors, each in file order).
    let mut got: Vec<&Sensor> = r.sensors.iter().collect();
    got.sort_by(|a, b| a.name().cmp(b.name()));
    expected_sensors.sort_by(|a, b| a.0.cmp(&b.0));
    let want: Vec<&Sensor> = expected_sensors.iter().map(|(_, s)| s).collect();
    assert_eq!(got, want, "{file}: sensors");

    // Coordinates by the documented rule, computed here from the XML: depth-first from the root, children in
    // the order of their joints in the file; the link's joint coordinate, then LINK.w1.., LINK.v1...
    let child_of: HashMap<&str, &str> = joints
        .iter()
        .map(|j| {
            (
                std_child(*j, "child").unwrap().attribute("link").unwrap(),
                j.attribute("name").unwrap(),
            )
        })
        .collect();
    let root = links
        .iter()
        .map(|l| l.attribute("name").unwrap())
        .find(|l| !child_of.contains_key(l))
        .expect("a root");
    assert_eq!(r.links[r.graph.root()].name, root, "{file}: root");
    let mut expected = Vec::new();
    let mut stack = vec![root];
    while let Some(link) = stack.pop() {
        if let Some(j) = joints
            .iter()
            .find(|j| j.attribute("name") == child_of.get(link).copied())
            && j.attribute("type") != Some("fixed")
        {
            expected.push(j.attribute("name").unwrap().to_string());
        }
        if let Some(&(mw, mv)) = modes_of.get(link) {
            expected.extend((1..=mw).map(|k| format!("{link}.w{k}")));
            expected.extend((1..=mv).map(|k| format!("{link}.v{k}")));
        }
        let kids: Vec<&str> = joints
            .iter()
            .filter(|j| std_child(**j, "parent").unwrap().attribute("link") == Some(link))
            .map(|j| std_child(*j, "child").unwrap().attribute("link").unwrap())
            .collect();
        stack.extend(kids.into_iter().rev());
    }
    assert_eq!(coordinate_names(&r), expected, "{file}: coordinate order");
    // Every coordinate's kind points at the right joint or link.
    for c in r.graph.coordinates() {
        match c.kind {
            CoordinateKind::Joint { joint } => assert_eq!(r.joints[joint].name, c.name),
            CoordinateKind::Modal { link, plane, mode } => {
                let tag = if plane == Plane::W { 'w' } else { 'v' };
                assert_eq!(format!("{}.{tag}{}", r.links[link].name, mode + 1), c.name);
            }
        }
    }
}

#[test]
fn every_file_round_trips_into_the_description() {
    let files = robot_files();
    assert!(files.len() >= EXPECTED.len());
    for path in &files {
        check_round_trip(path);
    }
}

// ---------------------------------------------------------------------------------------------------------
// The paper rig (both experiments).
// ---------------------------------------------------------------------------------------------------------

fn check_rig(file: &str, roll: f64) {
    let r = load(file);
    assert_eq!(
        coordinate_names(&r),
        ["motor", "beam.w1", "beam.w2", "beam.v1", "beam.v2"],
        "{file}"
    );

    let beam = r.link("beam").expect("link `beam`");
    assert!(beam.inertial.is_none(), "{file}: a bare beam");
    let b = beam.beam.as_ref().expect("`beam` is flexible");
    assert_eq!(b.length, 1.2);
    assert_eq!((b.modes_w, b.modes_v), (2, 2));
    assert_eq!(b.basis, chain::flexlink::BasisKind::ClampedFree);
    assert_eq!(b.youngs_modulus, 70e9);
    assert_eq!(b.density, 2700.0);
    assert_eq!(
        b.section,
        SectionSpec::Rectangle {
            along_y: 0.002,
            along_z: 0.040
        }
    );
    assert_eq!(b.damping_w, [0.01, 0.01]);
    assert_eq!(b.damping_v, [0.005, 0.005]);
    assert_rel(beam.mass(), 0.2592, 1e-12, "beam mass ρAL");

    // Gauges at the zeros of φ₃'' (0.159, 0.596 m), one pair per plane, offset = half the side.
    let gauges: Vec<(&str, f64, Face, f64, f64)> = r
        .sensors
        .iter()
        .filter_map(|s| match s {
            Sensor::StrainGauge {
                name,
                link,
                station,
                face,
                offset,
                gauge_factor,
            } => {
                assert_eq!(link, "beam");
                Some((name.as_str(), *station, *face, *offset, *gauge_factor))
            }
            _ => None,
        })
        .collect();
    assert_eq!(
        gauges,
        [
            ("sg_w1", 0.159, Face::PlusY, 0.001, 2.1),
            ("sg_w2", 0.596, Face::PlusY, 0.001, 2.1),
            ("sg_v1", 0.159, Face::PlusZ, 0.020, 2.1),
            ("sg_v2", 0.596, Face::PlusZ, 0.020, 2.1),
        ],
        "{file}: gauges"
    );
    for (_, _, face, offset, _) in &gauges {
        let side = if matches!(face, Face::PlusY | Face::MinusY) {
            0.002
        } else {
            0.040
        };
        assert_eq!(*offset, side / 2.0);
    }

    // The motor joint: vertical axis, no tilt, a DC motor with a 50:1 gear, a pot and a tacho.
    let motor = r.joint("motor").expect("joint `motor`");
    assert_eq!(motor.kind, JointKind::Continuous);
    assert_eq!(
        (motor.parent.as_str(), motor.child.as_str()),
        ("base", "hub")
    );
    assert_eq!(motor.axis, [0.0, 0.0, 1.0]);
    assert_eq!(motor.origin.rpy, [0.0; 3], "ζ_A = 0");
    assert_eq!(
        motor.actuator,
        Some(Actuator::DcMotor {
            torque_constant: 0.0302,
            resistance: 0.299,
            inductance: 8.2e-5,
            rotor_inertia: 1.42e-5,
            gear_ratio: 50.0,
        })
    );
    assert_eq!(
        (motor.viscous_friction, motor.coulomb_friction),
        (0.01, 0.05)
    );
    assert!(r.sensors.contains(&Sensor::Angle {
        name: "pot".into(),
        joint: "motor".into(),
        gain: 1.0
    }));
    assert!(r.sensors.contains(&Sensor::Tachometer {
        name: "tacho".into(),
        joint: "motor".into(),
        gain: 1.5
    }));

    // The clamp: hub offset h = 0.05 m along the hub's x, roll ζ_L in radians.
    let clamp = r.joint("clamp").expect("joint `clamp`");
    assert_eq!(clamp.kind, JointKind::Fixed);
    assert_eq!(
        (clamp.parent.as_str(), clamp.child.as_str()),
        ("hub", "beam")
    );
    assert_eq!(clamp.origin.xyz, [0.05, 0.0, 0.0], "hub offset");
    assert_eq!(clamp.origin.rpy[1..], [0.0, 0.0]);
    assert!(
        (clamp.origin.rpy[0] - roll).abs() < 1e-15,
        "{file}: roll {} vs {roll}",
        clamp.origin.rpy[0]
    );

    // The hub: a rigid body, no beam.
    let hub = r.link("hub").unwrap();
    assert!(hub.beam.is_none());
    assert_eq!(hub.inertial.unwrap().mass, 0.8);
}

#[test]
fn paper_rig_roll0_values() {
    check_rig("paper_rig_roll0.urdf", 0.0);
}

#[test]
fn paper_rig_roll15_values() {
    check_rig("paper_rig_roll15.urdf", 15.0_f64.to_radians());
    assert!((15.0_f64.to_radians() - PI / 12.0).abs() < 1e-16);
}

#[test]
fn the_two_rig_files_differ_only_in_name_and_roll() {
    let a = load("paper_rig_roll0.urdf");
    let b = load("paper_rig_roll15.urdf");
    assert_eq!(
        (a.name.as_str(), b.name.as_str()),
        ("paper_rig_roll0", "paper_rig_roll15")
    );
    assert_eq!(a.sensors, b.sensors);
    for (ja, jb) in a.joints.iter().zip(&b.joints) {
        if ja.name == "clamp" {
            assert_eq!(ja.origin.xyz, jb.origin.xyz);
        } else {
            assert_eq!(ja, jb);
        }
    }
    for (la, lb) in a.links.iter().zip(&b.links) {
        assert_eq!(
            (&la.name, &la.inertial, &la.beam),
            (&lb.name, &lb.inertial, &lb.beam)
        );
    }
}

#[test]
fn rig_beam_frequencies_match_the_model_document_and_flexlink() {
    let reference = FlexibleLink::new(LinkParams::paper_rig()).unwrap();
    let hz = |f: &FlexibleLink, p: Plane| -> Vec<f64> {
        f.basis_frequencies(p)
            .into_iter()
            .map(|w| w / TAU)
            .collect()
    };
    for file in ["paper_rig_roll0.urdf", "paper_rig_roll15.urdf"] {
        let r = load(file);
        let flex = r.link("beam").unwrap().flexible.as_ref().unwrap();
        let (fw, fv) = (hz(flex, Plane::W), hz(flex, Plane::V));
        // docs/model.md §5, to the digits printed there.
        for (f, want) in fw
            .iter()
            .zip([1.142, 7.159])
            .chain(fv.iter().zip([22.85, 143.2]))
        {
            assert_rel(*f, want, 5e-4, &format!("{file}: frequency (Hz)"));
        }
        // flexlink's own rig, to 1e-12.
        for (plane, got) in [(Plane::W, &fw), (Plane::V, &fv)] {
            let want = hz(&reference, plane);
            assert_eq!(got.len(), want.len());
            for (g, w) in got.iter().zip(&want) {
                assert_rel(
                    *g,
                    *w,
                    1e-12,
                    &format!("{file}: {plane:?} frequency vs LinkParams::paper_rig()"),
                );
            }
        }
        assert_rel(flex.bending_stiffness_w(), 1.8667, 1e-4, "EI_z");
        assert_rel(flex.bending_stiffness_v(), 746.67, 1e-4, "EI_y");
        assert_rel(flex.mass_per_length(), 0.216, 1e-12, "ρA");
        // The loader's link parameters are the rig's, apart from the (assumed) damping.
        let p = flex.params();
        let q = reference.params();
        assert_eq!(
            (p.length, p.youngs_modulus, p.density),
            (q.length, q.youngs_modulus, q.density)
        );
        assert_eq!(p.section, q.section);
        assert_eq!((p.modes_w, p.modes_v), (q.modes_w, q.modes_v));
    }
}

// ---------------------------------------------------------------------------------------------------------
// The other robots.
// ---------------------------------------------------------------------------------------------------------

#[test]
fn rotating_beam_values() {
    let r = load("rotating_beam.urdf");
    assert_eq!(
        coordinate_names(&r),
        [
            "hub_joint",
            "beam.w1",
            "beam.w2",
            "beam.w3",
            "beam.w4",
            "beam.v1",
            "beam.v2",
            "beam.v3",
            "beam.v4"
        ]
    );
    let link = r.link("beam").unwrap();
    let b = link.beam.as_ref().unwrap();
    assert_eq!(b.length, 10.0);
    assert_eq!(
        b.section,
        SectionSpec::General {
            area: 4e-4,
            i_y: 2e-7,
            i_z: 2e-7,
            torsion: None
        }
    );
    assert_eq!((b.youngs_modulus, b.density), (7e10, 3000.0));
    assert_eq!(
        (b.damping_w.as_slice(), b.damping_v.as_slice()),
        (&[0.0; 4][..], &[0.0; 4][..])
    );
    let flex = link.flexible.as_ref().unwrap();
    assert_rel(flex.mass_per_length(), 1.2, 1e-12, "ρA");
    assert_rel(link.mass(), 12.0, 1e-12, "beam mass");
    // Both planes alike: f₁ = 0.604 Hz, f₂ = 3.79 Hz (the file's header).
    for plane in [Plane::W, Plane::V] {
        let f: Vec<f64> = flex
            .basis_frequencies(plane)
            .iter()
            .map(|w| w / TAU)
            .collect();
        assert_rel(f[0], 0.604, 1e-3, "f1");
        assert_rel(f[1], 3.79, 1e-3, "f2");
    }
    assert_eq!(
        r.joint("hub_joint").unwrap().actuator,
        Some(Actuator::Torque)
    );
    assert_eq!(r.joint("clamp").unwrap().origin.xyz, [0.0; 3]);
}

#[test]
fn elbow_roll_arm_values() {
    let r = load("elbow_roll_arm.urdf");
    assert_eq!(
        coordinate_names(&r),
        [
            "base_yaw",
            "shoulder_pitch",
            "upper_arm.w1",
            "upper_arm.w2",
            "upper_arm.v1",
            "upper_arm.v2",
            "elbow_pitch",
            "elbow_roll",
            "forearm.w1",
            "forearm.w2",
            "forearm.v1",
            "forearm.v2",
            "wrist_pitch",
        ]
    );
    // Joints mounted on the flexible links sit at their tips.
    assert_eq!(
        r.joint("elbow_pitch").unwrap().origin.xyz[0],
        r.link("upper_arm").unwrap().beam.as_ref().unwrap().length
    );
    assert_eq!(
        r.joint("wrist_pitch").unwrap().origin.xyz[0],
        r.link("forearm").unwrap().beam.as_ref().unwrap().length
    );
    assert_eq!(r.joint("elbow_roll").unwrap().axis, [1.0, 0.0, 0.0]);
    // Bare clamped-free first modes (the file's header): upper arm 115 Hz; forearm 85 Hz (w), 149 Hz (v).
    let f1 = |link: &str, p: Plane| {
        r.link(link)
            .unwrap()
            .flexible
            .as_ref()
            .unwrap()
            .basis_frequencies(p)[0]
            / TAU
    };
    assert_rel(f1("upper_arm", Plane::W), 115.0, 0.01, "upper arm f1 w");
    assert_rel(f1("upper_arm", Plane::V), 115.0, 0.01, "upper arm f1 v");
    assert_rel(f1("forearm", Plane::W), 85.0, 0.01, "forearm f1 w");
    assert_rel(f1("forearm", Plane::V), 149.0, 0.01, "forearm f1 v");
    // Total moving mass 3.13 kg (the base has none).
    assert_rel(r.mass(), 3.13, 0.005, "total mass");
}

#[test]
fn ur5_is_rigid_with_six_joint_coordinates() {
    let r = load("ur5.urdf");
    assert!(r.links.iter().all(|l| l.beam.is_none()));
    assert_eq!(
        coordinate_names(&r),
        [
            "shoulder_pan_joint",
            "shoulder_lift_joint",
            "elbow_joint",
            "wrist_1_joint",
            "wrist_2_joint",
            "wrist_3_joint"
        ]
    );
    assert!(
        r.joints
            .iter()
            .filter(|j| j.kind.is_actuated())
            .all(|j| j.actuator == Some(Actuator::Torque))
    );
}
