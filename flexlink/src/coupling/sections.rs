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
use crate::base_motion::ModalWorkspace;
use crate::constants::TwistConstants;
use crate::kernels::{ColumnStack, dot_const};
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
        let mut row = S::zero();
        for (j, yj) in y.iter().enumerate() {
            row.add_scaled(yj, m[(i, j)]);
        }
        acc += row * xi;
    }
    acc
}

/// The products of the sections' slope integrals S_w, S_v, S_wv, C_w and C_v (module docs) by the modal
/// coordinates and rates: every product that the sections' modal rows ([`add_section_rows`]) or their
/// polar momentum ([`polar_momentum`]) take, each formed once per state, stacked by the vector they
/// multiply (the rows of each stack follow the rows [q; p; r] they enter). Sized from the link (empty for
/// a torsion-free one); filled by [`modal_bias_forces`](crate::modal_bias_forces).
#[derive(Debug, Clone)]
pub(crate) struct SectionProducts<S> {
    /// [S_w q; S_wvᵀq; C_wᵀq] (n_w + n_v + n_t).
    by_q: Vec<S>,
    /// [S_w q̇; S_wvᵀq̇; C_wᵀq̇], formed with `by_q` in one sweep (S_w q̇ unused).
    by_qd: Vec<S>,
    /// [S_wv p; S_v p; C_vᵀp] (n_w + n_v + n_t).
    by_p: Vec<S>,
    /// [S_wv ṗ; S_v ṗ; C_vᵀṗ], formed with `by_p` in one sweep (S_v ṗ unused).
    by_pd: Vec<S>,
    /// [C_w ṙ; C_v ṙ] (n_w + n_v).
    by_rd: Vec<S>,
}

impl<S: Scalar> SectionProducts<S> {
    /// The products' storage for `link`.
    pub(crate) fn new(link: &FlexibleLink) -> Self {
        let (nw, nv, nt) = match link.twist_constants() {
            Some(_) => (link.modes_w(), link.modes_v(), link.modes_t()),
            None => (0, 0, 0),
        };
        let z = |n: usize| vec![S::zero(); n];
        Self {
            by_q: z(nw + nv + nt),
            by_qd: z(nw + nv + nt),
            by_p: z(nw + nv + nt),
            by_pd: z(nw + nv + nt),
            by_rd: z(nw + nv),
        }
    }
}

/// The stacks of [`SectionProducts`] as constant matrices ([`ColumnStack`]): built once per twisting
/// link.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SectionMatrices {
    /// [S_w; S_wvᵀ; C_wᵀ], for q and q̇.
    by_q: ColumnStack,
    /// [S_wv; S_v; C_vᵀ], for p and ṗ.
    by_p: ColumnStack,
    /// [C_w; C_v], for ṙ.
    by_rd: ColumnStack,
}

impl SectionMatrices {
    /// The stacks of the planes' slope integrals `s_w`, `s_v` and of the twist constants `t`.
    pub(crate) fn new(s_w: &DMatrix<f64>, s_v: &DMatrix<f64>, t: &TwistConstants) -> Self {
        let (vw, cw_t, cv_t) = (
            t.slope_wv.transpose(),
            t.slope_w.transpose(),
            t.slope_v.transpose(),
        );
        Self {
            by_q: ColumnStack::new(&[s_w, &vw, &cw_t]),
            by_p: ColumnStack::new(&[&t.slope_wv, s_v, &cv_t]),
            by_rd: ColumnStack::new(&[&t.slope_w, &t.slope_v]),
        }
    }
}

/// Forms the [`SectionProducts`] at the modal coordinates `qp` = [q; p; r] and rates `qpd` of a twisting
/// link from its [`SectionMatrices`] `m`. Performs no heap allocation.
pub(crate) fn form_section_products<S: Scalar>(
    link: &FlexibleLink,
    m: &SectionMatrices,
    qp: &[S],
    qpd: &[S],
    x: &mut SectionProducts<S>,
) {
    let (nw, nv) = (link.modes_w(), link.modes_v());
    let (q, p, _) = split3(qp, nw, nv);
    let (qd, pd, rd) = split3(qpd, nw, nv);
    m.by_q.mul2_into(q, qd, &mut x.by_q, &mut x.by_qd);
    m.by_p.mul2_into(p, pd, &mut x.by_p, &mut x.by_pd);
    m.by_rd.mul_into(rd, &mut x.by_rd);
}

/// out += the sections' Lagrange terms on the modal rows [q; p; r] under the base's angular velocity ω
/// and acceleration ω̇, from the [`SectionProducts`] of the state (J = ρI_p):
///
/// ```text
/// h_w += J[(ω₁² − ω₂²)S_w q + (ω̇₁ − ω₂ω₃)S_wv p + ω₁S_wv ṗ − ω₂C_w ṙ − ω₁ω₂φ_w(L)]
/// h_v += J[(ω₁² − ω₃²)S_v p − ω₂ω₃S_wvᵀq − ω₁S_wvᵀq̇ − ω₃C_v ṙ − ω₁ω₃φ_v(L)]
/// h_t += J[ω̇₁∫χ + ω̇₂C_wᵀq + ω̇₃C_vᵀp + ω₂C_wᵀq̇ + ω₃C_vᵀṗ]
/// ```
///
/// the canonical form's terms (parent module) of the sections' part [`add_sections`], written out by
/// their ω-coefficients so that each product is formed once. Performs no heap allocation.
pub(crate) fn add_section_rows<S: Scalar>(
    link: &FlexibleLink,
    t: &TwistConstants,
    x: &SectionProducts<S>,
    omega: &Vector3<S>,
    omega_dot: &Vector3<S>,
    out: &mut [S],
) {
    let (nw, nv) = (link.modes_w(), link.modes_v());
    let jp = t.polar_inertia;
    let k = link.constants();
    let [o1, o2, o3] = [&omega[0], &omega[1], &omega[2]];
    let [do1, do2, do3] = [&omega_dot[0], &omega_dot[1], &omega_dot[2]];
    let (jo1, jo2, jo3) = (o1.clone() * jp, o2.clone() * jp, o3.clone() * jp);
    let jo1_o1 = jo1.clone() * o1;
    let jo2_o3 = jo2.clone() * o3;
    let (ow, ov, ot) = {
        let (w, rest) = out.split_at_mut(nw);
        let (v, t) = rest.split_at_mut(nv);
        (w, v, t)
    };
    let (q_w, q_v, q_t) = split3(&x.by_q, nw, nv);
    let (p_w, p_v, p_t) = split3(&x.by_p, nw, nv);
    let (_, qd_v, qd_t) = split3(&x.by_qd, nw, nv);
    let (pd_w, _, pd_t) = split3(&x.by_pd, nw, nv);
    let (rd_w, rd_v) = x.by_rd.split_at(nw);
    // w rows, v rows, twist rows.
    add_terms(
        ow,
        [
            &(jo1_o1.clone() - jo2.clone() * o2),
            &(do1.clone() * jp - &jo2_o3),
            &jo1,
            &-jo2.clone(),
        ],
        [q_w, p_w, pd_w, rd_w],
        (&-(jo1.clone() * o2), &k.w.tip_value),
    );
    add_terms(
        ov,
        [
            &-jo2_o3,
            &(jo1_o1 - jo3.clone() * o3),
            &-jo1.clone(),
            &-jo3.clone(),
        ],
        [q_v, p_v, qd_v, rd_v],
        (&-(jo1 * o3), &k.v.tip_value),
    );
    add_terms(
        ot,
        [&(do2.clone() * jp), &(do3.clone() * jp), &jo2, &jo3],
        [q_t, p_t, qd_t, pd_t],
        (&(do1.clone() * jp), &t.integral),
    );
}

/// out[i] += Σₖ cₖ xₖ[i] + c·v[i], in that order, for the coefficients `c` and the products `x` of one
/// field's rows and its constant vector (c, v).
#[inline]
fn add_terms<S: Scalar>(out: &mut [S], c: [&S; 4], x: [&[S]; 4], (cv, v): (&S, &DVector<f64>)) {
    for (i, o) in out.iter_mut().enumerate() {
        for (ck, xk) in c.iter().zip(&x) {
            o.add_product(ck, &xk[i]);
        }
        o.add_scaled(cv, v[i]);
    }
}

/// The sections' polar inertia, relative momentum and their rates ([`PolarMomentum`]) at the modal
/// coordinates `qp` = [q; p; r], rates `qpd` and accelerations `qpdd` (each of length n_w + n_v + n_t),
/// from the sections' row products that [`modal_bias_forces`](crate::modal_bias_forces) formed in `ws`
/// at the same `qp` and `qpd`: the Newton-Euler pass of a chain evaluates both at every twisting beam.
/// Zero for a torsion-free link. Performs no heap allocation.
pub fn polar_momentum<S: Scalar>(
    link: &FlexibleLink,
    ws: &ModalWorkspace<S>,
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
    let Some(t) = link.twist_constants() else {
        return PolarMomentum {
            inertia: Matrix3::zeros(),
            inertia_rate: Matrix3::zeros(),
            relative: Vector3::zeros(),
            relative_rate: Vector3::zeros(),
        };
    };
    let jp = t.polar_inertia;
    let (q, p, _) = split3(qp, nw, nv);
    let (qd, pd, rd) = split3(qpd, nw, nv);
    let (qdd, _, rdd) = split3(qpdd, nw, nv);
    let x = &ws.sections;
    let (w_q, _, cw_q) = split3(&x.by_q, nw, nv);
    let (wv_p, v_p, cv_p) = split3(&x.by_p, nw, nv);
    let wv_pd = &x.by_pd[..nw];
    let (cw_rd, cv_rd) = x.by_rd.split_at(nw);
    let k = link.constants();
    let z = S::zero;
    // The bilinear forms, one pass per field: qᵀS_w q, q̇ᵀS_w q, qᵀS_wv p, q̇ᵀS_wv p, q̈ᵀS_wv p, qᵀS_wv ṗ,
    // q̇ᵀS_wv ṗ, qᵀC_w ṙ, q̇ᵀC_w ṙ, w_L and its rate; pᵀS_v p, ṗᵀS_v p, pᵀC_v ṙ, ṗᵀC_v ṙ, v_L and its
    // rate; r̈ᵀC_wᵀq, r̈ᵀC_vᵀp, (∫χ)ᵀṙ, (∫χ)ᵀr̈.
    let (mut sww, mut sww_d, mut swv, mut qd_swv_p, mut qdd_swv_p) = (z(), z(), z(), z(), z());
    let (mut q_swv_pd, mut qd_swv_pd, mut q_cw_rd, mut qd_cw_rd) = (z(), z(), z(), z());
    let (mut w_l, mut w_ld) = (z(), z());
    let phi_w = k.w.tip_value.as_slice();
    for i in 0..nw {
        let (qi, qdi) = (&q[i], &qd[i]);
        sww.add_product(qi, &w_q[i]);
        sww_d.add_product(qdi, &w_q[i]);
        swv.add_product(qi, &wv_p[i]);
        qd_swv_p.add_product(qdi, &wv_p[i]);
        qdd_swv_p.add_product(&qdd[i], &wv_p[i]);
        q_swv_pd.add_product(qi, &wv_pd[i]);
        qd_swv_pd.add_product(qdi, &wv_pd[i]);
        q_cw_rd.add_product(qi, &cw_rd[i]);
        qd_cw_rd.add_product(qdi, &cw_rd[i]);
        w_l.add_scaled(qi, phi_w[i]);
        w_ld.add_scaled(qdi, phi_w[i]);
    }
    let (mut svv, mut svv_d, mut p_cv_rd, mut pd_cv_rd) = (z(), z(), z(), z());
    let (mut v_l, mut v_ld) = (z(), z());
    let phi_v = k.v.tip_value.as_slice();
    for i in 0..nv {
        let (pi, pdi) = (&p[i], &pd[i]);
        svv.add_product(pi, &v_p[i]);
        svv_d.add_product(pdi, &v_p[i]);
        p_cv_rd.add_product(pi, &cv_rd[i]);
        pd_cv_rd.add_product(pdi, &cv_rd[i]);
        v_l.add_scaled(pi, phi_v[i]);
        v_ld.add_scaled(pdi, phi_v[i]);
    }
    let (mut q_cw_rdd, mut p_cv_rdd, mut chi_rd, mut chi_rdd) = (z(), z(), z(), z());
    let chi = t.integral.as_slice();
    for i in 0..nt {
        q_cw_rdd.add_product(&rdd[i], &cw_q[i]);
        p_cv_rdd.add_product(&rdd[i], &cv_p[i]);
        chi_rd.add_scaled(&rd[i], chi[i]);
        chi_rdd.add_scaled(&rdd[i], chi[i]);
    }
    let (sww_d, svv_d) = (sww_d * 2.0, svv_d * 2.0);
    let sym = |d: [S; 3], o: [S; 3]| symmetric(jp, d, o);
    let inertia = sym(
        [-(sww.clone() + &svv) + link.params().length, sww, svv],
        [w_l, v_l, swv],
    );
    let inertia_rate = sym(
        [-(sww_d.clone() + &svv_d), sww_d, svv_d],
        [w_ld, v_ld, qd_swv_p.clone() + &q_swv_pd],
    );
    let relative = Vector3::new(chi_rd + &qd_swv_p, q_cw_rd, p_cv_rd).map(|x| x * jp);
    let relative_rate = Vector3::new(
        chi_rdd + qdd_swv_p + qd_swv_pd,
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
    let w_l = dot_const(k.w.tip_value.as_slice(), q);
    let v_l = dot_const(k.v.tip_value.as_slice(), p);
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
#[inline]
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
    use super::{CouplingForm, add_section_rows, add_sections, form_section_products};
    use crate::params::{LinkParams, Section};
    use crate::quadrature::CompositeRule;
    use crate::{BaseMotion, FlexibleLink, ModalWorkspace, Plane, TipLoad};
    use nalgebra::{DVector, Matrix3, Vector3};

    /// A flat twisting strip with (n_w, n_v, n_t) shapes and no payload.
    fn strip(modes: (usize, usize, usize)) -> FlexibleLink {
        FlexibleLink::new(
            LinkParams::new(0.9, 7e10, 2700.0, Section::rectangle(0.01, 0.02))
                .with_modes(modes.0, modes.1)
                .with_torsion(modes.2, 2.6e10),
        )
        .unwrap()
    }

    /// A state of `n` entries of both signs, scaled by `s`.
    fn draw(n: usize, seed: f64, s: f64) -> DVector<f64> {
        DVector::from_fn(n, |i, _| s * ((seed + 1.7 * i as f64).sin() + 0.3))
    }

    #[test]
    fn the_section_rows_are_the_canonical_forms_lagrange_terms() {
        // Reference: the canonical form of the sections alone (`add_sections`), whose generic rows
        // [B(ω) − B(ω)ᵀ]η̇ + [B(ω̇) − K(ω)]η + b(ω̇) − k(ω) run over every entry of its matrices; the
        // written-out rows must equal them to round-off at general ω, ω̇, η, η̇.
        for modes in [
            (2, 2, 1),
            (3, 2, 2),
            (1, 3, 3),
            (4, 4, 2),
            (2, 0, 1),
            (0, 3, 2),
        ] {
            let link = strip(modes);
            let (nw, nv, nt) = modes;
            let n = nw + nv + nt;
            let (t, matrices) = link.sections().unwrap();
            let k = link.constants();
            let mut form = CouplingForm::zeros(n);
            add_sections(
                &mut form,
                (nw, nv),
                t.polar_inertia,
                link.params().length,
                [
                    &link.integrals(Plane::W).slope,
                    &link.integrals(Plane::V).slope,
                    &t.slope_wv,
                ],
                [&t.slope_w, &t.slope_v],
                &t.integral,
                &link.twist_integrals().unwrap().chi_chi,
                [&k.w.tip_value, &k.v.tip_value],
            );
            let form = form.finish();
            let mut x = super::SectionProducts::new(&link);
            for draw_no in 0..4 {
                let seed = draw_no as f64;
                let (eta, etad) = (draw(n, seed, 0.01), draw(n, seed + 0.5, 0.3));
                let w = Vector3::new(1.3 - seed, -0.7, 0.9 + 0.2 * seed);
                let wd = Vector3::new(-0.4, 2.1, 0.6 - seed);
                let mut want = vec![0.0; n];
                form.add_rows(
                    &w,
                    &wd,
                    &Vector3::zeros(),
                    eta.as_slice(),
                    etad.as_slice(),
                    &mut want,
                );
                let mut got = vec![0.0; n];
                form_section_products(&link, matrices, eta.as_slice(), etad.as_slice(), &mut x);
                add_section_rows(&link, t, &x, &w, &wd, &mut got);
                let scale = want.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                for i in 0..n {
                    assert!(
                        (got[i] - want[i]).abs() <= 1e-14 * scale,
                        "{modes:?} row {i}: {} against {}",
                        got[i],
                        want[i]
                    );
                }
            }
        }
    }

    #[test]
    fn the_polar_momentum_is_its_bilinear_forms_and_their_rates() {
        // Reference: I_pol and h_pol of the module docs by dense products, and their rates by the
        // five-point difference along η(τ) = η + τη̇ + ½τ²η̈, η̇(τ) = η̇ + τη̈: I_pol(τ) and h_pol(τ) are
        // polynomials of degree 4 and 3 in τ, for which that stencil is exact, so what is left is
        // round-off.
        let link = strip((3, 2, 2));
        let (nw, nv) = (3, 2);
        let n = 7;
        let t = link.twist_constants().unwrap();
        let jp = t.polar_inertia;
        let (s_w, s_v) = (
            &link.integrals(Plane::W).slope,
            &link.integrals(Plane::V).slope,
        );
        let k = link.constants();
        let dense = |eta: &DVector<f64>, etad: &DVector<f64>| {
            let (q, p, r) = (eta.rows(0, nw), eta.rows(nw, nv), eta.rows(nw + nv, 2));
            let (qd, rd) = (etad.rows(0, nw), etad.rows(nw + nv, 2));
            let (sww, svv) = ((q.transpose() * s_w * q)[0], (p.transpose() * s_v * p)[0]);
            let swv = (q.transpose() * &t.slope_wv * p)[0];
            let (w_l, v_l) = (k.w.tip_value.dot(&q), k.v.tip_value.dot(&p));
            let inertia = Matrix3::new(
                link.params().length - sww - svv,
                w_l,
                v_l,
                w_l,
                sww,
                swv,
                v_l,
                swv,
                svv,
            ) * jp;
            let relative = Vector3::new(
                t.integral.dot(&rd) + (qd.transpose() * &t.slope_wv * p)[0],
                (q.transpose() * &t.slope_w * rd)[0],
                (p.transpose() * &t.slope_v * rd)[0],
            ) * jp;
            let _ = r;
            (inertia, relative)
        };
        let (eta, etad, etadd) = (draw(n, 0.3, 0.02), draw(n, 1.1, 0.4), draw(n, 2.3, 3.0));
        let mut ws = ModalWorkspace::new(&link);
        let base = BaseMotion {
            angular_velocity: Vector3::new(0.4, -1.2, 0.8),
            angular_acceleration: Vector3::new(1.0, 0.5, -2.0),
            gravity: Vector3::new(0.0, 0.0, -9.81),
        };
        let (e, ed, edd) = (eta.as_slice(), etad.as_slice(), etadd.as_slice());
        crate::modal_bias_forces(&link, &mut ws, &base, e, ed, &TipLoad::zero());
        let pm = super::polar_momentum(&link, &ws, e, ed, edd);
        let (i0, h0) = dense(&eta, &etad);
        assert!((pm.inertia - i0).amax() <= 1e-15 * i0.amax(), "I_pol");
        assert!((pm.relative - h0).amax() <= 1e-15 * h0.amax(), "h_pol");
        let tau = 1e-2;
        let at = |s: f64| {
            dense(
                &(&eta + &etad * s + &etadd * (0.5 * s * s)),
                &(&etad + &etadd * s),
            )
        };
        let [(i2m, h2m), (im, hm), (ip, hp), (i2p, h2p)] =
            [-2.0, -1.0, 1.0, 2.0].map(|c| at(c * tau));
        let id = (i2m - im * 8.0 + ip * 8.0 - i2p) / (12.0 * tau);
        let hd = (h2m - hm * 8.0 + hp * 8.0 - h2p) / (12.0 * tau);
        assert!(
            (pm.inertia_rate - id).amax() <= 1e-9 * id.amax(),
            "dI_pol/dt: {} against {}",
            pm.inertia_rate,
            id
        );
        assert!(
            (pm.relative_rate - hd).amax() <= 1e-9 * hd.amax(),
            "dh_pol/dt: {} against {}",
            pm.relative_rate,
            hd
        );
    }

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
