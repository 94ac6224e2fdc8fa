//! The robot files in `robots/`: every one loads, every extension value round-trips into the description
//! exactly as written, and the coordinates follow the documented order.

mod robot_support;

use chain::flexlink::Plane;
use chain::{
    Actuator, CoordinateKind, Face, JointDescription, JointKind, LinkDescription, RobotDescription,
    SectionSpec, Sensor, from_file,
};
use robot_support::coordinate_names;
use std::collections::HashMap;
use std::path::Path;
use testkit::assert_rel;
use testkit::robots::robot_files;

const NS: &str = "urn:flexrobot:urdf:1";

/// The files the repository must ship.
const EXPECTED: &[&str] = &[
    "paper_rig_roll0.urdf",
    "paper_rig_roll15.urdf",
    "rotating_beam.urdf",
    "conventional_wrist_arm.urdf",
    "elbow_roll_arm.urdf",
    "two_link_arm.urdf",
    "two_link_arm_roll30.urdf",
    "ur5.urdf",
];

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
        assert!(!r.links().is_empty(), "{}", path.display());
        assert!(!r.graph().coordinates().is_empty(), "{}", path.display());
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
        r.name(),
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
    assert_eq!(r.links().len(), links.len(), "{file}: link count");
    assert_eq!(r.joints().len(), joints.len(), "{file}: joint count");

    let mut expected_sensors: Vec<(String, Sensor)> = Vec::new();
    let mut modes_of: HashMap<&str, (usize, usize, usize)> = HashMap::new();
    for (ln, ld) in links.iter().zip(r.links()) {
        let name = ln.attribute("name").unwrap();
        assert_eq!(ld.name, name, "{file}: links in file order");
        let line = doc.text_pos_at(ln.range().start).row;
        assert_eq!(ld.line, line, "{file}: line of link `{name}`");
        check_inertial(&file, name, ln, ld);
        check_beam(&file, name, ln, ld, &mut expected_sensors, &mut modes_of);
    }
    for (jn, jd) in joints.iter().zip(r.joints()) {
        check_joint(&file, &doc, jn, jd, &mut expected_sensors);
    }

    // Sensors: the same set (the loader lists link sensors, then joint sensors, each in file order).
    let mut got: Vec<&Sensor> = r.sensors().iter().collect();
    got.sort_by(|a, b| a.name().cmp(b.name()));
    expected_sensors.sort_by(|a, b| a.0.cmp(&b.0));
    let want: Vec<&Sensor> = expected_sensors.iter().map(|(_, s)| s).collect();
    assert_eq!(got, want, "{file}: sensors");
    check_coordinates(&file, &r, &links, &joints, &modes_of);
}

/// A link's `<inertial>` as read.
fn check_inertial(file: &str, name: &str, ln: &roxmltree::Node<'_, '_>, ld: &LinkDescription) {
    // The rigid body.
    match std_child(*ln, "inertial") {
        None => assert!(ld.inertial.is_none(), "{file}: `{name}` has no inertial"),
        // A flexible link's <inertial> is its rigid limit (docs/urdf-extension.md): the shipped ones are the
        // beam alone, so they leave no attachment, and the rigid limit reads back as written (the numbers
        // are the beam's ρAL, L/2 and ρAL³/12 written to round-trip; the centre-of-mass form of the
        // inertia goes through a parallel-axis sum and back, hence the rounding tolerance).
        Some(i) if ld.beam().is_some() => {
            assert!(ld.inertial.is_none(), "{file}: `{name}` has no attachment");
            let got = ld.rigid_limit().expect("rigid limit");
            let mass = num(std_child(i, "mass").unwrap(), "value").unwrap();
            assert_eq!(got.mass, mass, "{file}: mass of `{name}`");
            let inertia = std_child(i, "inertia").unwrap();
            let want = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"].map(|a| num(inertia, a).unwrap());
            let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (g, w) in got.inertia.iter().zip(want) {
                assert!(
                    (g - w).abs() <= 4.0 * f64::EPSILON * scale,
                    "{file}: inertia of `{name}`"
                );
            }
            let origin = std_child(i, "origin");
            assert_eq!(
                got.origin.xyz,
                vec3(origin, "xyz"),
                "{file}: centre of mass of `{name}`"
            );
        }
        Some(i) => {
            let got = ld.inertial.expect("inertial read");
            let mass = std_child(i, "mass").unwrap();
            assert_eq!(
                got.mass,
                num(mass, "value").unwrap(),
                "{file}: mass of `{name}`"
            );
            let inertia = std_child(i, "inertia").unwrap();
            let want = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"].map(|a| num(inertia, a).unwrap());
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
}

/// A link's `flex:beam` and its strain gauges as read; records its mode counts and expected sensors.
fn check_beam<'a>(
    file: &str,
    name: &'a str,
    ln: &roxmltree::Node<'_, '_>,
    ld: &LinkDescription,
    expected_sensors: &mut Vec<(String, Sensor)>,
    modes_of: &mut HashMap<&'a str, (usize, usize, usize)>,
) {
    // The beam.
    match flex_child(*ln, "beam") {
        None => {
            assert!(
                ld.beam().is_none() && ld.flexible().is_none(),
                "{file}: `{name}` is rigid"
            );
            assert!(flex_child(*ln, "strain_gauge").is_none());
        }
        Some(b) => {
            let got = ld.beam().expect("beam read");
            let flex = ld.flexible().expect("flexible model built");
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
            let mt = num(b, "modes_t").map_or(0, |m| m as usize);
            assert_eq!(
                (got.modes_t, flex.modes_t()),
                (mt, mt),
                "{file}: `{name}` twist"
            );
            modes_of.insert(name, (mw, mv, mt));
            // The default basis is clamped-tip-mass; a beam whose tip station carries no joint gets the
            // clamped-free basis itself (docs/urdf-extension.md).
            let tip_carries = ln.document().root_element().children().any(|j| {
                j.has_tag_name("joint")
                    && std_child(j, "parent").and_then(|p| p.attribute("link")) == Some(name)
                    && vec3(std_child(j, "origin"), "xyz")[0] == got.length
            });
            let basis = match b.attribute("basis").unwrap_or("clamped-tip-mass") {
                "clamped-tip-mass" if tip_carries => chain::flexlink::BasisKind::ClampedTipMass,
                "clamped-free" | "clamped-tip-mass" => chain::flexlink::BasisKind::ClampedFree,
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

/// A joint as read, and its sensors.
fn check_joint(
    file: &str,
    doc: &roxmltree::Document<'_>,
    jn: &roxmltree::Node<'_, '_>,
    jd: &JointDescription,
    expected_sensors: &mut Vec<(String, Sensor)>,
) {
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

/// The coordinates in the documented order, and each one's kind.
fn check_coordinates(
    file: &str,
    r: &RobotDescription,
    links: &[roxmltree::Node<'_, '_>],
    joints: &[roxmltree::Node<'_, '_>],
    modes_of: &HashMap<&str, (usize, usize, usize)>,
) {
    // Coordinates by the documented rule, computed here from the XML: depth-first from the root, children in
    // the order of their joints in the file; the link's joint coordinate, then LINK.w1.., LINK.v1.., LINK.t1...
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
    assert_eq!(r.links()[r.graph().root()].name, root, "{file}: root");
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
        if let Some(&(mw, mv, mt)) = modes_of.get(link) {
            expected.extend((1..=mw).map(|k| format!("{link}.w{k}")));
            expected.extend((1..=mv).map(|k| format!("{link}.v{k}")));
            expected.extend((1..=mt).map(|k| format!("{link}.t{k}")));
        }
        let kids: Vec<&str> = joints
            .iter()
            .filter(|j| std_child(**j, "parent").unwrap().attribute("link") == Some(link))
            .map(|j| std_child(*j, "child").unwrap().attribute("link").unwrap())
            .collect();
        stack.extend(kids.into_iter().rev());
    }
    assert_eq!(coordinate_names(r), expected, "{file}: coordinate order");
    // Every coordinate's kind points at the right joint or link.
    for c in r.graph().coordinates() {
        match c.kind {
            CoordinateKind::Joint { joint } => assert_eq!(r.joints()[joint].name, c.name),
            CoordinateKind::Modal { link, plane, mode } => {
                let tag = if plane == Plane::W { 'w' } else { 'v' };
                assert_eq!(
                    format!("{}.{tag}{}", r.links()[link].name, mode + 1),
                    c.name
                );
            }
            CoordinateKind::Twist { link, mode } => {
                assert_eq!(format!("{}.t{}", r.links()[link].name, mode + 1), c.name);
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
