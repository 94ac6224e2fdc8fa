//! Kept parameters: what they are, the basis the equations are linear in, and how a value is set in a
//! robot description.

use chain::{JointKind, ParameterKind, ParameterNameError, RobotDescription};
use flexlink::Scalar;

use super::SymbolicError;
use super::symbols::tex_escape;

/// The kinds that can be kept as symbols (a subset of [`ParameterKind`]).
pub const KEPT: [ParameterKind; 7] = [
    ParameterKind::YoungsModulus,
    ParameterKind::BendingStiffnessW,
    ParameterKind::BendingStiffnessV,
    ParameterKind::TorsionalStiffness,
    ParameterKind::BodyMass,
    ParameterKind::HubOffset,
    ParameterKind::Roll,
];

/// The LaTeX of a kept kind's symbol.
pub(super) fn latex(kind: ParameterKind) -> &'static str {
    match kind {
        ParameterKind::YoungsModulus => "E",
        ParameterKind::BendingStiffnessW => "EI_{z}",
        ParameterKind::BendingStiffnessV => "EI_{y}",
        ParameterKind::TorsionalStiffness => "GJ",
        ParameterKind::BodyMass => "m",
        ParameterKind::HubOffset => "h",
        ParameterKind::Roll => r"\zeta_{L}",
        other => other.name(),
    }
}

/// A finite basis of functions b_k(p) in which the equations are assumed (and checked) to be linear.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Basis {
    /// 1, √p, p.
    SqrtQuadratic,
    /// 1, p.
    Affine,
    /// 1, p, p².
    Quadratic,
    /// 1, cos p, sin p, cos² p, sin p cos p (the trigonometric polynomials of degree 2, written in the
    /// b = cos ζ_L, a = sin ζ_L of the corrected eqs. (23)-(24)).
    Trigonometric2,
}

impl Basis {
    /// The basis the equations are polynomial in, for a kept kind; `None` for a kind that cannot be kept.
    pub fn of(kind: ParameterKind) -> Option<Self> {
        Some(match kind {
            // The stiffness is linear in the parameter and the modal damping 2ζωμ goes with ω ∝ √p
            // (for E also through a G given by Poisson's ratio).
            ParameterKind::YoungsModulus
            | ParameterKind::BendingStiffnessW
            | ParameterKind::BendingStiffnessV
            | ParameterKind::TorsionalStiffness => Self::SqrtQuadratic,
            ParameterKind::BodyMass => Self::Affine,
            ParameterKind::HubOffset => Self::Quadratic,
            ParameterKind::Roll => Self::Trigonometric2,
            _ => return None,
        })
    }
    pub(super) fn name(self) -> &'static str {
        match self {
            Self::SqrtQuadratic => "(1, √p, p)",
            Self::Affine => "(1, p)",
            Self::Quadratic => "(1, p, p²)",
            Self::Trigonometric2 => "(1, cos p, sin p, cos² p, sin p cos p)",
        }
    }
    /// The basis functions at a value.
    pub(super) fn eval<S: Scalar>(self, p: &S) -> Vec<S> {
        match self {
            Self::SqrtQuadratic => vec![S::one(), p.sqrt(), p.clone()],
            Self::Affine => vec![S::one(), p.clone()],
            Self::Quadratic => vec![S::one(), p.clone(), p.clone() * p.clone()],
            Self::Trigonometric2 => {
                let (s, c) = p.sin_cos();
                vec![S::one(), c.clone(), s.clone(), c.clone() * c.clone(), s * c]
            }
        }
    }
    /// Interpolation points around the nominal value p0 (one per function) and one check point off them.
    pub(super) fn samples(self, p0: f64) -> (Vec<f64>, f64) {
        match self {
            Self::SqrtQuadratic => (vec![p0, 2.25 * p0, 4.0 * p0], 1.7 * p0),
            Self::Affine => {
                let d = p0.abs().max(0.1);
                (vec![p0, p0 + d], p0 + 0.37 * d)
            }
            Self::Quadratic => {
                let d = 0.5 * p0.abs().max(0.02);
                (vec![p0, p0 + d, p0 + 2.0 * d], p0 + 0.7 * d)
            }
            Self::Trigonometric2 => ((0..5).map(|j| p0 + 0.5 * j as f64).collect(), p0 + 0.33),
        }
    }
}

/// A parameter kept as a symbol.
#[derive(Clone, Debug)]
pub struct Parameter {
    /// What it is.
    pub kind: ParameterKind,
    /// The link or joint it belongs to.
    pub target: String,
    /// Its value in the robot file (SI units).
    pub nominal: f64,
    /// The basis it is interpolated in ([`Basis::of`]).
    pub basis: Basis,
    /// The symbol's plain name, e.g. `EI_z`, or `EI_z[forearm]` when the robot has several candidates.
    pub(super) name: String,
    /// The symbol's LaTeX.
    pub(super) latex: String,
}

impl Parameter {
    /// Resolves a `--keep` spec `NAME[:TARGET]` against a robot.
    ///
    /// # Errors
    /// [`SymbolicError::UnknownParameter`], [`SymbolicError::BadTarget`], [`SymbolicError::AmbiguousTarget`].
    pub fn parse(spec: &str, robot: &RobotDescription) -> Result<Self, SymbolicError> {
        let (name, target) = match spec.split_once(':') {
            Some((n, t)) => (n.trim(), Some(t.trim())),
            None => (spec.trim(), None),
        };
        let kind = ParameterKind::parse(name, &KEPT).map_err(|e| match e {
            ParameterNameError::Unknown { .. } => SymbolicError::UnknownParameter {
                given: spec.to_string(),
            },
            other => SymbolicError::ParameterName(other),
        })?;
        let basis = Basis::of(kind).ok_or_else(|| SymbolicError::UnknownParameter {
            given: spec.to_string(),
        })?;
        let (expected, candidates): (&'static str, Vec<String>) = match kind {
            ParameterKind::TorsionalStiffness => (
                "a twisting flexible link",
                robot
                    .links()
                    .iter()
                    .filter(|l| l.flexible().is_some_and(|f| f.modes_t() > 0))
                    .map(|l| l.name.clone())
                    .collect(),
            ),
            ParameterKind::YoungsModulus
            | ParameterKind::BendingStiffnessW
            | ParameterKind::BendingStiffnessV => (
                "a flexible link",
                robot
                    .links()
                    .iter()
                    .filter(|l| l.flexible().is_some())
                    .map(|l| l.name.clone())
                    .collect(),
            ),
            ParameterKind::BodyMass => {
                // Default candidates: rigid links fixed to a beam (payloads); any rigid link with an
                // inertial may be named.
                let payloads: Vec<String> = robot
                    .joints()
                    .iter()
                    .filter(|j| {
                        j.kind == JointKind::Fixed
                            && robot
                                .link(&j.parent)
                                .is_some_and(|l| l.flexible().is_some())
                            && robot.link(&j.child).is_some_and(|l| l.inertial.is_some())
                    })
                    .map(|j| j.child.clone())
                    .collect();
                if target.is_some() {
                    (
                        "a rigid link with an <inertial>",
                        robot
                            .links()
                            .iter()
                            .filter(|l| l.flexible().is_none() && l.inertial.is_some())
                            .map(|l| l.name.clone())
                            .collect(),
                    )
                } else {
                    ("payload link (a rigid link fixed to a beam)", payloads)
                }
            }
            ParameterKind::HubOffset | ParameterKind::Roll => (
                "a fixed joint that clamps a flexible link to a rigid one",
                robot
                    .joints()
                    .iter()
                    .filter(|j| {
                        j.kind == JointKind::Fixed
                            && robot.link(&j.child).is_some_and(|l| l.flexible().is_some())
                            && robot
                                .link(&j.parent)
                                .is_some_and(|l| l.flexible().is_none())
                    })
                    .map(|j| j.name.clone())
                    .collect(),
            ),
            _ => {
                return Err(SymbolicError::UnknownParameter {
                    given: spec.to_string(),
                });
            }
        };
        let target = match target {
            Some(t) => {
                if !candidates.iter().any(|c| c == t) {
                    return Err(SymbolicError::BadTarget {
                        parameter: kind.name().into(),
                        target: t.into(),
                        expected,
                        candidates: list(&candidates),
                    });
                }
                t.to_string()
            }
            None if candidates.len() == 1 => candidates[0].clone(),
            None => {
                return Err(SymbolicError::AmbiguousTarget {
                    parameter: kind.name().into(),
                    expected,
                    candidates: list(&candidates),
                });
            }
        };
        if kind == ParameterKind::BodyMass
            && let Some(beam) = loaded_beam_carrying(robot, &target)
        {
            return Err(SymbolicError::ChangesShapes {
                parameter: kind.name().into(),
                target,
                beam,
            });
        }
        let nominal = get(robot, kind, &target);
        let (name, latex) = if candidates.len() == 1 {
            (kind.name().to_string(), latex(kind).to_string())
        } else {
            (
                format!("{}[{target}]", kind.name()),
                format!(r"{}^{{\mathrm{{{}}}}}", latex(kind), tex_escape(&target)),
            )
        };
        Ok(Self {
            kind,
            target,
            nominal,
            basis,
            name,
            latex,
        })
    }
    /// The symbol's plain name, e.g. `EI_z` (in generated code the parameter is `params[k]`).
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The symbol's LaTeX.
    pub fn latex(&self) -> &str {
        &self.latex
    }
}

/// The flexible link, if any, whose clamped-tip-mass basis has rigid link `link` in its tip body: the
/// first beam up the tree from `link` whose joint toward it is mounted at the beam's tip station.
fn loaded_beam_carrying(robot: &RobotDescription, link: &str) -> Option<String> {
    let mut current = link;
    while let Some(j) = robot.joints().iter().find(|j| j.child == current) {
        if let Some(b) = robot.link(&j.parent).and_then(|l| l.beam())
            && b.tip_body.is_some()
            && b.is_tip_station(j.origin.xyz[0])
        {
            return Some(j.parent.clone());
        }
        current = &j.parent;
    }
    None
}

pub(super) fn list(c: &[String]) -> String {
    if c.is_empty() {
        "none".into()
    } else {
        c.join(", ")
    }
}

pub(super) fn get(robot: &RobotDescription, kind: ParameterKind, target: &str) -> f64 {
    let link = robot.link(target);
    let flex = link.and_then(|l| l.flexible());
    let joint = robot.joint(target);
    match kind {
        ParameterKind::YoungsModulus => flex.map_or(0.0, |f| f.params().youngs_modulus),
        ParameterKind::BendingStiffnessW => flex.map_or(0.0, |f| f.bending_stiffness_w()),
        ParameterKind::BendingStiffnessV => flex.map_or(0.0, |f| f.bending_stiffness_v()),
        ParameterKind::TorsionalStiffness => {
            flex.and_then(|f| f.torsional_stiffness()).unwrap_or(0.0)
        }
        ParameterKind::BodyMass => link
            .and_then(|l| l.inertial.as_ref())
            .map_or(0.0, |i| i.mass),
        ParameterKind::HubOffset => joint.map_or(0.0, |j| j.origin.xyz[0]),
        ParameterKind::Roll => joint.map_or(0.0, |j| j.origin.rpy[0]),
        // Not a kept kind: `Parameter::parse` refuses it before a value is read.
        _ => 0.0,
    }
}

/// The robot with the parameter set to `value` (chain's [`RobotDescription::set_parameter`], which rebuilds
/// a beam's model from its changed numbers).
pub(super) fn set(
    robot: &mut RobotDescription,
    p: &Parameter,
    value: f64,
) -> Result<(), SymbolicError> {
    robot
        .set_parameter(p.kind, &p.target, value)
        .map_err(|e| SymbolicError::Rebuild {
            parameter: p.kind.name().into(),
            value,
            reason: e.to_string(),
        })
}
