//! The sections' polar inertia (`docs/model.md` §9): a twisting link's sections carry ρI_p per length
//! about their own axis. The section at x turns by R_z(w')R_y(−v')R_x(θ_t), so its spin about its axis is,
//! to second order,
//!
//! ```text
//! Ω_x = ω·t + θ̇_t + v'ẇ',     t = [1 − ½(w'² + v'²), w', v']   (the deformed axis),
//! ```
//!
//! and T_s = ½ρI_p∫Ω_x² dx = ½ωᵀI_pol ω + ω·h_pol + ½ρI_p ṙᵀ(∫χχᵀ)ṙ with
//!
//! ```text
//! I_pol = ρI_p ⎡ L − qᵀS_w q − pᵀS_v p   w_L        v_L      ⎤      h_pol = ρI_p ⎡ (∫χ)ᵀṙ + q̇ᵀS_wv p ⎤
//!              ⎢ w_L                     qᵀS_w q    qᵀS_wv p ⎥                   ⎢ qᵀC_w ṙ           ⎥
//!              ⎣ v_L                     qᵀS_wv p   pᵀS_v p  ⎦                   ⎣ pᵀC_v ṙ           ⎦
//! ```
//!
//! (S = ∫φ'φ'ᵀ per plane, S_wv = ∫φ'_wφ'_vᵀ, C = ∫φ'χᵀ; w_L = ∫w'). A torsion-free link's sections carry
//! no inertia (Euler-Bernoulli).

use super::{CouplingForm, PAIRS};
use crate::link::FlexibleLink;
use crate::scalar::Scalar;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// The sections' part of the canonical form: the pieces of T_s (module docs) by ω-coefficient.
#[allow(clippy::too_many_arguments)]
pub(crate) fn add_sections(
    form: &mut CouplingForm,
    (nw, nv): (usize, usize),
    polar: f64,
    length: f64,
    slope: [&DMatrix<f64>; 3],
    twist_slope: [&DMatrix<f64>; 2],
    chi_integral: &DVector<f64>,
    chi_chi: &DMatrix<f64>,
    tip_value: [&DVector<f64>; 2],
) {
    let (o_p, o_r) = (nw, nw + nv);
    let nt = chi_integral.len();
    let [s_w, s_v, s_wv] = slope;
    let [c_w, c_v] = twist_slope;
    let stiff = |form: &mut CouplingForm,
                 pair: (usize, usize),
                 r: usize,
                 c: usize,
                 m: &DMatrix<f64>,
                 f: f64| {
        let p = PAIRS.iter().position(|&x| x == pair).unwrap_or(0);
        let mut view = form.stiff[p].view_mut((r, c), (m.nrows(), m.ncols()));
        view += m * f;
    };
    // ½ρI_pLω₁².
    form.rigid[(0, 0)] += polar * length;
    // −½ρI_pω₁²(qᵀS_w q + pᵀS_v p).
    stiff(form, (0, 0), 0, 0, s_w, -polar);
    stiff(form, (0, 0), o_p, o_p, s_v, -polar);
    // ½ρI_p(ω₂w' + ω₃v')².
    stiff(form, (1, 1), 0, 0, s_w, polar);
    stiff(form, (2, 2), o_p, o_p, s_v, polar);
    stiff(form, (1, 2), 0, o_p, s_wv, 0.5 * polar);
    stiff(form, (1, 2), o_p, 0, &s_wv.transpose(), 0.5 * polar);
    // ρI_pω₁(ω₂w_L + ω₃v_L): k₁₂, k₁₃ carry half of it (weight 2 off the diagonal).
    for i in 0..nw {
        form.force[3][i] += 0.5 * polar * tip_value[0][i];
    }
    for i in 0..nv {
        form.force[4][o_p + i] += 0.5 * polar * tip_value[1][i];
    }
    // ρI_pω₁(∫χ)ᵀṙ.
    for k in 0..nt {
        form.rate[0][o_r + k] += polar * chi_integral[k];
    }
    // ρI_pω₁ q̇ᵀS_wv p, ρI_p ṙᵀ(ω₂C_wᵀq + ω₃C_vᵀp).
    {
        let mut v = form.gyro[0].view_mut((0, o_p), (nw, nv));
        v += s_wv * polar;
    }
    {
        let mut v = form.gyro[1].view_mut((o_r, 0), (nt, nw));
        v += c_w.transpose() * polar;
    }
    {
        let mut v = form.gyro[2].view_mut((o_r, o_p), (nt, nv));
        v += c_v.transpose() * polar;
    }
    // ½ρI_p ṙᵀ(∫χχᵀ)ṙ.
    let mut v = form.mass.view_mut((o_r, o_r), (nt, nt));
    v += chi_chi * polar;
}

/// The sections' polar inertia I_pol about the link frame's origin (kg·m²), their relative angular
/// momentum h_pol (kg·m²/s) and both rates, of a twisting link (module docs; zero for a torsion-free link):
/// the terms the twist adds to the beam body's inertia I_O and relative momentum h_rel
/// (`docs/model.md` §6.6, §9). The sections' spin kinetic energy is ½ωᵀI_polω + ω·h_pol +
/// ½ρI_p ṙᵀ(∫χχᵀ)ṙ.
#[derive(Debug, Clone, PartialEq)]
pub struct PolarMomentum<S> {
    /// I_pol (kg·m²).
    pub inertia: Matrix3<S>,
    /// dI_pol/dt (kg·m²/s).
    pub inertia_rate: Matrix3<S>,
    /// h_pol (kg·m²/s).
    pub relative: Vector3<S>,
    /// dh_pol/dt (kg·m²/s²).
    pub relative_rate: Vector3<S>,
}

/// xᵀ M y for a constant M (only the leading x.len() × y.len() block is used).
fn bilinear<S: Scalar>(x: &[S], m: &DMatrix<f64>, y: &[S]) -> S {
    let mut acc = S::zero();
    for (i, xi) in x.iter().enumerate() {
        acc += row_product(m, i, y) * xi;
    }
    acc
}

/// (M y)ᵢ for a constant M (only the leading y.len() columns are used).
#[inline]
fn row_product<S: Scalar>(m: &DMatrix<f64>, i: usize, y: &[S]) -> S {
    let mut row = S::zero();
    for (j, yj) in y.iter().enumerate() {
        row.add_scaled(yj, m[(i, j)]);
    }
    row
}

/// The sections' polar inertia, relative momentum and their rates ([`PolarMomentum`]) at the modal
/// coordinates `qp` = [q; p; r], rates `qpd` and accelerations `qpdd` (each of length n_w + n_v + n_t).
/// Each row product of S_w, S_v, S_wv, C_w and C_v by a vector is formed once and enters every
/// bilinear form that shares it (module docs). Performs no heap allocation.
pub fn polar_momentum<S: Scalar>(
    link: &FlexibleLink,
    qp: &[S],
    qpd: &[S],
    qpdd: &[S],
) -> PolarMomentum<S> {
    let (nw, nv, nt) = (link.modes_w(), link.modes_v(), link.modes_t());
    let n = nw + nv + nt;
    for (what, len) in [("qp", qp.len()), ("qpd", qpd.len()), ("qpdd", qpdd.len())] {
        assert_eq!(
            len, n,
            "`{what}` has length {len}, the link has n_w + n_v + n_t = {n}"
        );
    }
    let zero = PolarMomentum {
        inertia: Matrix3::zeros(),
        inertia_rate: Matrix3::zeros(),
        relative: Vector3::zeros(),
        relative_rate: Vector3::zeros(),
    };
    let Some(t) = link.twist_constants() else {
        return zero;
    };
    let jp = t.polar_inertia;
    let (q, p, _) = split3(qp, nw, nv);
    let (qd, pd, rd) = split3(qpd, nw, nv);
    let (qdd, _, rdd) = split3(qpdd, nw, nv);
    let k = link.constants();
    let (s_w, s_v) = (
        &link.integrals(crate::Plane::W).slope,
        &link.integrals(crate::Plane::V).slope,
    );
    let z = S::zero;
    // The bilinear forms xᵀMy, summed over the rows of M in order: qᵀS_w q, qᵀS_w q̇; qᵀS_wv p,
    // q̇ᵀS_wv p, q̈ᵀS_wv p, qᵀS_wv ṗ, q̇ᵀS_wv ṗ; qᵀC_w ṙ, q̇ᵀC_w ṙ, qᵀC_w r̈.
    let (mut sww, mut sww_d) = (z(), z());
    let (mut swv, mut qd_swv_p, mut qdd_swv_p, mut q_swv_pd, mut qd_swv_pd) =
        (z(), z(), z(), z(), z());
    let (mut q_cw_rd, mut qd_cw_rd, mut q_cw_rdd) = (z(), z(), z());
    for i in 0..nw {
        let (w_q, w_qd) = (row_product(s_w, i, q), row_product(s_w, i, qd));
        let (wv_p, wv_pd) = (
            row_product(&t.slope_wv, i, p),
            row_product(&t.slope_wv, i, pd),
        );
        let (cw_rd, cw_rdd) = (
            row_product(&t.slope_w, i, rd),
            row_product(&t.slope_w, i, rdd),
        );
        sww.add_product(&w_q, &q[i]);
        sww_d.add_product(&w_qd, &q[i]);
        swv.add_product(&wv_p, &q[i]);
        qd_swv_p.add_product(&wv_p, &qd[i]);
        qdd_swv_p.add_product(&wv_p, &qdd[i]);
        q_swv_pd.add_product(&wv_pd, &q[i]);
        qd_swv_pd.add_product(&wv_pd, &qd[i]);
        q_cw_rd.add_product(&cw_rd, &q[i]);
        qd_cw_rd.add_product(&cw_rd, &qd[i]);
        q_cw_rdd.add_product(&cw_rdd, &q[i]);
    }
    // pᵀS_v p, pᵀS_v ṗ; pᵀC_v ṙ, ṗᵀC_v ṙ, pᵀC_v r̈.
    let (mut svv, mut svv_d) = (z(), z());
    let (mut p_cv_rd, mut pd_cv_rd, mut p_cv_rdd) = (z(), z(), z());
    for i in 0..nv {
        let (v_p, v_pd) = (row_product(s_v, i, p), row_product(s_v, i, pd));
        let (cv_rd, cv_rdd) = (
            row_product(&t.slope_v, i, rd),
            row_product(&t.slope_v, i, rdd),
        );
        svv.add_product(&v_p, &p[i]);
        svv_d.add_product(&v_pd, &p[i]);
        p_cv_rd.add_product(&cv_rd, &p[i]);
        pd_cv_rd.add_product(&cv_rd, &pd[i]);
        p_cv_rdd.add_product(&cv_rdd, &p[i]);
    }
    let (sww_d, svv_d) = (sww_d * 2.0, svv_d * 2.0);
    let dot = |a: &[f64], x: &[S]| crate::kernels::dot_const(a, x);
    let (phi_w, phi_v) = (k.w.tip_value.as_slice(), k.v.tip_value.as_slice());
    let sym = |d: [S; 3], o: [S; 3]| symmetric(jp, d, o);
    let inertia = sym(
        [-(sww.clone() + &svv) + link.params().length, sww, svv],
        [dot(phi_w, q), dot(phi_v, p), swv],
    );
    let inertia_rate = sym(
        [-(sww_d.clone() + &svv_d), sww_d, svv_d],
        [dot(phi_w, qd), dot(phi_v, pd), qd_swv_p.clone() + &q_swv_pd],
    );
    let m_chi = t.integral.as_slice();
    let relative = Vector3::new(dot(m_chi, rd) + &qd_swv_p, q_cw_rd, p_cv_rd).map(|x| x * jp);
    let relative_rate = Vector3::new(
        dot(m_chi, rdd) + qdd_swv_p + qd_swv_pd,
        qd_cw_rd + q_cw_rdd,
        pd_cv_rd + p_cv_rdd,
    )
    .map(|x| x * jp);
    PolarMomentum {
        inertia,
        inertia_rate,
        relative,
        relative_rate,
    }
}

/// The sections' polar inertia I_pol (kg·m²) alone, at the modal coordinates `qp` = [q; p; r]: the
/// position-level part of [`polar_momentum`], what a mass matrix needs. Zero for a torsion-free link.
/// Performs no heap allocation.
pub fn polar_inertia<S: Scalar>(link: &FlexibleLink, qp: &[S]) -> Matrix3<S> {
    let Some(t) = link.twist_constants() else {
        return Matrix3::zeros();
    };
    let (nw, nv) = (link.modes_w(), link.modes_v());
    let (q, p, _) = split3(qp, nw, nv);
    let k = link.constants();
    let (s_w, s_v) = (
        &link.integrals(crate::Plane::W).slope,
        &link.integrals(crate::Plane::V).slope,
    );
    let (sww, svv, swv) = (
        bilinear(q, s_w, q),
        bilinear(p, s_v, p),
        bilinear(q, &t.slope_wv, p),
    );
    let w_l = crate::kernels::dot_const(k.w.tip_value.as_slice(), q);
    let v_l = crate::kernels::dot_const(k.v.tip_value.as_slice(), p);
    let jp = t.polar_inertia;
    let xx = -(sww.clone() + &svv) + link.params().length;
    symmetric(jp, [xx, sww, svv], [w_l, v_l, swv])
}

/// c times the symmetric 3 × 3 matrix of diagonal `d` and off-diagonal `o` = [xy, xz, yz]: each distinct
/// entry scaled once.
fn symmetric<S: Scalar>(c: f64, d: [S; 3], o: [S; 3]) -> Matrix3<S> {
    let [a, b, cc] = d;
    let [xy, xz, yz] = o;
    let (xy, xz, yz) = (xy * c, xz * c, yz * c);
    Matrix3::new(
        a * c,
        xy.clone(),
        xz.clone(),
        xy,
        b * c,
        yz.clone(),
        xz,
        yz,
        cc * c,
    )
}

/// Column `j` of ∂h_pol/∂η̇ (kg·m², kg·m per m of a bending coordinate) at the modal coordinates `qp` =
/// [q; p; r]: the sections' relative angular momentum is linear in the rates, h_pol = Σ_j (∂h_pol/∂η̇_j)η̇_j,
/// and this column is what a unit rate of coordinate j adds to the beam body's angular momentum (its
/// block H of the body's inertia, `docs/model.md` §9.2). From h_pol = ρI_p[(∫χ)ᵀṙ + q̇ᵀS_wv p, qᵀC_w ṙ,
/// pᵀC_v ṙ]: a w column is [ρI_p(S_wv p)_j, 0, 0], a v column zero, a twist column ρI_p[∫χ_k,
/// (C_wᵀq)_k, (C_vᵀp)_k]. Zero for a torsion-free link. Performs no heap allocation.
pub fn polar_rate_column<S: Scalar>(link: &FlexibleLink, qp: &[S], j: usize) -> Vector3<S> {
    let Some(t) = link.twist_constants() else {
        return Vector3::zeros();
    };
    let (nw, nv) = (link.modes_w(), link.modes_v());
    let (q, p, _) = split3(qp, nw, nv);
    let jp = t.polar_inertia;
    let column = |m: &DMatrix<f64>, x: &[S], c: usize| {
        let mut acc = S::zero();
        for (i, xi) in x.iter().enumerate() {
            acc.add_scaled(xi, m[(i, c)]);
        }
        acc * jp
    };
    if j < nw {
        let mut acc = S::zero();
        for (i, pi) in p.iter().enumerate() {
            acc.add_scaled(pi, t.slope_wv[(j, i)]);
        }
        Vector3::new(acc * jp, S::zero(), S::zero())
    } else if j < nw + nv {
        Vector3::zeros()
    } else {
        let k = j - nw - nv;
        Vector3::new(
            S::from(jp * t.integral[k]),
            column(&t.slope_w, q, k),
            column(&t.slope_v, p, k),
        )
    }
}

/// [q; p; r] split by plane.
fn split3<S>(x: &[S], nw: usize, nv: usize) -> (&[S], &[S], &[S]) {
    (&x[..nw], &x[nw..nw + nv], &x[nw + nv..])
}

#[cfg(test)]
mod tests {
    use crate::params::{LinkParams, Section};
    use crate::quadrature::CompositeRule;
    use crate::{FlexibleLink, Plane};
    use nalgebra::{DVector, Vector3};

    #[test]
    fn the_second_order_form_is_the_sections_exact_spin_energy_to_third_order() {
        // Reference: the exact spin energy ½ρI_p∫Ω_x² dx of sections turning by R_z(α)R_y(β)R_x(θ_t),
        // α = w', β = −v': Ω_x = ω·t + θ̇_t − α̇ sin β with t = [cos α cos β, sin α cos β, −sin β] (no
        // payload, so the coupling form holds the sections alone), by 40-panel Gauss quadrature, against
        // the canonical form at deflections ε·η: the difference is of third order or higher (halving ε
        // divides it by 8 to 16; a wrong second-order term would leave a factor 4).
        let link = FlexibleLink::new(
            LinkParams::new(0.9, 7e10, 2700.0, Section::rectangle(0.01, 0.02))
                .with_modes(2, 3)
                .with_torsion(2, 2.6e10),
        )
        .unwrap();
        let form = link.coupling().unwrap();
        let polar = link.twist_constants().unwrap().polar_inertia;
        let (bw, bv, bt) = (link.basis(Plane::W), link.basis(Plane::V), link.basis_t());
        let w = Vector3::new(1.3, -0.7, 0.9);
        let eta0 = DVector::from_vec(vec![0.4, -0.3, 0.2, 0.5, -0.1, 0.6, -0.4]);
        let etad0 = DVector::from_vec(vec![-0.5, 0.7, 0.3, -0.2, 0.4, 0.8, 0.5]);
        let rule = CompositeRule::new(0.0, 0.9, 40, 24);
        let exact = |eta: &DVector<f64>, etad: &DVector<f64>| {
            let field = |x: f64, v: &DVector<f64>| {
                let a: f64 = (0..2).map(|i| bw.eval(i, x, 1) * v[i]).sum();
                let b: f64 = -(0..3).map(|i| bv.eval(i, x, 1) * v[2 + i]).sum::<f64>();
                let t: f64 = (0..2).map(|k| bt.eval(k, x, 0) * v[5 + k]).sum();
                (a, b, t)
            };
            0.5 * polar
                * rule.integrate(|x| {
                    let (al, be, _) = field(x, eta);
                    let (ald, _, thd) = field(x, etad);
                    let t = Vector3::new(al.cos() * be.cos(), al.sin() * be.cos(), -be.sin());
                    (w.dot(&t) + thd - ald * be.sin()).powi(2)
                })
        };
        let err = |eps: f64| {
            let (e, ed) = (&eta0 * eps, &etad0 * eps);
            (exact(&e, &ed) - form.energy(&w, &e, &ed)).abs()
        };
        let (e1, e2) = (err(2e-2), err(1e-2));
        let scale = form.energy(&w, &(&eta0 * 1e-2), &(&etad0 * 1e-2));
        println!(
            "sections: {e1:.3e} → {e2:.3e} (energy {scale:.3e}), ratio {:.2}",
            e1 / e2
        );
        assert!(e1 / e2 > 7.5 && e1 / e2 < 17.0, "ratio {}", e1 / e2);
    }
}
