//! The extended-URDF loader (see `docs/urdf-extension.md`).
//!
//! Two passes over the same text: urdf-rs reads the standard URDF values; roxmltree reads the `flex:`
//! extension and gives every element its line, so that errors name the place. urdf-rs silently drops unknown
//! elements, does not check link references and reports errors without positions, hence the second pass and
//! the checks here. The loader never panics on any input.

use crate::model::description::*;
use crate::model::error::{LoadError, Owner};
use crate::model::graph::KinematicGraph;
use crate::model::robot::RobotDescription;
use crate::suggest::nearest;
use flexlink::{BasisKind, FlexibleLink, MAX_MODES};
use roxmltree::{Document, Node};
use std::collections::{HashMap, HashSet};
use std::path::Path;

/// The extension's XML namespace.
pub const NAMESPACE: &str = "urn:flexrobot:urdf:1";

/// Loads and validates a robot from an extended-URDF file.
///
/// # Errors
/// [`LoadError`] naming the element, the link or joint, the attribute and the line.
pub fn from_file(path: impl AsRef<Path>) -> Result<RobotDescription, LoadError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|source| LoadError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    from_str(&text)
}

/// Loads and validates a robot from extended-URDF text. A plain URDF (no extension) loads as a rigid robot.
///
/// # Errors
/// [`LoadError`] naming the element, the link or joint, the attribute and the line.
pub fn from_str(text: &str) -> Result<RobotDescription, LoadError> {
    let doc = Document::parse(text).map_err(|e| {
        let pos = e.pos();
        LoadError::Xml {
            line: pos.row,
            column: pos.col,
            message: e.to_string(),
        }
    })?;
    let robot = doc.root_element();
    if robot.tag_name().name() != "robot" || robot.tag_name().namespace().is_some() {
        return Err(LoadError::MissingElement {
            element: "document".into(),
            owner: Owner::default(),
            child: "robot".into(),
            line: line(&doc, robot),
        });
    }
    if robot.attribute("name").is_none() {
        return Err(LoadError::MissingAttribute {
            element: "robot".into(),
            owner: Owner::default(),
            attribute: "name".into(),
            line: line(&doc, robot),
        });
    }
    check_namespaces(&doc)?;
    check_standard_values(&doc, robot)?;
    let mut urdf = urdf_rs::read_from_string(text).map_err(|e| LoadError::Urdf {
        message: e.to_string(),
    })?;
    // roxmltree applies XML attribute-value normalisation (tabs and line breaks become spaces); urdf-rs
    // does not. Normalise urdf-rs's names the same way so that both passes agree.
    for l in &mut urdf.links {
        l.name = xml_normalize(&l.name);
    }
    for j in &mut urdf.joints {
        j.name = xml_normalize(&j.name);
        j.parent.link = xml_normalize(&j.parent.link);
        j.child.link = xml_normalize(&j.child.link);
    }

    // Lines and duplicate names of the standard elements.
    let mut link_nodes: HashMap<String, Node> = HashMap::new();
    let mut joint_nodes: HashMap<String, Node> = HashMap::new();
    for n in robot
        .children()
        .filter(|n| n.is_element() && n.tag_name().namespace().is_none())
    {
        let (map, what) = match n.tag_name().name() {
            "link" => (&mut link_nodes, "link"),
            "joint" => (&mut joint_nodes, "joint"),
            _ => continue,
        };
        let name = n.attribute("name").unwrap_or_default().to_string();
        if map.insert(name.clone(), n).is_some() {
            return Err(LoadError::Duplicate {
                what,
                name,
                line: line(&doc, n),
            });
        }
    }

    let mut links = Vec::with_capacity(urdf.links.len());
    let mut sensors = Vec::new();
    for l in &urdf.links {
        let node = *link_nodes.get(&l.name).ok_or_else(|| LoadError::Urdf {
            message: format!("link `{}` read by urdf-rs has no <link> element", l.name),
        })?;
        let inertial = inertial_of(&doc, node, l)?;
        let owner = Owner(Some(("link", l.name.clone())));
        let mut beam = None;
        for child in flex_children(node) {
            match child.tag_name().name() {
                "beam" => {
                    if beam.is_some() {
                        return Err(LoadError::Duplicate {
                            what: "element",
                            name: "flex:beam".into(),
                            line: line(&doc, child),
                        });
                    }
                    beam = Some(parse_beam(&doc, child, &l.name)?);
                }
                "strain_gauge" => {}
                other => {
                    return Err(unknown_element(
                        &doc,
                        child,
                        other,
                        "link",
                        &["beam", "strain_gauge"],
                    ));
                }
            }
        }
        for child in flex_children(node).filter(|c| c.tag_name().name() == "strain_gauge") {
            let Some(b) = &beam else {
                return Err(LoadError::NonPhysical {
                    element: "flex:strain_gauge".into(),
                    owner,
                    attribute: "station".into(),
                    value: child.attribute("station").unwrap_or("").into(),
                    reason: "strain gauges need a flexible link (a <flex:beam>)".into(),
                    line: line(&doc, child),
                });
            };
            sensors.push((
                parse_strain_gauge(&doc, child, &l.name, b)?,
                line(&doc, child),
            ));
        }
        let flexible = match &beam {
            Some(b) => {
                Some(
                    FlexibleLink::new(b.link_params()).map_err(|source| LoadError::Model {
                        link: l.name.clone(),
                        source,
                        line: b.line,
                    })?,
                )
            }
            None => None,
        };
        links.push(LinkDescription {
            name: l.name.clone(),
            inertial,
            beam,
            flexible,
            line: line(&doc, node),
        });
    }

    let beams: HashMap<&str, &BeamDescription> = links
        .iter()
        .filter_map(|l| l.beam.as_ref().map(|b| (l.name.as_str(), b)))
        .collect();
    let mut joints = Vec::with_capacity(urdf.joints.len());
    for j in &urdf.joints {
        let node = *joint_nodes.get(&j.name).ok_or_else(|| LoadError::Urdf {
            message: format!("joint `{}` read by urdf-rs has no <joint> element", j.name),
        })?;
        let ln = line(&doc, node);
        let kind = match j.joint_type {
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Continuous => JointKind::Continuous,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            urdf_rs::JointType::Fixed => JointKind::Fixed,
            urdf_rs::JointType::Floating => {
                return Err(LoadError::UnsupportedJoint {
                    joint: j.name.clone(),
                    kind: "floating".into(),
                    reason: "a floating base is not modelled yet",
                    line: ln,
                });
            }
            urdf_rs::JointType::Planar => {
                return Err(LoadError::UnsupportedJoint {
                    joint: j.name.clone(),
                    kind: "planar".into(),
                    reason: "use two prismatic and one revolute joint",
                    line: ln,
                });
            }
            urdf_rs::JointType::Spherical => {
                return Err(LoadError::UnsupportedJoint {
                    joint: j.name.clone(),
                    kind: "spherical".into(),
                    reason: "use three revolute joints",
                    line: ln,
                });
            }
        };
        let owner = Owner(Some(("joint", j.name.clone())));
        let axis = [j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]];
        let norm = axis.iter().map(|a| a * a).sum::<f64>().sqrt();
        if kind.is_actuated() && !(norm.is_finite() && norm > 0.0) {
            let axis_line = child_element(node, "axis").map_or(ln, |a| line(&doc, a));
            return Err(LoadError::NonPhysical {
                element: "axis".into(),
                owner,
                attribute: "xyz".into(),
                value: format!("{axis:?}"),
                reason: "the joint axis must be a nonzero vector".into(),
                line: axis_line,
            });
        }
        let axis = if norm > 0.0 {
            axis.map(|a| a / norm)
        } else {
            [1.0, 0.0, 0.0]
        };
        let origin = Origin {
            xyz: *j.origin.xyz,
            rpy: *j.origin.rpy,
        };
        if let Some(b) = beams.get(j.parent.link.as_str()) {
            let station = origin.xyz[0];
            let tol = 1e-9 * b.length.max(1.0);
            if !(station >= -tol && station <= b.length + tol) {
                return Err(LoadError::OffBeam {
                    joint: j.name.clone(),
                    link: j.parent.link.clone(),
                    station,
                    length: b.length,
                    line: ln,
                });
            }
        }
        let limits = matches!(kind, JointKind::Revolute | JointKind::Prismatic)
            .then_some((j.limit.lower, j.limit.upper));
        let (mut viscous, mut coulomb) = j
            .dynamics
            .as_ref()
            .map_or((0.0, 0.0), |d| (d.damping, d.friction));
        for (attr, v) in [("damping", viscous), ("friction", coulomb)] {
            if !(v.is_finite() && v >= 0.0) {
                let dl = child_element(node, "dynamics").map_or(ln, |d| line(&doc, d));
                return Err(non_physical(
                    "dynamics",
                    &owner,
                    attr,
                    v,
                    "must be non-negative and finite",
                    dl,
                ));
            }
        }
        let mut actuator = None;
        for child in flex_children(node) {
            let cl = line(&doc, child);
            match child.tag_name().name() {
                "actuator" => {
                    if actuator.is_some() {
                        return Err(LoadError::Duplicate {
                            what: "element",
                            name: "flex:actuator".into(),
                            line: cl,
                        });
                    }
                    if !kind.is_actuated() {
                        return Err(LoadError::NonPhysical {
                            element: "flex:actuator".into(),
                            owner,
                            attribute: "type".into(),
                            value: child.attribute("type").unwrap_or("").into(),
                            reason: "a fixed joint cannot carry an actuator".into(),
                            line: cl,
                        });
                    }
                    let (a, v, c) = parse_actuator(&doc, child, &owner)?;
                    viscous += v;
                    coulomb += c;
                    actuator = Some(a);
                }
                "angle_sensor" | "tachometer" => {
                    let e = Elem::new(&doc, child, owner.clone(), &["name", "gain"])?;
                    let name = e.required_str("name")?.to_string();
                    let gain = e.optional_f64("gain")?.unwrap_or(1.0);
                    e.finite("gain", gain)?;
                    let sensor = if child.tag_name().name() == "angle_sensor" {
                        Sensor::Angle {
                            name,
                            joint: j.name.clone(),
                            gain,
                        }
                    } else {
                        Sensor::Tachometer {
                            name,
                            joint: j.name.clone(),
                            gain,
                        }
                    };
                    sensors.push((sensor, cl));
                }
                other => {
                    return Err(unknown_element(
                        &doc,
                        child,
                        other,
                        "joint",
                        &["actuator", "angle_sensor", "tachometer"],
                    ));
                }
            }
        }
        joints.push(JointDescription {
            name: j.name.clone(),
            kind,
            parent: j.parent.link.clone(),
            child: j.child.link.clone(),
            origin,
            axis,
            limits,
            actuator,
            viscous_friction: viscous,
            coulomb_friction: coulomb,
            line: ln,
        });
    }
    let mut seen = HashSet::new();
    for (s, l) in &sensors {
        if !seen.insert(s.name().to_string()) {
            return Err(LoadError::Duplicate {
                what: "sensor",
                name: s.name().to_string(),
                line: *l,
            });
        }
    }
    let graph = KinematicGraph::build(&links, &joints)?;
    Ok(RobotDescription {
        name: urdf.name,
        links,
        joints,
        sensors: sensors.into_iter().map(|(s, _)| s).collect(),
        graph,
    })
}

/// An attribute's name as written, with its namespace shown (`flex:density`, `{uri}name`).
fn attribute_display(a: &roxmltree::Attribute) -> String {
    match a.namespace() {
        Some(NAMESPACE) => format!("flex:{}", a.name()),
        Some(ns) => format!("{{{ns}}}{}", a.name()),
        None => a.name().to_string(),
    }
}

/// XML attribute-value normalisation of a raw string (line ends, tabs and line feeds become spaces).
fn xml_normalize(s: &str) -> String {
    s.replace("\r\n", "\n").replace(['\r', '\n', '\t'], " ")
}

/// A number for a message: plain for ordinary magnitudes, scientific otherwise.
pub(crate) fn fmt_value(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

fn line(doc: &Document, node: Node) -> u32 {
    doc.text_pos_at(node.range().start).row
}

fn flex_children<'a, 'i>(node: Node<'a, 'i>) -> impl Iterator<Item = Node<'a, 'i>> {
    node.children()
        .filter(|n| n.is_element() && n.tag_name().namespace() == Some(NAMESPACE))
}

fn child_element<'a, 'i>(node: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    node.children().find(|n| {
        n.is_element() && n.tag_name().namespace().is_none() && n.tag_name().name() == name
    })
}

fn unknown_element(
    doc: &Document,
    node: Node,
    name: &str,
    parent: &str,
    allowed: &[&str],
) -> LoadError {
    LoadError::UnknownElement {
        element: name.into(),
        parent: parent.into(),
        suggestion: nearest(name, allowed.iter().copied()),
        line: line(doc, node),
    }
}

fn non_physical(
    element: &str,
    owner: &Owner,
    attribute: &str,
    value: f64,
    reason: &str,
    line: u32,
) -> LoadError {
    LoadError::NonPhysical {
        element: element.into(),
        owner: owner.clone(),
        attribute: attribute.into(),
        value: fmt_value(value),
        reason: reason.into(),
        line,
    }
}

/// Every element of the flex namespace sits where the extension allows it; other versions of the namespace,
/// or the `flex` prefix bound to another URI, are rejected; flex attributes on standard elements do not
/// exist; standard elements inside flex elements and namespaced `<link>`/`<joint>` (which urdf-rs would read
/// as URDF) are rejected.
fn check_namespaces(doc: &Document) -> Result<(), LoadError> {
    let robot = doc.root_element();
    for n in doc.descendants().filter(|n| n.is_element()) {
        for decl in n.namespaces() {
            let declared_here = n
                .parent_element()
                .is_none_or(|p| p.lookup_namespace_uri(decl.name()) != Some(decl.uri()));
            let wrong_version = decl.uri() != NAMESPACE && decl.uri().starts_with("urn:flexrobot:");
            let wrong_uri = decl.name() == Some("flex") && decl.uri() != NAMESPACE;
            if declared_here && (wrong_version || wrong_uri) {
                return Err(LoadError::InvalidValue {
                    element: n.tag_name().name().into(),
                    owner: Owner::default(),
                    attribute: format!("xmlns:{}", decl.name().unwrap_or("")),
                    value: decl.uri().into(),
                    expected: format!("the namespace {NAMESPACE}"),
                    line: line(doc, n),
                });
            }
        }
        let parent = n.parent_element();
        let parent_is_flex = parent.is_some_and(|p| p.tag_name().namespace() == Some(NAMESPACE));
        match n.tag_name().namespace() {
            Some(NAMESPACE) => {
                let (pname, pflex) = parent
                    .map(|p| (p.tag_name().name(), parent_is_flex))
                    .unwrap_or_default();
                let name = n.tag_name().name();
                let allowed: &[&str] = match (pname, pflex) {
                    ("link", false) => &["beam", "strain_gauge"],
                    ("joint", false) => &["actuator", "angle_sensor", "tachometer"],
                    ("beam", true) => &["material", "rectangle", "section", "damping"],
                    _ => &[],
                };
                if !allowed.contains(&name) {
                    let shown = if pflex {
                        format!("flex:{pname}")
                    } else {
                        pname.to_string()
                    };
                    return Err(unknown_element(doc, n, name, &shown, allowed));
                }
            }
            Some(ns)
                if matches!(n.tag_name().name(), "link" | "joint")
                    && parent.is_some_and(|p| p == robot) =>
            {
                return Err(LoadError::ForeignElement {
                    element: format!("{{{ns}}}{}", n.tag_name().name()),
                    parent: "robot".into(),
                    reason: "a namespaced link or joint is not URDF (urdf-rs would read it as one)",
                    line: line(doc, n),
                });
            }
            None if parent_is_flex => {
                let pname = parent.map(|p| p.tag_name().name()).unwrap_or_default();
                return Err(LoadError::ForeignElement {
                    element: n.tag_name().name().into(),
                    parent: format!("flex:{pname}"),
                    reason: "flex elements contain only the flex elements listed in docs/urdf-extension.md",
                    line: line(doc, n),
                });
            }
            _ => {}
        }
        if n.tag_name().namespace().is_none()
            && let Some(a) = n.attributes().find(|a| a.namespace() == Some(NAMESPACE))
        {
            return Err(LoadError::UnknownAttribute {
                element: n.tag_name().name().into(),
                attribute: format!("flex:{}", a.name()),
                suggestion: Default::default(),
                line: line(doc, n),
            });
        }
    }
    Ok(())
}

/// Checks the standard URDF part with positions, because urdf-rs's own errors carry none: required
/// attributes and elements, numeric attributes (count and finiteness), single elements given twice, joint
/// types, `rpy` together with `quat_xyzw`, and limits.
fn check_standard_values(doc: &Document, robot: Node) -> Result<(), LoadError> {
    // (element, [(attribute, number of values, required)])
    /// (attribute, number of values, required)
    type Attrs = &'static [(&'static str, usize, bool)];
    const FIELDS: &[(&str, Attrs)] = &[
        (
            "origin",
            &[
                ("xyz", 3, false),
                ("rpy", 3, false),
                ("quat_xyzw", 4, false),
            ],
        ),
        ("axis", &[("xyz", 3, false)]),
        ("mass", &[("value", 1, true)]),
        (
            "inertia",
            &[
                ("ixx", 1, true),
                ("ixy", 1, true),
                ("ixz", 1, true),
                ("iyy", 1, true),
                ("iyz", 1, true),
                ("izz", 1, true),
            ],
        ),
        (
            "limit",
            &[
                ("lower", 1, false),
                ("upper", 1, false),
                ("effort", 1, false),
                ("velocity", 1, false),
            ],
        ),
        ("dynamics", &[("damping", 1, false), ("friction", 1, false)]),
        ("mimic", &[("multiplier", 1, false), ("offset", 1, false)]),
        ("box", &[("size", 3, true)]),
        ("cylinder", &[("radius", 1, true), ("length", 1, true)]),
        ("capsule", &[("radius", 1, true), ("length", 1, true)]),
        ("sphere", &[("radius", 1, true)]),
        ("mesh", &[("scale", 3, false)]),
        (
            "calibration",
            &[("rising", 1, false), ("falling", 1, false)],
        ),
        (
            "safety_controller",
            &[
                ("soft_lower_limit", 1, false),
                ("soft_upper_limit", 1, false),
                ("k_position", 1, false),
                ("k_velocity", 1, true),
            ],
        ),
    ];
    // Elements of which URDF allows one per parent.
    const SINGLE: &[&str] = &[
        "inertial",
        "origin",
        "mass",
        "inertia",
        "axis",
        "parent",
        "child",
        "limit",
        "dynamics",
        "mimic",
        "calibration",
        "safety_controller",
        "geometry",
    ];
    const JOINT_TYPES: &[&str] = &[
        "revolute",
        "continuous",
        "prismatic",
        "fixed",
        "floating",
        "planar",
        "spherical",
    ];
    for top in robot
        .children()
        .filter(|n| n.is_element() && n.tag_name().namespace().is_none())
    {
        let kind = top.tag_name().name();
        if !matches!(kind, "link" | "joint") {
            continue;
        }
        let Some(name) = top.attribute("name") else {
            return Err(LoadError::MissingAttribute {
                element: kind.into(),
                owner: Owner::default(),
                attribute: "name".into(),
                line: line(doc, top),
            });
        };
        let owner = Owner(Some((
            if kind == "link" { "link" } else { "joint" },
            name.to_string(),
        )));
        if kind == "joint" {
            for (child, attr) in [("parent", "link"), ("child", "link")] {
                match child_element(top, child) {
                    None => {
                        return Err(LoadError::MissingElement {
                            element: "joint".into(),
                            owner,
                            child: child.into(),
                            line: line(doc, top),
                        });
                    }
                    Some(c) if c.attribute(attr).is_none() => {
                        return Err(LoadError::MissingAttribute {
                            element: child.into(),
                            owner,
                            attribute: attr.into(),
                            line: line(doc, c),
                        });
                    }
                    _ => {}
                }
            }
            match top.attribute("type") {
                None => {
                    return Err(LoadError::MissingAttribute {
                        element: "joint".into(),
                        owner,
                        attribute: "type".into(),
                        line: line(doc, top),
                    });
                }
                Some(t) if !JOINT_TYPES.contains(&t) => {
                    return Err(LoadError::InvalidValue {
                        element: "joint".into(),
                        owner,
                        attribute: "type".into(),
                        value: t.into(),
                        expected: format!(
                            "one of {}{}",
                            JOINT_TYPES.join(", "),
                            nearest(t, JOINT_TYPES.iter().copied())
                        ),
                        line: line(doc, top),
                    });
                }
                _ => {}
            }
        } else if let Some(inertial) = child_element(top, "inertial") {
            for required in ["mass", "inertia"] {
                if child_element(inertial, required).is_none() {
                    return Err(LoadError::MissingElement {
                        element: "inertial".into(),
                        owner,
                        child: required.into(),
                        line: line(doc, inertial),
                    });
                }
            }
        }
        for n in top
            .descendants()
            .filter(|n| n.is_element() && n.tag_name().namespace().is_none())
        {
            let ename = n.tag_name().name();
            if SINGLE.contains(&ename) {
                let twins = n.parent_element().map_or(0, |p| {
                    p.children()
                        .filter(|c| {
                            c.is_element()
                                && c.tag_name().namespace().is_none()
                                && c.tag_name().name() == ename
                        })
                        .count()
                });
                if twins > 1 {
                    return Err(LoadError::Duplicate {
                        what: "element",
                        name: format!("<{ename}> in {kind} `{name}`"),
                        line: line(doc, n),
                    });
                }
            }
            let Some((_, attrs)) = FIELDS.iter().find(|(e, _)| *e == ename) else {
                continue;
            };
            for (attr, count, required) in attrs.iter() {
                let Some(text) = n.attribute(*attr) else {
                    if *required {
                        return Err(LoadError::MissingAttribute {
                            element: ename.into(),
                            owner: owner.clone(),
                            attribute: (*attr).into(),
                            line: line(doc, n),
                        });
                    }
                    continue;
                };
                let values: Vec<Option<f64>> = text
                    .split_whitespace()
                    .map(|t| t.parse::<f64>().ok())
                    .collect();
                let ok =
                    values.len() == *count && values.iter().all(|v| v.is_some_and(f64::is_finite));
                if !ok {
                    let expected = if *count == 1 {
                        "a finite number".to_string()
                    } else {
                        format!("{count} finite numbers")
                    };
                    return Err(LoadError::InvalidValue {
                        element: ename.into(),
                        owner: owner.clone(),
                        attribute: (*attr).into(),
                        value: text.into(),
                        expected,
                        line: line(doc, n),
                    });
                }
            }
            if ename == "origin"
                && n.attribute("rpy").is_some()
                && n.attribute("quat_xyzw").is_some()
            {
                return Err(LoadError::InvalidValue {
                    element: "origin".into(),
                    owner: owner.clone(),
                    attribute: "quat_xyzw".into(),
                    value: n.attribute("quat_xyzw").unwrap_or("").into(),
                    expected: "either rpy or quat_xyzw, not both".into(),
                    line: line(doc, n),
                });
            }
            if ename == "origin"
                && let Some(qt) = n.attribute("quat_xyzw")
            {
                let norm: f64 = qt
                    .split_whitespace()
                    .filter_map(|t| t.parse::<f64>().ok())
                    .map(|v| v * v)
                    .sum::<f64>()
                    .sqrt();
                if norm.is_nan() || norm <= 1e-9 {
                    return Err(LoadError::InvalidValue {
                        element: "origin".into(),
                        owner: owner.clone(),
                        attribute: "quat_xyzw".into(),
                        value: qt.into(),
                        expected: "a nonzero quaternion".into(),
                        line: line(doc, n),
                    });
                }
            }
            if ename == "limit" {
                let get = |a: &str| n.attribute(a).and_then(|t| t.trim().parse::<f64>().ok());
                for attr in ["effort", "velocity"] {
                    if let Some(v) = get(attr)
                        && v < 0.0
                    {
                        return Err(non_physical(
                            "limit",
                            &owner,
                            attr,
                            v,
                            "must be non-negative",
                            line(doc, n),
                        ));
                    }
                }
                if let (Some(lo), Some(hi)) = (get("lower"), get("upper"))
                    && lo > hi
                {
                    return Err(non_physical(
                        "limit",
                        &owner,
                        "lower",
                        lo,
                        &format!("exceeds the upper limit {}", fmt_value(hi)),
                        line(doc, n),
                    ));
                }
            }
        }
    }
    Ok(())
}

fn inertial_of(
    doc: &Document,
    node: Node,
    l: &urdf_rs::Link,
) -> Result<Option<Inertial>, LoadError> {
    let Some(el) = child_element(node, "inertial") else {
        return Ok(None);
    };
    let owner = Owner(Some(("link", l.name.clone())));
    let ln = line(doc, el);
    let i = &l.inertial;
    let m = i.mass.value;
    let t = [
        i.inertia.ixx,
        i.inertia.ixy,
        i.inertia.ixz,
        i.inertia.iyy,
        i.inertia.iyz,
        i.inertia.izz,
    ];
    let mass_line = child_element(el, "mass").map_or(ln, |n| line(doc, n));
    let inertia_line = child_element(el, "inertia").map_or(ln, |n| line(doc, n));
    if !(m.is_finite() && m >= 0.0) {
        return Err(non_physical(
            "mass",
            &owner,
            "value",
            m,
            "the mass must be non-negative and finite",
            mass_line,
        ));
    }
    let mat = nalgebra::Matrix3::new(t[0], t[1], t[2], t[1], t[3], t[4], t[2], t[4], t[5]);
    if m == 0.0 {
        if t.iter().any(|v| *v != 0.0) {
            return Err(LoadError::NonPhysical {
                element: "inertia".into(),
                owner,
                attribute: "ixx".into(),
                value: format!("{t:?}"),
                reason: "a massless body cannot have rotary inertia".into(),
                line: inertia_line,
            });
        }
    } else {
        let eig = mat.symmetric_eigenvalues();
        let (e0, e1, e2) = (eig[0], eig[1], eig[2]);
        let tol = 1e-9 * (e0.abs() + e1.abs() + e2.abs());
        let pd = e0 > 0.0 && e1 > 0.0 && e2 > 0.0;
        let triangle = e0 + e1 >= e2 - tol && e1 + e2 >= e0 - tol && e0 + e2 >= e1 - tol;
        if !(pd && triangle) {
            let reason = if pd {
                "the principal moments violate the triangle inequality (no rigid body has them)"
                    .to_string()
            } else {
                format!(
                    "the inertia tensor is not positive definite (principal moments {e0:.3e}, {e1:.3e}, {e2:.3e})"
                )
            };
            return Err(LoadError::NonPhysical {
                element: "inertia".into(),
                owner,
                attribute: "ixx".into(),
                value: format!("{t:?}"),
                reason,
                line: inertia_line,
            });
        }
    }
    Ok(Some(Inertial {
        origin: Origin {
            xyz: *i.origin.xyz,
            rpy: *i.origin.rpy,
        },
        mass: m,
        inertia: t,
    }))
}

/// One flex element with its allowed attributes checked.
struct Elem<'a, 'i> {
    node: Node<'a, 'i>,
    owner: Owner,
    line: u32,
}

impl<'a, 'i> Elem<'a, 'i> {
    fn new(
        doc: &Document<'i>,
        node: Node<'a, 'i>,
        owner: Owner,
        allowed: &[&str],
    ) -> Result<Self, LoadError> {
        let e = Self {
            node,
            owner,
            line: line(doc, node),
        };
        for a in node.attributes() {
            if a.namespace().is_some() || !allowed.contains(&a.name()) {
                return Err(LoadError::UnknownAttribute {
                    element: e.name(),
                    attribute: attribute_display(&a),
                    suggestion: nearest(a.name(), allowed.iter().copied()),
                    line: e.line,
                });
            }
        }
        if let Some(c) = node.children().find(|c| c.is_element()) {
            return Err(unknown_element(doc, c, c.tag_name().name(), &e.name(), &[]));
        }
        Ok(e)
    }
    fn name(&self) -> String {
        format!("flex:{}", self.node.tag_name().name())
    }
    fn required_str(&self, attr: &str) -> Result<&'a str, LoadError> {
        self.node
            .attribute(attr)
            .ok_or_else(|| LoadError::MissingAttribute {
                element: self.name(),
                owner: self.owner.clone(),
                attribute: attr.into(),
                line: self.line,
            })
    }
    fn parse_f64(&self, attr: &str, text: &str) -> Result<f64, LoadError> {
        text.trim()
            .parse::<f64>()
            .map_err(|_| self.invalid(attr, text, "a number"))
    }
    fn invalid(&self, attr: &str, text: &str, expected: &str) -> LoadError {
        LoadError::InvalidValue {
            element: self.name(),
            owner: self.owner.clone(),
            attribute: attr.into(),
            value: text.into(),
            expected: expected.into(),
            line: self.line,
        }
    }
    fn required_f64(&self, attr: &str) -> Result<f64, LoadError> {
        let t = self.required_str(attr)?;
        self.parse_f64(attr, t)
    }
    fn optional_f64(&self, attr: &str) -> Result<Option<f64>, LoadError> {
        self.node
            .attribute(attr)
            .map(|t| self.parse_f64(attr, t))
            .transpose()
    }
    fn optional_usize(&self, attr: &str) -> Result<Option<usize>, LoadError> {
        self.node
            .attribute(attr)
            .map(|t| {
                t.trim()
                    .parse::<usize>()
                    .map_err(|_| self.invalid(attr, t, "a non-negative integer"))
            })
            .transpose()
    }
    fn check(&self, attr: &str, value: f64, ok: bool, reason: &str) -> Result<f64, LoadError> {
        if ok {
            Ok(value)
        } else {
            Err(non_physical(
                &self.name(),
                &self.owner,
                attr,
                value,
                reason,
                self.line,
            ))
        }
    }
    fn positive(&self, attr: &str, value: f64) -> Result<f64, LoadError> {
        self.check(
            attr,
            value,
            value.is_finite() && value > 0.0,
            "must be positive and finite",
        )
    }
    fn non_negative(&self, attr: &str, value: f64) -> Result<f64, LoadError> {
        self.check(
            attr,
            value,
            value.is_finite() && value >= 0.0,
            "must be non-negative and finite",
        )
    }
    fn finite(&self, attr: &str, value: f64) -> Result<f64, LoadError> {
        self.check(attr, value, value.is_finite(), "must be finite")
    }
    fn required_positive(&self, attr: &str) -> Result<f64, LoadError> {
        let v = self.required_f64(attr)?;
        self.positive(attr, v)
    }
    fn optional_non_negative(&self, attr: &str, default: f64) -> Result<f64, LoadError> {
        let v = self.optional_f64(attr)?.unwrap_or(default);
        self.non_negative(attr, v)
    }
}

fn parse_beam(doc: &Document, node: Node, link: &str) -> Result<BeamDescription, LoadError> {
    let owner = Owner(Some(("link", link.to_string())));
    let ln = line(doc, node);
    // The beam element has children, so check its attributes directly.
    const BEAM_ATTRS: &[&str] = &["length", "modes", "modes_w", "modes_v", "basis"];
    for a in node.attributes() {
        if a.namespace().is_some() || !BEAM_ATTRS.contains(&a.name()) {
            return Err(LoadError::UnknownAttribute {
                element: "flex:beam".into(),
                attribute: attribute_display(&a),
                suggestion: nearest(a.name(), BEAM_ATTRS.iter().copied()),
                line: ln,
            });
        }
    }
    let e = Elem {
        node,
        owner: owner.clone(),
        line: ln,
    };
    let length = e.required_positive("length")?;
    let modes = e.optional_usize("modes")?.unwrap_or(2);
    let modes_w = e.optional_usize("modes_w")?.unwrap_or(modes);
    let modes_v = e.optional_usize("modes_v")?.unwrap_or(modes);
    for (attr, n) in [("modes_w", modes_w), ("modes_v", modes_v)] {
        if n > MAX_MODES {
            return Err(e.invalid(attr, &n.to_string(), &format!("at most {MAX_MODES} modes")));
        }
    }
    let basis = match node.attribute("basis").unwrap_or("clamped-free") {
        "clamped-free" => BasisKind::ClampedFree,
        "clamped-tip-mass" => BasisKind::ClampedTipMass,
        other => return Err(e.invalid("basis", other, "`clamped-free` or `clamped-tip-mass`")),
    };
    let mut material = None;
    let mut section = None;
    let mut damping = None;
    for child in flex_children(node) {
        let cl = line(doc, child);
        let dup = |seen: bool, name: &str| {
            if seen {
                Err(LoadError::Duplicate {
                    what: "element",
                    name: name.into(),
                    line: cl,
                })
            } else {
                Ok(())
            }
        };
        match child.tag_name().name() {
            "material" => {
                dup(material.is_some(), "flex:material")?;
                let m = Elem::new(doc, child, owner.clone(), &["youngs_modulus", "density"])?;
                material = Some((
                    m.required_positive("youngs_modulus")?,
                    m.required_positive("density")?,
                ));
            }
            "rectangle" => {
                dup(section.is_some(), "flex:rectangle")?;
                let r = Elem::new(doc, child, owner.clone(), &["along_y", "along_z"])?;
                section = Some(SectionSpec::Rectangle {
                    along_y: r.required_positive("along_y")?,
                    along_z: r.required_positive("along_z")?,
                });
            }
            "section" => {
                dup(section.is_some(), "flex:section")?;
                let s = Elem::new(
                    doc,
                    child,
                    owner.clone(),
                    &["area", "i_y", "i_z", "torsion"],
                )?;
                let torsion = s
                    .optional_f64("torsion")?
                    .map(|t| s.positive("torsion", t))
                    .transpose()?;
                section = Some(SectionSpec::General {
                    area: s.required_positive("area")?,
                    i_y: s.required_positive("i_y")?,
                    i_z: s.required_positive("i_z")?,
                    torsion,
                });
            }
            "damping" => {
                dup(damping.is_some(), "flex:damping")?;
                let d = Elem::new(doc, child, owner.clone(), &["w", "v"])?;
                let list = |attr: &'static str, modes: usize| -> Result<Vec<f64>, LoadError> {
                    let Some(text) = child.attribute(attr) else {
                        return Ok(vec![0.0; modes]);
                    };
                    let vals = text
                        .split_whitespace()
                        .map(|t| d.parse_f64(attr, t).and_then(|v| d.non_negative(attr, v)))
                        .collect::<Result<Vec<f64>, _>>()?;
                    match vals.len() {
                        1 => Ok(vec![vals[0]; modes]),
                        n if n == modes => Ok(vals),
                        given => Err(LoadError::ModeListLength {
                            link: link.to_string(),
                            plane: attr,
                            given,
                            modes,
                            line: cl,
                        }),
                    }
                };
                damping = Some((list("w", modes_w)?, list("v", modes_v)?));
            }
            other => {
                return Err(unknown_element(
                    doc,
                    child,
                    other,
                    "flex:beam",
                    &["material", "rectangle", "section", "damping"],
                ));
            }
        }
    }
    let Some((youngs_modulus, density)) = material else {
        return Err(LoadError::MissingElement {
            element: "flex:beam".into(),
            owner,
            child: "flex:material".into(),
            line: ln,
        });
    };
    let Some(section) = section else {
        return Err(LoadError::MissingElement {
            element: "flex:beam".into(),
            owner,
            child: "flex:rectangle or flex:section".into(),
            line: ln,
        });
    };
    let (damping_w, damping_v) =
        damping.unwrap_or_else(|| (vec![0.0; modes_w], vec![0.0; modes_v]));
    Ok(BeamDescription {
        length,
        modes_w,
        modes_v,
        basis,
        youngs_modulus,
        density,
        section,
        damping_w,
        damping_v,
        line: ln,
    })
}

fn parse_strain_gauge(
    doc: &Document,
    node: Node,
    link: &str,
    beam: &BeamDescription,
) -> Result<Sensor, LoadError> {
    let e = Elem::new(
        doc,
        node,
        Owner(Some(("link", link.to_string()))),
        &["name", "station", "face", "offset", "gauge_factor"],
    )?;
    let name = e.required_str("name")?.to_string();
    let station = e.required_f64("station")?;
    e.check(
        "station",
        station,
        station.is_finite()
            && station >= -1e-9 * beam.length.max(1.0)
            && station <= beam.length * (1.0 + 1e-9) + 1e-9,
        &format!(
            "the station must lie on the beam, 0 ≤ x ≤ {} m",
            beam.length
        ),
    )?;
    let face_text = e.required_str("face")?;
    let face = match face_text {
        "+y" => Face::PlusY,
        "-y" => Face::MinusY,
        "+z" => Face::PlusZ,
        "-z" => Face::MinusZ,
        other => return Err(e.invalid("face", other, "`+y`, `-y`, `+z` or `-z`")),
    };
    let offset = match (e.optional_f64("offset")?, beam.section) {
        (Some(o), _) => e.positive("offset", o)?,
        (None, SectionSpec::Rectangle { along_y, along_z }) => {
            0.5 * if matches!(face, Face::PlusY | Face::MinusY) {
                along_y
            } else {
                along_z
            }
        }
        (None, SectionSpec::General { .. }) => {
            return Err(LoadError::MissingAttribute {
                element: e.name(),
                owner: e.owner.clone(),
                attribute: "offset".into(),
                line: e.line,
            });
        }
    };
    let gauge_factor = e.optional_f64("gauge_factor")?.unwrap_or(2.0);
    e.finite("gauge_factor", gauge_factor)?;
    Ok(Sensor::StrainGauge {
        name,
        link: link.to_string(),
        station,
        face,
        offset,
        gauge_factor,
    })
}

fn parse_actuator(
    doc: &Document,
    node: Node,
    owner: &Owner,
) -> Result<(Actuator, f64, f64), LoadError> {
    let e = Elem::new(
        doc,
        node,
        owner.clone(),
        &[
            "type",
            "torque_constant",
            "resistance",
            "inductance",
            "rotor_inertia",
            "gear_ratio",
            "viscous_friction",
            "coulomb_friction",
        ],
    )?;
    let viscous = e.optional_non_negative("viscous_friction", 0.0)?;
    let coulomb = e.optional_non_negative("coulomb_friction", 0.0)?;
    let actuator = match e.required_str("type")? {
        "torque" => {
            for attr in [
                "torque_constant",
                "resistance",
                "inductance",
                "rotor_inertia",
                "gear_ratio",
            ] {
                if node.attribute(attr).is_some() {
                    return Err(e.invalid(
                        attr,
                        node.attribute(attr).unwrap_or(""),
                        "no motor data on a `torque` actuator (use type=\"dc_motor\")",
                    ));
                }
            }
            Actuator::Torque
        }
        "dc_motor" => Actuator::DcMotor {
            torque_constant: e.required_positive("torque_constant")?,
            resistance: e.required_positive("resistance")?,
            inductance: e.optional_non_negative("inductance", 0.0)?,
            rotor_inertia: e.optional_non_negative("rotor_inertia", 0.0)?,
            gear_ratio: {
                let g = e.optional_f64("gear_ratio")?.unwrap_or(1.0);
                e.positive("gear_ratio", g)?
            },
        },
        other => return Err(e.invalid("type", other, "`torque` or `dc_motor`")),
    };
    Ok((actuator, viscous, coulomb))
}
