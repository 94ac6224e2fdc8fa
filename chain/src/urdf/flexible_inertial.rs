//! A flexible link's standard `<inertial>`: the link's rigid limit, split into the beam and the attachment
//! (`crate::split_attachment`, `docs/urdf-extension.md`).

use super::extension::{check_namespaces, link_extension};
use super::inertial::{Written, written};
use super::positions::{child_element, line};
use super::standard::{check_standard_values, element_nodes};
use super::{parse_document, read_urdf};
use crate::model::attachment::{AttachmentProblem, split_attachment};
use crate::model::description::{BeamDescription, Inertial};
use crate::model::error::LoadError;
use roxmltree::{Document, Node};

/// The line an attachment problem is reported at: the `<mass>` for a negative mass, else the `<inertia>`.
fn problem_line(problem: &AttachmentProblem, mass_line: u32, inertia_line: u32) -> u32 {
    match problem {
        AttachmentProblem::NegativeMass { .. } => mass_line,
        _ => inertia_line,
    }
}

/// The attachment of flexible link `l` (its `<inertial>` minus the beam; `None` for a link without
/// `<inertial>`, the beam alone, or a remainder that is zero to the tolerance).
pub(super) fn attachment_of(
    doc: &Document,
    node: Node,
    l: &urdf_rs::Link,
    beam: &BeamDescription,
) -> Result<Option<Inertial>, LoadError> {
    let Some(Written {
        inertial: total,
        mass_line,
        inertia_line,
    }) = written(doc, node, l)
    else {
        return Ok(None);
    };
    split_attachment(beam, &total).map_err(|problem| LoadError::Attachment {
        link: l.name.clone(),
        line: problem_line(&problem, mass_line, inertia_line),
        problem,
    })
}

/// A flexible link's standard `<inertial>` against its beam, as [`flexible_inertials`] reads them.
#[derive(Debug, Clone)]
pub struct FlexibleInertial {
    /// The link.
    pub link: String,
    /// Its beam as the file gives it.
    pub beam: BeamDescription,
    /// The `<inertial>` as written (the link's rigid limit), if any.
    pub written: Option<Inertial>,
    /// The attachment it implies ([`crate::split_attachment`]): `Ok(None)` for the beam alone (and for a
    /// link without `<inertial>`), `Err` when the remainder is not a rigid body.
    pub attachment: Result<Option<Inertial>, AttachmentProblem>,
    /// Line of the `<inertial>` (or of the `<link>` without one).
    pub line: u32,
}

/// Every flexible link's `<inertial>` and beam, in file order, read without building the robot, so that a
/// file whose `<inertial>`s disagree with its beams can be inspected and rewritten.
///
/// # Errors
/// [`LoadError`] for a document that is not well-formed, whose standard part or `flex:` elements of links
/// do not parse.
pub fn flexible_inertials(text: &str) -> Result<Vec<FlexibleInertial>, LoadError> {
    let doc = parse_document(text)?;
    let robot = doc.root_element();
    check_namespaces(&doc)?;
    check_standard_values(&doc, robot)?;
    let urdf = read_urdf(text, &doc)?;
    let (link_nodes, _) = element_nodes(&doc, robot)?;
    let mut out = Vec::new();
    let (mut sensors, mut frames) = (Vec::new(), Vec::new());
    for l in &urdf.links {
        let Some(&node) = link_nodes.get(&l.name) else {
            continue;
        };
        let Some(beam) = link_extension(&doc, node, &l.name, &mut sensors, &mut frames)? else {
            continue;
        };
        let w = written(&doc, node, l).map(|w| w.inertial);
        let attachment = match &w {
            Some(total) => split_attachment(&beam, total),
            None => Ok(None),
        };
        out.push(FlexibleInertial {
            link: l.name.clone(),
            beam,
            written: w,
            attachment,
            line: child_element(node, "inertial").map_or(line(&doc, node), |n| line(&doc, n)),
        });
    }
    Ok(out)
}
