//! [`SymbolicRobot`]: the equations of motion M(q)q̈ + h(q, q̇) = τ of a robot as expressions, obtained by
//! running chain's unchanged generic algorithms on [`Expr`], with chosen parameters kept as symbols.
//!
//! **States.** q, q̇, τ are symbols; every parameter is folded to its number from the robot file. The bias
//! is `chain::bias_forces` on `Expr`; the mass matrix is `chain::mass_matrix_body_frames` on `Expr`
//! ([`mass_matrix_rows`]), and q̈ is the square-root-free Cholesky solve ([`chain::ldlt_solve`]). So the
//! expressions are the chain's generic model code, operation for operation (up to the reassociation of
//! constants done by the simplifier). Why that form of M: `chain::mass_matrix` runs the same
//! composite-inertia recursion in root coordinates, where an entry such as the hub-mode coupling b c₁ comes out as b c₁(cos²θ + sin²θ); the
//! values are equal, but a hash-consing simplifier does not know the Pythagorean identity, so the printed
//! rows would carry spurious trigonometric terms, and rotating every inertia to the root costs operations.
//! In body frames the rigid inertias are constants and the rows of eq. (23) come out directly. Against
//! Newton-Euler columns τ(q, 0, e_j) − τ(q, 0, 0) (the other way to form M), the bodies beyond a joint
//! are composed once instead of once per upstream column: the elbow-roll arm's M goes from 3096 to 1829
//! distinct operations.
//!
//! Two steps keep the expressions small without changing what they compute: the model the algorithms run
//! on has each rigid body that is fixed to a rigid parent merged into it ([`lump_fixed_bodies`]: one
//! body's work less per pass), and M, h and q̈ get one pass of [`collect_linear`] (sums collected, equal
//! coefficients shared). On the elbow-roll arm the forward dynamics has 4396 distinct operations
//! (`tests/robots.rs` prints every robot's sizes).
//!
//! **Context.** A [`SymbolicRobot`] owns the [`Context`] its expressions live in, made fresh for it
//! (symbols first: kept parameters, then q, q̇, q̈, τ), so that its expressions, and the generated code
//! named after their creation order, depend only on the robot, and dropping it frees them. The sample
//! models of the kept-parameter interpolation are built in that one context (their equations are
//! combined); a rebuild that only decides which parameter failed the check runs in a context of its own.
//!
//! **Kept parameters.** Parameters are `f64` by design (the model is built and validated in `f64`; mode
//! shapes, modal integrals and the inverted modal mass are computed from them), so a parameter cannot be
//! made symbolic by passing a symbol through the model code. What is exact instead: the equations depend on
//! each parameter below through a *known finite basis* of functions b_k(p), with state-dependent
//! coefficients. The model is built at as many values p_j of the parameter as the basis has functions, the
//! coefficient expressions are recovered by solving the (small, f64) interpolation system
//! Σ_k b_k(p_j) C_k = E(p_j), and E(p) = Σ_k C_k b_k(p) with p a symbol. The structure is then *checked*:
//! the result is evaluated at a parameter value off the interpolation points, at random states, against the
//! f64 model rebuilt at that value (relative 1e-8); a parameter that fails is refused with
//! [`SymbolicError::NotPolynomial`], never returned silently wrong.
//!
//! | `--keep` | parameter | basis | why |
//! |---|---|---|---|
//! | `E[:LINK]` | Young's modulus of a beam (Pa) | 1, √E, E | stiffness K ∝ E; modal damping D = 2ζωμ with ω ∝ √E (the damping *ratios* are held) |
//! | `EI_z[:LINK]`, `EI_y[:LINK]` | bending stiffness of the w (v) plane (N·m²) | 1, √EI, EI | as E, one plane |
//! | `m_p[:LINK]` | mass of a rigid link, e.g. a payload fixed at a tip (kg) | 1, m | T and the gravity potential are linear in a rigid body's mass (its centre and central inertia held) |
//! | `h[:JOINT]` | hub offset: x of a clamp joint's origin (m) | 1, h, h² | positions are affine in h, T quadratic in them |
//! | `zeta_L[:JOINT]` | roll misalignment: the clamp's origin roll (rad) | 1, cos ζ, sin ζ, cos² ζ, sin ζ cos ζ | rotations are affine in (cos ζ, sin ζ), T quadratic in them (with sin² = 1 − cos²) |
//!
//! Limits: parameters that change the mode shapes (a payload with the `clamped-tip-mass` basis, the beam
//! length, density or area) are not polynomial in any fixed basis and fail the check; a joint mounted *on*
//! a beam (where h moves the station along the mode shapes) fails for `h` the same way. Each kept parameter
//! multiplies the number of model builds by the size of its basis.

use crate::expr::{Context, Expr, Tape, collect_linear, size};
use chain::{ChainModel, ChainWorkspace, JointKind, Motion, Mount, RobotDescription};
use flexlink::{FlexibleLink, Scalar};
use nalgebra::{DMatrix, Matrix3};
use num_traits::Zero;

/// Errors of the symbolic model builder.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SymbolicError {
    /// A `--keep` name that is not a keepable parameter.
    #[error(
        "`{given}` is not a parameter that can be kept; choose one of E, EI_z, EI_y (beam link), m_p (rigid \
         link), h, zeta_L (clamp joint), optionally with :TARGET"
    )]
    UnknownParameter {
        /// What was given.
        given: String,
    },
    /// A target that is not a link or joint of the right kind.
    #[error("{parameter}: `{target}` is not {expected}; candidates: {candidates}")]
    BadTarget {
        /// The parameter.
        parameter: String,
        /// The target given or the default sought.
        target: String,
        /// What the target must be.
        expected: &'static str,
        /// The candidates in this robot.
        candidates: String,
    },
    /// No target given and not exactly one candidate.
    #[error("{parameter}: name the {expected} as {parameter}:NAME; candidates: {candidates}")]
    AmbiguousTarget {
        /// The parameter.
        parameter: String,
        /// What the target must be.
        expected: &'static str,
        /// The candidates (possibly none).
        candidates: String,
    },
    /// The same parameter kept twice.
    #[error("{parameter} is kept twice")]
    Duplicate {
        /// The parameter.
        parameter: String,
    },
    /// The model rebuilt at a sample value of the parameter is invalid.
    #[error("{parameter} = {value}: the model cannot be built there: {reason}")]
    Rebuild {
        /// The parameter.
        parameter: String,
        /// The value.
        value: f64,
        /// Why.
        reason: String,
    },
    /// The equations are not in the parameter's basis (the structural check failed).
    #[error(
        "{parameter} cannot be kept: the equations are not of the form Σ C_k(q, q̇)·b_k({parameter}) with b = \
         {basis} (relative mismatch {mismatch:.1e} off the interpolation points); it changes the mode \
         shapes or enters non-polynomially"
    )]
    NotPolynomial {
        /// The parameter.
        parameter: String,
        /// The basis tried.
        basis: &'static str,
        /// The mismatch found.
        mismatch: f64,
    },
}

/// Which physical parameter is kept.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParameterKind {
    /// Young's modulus E of a beam (Pa).
    YoungsModulus,
    /// E·I_z, the w-plane bending stiffness (N·m²).
    BendingStiffnessW,
    /// E·I_y, the v-plane bending stiffness (N·m²).
    BendingStiffnessV,
    /// Mass of a rigid link (kg).
    Mass,
    /// Hub offset: x of a clamp joint's origin (m).
    HubOffset,
    /// Roll misalignment: roll of a clamp joint's origin (rad).
    Roll,
}

impl ParameterKind {
    fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "E" => Self::YoungsModulus,
            "EI_z" => Self::BendingStiffnessW,
            "EI_y" => Self::BendingStiffnessV,
            "m_p" => Self::Mass,
            "h" => Self::HubOffset,
            "zeta_L" => Self::Roll,
            _ => return None,
        })
    }
    fn name(self) -> &'static str {
        match self {
            Self::YoungsModulus => "E",
            Self::BendingStiffnessW => "EI_z",
            Self::BendingStiffnessV => "EI_y",
            Self::Mass => "m_p",
            Self::HubOffset => "h",
            Self::Roll => "zeta_L",
        }
    }
    fn latex(self) -> &'static str {
        match self {
            Self::YoungsModulus => "E",
            Self::BendingStiffnessW => "EI_{z}",
            Self::BendingStiffnessV => "EI_{y}",
            Self::Mass => "m_{p}",
            Self::HubOffset => "h",
            Self::Roll => r"\zeta_{L}",
        }
    }
    /// The basis the equations are polynomial in, for this parameter.
    pub fn basis(self) -> Basis {
        match self {
            Self::YoungsModulus | Self::BendingStiffnessW | Self::BendingStiffnessV => {
                Basis::SqrtQuadratic
            }
            Self::Mass => Basis::Affine,
            Self::HubOffset => Basis::Quadratic,
            Self::Roll => Basis::Trigonometric2,
        }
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
    fn name(self) -> &'static str {
        match self {
            Self::SqrtQuadratic => "(1, √p, p)",
            Self::Affine => "(1, p)",
            Self::Quadratic => "(1, p, p²)",
            Self::Trigonometric2 => "(1, cos p, sin p, cos² p, sin p cos p)",
        }
    }
    /// The basis functions at a value.
    fn eval<S: Scalar>(self, p: &S) -> Vec<S> {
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
    fn samples(self, p0: f64) -> (Vec<f64>, f64) {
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
    /// The basis it is interpolated in ([`ParameterKind::basis`]).
    pub basis: Basis,
    /// The symbol's plain name, e.g. `EI_z`, or `EI_z[forearm]` when the robot has several candidates.
    name: String,
    /// The symbol's LaTeX.
    latex: String,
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
        let kind = ParameterKind::parse(name).ok_or_else(|| SymbolicError::UnknownParameter {
            given: spec.to_string(),
        })?;
        let (expected, candidates): (&'static str, Vec<String>) = match kind {
            ParameterKind::YoungsModulus
            | ParameterKind::BendingStiffnessW
            | ParameterKind::BendingStiffnessV => (
                "a flexible link",
                robot
                    .links
                    .iter()
                    .filter(|l| l.flexible.is_some())
                    .map(|l| l.name.clone())
                    .collect(),
            ),
            ParameterKind::Mass => {
                // Default candidates: rigid links fixed to a beam (payloads); any rigid link with an
                // inertial may be named.
                let payloads: Vec<String> = robot
                    .joints
                    .iter()
                    .filter(|j| {
                        j.kind == JointKind::Fixed
                            && robot.link(&j.parent).is_some_and(|l| l.flexible.is_some())
                            && robot.link(&j.child).is_some_and(|l| l.inertial.is_some())
                    })
                    .map(|j| j.child.clone())
                    .collect();
                if target.is_some() {
                    (
                        "a rigid link with an <inertial>",
                        robot
                            .links
                            .iter()
                            .filter(|l| l.flexible.is_none() && l.inertial.is_some())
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
                    .joints
                    .iter()
                    .filter(|j| {
                        j.kind == JointKind::Fixed
                            && robot.link(&j.child).is_some_and(|l| l.flexible.is_some())
                            && robot.link(&j.parent).is_some_and(|l| l.flexible.is_none())
                    })
                    .map(|j| j.name.clone())
                    .collect(),
            ),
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
        let nominal = get(robot, kind, &target);
        let (name, latex) = if candidates.len() == 1 {
            (kind.name().to_string(), kind.latex().to_string())
        } else {
            (
                format!("{}[{target}]", kind.name()),
                format!(r"{}^{{\mathrm{{{}}}}}", kind.latex(), tex_escape(&target)),
            )
        };
        Ok(Self {
            kind,
            target,
            nominal,
            basis: kind.basis(),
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

fn list(c: &[String]) -> String {
    if c.is_empty() {
        "none".into()
    } else {
        c.join(", ")
    }
}

fn get(robot: &RobotDescription, kind: ParameterKind, target: &str) -> f64 {
    let link = robot.link(target);
    let flex = link.and_then(|l| l.flexible.as_ref());
    let joint = robot.joint(target);
    match kind {
        ParameterKind::YoungsModulus => flex.map_or(0.0, |f| f.params().youngs_modulus),
        ParameterKind::BendingStiffnessW => flex.map_or(0.0, |f| f.bending_stiffness_w()),
        ParameterKind::BendingStiffnessV => flex.map_or(0.0, |f| f.bending_stiffness_v()),
        ParameterKind::Mass => link
            .and_then(|l| l.inertial.as_ref())
            .map_or(0.0, |i| i.mass),
        ParameterKind::HubOffset => joint.map_or(0.0, |j| j.origin.xyz[0]),
        ParameterKind::Roll => joint.map_or(0.0, |j| j.origin.rpy[0]),
    }
}

/// The robot with the parameter set to `value`.
fn set(robot: &mut RobotDescription, p: &Parameter, value: f64) -> Result<(), SymbolicError> {
    let rebuild = |reason: String| SymbolicError::Rebuild {
        parameter: p.kind.name().into(),
        value,
        reason,
    };
    match p.kind {
        ParameterKind::YoungsModulus
        | ParameterKind::BendingStiffnessW
        | ParameterKind::BendingStiffnessV => {
            let link = robot
                .links
                .iter_mut()
                .find(|l| l.name == p.target)
                .ok_or_else(|| rebuild("no such link".into()))?;
            let f = link
                .flexible
                .as_ref()
                .ok_or_else(|| rebuild("not flexible".into()))?;
            let mut params = f.params().clone();
            match p.kind {
                ParameterKind::YoungsModulus => params.youngs_modulus = value,
                ParameterKind::BendingStiffnessW => {
                    params.section.i_z = value / params.youngs_modulus
                }
                _ => params.section.i_y = value / params.youngs_modulus,
            }
            link.flexible = Some(FlexibleLink::new(params).map_err(|e| rebuild(e.to_string()))?);
        }
        ParameterKind::Mass => {
            let inertial = robot
                .links
                .iter_mut()
                .find(|l| l.name == p.target)
                .and_then(|l| l.inertial.as_mut())
                .ok_or_else(|| rebuild("no <inertial>".into()))?;
            inertial.mass = value;
        }
        ParameterKind::HubOffset | ParameterKind::Roll => {
            let joint = robot
                .joints
                .iter_mut()
                .find(|j| j.name == p.target)
                .ok_or_else(|| rebuild("no such joint".into()))?;
            if p.kind == ParameterKind::HubOffset {
                joint.origin.xyz[0] = value;
            } else {
                joint.origin.rpy[0] = value;
            }
        }
    }
    Ok(())
}

/// `s` with LaTeX's special characters escaped (`_` → `\_`).
pub fn tex_escape(s: &str) -> String {
    s.replace('_', r"\_")
}

/// What a coordinate is, for naming its symbols.
#[derive(Clone, Debug, PartialEq)]
struct CoordinateSymbol {
    /// LaTeX base letter (`\theta`, `q`, `p`).
    base: String,
    /// Subscript (joint name or mode number), if any.
    sub: Option<String>,
    /// Superscript (link name when several links are flexible), if any.
    sup: Option<String>,
}

impl CoordinateSymbol {
    fn latex(&self, decoration: &str) -> String {
        let mut s = if decoration.is_empty() {
            self.base.clone()
        } else {
            format!(r"\{decoration}{{{}}}", self.base)
        };
        if let Some(sub) = &self.sub {
            s.push_str(&format!("_{{{sub}}}"));
        }
        if let Some(sup) = &self.sup {
            s.push_str(&format!(r"^{{\mathrm{{{sup}}}}}"));
        }
        s
    }
}

fn coordinate_symbols(model: &ChainModel) -> Vec<CoordinateSymbol> {
    let nq = model.nq();
    let mut out: Vec<Option<CoordinateSymbol>> = vec![None; nq];
    let joints = model
        .bodies
        .iter()
        .filter(|b| b.coordinate.is_some())
        .count();
    let flexible = model.bodies.iter().filter(|b| b.flexible.is_some()).count();
    for b in &model.bodies {
        if let Some(i) = b.coordinate {
            out[i] = Some(CoordinateSymbol {
                base: r"\theta".into(),
                sub: (joints > 1).then(|| format!(r"\mathrm{{{}}}", tex_escape(&b.joint))),
                sup: None,
            });
        }
        if let Some(f) = &b.flexible {
            let sup = (flexible > 1).then(|| tex_escape(&b.name));
            for k in 0..f.modes_w() {
                out[b.modal_offset + k] = Some(CoordinateSymbol {
                    base: "q".into(),
                    sub: Some((k + 1).to_string()),
                    sup: sup.clone(),
                });
            }
            for k in 0..f.modes_v() {
                out[b.modal_offset + f.modes_w() + k] = Some(CoordinateSymbol {
                    base: "p".into(),
                    sub: Some((k + 1).to_string()),
                    sup: sup.clone(),
                });
            }
        }
    }
    out.into_iter()
        .enumerate()
        .map(|(i, s)| {
            s.unwrap_or_else(|| CoordinateSymbol {
                base: "x".into(),
                sub: Some(i.to_string()),
                sup: None,
            })
        })
        .collect()
}

/// The equations of motion of a robot as expressions (see the module docs).
///
/// The robot owns the [`Context`] its expressions live in ([`SymbolicRobot::context`]): dropping the robot
/// frees them. [`crate::equations`], [`crate::robot_module`] and [`crate::robot_sizes`] enter it
/// themselves; to work on the expressions directly (evaluate them with a [`Tape`], differentiate, print),
/// enter it first: `let _scope = robot.context().enter();`.
#[derive(Clone, Debug)]
pub struct SymbolicRobot {
    /// Robot name.
    pub name: String,
    /// Coordinate names, in the model's order.
    pub coordinates: Vec<String>,
    /// Whether coordinate i is a joint coordinate (else modal).
    pub is_joint: Vec<bool>,
    /// Coordinate symbols q (`q[i]`).
    pub q: Vec<Expr>,
    /// Rate symbols q̇ (`qd[i]`).
    pub qd: Vec<Expr>,
    /// Acceleration symbols q̈ (`qdd[i]`), used by the printed equations.
    pub qdd: Vec<Expr>,
    /// Generalised-force symbols τ (`tau[i]`).
    pub tau: Vec<Expr>,
    /// Kept parameters (symbols `params[k]` in generated code).
    pub parameters: Vec<Parameter>,
    /// M(q), row-major nq × nq (the upper triangle mirrors the lower).
    pub mass: Vec<Expr>,
    /// h(q, q̇): Coriolis, centrifugal, gravity, elastic, damping and friction terms.
    pub bias: Vec<Expr>,
    /// q̈ = M⁻¹(τ − h) by Cholesky without pivoting.
    pub acceleration: Vec<Expr>,
    /// The symbols of `parameters`, in order.
    parameter_symbols: Vec<Expr>,
    /// The context that owns every expression above.
    context: Context,
}

impl SymbolicRobot {
    fn symbols(model: &ChainModel) -> (Vec<Expr>, Vec<Expr>, Vec<Expr>, Vec<Expr>) {
        let cs = coordinate_symbols(model);
        let make = |prefix: &str, decoration: &str| -> Vec<Expr> {
            cs.iter()
                .enumerate()
                .map(|(i, c)| Expr::symbol(&format!("{prefix}[{i}]"), &c.latex(decoration)))
                .collect()
        };
        let tau = cs
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let latex = match &c.sub {
                    Some(s) if c.base == r"\theta" => format!(r"\tau_{{{s}}}"),
                    _ if c.base == r"\theta" => r"\tau".to_string(),
                    _ => format!(r"Q_{{{}}}", c.latex("")),
                };
                Expr::symbol(&format!("tau[{i}]"), &latex)
            })
            .collect();
        (make("q", ""), make("qd", "dot"), make("qdd", "ddot"), tau)
    }

    /// The equations of `model` with every parameter folded (the states-only path), in a context of their
    /// own.
    pub fn new(model: &ChainModel) -> Self {
        let context = Context::new();
        let _scope = context.enter();
        let (q, qd, qdd, tau) = Self::symbols(model);
        let nq = model.nq();
        let lumped = lump_fixed_bodies(model);
        let mut ws = ChainWorkspace::<Expr>::new(&lumped);
        // The unchanged generic code on expressions: bias, mass matrix by composite inertias in body frames, Cholesky.
        let bias = chain::bias_forces(&lumped, &mut ws, &q, &qd)
            .as_slice()
            .to_vec();
        let mass = mass_matrix_rows(&lumped, &q);
        let rhs: Vec<Expr> = (0..nq).map(|i| tau[i] - bias[i]).collect();
        let acceleration = chain::ldlt_solve(nq, &mass, &rhs);
        let (mass, bias, acceleration) = collect_all(nq, &mass, &bias, &acceleration);
        Self {
            name: model.name.clone(),
            coordinates: model.coordinate_names.clone(),
            is_joint: is_joint(model),
            q,
            qd,
            qdd,
            tau,
            parameters: Vec::new(),
            mass,
            bias,
            acceleration,
            parameter_symbols: Vec::new(),
            context: context.clone(),
        }
    }

    /// The equations of `robot` with gravity `gravity` (m/s², root frame) and the parameters `keep` (specs
    /// `NAME[:TARGET]`, see the module docs) left as symbols; every other parameter folded.
    ///
    /// # Errors
    /// A [`SymbolicError`] naming the parameter: unknown, ambiguous target, duplicate, a sample model that
    /// cannot be built, or equations that are not in the parameter's basis.
    pub fn with_parameters(
        robot: &RobotDescription,
        gravity: [f64; 3],
        keep: &[String],
    ) -> Result<Self, SymbolicError> {
        let mut params: Vec<Parameter> = Vec::new();
        for spec in keep {
            let p = Parameter::parse(spec, robot)?;
            if params
                .iter()
                .any(|o| o.kind == p.kind && o.target == p.target)
            {
                return Err(SymbolicError::Duplicate {
                    parameter: p.name().to_string(),
                });
            }
            params.push(p);
        }
        Self::from_parameters(robot, gravity, params)
    }

    /// As [`SymbolicRobot::with_parameters`], from resolved parameters (whose basis may be chosen).
    ///
    /// # Errors
    /// As [`SymbolicRobot::with_parameters`].
    pub fn from_parameters(
        robot: &RobotDescription,
        gravity: [f64; 3],
        params: Vec<Parameter>,
    ) -> Result<Self, SymbolicError> {
        let model = ChainModel::new(robot, gravity).map_err(|e| SymbolicError::Rebuild {
            parameter: "gravity".into(),
            value: f64::NAN,
            reason: e.to_string(),
        })?;
        if params.is_empty() {
            return Ok(Self::new(&model));
        }
        let context = Context::new();
        let _scope = context.enter();
        let symbols: Vec<Expr> = params
            .iter()
            .map(|p| Expr::symbol(&p.name, &p.latex))
            .collect();
        let (q, qd, qdd, tau) = Self::symbols(&model);
        let (mass, bias) = interpolate(robot, gravity, &params, &symbols, &q, &qd)?;
        let nq = model.nq();
        let rhs: Vec<Expr> = (0..nq).map(|i| tau[i] - bias[i]).collect();
        let acceleration = chain::ldlt_solve(nq, &mass, &rhs);
        let (mass, bias, acceleration) = collect_all(nq, &mass, &bias, &acceleration);
        let out = Self {
            name: model.name.clone(),
            coordinates: model.coordinate_names.clone(),
            is_joint: is_joint(&model),
            q,
            qd,
            qdd,
            tau,
            parameters: params,
            mass,
            bias,
            acceleration,
            parameter_symbols: symbols,
            context: context.clone(),
        };
        out.check_parameters(robot, gravity)?;
        Ok(out)
    }

    /// Number of coordinates.
    pub fn nq(&self) -> usize {
        self.q.len()
    }

    /// The parameter symbols, in order.
    pub fn parameter_symbols(&self) -> Vec<Expr> {
        self.parameter_symbols.clone()
    }

    /// The context that owns this robot's expressions.
    pub fn context(&self) -> &Context {
        &self.context
    }

    /// The structural check of the module docs: every parameter at its check point at once, two random
    /// states, M and h against the f64 model rebuilt there.
    fn check_parameters(
        &self,
        robot: &RobotDescription,
        gravity: [f64; 3],
    ) -> Result<(), SymbolicError> {
        let mut r = robot.clone();
        let mut values = Vec::new();
        for p in &self.parameters {
            let v = p.basis.samples(p.nominal).1;
            set(&mut r, p, v)?;
            values.push(v);
        }
        let model = ChainModel::new(&r, gravity).map_err(|e| SymbolicError::Rebuild {
            parameter: "gravity".into(),
            value: f64::NAN,
            reason: e.to_string(),
        })?;
        let nq = self.nq();
        let mut inputs = self.q.clone();
        inputs.extend(&self.qd);
        inputs.extend(self.parameter_symbols());
        let roots: Vec<Expr> = self.mass.iter().chain(&self.bias).copied().collect();
        let tape =
            Tape::new(&roots, &inputs).expect("M and h depend on q, q̇ and the kept parameters");
        let mut ws = ChainWorkspace::<f64>::new(&model);
        let mut rng = SplitMix(0x5EED);
        let mut worst = 0.0f64;
        for _ in 0..2 {
            let (q, qd) = rng.state(&self.is_joint);
            let m = chain::mass_matrix(&model, &mut ws, &q).clone();
            let h = chain::bias_forces(&model, &mut ws, &q, &qd).clone();
            let mut x = q.clone();
            x.extend(&qd);
            x.extend(&values);
            let got = tape.eval(&x);
            let scale_m = m.amax().max(f64::MIN_POSITIVE);
            let scale_h = h.amax().max(f64::MIN_POSITIVE);
            for k in 0..nq * nq {
                worst = worst.max((got[k] - m[(k / nq, k % nq)]).abs() / scale_m);
            }
            for i in 0..nq {
                worst = worst.max((got[nq * nq + i] - h[i]).abs() / scale_h);
            }
        }
        if worst.is_finite() && worst <= 1e-8 {
            return Ok(());
        }
        // Name the first parameter that fails on its own.
        let culprit = if self.parameters.len() == 1 {
            &self.parameters[0]
        } else {
            self.parameters
                .iter()
                .find(|p| Self::from_parameters(robot, gravity, vec![(*p).clone()]).is_err())
                .unwrap_or(&self.parameters[0])
        };
        Err(SymbolicError::NotPolynomial {
            parameter: culprit.name().to_string(),
            basis: culprit.basis.name(),
            mismatch: worst,
        })
    }
}

/// The mass matrix, row-major, by `chain::mass_matrix_body_frames`: the composite-inertia recursion in
/// body frames, where rigid inertias, motion subspaces and rigid mounts are constants and only the joint
/// rotations and the beam mounts' poses depend on q (see the module docs for why this form). M is
/// symmetric (the chain is Lagrangian, `chain/tests/dynamics.rs`), so the upper triangle is the lower's
/// mirror and generated code computes each entry once. Generic, so that the symbolic path's derivatives
/// can be checked against dual numbers running the same code.
pub fn mass_matrix_rows<S: Scalar>(model: &ChainModel, q: &[S]) -> Vec<S> {
    let nq = model.nq();
    let mut ws = ChainWorkspace::<S>::new(model);
    let m = chain::mass_matrix_body_frames(model, &mut ws, q);
    let mut full = vec![S::zero(); nq * nq];
    for j in 0..nq {
        for i in j..nq {
            full[j * nq + i] = m[(i, j)].clone();
            full[i * nq + j] = m[(i, j)].clone();
        }
    }
    full
}

/// M, h and q̈ with their sums collected ([`collect_linear`], one pass over all three so that what they
/// share stays shared), unless that does not make them smaller.
fn collect_all(
    nq: usize,
    mass: &[Expr],
    bias: &[Expr],
    acc: &[Expr],
) -> (Vec<Expr>, Vec<Expr>, Vec<Expr>) {
    let all: Vec<Expr> = mass.iter().chain(bias).chain(acc).copied().collect();
    let collected = collect_linear(&all);
    let mut out = if size(&collected).dag_operations < size(&all).dag_operations {
        collected
    } else {
        all
    };
    let acc = out.split_off(nq * nq + nq);
    let bias = out.split_off(nq * nq);
    (out, bias, acc)
}

/// The same chain with every rigid body that hangs by a fixed joint from a rigid parent merged into that
/// parent (its mass, first moment and inertia moved to the parent's frame, its children re-mounted on
/// the parent): the two move as one body, so M and h are unchanged (to round-off), and the generic
/// algorithms below do one body's work less per Newton-Euler pass (the elbow-roll arm's payload, fixed to
/// the wrist housing, saves it in each of the 13 mass-matrix columns). A body on a beam, or carrying a
/// beam, is kept as it is.
pub fn lump_fixed_bodies(model: &ChainModel) -> ChainModel {
    let mut out = model.clone();
    let rigid_fixed = |m: &ChainModel, b: usize| {
        let body = &m.bodies[b];
        body.motion == Motion::Fixed
            && body.flexible.is_none()
            && matches!(body.mount, Mount::Rigid { .. })
            && body.parent.is_some_and(|p| m.bodies[p].flexible.is_none())
    };
    while let Some(b) = (1..out.bodies.len()).find(|&b| rigid_fixed(&out, b)) {
        let body = out.bodies.remove(b);
        let (Some(p), Mount::Rigid { translation: r }) = (body.parent, body.mount) else {
            unreachable!("checked by rigid_fixed")
        };
        let rot = body.mount_rotation;
        // Xᵀ I X of the module chain::algorithm::mass_matrix: (m, Rh + m r, R I Rᵀ + 2(r·Rh)𝟙 − Rh rᵀ −
        // r (Rh)ᵀ + m(|r|²𝟙 − r rᵀ)).
        let h = rot * body.first_moment;
        let m = body.mass;
        let inertia = rot * body.inertia * rot.transpose()
            + Matrix3::identity() * (2.0 * r.dot(&h) + m * r.dot(&r))
            - h * r.transpose()
            - r * h.transpose()
            - r * r.transpose() * m;
        let parent = &mut out.bodies[p];
        parent.mass += m;
        parent.first_moment += h + r * m;
        parent.inertia += inertia;
        for c in out.bodies.iter_mut() {
            match c.parent {
                Some(x) if x == b => {
                    c.parent = Some(p);
                    if let Mount::Rigid { translation } = &mut c.mount {
                        *translation = r + rot * *translation;
                    }
                    c.mount_rotation = rot * c.mount_rotation;
                }
                Some(x) if x > b => c.parent = Some(x - 1),
                _ => {}
            }
        }
    }
    out
}

/// The reproducible generator (SplitMix64) of the structural check's states.
struct SplitMix(u64);

impl SplitMix {
    /// The next number, uniform in [0, 1).
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [−a, a].
    fn symmetric(&mut self, a: f64) -> f64 {
        a * (2.0 * self.next_f64() - 1.0)
    }
    /// A state (q, q̇): joint coordinates in [−π, π] rad (or m), joint rates in [−2, 2], modal coordinates
    /// in [−5, 5] mm and modal rates in [−0.05, 0.05] m/s (small deflections, where M is positive definite).
    fn state(&mut self, is_joint: &[bool]) -> (Vec<f64>, Vec<f64>) {
        let q = is_joint
            .iter()
            .map(|&j| self.symmetric(if j { std::f64::consts::PI } else { 5e-3 }))
            .collect();
        let qd = is_joint
            .iter()
            .map(|&j| self.symmetric(if j { 2.0 } else { 0.05 }))
            .collect();
        (q, qd)
    }
}

fn is_joint(model: &ChainModel) -> Vec<bool> {
    let mut v = vec![false; model.nq()];
    for b in &model.bodies {
        if let Some(i) = b.coordinate {
            v[i] = true;
        }
    }
    v
}

/// M (row-major) and h.
type MassBias = (Vec<Expr>, Vec<Expr>);

/// M and h with `params` kept, by interpolation over each parameter's basis (recursively, one parameter
/// after another: a tensor-product interpolation).
fn interpolate(
    robot: &RobotDescription,
    gravity: [f64; 3],
    params: &[Parameter],
    symbols: &[Expr],
    q: &[Expr],
    qd: &[Expr],
) -> Result<MassBias, SymbolicError> {
    let (Some((p, rest)), Some((symbol, rest_symbols))) =
        (params.split_first(), symbols.split_first())
    else {
        let model = ChainModel::new(robot, gravity).map_err(|e| SymbolicError::Rebuild {
            parameter: "gravity".into(),
            value: f64::NAN,
            reason: e.to_string(),
        })?;
        let model = lump_fixed_bodies(&model);
        let mut ws = ChainWorkspace::<Expr>::new(&model);
        let mass = mass_matrix_rows(&model, q);
        let bias = chain::bias_forces(&model, &mut ws, q, qd)
            .as_slice()
            .to_vec();
        return Ok((mass, bias));
    };
    let (points, _) = p.basis.samples(p.nominal);
    let k = points.len();
    // The interpolation system V_jb = b_b(p_j), with its columns scaled by b_b(p0) (E is ~10¹¹ Pa, so the
    // unscaled columns 1, √E, E differ by 22 orders of magnitude); the inverse is unscaled after.
    let scale: Vec<f64> = p
        .basis
        .eval(&p.nominal)
        .into_iter()
        .map(|s| {
            if s.is_finite() && s.abs() > 1e-3 {
                s
            } else {
                1.0
            }
        })
        .collect();
    let v = DMatrix::from_fn(k, k, |j, b| p.basis.eval(&points[j])[b] / scale[b]);
    let vinv = v
        .try_inverse()
        .ok_or_else(|| SymbolicError::Rebuild {
            parameter: p.name().to_string(),
            value: p.nominal,
            reason: "singular interpolation system".into(),
        })?
        .map_with_location(|b, _, x| x / scale[b]);
    let mut samples = Vec::with_capacity(k);
    for &value in &points {
        let mut r = robot.clone();
        set(&mut r, p, value)?;
        samples.push(interpolate(&r, gravity, rest, rest_symbols, q, qd)?);
    }
    let basis = p.basis.eval(symbol);
    let combine = |pick: &dyn Fn(&MassBias) -> &Vec<Expr>| -> Vec<Expr> {
        let n = pick(&samples[0]).len();
        (0..n)
            .map(|i| {
                let mut total = Expr::zero();
                for (b, basis_b) in basis.iter().enumerate() {
                    let mut coefficient = Expr::zero();
                    for (j, s) in samples.iter().enumerate() {
                        coefficient.add_scaled(&pick(s)[i], vinv[(b, j)]);
                    }
                    total += coefficient * basis_b;
                }
                total
            })
            .collect()
    };
    Ok((combine(&|s| &s.0), combine(&|s| &s.1)))
}
