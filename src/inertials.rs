//! Keeping a file's flexible-link `<inertial>`s its links' rigid limits (`docs/urdf-extension.md`, "The
//! standard `<inertial>` of a flexible link"): [`fix_inertials`] rewrites the ones that disagree with their
//! beams, and the study carries each link's attachment over when it changes a beam. Edits are by byte range
//! ([`crate::urdf_edit`]): every other byte of the file, comments and formatting included, is kept.
// Errors are cold and carry the loader's error, with its place, by value, as chain's do.
#![allow(clippy::result_large_err)]

use crate::urdf_edit::{Edit, apply_edits, attribute_range, find_link, plain_child};
use chain::{AttachmentProblem, Inertial, LoadError, link_rigid_limit};
use thiserror::Error;

/// What [`fix_inertials`] did to one flexible link.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum InertialFix {
    /// The link had no `<inertial>`: its beam's rigid limit was written (the beam alone).
    Added {
        /// The link.
        link: String,
        /// Line of the `<link>`.
        line: u32,
    },
    /// The link's `<inertial>` minus its beam was not a rigid body: the `<inertial>` was read as the
    /// attachment alone (the body at the clamp, in addition to the beam) and the beam's rigid limit plus it
    /// was written.
    ReadAsAttachment {
        /// The link.
        link: String,
        /// Why the `<inertial>` is not the link's rigid limit.
        problem: AttachmentProblem,
        /// Line of the `<inertial>`.
        line: u32,
    },
}

/// Why the `<inertial>`s could not be rewritten.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum InertialsError {
    /// The file does not parse far enough to read its beams, or the rewritten file does not load.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// The text changed under the edits (an element the first reading found is gone).
    #[error("link `{link}`: {reason}")]
    Edit {
        /// The link.
        link: String,
        /// What is missing.
        reason: String,
    },
}

/// The text with each flexible link's `<inertial>` made its rigid limit, and what was done: a link without
/// `<inertial>` gets its beam's; a link whose `<inertial>` weighs less than its beam (a file written with the
/// `<inertial>` as the body at the clamp alone) gets its beam's plus that `<inertial>`. Links whose
/// `<inertial>` is consistent are not touched, so a consistent file comes back byte for byte. The result
/// is loaded once to check it.
///
/// # Errors
/// [`InertialsError`]: the file does not parse, the rewritten one does not load, or a link's `<inertial>`
/// minus its beam is no rigid body in another way than a negative mass (which reading is meant cannot be
/// told: [`LoadError::Attachment`]).
pub fn fix_inertials(source: &str) -> Result<(String, Vec<InertialFix>), InertialsError> {
    let links = chain::flexible_inertials(source)?;
    let mut totals = Vec::new();
    let mut fixes = Vec::new();
    for l in &links {
        match (&l.written, &l.attachment) {
            (None, _) => {
                totals.push((l.link.as_str(), link_rigid_limit(&l.beam, None)));
                fixes.push(InertialFix::Added {
                    link: l.link.clone(),
                    line: l.line,
                });
            }
            (Some(_), Err(problem))
                if !matches!(problem, AttachmentProblem::NegativeMass { .. }) =>
            {
                // Not the clamp-body reading (that leaves a negative mass): no attachment to keep.
                return Err(LoadError::Attachment {
                    link: l.link.clone(),
                    problem: *problem,
                    line: l.line,
                }
                .into());
            }
            (Some(w), Err(problem)) => {
                totals.push((l.link.as_str(), link_rigid_limit(&l.beam, Some(w))));
                fixes.push(InertialFix::ReadAsAttachment {
                    link: l.link.clone(),
                    problem: *problem,
                    line: l.line,
                });
            }
            (Some(_), Ok(_)) => {}
        }
    }
    let out = write_totals(source, &totals)?;
    if !fixes.is_empty() {
        chain::from_str(&out)?;
    }
    Ok((out, fixes))
}

/// `edited` (a copy of `original` with some beams' `flex:` data changed: a length, a section, a density, the
/// twist) with the `<inertial>` of each link whose beam changed rewritten so that it keeps the attachment it
/// has in `original`. Links without `<inertial>`, or whose `<inertial>` in `original` is not a rigid body's,
/// and a text that does not parse, are left as they are for the loader to report.
pub fn carry_attachments(original: &str, edited: &str) -> String {
    let (Ok(before), Ok(after)) = (
        chain::flexible_inertials(original),
        chain::flexible_inertials(edited),
    ) else {
        return edited.to_string();
    };
    let mut totals = Vec::new();
    for a in &after {
        let Some(b) = before.iter().find(|b| b.link == a.link) else {
            continue;
        };
        let mut unchanged = b.beam.clone();
        unchanged.line = a.beam.line;
        if unchanged == a.beam || a.written.is_none() {
            continue;
        }
        if let Ok(attachment) = &b.attachment {
            totals.push((
                a.link.as_str(),
                link_rigid_limit(&a.beam, attachment.as_ref()),
            ));
        }
    }
    write_totals(edited, &totals).unwrap_or_else(|_| edited.to_string())
}

/// A number as written: 0 plainly, anything else in the shortest form that reads back to the same f64.
fn number(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else {
        format!("{v:?}")
    }
}

/// The source with each named link's `<inertial>` set to its total (centre of mass as origin, rpy 0).
fn write_totals(source: &str, totals: &[(&str, Inertial)]) -> Result<String, InertialsError> {
    if totals.is_empty() {
        return Ok(source.to_string());
    }
    let doc = roxmltree::Document::parse(source).map_err(|e| LoadError::Xml {
        line: e.pos().row,
        column: e.pos().col,
        message: e.to_string(),
    })?;
    let mut edits = Vec::new();
    for (link, total) in totals {
        let node = find_link(&doc, link).ok_or_else(|| InertialsError::Edit {
            link: (*link).into(),
            reason: "no <link> element".into(),
        })?;
        link_edits(source, node, link, total, &mut edits)?;
    }
    apply_edits(source, edits).map_err(|(first, _)| InertialsError::Edit {
        link: first,
        reason: "two edits of one attribute".into(),
    })
}

/// The indentation (spaces and tabs) before `node` on its line.
fn indentation<'s>(source: &'s str, node: roxmltree::Node<'_, '_>) -> &'s str {
    let start = node.range().start;
    let line_start = source[..start].rfind('\n').map_or(0, |i| i + 1);
    let lead = &source[line_start..start];
    if lead.chars().all(|c| c == ' ' || c == '\t') {
        lead
    } else {
        ""
    }
}

/// The edits that make `link`'s `<inertial>` the `total`: its attribute values replaced in place (an
/// `<origin>` inserted when it has none), or a whole `<inertial>` inserted before the link's first child.
fn link_edits(
    source: &str,
    node: roxmltree::Node<'_, '_>,
    link: &str,
    total: &Inertial,
    edits: &mut Vec<Edit>,
) -> Result<(), InertialsError> {
    let by = || link.to_string();
    let xyz = total.origin.xyz.map(number).join(" ");
    let t = total.inertia.map(number);
    let names = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"];
    let Some(inertial) = plain_child(node, "inertial") else {
        let first =
            node.children()
                .find(|n| n.is_element())
                .ok_or_else(|| InertialsError::Edit {
                    link: link.into(),
                    reason: "a flexible <link> without children".into(),
                })?;
        let ind = indentation(source, first);
        let inertia = names
            .iter()
            .zip(&t)
            .map(|(n, v)| format!("{n}=\"{v}\""))
            .collect::<Vec<_>>()
            .join(" ");
        let at = first.range().start;
        edits.push(Edit {
            range: at..at,
            text: format!(
                "<inertial>\n{ind}  <origin xyz=\"{xyz}\" rpy=\"0 0 0\"/>\n{ind}  <mass value=\"{m}\"/>\n\
                 {ind}  <inertia {inertia}/>\n{ind}</inertial>\n{ind}",
                m = number(total.mass)
            ),
            by: by(),
        });
        return Ok(());
    };
    let missing = |what: &str| InertialsError::Edit {
        link: link.into(),
        reason: format!("its <inertial> has no {what}"),
    };
    let mass = plain_child(inertial, "mass").ok_or_else(|| missing("<mass>"))?;
    let value = attribute_range(mass, "value").ok_or_else(|| missing("mass value"))?;
    edits.push(Edit {
        range: value,
        text: number(total.mass),
        by: by(),
    });
    let inertia = plain_child(inertial, "inertia").ok_or_else(|| missing("<inertia>"))?;
    for (n, v) in names.iter().zip(&t) {
        let r = attribute_range(inertia, n).ok_or_else(|| missing(n))?;
        edits.push(Edit {
            range: r,
            text: v.clone(),
            by: by(),
        });
    }
    match plain_child(inertial, "origin") {
        Some(origin) => {
            for (attr, text) in [
                ("xyz", xyz),
                ("rpy", "0 0 0".into()),
                ("quat_xyzw", "0 0 0 1".into()),
            ] {
                if let Some(r) = attribute_range(origin, attr) {
                    edits.push(Edit {
                        range: r,
                        text,
                        by: by(),
                    });
                } else if attr == "xyz" {
                    let at = crate::urdf_edit::after_tag_name(source, origin);
                    edits.push(Edit {
                        range: at..at,
                        text: format!(" xyz=\"{text}\""),
                        by: by(),
                    });
                }
            }
        }
        None => {
            let at = mass.range().start;
            edits.push(Edit {
                range: at..at,
                text: format!(
                    "<origin xyz=\"{xyz}\" rpy=\"0 0 0\"/>\n{}",
                    indentation(source, mass)
                ),
                by: by(),
            });
        }
    }
    Ok(())
}
