//! Analytical derivatives ∂τ/∂q and ∂τ/∂q̇ of the inverse dynamics τ = ID(q, q̇, q̈) of an **all-rigid**
//! chain (no `<flex:beam>` link; revolute, prismatic and fixed joints), in `f64`, O(n·depth).
//!
//! The method is that of Carpentier & Mansard, "Analytical Derivatives of Rigid Body Dynamics Algorithms"
//! (RSS 2018): the recursive Newton-Euler algorithm in world (root) coordinates, differentiated with
//! spatial algebra; derived here afresh in the chain's conventions.
//!
//! # Conventions
//!
//! Every spatial quantity is in root coordinates at the root origin, in [linear; angular] order as in
//! [`crate::algorithm::mass_matrix`]: a twist m = [v_O; ω] (v_O the velocity of the body point at the root
//! origin), a wrench f = [f; n] (n about the root origin). Cross products: m × m' = [ω×v' + v×ω'; ω×ω'],
//! m ×* f = [ω×f; ω×n + v×f] = −(m×)ᵀ f, so (m×a)·f = −a·(m×*f). A body's spatial inertia
//! I = [[m𝟙, −\[h\]×], [\[h\]×, Ī]] (h its first moment, Ī its inertia, both about the root origin).
//!
//! # The recursion
//!
//! Joint k (coordinate k, body k, parent λ(k)) has the subspace S_k = [p×n; n] (revolute about the world
//! axis n through p) or [n; 0] (prismatic). Gravity enters as the root's spatial acceleration a₀ = [−g; 0].
//! Forward: v_k = v_λ + S_k q̇_k, a_k = a_λ + S_k q̈_k + v_k × S_k q̇_k, f_k = I_k a_k + v_k ×* I_k v_k
//! (a fixed joint: S = 0). Backward: F_k = Σ_{l ⪰ k} f_l (world wrenches simply add), and
//! τ_k = S_k·F_k + N²J_r q̈_k + b q̇_k (reflected rotor inertia, viscous friction).
//!
//! # The derivatives
//!
//! **Position.** Moving q_j turns the subtree of j rigidly by the screw S_j. Seen from the turned subtree,
//! nothing changes but its parent's motion, which appears turned the other way: δv_λ = −ψ_j,
//! δa_λ = −S_j × a_λ(j), with ψ_j = S_j × v_λ(j). So for every body l ⪰ j
//!
//! ∂f_l/∂q_j = S_j ×* f_l + B_l ψ_j + I_l ζ_j,  ζ_j = ψ_j × v_λ(j) − S_j × a_λ(j),
//!
//! where B_l is the body's velocity-sensitivity map B_l x = I_l(v_l × x) − v_l ×* (I_l x) − x ×* (I_l v_l)
//! (from δv_l = −ψ_j and δa_l = −S_j×a_λ − ψ_j × (v_l − v_λ)). Summing over a subtree, with the
//! composites I^C_k = Σ_{l⪰k} I_l, B^C_k = Σ_{l⪰k} B_l, and using that S_k turns with the subtree too
//! (the pairing S·F is invariant, so the transport terms cancel):
//!
//! * j ⪯ i (j an ancestor of i or i itself): ∂τ_i/∂q_j = S_iᵀ(B^C_i ψ_j + I^C_i ζ_j);
//! * j ≻ i (j a strict descendant of i): ∂τ_i/∂q_j = S_iᵀ(S_j ×* F_j + B^C_j ψ_j + I^C_j ζ_j);
//! * otherwise (different branches): 0.
//!
//! **Velocity.** ∂v_l/∂q̇_j = S_j and ∂a_l/∂q̇_j = S_j × v_l − 2ψ_j for l ⪰ j, so
//! ∂f_l/∂q̇_j = −B_l S_j − 2 I_l ψ_j, and ∂τ_i/∂q̇_j = S_iᵀ(−B^C_k S_j − 2 I^C_k ψ_j) with k = i for j ⪯ i
//! and k = j for j ≻ i, plus b on the diagonal. (The same sums with ∂a/∂q̈_j = S_j give M_ij = S_iᵀI^C_k S_j,
//! the composite-rigid-body algorithm.)
//!
//! **The structure of B.** Written in blocks (I = [[m𝟙, −\[h\]×], [\[h\]×, Ī]], v = [v; ω]), with the body's
//! momentum I v = [p; n] (p = m v + ω×h, n = h×v + Īω),
//!
//! B = [[0, 2\[p\]×], [0, K]],  K = h vᵀ + v hᵀ − 2(h·v)𝟙 + Ī\[ω\]× − \[ω\]×Ī + \[n\]×:
//!
//! B ignores the linear part of its argument (its three terms in x_v cancel by the Jacobi identity), so a
//! composite B^C is a 3-vector P^C = Σp and a 3×3 K^C = ΣK, and a composite inertia is (m, h, Ī).
//! Per coordinate the code forms u_i = B^C_iᵀ S_i and w_i = I^C_i S_i, and per joint the wrenches
//! S_j ×* F_j + B^C_j ψ_j + I^C_j ζ_j and −B^C_j S_j − 2 I^C_j ψ_j, so each entry is one or two 6-vector
//! dot products. Verified against the dual-number derivatives of [`crate::inverse_dynamics`] and central
//! differences in `chain/tests/rnea_derivatives.rs`.

use crate::algorithm::kinematics::position_kinematics;
use crate::model::{ChainModel, Motion};
use crate::workspace::ChainWorkspace;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use thiserror::Error;

/// Why the analytical derivatives cannot be evaluated.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum RneaDerivativesError {
    /// The model has a flexible link: the analytical derivatives cover all-rigid models only (use the
    /// dual-number path, [`crate::Linearization`] or [`crate::Jet`] on [`crate::inverse_dynamics`]).
    #[error(
        "link `{link}` is flexible: the analytical inverse-dynamics derivatives cover all-rigid models only"
    )]
    FlexibleLink {
        /// The first flexible link.
        link: String,
    },
    /// An argument of the wrong size (a vector, an output matrix, or a workspace built for another model).
    #[error("`{what}` has size {given}, the model needs {expected}")]
    Dimension {
        /// `q`, `qd`, `qdd`, `dtau_dq`, `dtau_dqd` or `workspace`.
        what: &'static str,
        /// The size needed.
        expected: usize,
        /// The size given.
        given: usize,
    },
}

/// A spatial vector in root coordinates at the root origin: a twist [v_O; ω] or a wrench [f; n].
#[derive(Debug, Clone, Copy, PartialEq)]
struct Spatial {
    lin: Vector3<f64>,
    ang: Vector3<f64>,
}

impl Spatial {
    const ZERO: Self = Self {
        lin: Vector3::new(0.0, 0.0, 0.0),
        ang: Vector3::new(0.0, 0.0, 0.0),
    };

    #[inline]
    fn dot(&self, o: &Self) -> f64 {
        self.lin.dot(&o.lin) + self.ang.dot(&o.ang)
    }

    /// self × x, self a twist and x a twist: [ω×x_v + v×x_ω; ω×x_ω].
    #[inline]
    fn cross_motion(&self, x: &Self) -> Self {
        Self {
            lin: self.ang.cross(&x.lin) + self.lin.cross(&x.ang),
            ang: self.ang.cross(&x.ang),
        }
    }

    /// self ×* f, self a twist and f a wrench: [ω×f; ω×n + v×f].
    #[inline]
    fn cross_force(&self, f: &Self) -> Self {
        Self {
            lin: self.ang.cross(&f.lin),
            ang: self.ang.cross(&f.ang) + self.lin.cross(&f.lin),
        }
    }

    #[inline]
    fn axpy(&self, k: f64, x: &Self) -> Self {
        Self {
            lin: self.lin + x.lin * k,
            ang: self.ang + x.ang * k,
        }
    }

    #[inline]
    fn sub(&self, x: &Self) -> Self {
        Self {
            lin: self.lin - x.lin,
            ang: self.ang - x.ang,
        }
    }
}

/// A spatial inertia at the root origin: mass, first moment h and inertia Ī about the root origin.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Inertia {
    mass: f64,
    h: Vector3<f64>,
    inertia: Matrix3<f64>,
}

impl Inertia {
    /// I x = [m x_v + x_ω×h; h×x_v + Ī x_ω].
    #[inline]
    fn apply(&self, x: &Spatial) -> Spatial {
        Spatial {
            lin: x.lin * self.mass + x.ang.cross(&self.h),
            ang: self.h.cross(&x.lin) + self.inertia * x.ang,
        }
    }
}

/// The velocity-sensitivity map B = [[0, 2[p]×], [0, K]] (module docs) of a body or a subtree.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Sensitivity {
    p: Vector3<f64>,
    k: Matrix3<f64>,
}

impl Sensitivity {
    /// B x.
    #[inline]
    fn apply(&self, x: &Spatial) -> Spatial {
        Spatial {
            lin: self.p.cross(&x.ang) * 2.0,
            ang: self.k * x.ang,
        }
    }

    /// Bᵀ x = [0; 2 x_v×p + Kᵀ x_ω].
    #[inline]
    fn apply_transpose(&self, x: &Spatial) -> Spatial {
        Spatial {
            lin: Vector3::zeros(),
            ang: x.lin.cross(&self.p) * 2.0 + self.k.tr_mul(&x.ang),
        }
    }
}

/// Scratch of [`inverse_dynamics_derivatives`], sized from an all-rigid model once; no allocation
/// afterwards.
#[derive(Debug, Clone)]
pub struct RneaDerivativesWorkspace {
    /// Poses (by [`position_kinematics`]).
    kinematics: ChainWorkspace<f64>,
    /// Per body: its joint's subspace S (zero for a fixed joint or the root).
    subspace: Vec<Spatial>,
    /// Per body: twist v.
    velocity: Vec<Spatial>,
    /// Per body: spatial acceleration a (gravity included as a₀ = [−g; 0]).
    acceleration: Vec<Spatial>,
    /// Per body: composite inertia I^C (the body's own before the backward pass).
    composite_inertia: Vec<Inertia>,
    /// Per body: composite velocity sensitivity B^C.
    composite_sensitivity: Vec<Sensitivity>,
    /// Per body: composite wrench F.
    composite_force: Vec<Spatial>,
    /// Per body: whether it has inertia and a moving joint between it and the root (the others add nothing
    /// to any τ or derivative).
    dynamic: Vec<bool>,
    /// Per coordinate: its body.
    body_of: Vec<usize>,
    /// Per coordinate: the coordinates of the moving ancestors, nearest first, excluding itself.
    ancestors: Vec<Vec<usize>>,
    /// Per coordinate: ψ_j = S_j × v_λ(j).
    psi: Vec<Spatial>,
    /// Per coordinate: ζ_j = ψ_j × v_λ(j) − S_j × a_λ(j).
    zeta: Vec<Spatial>,
    /// The generalised forces τ of the last call, length nq (N·m, N).
    pub tau: DVector<f64>,
}

impl RneaDerivativesWorkspace {
    /// Allocates the workspace for `model`.
    ///
    /// # Errors
    /// [`RneaDerivativesError::FlexibleLink`] naming the first flexible link.
    pub fn new(model: &ChainModel) -> Result<Self, RneaDerivativesError> {
        if let Some(b) = model.bodies.iter().find(|b| b.flexible.is_some()) {
            return Err(RneaDerivativesError::FlexibleLink {
                link: b.name.clone(),
            });
        }
        let nb = model.bodies.len();
        let nq = model.nq();
        let mut body_of = vec![0; nq];
        for (bi, b) in model.bodies.iter().enumerate() {
            if let Some(c) = b.coordinate {
                body_of[c] = bi;
            }
        }
        let ancestors = body_of
            .iter()
            .map(|&bi| {
                let mut list = Vec::new();
                let mut b = bi;
                while let Some(p) = model.bodies[b].parent {
                    if let Some(c) = model.bodies[p].coordinate {
                        list.push(c);
                    }
                    b = p;
                }
                list
            })
            .collect();
        let mut dynamic = vec![false; nb];
        let mut moves = vec![false; nb];
        for (bi, b) in model.bodies.iter().enumerate() {
            moves[bi] = b.parent.is_some_and(|p| moves[p] || b.coordinate.is_some());
            dynamic[bi] = moves[bi] && (b.mass != 0.0 || b.inertia != Matrix3::zeros());
        }
        let zero_inertia = Inertia {
            mass: 0.0,
            h: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        };
        let zero_sensitivity = Sensitivity {
            p: Vector3::zeros(),
            k: Matrix3::zeros(),
        };
        Ok(Self {
            kinematics: ChainWorkspace::new(model),
            subspace: vec![Spatial::ZERO; nb],
            velocity: vec![Spatial::ZERO; nb],
            acceleration: vec![Spatial::ZERO; nb],
            composite_inertia: vec![zero_inertia; nb],
            composite_sensitivity: vec![zero_sensitivity; nb],
            composite_force: vec![Spatial::ZERO; nb],
            dynamic,
            body_of,
            ancestors,
            psi: vec![Spatial::ZERO; nq],
            zeta: vec![Spatial::ZERO; nq],
            tau: DVector::zeros(nq),
        })
    }
}

/// A body's spatial inertia at the root origin, from its mass `m`, first moment `h` and inertia `io` about
/// its origin in its frame, and its pose (`rot` body → root, origin `p`).
#[inline]
fn world_inertia(
    m: f64,
    h: &Vector3<f64>,
    io: &Matrix3<f64>,
    rot: &Matrix3<f64>,
    p: &Vector3<f64>,
) -> Inertia {
    let rh = rot * h;
    // Ī = R I Rᵀ + 2(p·Rh)𝟙 − Rh pᵀ − p (Rh)ᵀ + m(|p|²𝟙 − p pᵀ) (parallel axes from the body origin to the
    // root's: −[p]×[Rh]× − [Rh]×[p]× − m[p]×[p]×).
    let mp = p * m;
    let mut inertia =
        rot * io * rot.transpose() - rh * p.transpose() - p * rh.transpose() - mp * p.transpose();
    let d = 2.0 * p.dot(&rh) + mp.dot(p);
    for k in 0..3 {
        inertia[(k, k)] += d;
    }
    Inertia {
        mass: m,
        h: rh + mp,
        inertia,
    }
}

/// A body's B from its inertia `i`, twist `v` and momentum `iv` = I v (module docs).
#[inline]
fn sensitivity(i: &Inertia, v: &Spatial, iv: &Spatial) -> Sensitivity {
    let (h, vl, w) = (&i.h, &v.lin, &v.ang);
    // Ī[ω]× − [ω]×Ī = G + Gᵀ with G = Ī[ω]× (Ī symmetric).
    let g = i.inertia * w.cross_matrix();
    let mut k = h * vl.transpose() + vl * h.transpose() + g + g.transpose() + iv.ang.cross_matrix();
    let d = 2.0 * h.dot(vl);
    for c in 0..3 {
        k[(c, c)] -= d;
    }
    Sensitivity { p: iv.lin, k }
}

/// The derivatives ∂τ/∂q (into `dtau_dq`) and ∂τ/∂q̇ (into `dtau_dqd`), nq × nq, row i = τ_i, of the
/// inverse dynamics [`crate::inverse_dynamics`] with the model's gravity, at (`q`, `qd`, `qdd`), for an
/// all-rigid model (module docs). τ itself is left in `ws.tau`. Units: N·m/rad, N/m, N·m·s/rad, N·s/m.
/// No heap allocation.
///
/// # Errors
/// [`RneaDerivativesError::Dimension`] for vectors or matrices of the wrong size or a workspace built for
/// another model.
pub fn inverse_dynamics_derivatives(
    model: &ChainModel,
    ws: &mut RneaDerivativesWorkspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    dtau_dq: &mut DMatrix<f64>,
    dtau_dqd: &mut DMatrix<f64>,
) -> Result<(), RneaDerivativesError> {
    check_dimensions(model, ws, q.len(), qd, qdd, dtau_dq, dtau_dqd)?;
    position_kinematics(model, &mut ws.kinematics, q);
    derivatives(model, ws, None, qd, qdd, dtau_dq, dtau_dqd);
    Ok(())
}

/// [`inverse_dynamics_derivatives`] at the poses already in `poses` for the coordinates q (left there by
/// [`position_kinematics`], [`crate::forward_kinematics`] or the inverse dynamics of the same q), without a
/// kinematics pass of its own: the same operations on the same poses, so the same results.
///
/// # Errors
/// As [`inverse_dynamics_derivatives`], and a `poses` workspace built for another model.
pub(crate) fn inverse_dynamics_derivatives_at(
    model: &ChainModel,
    ws: &mut RneaDerivativesWorkspace,
    poses: &ChainWorkspace<f64>,
    qd: &[f64],
    qdd: &[f64],
    dtau_dq: &mut DMatrix<f64>,
    dtau_dqd: &mut DMatrix<f64>,
) -> Result<(), RneaDerivativesError> {
    check_dimensions(model, ws, qd.len(), qd, qdd, dtau_dq, dtau_dqd)?;
    let nb = model.bodies.len();
    if poses.bodies.len() != nb {
        return Err(RneaDerivativesError::Dimension {
            what: "poses",
            expected: nb,
            given: poses.bodies.len(),
        });
    }
    derivatives(model, ws, Some(poses), qd, qdd, dtau_dq, dtau_dqd);
    Ok(())
}

/// The sizes of the arguments against the model (`nq_q` is the length of q).
fn check_dimensions(
    model: &ChainModel,
    ws: &RneaDerivativesWorkspace,
    nq_q: usize,
    qd: &[f64],
    qdd: &[f64],
    dtau_dq: &DMatrix<f64>,
    dtau_dqd: &DMatrix<f64>,
) -> Result<(), RneaDerivativesError> {
    let nq = model.nq();
    let nb = model.bodies.len();
    let dim = |what, expected, given| {
        if expected == given {
            Ok(())
        } else {
            Err(RneaDerivativesError::Dimension {
                what,
                expected,
                given,
            })
        }
    };
    dim("workspace", nb, ws.subspace.len())?;
    dim("workspace", nq, ws.tau.len())?;
    dim("q", nq, nq_q)?;
    dim("qd", nq, qd.len())?;
    dim("qdd", nq, qdd.len())?;
    dim("dtau_dq", nq, dtau_dq.nrows())?;
    dim("dtau_dq", nq, dtau_dq.ncols())?;
    dim("dtau_dqd", nq, dtau_dqd.nrows())?;
    dim("dtau_dqd", nq, dtau_dqd.ncols())
}

/// The recursion of the module docs at the poses in `poses` (or, for `None`, in `ws.kinematics`).
fn derivatives(
    model: &ChainModel,
    ws: &mut RneaDerivativesWorkspace,
    poses: Option<&ChainWorkspace<f64>>,
    qd: &[f64],
    qdd: &[f64],
    dtau_dq: &mut DMatrix<f64>,
    dtau_dqd: &mut DMatrix<f64>,
) {
    let nq = model.nq();
    let nb = model.bodies.len();
    let bodies = match poses {
        Some(p) => &p.bodies,
        None => &ws.kinematics.bodies,
    };
    let g = model.gravity;
    // Forward pass: subspaces, twists, accelerations, own inertias, B_l and wrenches f_l.
    for (bi, body) in model.bodies.iter().enumerate() {
        let st = &bodies[bi];
        let (rot, pos) = (&st.rotation_world, &st.position_world);
        let (v_par, a_par) = match body.parent {
            Some(p) => (ws.velocity[p], ws.acceleration[p]),
            None => (
                Spatial::ZERO,
                Spatial {
                    lin: -g,
                    ang: Vector3::zeros(),
                },
            ),
        };
        let (v, a) = match (body.coordinate, body.motion, body.parent) {
            (Some(c), Motion::Revolute | Motion::Prismatic, Some(_)) => {
                let n = rot * body.axis;
                let s = match body.motion {
                    Motion::Revolute => Spatial {
                        lin: pos.cross(&n),
                        ang: n,
                    },
                    _ => Spatial {
                        lin: n,
                        ang: Vector3::zeros(),
                    },
                };
                ws.subspace[bi] = s;
                let psi = s.cross_motion(&v_par);
                ws.zeta[c] = psi.cross_motion(&v_par).sub(&s.cross_motion(&a_par));
                ws.psi[c] = psi;
                let v = v_par.axpy(qd[c], &s);
                let a = a_par.axpy(qdd[c], &s).axpy(qd[c], &v.cross_motion(&s));
                (v, a)
            }
            _ => {
                ws.subspace[bi] = Spatial::ZERO;
                (v_par, a_par)
            }
        };
        ws.velocity[bi] = v;
        ws.acceleration[bi] = a;
        if !ws.dynamic[bi] {
            ws.composite_force[bi] = Spatial::ZERO;
            ws.composite_sensitivity[bi] = Sensitivity {
                p: Vector3::zeros(),
                k: Matrix3::zeros(),
            };
            ws.composite_inertia[bi] = Inertia {
                mass: 0.0,
                h: Vector3::zeros(),
                inertia: Matrix3::zeros(),
            };
            continue;
        }
        let inertia = world_inertia(body.mass, &body.first_moment, &body.inertia, rot, pos);
        let iv = inertia.apply(&v);
        let ia = inertia.apply(&a);
        let vf = v.cross_force(&iv);
        ws.composite_force[bi] = Spatial {
            lin: ia.lin + vf.lin,
            ang: ia.ang + vf.ang,
        };
        ws.composite_sensitivity[bi] = sensitivity(&inertia, &v, &iv);
        ws.composite_inertia[bi] = inertia;
    }
    // Backward pass: composites (in root coordinates they add).
    for bi in (1..nb).rev() {
        let Some(p) = model.bodies[bi].parent else {
            continue;
        };
        let (ic, bc, fc) = (
            ws.composite_inertia[bi],
            ws.composite_sensitivity[bi],
            ws.composite_force[bi],
        );
        let ip = &mut ws.composite_inertia[p];
        ip.mass += ic.mass;
        ip.h += ic.h;
        ip.inertia += ic.inertia;
        let bp = &mut ws.composite_sensitivity[p];
        bp.p += bc.p;
        bp.k += bc.k;
        let fp = &mut ws.composite_force[p];
        fp.lin += fc.lin;
        fp.ang += fc.ang;
    }
    // Entries: one or two 6-vector products per related pair.
    dtau_dq.fill(0.0);
    dtau_dqd.fill(0.0);
    for i in 0..nq {
        let bi = ws.body_of[i];
        let body = &model.bodies[bi];
        let s_i = ws.subspace[bi];
        let (ic, bc, fc) = (
            &ws.composite_inertia[bi],
            &ws.composite_sensitivity[bi],
            &ws.composite_force[bi],
        );
        ws.tau[i] = s_i.dot(fc) + body.rotor_inertia * qdd[i] + body.viscous_friction * qd[i];
        let u_i = bc.apply_transpose(&s_i); // B^C_iᵀ S_i
        let w_i = ic.apply(&s_i); // I^C_i S_i
        let (psi_i, zeta_i) = (ws.psi[i], ws.zeta[i]);
        // The wrenches of the j ≻ i case (with j = i) against each ancestor row.
        let gq = s_i
            .cross_force(fc)
            .axpy(1.0, &bc.apply(&psi_i))
            .axpy(1.0, &ic.apply(&zeta_i));
        let gv = bc.apply(&s_i).axpy(2.0, &ic.apply(&psi_i));
        dtau_dq[(i, i)] = u_i.dot(&psi_i) + w_i.dot(&zeta_i);
        dtau_dqd[(i, i)] = -u_i.dot(&s_i) - 2.0 * w_i.dot(&psi_i) + body.viscous_friction;
        for &j in &ws.ancestors[i] {
            let s_j = &ws.subspace[ws.body_of[j]];
            // Row i, ancestor column j (j ⪯ i).
            dtau_dq[(i, j)] = u_i.dot(&ws.psi[j]) + w_i.dot(&ws.zeta[j]);
            dtau_dqd[(i, j)] = -u_i.dot(s_j) - 2.0 * w_i.dot(&ws.psi[j]);
            // Row j, descendant column i (i ≻ j).
            dtau_dq[(j, i)] = s_j.dot(&gq);
            dtau_dqd[(j, i)] = -s_j.dot(&gv);
        }
    }
}
