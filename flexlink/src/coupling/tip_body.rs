//! The tip body's second-order terms beyond a point mass at the tip with inertia diag(J_x, J_p, J_p)
//! turning by Exp([0, −V, W]) (which the plane constants hold): its first moment s = m c about the tip
//! point, its parallel-axis inertia ΔI = m(|c|²𝟙 − ccᵀ), and, for a twisting link, its turning with the
//! twist (`docs/model.md` §9).
//!
//! In the tip's coordinates z = [w_L, v_L, W, V, Θ] (tip deflections, slopes w'(L), v'(L) and twist
//! θ_t(L); z = Zη), the tip point is at r_L = [ℓ + u_L, w_L, v_L] (ℓ = h + L) and the body turns by
//! R = Exp(φ), φ = φ₁ + φ₂, with
//!
//! ```text
//! φ₁ = [Θ, −V, W],   φ₂ = [½WV, ½WΘ, ½VΘ]   (twisting link: R = R_z(W)R_y(−V)R_x(Θ) to second order),
//! φ₁ = [0, −V, W],   φ₂ = 0                 (torsion-free link: R = Exp([0, −V, W])).
//! ```
//!
//! With V_L = ω × r_L + ṙ_L, σ = Rs and Ω = ω + ω_r (ω_r = φ̇ + ½φ₁ × φ̇₁ to second order), the energy of
//! the terms is T = V_L·(ω × σ + σ̇) + ½Ωᵀ(RΔIRᵀ)Ω and the potential −g·σ, expanded to second order with
//!
//! ```text
//! Rs = s + φ × s + ½φ₁ × (φ₁ × s),   RΔIRᵀ = ΔI + [φ]×ΔI − ΔI[φ]× + ½[φ₁]×²ΔI + ½ΔI[φ₁]×² − [φ₁]×ΔI[φ₁]×.
//! ```
//!
//! The axisymmetric part turning with the twisted tip adds, exactly to second order (the rotation
//! R_z(W)R_y(−V)R_x(Θ) is Exp([0, −V, W])·R_x(Θ + ½WV)),
//!
//! ```text
//! T_x = J_x [ Θ̇(ω₁ + ω₂W + ω₃V) + ½Θ̇² + ½ω₁(ẆV + WV̇) ].
//! ```
//!
//! The terms linear in u_L (the first moment seen along the axis) are u_L(ω × e_x)·(ω × s) +
//! u̇_L e_x·(ω × s), with u_L = −½(qᵀS_w q + pᵀS_v p).

use super::{CouplingForm, PAIRS};
use nalgebra::{DMatrix, DVector, Matrix3, SMatrix, SVector, Vector3};

type M5 = SMatrix<f64, 5, 5>;
type V5 = SVector<f64, 5>;
type M35 = SMatrix<f64, 3, 5>;

/// Indices of z.
const W_L: usize = 0;
const V_L: usize = 1;
const SLOPE_W: usize = 2;
const SLOPE_V: usize = 3;
const TWIST: usize = 4;

fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    a.cross_matrix()
}

/// The tip body in the tip's coordinates; every function of ω is the coefficient of the canonical form
/// (`coupling` module docs) at that ω.
#[derive(Debug, Clone)]
pub(crate) struct TipSpace {
    /// s = m c (kg·m).
    s: Vector3<f64>,
    /// ΔI = m(|c|²𝟙 − ccᵀ) (kg·m²).
    di: Matrix3<f64>,
    /// J_x of the axisymmetric part (kg·m²), used only when `twist`.
    jx: f64,
    /// ℓ = h + L (m).
    ell: f64,
    /// The link twists (R = R_z R_y R_x, module docs).
    twist: bool,
    /// φ₁ = P z and ρ₁ = [0, w_L, v_L] = Q z.
    p: M35,
    q: M35,
}

impl TipSpace {
    pub(crate) fn new(mass: f64, offset: [f64; 3], jx: f64, ell: f64, twist: bool) -> Self {
        let c = Vector3::from(offset);
        let mut p = M35::zeros();
        p[(0, TWIST)] = 1.0;
        p[(1, SLOPE_V)] = -1.0;
        p[(2, SLOPE_W)] = 1.0;
        let mut q = M35::zeros();
        q[(1, W_L)] = 1.0;
        q[(2, V_L)] = 1.0;
        Self {
            s: c * mass,
            di: (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * mass,
            jx,
            ell,
            twist,
            p,
            q,
        }
    }

    /// Hessian of c·φ₂(z) (zero for a torsion-free link).
    fn q2(&self, c: &Vector3<f64>) -> M5 {
        let mut m = M5::zeros();
        if self.twist {
            for (a, b, v) in [
                (SLOPE_W, SLOPE_V, c[0]),
                (SLOPE_W, TWIST, c[1]),
                (SLOPE_V, TWIST, c[2]),
            ] {
                m[(a, b)] = 0.5 * v;
                m[(b, a)] = 0.5 * v;
            }
        }
        m
    }

    /// Hessian of ½[(a·φ₁)(b·φ₁) − (a·b)|φ₁|²] = ½ a·(φ₁ × (φ₁ × b)).
    fn h2(&self, a: &Vector3<f64>, b: &Vector3<f64>) -> M5 {
        let p = &self.p;
        (p.transpose() * (a * b.transpose() + b * a.transpose()) * p
            - p.transpose() * p * (2.0 * a.dot(b)))
            * 0.5
    }

    /// M_z: ρ̇₁·σ̇₁ and ½φ̇₁ᵀΔIφ̇₁ (and ½J_xΘ̇²).
    pub(crate) fn mass(&self) -> M5 {
        let (p, q, s) = (&self.p, &self.q, skew(&self.s));
        let mut m = -q.transpose() * s * p + p.transpose() * s * q + p.transpose() * self.di * p;
        if self.twist {
            m[(TWIST, TWIST)] += self.jx;
        }
        m
    }

    /// b(ω): (ω × X₀)·σ̇₁, ρ̇₁·(ω × s), ωᵀΔIφ̇₁ (and J_xω₁Θ̇).
    pub(crate) fn rate(&self, w: &Vector3<f64>) -> V5 {
        let ex = Vector3::x();
        let mut b = self.p.transpose() * self.s.cross(&w.cross(&ex)) * self.ell
            + self.q.transpose() * w.cross(&self.s)
            + self.p.transpose() * (self.di * w);
        if self.twist {
            b[TWIST] += self.jx * w[0];
        }
        b
    }

    /// B(ω): (ω × X₀)·σ̇₂, (ω × ρ₁)·σ̇₁, ρ̇₁·(ω × σ₁), the ΔI cross terms (and J_x's twist terms).
    pub(crate) fn gyro(&self, w: &Vector3<f64>) -> M5 {
        let (p, q, s, wx) = (&self.p, &self.q, skew(&self.s), skew(w));
        let c = w.cross(&Vector3::x()) * self.ell;
        let diw = self.di * w;
        let mut b = self.q2(&self.s.cross(&c)) + self.h2(&c, &self.s) + p.transpose() * s * wx * q
            - q.transpose() * wx * s * p
            + p.transpose() * self.di * wx * p
            - p.transpose() * skew(&diw) * p * 0.5
            + self.q2(&diw);
        if self.twist {
            b[(TWIST, SLOPE_W)] += self.jx * w[1];
            b[(TWIST, SLOPE_V)] += self.jx * w[2];
            b[(SLOPE_W, SLOPE_V)] += 0.5 * self.jx * w[0];
            b[(SLOPE_V, SLOPE_W)] += 0.5 * self.jx * w[0];
        }
        b
    }

    /// k(ω): (ω × X₀)·(ω × σ₁), (ω × ρ₁)·(ω × s), φ₁·(ΔIω × ω).
    pub(crate) fn force(&self, w: &Vector3<f64>) -> V5 {
        let ex = Vector3::x();
        -self.p.transpose() * self.s.cross(&w.cross(&w.cross(&ex))) * self.ell
            - self.q.transpose() * w.cross(&w.cross(&self.s))
            + self.p.transpose() * (self.di * w).cross(w)
    }

    /// K(ω): (ω × X₀)·(ω × σ₂), (ω × ρ₁)·(ω × σ₁) and the ΔI terms quadratic in φ.
    pub(crate) fn stiff(&self, w: &Vector3<f64>) -> M5 {
        let (p, q, s, wx) = (&self.p, &self.q, skew(&self.s), skew(w));
        let a = -w.cross(&w.cross(&Vector3::x())) * self.ell;
        let cross = q.transpose() * wx * wx * s * p;
        let diw = self.di * w;
        self.q2(&self.s.cross(&a))
            + self.h2(&a, &self.s)
            + cross
            + cross.transpose()
            + self.q2(&diw.cross(w))
            + self.h2(w, &diw)
            + p.transpose() * wx.transpose() * self.di * wx * p
    }

    /// T₀: (ω × X₀)·(ω × s) + ½ωᵀΔIω = ½ωᵀT₀ω.
    pub(crate) fn rigid(&self) -> Matrix3<f64> {
        let ex = Vector3::x();
        (Matrix3::identity() * ex.dot(&self.s)
            - (ex * self.s.transpose() + self.s * ex.transpose()) * 0.5)
            * (2.0 * self.ell)
            + self.di
    }

    /// The coefficients of u̇_L and u_L: e_x·(ω × s) and (ω × e_x)·(ω × s).
    pub(crate) fn axial(&self, w: &Vector3<f64>) -> (f64, f64) {
        let ex = Vector3::x();
        (
            ex.dot(&w.cross(&self.s)),
            w.cross(&ex).dot(&w.cross(&self.s)),
        )
    }

    /// σ = s + G₁z + ½[zᵀG₂,ᵢz]ᵢ: G₁ = −[s]×P and G₂,ᵢ the Hessian of e_i·(φ₂ × s + ½φ₁ × (φ₁ × s)).
    pub(crate) fn moment(&self) -> (M35, [M5; 3]) {
        let g2 = |i: usize| {
            let e = Vector3::ith(i, 1.0);
            self.q2(&self.s.cross(&e)) + self.h2(&e, &self.s)
        };
        (-skew(&self.s) * self.p, [g2(0), g2(1), g2(2)])
    }

    /// The canonical value ½żᵀMż + żᵀ(B z + b) + ½zᵀKz + kᵀz + ½ωᵀT₀ω + u_L f₂ + u̇_L f₁ (for the tests).
    #[cfg(test)]
    pub(crate) fn energy(&self, w: &Vector3<f64>, z: &V5, zd: &V5, u: f64, ud: f64) -> f64 {
        let (f1, f2) = self.axial(w);
        0.5 * zd.dot(&(self.mass() * zd))
            + zd.dot(&(self.gyro(w) * z + self.rate(w)))
            + 0.5 * z.dot(&(self.stiff(w) * z))
            + self.force(w).dot(z)
            + 0.5 * w.dot(&(self.rigid() * w))
            + u * f2
            + ud * f1
    }
}

/// The unit vectors and pair sums at which the ω-coefficients are read: linear coefficients at e_i,
/// quadratic ones by polarisation, K_ij = [K(e_i + e_j) − K(e_i) − K(e_j)]/2.
fn quadratic_parts<T>(f: impl Fn(&Vector3<f64>) -> T) -> [T; 6]
where
    T: Clone + std::ops::Sub<Output = T> + std::ops::Mul<f64, Output = T>,
{
    let e = |i: usize| Vector3::ith(i, 1.0);
    let diag = [f(&e(0)), f(&e(1)), f(&e(2))];
    let off = |i: usize, j: usize| (f(&(e(i) + e(j))) - diag[i].clone() - diag[j].clone()) * 0.5;
    [
        diag[0].clone(),
        diag[1].clone(),
        diag[2].clone(),
        off(0, 1),
        off(0, 2),
        off(1, 2),
    ]
}

/// The tip body's terms, projected to the modal coordinates by z = Zη (`tip` the 5 × n matrix Z), added to
/// `form`. `axial_slope` = blockdiag(S_w, S_v, 0) (the foreshortening's, zero without it).
pub(crate) fn add_tip_body(
    form: &mut CouplingForm,
    body: &TipSpace,
    tip: &DMatrix<f64>,
    axial_slope: &DMatrix<f64>,
) {
    let z = tip;
    let zt = z.transpose();
    let mat = |m: &M5| &zt * DMatrix::from_column_slice(5, 5, m.as_slice()) * z;
    let vec = |v: &V5| &zt * DVector::from_column_slice(v.as_slice());
    form.mass += mat(&body.mass());
    for i in 0..3 {
        let e = Vector3::ith(i, 1.0);
        form.rate[i] += vec(&body.rate(&e));
        form.gyro[i] += mat(&body.gyro(&e)) - axial_slope * body.axial(&e).0;
    }
    let stiff = quadratic_parts(|w| body.stiff(w));
    let force = quadratic_parts(|w| body.force(w));
    let axial = quadratic_parts(|w| body.axial(w).1);
    for p in 0..PAIRS.len() {
        form.stiff[p] += mat(&stiff[p]) - axial_slope * axial[p];
        form.force[p] += vec(&force[p]);
    }
    form.rigid += body.rigid();
    let (g1, g2) = body.moment();
    form.moment0 += body.s;
    for i in 0..3 {
        let row: V5 = g1.row(i).transpose();
        form.moment1[i] += vec(&row);
        form.moment2[i] += mat(&g2[i]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::{Dual64, DualNum};
    use num_traits::{One, Zero};
    type T = Dual64;

    type R3<T> = nalgebra::Matrix3<T>;

    fn rx(a: T) -> R3<T> {
        let (s, c) = (a.sin(), a.cos());
        let (o, z) = (T::one(), T::zero());
        R3::new(o, z, z, z, c, -s, z, s, c)
    }
    fn ry(a: T) -> R3<T> {
        let (s, c) = (a.sin(), a.cos());
        let (o, z) = (T::one(), T::zero());
        R3::new(c, z, s, z, o, z, -s, z, c)
    }
    fn rz(a: T) -> R3<T> {
        let (s, c) = (a.sin(), a.cos());
        let (o, z) = (T::one(), T::zero());
        R3::new(c, -s, z, s, c, z, z, z, o)
    }
    /// Exp([x, y, z]) by Rodrigues' formula.
    fn exp(v: [T; 3]) -> R3<T> {
        let th = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        let k = R3::new(
            T::zero(),
            -v[2],
            v[1],
            v[2],
            T::zero(),
            -v[0],
            -v[1],
            v[0],
            T::zero(),
        );
        let (a, b) = (th.sin() / th, (T::one() - th.cos()) / (th * th));
        R3::identity() + k * a + k * k * b
    }

    /// The exact energy V_L·(ω × Rs + d(Rs)/dt) + ½Ωᵀ(RIRᵀ)Ω of a body with first moment s and inertia I
    /// about the tip point, turning by `rot` (an exact rotation of z), at (z, ż, u_L, u̇_L).
    #[allow(clippy::too_many_arguments)]
    fn exact(
        rot: &dyn Fn([Dual64; 5]) -> R3<Dual64>,
        s: &Vector3<f64>,
        inertia: &Matrix3<f64>,
        ell: f64,
        w: &Vector3<f64>,
        z: &V5,
        zd: &V5,
        (u, ud): (f64, f64),
    ) -> f64 {
        let zz: [Dual64; 5] = std::array::from_fn(|i| Dual64::new(z[i], zd[i]));
        let r = rot(zz);
        let re = r.map(|x| x.re);
        let rd = r.map(|x| x.eps);
        let wr_m = rd * re.transpose();
        let wr = Vector3::new(wr_m[(2, 1)], wr_m[(0, 2)], wr_m[(1, 0)]);
        let rl = Vector3::new(ell + u, z[W_L], z[V_L]);
        let rld = Vector3::new(ud, zd[W_L], zd[V_L]);
        let vl = w.cross(&rl) + rld;
        let sig = re * s;
        let sigd = rd * s;
        let om = w + wr;
        vl.dot(&(w.cross(&sig) + sigd)) + 0.5 * om.dot(&(re * inertia * re.transpose() * om))
    }

    fn zy(z: [Dual64; 5]) -> R3<Dual64> {
        rz(z[SLOPE_W]) * ry(-z[SLOPE_V]) * rx(z[TWIST])
    }
    fn exp_bending(z: [Dual64; 5]) -> R3<Dual64> {
        exp([Dual64::from(0.0), -z[SLOPE_V], z[SLOPE_W]])
    }

    #[test]
    fn the_second_order_energy_is_the_exact_energy_to_third_order() {
        // Reference: the exact rigid-body kinetic energy of the module docs' terms (rotation matrices, their
        // rates by dual numbers), against the truncated canonical form at deflections ε·z: the difference
        // is O(ε³), so halving ε divides it by about 8.
        let (m, c, ell) = (0.7, [0.05, -0.03, 0.04], 1.3);
        let w = Vector3::new(0.8, -1.1, 1.7);
        let z0 = V5::new(0.3, -0.2, 0.5, 0.4, -0.6);
        let zd0 = V5::new(-0.7, 0.4, 0.9, -0.3, 0.8);
        let (u0, ud0) = (-0.4, 0.6);
        for twist in [true, false] {
            let body = TipSpace::new(m, c, 0.0, ell, twist);
            let rot: &dyn Fn([Dual64; 5]) -> R3<Dual64> = if twist { &zy } else { &exp_bending };
            let err = |eps: f64| {
                let mut z = z0 * eps;
                let mut zd = zd0 * eps;
                if !twist {
                    z[TWIST] = 0.0;
                    zd[TWIST] = 0.0;
                }
                let (u, ud) = (u0 * eps * eps, ud0 * eps * eps);
                let e = exact(rot, &body.s, &body.di, ell, &w, &z, &zd, (u, ud));
                (e - body.energy(&w, &z, &zd, u, ud)).abs()
            };
            let (e1, e2) = (err(2e-2), err(1e-2));
            println!(
                "twist {twist}: error {e1:.3e} → {e2:.3e} (ratio {:.2})",
                e1 / e2
            );
            assert!(
                (e1 / e2 - 8.0).abs() < 0.5,
                "twist {twist}: ratio {}",
                e1 / e2
            );
        }
    }

    #[test]
    fn the_axisymmetric_part_turning_with_the_twist_adds_exactly_t_x() {
        // Reference: the exact rotational energy of diag(J_x, J_p, J_p) turning by R_z(W)R_y(−V)R_x(Θ) minus
        // the same body turning by Exp([0, −V, W]) is T_x of the module docs to O(ε³).
        let (jx, jp) = (0.02, 0.035);
        let ia = Matrix3::from_diagonal(&Vector3::new(jx, jp, jp));
        let w = Vector3::new(0.8, -1.1, 1.7);
        let z0 = V5::new(0.0, 0.0, 0.5, 0.4, -0.6);
        let zd0 = V5::new(0.0, 0.0, 0.9, -0.3, 0.8);
        let zero = Vector3::zeros();
        let err = |eps: f64| {
            let (z, zd) = (z0 * eps, zd0 * eps);
            let d = exact(&zy, &zero, &ia, 1.0, &w, &z, &zd, (0.0, 0.0))
                - exact(&exp_bending, &zero, &ia, 1.0, &w, &z, &zd, (0.0, 0.0));
            let (th, thd) = (z[TWIST], zd[TWIST]);
            let (ws, vs, wsd, vsd) = (z[SLOPE_W], z[SLOPE_V], zd[SLOPE_W], zd[SLOPE_V]);
            let tx = jx
                * (thd * (w[0] + w[1] * ws + w[2] * vs)
                    + 0.5 * thd * thd
                    + 0.5 * w[0] * (wsd * vs + ws * vsd));
            let _ = th;
            (d - tx).abs()
        };
        let (e1, e2) = (err(2e-2), err(1e-2));
        assert!((e1 / e2 - 8.0).abs() < 0.5, "ratio {}", e1 / e2);
    }
}
