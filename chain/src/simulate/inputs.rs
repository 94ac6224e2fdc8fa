//! What drives a run: input signals, the drive of each joint, the sampled controller, and the integrands
//! carried as extra states.

use crate::model::{CoulombFriction, DcMotor};
use crate::profile::Profile;
use std::fmt;
use std::sync::Arc;

/// A scalar input signal u(t): a torque (N·m or N) or a voltage (V).
#[derive(Clone)]
pub enum Signal {
    /// A constant.
    Constant(f64),
    /// A profile's value θ(t).
    Profile(Profile),
    /// Any function of time.
    Function(Arc<dyn Fn(f64) -> f64 + Send + Sync>),
}

impl Signal {
    /// A signal from a function of time (s).
    pub fn function(f: impl Fn(f64) -> f64 + Send + Sync + 'static) -> Self {
        Signal::Function(Arc::new(f))
    }

    /// The value at time `t` (s).
    pub fn value(&self, t: f64) -> f64 {
        match self {
            Signal::Constant(v) => *v,
            Signal::Profile(p) => p.position(t),
            Signal::Function(f) => f(t),
        }
    }
}

impl fmt::Debug for Signal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Signal::Constant(v) => write!(f, "Constant({v})"),
            Signal::Profile(p) => write!(f, "Profile({p})"),
            Signal::Function(_) => write!(f, "Function(..)"),
        }
    }
}

impl From<Profile> for Signal {
    fn from(p: Profile) -> Self {
        Signal::Profile(p)
    }
}

impl From<f64> for Signal {
    fn from(v: f64) -> Self {
        Signal::Constant(v)
    }
}

/// How a joint is driven.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum Drive {
    /// No drive: only friction (and a controller's output, if the joint is controlled).
    Free,
    /// A torque (revolute, N·m) or force (prescribed, N) signal.
    Torque(Signal),
    /// Prescribed motion θ(t), θ̇(t), θ̈(t); the driving torque is computed and reported.
    Prescribed(Profile),
    /// The joint's DC motor, fed with a voltage signal (V).
    Voltage(Signal),
}

/// A controller or observer called every `sample_time` with (t, q, q̇) (full coordinate vectors, prescribed
/// joints at their profile values); its outputs, one per controlled joint, are held until the next sample
/// (zero-order hold) and added to each joint's torque (free or torque-driven joints) or voltage
/// (voltage-driven joints). Prescribed joints cannot be controlled.
pub struct Controller<'c> {
    pub(super) sample_time: f64,
    pub(super) joints: Vec<String>,
    pub(super) law: ControlLaw<'c>,
}

/// A control law (t, q, q̇) ↦ outputs.
type ControlLaw<'c> = Box<dyn FnMut(f64, &[f64], &[f64]) -> Vec<f64> + 'c>;

impl<'c> Controller<'c> {
    /// A controller of `joints`: `law(t, q, q̇)` returns one output per joint, in that order.
    pub fn new(
        sample_time: f64,
        joints: &[&str],
        law: impl FnMut(f64, &[f64], &[f64]) -> Vec<f64> + 'c,
    ) -> Self {
        Self {
            sample_time,
            joints: joints.iter().map(|s| s.to_string()).collect(),
            law: Box::new(law),
        }
    }

    /// An observer: called every `sample_time` with (t, q, q̇), it controls nothing.
    pub fn observer(sample_time: f64, mut observe: impl FnMut(f64, &[f64], &[f64]) + 'c) -> Self {
        Self::new(sample_time, &[], move |t, q, qd| {
            observe(t, q, qd);
            Vec::new()
        })
    }
}

impl fmt::Debug for Controller<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Controller")
            .field("sample_time", &self.sample_time)
            .field("joints", &self.joints)
            .finish_non_exhaustive()
    }
}

/// What an integrand sees at one evaluation (every slice has length nq, in the model's coordinate order).
#[derive(Debug, Clone, Copy)]
pub struct IntegrandInput<'a> {
    /// Time (s).
    pub t: f64,
    /// Coordinates.
    pub q: &'a [f64],
    /// Rates.
    pub qd: &'a [f64],
    /// Accelerations.
    pub qdd: &'a [f64],
    /// Generalised forces of the drives: torque signals, motor torques, controller outputs and the driving
    /// torques of prescribed joints (zero on modal coordinates).
    pub drive: &'a [f64],
    /// Coulomb friction forces −T_c·tanh(q̇/ω_c) (zero where there is none).
    pub friction: &'a [f64],
}

/// An integrand g whose integral ∫₀ᵗ g dt is carried as an extra state (for example an input work or a
/// dissipated energy) and reported in [`Trajectory::integrals`](super::Trajectory::integrals).
pub type Integrand<'a> = Box<dyn Fn(&IntegrandInput<'_>) -> f64 + 'a>;

#[derive(Debug, Clone)]
pub(super) struct JointSlot {
    pub(super) name: String,
    pub(super) coordinate: usize,
    pub(super) coulomb: Option<CoulombFriction>,
    pub(super) motor: Option<DcMotor>,
    pub(super) drive: Drive,
}
