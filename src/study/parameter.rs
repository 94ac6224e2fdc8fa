//! Design parameters of a study and how a value is written into a robot description.
//!
//! A study changes the *file*, not the model: each sample is the original extended-URDF text with the
//! swept attributes replaced, loaded again by [`chain::from_str`]. So every sample passes exactly the
//! validation a user's file does, and a non-physical combination (a negative thickness, a gauge beyond the
//! new length) comes back as the loader's typed error naming the element, attribute and line.
//!
//! A joint's start position (`q:JOINT`) is the one parameter that is not in the file: it sets the pose a
//! sample starts from ([`Quantity::JointPosition`]).

use crate::study::error::StudyError;
use crate::urdf_edit::{
    Edit, after_start_tag, after_tag_name, apply_edits, attribute_range, find_joint, find_link,
    flex_child, fmt_value, plain_child,
};
use chain::{ParameterKind, ParameterNameError, Suggestion};
use std::fmt;
use std::ops::Range;

/// The kinds a study sweeps (a subset of [`ParameterKind`]; the others are not written into a file here).
pub const SWEPT: [ParameterKind; 8] = [
    ParameterKind::Roll,
    ParameterKind::Tilt,
    ParameterKind::PayloadMass,
    ParameterKind::Width,
    ParameterKind::Thickness,
    ParameterKind::Length,
    ParameterKind::YoungsModulus,
    ParameterKind::Density,
];

/// The swept kind named `name`.
fn parse_kind(name: &str) -> Result<ParameterKind, StudyError> {
    ParameterKind::parse(name, &SWEPT).map_err(|e| match e {
        ParameterNameError::Unknown { given, suggestion } => StudyError::UnknownParameter {
            name: given,
            suggestion,
        },
        other => StudyError::ParameterName(other),
    })
}

/// What a swept parameter changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Quantity {
    /// A value written into the robot file (one of [`SWEPT`]).
    File(ParameterKind),
    /// A moving joint's position at the start of the maneuver (rad, or m for a prismatic joint), written
    /// `q:JOINT`. A prescribed joint's profile is then taken from that position (θ = q + θ_profile(t),
    /// [`chain::Profile::shifted`]); any other joint starts there at rest. The modal metrics hold the joint
    /// at that position.
    JointPosition,
}

impl Quantity {
    /// The name as written in a spec (`thickness`, `q`).
    pub fn name(self) -> &'static str {
        match self {
            Self::File(kind) => kind.name(),
            Self::JointPosition => "q",
        }
    }
}

impl From<ParameterKind> for Quantity {
    fn from(kind: ParameterKind) -> Self {
        Self::File(kind)
    }
}

/// A swept parameter: what it changes, on which joint or link, over which interval.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// What it changes.
    pub kind: Quantity,
    /// The joint (for ζ_L, ζ_A, q) or flexible link it applies to; `None` picks the only candidate.
    pub target: Option<String>,
    /// The closed interval of values (SI units); `start == end` holds the parameter at one value.
    pub range: Range<f64>,
}

impl Parameter {
    /// Parses `NAME[@TARGET]=FROM:TO` (or `NAME[@TARGET]=VALUE`), e.g. `zeta_L=-0.26:0.26`,
    /// `thickness@beam=0.0015:0.003`, `payload=0.1`, and a joint's start position `q:JOINT=FROM:TO`
    /// (`q@JOINT` is the same).
    ///
    /// # Errors
    /// [`StudyError::Syntax`], [`StudyError::UnknownParameter`] (with a suggestion) or
    /// [`StudyError::Range`].
    pub fn parse(spec: &str) -> Result<Self, StudyError> {
        let syntax = |reason: &str| StudyError::Syntax {
            spec: spec.to_string(),
            reason: reason.to_string(),
        };
        let (lhs, rhs) = spec
            .split_once('=')
            .ok_or_else(|| syntax("expected NAME[@TARGET]=FROM:TO, e.g. zeta_L=-0.26:0.26"))?;
        let at = match lhs.split_once('@') {
            None => lhs.trim().split_once(':').filter(|(n, _)| n.trim() == "q"),
            some => some,
        };
        let (name, target) = match at {
            Some((n, t)) if !t.trim().is_empty() => (n.trim(), Some(t.trim().to_string())),
            Some(_) => return Err(syntax("empty target after `@` or `q:`")),
            None => (lhs.trim(), None),
        };
        let kind = if name == "q" {
            Quantity::JointPosition
        } else {
            Quantity::File(parse_kind(name)?)
        };
        let number = |s: &str| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| syntax(&format!("`{}` is not a number", s.trim())))
        };
        let (from, to) = match rhs.split_once(':') {
            Some((a, b)) => (number(a)?, number(b)?),
            None => {
                let v = number(rhs)?;
                (v, v)
            }
        };
        let p = Self {
            kind,
            target,
            range: from..to,
        };
        p.validate()?;
        Ok(p)
    }

    /// Checks the interval: finite, ordered, and inside the parameter's physical domain (lengths, masses,
    /// moduli and densities positive; a payload may be zero).
    ///
    /// # Errors
    /// [`StudyError::Range`].
    pub fn validate(&self) -> Result<(), StudyError> {
        let Range { start, end } = self.range;
        let bad = |reason: &str| StudyError::Range {
            parameter: self.to_string(),
            from: start,
            to: end,
            reason: reason.to_string(),
        };
        if !(start.is_finite() && end.is_finite()) {
            return Err(bad("the bounds must be finite"));
        }
        if start > end {
            return Err(bad("FROM must not exceed TO"));
        }
        let kind = match self.kind {
            Quantity::JointPosition => return Ok(()),
            Quantity::File(kind) => kind,
        };
        if !SWEPT.contains(&kind) {
            return Err(StudyError::UnknownParameter {
                name: kind.name().to_string(),
                suggestion: Suggestion(None),
            });
        }
        match kind {
            ParameterKind::Roll | ParameterKind::Tilt => {
                if start < -std::f64::consts::PI || end > std::f64::consts::PI {
                    return Err(bad("angles are in radians, within [-π, π]"));
                }
            }
            ParameterKind::PayloadMass => {
                if start < 0.0 {
                    return Err(bad("a mass cannot be negative"));
                }
            }
            _ => {
                if start <= 0.0 {
                    return Err(bad("must be positive"));
                }
            }
        }
        Ok(())
    }

    /// The value at fraction `u` ∈ [0, 1] of the interval.
    pub fn at(&self, u: f64) -> f64 {
        self.range.start + u * (self.range.end - self.range.start)
    }
}

impl fmt::Display for Parameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (&self.target, self.kind) {
            (Some(t), Quantity::JointPosition) => write!(f, "q:{t}"),
            (Some(t), kind) => write!(f, "{}@{t}", kind.name()),
            (None, kind) => f.write_str(kind.name()),
        }
    }
}

/// A parameter bound to its place in one robot file (the target resolved). Built by
/// [`crate::study::Design::new`].
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct BoundParameter {
    pub kind: Quantity,
    /// The joint or link name.
    pub target: String,
    pub range: Range<f64>,
    /// The SI unit of the value.
    pub unit: &'static str,
    /// The parameter as the user wrote it (for messages and column names).
    pub label: String,
}

/// The extended-URDF source with edits applied by byte ranges (found with roxmltree).
pub(crate) fn apply(
    source: &str,
    params: &[BoundParameter],
    values: &[f64],
) -> Result<String, StudyError> {
    let doc = roxmltree::Document::parse(source).map_err(|e| StudyError::Source {
        reason: e.to_string(),
    })?;
    let mut edits: Vec<Edit> = Vec::new();
    let mut appended = String::new();
    for (p, &v) in params.iter().zip(values) {
        if let Quantity::File(kind) = p.kind {
            edit_for(&doc, source, p, kind, v, &mut edits, &mut appended)?;
        }
    }
    let mut out = apply_edits(source, edits)
        .map_err(|(first, second)| StudyError::Conflict { first, second })?;
    if !appended.is_empty() {
        let root_end = out.rfind("</robot>").ok_or_else(|| StudyError::Source {
            reason: "no closing </robot> tag".into(),
        })?;
        out.insert_str(root_end, &appended);
    }
    // A flexible link's <inertial> is its rigid limit: a changed beam keeps its attachment.
    Ok(crate::inertials::carry_attachments(source, &out))
}

fn edit_for(
    doc: &roxmltree::Document<'_>,
    source: &str,
    p: &BoundParameter,
    kind: ParameterKind,
    v: f64,
    edits: &mut Vec<Edit>,
    appended: &mut String,
) -> Result<(), StudyError> {
    let missing = |what: String| StudyError::Target {
        parameter: p.label.clone(),
        reason: what,
    };
    let by = p.label.clone();
    match kind {
        ParameterKind::Roll | ParameterKind::Tilt => {
            let joint = find_joint(doc, &p.target)
                .ok_or_else(|| missing(format!("no joint `{}`", p.target)))?;
            let component = usize::from(kind == ParameterKind::Tilt);
            match plain_child(joint, "origin") {
                Some(origin) => match attribute_range(origin, "rpy") {
                    Some(r) => {
                        let mut rpy = [0.0; 3];
                        let text = &source[r.clone()];
                        for (k, t) in text.split_whitespace().enumerate().take(3) {
                            rpy[k] = t.parse().map_err(|_| StudyError::Source {
                                reason: format!(
                                    "joint `{}`: origin rpy `{text}` is not three numbers",
                                    p.target
                                ),
                            })?;
                        }
                        rpy[component] = v;
                        edits.push(Edit {
                            range: r,
                            text: rpy.map(fmt_value).join(" "),
                            by,
                        });
                    }
                    None => {
                        let mut rpy = [0.0; 3];
                        rpy[component] = v;
                        let at = after_tag_name(source, origin);
                        edits.push(Edit {
                            range: at..at,
                            text: format!(" rpy=\"{}\"", rpy.map(fmt_value).join(" ")),
                            by,
                        });
                    }
                },
                None => {
                    let mut rpy = [0.0; 3];
                    rpy[component] = v;
                    let (at, self_closing) = after_start_tag(source, joint);
                    if self_closing {
                        return Err(missing(format!("joint `{}` has no content", p.target)));
                    }
                    edits.push(Edit {
                        range: at..at,
                        text: format!(
                            "<origin xyz=\"0 0 0\" rpy=\"{}\"/>",
                            rpy.map(fmt_value).join(" ")
                        ),
                        by,
                    });
                }
            }
        }
        ParameterKind::Width | ParameterKind::Thickness => {
            let beam = beam_of(doc, &p.target)
                .ok_or_else(|| missing(format!("link `{}` has no flex:beam", p.target)))?;
            let rect = flex_child(beam, "rectangle").ok_or_else(|| {
                missing(format!(
                    "the beam of `{}` has no flex:rectangle section (width and thickness need one)",
                    p.target
                ))
            })?;
            let attr = if kind == ParameterKind::Width {
                "along_z"
            } else {
                "along_y"
            };
            let r = attribute_range(rect, attr)
                .ok_or_else(|| missing(format!("flex:rectangle has no `{attr}`")))?;
            edits.push(Edit {
                range: r,
                text: fmt_value(v),
                by,
            });
        }
        ParameterKind::YoungsModulus | ParameterKind::Density => {
            let beam = beam_of(doc, &p.target)
                .ok_or_else(|| missing(format!("link `{}` has no flex:beam", p.target)))?;
            let material = flex_child(beam, "material").ok_or_else(|| {
                missing(format!("the beam of `{}` has no flex:material", p.target))
            })?;
            let attr = if kind == ParameterKind::YoungsModulus {
                "youngs_modulus"
            } else {
                "density"
            };
            let r = attribute_range(material, attr)
                .ok_or_else(|| missing(format!("flex:material has no `{attr}`")))?;
            edits.push(Edit {
                range: r,
                text: fmt_value(v),
                by,
            });
        }
        ParameterKind::Length => {
            let beam = beam_of(doc, &p.target)
                .ok_or_else(|| missing(format!("link `{}` has no flex:beam", p.target)))?;
            let r = attribute_range(beam, "length")
                .ok_or_else(|| missing("flex:beam has no `length`".into()))?;
            let old: f64 = source[r.clone()]
                .trim()
                .parse()
                .map_err(|_| StudyError::Source {
                    reason: format!("flex:beam length of `{}` is not a number", p.target),
                })?;
            edits.push(Edit {
                range: r,
                text: fmt_value(v),
                by: by.clone(),
            });
            // Children mounted at the old tip follow it.
            for joint in doc
                .root_element()
                .children()
                .filter(|n| n.has_tag_name("joint"))
            {
                let parent = plain_child(joint, "parent").and_then(|n| n.attribute("link"));
                if parent != Some(p.target.as_str()) {
                    continue;
                }
                let Some(origin) = plain_child(joint, "origin") else {
                    continue;
                };
                let Some(r) = attribute_range(origin, "xyz") else {
                    continue;
                };
                let text = &source[r.clone()];
                let xyz: Vec<f64> = text
                    .split_whitespace()
                    .filter_map(|t| t.parse().ok())
                    .collect();
                if xyz.len() == 3 && (xyz[0] - old).abs() <= 1e-9 * old.abs() {
                    edits.push(Edit {
                        range: r,
                        text: format!(
                            "{} {} {}",
                            fmt_value(v),
                            fmt_value(xyz[1]),
                            fmt_value(xyz[2])
                        ),
                        by: by.clone(),
                    });
                }
            }
        }
        ParameterKind::PayloadMass => {
            let beam = beam_of(doc, &p.target)
                .ok_or_else(|| missing(format!("link `{}` has no flex:beam", p.target)))?;
            match payload_link(doc, &p.target).map_err(missing)? {
                Some(payload) => scale_mass(source, payload, v, &by, edits).map_err(missing)?,
                None if v == 0.0 => {}
                None => {
                    let length = beam.attribute("length").unwrap_or("0");
                    appended.push_str(&tip_payload(&p.target, length, v));
                }
            }
        }
        _ => {
            return Err(StudyError::UnknownParameter {
                name: kind.name().to_string(),
                suggestion: Suggestion(None),
            });
        }
    }
    Ok(())
}

/// The link that carries the payload of flexible link `link`: the rigid link at the end of the chain of
/// joints (fixed or moving) that starts at `link`'s tip, or `None` if nothing is mounted on `link`.
/// A chain that branches or reaches another flexible link is an error (the reason).
fn payload_link<'a, 'i>(
    doc: &'a roxmltree::Document<'i>,
    link: &str,
) -> Result<Option<roxmltree::Node<'a, 'i>>, String> {
    let children = |parent: &str| -> Vec<&'a str> {
        doc.root_element()
            .children()
            .filter(|n| n.has_tag_name("joint"))
            .filter(|j| plain_child(*j, "parent").and_then(|n| n.attribute("link")) == Some(parent))
            .filter_map(|j| plain_child(j, "child").and_then(|n| n.attribute("link")))
            .collect()
    };
    let mut current = link.to_string();
    // At most one step per link: a loop in a malformed file ends here too.
    for _ in 0..=doc.root_element().children().count() {
        match children(&current).as_slice() {
            [] if current == link => return Ok(None),
            [] => {
                return find_link(doc, &current)
                    .map(Some)
                    .ok_or_else(|| format!("no link `{current}`"));
            }
            [one] => {
                if beam_of(doc, one).is_some() {
                    return Err(format!(
                        "the chain beyond `{link}` reaches the flexible link `{one}`: the payload at \
                         the end of the chain belongs to the outermost flexible link (payload@{})",
                        outermost_flexible(doc, one, &children)
                    ));
                }
                current = (*one).to_string();
            }
            many => {
                return Err(format!(
                    "the chain beyond `{link}` branches at `{current}` (into {}): which payload is \
                     meant is ambiguous",
                    many.join(", ")
                ));
            }
        }
    }
    Err(format!("the joints beyond `{link}` form a loop"))
}

/// The last flexible link met following single children from `from` (for the hint of
/// [`payload_link`]).
fn outermost_flexible<'a>(
    doc: &roxmltree::Document<'_>,
    from: &'a str,
    children: &dyn Fn(&str) -> Vec<&'a str>,
) -> &'a str {
    let mut last = from;
    let mut current = from;
    for _ in 0..=doc.root_element().children().count() {
        match children(current).as_slice() {
            [one] => {
                if beam_of(doc, one).is_some() {
                    last = one;
                }
                current = one;
            }
            _ => break,
        }
    }
    last
}

/// Edits that set the mass of `link` (a rigid link with an `<inertial>`) to `mass`, scaling its
/// inertia tensor by the same factor (the payload's shape, its radius of gyration, is kept).
fn scale_mass(
    source: &str,
    link: roxmltree::Node<'_, '_>,
    mass: f64,
    by: &str,
    edits: &mut Vec<Edit>,
) -> Result<(), String> {
    let name = link.attribute("name").unwrap_or("?");
    let no_mass = || {
        format!(
            "the payload link `{name}` has no mass to scale (give it an <inertial> with a positive \
             <mass> in the file)"
        )
    };
    let inertial = plain_child(link, "inertial").ok_or_else(no_mass)?;
    let mass_node = plain_child(inertial, "mass").ok_or_else(no_mass)?;
    let r = attribute_range(mass_node, "value").ok_or_else(no_mass)?;
    let old: f64 = source[r.clone()]
        .trim()
        .parse()
        .map_err(|_| format!("the mass of the payload link `{name}` is not a number"))?;
    if !(old.is_finite() && old > 0.0) {
        return Err(no_mass());
    }
    edits.push(Edit {
        range: r,
        text: fmt_value(mass),
        by: by.to_string(),
    });
    let factor = mass / old;
    if let Some(inertia) = plain_child(inertial, "inertia") {
        for component in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"] {
            let Some(r) = attribute_range(inertia, component) else {
                continue;
            };
            let value: f64 = source[r.clone()].trim().parse().map_err(|_| {
                format!("inertia `{component}` of the payload link `{name}` is not a number")
            })?;
            edits.push(Edit {
                range: r,
                text: fmt_value(value * factor),
                by: by.to_string(),
            });
        }
    }
    Ok(())
}

/// A payload of `mass` kg at the tip (x = `length`) of `link`: a solid sphere of radius
/// [`PAYLOAD_RADIUS`] on a fixed joint, as URDF text to append to the robot.
fn tip_payload(link: &str, length: &str, mass: f64) -> String {
    // Rotary inertia 2/5 m r² (URDF needs a rigid body with positive-definite inertia; a point mass is
    // the limit r → 0).
    let j = 0.4 * mass * PAYLOAD_RADIUS * PAYLOAD_RADIUS;
    let name = format!("{link}_study_payload");
    format!(
        "\n  <link name=\"{name}\"><inertial><mass value=\"{m}\"/>\
         <inertia ixx=\"{j}\" ixy=\"0\" ixz=\"0\" iyy=\"{j}\" iyz=\"0\" izz=\"{j}\"/>\
         </inertial></link>\n  <joint name=\"{name}_mount\" type=\"fixed\"><parent link=\"{link}\"/>\
         <child link=\"{name}\"/><origin xyz=\"{length} 0 0\" rpy=\"0 0 0\"/></joint>\n",
        m = fmt_value(mass),
        j = fmt_value(j),
    )
}

/// Radius (m) of the solid sphere a swept payload is modelled as: 2 cm (its rotary inertia, 2/5 m r²,
/// is small against the beam's; a real payload's inertia belongs in the file).
pub const PAYLOAD_RADIUS: f64 = 0.02;

fn beam_of<'a, 'i>(
    doc: &'a roxmltree::Document<'i>,
    link: &str,
) -> Option<roxmltree::Node<'a, 'i>> {
    find_link(doc, link).and_then(|l| flex_child(l, "beam"))
}
