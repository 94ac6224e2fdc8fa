//! What a run of the command line decides beyond the library's own options, shared by the `flexrobot`
//! binary and the Python package so that both give the same numbers: the integrator a `simulate` run uses
//! (`--method`, `--fixed-step` and the rule of `--method auto`) and the check of a prescribed joint's
//! initial state, the default inputs and outputs of a linearization, the operating point of an `--at`
//! state, and which errors are bad input and which failures of the computation.

mod failure;
mod linearize;
mod method;
mod start;
mod state;

pub use failure::{
    FailureKind, equilibrium_failure_kind, linearize_failure_kind, modes_failure_kind,
    simulation_failure_kind,
};
pub use linearize::{
    default_inputs, default_outputs, set_up_inputs, set_up_outputs, split_names, with_joint_torques,
};
pub use method::{
    AutoChoice, Integrator, MethodChoice, MethodError, MethodRequest, highest_frequency,
};
pub use start::{PrescribedStart, check_prescribed_start};
pub use state::{StateError, StateMember, operating_point_from_state};
