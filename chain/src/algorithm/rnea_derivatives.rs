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
//! I = [[m𝟙, −[h]×], [[h]×, Ī]] (h its first moment, Ī its inertia, both about the root origin).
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
//! Per coordinate the code forms u_i = B^C_iᵀ S_i and w_i = I^C_i S_i, and per joint the wrenches
//! S_j ×* F_j + B^C_j ψ_j + I^C_j ζ_j and −B^C_j S_j − 2 I^C_j ψ_j, so each entry is one or two 6-vector
//! dot products. Verified against the dual-number derivatives of [`crate::inverse_dynamics`] and central
//! differences in `chain/tests/rnea_derivatives.rs`.

use crate::algorithm::kinematics::position_kinematics;
use crate::model::{ChainModel, Motion};
use crate::workspace::ChainWorkspace;
use nalgebra::{DMatrix, DVector, Matrix3, Matrix6, Vector3, Vector6};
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

/// Scratch of [`inverse_dynamics_derivatives`], sized from an all-rigid model once; no allocation
/// afterwards.
#[derive(Debug, Clone)]
pub struct RneaDerivativesWorkspace {
    /// Poses (by [`position_kinematics`]).
    kinematics: ChainWorkspace<f64>,
    /// Per body: its joint's subspace S (zero for a fixed joint or the root).
    subspace: Vec<Vector6<f64>>,
    /// Per body: twist v.
    velocity: Vec<Vector6<f64>>,
    /// Per body: spatial acceleration a (gravity included as a₀ = [−g; 0]).
    acceleration: Vec<Vector6<f64>>,
    /// Per body: composite inertia I^C (own inertia before the backward pass).
    composite_inertia: Vec<Matrix6<f64>>,
    /// Per body: composite velocity sensitivity B^C.
    composite_coriolis: Vec<Matrix6<f64>>,
    /// Per body: composite wrench F.
    composite_force: Vec<Vector6<f64>>,
    /// Per coordinate: its body.
    body_of: Vec<usize>,
    /// Per coordinate: the coordinates of the moving ancestors, nearest first, excluding itself.
    ancestors: Vec<Vec<usize>>,
    /// Per coordinate: ψ_j = S_j × v_λ(j).
    psi: Vec<Vector6<f64>>,
    /// Per coordinate: ζ_j = ψ_j × v_λ(j) − S_j × a_λ(j).
    zeta: Vec<Vector6<f64>>,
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
        let z6 = vec![Vector6::zeros(); nb];
        Ok(Self {
            kinematics: ChainWorkspace::new(model),
            subspace: z6.clone(),
            velocity: z6.clone(),
            acceleration: z6.clone(),
            composite_inertia: vec![Matrix6::zeros(); nb],
            composite_coriolis: vec![Matrix6::zeros(); nb],
            composite_force: z6,
            body_of,
            ancestors,
            psi: vec![Vector6::zeros(); nq],
            zeta: vec![Vector6::zeros(); nq],
            tau: DVector::zeros(nq),
        })
    }

    /// The poses of the last call (every body's `rotation_world`, `position_world`, …).
    pub(crate) fn poses(&self) -> &ChainWorkspace<f64> {
        &self.kinematics
    }
}

/// m × m' for twists [v; ω].
#[inline]
fn cross_motion(m: &Vector6<f64>, x: &Vector6<f64>) -> Vector6<f64> {
    let (v, w) = (m.fixed_rows::<3>(0), m.fixed_rows::<3>(3));
    let (xv, xw) = (x.fixed_rows::<3>(0), x.fixed_rows::<3>(3));
    let lin = w.cross(&xv) + v.cross(&xw);
    let ang = w.cross(&xw);
    Vector6::new(lin[0], lin[1], lin[2], ang[0], ang[1], ang[2])
}

/// m ×* f for a twist [v; ω] and a wrench [f; n].
#[inline]
fn cross_force(m: &Vector6<f64>, f: &Vector6<f64>) -> Vector6<f64> {
    let (v, w) = (m.fixed_rows::<3>(0), m.fixed_rows::<3>(3));
    let (ff, fn_) = (f.fixed_rows::<3>(0), f.fixed_rows::<3>(3));
    let lin = w.cross(&ff);
    let ang = w.cross(&fn_) + v.cross(&ff);
    Vector6::new(lin[0], lin[1], lin[2], ang[0], ang[1], ang[2])
}

/// The matrix of x ↦ m × x.
#[inline]
fn cross_motion_matrix(m: &Vector6<f64>) -> Matrix6<f64> {
    let v = Vector3::new(m[0], m[1], m[2]).cross_matrix();
    let w = Vector3::new(m[3], m[4], m[5]).cross_matrix();
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&w);
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&v);
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&w);
    out
}

/// The matrix of x ↦ −x ×* f for a wrench f = [f; n]: [[0, [f]×], [[f]×, [n]×]].
#[inline]
fn cross_force_bar_matrix(f: &Vector6<f64>) -> Matrix6<f64> {
    let ff = Vector3::new(f[0], f[1], f[2]).cross_matrix();
    let nn = Vector3::new(f[3], f[4], f[5]).cross_matrix();
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&ff);
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&ff);
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&nn);
    out
}

/// A body's spatial inertia in root coordinates at the root origin, from its mass `m`, first moment `h` and
/// inertia `io` about its origin in its frame, and its pose (`rot` body → root, origin `p`).
fn world_inertia(
    m: f64,
    h: &Vector3<f64>,
    io: &Matrix3<f64>,
    rot: &Matrix3<f64>,
    p: &Vector3<f64>,
) -> Matrix6<f64> {
    let rh = rot * h;
    let hw = rh + p * m;
    // Ī = R I Rᵀ − [p]×[Rh]× − [Rh]×[p]× − m[p]×[p]× (parallel axes from the body origin to the root's).
    let (px, rhx) = (p.cross_matrix(), rh.cross_matrix());
    let ib = rot * io * rot.transpose() - px * rhx - rhx * px - px * px * m;
    let hx = hw.cross_matrix();
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * m));
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-hx));
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&hx);
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&ib);
    out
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
    dim("q", nq, q.len())?;
    dim("qd", nq, qd.len())?;
    dim("qdd", nq, qdd.len())?;
    dim("dtau_dq", nq * nq, dtau_dq.nrows() * dtau_dq.ncols())?;
    dim("dtau_dqd", nq * nq, dtau_dqd.nrows() * dtau_dqd.ncols())?;
    dim("dtau_dq", nq, dtau_dq.nrows())?;
    dim("dtau_dqd", nq, dtau_dqd.nrows())?;
    position_kinematics(model, &mut ws.kinematics, q);
    let g = model.gravity;
    // Forward pass: subspaces, twists, accelerations, own inertias, B_l and wrenches f_l.
    for (bi, body) in model.bodies.iter().enumerate() {
        let st = &ws.kinematics.bodies[bi];
        let (rot, pos) = (&st.rotation_world, &st.position_world);
        let (v_par, a_par) = match body.parent {
            Some(p) => (ws.velocity[p], ws.acceleration[p]),
            None => (
                Vector6::zeros(),
                Vector6::new(-g[0], -g[1], -g[2], 0.0, 0.0, 0.0),
            ),
        };
        let (v, a) = match (body.coordinate, body.motion, body.parent) {
            (Some(c), Motion::Revolute | Motion::Prismatic, Some(_)) => {
                let n = rot * body.axis;
                let s = match body.motion {
                    Motion::Revolute => {
                        let l = pos.cross(&n);
                        Vector6::new(l[0], l[1], l[2], n[0], n[1], n[2])
                    }
                    _ => Vector6::new(n[0], n[1], n[2], 0.0, 0.0, 0.0),
                };
                ws.subspace[bi] = s;
                let psi = cross_motion(&s, &v_par);
                ws.zeta[c] = cross_motion(&psi, &v_par) - cross_motion(&s, &a_par);
                ws.psi[c] = psi;
                let v = v_par + s * qd[c];
                let a = a_par + s * qdd[c] + cross_motion(&v, &s) * qd[c];
                (v, a)
            }
            _ => {
                ws.subspace[bi] = Vector6::zeros();
                (v_par, a_par)
            }
        };
        ws.velocity[bi] = v;
        ws.acceleration[bi] = a;
        let inertia = world_inertia(body.mass, &body.first_moment, &body.inertia, rot, pos);
        let iv = inertia * v;
        ws.composite_force[bi] = inertia * a + cross_force(&v, &iv);
        // B = I (v×) − (v×*) I + (Iv)×̄ = A + Aᵀ + (Iv)×̄ with A = I (v×), since v×* = −(v×)ᵀ and I = Iᵀ.
        let a_mat = inertia * cross_motion_matrix(&v);
        ws.composite_coriolis[bi] = a_mat + a_mat.transpose() + cross_force_bar_matrix(&iv);
        ws.composite_inertia[bi] = inertia;
    }
    // Backward pass: composites (in root coordinates they add).
    for bi in (1..nb).rev() {
        let Some(p) = model.bodies[bi].parent else {
            continue;
        };
        let (head, tail) = ws.composite_inertia.split_at_mut(bi);
        head[p] += tail[0];
        let (head, tail) = ws.composite_coriolis.split_at_mut(bi);
        head[p] += tail[0];
        let (head, tail) = ws.composite_force.split_at_mut(bi);
        head[p] += tail[0];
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
            &ws.composite_coriolis[bi],
            &ws.composite_force[bi],
        );
        ws.tau[i] = s_i.dot(fc) + body.rotor_inertia * qdd[i] + body.viscous_friction * qd[i];
        let u_i = bc.tr_mul(&s_i); // B^C_iᵀ S_i
        let w_i = ic * s_i; // I^C_i S_i
        // Wrenches of the j ≻ i case, with j = i, against each ancestor row.
        let gq = cross_force(&s_i, fc) + bc * ws.psi[i] + ic * ws.zeta[i];
        let gv = -(bc * s_i) - ic * ws.psi[i] * 2.0;
        dtau_dq[(i, i)] = u_i.dot(&ws.psi[i]) + w_i.dot(&ws.zeta[i]);
        dtau_dqd[(i, i)] = -u_i.dot(&s_i) - w_i.dot(&ws.psi[i]) * 2.0 + body.viscous_friction;
        for &j in &ws.ancestors[i] {
            let s_j = &ws.subspace[ws.body_of[j]];
            // Row i, ancestor column j (j ⪯ i).
            dtau_dq[(i, j)] = u_i.dot(&ws.psi[j]) + w_i.dot(&ws.zeta[j]);
            dtau_dqd[(i, j)] = -u_i.dot(s_j) - w_i.dot(&ws.psi[j]) * 2.0;
            // Row j, descendant column i (i ≻ j).
            dtau_dq[(j, i)] = s_j.dot(&gq);
            dtau_dqd[(j, i)] = s_j.dot(&gv);
        }
    }
    Ok(())
}
