//! The physical parameters of a robot description that the tools above the chain vary or keep: design
//! studies sweep them through the file (`flexrobot sweep`, `size`), the symbolic equations keep them as
//! symbols (`flexrobot equations --keep`). One list of kinds and of the names users type; each tool
//! accepts the subset it can vary and says so.

use crate::suggest::{Suggestion, nearest};
use thiserror::Error;

/// What a parameter changes, on a joint or a link of a robot description.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ParameterKind {
    /// ζ_L: roll of a joint's origin (rad), the misalignment between the actuator axis and the link's
    /// cross-section axes (docs/model.md §1.2); for the rig, the `clamp` joint's first rpy angle.
    Roll,
    /// ζ_A: pitch of a joint's origin (rad), the tilt of the actuator axis from the vertical.
    Tilt,
    /// h: the hub offset, x of a clamp joint's origin (m).
    HubOffset,
    /// A point payload (kg) added at a flexible link's tip, a body of its own beside what the file holds.
    PayloadMass,
    /// The mass (kg) of a rigid link's `<inertial>`, for instance a payload the file already holds; its
    /// centre and central inertia are held.
    BodyMass,
    /// Side of a rectangular section along the link's z axis (m); the rig's 40 mm.
    Width,
    /// Side of a rectangular section along the link's y axis (m), in the plane of w; the rig's 2 mm.
    Thickness,
    /// Beam length L (m).
    Length,
    /// Young's modulus E of a beam (Pa).
    YoungsModulus,
    /// E·I_z, the w-plane bending stiffness of a beam (N·m²).
    BendingStiffnessW,
    /// E·I_y, the v-plane bending stiffness of a beam (N·m²).
    BendingStiffnessV,
    /// Density ρ of a beam (kg/m³).
    Density,
    /// G·J, the torsional stiffness of a twisting beam (N·m²; docs/model.md §9.1), set through G with the
    /// section's torsion constant J held.
    TorsionalStiffness,
}

/// A name that could name either of two parameters, and what to write instead.
const AMBIGUOUS: [(&str, &str); 1] = [(
    "m_p",
    "write `payload` for a point payload added at a beam's tip, or `mass` for the mass of a rigid \
     link's <inertial>",
)];

impl ParameterKind {
    /// Every kind with its names (the first is canonical), matched without regard to ASCII case.
    pub const ALL: [(ParameterKind, &'static [&'static str]); 13] = [
        (ParameterKind::Roll, &["zeta_L", "roll"]),
        (ParameterKind::Tilt, &["zeta_A", "tilt"]),
        (ParameterKind::HubOffset, &["h", "hub_offset"]),
        (ParameterKind::PayloadMass, &["payload", "payload_mass"]),
        (ParameterKind::BodyMass, &["mass", "body_mass"]),
        (ParameterKind::Width, &["width"]),
        (ParameterKind::Thickness, &["thickness"]),
        (ParameterKind::Length, &["length"]),
        (ParameterKind::YoungsModulus, &["E", "youngs_modulus"]),
        (ParameterKind::BendingStiffnessW, &["EI_z"]),
        (ParameterKind::BendingStiffnessV, &["EI_y"]),
        (ParameterKind::Density, &["density", "rho"]),
        (ParameterKind::TorsionalStiffness, &["GJ"]),
    ];

    /// The canonical name (`zeta_L`, `payload`, `EI_z`, …).
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(k, _)| *k == self)
            .map_or("?", |(_, n)| n[0])
    }

    /// The SI unit of the value.
    pub fn unit(self) -> &'static str {
        match self {
            Self::Roll | Self::Tilt => "rad",
            Self::PayloadMass | Self::BodyMass => "kg",
            Self::HubOffset | Self::Width | Self::Thickness | Self::Length => "m",
            Self::YoungsModulus => "Pa",
            Self::BendingStiffnessW | Self::BendingStiffnessV | Self::TorsionalStiffness => "N·m²",
            Self::Density => "kg/m³",
        }
    }

    /// `true` if the parameter belongs to a joint (else to a link).
    pub fn on_joint(self) -> bool {
        matches!(self, Self::Roll | Self::Tilt | Self::HubOffset)
    }

    /// The kind named `name` (any of its names, ASCII case ignored), among `accepted` kinds: a tool
    /// passes the kinds it can vary, and a known name outside them is reported as unknown to that tool,
    /// with the nearest of its own names as the suggestion.
    ///
    /// # Errors
    /// [`ParameterNameError::Unknown`], or [`ParameterNameError::Ambiguous`] for a name that could name
    /// either of two parameters (`m_p`).
    pub fn parse(name: &str, accepted: &[ParameterKind]) -> Result<Self, ParameterNameError> {
        if let Some((given, instead)) = AMBIGUOUS.iter().find(|(n, _)| n.eq_ignore_ascii_case(name))
        {
            return Err(ParameterNameError::Ambiguous {
                given: (*given).to_string(),
                instead,
            });
        }
        let names = || {
            Self::ALL
                .iter()
                .filter(|(k, _)| accepted.contains(k))
                .flat_map(|(_, n)| n.iter().copied())
        };
        Self::ALL
            .iter()
            .filter(|(k, _)| accepted.contains(k))
            .find(|(_, n)| n.iter().any(|n| n.eq_ignore_ascii_case(name)))
            .map(|(k, _)| *k)
            .ok_or_else(|| ParameterNameError::Unknown {
                given: name.to_string(),
                suggestion: nearest(name, names()),
            })
    }
}

/// A parameter name that does not name one of the accepted kinds.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum ParameterNameError {
    /// No accepted kind has this name.
    #[error("unknown parameter `{given}`{suggestion}")]
    Unknown {
        /// The name given.
        given: String,
        /// The nearest accepted name.
        suggestion: Suggestion,
    },
    /// A name that could name either of two parameters.
    #[error("`{given}` is ambiguous: {instead}")]
    Ambiguous {
        /// The name given.
        given: String,
        /// What to write instead.
        instead: &'static str,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    const ALL_KINDS: [ParameterKind; 13] = [
        ParameterKind::Roll,
        ParameterKind::Tilt,
        ParameterKind::HubOffset,
        ParameterKind::PayloadMass,
        ParameterKind::BodyMass,
        ParameterKind::Width,
        ParameterKind::Thickness,
        ParameterKind::Length,
        ParameterKind::YoungsModulus,
        ParameterKind::BendingStiffnessW,
        ParameterKind::BendingStiffnessV,
        ParameterKind::Density,
        ParameterKind::TorsionalStiffness,
    ];

    #[test]
    fn every_name_parses_to_its_kind_and_names_are_unique() {
        let mut seen = std::collections::HashSet::new();
        for (kind, names) in ParameterKind::ALL {
            assert_eq!(kind.name(), names[0]);
            for n in names {
                assert!(seen.insert(n.to_ascii_lowercase()), "`{n}` names two kinds");
                assert_eq!(ParameterKind::parse(n, &ALL_KINDS), Ok(kind));
                assert_eq!(
                    ParameterKind::parse(&n.to_ascii_uppercase(), &ALL_KINDS),
                    Ok(kind)
                );
            }
        }
    }

    #[test]
    fn a_kind_outside_the_accepted_ones_is_unknown_with_a_suggestion_among_them() {
        let accepted = [ParameterKind::Width, ParameterKind::Thickness];
        match ParameterKind::parse("EI_z", &accepted) {
            Err(ParameterNameError::Unknown { given, .. }) => assert_eq!(given, "EI_z"),
            other => panic!("{other:?}"),
        }
        match ParameterKind::parse("thicknes", &accepted) {
            Err(ParameterNameError::Unknown { suggestion, .. }) => {
                assert_eq!(suggestion, Suggestion(Some("thickness".into())));
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn m_p_is_refused_with_both_readings() {
        let e = ParameterKind::parse("m_p", &ALL_KINDS).unwrap_err();
        let msg = e.to_string();
        assert!(matches!(e, ParameterNameError::Ambiguous { .. }), "{e:?}");
        assert!(msg.contains("`payload`") && msg.contains("`mass`"), "{msg}");
    }
}
