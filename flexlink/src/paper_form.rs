//! The paper's published modal form, eqs. (23)-(24) with θ̈_b as an input, reproduced as printed, so that
//! users can reproduce the paper. **Prefer [`crate::HubLink`]**: this form carries the paper's errors
//! (docs/model.md §3, §7), which vanish on the paper's rig (m_p = 0, no tip moment):
//!
//! * mass matrix (I − G) instead of (I + G) (the sign of "+G q̈" in eqs. (21), (23)); indefinite once
//!   n·m_p > μ;
//! * H = diag(1 + Σ_j β_ij) instead of the full I + G;
//! * κ's payload term −(m_p L/μ)φ'_i(L)φ'_j(L) instead of −(m_p(h+L)/μ)S_ij;
//! * β_i = (ρA/μ)∫φ_i − (m_p/μ)φ_i(L) (the distributed part's lost minus sign), forcing + g_y β as printed;
//! * the tip moment term −M_ze d3 (correct: +M_z d3), with the paper's M_ye = −M_y (right-hand);
//! * the v equation by the paper's substitution rules (a ↔ b, the sign of the θ̈ term flips); no axial
//!   gravity stiffness, no payload rotary inertia, no hub equation (θ̈_b is the input of a cascade).
//!
//! ```text
//! (I − G)q̈ + R_w q̇ + W_w q = θ̈ b α + θ̇²[H(b²q − ab p) + K q] + g_y β + F_y d2 − M_ze d3
//! (I − G)p̈ + R_v ṗ + W_v p = −θ̈ a α + θ̇²[H(a²p − ab q) + K p] + g_z β + F_z d2 − M_ye d3
//! ```

use crate::error::ParamError;
use crate::link::FlexibleLink;
use crate::scalar::Scalar;
use nalgebra::{DMatrix, DVector, Vector3};

/// The paper's published eqs. (23)-(24), built from a clamped-free [`FlexibleLink`] and a roll ζ_L (rad).
#[derive(Debug, Clone)]
pub struct PaperModalForm {
    n: usize,
    a: f64,
    b: f64,
    alpha: Vec<f64>,
    beta: Vec<f64>,
    h_diag: Vec<f64>,
    k: DMatrix<f64>,
    d2: Vec<f64>,
    d3: Vec<f64>,
    r_w: Vec<f64>,
    r_v: Vec<f64>,
    w_w: Vec<f64>,
    w_v: Vec<f64>,
    inv_mass: DMatrix<f64>,
}

impl PaperModalForm {
    /// Builds the published form. Needs n_w = n_v; the paper's constants are recomputed as printed.
    ///
    /// # Errors
    /// [`ParamError::PaperFormModes`] if n_w ≠ n_v; [`ParamError::PaperFormSingular`] if (I − G) is singular.
    pub fn new(link: &FlexibleLink, roll: f64) -> Result<Self, ParamError> {
        let (nw, nv) = (link.modes_w(), link.modes_v());
        if nw != nv {
            return Err(ParamError::PaperFormModes {
                modes_w: nw,
                modes_v: nv,
            });
        }
        let n = nw;
        let prm = link.params();
        let (l, h, mp) = (prm.length, prm.hub_offset, prm.payload.mass);
        let rho_a = link.mass_per_length();
        let ints = link.integrals(crate::link::Plane::W);
        let mu = link.constants().mu;
        let phi_l = &ints.tip_value;
        let dphi_l = &ints.tip_slope;
        let g = DMatrix::from_fn(n, n, |i, j| mp / mu * phi_l[i] * phi_l[j]);
        let mass = DMatrix::identity(n, n) - &g;
        let inv_mass = mass
            .clone()
            .try_inverse()
            .filter(|m| m.iter().all(|v| v.is_finite()))
            .ok_or(ParamError::PaperFormSingular { payload_mass: mp })?;
        let alpha = (0..n)
            .map(|i| -rho_a / mu * (h * ints.phi[i] + ints.x_phi[i]) - mp * (h + l) * phi_l[i] / mu)
            .collect();
        let beta = (0..n)
            .map(|i| rho_a / mu * ints.phi[i] - mp / mu * phi_l[i])
            .collect();
        let h_diag = (0..n)
            .map(|i| 1.0 + (0..n).map(|j| g[(i, j)]).sum::<f64>())
            .collect();
        let k = DMatrix::from_fn(n, n, |i, j| {
            -rho_a / (2.0 * mu) * (ints.p2[(i, j)] + 2.0 * h * ints.p1[(i, j)])
                - mp * l / mu * dphi_l[i] * dphi_l[j]
        });
        let (a, b) = roll.sin_cos();
        let w2 = |ei: f64| {
            (0..n)
                .map(|i| ei / rho_a * link.basis(crate::link::Plane::W).gamma(i).powi(4))
                .collect::<Vec<_>>()
        };
        let r = |d: &DVector<f64>| d.iter().map(|di| di / mu).collect::<Vec<_>>();
        Ok(Self {
            n,
            a,
            b,
            alpha,
            beta,
            h_diag,
            k,
            d2: phi_l.iter().map(|v| v / mu).collect(),
            d3: dphi_l.iter().map(|v| v / mu).collect(),
            r_w: r(link.damping_w()),
            r_v: r(link.damping_v()),
            w_w: w2(link.bending_stiffness_w()),
            w_v: w2(link.bending_stiffness_v()),
            inv_mass,
        })
    }

    /// The modal accelerations [q̈; p̈] of eqs. (23)-(24) as printed, written into `out` (length 2n).
    ///
    /// `theta_d`, `theta_dd`: hub rate and acceleration (rad/s, rad/s²); `qp`, `qpd`: [q; p] and rates;
    /// `gravity`: the fictive gravity in frame (3) (m/s², only y and z enter); tip loads in frame (3),
    /// right-handed. `scratch` has length 2n. Performs no heap allocation.
    #[allow(clippy::too_many_arguments)]
    pub fn accelerations<S: Scalar>(
        &self,
        theta_d: &S,
        theta_dd: &S,
        qp: &[S],
        qpd: &[S],
        gravity: &Vector3<S>,
        tip_force: &Vector3<S>,
        tip_moment: &Vector3<S>,
        scratch: &mut [S],
        out: &mut [S],
    ) {
        let n = self.n;
        assert!(
            qp.len() == 2 * n && qpd.len() == 2 * n && scratch.len() == 2 * n && out.len() == 2 * n,
            "lengths must be 2n = {}",
            2 * n
        );
        let (q, p) = qp.split_at(n);
        let (qd, pd) = qpd.split_at(n);
        let (a, b) = (self.a, self.b);
        let w2 = theta_d.clone() * theta_d;
        let m_ze = tip_moment[2].clone();
        let m_ye = -tip_moment[1].clone();
        for i in 0..n {
            let mut kq = S::zero();
            let mut kp = S::zero();
            for j in 0..n {
                kq += q[j].clone() * self.k[(i, j)];
                kp += p[j].clone() * self.k[(i, j)];
            }
            let cen_w = (q[i].clone() * (b * b) - p[i].clone() * (a * b)) * self.h_diag[i] + kq;
            let cen_v = (p[i].clone() * (a * a) - q[i].clone() * (a * b)) * self.h_diag[i] + kp;
            scratch[i] = theta_dd.clone() * (b * self.alpha[i])
                + w2.clone() * cen_w
                + gravity[1].clone() * self.beta[i]
                + tip_force[1].clone() * self.d2[i]
                - m_ze.clone() * self.d3[i]
                - qd[i].clone() * self.r_w[i]
                - q[i].clone() * self.w_w[i];
            scratch[n + i] = theta_dd.clone() * (-a * self.alpha[i])
                + w2.clone() * cen_v
                + gravity[2].clone() * self.beta[i]
                + tip_force[2].clone() * self.d2[i]
                - m_ye.clone() * self.d3[i]
                - pd[i].clone() * self.r_v[i]
                - p[i].clone() * self.w_v[i];
        }
        for i in 0..n {
            let mut aq = S::zero();
            let mut ap = S::zero();
            for j in 0..n {
                aq += scratch[j].clone() * self.inv_mass[(i, j)];
                ap += scratch[n + j].clone() * self.inv_mass[(i, j)];
            }
            out[i] = aq;
            out[n + i] = ap;
        }
    }
}
