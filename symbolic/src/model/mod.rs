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
//! on has each rigid body that is fixed to a rigid parent merged into it ([`chain::lump_fixed_bodies`]: one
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
//! | `mass[:LINK]` | mass of a rigid link, e.g. a payload fixed at a tip (kg) | 1, m | T and the gravity potential are linear in a rigid body's mass (its centre and central inertia held) |
//! | `h[:JOINT]` | hub offset: x of a clamp joint's origin (m) | 1, h, h² | positions are affine in h, T quadratic in them |
//! | `zeta_L[:JOINT]` | roll misalignment: the clamp's origin roll (rad) | 1, cos ζ, sin ζ, cos² ζ, sin ζ cos ζ | rotations are affine in (cos ζ, sin ζ), T quadratic in them (with sin² = 1 − cos²) |
//!
//! Limits: parameters that change the mode shapes are not polynomial in any fixed basis: the mass of a
//! body in a `clamped-tip-mass` beam's tip body is refused by name, the beam length, density or area fail
//! the check; a joint mounted *on*
//! a beam (where h moves the station along the mode shapes) fails for `h` the same way. Each kept parameter
//! multiplies the number of model builds by the size of its basis.

mod assembly;
mod interpolate;
mod parameter;
mod symbols;

use assembly::collect_all;
pub use assembly::mass_matrix_rows;
use interpolate::{SplitMix, interpolate, is_joint};
use parameter::set;
pub use parameter::{Basis, Parameter};
use symbols::coordinate_symbols;

use crate::expr::{Context, Expr, Tape};
use chain::{ChainModel, ChainWorkspace, RobotDescription, lump_fixed_bodies};

/// Errors of the symbolic model builder.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SymbolicError {
    /// A `--keep` name that is not a keepable parameter.
    #[error(
        "`{given}` is not a parameter that can be kept; choose one of E, EI_z, EI_y (beam link), mass (rigid \
         link), h, zeta_L (clamp joint), optionally with :TARGET"
    )]
    UnknownParameter {
        /// What was given.
        given: String,
    },
    /// A parameter name that could name either of two parameters (`m_p`).
    #[error(transparent)]
    ParameterName(chain::ParameterNameError),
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
    /// A rigid body's mass that enters a beam's clamped-tip-mass eigenproblem (it is in that beam's tip
    /// body): each value gives other mode shapes, so no fixed basis holds the equations.
    #[error(
        "{parameter}: `{target}` is carried by the tip of `{beam}`, whose clamped-tip-mass modes depend on          its mass; pin basis=\"clamped-free\" on that beam to keep it"
    )]
    ChangesShapes {
        /// The parameter.
        parameter: String,
        /// The rigid link.
        target: String,
        /// The flexible link whose basis takes the mass.
        beam: String,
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
            name: model.name().to_string(),
            coordinates: model.coordinate_names().to_vec(),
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
            name: model.name().to_string(),
            coordinates: model.coordinate_names().to_vec(),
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
