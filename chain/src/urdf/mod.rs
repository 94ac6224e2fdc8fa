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
use crate::model::tip_body::{TipLoad, joint_stations, tip_body};
use flexlink::BasisKind;
use roxmltree::Document;
use std::collections::{HashMap, HashSet};
use std::path::Path;

mod extension;
mod flexible_inertial;
mod positions;
mod standard;

use extension::{check_namespaces, joint_extension, link_extension};
use flexible_inertial::attachment_of;
pub use flexible_inertial::{FlexibleInertial, flexible_inertials};
use positions::{line, xml_normalize};
use standard::{check_standard_values, element_nodes, inertial_of, joint_description};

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
    let doc = parse_document(text)?;
    let robot = doc.root_element();
    check_namespaces(&doc)?;
    check_standard_values(&doc, robot)?;
    let urdf = read_urdf(text)?;
    let (link_nodes, joint_nodes) = element_nodes(&doc, robot)?;
    let mut links = Vec::with_capacity(urdf.links.len());
    let mut beams = Vec::with_capacity(urdf.links.len());
    let mut sensors = Vec::new();
    for l in &urdf.links {
        let node = *link_nodes.get(&l.name).ok_or_else(|| LoadError::Urdf {
            message: format!("link `{}` read by urdf-rs has no <link> element", l.name),
        })?;
        let mut frames = Vec::new();
        let beam = link_extension(&doc, node, &l.name, &mut sensors, &mut frames)?;
        // A flexible link's <inertial> is its rigid limit: the link's own body is what the beam leaves.
        let inertial = match &beam {
            Some(b) => attachment_of(&doc, node, l, b)?,
            None => inertial_of(&doc, node, l)?,
        };
        beams.push(beam);
        links.push(LinkDescription {
            name: l.name.clone(),
            inertial,
            beam: None,
            frames,
            line: line(&doc, node),
        });
    }
    let mut frame_names: HashSet<&str> = links.iter().map(|l| l.name.as_str()).collect();
    for f in links.iter().flat_map(|l| &l.frames) {
        if !frame_names.insert(&f.name) {
            return Err(LoadError::Duplicate {
                what: "frame or link name",
                name: f.name.clone(),
                line: f.line,
            });
        }
    }
    let beam_of: HashMap<&str, &BeamDescription> = links
        .iter()
        .zip(&beams)
        .filter_map(|(l, b)| b.as_ref().map(|b| (l.name.as_str(), b)))
        .collect();
    let mut joints = Vec::with_capacity(urdf.joints.len());
    for j in &urdf.joints {
        let node = *joint_nodes.get(&j.name).ok_or_else(|| LoadError::Urdf {
            message: format!("joint `{}` read by urdf-rs has no <joint> element", j.name),
        })?;
        let mut joint = joint_description(&doc, node, j, &beam_of)?;
        joint_extension(&doc, node, &mut joint, &mut sensors)?;
        joints.push(joint);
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
    for (l, b) in links.iter().zip(&mut beams) {
        if let Some(b) = b
            && b.corrections == CorrectionSet::Joints
        {
            b.correction_stations = joint_stations(&joints, &l.name, b);
        }
    }
    let graph = KinematicGraph::build(&links, &beams, &joints)?;
    build_flexible_links(&mut links, beams, &joints, &graph)?;
    Ok(RobotDescription {
        name: urdf.name,
        links,
        joints,
        sensors: sensors.into_iter().map(|(s, _)| s).collect(),
        graph,
    })
}

/// Resolves each beam's tip body (for a clamped-tip-mass basis) from the tree and builds its flexible link.
/// A clamped-tip-mass beam whose tip carries nothing gets the clamped-free basis (the same shapes).
fn build_flexible_links(
    links: &mut [LinkDescription],
    beams: Vec<Option<BeamDescription>>,
    joints: &[JointDescription],
    graph: &KinematicGraph,
) -> Result<(), LoadError> {
    let tips: Vec<Option<TipLoad>> = beams
        .iter()
        .enumerate()
        .map(|(i, b)| match b {
            Some(b) if b.basis == BasisKind::ClampedTipMass => {
                Some(tip_body(links, &beams, joints, graph, i))
            }
            _ => None,
        })
        .collect();
    for ((l, b), tip) in links.iter_mut().zip(beams).zip(tips) {
        if let Some(mut b) = b {
            // A tip that carries nothing: the loaded modes are the clamped-free ones, computed as such.
            if tip.is_some_and(|t| {
                t.body == flexlink::TipBody::default() && (b.modes_t == 0 || t.axial_inertia == 0.0)
            }) {
                b.basis = BasisKind::ClampedFree;
            }
            let tip = tip.filter(|_| b.basis == BasisKind::ClampedTipMass);
            b.tip_body = tip.map(|t| t.body);
            b.tip_inertia_t = tip.filter(|_| b.modes_t > 0).map(|t| t.axial_inertia);
            let line = b.line;
            l.beam = Some(Beam::new(b).map_err(|source| LoadError::Model {
                link: l.name.clone(),
                source,
                line,
            })?);
        }
    }
    Ok(())
}

/// The XML document, with a `<robot name="…">` root.
pub(super) fn parse_document(text: &str) -> Result<Document<'_>, LoadError> {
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
    Ok(doc)
}

/// urdf-rs's reading of the standard part, its names normalised as roxmltree normalises attribute values.
pub(super) fn read_urdf(text: &str) -> Result<urdf_rs::Robot, LoadError> {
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
    Ok(urdf)
}
