//! # chain: flexible links along a kinematic graph, from extended URDF
//!
//! * [`from_file`] / [`from_str`]: load a robot described in URDF plus the flexrobot extension
//!   (`docs/urdf-extension.md`, namespace [`NAMESPACE`]) into a validated, immutable [`RobotDescription`];
//!   every failure is a typed [`LoadError`] naming the element, link or joint, attribute and line.
//!   [`RobotDescription::set_parameter`] is the one way to change a loaded robot in place.
//! * [`KinematicGraph`]: links as nodes and joints as edges (petgraph), checked to be a tree, with the
//!   documented order of the generalised coordinates ([`Coordinate`]).
//!
//! * [`ChainModel`] and the algorithms, free functions named after what they compute: multi-link dynamics
//!   built from [`flexlink`]'s link component ([`inverse_dynamics`], [`mass_matrix`], [`bias_forces`],
//!   [`forward_dynamics`], [`kinetic_energy`], [`potential_energy`], the static equilibrium under gravity
//!   [`static_equilibrium`]).
//! * [`Profile`]: prescribed-motion and input profiles θ(t) with exact derivatives, and their CLI syntax.
//! * [`Linearization`]: exact A, B, C, D about any operating point, with named states, inputs and outputs,
//!   the second-order form and ZOH; [`modal_analysis`]: natural frequencies, damping ratios and mode
//!   shapes with their kinetic-energy distribution over links and planes.
//! * [`Simulation`]: time simulation with torque, prescribed-motion and DC-motor drives, a sampled
//!   controller, and the [`Trajectory`] with its CSV writer.
//!
//! ## One path per item
//! Every public item is reached at the crate root and only there (`chain::Simulation`,
//! `chain::forward_dynamics`): the folders by concern (`model/`, `algorithm/`, `linearize/`, `simulate/`,
//! …) are private and this file re-exports what users need, as Pinocchio keeps its algorithms in one
//! namespace. A flat surface of about a hundred names reads as one list, and the folders can be
//! rearranged without moving a caller. [`flexlink`], the link component, is re-exported whole so that
//! its types (`Plane`, `LinkParams`) come with the version chain is built on.
#![warn(missing_docs)]
#![warn(unnameable_types)]
// Load errors are cold and carry the place (element, owner, attribute, value, line) by value; boxing them
// would only make matching on them clumsier.
#![allow(clippy::result_large_err)]

mod algorithm;
mod autodiff;
mod end_point;
mod linalg;
mod linearize;
mod model;
mod modes;
mod parameter;
mod profile;
mod simulate;
mod spatial;
mod suggest;
mod urdf;
mod workspace;

pub use algorithm::body_frame_mass_matrix::mass_matrix_body_frames;
pub use algorithm::energy::{kinetic_energy, potential_energy};
pub use algorithm::forward_dynamics::{ForwardDynamicsError, forward_dynamics};
pub use algorithm::inverse_dynamics::inverse_dynamics;
pub use algorithm::kinematics::{forward_kinematics, position_kinematics};
pub use algorithm::mass_matrix::{bias_forces, mass_matrix};
pub use algorithm::rnea_derivatives::{
    RneaDerivativesError, RneaDerivativesWorkspace, inverse_dynamics_derivatives,
};
pub use algorithm::static_equilibrium::{
    EquilibriumOptions, StaticEquilibrium, StaticEquilibriumError, static_equilibrium,
};
pub use autodiff::Jet;
pub use end_point::{
    EndFrame, EndPoint, EndPointError, EndPointProbe, EndPointSample, end_point_pose,
    rotation_vector,
};
pub use flexlink;
pub use linalg::ldlt_solve;
pub use linearize::{
    DiscreteSystem, Input, JointDrive, LinearSystem, Linearization, LinearizeError,
    NonFiniteQuantity, OperatingPoint, Output, SecondOrderForm,
};
pub use model::attachment::{
    AttachmentProblem, SPLIT_TOLERANCE, link_rigid_limit, split_attachment,
};
pub use model::description::{
    Actuator, BeamDescription, CorrectionSet, Face, FrameDescription, Inertial, JointDescription,
    JointKind, LinkDescription, Origin, SectionSpec, Sensor,
};
pub use model::error::{EditError, LoadError, Owner};
pub use model::graph::{Coordinate, CoordinateKind, KinematicGraph};
pub use model::robot::RobotDescription;
pub use model::warning::{InertiaRepair, LoadWarning};
pub use model::{
    Body, BodyFrame, ChainModel, CoordinateRole, CoulombFriction, DcMotor, Motion, Mount,
    MovingJoint, Station, lump_fixed_bodies, rpy_matrix,
};
pub use modes::{
    CampbellDiagram, ModalAnalysis, Mode, ModeGroup, ModeMethod, ModeOptions, ModesError,
    campbell_diagram, campbell_diagram_until, modal_analysis, modes, modes_with,
};
pub use parameter::{ParameterKind, ParameterNameError};
pub use profile::{Profile, ProfileError, ProfileSample, Spline};
pub use simulate::{
    ColumnError, ColumnSelection, Controller, CsvTable, CsvWriter, DEFAULT_COULOMB_VELOCITY,
    DEFAULT_RHO_INFINITY, Drive, Integrand, IntegrandInput, MEASURED_DEFLECTION_RANGE,
    MEASURED_DEFLECTION_RANGE_NONLINEAR, Method, NearestColumns, OutputTimes, Row, RowSink,
    RunReport, RunStats, Signal, Simulation, SimulationError, SimulationOption, SimulationOptions,
    SimulationWarning, StateFunction, Trajectory, TrajectoryHeader, measured_deflection_range,
};
pub use suggest::Suggestion;
pub use urdf::{
    FlexibleInertial, LoadOptions, NAMESPACE, flexible_inertials, from_file, from_file_with,
    from_str, from_str_with,
};
pub use workspace::{BodyState, ChainWorkspace};
