//! [`LoadWarning`]: what the loader accepted from a robot file but a reader should know, each naming the
//! place; and [`InertiaRepair`], what it did with a non-physical rigid inertia. Loading with
//! [`crate::LoadOptions::strict`] turns the first warning into [`crate::LoadError::Strict`].

use super::error::Owner;

/// A property of a robot file that the loader accepted, with the place it comes from.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LoadWarning {
    /// A rigid link's `<inertia>` has a principal moment that is not positive, or principal moments that
    /// break the triangle inequality: no rigid body has it (`docs/urdf-extension.md`, "Loading existing
    /// URDF files").
    #[error("line {line}: <inertia> in link `{link}`: {reason}; {repair}")]
    NonPhysicalInertia {
        /// The link.
        link: String,
        /// Why no rigid body has this tensor.
        reason: String,
        /// What the loader did with it.
        repair: InertiaRepair,
        /// Line of the `<inertia>` element.
        line: u32,
    },
    /// A rigid link has zero mass and nonzero rotary inertia (a massless rotor).
    #[error(
        "line {line}: <inertia> in link `{link}`: a massless body with rotary inertia; {repair}"
    )]
    MasslessRotaryInertia {
        /// The link.
        link: String,
        /// What the loader did with it.
        repair: InertiaRepair,
        /// Line of the `<inertia>` element.
        line: u32,
    },
    /// An element outside the URDF specification, ignored (only the first of `count` such elements, of
    /// the same name under the same parent element, is named).
    #[error(
        "line {line}: <{element}> inside <{parent}>{owner} is not part of URDF and is ignored{}",
        if *.count > 1 { format!(" ({} such elements)", .count) } else { String::new() }
    )]
    NonStandardElement {
        /// The element's name.
        element: String,
        /// Its parent element's name.
        parent: String,
        /// The link or joint it belongs to.
        owner: Owner,
        /// How many elements of this name under a parent of this name the file has.
        count: usize,
        /// Line of the first one.
        line: u32,
    },
    /// A flexible link has no standard `<inertial>`: flexrobot takes the beam alone, but a URDF tool that
    /// does not read the extension sees a massless link (`docs/urdf-extension.md`, "The standard
    /// `<inertial>` of a flexible link"); `flexrobot check --fix-inertials` writes its rigid limit.
    #[error(
        "line {line}: flexible link `{link}` has no <inertial>: flexrobot takes the beam alone, other URDF \
         tools see the link as massless; `flexrobot check --fix-inertials` writes its rigid limit"
    )]
    FlexibleWithoutInertial {
        /// The link.
        link: String,
        /// Line of the `<link>` element.
        line: u32,
    },
    /// `<robot>` has no `name`; the robot takes `name`.
    #[error("line {line}: <robot> has no `name`; the robot is called `{name}`")]
    UnnamedRobot {
        /// The name given (the file's stem, or `robot` for text).
        name: String,
        /// Line of `<robot>`.
        line: u32,
    },
}

impl LoadWarning {
    /// The line the warning names.
    pub fn line(&self) -> u32 {
        match self {
            LoadWarning::NonPhysicalInertia { line, .. }
            | LoadWarning::MasslessRotaryInertia { line, .. }
            | LoadWarning::NonStandardElement { line, .. }
            | LoadWarning::FlexibleWithoutInertial { line, .. }
            | LoadWarning::UnnamedRobot { line, .. } => *line,
        }
    }

    /// The element the warning names, as written in the file (`inertia`, `robot`, …).
    pub fn element(&self) -> Option<String> {
        match self {
            LoadWarning::NonPhysicalInertia { .. } | LoadWarning::MasslessRotaryInertia { .. } => {
                Some("inertia".into())
            }
            LoadWarning::NonStandardElement { element, .. } => Some(element.clone()),
            LoadWarning::FlexibleWithoutInertial { .. } => Some("link".into()),
            LoadWarning::UnnamedRobot { .. } => Some("robot".into()),
        }
    }
}

/// What the loader did with a rigid link's non-physical inertia tensor.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum InertiaRepair {
    /// Kept as written: it is positive semidefinite, so the body's spatial inertia is, and it cannot make
    /// the mass matrix indefinite (standard URDF tools use it as written too).
    Kept,
    /// Replaced by the nearest physical tensor `[ixx, ixy, ixz, iyy, iyz, izz]` (kg·m², about the centre
    /// of mass): the tensor has a negative principal moment, so it could make the mass matrix indefinite.
    Projected([f64; 6]),
}

impl std::fmt::Display for InertiaRepair {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            InertiaRepair::Kept => write!(
                f,
                "kept as written (positive semidefinite: it cannot make the mass matrix indefinite)"
            ),
            InertiaRepair::Projected(t) => write!(
                f,
                "replaced by the nearest physical inertia ixx={:.6e} ixy={:.6e} ixz={:.6e} iyy={:.6e} \
                 iyz={:.6e} izz={:.6e} (a negative principal moment could make the mass matrix indefinite)",
                t[0], t[1], t[2], t[3], t[4], t[5]
            ),
        }
    }
}
