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
mod inertial;
mod positions;
mod standard;

use crate::model::warning::LoadWarning;
use extension::{check_namespaces, joint_extension, link_extension};
use flexible_inertial::attachment_of;
pub use flexible_inertial::{FlexibleInertial, flexible_inertials};
use inertial::inertial_of;
use positions::{child_element, line, xml_normalize};
use standard::{check_standard_values, element_nodes, joint_description};

/// The extension's XML namespace.
pub const NAMESPACE: &str = "urn:flexrobot:urdf:1";

/// How a robot file is read (`docs/urdf-extension.md`, "Loading existing URDF files").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub struct LoadOptions {
    /// Every [`LoadWarning`] is an error ([`LoadError::Strict`]): the file must be standard, physical URDF
    /// plus the extension. Off by default.
    pub strict: bool,
    /// The joints' standard `<dynamics damping friction>` enter the model (viscous friction in the
    /// dynamics, Coulomb friction in the simulation). On by default; off reads the file as standard
    /// rigid-body tools do, which ignore them. Friction of a `<flex:actuator>` is kept either way.
    pub joint_dynamics: bool,
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions {
            strict: false,
            joint_dynamics: true,
        }
    }
}

impl LoadOptions {
    /// The default options with `strict` set.
    pub fn strict(mut self, strict: bool) -> Self {
        self.strict = strict;
        self
    }
    /// The default options with `joint_dynamics` set.
    pub fn joint_dynamics(mut self, on: bool) -> Self {
        self.joint_dynamics = on;
        self
    }
}

/// Loads and validates a robot from an extended-URDF file, with the default [`LoadOptions`].
///
/// # Errors
/// [`LoadError`] naming the element, the link or joint, the attribute and the line.
pub fn from_file(path: impl AsRef<Path>) -> Result<RobotDescription, LoadError> {
    from_file_with(path, &LoadOptions::default())
}

/// Loads and validates a robot from an extended-URDF file. A `<robot>` without a name takes the file's
/// stem. The warnings are [`RobotDescription::warnings`].
///
/// # Errors
/// [`LoadError`] naming the element, the link or joint, the attribute and the line.
pub fn from_file_with(
    path: impl AsRef<Path>,
    options: &LoadOptions,
) -> Result<RobotDescription, LoadError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|source| LoadError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let stem = path
        .file_stem()
        .map_or_else(|| "robot".into(), |s| s.to_string_lossy().into_owned());
    load(&text, &stem, options)
}

/// Loads and validates a robot from extended-URDF text, with the default [`LoadOptions`]. A plain URDF (no
/// extension) loads as a rigid robot.
///
/// # Errors
/// [`LoadError`] naming the element, the link or joint, the attribute and the line.
pub fn from_str(text: &str) -> Result<RobotDescription, LoadError> {
    from_str_with(text, &LoadOptions::default())
}

/// Loads and validates a robot from extended-URDF text. A `<robot>` without a name is called `robot`.
/// The warnings are [`RobotDescription::warnings`].
///
/// # Errors
/// [`LoadError`] naming the element, the link or joint, the attribute and the line.
pub fn from_str_with(text: &str, options: &LoadOptions) -> Result<RobotDescription, LoadError> {
    load(text, "robot", options)
}

fn load(
    text: &str,
    fallback_name: &str,
    options: &LoadOptions,
) -> Result<RobotDescription, LoadError> {
    let doc = parse_document(text)?;
    let robot = doc.root_element();
    check_namespaces(&doc)?;
    let mut warnings = Vec::new();
    let name = match robot.attribute("name") {
        Some(n) => n.to_string(),
        None => {
            warnings.push(LoadWarning::UnnamedRobot {
                name: fallback_name.into(),
                line: line(&doc, robot),
            });
            fallback_name.into()
        }
    };
    warnings.extend(check_standard_values(&doc, robot)?);
    let mut urdf = read_urdf(text, &doc)?;
    if urdf.links.is_empty() {
        return Err(LoadError::MissingElement {
            element: "robot".into(),
            owner: Owner::default(),
            child: "link".into(),
            line: line(&doc, robot),
        });
    }
    if !options.joint_dynamics {
        for j in &mut urdf.joints {
            j.dynamics = None;
        }
    }
    let (link_nodes, joint_nodes) = element_nodes(&doc, robot)?;
    let mut links = Vec::with_capacity(urdf.links.len());
    let mut beams = Vec::with_capacity(urdf.links.len());
    let mut sensors = Vec::new();
    for l in &urdf.links {
        let node = *link_nodes.get(&l.name).ok_or_else(|| LoadError::Urdf {
            message: format!("link `{}` read by urdf-rs has no <link> element", l.name),
            line: line(&doc, robot),
        })?;
        let mut frames = Vec::new();
        let beam = link_extension(&doc, node, &l.name, &mut sensors, &mut frames)?;
        // A flexible link's <inertial> is its rigid limit: the link's own body is what the beam leaves.
        let inertial = match &beam {
            Some(b) => {
                if child_element(node, "inertial").is_none() {
                    warnings.push(LoadWarning::FlexibleWithoutInertial {
                        link: l.name.clone(),
                        line: line(&doc, node),
                    });
                }
                attachment_of(&doc, node, l, b)?
            }
            None => inertial_of(&doc, node, l, &mut warnings)?,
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
            line: line(&doc, robot),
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
    if options.strict
        && let Some(w) = warnings.first()
    {
        return Err(LoadError::Strict { warning: w.clone() });
    }
    Ok(RobotDescription {
        name,
        links,
        joints,
        sensors: sensors.into_iter().map(|(s, _)| s).collect(),
        graph,
        warnings,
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

/// The XML document, with a `<robot>` root.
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
    Ok(doc)
}

/// urdf-rs's reading of the standard part, its names normalised as roxmltree normalises attribute values.
/// A `<texture>` without `filename` (valid URDF: a material's texture is optional, and the multibody does
/// not use materials) is blanked out of the text first, because urdf-rs requires the attribute; so are
/// the comments and the elements of other namespaces (the `flex:` extension) that hold no standard
/// element, which urdf-rs would only parse, write back and parse again to skip them (two passes of its
/// own over the text). Blanking keeps every line break, so lines stay where they were. An error of
/// urdf-rs gets the line of the element it names ([`urdf_error_line`]).
pub(super) fn read_urdf(text: &str, doc: &Document) -> Result<urdf_rs::Robot, LoadError> {
    let standard = |n: &roxmltree::Node| n.is_element() && n.tag_name().namespace().is_none();
    let bare: Vec<std::ops::Range<usize>> = doc
        .descendants()
        .filter(|n| {
            (standard(n) && n.tag_name().name() == "texture" && n.attribute("filename").is_none())
                || n.is_comment()
                || (n.is_element() && !standard(n) && !n.descendants().any(|d| standard(&d)))
        })
        .map(|n| n.range())
        .collect();
    let read = |t: &str| {
        urdf_rs::read_from_string(t).map_err(|e| {
            let message = e.to_string();
            LoadError::Urdf {
                line: urdf_error_line(doc, &message),
                message,
            }
        })
    };
    let mut urdf = if bare.is_empty() {
        read(text)?
    } else {
        let mut blanked = text.as_bytes().to_vec();
        for r in bare {
            for b in &mut blanked[r] {
                if *b != b'\n' {
                    *b = b' ';
                }
            }
        }
        // Whole elements were replaced by ASCII spaces, so the text is still UTF-8.
        read(&String::from_utf8_lossy(&blanked))?
    };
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

/// The line of the element a urdf-rs message points at: the first element named in an "unknown variant"
/// message, the first standard element lacking the attribute of a "missing field" message, else
/// `<robot>`'s line. The standard checks catch the errors urdf-rs is known to make first, with their
/// exact place; this is the fallback that keeps a line on every message.
fn urdf_error_line(doc: &Document, message: &str) -> u32 {
    let quoted = |key: &str| {
        message
            .split_once(key)
            .and_then(|(_, rest)| rest.split('`').nth(1))
            .map(str::to_string)
    };
    let standard = |n: &roxmltree::Node| n.is_element() && n.tag_name().namespace().is_none();
    let found = if let Some(v) = quoted("unknown variant") {
        doc.descendants()
            .find(|n| standard(n) && n.tag_name().name() == v)
    } else if let Some(f) = quoted("missing field") {
        doc.descendants().find(|n| {
            standard(n)
                && n.attribute(f.as_str()).is_none()
                && !n
                    .children()
                    .any(|c| standard(&c) && c.tag_name().name() == f)
                && doc.descendants().any(|o| {
                    standard(&o)
                        && o.tag_name() == n.tag_name()
                        && o.attribute(f.as_str()).is_some()
                })
        })
    } else {
        None
    };
    line(doc, found.unwrap_or_else(|| doc.root_element()))
}
