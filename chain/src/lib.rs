//! # chain: flexible links along a kinematic graph, from extended URDF
//!
//! * [`from_file`] / [`from_str`]: load a robot described in URDF plus the flexrobot extension
//!   (`docs/urdf-extension.md`, namespace [`NAMESPACE`]) into a validated, immutable [`RobotDescription`];
//!   every failure is a typed [`LoadError`] naming the element, link or joint, attribute and line.
//! * [`KinematicGraph`]: links as nodes and joints as edges (petgraph), checked to be a tree, with the
//!   documented order of the generalised coordinates ([`Coordinate`]).
//!
//! * [`ChainModel`] and the algorithms in [`algorithm`]: multi-link dynamics built from [`flexlink`]'s link
//!   component (inverse dynamics, mass matrix, bias forces, forward dynamics, energies, the static
//!   equilibrium under gravity [`static_equilibrium`]).
//! * [`Profile`] (module [`profile`]): prescribed-motion and input profiles θ(t) with exact derivatives, and
//!   their CLI syntax.
//! * [`Linearization`] (module [`linearize`]): exact A, B, C, D about any operating point, with named states,
//!   inputs and outputs, the second-order form and ZOH; [`modes`]: natural frequencies, damping ratios and
//!   mode shapes with their kinetic-energy distribution over links and planes.
//! * [`Simulation`] (module [`simulate`]): time simulation with torque, prescribed-motion and DC-motor drives,
//!   a sampled controller, and the [`Trajectory`] with its CSV writer.
#![warn(missing_docs)]
// Load errors are cold and carry the place (element, owner, attribute, value, line) by value; boxing them
// would only make matching on them clumsier.
#![allow(clippy::result_large_err)]

pub mod algorithm;
mod autodiff;
mod linalg;
pub mod linearize;
mod model;
pub mod modes;
mod parameter;
pub mod profile;
pub mod simulate;
mod spatial;
mod suggest;
mod urdf;
mod workspace;

pub use algorithm::body_frame_mass_matrix::mass_matrix_body_frames;
pub use algorithm::energy::{kinetic_energy, potential_energy};
pub use algorithm::forward_dynamics::{ForwardDynamicsError, forward_dynamics};
pub use algorithm::inverse_dynamics::inverse_dynamics;
pub use algorithm::kinematics::forward_kinematics;
pub use algorithm::mass_matrix::{bias_forces, mass_matrix};
pub use algorithm::rnea_derivatives::{
    RneaDerivativesError, RneaDerivativesWorkspace, inverse_dynamics_derivatives,
};
pub use algorithm::static_equilibrium::{
    EquilibriumOptions, StaticEquilibrium, StaticEquilibriumError, static_equilibrium,
};
pub use autodiff::Jet;
pub use flexlink;
pub use linalg::ldlt_solve;
pub use linearize::{
    DiscreteSystem, Input, JointDrive, LinearSystem, Linearization, LinearizeError,
    NonFiniteQuantity, OperatingPoint, Output, SecondOrderForm,
};
pub use model::description::{
    Actuator, BeamDescription, CorrectionSet, Face, Inertial, JointDescription, JointKind,
    LinkDescription, Origin, SectionSpec, Sensor,
};
pub use model::error::{EditError, LoadError, Owner};
pub use model::graph::{Coordinate, CoordinateKind, KinematicGraph};
pub use model::robot::RobotDescription;
pub use model::{
    Body, ChainModel, CoordinateRole, CoulombFriction, DcMotor, Motion, Mount, MovingJoint,
    Station, lump_fixed_bodies, rpy_matrix,
};
pub use modes::{
    CampbellDiagram, ModalAnalysis, Mode, ModeGroup, ModeMethod, ModeOptions, ModesError,
    campbell_diagram, modal_analysis, modes_with,
};
pub use parameter::{ParameterKind, ParameterNameError};
pub use profile::{Profile, ProfileError, ProfileSample};
pub use simulate::{
    Controller, Drive, IntegrandInput, Method, OutputTimes, Signal, Simulation, SimulationError,
    SimulationOption, SimulationOptions, StateFunction, Trajectory,
};
pub use suggest::Suggestion;
pub use urdf::{NAMESPACE, from_file, from_str};
pub use workspace::{BodyState, ChainWorkspace};
