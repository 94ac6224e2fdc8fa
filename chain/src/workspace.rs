//! [`ChainWorkspace`]: per-evaluation scratch of a [`ChainModel`], sized from it once and reused.

use crate::model::{ChainModel, Mount};
use crate::spatial::SpatialInertia;
use flexlink::{ModalWorkspace, Scalar};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// Kinematic and dynamic quantities of one body at the last evaluation. Vectors are in the body frame
/// unless named `*_parent` (the parent's frame) or `*_world` (the root frame).
#[derive(Debug, Clone)]
pub struct BodyState<S> {
    /// Rotation from this body's frame to its parent's frame, R_PC.
    pub rotation_parent: Matrix3<S>,
    /// Position of this body's origin in the parent frame (m).
    pub position_parent: Vector3<S>,
    /// Position of the joint frame's origin (the mount point, before a prismatic offset) in the parent
    /// frame (m).
    pub mount_parent: Vector3<S>,
    /// Rotation from this body's frame to the root frame.
    pub rotation_world: Matrix3<S>,
    /// Position of this body's origin in the root frame (m).
    pub position_world: Vector3<S>,
    /// Velocity of the origin (m/s).
    pub velocity: Vector3<S>,
    /// Angular velocity (rad/s).
    pub angular_velocity: Vector3<S>,
    /// Acceleration of the origin (m/s²).
    pub acceleration: Vector3<S>,
    /// Angular acceleration (rad/s²).
    pub angular_acceleration: Vector3<S>,
    /// For a body mounted on a flexible parent: ∂v_A/∂η̇_j of the mount frame's origin, parent frame, one per
    /// parent modal coordinate (m/s per m/s).
    pub mount_velocity_partials: Vec<Vector3<S>>,
    /// ∂ω_A/∂η̇_j of the mount frame, parent frame (rad/s per m/s).
    pub mount_angular_partials: Vec<Vector3<S>>,
    /// The force the parent applies to this body's subtree at its origin (N), body frame.
    pub force: Vector3<S>,
    /// The moment the parent applies to this body's subtree about its origin (N·m), body frame.
    pub moment: Vector3<S>,
}

/// Scratch for the chain algorithms. Built by [`ChainWorkspace::new`]; no allocation afterwards for
/// fixed-size scalars (`f64`, `DualSVec64`).
#[derive(Debug, Clone)]
pub struct ChainWorkspace<S> {
    /// Per-body state, in the model's body order.
    pub bodies: Vec<BodyState<S>>,
    /// Modal scratch of each flexible body (`None` for rigid bodies).
    pub(crate) modal: Vec<Option<ModalWorkspace<S>>>,
    /// Generalised forces of the last inverse dynamics, length nq.
    pub tau: DVector<S>,
    /// Mass matrix, nq × nq.
    pub mass: DMatrix<S>,
    /// Bias vector h(q, q̇) (Coriolis, centrifugal, gravity, elastic, damping), length nq.
    pub bias: DVector<S>,
    /// Accelerations of the last forward dynamics, length nq.
    pub acceleration: DVector<S>,
    /// Cholesky factor of the mass matrix ([`crate::linalg::cholesky`]: lower triangle, row-major),
    /// length nq².
    pub(crate) cholesky: Vec<S>,
    /// Zero vector, length nq.
    pub(crate) zeros: DVector<S>,
    /// Composite inertia of each body's subtree in root coordinates (the mass matrix's recursion).
    pub(crate) composite: Vec<SpatialInertia<S>>,
    /// Unit generalised force of each modal coordinate, root coordinates: force part (N), length nq.
    pub(crate) column_force: Vec<Vector3<S>>,
    /// Unit generalised force of each modal coordinate, root coordinates: moment about the root origin
    /// (N·m), length nq.
    pub(crate) column_moment: Vec<Vector3<S>>,
    /// Each joint coordinate's motion subspace in root coordinates (Plücker, at the root origin): linear
    /// part, length nq.
    pub(crate) subspace_linear: Vec<Vector3<S>>,
    /// Angular part of `subspace_linear`, length nq.
    pub(crate) subspace_angular: Vec<Vector3<S>>,
    /// A beam-mounted body's partial twists Ψ_j of its mount, root coordinates: linear part, one per
    /// parent mode (empty for other bodies).
    pub(crate) mount_twist_linear: Vec<Vec<Vector3<S>>>,
    /// Angular part of `mount_twist_linear`.
    pub(crate) mount_twist_angular: Vec<Vec<Vector3<S>>>,
    /// Each twisting beam's sections' polar inertia I_pol at the last pose, its frame (kg·m²; zero for
    /// other bodies): written by the Newton-Euler pass and read by the mass matrix of the same pose, so
    /// that it is formed once per evaluation.
    pub(crate) polar_inertia: Vec<Matrix3<S>>,
}

impl<S: Scalar> ChainWorkspace<S> {
    /// Allocates the workspace for `model`.
    pub fn new(model: &ChainModel) -> Self {
        let nq = model.nq();
        let bodies: Vec<BodyState<S>> = model
            .bodies
            .iter()
            .map(|b| {
                let np = match &b.mount {
                    Mount::Beam(sta) => sta.modal_len(),
                    Mount::Rigid { .. } => 0,
                };
                BodyState {
                    rotation_parent: Matrix3::identity(),
                    position_parent: Vector3::zeros(),
                    mount_parent: Vector3::zeros(),
                    rotation_world: Matrix3::identity(),
                    position_world: Vector3::zeros(),
                    velocity: Vector3::zeros(),
                    angular_velocity: Vector3::zeros(),
                    acceleration: Vector3::zeros(),
                    angular_acceleration: Vector3::zeros(),
                    mount_velocity_partials: vec![Vector3::zeros(); np],
                    mount_angular_partials: vec![Vector3::zeros(); np],
                    force: Vector3::zeros(),
                    moment: Vector3::zeros(),
                }
            })
            .collect();
        let modal = model
            .bodies
            .iter()
            .map(|b| b.flexible.as_ref().map(ModalWorkspace::new))
            .collect();
        let mount_twists: Vec<Vec<Vector3<S>>> = bodies
            .iter()
            .map(|b| vec![Vector3::zeros(); b.mount_velocity_partials.len()])
            .collect();
        let z = || DVector::from_element(nq, S::zero());
        let zm = || DMatrix::from_element(nq, nq, S::zero());
        Self {
            bodies,
            modal,
            tau: z(),
            mass: zm(),
            bias: z(),
            acceleration: z(),
            cholesky: vec![S::zero(); nq * nq],
            zeros: z(),
            composite: vec![SpatialInertia::zero(); model.bodies.len()],
            column_force: vec![Vector3::zeros(); nq],
            column_moment: vec![Vector3::zeros(); nq],
            subspace_linear: vec![Vector3::zeros(); nq],
            subspace_angular: vec![Vector3::zeros(); nq],
            mount_twist_linear: mount_twists.clone(),
            mount_twist_angular: mount_twists,
            polar_inertia: vec![Matrix3::zeros(); model.bodies.len()],
        }
    }
}
