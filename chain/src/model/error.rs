//! Typed errors of the URDF loader; each names the place (element, name, attribute, line).

use crate::suggest::Suggestion;
use std::path::PathBuf;
use thiserror::Error;

/// Why a robot file could not be loaded. Lines are 1-based.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum LoadError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The path.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The text is not well-formed XML.
    #[error("line {line}, column {column}: malformed XML: {message}")]
    Xml {
        /// Line.
        line: u32,
        /// Column.
        column: u32,
        /// The parser's message.
        message: String,
    },
    /// The standard URDF part is invalid as urdf-rs reads it (urdf-rs gives no position: the line is
    /// that of the element the message points at, found in the document).
    #[error("line {line}: invalid URDF: {message}")]
    Urdf {
        /// urdf-rs's message.
        message: String,
        /// Line of the element the message concerns (of `<robot>` when none can be told).
        line: u32,
    },
    /// A warning of a strict load ([`crate::LoadOptions::strict`]), which makes every warning an error.
    #[error("{warning} (an error when loading strictly)")]
    Strict {
        /// The warning.
        warning: crate::LoadWarning,
    },
    /// A required element or attribute of standard URDF or of the extension is missing.
    #[error("line {line}: <{element}>{owner}: missing attribute `{attribute}`")]
    MissingAttribute {
        /// The element (`flex:beam`, `link`, …).
        element: String,
        /// ` in link `NAME`` or empty.
        owner: Owner,
        /// The attribute.
        attribute: String,
        /// Line.
        line: u32,
    },
    /// What a twisting beam (`modes_t` > 0) needs is missing: the material's shear modulus, or a general
    /// section's torsion constant.
    #[error(
        "line {line}: <{element}>{owner}: a twisting beam (modes_t > 0) needs `{attribute}` (docs/urdf-extension.md)"
    )]
    MissingForTwist {
        /// The element (`flex:material`, `flex:section`).
        element: &'static str,
        /// ` in link `NAME``.
        owner: Owner,
        /// What to give (`shear_modulus` or `poisson`, `torsion`).
        attribute: &'static str,
        /// Line of the element.
        line: u32,
    },
    /// A required child element is missing.
    #[error("line {line}: <{element}>{owner}: missing element <{child}>")]
    MissingElement {
        /// The element.
        element: String,
        /// Owner.
        owner: Owner,
        /// The missing child.
        child: String,
        /// Line.
        line: u32,
    },
    /// An attribute value does not parse.
    #[error(
        "line {line}: <{element}>{owner}: attribute `{attribute}` = \"{value}\": expected {expected}"
    )]
    InvalidValue {
        /// The element.
        element: String,
        /// Owner.
        owner: Owner,
        /// The attribute.
        attribute: String,
        /// The text found.
        value: String,
        /// What was expected.
        expected: String,
        /// Line.
        line: u32,
    },
    /// A value parses but is not physical (≤ 0, NaN, infinite, an inertia that is not positive definite).
    #[error("line {line}: <{element}>{owner}: `{attribute}` = {value}: {reason}")]
    NonPhysical {
        /// The element.
        element: String,
        /// Owner.
        owner: Owner,
        /// The attribute.
        attribute: String,
        /// The value, as written or computed.
        value: String,
        /// Why it is rejected.
        reason: String,
        /// Line.
        line: u32,
    },
    /// A joint names a link that does not exist.
    #[error("line {line}: joint `{joint}`: {role} link `{link}` does not exist{suggestion}")]
    UnknownLink {
        /// The joint.
        joint: String,
        /// `parent` or `child`.
        role: &'static str,
        /// The missing link.
        link: String,
        /// Nearest existing link.
        suggestion: Suggestion,
        /// Line.
        line: u32,
    },
    /// The joints form a cycle.
    #[error("line {line}: joint `{joint}` closes a cycle through link `{link}`")]
    Cycle {
        /// A joint on the cycle.
        joint: String,
        /// A link on the cycle.
        link: String,
        /// Line of the joint.
        line: u32,
    },
    /// More than one link has no parent.
    #[error("the robot has {} root links ({}); exactly one link may have no parent joint", .links.len(), .links.join(", "))]
    MultipleRoots {
        /// The root links.
        links: Vec<String>,
    },
    /// A link is the child of two joints.
    #[error("line {line}: link `{link}` has two parent joints, `{first}` and `{second}`")]
    TwoParents {
        /// The link.
        link: String,
        /// The first parent joint.
        first: String,
        /// The second parent joint.
        second: String,
        /// Line of the second joint.
        line: u32,
    },
    /// A joint type flexrobot does not support.
    #[error("line {line}: joint `{joint}`: type `{kind}` is not supported ({reason})")]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// The type as written.
        kind: String,
        /// Why.
        reason: &'static str,
        /// Line.
        line: u32,
    },
    /// A joint on a flexible link is mounted outside the beam.
    #[error(
        "line {line}: joint `{joint}` is mounted at x = {station} m on flexible link `{link}`, outside its beam (0 ≤ x ≤ {length} m)"
    )]
    OffBeam {
        /// The joint.
        joint: String,
        /// The flexible parent link.
        link: String,
        /// The joint origin's x (m).
        station: f64,
        /// The beam length (m).
        length: f64,
        /// Line.
        line: u32,
    },
    /// An element of the flex: namespace that does not exist (or is not allowed there).
    #[error("line {line}: unknown element <flex:{element}> inside <{parent}>{suggestion}")]
    UnknownElement {
        /// Local name.
        element: String,
        /// Enclosing element.
        parent: String,
        /// Nearest valid element there.
        suggestion: Suggestion,
        /// Line.
        line: u32,
    },
    /// A standard (or foreign-namespace) element where flexrobot does not accept one.
    #[error("line {line}: element <{element}> is not allowed inside <{parent}>: {reason}")]
    ForeignElement {
        /// The element, with `{namespace}` before its name when it has one.
        element: String,
        /// The enclosing element.
        parent: String,
        /// Why.
        reason: &'static str,
        /// Line.
        line: u32,
    },
    /// An attribute that the element does not have.
    #[error("line {line}: <{element}>: unknown attribute `{attribute}`{suggestion}")]
    UnknownAttribute {
        /// The element.
        element: String,
        /// The attribute.
        attribute: String,
        /// Nearest valid attribute.
        suggestion: Suggestion,
        /// Line.
        line: u32,
    },
    /// A per-mode list whose length differs from the mode count.
    #[error(
        "line {line}: <flex:damping> in link `{link}`: `{plane}` lists {given} ratios for {modes} modes"
    )]
    ModeListLength {
        /// The link.
        link: String,
        /// `w`, `v` or `t` (the twist).
        plane: &'static str,
        /// Values given.
        given: usize,
        /// Modes in that plane.
        modes: usize,
        /// Line.
        line: u32,
    },
    /// Two links, joints or sensors with the same name, or an element given twice.
    #[error("line {line}: duplicate {what} `{name}`")]
    Duplicate {
        /// `link`, `joint`, `sensor` or an element name.
        what: &'static str,
        /// The name.
        name: String,
        /// Line of the second occurrence.
        line: u32,
    },
    /// A flexible link's model could not be built (for example too many modes).
    #[error("line {line}: link `{link}`: {source}")]
    Model {
        /// The link.
        link: String,
        /// flexlink's error.
        source: flexlink::ParamError,
        /// Line of its `<flex:beam>`.
        line: u32,
    },
    /// A flexible link's `<inertial>` (its rigid limit) minus its beam is not a rigid body
    /// (`docs/urdf-extension.md`, "The standard `<inertial>` of a flexible link").
    #[error(
        "line {line}: <inertial> in link `{link}`: the link's rigid limit minus its beam's own mass properties leaves {problem}; the <inertial> of a flexible link is the whole link's (docs/urdf-extension.md)"
    )]
    Attachment {
        /// The flexible link.
        link: String,
        /// What is wrong with the remainder.
        problem: crate::model::attachment::AttachmentProblem,
        /// Line of the `<mass>` (a negative mass) or the `<inertia>` element.
        line: u32,
    },
    /// A gravity vector with a non-finite component, given to [`crate::ChainModel::new`].
    #[error("gravity: component {axis} is {value}; it must be finite")]
    NonFiniteGravity {
        /// `x`, `y` or `z` (root frame).
        axis: char,
        /// The value given.
        value: f64,
    },
}

impl LoadError {
    /// The line of the file the error names (`None` for a reading error, several roots or a gravity
    /// vector, which have no single place in the file).
    pub fn line(&self) -> Option<u32> {
        use LoadError as E;
        match self {
            E::Xml { line, .. }
            | E::Urdf { line, .. }
            | E::MissingAttribute { line, .. }
            | E::MissingForTwist { line, .. }
            | E::MissingElement { line, .. }
            | E::InvalidValue { line, .. }
            | E::NonPhysical { line, .. }
            | E::UnknownLink { line, .. }
            | E::Cycle { line, .. }
            | E::TwoParents { line, .. }
            | E::UnsupportedJoint { line, .. }
            | E::OffBeam { line, .. }
            | E::UnknownElement { line, .. }
            | E::ForeignElement { line, .. }
            | E::UnknownAttribute { line, .. }
            | E::ModeListLength { line, .. }
            | E::Duplicate { line, .. }
            | E::Model { line, .. }
            | E::Attachment { line, .. } => Some(*line),
            E::Strict { warning } => Some(warning.line()),
            E::Io { .. } | E::MultipleRoots { .. } | E::NonFiniteGravity { .. } => None,
        }
    }

    /// The element of the file the error names, as written there (`flex:beam`, `joint`, `inertial`, …;
    /// `None` where the error has no single element).
    pub fn element(&self) -> Option<String> {
        use LoadError as E;
        match self {
            E::MissingAttribute { element, .. }
            | E::MissingElement { element, .. }
            | E::InvalidValue { element, .. }
            | E::NonPhysical { element, .. }
            | E::ForeignElement { element, .. }
            | E::UnknownAttribute { element, .. } => Some(element.clone()),
            E::MissingForTwist { element, .. } => Some((*element).to_string()),
            E::UnknownElement { element, .. } => Some(format!("flex:{element}")),
            E::UnknownLink { .. }
            | E::Cycle { .. }
            | E::UnsupportedJoint { .. }
            | E::OffBeam { .. } => Some("joint".into()),
            E::TwoParents { .. } => Some("link".into()),
            E::Duplicate { what, .. } => Some((*what).to_string()),
            E::Model { .. } => Some("flex:beam".into()),
            E::ModeListLength { .. } => Some("flex:damping".into()),
            E::Attachment { .. } => Some("inertial".into()),
            E::Strict { warning } => warning.element(),
            E::Io { .. }
            | E::Xml { .. }
            | E::Urdf { .. }
            | E::MultipleRoots { .. }
            | E::NonFiniteGravity { .. } => None,
        }
    }
}

/// Why a parameter of a [`crate::RobotDescription`] could not be set
/// ([`crate::RobotDescription::set_parameter`]).
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum EditError {
    /// No link of that name.
    #[error("no link `{link}`")]
    NoLink {
        /// The name given.
        link: String,
    },
    /// No joint of that name.
    #[error("no joint `{joint}`")]
    NoJoint {
        /// The name given.
        joint: String,
    },
    /// A beam parameter on a link without a `<flex:beam>`.
    #[error("link `{link}` is not flexible")]
    NotFlexible {
        /// The link.
        link: String,
    },
    /// A twist parameter on a beam without twist modes.
    #[error("link `{link}` does not twist (its <flex:beam> has no modes_t)")]
    NoTwist {
        /// The link.
        link: String,
    },
    /// A mass on a link without an `<inertial>`.
    #[error("link `{link}` has no <inertial>")]
    NoInertial {
        /// The link.
        link: String,
    },
    /// A kind that is not set in place (it changes the file's structure: a payload body, a section side,
    /// a length, a density, a tilt).
    #[error("`{parameter}` is not a parameter that can be set in place")]
    NotSettable {
        /// The parameter's canonical name.
        parameter: &'static str,
    },
    /// The beam rebuilt with the value is not a valid flexlink model.
    #[error("link `{link}`: {source}")]
    Beam {
        /// The link.
        link: String,
        /// flexlink's error.
        source: flexlink::ParamError,
    },
}

/// The link or joint an element belongs to, displayed as ` in link `NAME`` (or nothing).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Owner(pub Option<(&'static str, String)>);

impl std::fmt::Display for Owner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.0 {
            Some((kind, name)) => write!(f, " in {kind} `{name}`"),
            None => Ok(()),
        }
    }
}
