//! The standard URDF part, checked with positions (urdf-rs's own errors carry none), and the inertial
//! data of a link.

use super::positions::{child_element, fmt_value, line, non_physical};
use crate::model::description::*;
use crate::model::error::{LoadError, Owner};
use crate::model::warning::LoadWarning;
use crate::suggest::nearest;
use roxmltree::{Document, Node};
use std::collections::HashMap;

/// (attribute, number of values, required)
type Attrs = &'static [(&'static str, usize, bool)];
/// The numeric attributes of each standard element.
const FIELDS: &[(&str, Attrs)] = &[
    (
        "origin",
        &[
            ("xyz", 3, false),
            ("rpy", 3, false),
            ("quat_xyzw", 4, false),
        ],
    ),
    ("axis", &[("xyz", 3, true)]),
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
            ("velocity", 1, true),
        ],
    ),
    ("dynamics", &[("damping", 1, false), ("friction", 1, false)]),
    ("mimic", &[("multiplier", 1, false), ("offset", 1, false)]),
    ("box", &[("size", 3, true)]),
    ("cylinder", &[("radius", 1, true), ("length", 1, true)]),
    ("sphere", &[("radius", 1, true)]),
    ("mesh", &[("scale", 3, false)]),
    ("color", &[("rgba", 4, true)]),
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
/// Elements of which URDF allows one per parent.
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
/// The joint types of URDF.
const JOINT_TYPES: &[&str] = &[
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
];

/// The children URDF allows under each standard element (the URDF XML specification). The loader does not
/// look inside an element without an entry: leaves, and `<transmission>`, `<gazebo>`, `<sensor>` and
/// `<model_state>`, which describe things other than the multibody. A child not listed under a standard
/// parent is outside URDF: ignored, with a warning.
const CHILDREN: &[(&str, &[&str])] = &[
    (
        "robot",
        &[
            "link",
            "joint",
            "material",
            "transmission",
            "gazebo",
            "sensor",
            "model_state",
        ],
    ),
    ("link", &["inertial", "visual", "collision"]),
    ("inertial", &["origin", "mass", "inertia"]),
    ("visual", &["origin", "geometry", "material"]),
    ("collision", &["origin", "geometry"]),
    ("geometry", &["box", "cylinder", "sphere", "mesh"]),
    ("material", &["color", "texture"]),
    (
        "joint",
        &[
            "origin",
            "parent",
            "child",
            "axis",
            "calibration",
            "dynamics",
            "limit",
            "mimic",
            "safety_controller",
        ],
    ),
];
/// Text attributes urdf-rs requires (numeric ones are in [`FIELDS`]).
const REQUIRED_TEXT: &[(&str, &str)] = &[
    ("mesh", "filename"),
    ("material", "name"),
    ("mimic", "joint"),
];
/// Child elements required under a standard element (beyond a joint's `<parent>` and `<child>`).
const REQUIRED_CHILD: &[(&str, &str)] = &[
    ("inertial", "mass"),
    ("inertial", "inertia"),
    ("visual", "geometry"),
    ("collision", "geometry"),
];

/// Elements outside URDF, by (parent, element): the first one's owner and line, and their count.
type Foreign = Vec<((String, String), Owner, u32, usize)>;

/// Checks the standard URDF part with positions, because urdf-rs's own errors carry none: required
/// attributes and elements, numeric attributes (count and finiteness), single elements given twice, joint
/// types, `rpy` together with `quat_xyzw`, and limits. Returns the warnings for elements outside URDF
/// (one per element name and parent name, naming the first), in file order.
pub(super) fn check_standard_values(
    doc: &Document,
    robot: Node,
) -> Result<Vec<LoadWarning>, LoadError> {
    let mut foreign = Foreign::new();
    for top in robot.children().filter(|n| n.is_element()) {
        if top.tag_name().namespace().is_some() {
            continue;
        }
        let kind = top.tag_name().name();
        if !children_of("robot").contains(&kind) {
            note_foreign(doc, top, "robot", &Owner::default(), &mut foreign);
            continue;
        }
        let owner = match kind {
            "link" | "joint" => {
                let Some(name) = top.attribute("name") else {
                    return Err(LoadError::MissingAttribute {
                        element: kind.into(),
                        owner: Owner::default(),
                        attribute: "name".into(),
                        line: line(doc, top),
                    });
                };
                Owner(Some((
                    if kind == "link" { "link" } else { "joint" },
                    name.to_string(),
                )))
            }
            "material" => Owner::default(),
            _ => continue,
        };
        if kind == "joint" {
            check_joint_elements(doc, top, &owner)?;
        }
        check_element(doc, top, &owner, &mut foreign)?;
    }
    foreign.sort_by_key(|f| f.2);
    Ok(foreign
        .into_iter()
        .map(
            |((parent, element), owner, line, count)| LoadWarning::NonStandardElement {
                element,
                parent,
                owner,
                count,
                line,
            },
        )
        .collect())
}

/// The children URDF allows under `element` (none for a leaf).
fn children_of(element: &str) -> &'static [&'static str] {
    CHILDREN
        .iter()
        .find(|(e, _)| *e == element)
        .map_or(&[], |(_, c)| c)
}

/// Counts an element outside URDF under `parent`.
fn note_foreign(doc: &Document, n: Node, parent: &str, owner: &Owner, foreign: &mut Foreign) {
    let key = (parent.to_string(), n.tag_name().name().to_string());
    match foreign.iter_mut().find(|f| f.0 == key) {
        Some(f) => f.3 += 1,
        None => foreign.push((key, owner.clone(), line(doc, n), 1)),
    }
}

/// Checks a standard element `n` and, recursively, its standard children; notes the others.
fn check_element(
    doc: &Document,
    n: Node,
    owner: &Owner,
    foreign: &mut Foreign,
) -> Result<(), LoadError> {
    let ename = n.tag_name().name();
    check_single(doc, n, owner)?;
    check_numbers(doc, n, owner)?;
    check_origin_and_limit(doc, n, owner)?;
    for (e, attr) in REQUIRED_TEXT {
        if *e == ename && n.attribute(*attr).is_none() {
            return Err(LoadError::MissingAttribute {
                element: ename.into(),
                owner: owner.clone(),
                attribute: (*attr).into(),
                line: line(doc, n),
            });
        }
    }
    for (e, required) in REQUIRED_CHILD {
        if *e == ename && child_element(n, required).is_none() {
            return Err(LoadError::MissingElement {
                element: ename.into(),
                owner: owner.clone(),
                child: (*required).into(),
                line: line(doc, n),
            });
        }
    }
    let allowed = children_of(ename);
    if allowed.is_empty() {
        return Ok(());
    }
    for c in n
        .children()
        .filter(|c| c.is_element() && c.tag_name().namespace().is_none())
    {
        if allowed.contains(&c.tag_name().name()) {
            check_element(doc, c, owner, foreign)?;
        } else {
            note_foreign(doc, c, ename, owner, foreign);
        }
    }
    Ok(())
}

/// A joint's `<parent>` and `<child>` with their links, and its type.
fn check_joint_elements(doc: &Document, top: Node, owner: &Owner) -> Result<(), LoadError> {
    for (child, attr) in [("parent", "link"), ("child", "link")] {
        match child_element(top, child) {
            None => {
                return Err(LoadError::MissingElement {
                    element: "joint".into(),
                    owner: owner.clone(),
                    child: child.into(),
                    line: line(doc, top),
                });
            }
            Some(c) if c.attribute(attr).is_none() => {
                return Err(LoadError::MissingAttribute {
                    element: child.into(),
                    owner: owner.clone(),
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
                owner: owner.clone(),
                attribute: "type".into(),
                line: line(doc, top),
            });
        }
        Some(t) if !JOINT_TYPES.contains(&t) => {
            return Err(LoadError::InvalidValue {
                element: "joint".into(),
                owner: owner.clone(),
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
    Ok(())
}

/// An element of which URDF allows one per parent is not given twice.
fn check_single(doc: &Document, n: Node, owner: &Owner) -> Result<(), LoadError> {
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
                name: format!("<{ename}>{owner}"),
                line: line(doc, n),
            });
        }
    }
    Ok(())
}

/// The numeric attributes of a standard element: present when required, each the right number of finite
/// values.
fn check_numbers(doc: &Document, n: Node, owner: &Owner) -> Result<(), LoadError> {
    let ename = n.tag_name().name();
    let Some((_, attrs)) = FIELDS.iter().find(|(e, _)| *e == ename) else {
        return Ok(());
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
        let ok = values.len() == *count && values.iter().all(|v| v.is_some_and(f64::is_finite));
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
    Ok(())
}

/// `<origin>` has either `rpy` or a nonzero `quat_xyzw`; `<limit>` has non-negative effort and velocity and
/// lower ≤ upper.
fn check_origin_and_limit(doc: &Document, n: Node, owner: &Owner) -> Result<(), LoadError> {
    let ename = n.tag_name().name();
    if ename == "origin" && n.attribute("rpy").is_some() && n.attribute("quat_xyzw").is_some() {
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
                    owner,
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
                owner,
                "lower",
                lo,
                &format!("exceeds the upper limit {}", fmt_value(hi)),
                line(doc, n),
            ));
        }
    }
    Ok(())
}

/// Elements by name.
pub(super) type Nodes<'a, 'i> = HashMap<String, Node<'a, 'i>>;

/// The `<link>` and `<joint>` elements by name (for their lines), each name given once.
pub(super) fn element_nodes<'a, 'i>(
    doc: &Document<'i>,
    robot: Node<'a, 'i>,
) -> Result<(Nodes<'a, 'i>, Nodes<'a, 'i>), LoadError> {
    let mut link_nodes = Nodes::new();
    let mut joint_nodes = Nodes::new();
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
                line: line(doc, n),
            });
        }
    }
    Ok((link_nodes, joint_nodes))
}

/// A joint's standard part (its kind, axis, origin on the parent's beam, limits and friction), without
/// the `flex:` children.
pub(super) fn joint_description(
    doc: &Document,
    node: Node,
    j: &urdf_rs::Joint,
    beams: &HashMap<&str, &BeamDescription>,
) -> Result<JointDescription, LoadError> {
    let ln = line(doc, node);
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
        let axis_line = child_element(node, "axis").map_or(ln, |a| line(doc, a));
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
    let (viscous, coulomb) = j
        .dynamics
        .as_ref()
        .map_or((0.0, 0.0), |d| (d.damping, d.friction));
    for (attr, v) in [("damping", viscous), ("friction", coulomb)] {
        if !(v.is_finite() && v >= 0.0) {
            let dl = child_element(node, "dynamics").map_or(ln, |d| line(doc, d));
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
    Ok(JointDescription {
        name: j.name.clone(),
        kind,
        parent: j.parent.link.clone(),
        child: j.child.link.clone(),
        origin,
        axis,
        limits,
        actuator: None,
        viscous_friction: viscous,
        coulomb_friction: coulomb,
        line: ln,
    })
}
