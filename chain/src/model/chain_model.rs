//! [`ChainModel`]: the dynamics model of a robot, built once from a [`RobotDescription`] and immutable.
//!
//! Bodies are stored in the graph's depth-first order (parents before children). Each body is a link: its
//! rigid inertia (the URDF `<inertial>`) and, for a flexible link, its beam ([`FlexibleLink`], clamped at the
//! link frame's origin, along +x). A body hangs from its parent by a joint whose frame sits on the parent:
//! at a fixed pose for a rigid parent, or at a station s on a flexible parent's beam, where it moves with
//! the deformed beam (docs/model.md §6):
//!
//! * position r(s) = [s + u(s), w(s), v(s)] + R_ψ d, with u(s) = −½(qᵀS_s q + pᵀS_s p),
//!   S_s = ∫₀ˢ φ'φ'ᵀ dx, and d the joint origin's offset (y, z) from the axis;
//! * orientation R_ψ = R_z(w'(s)) R_y(−v'(s)) R_x(θ_t(s)): the tangent of the deformed beam to second order,
//!   turned about it by the twist θ_t(s) = χ(s)ᵀr of a twisting beam (`docs/model.md` §9.6; no R_x for a
//!   torsion-free one). The map is exact, so the recursion's velocities are its exact derivatives and the
//!   equations stay Lagrangian: symmetric M, conserved energy.

use crate::model::description::{Actuator, Inertial, JointKind, Sensor};
use crate::model::drives::{MovingJoint, moving_joints};
use crate::model::error::LoadError;
use crate::model::graph::CoordinateKind;
use crate::model::robot::RobotDescription;
use flexlink::{FlexibleLink, Plane};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// Rotation matrix of URDF roll-pitch-yaw, R = R_z(yaw) R_y(pitch) R_x(roll).
pub fn rpy_matrix(rpy: [f64; 3]) -> Matrix3<f64> {
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    Matrix3::new(
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    )
}

/// What a generalised coordinate is, by name, for reports (which link and field a mode lives in).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CoordinateRole {
    /// A joint coordinate.
    Joint {
        /// The joint.
        joint: String,
    },
    /// A modal coordinate of a flexible link.
    Modal {
        /// The link.
        link: String,
        /// The plane (w along y, v along z of the link frame).
        plane: Plane,
        /// 1-based mode number.
        mode: usize,
    },
    /// A twist coordinate of a flexible link (rad).
    Twist {
        /// The link.
        link: String,
        /// 1-based mode number.
        mode: usize,
    },
}

/// How a joint moves its child.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// Rotation about the axis (rad).
    Revolute,
    /// Translation along the axis (m).
    Prismatic,
    /// No motion.
    Fixed,
}

/// Where a body's joint frame sits on its parent.
// One per body, built once with the model: the beam variant's per-plane station data need no boxing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum Mount {
    /// On a rigid parent: fixed translation (m) and rotation, in the parent frame.
    Rigid {
        /// Translation of the joint frame in the parent frame (m).
        translation: Vector3<f64>,
    },
    /// On a flexible parent's beam at a station.
    Beam(Station),
}

/// A station on a flexible parent's beam, with the mode-shape data the kinematics needs there and where
/// the parent's modal coordinates sit in q: all a beam mount needs of its parent, so no algorithm looks
/// the parent's beam up.
#[derive(Debug, Clone)]
pub struct Station {
    /// x along the beam (m).
    pub x: f64,
    /// Index of the parent's first modal coordinate (w shapes, then v shapes, then twist shapes) in q.
    pub modal_offset: usize,
    /// Offset d of the frame from the deformed axis, in the deformed section frame (m): [0, y, z] for a
    /// joint frame, any [x, y, z] for a named frame.
    pub offset: Vector3<f64>,
    /// φ_j(s) of the parent's w shapes, j < n_w.
    pub phi_w: DVector<f64>,
    /// φ_j(s) of the parent's v shapes, j < n_v.
    pub phi_v: DVector<f64>,
    /// φ'_j(s) of the w shapes (1/m).
    pub dphi_w: DVector<f64>,
    /// φ'_j(s) of the v shapes (1/m).
    pub dphi_v: DVector<f64>,
    /// S_w(s) = ∫₀ˢ φ_w'φ_w'ᵀ dx (1/m), the w plane's foreshortening at s.
    pub slope_integral_w: DMatrix<f64>,
    /// S_v(s) = ∫₀ˢ φ_v'φ_v'ᵀ dx (1/m).
    pub slope_integral_v: DMatrix<f64>,
    /// χ_k(s) of the parent's twist shapes, k < n_t (empty for a torsion-free parent).
    pub chi: DVector<f64>,
    /// The section's angles to third order in the slopes (the parent's `curvature="nonlinear"`,
    /// docs/model.md §2.8): α = a + a³/6 + ab²/2, β = −(b + b³/6) of a = w'(s), b = v'(s), instead of
    /// α = a, β = −b.
    pub nonlinear_angles: bool,
    /// Γ(s) = ∫₀ˢ φ_w''φ_v'ᵀ dx (1/m, n_w × n_v) with the nonlinear angles, else 0 × 0: the section of a
    /// beam without twist strain turns about its tangent by γ = −qᵀΓ(s)p beyond R_z(α)R_y(β)
    /// (docs/model.md §2.8).
    pub frame_turn: DMatrix<f64>,
}

impl Station {
    /// The parent's bending shape counts (n_w, n_v).
    pub fn shapes(&self) -> (usize, usize) {
        (self.phi_w.len(), self.phi_v.len())
    }
    /// The parent's modal coordinates n_w + n_v + n_t: the length of its slice of q from
    /// [`Self::modal_offset`].
    pub fn modal_len(&self) -> usize {
        self.phi_w.len() + self.phi_v.len() + self.chi.len()
    }
}

/// A named frame on a body (a `<flex:frame>` of the robot file, docs/urdf-extension.md): a pose fixed in
/// the link frame, or riding on the deformed section of the link's beam at a station. Its pose is
/// [`crate::EndPoint`]'s, through the same mount map as a joint on a beam.
#[derive(Debug, Clone)]
pub struct BodyFrame {
    /// The frame's name.
    pub name: String,
    /// The body it is on.
    pub body: usize,
    /// Where it sits: fixed in the body frame, or on the beam at a station with its offset in the
    /// deformed section's axes.
    pub mount: Mount,
    /// Its rotation relative to the body frame or the deformed section frame (the element's `rpy`).
    pub rotation: Matrix3<f64>,
}

/// One body of the chain (a link).
#[derive(Debug, Clone)]
pub struct Body {
    /// Link name.
    pub name: String,
    /// Parent body index (bodies are in topological order), `None` for the root.
    pub parent: Option<usize>,
    /// Joint name (empty for the root).
    pub joint: String,
    /// Joint motion.
    pub motion: Motion,
    /// Unit joint axis in the body frame.
    pub axis: Vector3<f64>,
    /// Where the joint frame sits on the parent.
    pub mount: Mount,
    /// Rotation of the joint frame relative to the parent's (deformed) mount frame (URDF origin rpy).
    pub mount_rotation: Matrix3<f64>,
    /// Index of the joint coordinate in q, if the joint moves.
    pub coordinate: Option<usize>,
    /// Rigid mass (kg).
    pub mass: f64,
    /// Rigid first moment m·c (kg·m) in the body frame.
    pub first_moment: Vector3<f64>,
    /// Rigid inertia about the body-frame origin, in the body frame (kg·m²).
    pub inertia: Matrix3<f64>,
    /// The beam, for a flexible link.
    pub flexible: Option<FlexibleLink>,
    /// Index of the first modal coordinate (w modes, then v modes, then twist modes) in q, for a flexible
    /// link.
    pub modal_offset: usize,
    /// Reflected rotor inertia N²J_r on the joint coordinate (kg·m²).
    pub rotor_inertia: f64,
    /// Viscous joint friction (N·m·s/rad or N·s/m).
    pub viscous_friction: f64,
}

/// The dynamics model of a robot: bodies in topological order, coordinates, gravity. Built once by
/// [`ChainModel::new`] and read through accessors (a [`Body`] is reached by shared reference only); a
/// changed robot is a changed [`RobotDescription`] built again.
#[derive(Debug, Clone)]
pub struct ChainModel {
    /// Robot name.
    pub(crate) name: String,
    /// Bodies, parents first; body 0 is the root (fixed to the world).
    pub(crate) bodies: Vec<Body>,
    /// Names of the generalised coordinates (the graph's documented order).
    pub(crate) coordinate_names: Vec<String>,
    /// Gravity in the root frame (m/s²).
    pub(crate) gravity: Vector3<f64>,
    /// What each coordinate is (joint, or link, plane and mode), in coordinate order.
    pub(crate) roles: Vec<CoordinateRole>,
    /// The moving joints with their drive physics, in coordinate order.
    pub(crate) joints: Vec<MovingJoint>,
    /// The sensors of the robot file.
    pub(crate) sensors: Vec<Sensor>,
    /// The named frames of the robot file, in file order per link, links in body order.
    pub(crate) frames: Vec<BodyFrame>,
}

impl ChainModel {
    /// Builds the model from a loaded robot, with gravity `gravity` (m/s², root frame; [0, 0, −9.81] for
    /// z up).
    ///
    /// # Errors
    /// [`LoadError::NonFiniteGravity`] for a non-finite gravity component.
    pub fn new(robot: &RobotDescription, gravity: [f64; 3]) -> Result<Self, LoadError> {
        if let Some(k) = gravity.iter().position(|g| !g.is_finite()) {
            return Err(LoadError::NonFiniteGravity {
                axis: ['x', 'y', 'z'][k],
                value: gravity[k],
            });
        }
        let g = &robot.graph;
        let order = g.order();
        let mut body_of_link = vec![usize::MAX; robot.links.len()];
        for (bi, &l) in order.iter().enumerate() {
            body_of_link[l] = bi;
        }
        let mut joint_coordinate = vec![None; robot.joints.len()];
        let mut modal_offset = vec![usize::MAX; robot.links.len()];
        for (i, c) in g.coordinates().iter().enumerate() {
            match c.kind {
                CoordinateKind::Joint { joint } => joint_coordinate[joint] = Some(i),
                CoordinateKind::Modal {
                    link,
                    plane: Plane::W,
                    mode: 0,
                } => modal_offset[link] = i,
                CoordinateKind::Modal {
                    link,
                    plane: Plane::V,
                    mode: 0,
                } if modal_offset[link] == usize::MAX => modal_offset[link] = i,
                CoordinateKind::Twist { link, mode: 0 } if modal_offset[link] == usize::MAX => {
                    modal_offset[link] = i
                }
                _ => {}
            }
        }
        let mut bodies: Vec<Body> = Vec::with_capacity(order.len());
        for &l in order {
            let ld = &robot.links[l];
            let (mass, first_moment, inertia) = rigid_inertia(ld.inertial.as_ref());
            let flexible = ld.flexible().cloned();
            let mut body = Body {
                name: ld.name.clone(),
                parent: None,
                joint: String::new(),
                motion: Motion::Fixed,
                axis: Vector3::x(),
                mount: Mount::Rigid {
                    translation: Vector3::zeros(),
                },
                mount_rotation: Matrix3::identity(),
                coordinate: None,
                mass,
                first_moment,
                inertia,
                modal_offset: if modal_offset[l] == usize::MAX {
                    0
                } else {
                    modal_offset[l]
                },
                flexible,
                rotor_inertia: 0.0,
                viscous_friction: 0.0,
            };
            if let Some(ji) = g.parent_joint(l) {
                let j = &robot.joints[ji];
                let pl = robot
                    .links
                    .iter()
                    .position(|x| x.name == j.parent)
                    .unwrap_or(0);
                let parent = body_of_link[pl];
                body.parent = Some(parent);
                body.joint = j.name.clone();
                body.motion = match j.kind {
                    JointKind::Revolute | JointKind::Continuous => Motion::Revolute,
                    JointKind::Prismatic => Motion::Prismatic,
                    JointKind::Fixed => Motion::Fixed,
                };
                body.axis = Vector3::from(j.axis);
                body.coordinate = joint_coordinate[ji];
                body.mount_rotation = rpy_matrix(j.origin.rpy);
                body.viscous_friction = j.viscous_friction;
                if let Some(Actuator::DcMotor {
                    rotor_inertia,
                    gear_ratio,
                    ..
                }) = j.actuator
                {
                    body.rotor_inertia = gear_ratio * gear_ratio * rotor_inertia;
                }
                let xyz = Vector3::from(j.origin.xyz);
                body.mount = match robot.links[pl].flexible() {
                    None => Mount::Rigid { translation: xyz },
                    Some(f) => Mount::Beam(station(
                        f,
                        xyz[0],
                        Vector3::new(0.0, xyz[1], xyz[2]),
                        bodies[parent].modal_offset,
                    )),
                };
            }
            bodies.push(body);
        }
        let mut frames = Vec::new();
        for (bi, &l) in order.iter().enumerate() {
            let ld = &robot.links[l];
            for fr in &ld.frames {
                let xyz = Vector3::from(fr.xyz);
                let mount = match (fr.station, ld.flexible()) {
                    (Some(x), Some(f)) => Mount::Beam(station(f, x, xyz, bodies[bi].modal_offset)),
                    _ => Mount::Rigid { translation: xyz },
                };
                frames.push(BodyFrame {
                    name: fr.name.clone(),
                    body: bi,
                    mount,
                    rotation: rpy_matrix(fr.rpy),
                });
            }
        }
        let roles = g
            .coordinates()
            .iter()
            .map(|c| match c.kind {
                CoordinateKind::Joint { joint } => CoordinateRole::Joint {
                    joint: robot.joints[joint].name.clone(),
                },
                CoordinateKind::Modal { link, plane, mode } => CoordinateRole::Modal {
                    link: robot.links[link].name.clone(),
                    plane,
                    mode: mode + 1,
                },
                CoordinateKind::Twist { link, mode } => CoordinateRole::Twist {
                    link: robot.links[link].name.clone(),
                    mode: mode + 1,
                },
            })
            .collect();
        Ok(Self {
            name: robot.name.clone(),
            joints: moving_joints(robot, &bodies),
            bodies,
            coordinate_names: g.coordinates().iter().map(|c| c.name.clone()).collect(),
            gravity: Vector3::from(gravity),
            roles,
            sensors: robot.sensors.clone(),
            frames,
        })
    }

    /// The robot's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Bodies, parents first; body 0 is the root (fixed to the world).
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The flexible bodies with their beams, parents first.
    pub fn flexible_bodies(&self) -> impl Iterator<Item = (&Body, &FlexibleLink)> {
        self.bodies
            .iter()
            .filter_map(|b| b.flexible.as_ref().map(|f| (b, f)))
    }

    /// Names of the generalised coordinates (the graph's documented order).
    pub fn coordinate_names(&self) -> &[String] {
        &self.coordinate_names
    }

    /// Gravity in the root frame (m/s²).
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// What coordinate `c` is (joint, or link, plane and 1-based mode).
    ///
    /// # Panics
    /// If `c` ≥ nq.
    pub fn role(&self, c: usize) -> &CoordinateRole {
        &self.roles[c]
    }

    /// The moving joints with their drive physics (Coulomb friction, DC motor), in coordinate order.
    pub fn moving_joints(&self) -> &[MovingJoint] {
        &self.joints
    }

    /// The sensors declared in the robot file.
    pub fn sensors(&self) -> &[Sensor] {
        &self.sensors
    }

    /// The named frames of the robot file (`<flex:frame>`).
    pub fn frames(&self) -> &[BodyFrame] {
        &self.frames
    }

    /// Number of generalised coordinates.
    pub fn nq(&self) -> usize {
        self.coordinate_names.len()
    }
}

pub(crate) fn rigid_inertia(inertial: Option<&Inertial>) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let Some(i) = inertial else {
        return (0.0, Vector3::zeros(), Matrix3::zeros());
    };
    let r = rpy_matrix(i.origin.rpy);
    let t = i.inertia;
    let ic = Matrix3::new(t[0], t[1], t[2], t[1], t[3], t[4], t[2], t[4], t[5]);
    let ic_body = r * ic * r.transpose();
    let c = Vector3::from(i.origin.xyz);
    // Parallel axes: I_O = I_c + m(|c|²𝟙 − c cᵀ).
    let io = ic_body + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * i.mass;
    (i.mass, c * i.mass, io)
}

/// Mode data at the station `x` of a flexible link (the loader checked 0 ≤ x ≤ L), with the frame's
/// `offset` from the deformed axis in the section's axes.
pub(crate) fn station(
    f: &FlexibleLink,
    x: f64,
    offset: Vector3<f64>,
    modal_offset: usize,
) -> Station {
    let x = x.clamp(0.0, f.params().length);
    let slope = |plane: Plane| {
        if f.params().foreshortening {
            f.slope_integral(plane, x)
        } else {
            let n = f.shapes(plane);
            DMatrix::zeros(n, n)
        }
    };
    let values = |plane: Plane, order: usize| {
        let basis = f.basis(plane);
        DVector::from_fn(basis.len(), |j, _| basis.eval(j, x, order))
    };
    Station {
        x,
        modal_offset,
        offset,
        phi_w: values(Plane::W, 0),
        phi_v: values(Plane::V, 0),
        dphi_w: values(Plane::W, 1),
        dphi_v: values(Plane::V, 1),
        slope_integral_w: slope(Plane::W),
        slope_integral_v: slope(Plane::V),
        chi: {
            let basis = f.basis_t();
            DVector::from_fn(basis.len(), |k, _| basis.eval(k, x, 0))
        },
        nonlinear_angles: f.params().nonlinear_curvature,
        frame_turn: if f.params().nonlinear_curvature {
            f.frame_turn_integral(x)
        } else {
            DMatrix::zeros(0, 0)
        },
    }
}
