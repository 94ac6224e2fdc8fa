//! Modal analysis of a linearized chain: natural frequencies (Hz), damping ratios and mode shapes, and in
//! which link and plane each mode lives (its kinetic-energy distribution).
//!
//! * **Symmetric path** ([`ModeMethod::Symmetric`]): without damping or gyroscopic terms and with a
//!   symmetric stiffness (rest, or steady spin about an axis that couples no velocities), the generalized
//!   problem K φ = ω² M φ of the [`SecondOrderForm`](crate::SecondOrderForm) is reduced by the Cholesky factor M = L Lᵀ to the
//!   symmetric L⁻¹ K L⁻ᵀ, solved by nalgebra's `SymmetricEigen` (real shapes, ω² exact to round-off).
//! * **General path** ([`ModeMethod::General`]): the eigenvalues λ of the first-order A from nalgebra's real
//!   Schur form, and each eigenvector by inverse iteration on (A − σI) in complex arithmetic (σ next to λ;
//!   a repeated eigenvalue's vectors are orthogonalised against each other). Rigid-body modes (λ = 0, a
//!   free joint without stiffness) come from the null space of A by SVD, one per rigid degree of freedom.
//!
//! For λ = −ζω_n ± iω_n√(1 − ζ²): `frequency_hz` = |λ|/2π (undamped natural frequency), `damped_frequency_hz`
//! = |Im λ|/2π, `damping_ratio` ζ = −Re λ/|λ|; a complex pair is reported once. The kinetic-energy
//! fractions of a shape φ are e_c = Re(φ̄_c (Mφ)_c)/Re(φᴴMφ) (M the symmetric mass matrix of the
//! coordinate states), summed per link and plane (w along the link's y axis, v along z) and per joint.

use crate::linearize::{JointDrive, LinearSystem, Linearization, LinearizeError, OperatingPoint};
use crate::model::{ChainModel, CoordinateRole};
use flexlink::Plane;
use nalgebra::{Complex, DMatrix, DVector, SymmetricEigen};
use std::f64::consts::TAU;
use std::fmt;
use thiserror::Error;

/// Why a modal analysis failed.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ModesError {
    /// Setting up or computing the linearization failed.
    #[error(transparent)]
    Linearize(#[from] LinearizeError),
    /// The stop check of [`campbell_diagram_until`] asked the sweep to stop.
    #[error("stopped on request before the speed {speed} rad/s ({done} of the speeds done)")]
    Cancelled {
        /// The next speed (rad/s).
        speed: f64,
        /// The speeds done.
        done: usize,
    },
    /// A joint asked both to spin and to be free.
    #[error("joint `{joint}` cannot both spin (prescribed) and be free")]
    SpinAndFree {
        /// The joint.
        joint: String,
    },
    /// The symmetric path was asked for a system it does not fit.
    #[error("the symmetric eigenproblem needs {reason}; use ModeMethod::General")]
    NotSymmetric {
        /// What is missing.
        reason: &'static str,
    },
    /// An eigen-decomposition did not converge.
    #[error("the {what} did not converge")]
    NoConvergence {
        /// Which decomposition.
        what: &'static str,
    },
}

/// Which eigenproblem to solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum ModeMethod {
    /// Symmetric when the system allows it (no damping or gyroscopic terms, symmetric K and M, no current
    /// states), otherwise general.
    #[default]
    Auto,
    /// K φ = ω² M φ, ignoring D (undamped modes); needs a symmetric K and M and no current states.
    Symmetric,
    /// The first-order A.
    General,
}

/// A group of coordinates a mode's energy is summed over.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ModeGroup {
    /// A joint coordinate.
    Joint {
        /// The joint.
        joint: String,
    },
    /// The modal coordinates of one plane of a flexible link.
    Link {
        /// The link.
        link: String,
        /// w (along the link's y) or v (along z).
        plane: Plane,
    },
    /// The twist coordinates of a flexible link (about its x axis).
    Twist {
        /// The link.
        link: String,
    },
    /// The current states (an electrical mode with no kinetic energy).
    Electrical,
}

impl fmt::Display for ModeGroup {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModeGroup::Joint { joint } => write!(f, "joint {joint}"),
            ModeGroup::Link { link, plane } => write!(
                f,
                "{link} {}",
                match plane {
                    Plane::W => "w (along y)",
                    Plane::V => "v (along z)",
                }
            ),
            ModeGroup::Twist { link } => write!(f, "{link} twist (about x)"),
            ModeGroup::Electrical => f.write_str("motor currents"),
        }
    }
}

impl ModeGroup {
    /// A short name for a legend: `forearm w`, `forearm v`, `forearm twist`, `joint elbow`,
    /// `motor currents` (the `Display` form adds the axes: `forearm w (along y)`).
    pub fn short_name(&self) -> String {
        match self {
            ModeGroup::Link { link, plane } => format!(
                "{link} {}",
                match plane {
                    Plane::W => "w",
                    Plane::V => "v",
                }
            ),
            ModeGroup::Twist { link } => format!("{link} twist"),
            other => other.to_string(),
        }
    }
}

/// One mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// The eigenvalue λ (1/s); for a pair, the one with Im λ > 0.
    pub eigenvalue: Complex<f64>,
    /// Undamped natural frequency |λ|/2π (Hz).
    pub frequency_hz: f64,
    /// Damped frequency |Im λ|/2π (Hz).
    pub damped_frequency_hz: f64,
    /// ζ = −Re λ/|λ| (0 for a rigid-body mode, negative for an unstable one).
    pub damping_ratio: f64,
    /// A rigid-body mode (λ = 0).
    pub rigid_body: bool,
    /// The shape over the coordinate states ([`ModalAnalysis::coordinates`]), scaled so that its largest
    /// entry is 1.
    pub shape: Vec<Complex<f64>>,
    /// Kinetic-energy fractions per group, largest first (they sum to 1).
    pub energy: Vec<(ModeGroup, f64)>,
}

impl Mode {
    /// A real eigenvalue λ that is not a rigid-body mode: it does not oscillate. λ < 0 is an overdamped
    /// decay with time constant −1/λ (a motor's electrical or back-EMF damping on a free joint, for
    /// example); λ > 0 a divergence. Its `damping_ratio` (±1) and `frequency_hz` (|λ|/2π) are then no
    /// vibration's.
    pub fn is_real(&self) -> bool {
        !self.rigid_body && self.eigenvalue.im == 0.0 && self.eigenvalue.re != 0.0
    }

    /// The group holding the largest kinetic-energy fraction, and that fraction.
    pub fn dominant(&self) -> (&ModeGroup, f64) {
        self.energy
            .first()
            .map_or((&ModeGroup::Electrical, 1.0), |(g, f)| (g, *f))
    }
}

/// The modes of a linearized system, by increasing natural frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalAnalysis {
    /// Robot name.
    pub robot: String,
    /// The coordinate names of the shapes.
    pub coordinates: Vec<String>,
    /// Which method was used.
    pub method: ModeMethod,
    /// The modes.
    pub modes: Vec<Mode>,
    /// The names of the first-order states the analysis linearized (as [`LinearSystem::state_names`]).
    pub state_names: Vec<String>,
    /// ẋ₀ = f(x₀, u₀) at the operating point, per state: all zero at an equilibrium. Elsewhere (a beam
    /// released undeflected under gravity, a free joint whose weight is not balanced) the modes are those
    /// of the tangent system at a passing state.
    pub state_derivative0: Vec<f64>,
}

impl ModalAnalysis {
    /// The largest |ẋ₀| and its state's name (`None` without states): how far the operating point is from
    /// an equilibrium.
    pub fn equilibrium_distance(&self) -> Option<(&str, f64)> {
        self.state_names
            .iter()
            .zip(&self.state_derivative0)
            .map(|(n, v)| (n.as_str(), v.abs()))
            .fold(None, |best: Option<(&str, f64)>, (n, v)| match best {
                Some((_, b)) if b >= v => best,
                _ => Some((n, v)),
            })
    }
}

/// Set-up of [`modal_analysis`]: every joint is held at its operating motion (prescribed) unless freed;
/// spinning joints turn at a steady rate.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModeOptions {
    /// The pose (and rates, input values, currents) to linearize about; `None` is rest
    /// ([`OperatingPoint::rest`]). Held joints stay at its angles; `spin` sets the rates of its joints.
    pub operating_point: Option<OperatingPoint>,
    /// (joint, Ω in rad/s): steady spin of a prescribed joint.
    pub spin: Vec<(String, f64)>,
    /// Joints left free (torque-driven at zero torque).
    pub free: Vec<String>,
    /// The eigenproblem.
    pub method: ModeMethod,
}

/// Natural frequencies, damping ratios and shapes of `model` about the operating point of `options` (rest,
/// q = 0, by default) or a steady spin, with joints held at their prescribed motion unless `options.free`
/// names them. The linearization is taken at that pose: the configuration-dependent mass matrix M(q) and
/// the gravity stiffness ∂h/∂q there (docs/model.md, "Linearization").
///
/// # Errors
/// [`ModesError::Linearize`] (unknown joints, a singular mass matrix …), [`ModesError::SpinAndFree`],
/// [`ModesError::NoConvergence`].
pub fn modal_analysis(
    model: &ChainModel,
    options: &ModeOptions,
) -> Result<ModalAnalysis, ModesError> {
    let mut lin = Linearization::new(model);
    for j in lin
        .joint_names()
        .iter()
        .map(|s| s.to_string())
        .collect::<Vec<_>>()
    {
        lin.drive(&j, JointDrive::Prescribed)?;
    }
    for j in &options.free {
        if options.spin.iter().any(|(s, _)| s == j) {
            return Err(ModesError::SpinAndFree { joint: j.clone() });
        }
        lin.drive(j, JointDrive::Torque)?;
    }
    let mut op = options
        .operating_point
        .clone()
        .unwrap_or_else(|| OperatingPoint::rest(model));
    for (j, omega) in &options.spin {
        lin.drive(j, JointDrive::Prescribed)?;
        let c = OperatingPoint::coordinate(model, j)?;
        let angle = op.q.get(c).copied().unwrap_or(0.0);
        op = op.with_coordinate(model, j, angle, *omega)?;
    }
    let sys = lin.linearize(&op)?;
    modes_with(&sys, options.method)
}

/// The modes of a linear system ([`ModeMethod::Auto`]).
///
/// # Errors
/// [`ModesError::NoConvergence`].
pub fn modes(sys: &LinearSystem) -> Result<ModalAnalysis, ModesError> {
    modes_with(sys, ModeMethod::Auto)
}

/// The modes of a linear system by the given method.
///
/// # Errors
/// [`ModesError::NotSymmetric`] for [`ModeMethod::Symmetric`] on a system it does not fit,
/// [`ModesError::NoConvergence`].
pub fn modes_with(sys: &LinearSystem, method: ModeMethod) -> Result<ModalAnalysis, ModesError> {
    let so = &sys.second_order;
    let ns = so.coordinates.len();
    let ni = sys.nx() - 2 * ns;
    let m_sym = (&so.mass - so.mass.transpose()).amax() <= 1e-12 * so.mass.amax();
    let k_sym = (&so.stiffness - so.stiffness.transpose()).amax() <= 1e-9 * so.stiffness.amax();
    let d_zero =
        so.damping.amax() <= 1e-12 * (so.stiffness.amax() * so.mass.amax()).sqrt().max(1e-300);
    // Every joint held and no flexible link (a rigid robot): no state, so no mode. nalgebra's
    // decompositions panic on an empty matrix, so this is answered here.
    if sys.nx() == 0 {
        return Ok(ModalAnalysis {
            robot: sys.robot.clone(),
            coordinates: so.coordinates.clone(),
            method: if method == ModeMethod::General {
                ModeMethod::General
            } else {
                ModeMethod::Symmetric
            },
            modes: Vec::new(),
            state_names: sys.state_names.clone(),
            state_derivative0: sys.state_derivative0.clone(),
        });
    }
    let (used, modes) = match method {
        ModeMethod::Symmetric => {
            if ni > 0 {
                return Err(ModesError::NotSymmetric {
                    reason: "no current states",
                });
            }
            if !(m_sym && k_sym) {
                return Err(ModesError::NotSymmetric {
                    reason: "a symmetric mass and stiffness (no prescribed-acceleration inputs, an equilibrium)",
                });
            }
            (ModeMethod::Symmetric, symmetric_modes(sys)?)
        }
        ModeMethod::Auto if ni == 0 && m_sym && k_sym && d_zero => {
            (ModeMethod::Symmetric, symmetric_modes(sys)?)
        }
        _ => (ModeMethod::General, general_modes(sys)?),
    };
    Ok(ModalAnalysis {
        robot: sys.robot.clone(),
        coordinates: so.coordinates.clone(),
        method: used,
        modes,
        state_names: sys.state_names.clone(),
        state_derivative0: sys.state_derivative0.clone(),
    })
}

fn groups(sys: &LinearSystem) -> Vec<ModeGroup> {
    sys.coordinates
        .iter()
        .map(|r| match r {
            CoordinateRole::Joint { joint } => ModeGroup::Joint {
                joint: joint.clone(),
            },
            CoordinateRole::Modal { link, plane, .. } => ModeGroup::Link {
                link: link.clone(),
                plane: *plane,
            },
            CoordinateRole::Twist { link, .. } => ModeGroup::Twist { link: link.clone() },
        })
        .collect()
}

/// Kinetic-energy fractions of shape `phi` per group, largest first.
fn energy(sys: &LinearSystem, phi: &[Complex<f64>]) -> Vec<(ModeGroup, f64)> {
    let m = &sys.second_order.kinetic_mass;
    let n = phi.len();
    let mut e = vec![0.0; n];
    let mut total = 0.0;
    for i in 0..n {
        let mut mp = Complex::new(0.0, 0.0);
        for j in 0..n {
            mp += phi[j] * m[(i, j)];
        }
        e[i] = (phi[i].conj() * mp).re;
        total += e[i];
    }
    if total.is_nan() || total <= 0.0 {
        return vec![(ModeGroup::Electrical, 1.0)];
    }
    let mut out: Vec<(ModeGroup, f64)> = Vec::new();
    for (g, v) in groups(sys).into_iter().zip(e) {
        match out.iter_mut().find(|(h, _)| *h == g) {
            Some((_, s)) => *s += v / total,
            None => out.push((g, v / total)),
        }
    }
    out.sort_by(|a, b| b.1.total_cmp(&a.1));
    out
}

fn normalized(mut phi: Vec<Complex<f64>>) -> Vec<Complex<f64>> {
    let big = phi
        .iter()
        .copied()
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))
        .unwrap_or(Complex::new(1.0, 0.0));
    if big.norm() > 0.0 {
        for p in &mut phi {
            *p /= big;
        }
    }
    phi
}

fn mode_from(
    sys: &LinearSystem,
    lambda: Complex<f64>,
    phi: Vec<Complex<f64>>,
    rigid: bool,
) -> Mode {
    let mag = lambda.norm();
    let shape = normalized(phi);
    Mode {
        eigenvalue: lambda,
        frequency_hz: mag / TAU,
        damped_frequency_hz: lambda.im.abs() / TAU,
        damping_ratio: if rigid || mag == 0.0 {
            0.0
        } else {
            -lambda.re / mag + 0.0 // + 0.0 turns −0 into 0
        },
        rigid_body: rigid,
        energy: energy(sys, &shape),
        shape,
    }
}

fn symmetric_modes(sys: &LinearSystem) -> Result<Vec<Mode>, ModesError> {
    let so = &sys.second_order;
    let n = so.coordinates.len();
    let l = so
        .mass
        .clone()
        .cholesky()
        .ok_or(ModesError::NoConvergence {
            what: "Cholesky factorisation of the mass matrix",
        })?;
    let lm = l.l();
    // C = L⁻¹ K L⁻ᵀ, symmetrised against round-off.
    let k = (&so.stiffness + so.stiffness.transpose()) * 0.5;
    let x = lm
        .solve_lower_triangular(&k)
        .ok_or(ModesError::NoConvergence {
            what: "triangular solve",
        })?;
    let c = lm
        .solve_lower_triangular(&x.transpose())
        .ok_or(ModesError::NoConvergence {
            what: "triangular solve",
        })?;
    let c = (&c + c.transpose()) * 0.5;
    let eig = SymmetricEigen::try_new(c, 1e-15, 0).ok_or(ModesError::NoConvergence {
        what: "symmetric eigen-decomposition",
    })?;
    let scale = eig.eigenvalues.amax();
    let ltr = lm.transpose();
    let mut modes = Vec::with_capacity(n);
    for i in 0..n {
        let w2 = eig.eigenvalues[i];
        let y: DVector<f64> = eig.eigenvectors.column(i).into_owned();
        let phi = ltr
            .solve_upper_triangular(&y)
            .ok_or(ModesError::NoConvergence {
                what: "triangular solve",
            })?;
        let phi: Vec<Complex<f64>> = phi.iter().map(|v| Complex::new(*v, 0.0)).collect();
        let rigid = w2.abs() <= 1e-10 * scale;
        let lambda = if rigid {
            Complex::new(0.0, 0.0)
        } else if w2 > 0.0 {
            Complex::new(0.0, w2.sqrt())
        } else {
            Complex::new((-w2).sqrt(), 0.0) // unstable (divergent) static mode
        };
        modes.push(mode_from(sys, lambda, phi, rigid));
    }
    modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    Ok(modes)
}

fn general_modes(sys: &LinearSystem) -> Result<Vec<Mode>, ModesError> {
    let a = &sys.a;
    let nx = a.nrows();
    let ns = sys.second_order.coordinates.len();
    if nx == 0 {
        return Ok(Vec::new());
    }
    let schur = nalgebra::Schur::try_new(a.clone(), 1e-15, 100 * nx.max(10)).ok_or(
        ModesError::NoConvergence {
            what: "real Schur decomposition of A",
        },
    )?;
    let eigenvalues = schur.complex_eigenvalues();
    let norm = a.amax().max(1e-300);
    let zero_tol = 1e-9 * norm;
    let mut modes = Vec::new();
    // Rigid-body modes: the null space of A (one vector per rigid degree of freedom).
    let svd = a.clone().svd(false, true);
    if let Some(vt) = &svd.v_t {
        let smax = svd.singular_values.max();
        for (k, s) in svd.singular_values.iter().enumerate() {
            if *s <= 1e-10 * smax {
                let v = vt.row(k);
                let phi: Vec<Complex<f64>> = (0..ns).map(|i| Complex::new(v[i], 0.0)).collect();
                modes.push(mode_from(sys, Complex::new(0.0, 0.0), phi, true));
            }
        }
    }
    // Other eigenvalues: one per conjugate pair (Im > 0) and each real one.
    let mut found: Vec<(Complex<f64>, DVector<Complex<f64>>)> = Vec::new();
    for (idx, &lambda) in eigenvalues.iter().enumerate() {
        if lambda.norm() <= zero_tol || lambda.im < -1e-12 * norm {
            continue;
        }
        let lambda = if lambda.im.abs() <= 1e-12 * norm {
            Complex::new(lambda.re, 0.0)
        } else {
            lambda
        };
        // Earlier vectors of the same (repeated) eigenvalue.
        let cluster: Vec<DVector<Complex<f64>>> = found
            .iter()
            .filter(|(l, _)| (l - lambda).norm() <= 1e-7 * lambda.norm().max(norm * 1e-9))
            .map(|(_, v)| v.clone())
            .collect();
        let v = inverse_iteration(a, lambda, &cluster, idx).ok_or(ModesError::NoConvergence {
            what: "inverse iteration for an eigenvector",
        })?;
        let phi: Vec<Complex<f64>> = if v.rows(0, ns).norm() > 1e-9 * v.norm() {
            (0..ns).map(|i| v[i]).collect()
        } else {
            vec![Complex::new(0.0, 0.0); ns]
        };
        found.push((lambda, v));
        modes.push(mode_from(sys, lambda, phi, false));
    }
    modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    Ok(modes)
}

/// An eigenvector of `a` for the eigenvalue `lambda` by inverse iteration with a shift next to λ,
/// orthogonal to the vectors in `cluster` (those already found for the same eigenvalue). `seed` varies the
/// deterministic start vector.
fn inverse_iteration(
    a: &DMatrix<f64>,
    lambda: Complex<f64>,
    cluster: &[DVector<Complex<f64>>],
    seed: usize,
) -> Option<DVector<Complex<f64>>> {
    let n = a.nrows();
    let scale = a.amax().max(lambda.norm());
    for attempt in 0..4 {
        let delta = scale * 1e-10 * 10f64.powi(attempt);
        let sigma = lambda + Complex::new(delta, delta * 0.5);
        let shifted = DMatrix::from_fn(n, n, |i, j| {
            Complex::new(a[(i, j)], 0.0)
                - if i == j {
                    sigma
                } else {
                    Complex::new(0.0, 0.0)
                }
        });
        let lu = shifted.lu();
        let mut v = DVector::from_fn(n, |i, _| {
            let t = (i as f64) * 0.37 + (seed as f64) * 0.61;
            Complex::new(1.0 + t.sin(), 0.5 * t.cos())
        });
        let mut ok = true;
        for _ in 0..3 {
            for u in cluster {
                let p = u.dotc(&v);
                v -= u * p;
            }
            match lu.solve(&v) {
                Some(w) if w.iter().all(|z| z.re.is_finite() && z.im.is_finite()) => {
                    let nrm = w.norm();
                    if nrm == 0.0 {
                        ok = false;
                        break;
                    }
                    v = w / Complex::new(nrm, 0.0);
                }
                _ => {
                    ok = false;
                    break;
                }
            }
        }
        if ok {
            for u in cluster {
                let p = u.dotc(&v);
                v -= u * p;
            }
            let nrm = v.norm();
            if nrm > 0.0 {
                return Some(v / Complex::new(nrm, 0.0));
            }
        }
    }
    None
}

/// A Campbell diagram: the natural frequencies of the structure at a series of steady spin speeds of one
/// joint (rotor-dynamics practice: resonances where a frequency curve crosses an excitation line n·Ω/2π).
#[derive(Debug, Clone, PartialEq)]
pub struct CampbellDiagram {
    /// The spinning joint.
    pub joint: String,
    /// The spin speeds Ω (rad/s).
    pub speeds: Vec<f64>,
    /// The natural frequencies (Hz) of the non-rigid modes at each speed, ascending; `frequencies[k][m]` is
    /// mode m at `speeds[k]`. Modes are ordered by frequency at each speed (curves may swap at crossings).
    pub frequencies: Vec<Vec<f64>>,
    /// The group (link and plane, or joint) holding most of each mode's kinetic energy, as in
    /// `frequencies`, as text ([`ModeGroup`]'s `Display`).
    pub dominant: Vec<Vec<String>>,
    /// The same groups ([`ModeGroup::short_name`] names them for a legend).
    pub dominant_groups: Vec<Vec<ModeGroup>>,
}

impl CampbellDiagram {
    /// Number of modes present at every speed.
    pub fn modes(&self) -> usize {
        self.frequencies.iter().map(Vec::len).min().unwrap_or(0)
    }
}

/// The Campbell diagram of `joint` spun steadily at each of `speeds` (rad/s), the other joints as in
/// `options` (held, or free if named there); one [`modal_analysis`] per speed.
///
/// # Errors
/// As [`modal_analysis`]; [`ModesError::SpinAndFree`] if `options` frees `joint`.
pub fn campbell_diagram(
    model: &ChainModel,
    joint: &str,
    speeds: &[f64],
    options: &ModeOptions,
) -> Result<CampbellDiagram, ModesError> {
    campbell_diagram_until(model, joint, speeds, options, || false)
}

/// [`campbell_diagram`], stopping when `stop()` (called before each speed's analysis, so it must be
/// cheap: an atomic load) returns `true`.
///
/// # Errors
/// As [`campbell_diagram`]; [`ModesError::Cancelled`] when `stop()` says so.
pub fn campbell_diagram_until(
    model: &ChainModel,
    joint: &str,
    speeds: &[f64],
    options: &ModeOptions,
    stop: impl Fn() -> bool,
) -> Result<CampbellDiagram, ModesError> {
    let mut frequencies = Vec::with_capacity(speeds.len());
    let mut dominant = Vec::with_capacity(speeds.len());
    let mut dominant_groups = Vec::with_capacity(speeds.len());
    for (done, &omega) in speeds.iter().enumerate() {
        if stop() {
            return Err(ModesError::Cancelled { speed: omega, done });
        }
        let mut o = options.clone();
        o.spin.retain(|(j, _)| j != joint);
        o.spin.push((joint.to_string(), omega));
        let analysis = modal_analysis(model, &o)?;
        let elastic: Vec<&Mode> = analysis.modes.iter().filter(|m| !m.rigid_body).collect();
        frequencies.push(elastic.iter().map(|m| m.frequency_hz).collect());
        dominant.push(elastic.iter().map(|m| m.dominant().0.to_string()).collect());
        dominant_groups.push(elastic.iter().map(|m| m.dominant().0.clone()).collect());
    }
    Ok(CampbellDiagram {
        joint: joint.to_string(),
        speeds: speeds.to_vec(),
        frequencies,
        dominant,
        dominant_groups,
    })
}
