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
use flexlink::FlexibleLink;
use roxmltree::{Document, Node};
use std::collections::{HashMap, HashSet};
use std::path::Path;

mod extension;
mod positions;
mod standard;

use extension::{check_namespaces, parse_actuator, parse_beam, parse_strain_gauge};
use positions::{
    Elem, child_element, flex_children, line, non_physical, unknown_element, xml_normalize,
};
use standard::{check_standard_values, inertial_of};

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
