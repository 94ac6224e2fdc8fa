//! Physical outputs of a link state: tip deflection and slope, end-point angle, strain.
//!
//! Deflections are in the undeformed link frame (3): w along y₃, v along z₃ (m). Performs no heap
//! allocation.

use crate::hub::HubLink;
use crate::kernels::dot_const;
use crate::link::{FlexibleLink, Plane};
use crate::scalar::Scalar;

/// Deflections of one link state (modal coordinates q, p).
fn split<'a, S>(link: &FlexibleLink, x: &'a [S]) -> (&'a [S], &'a [S]) {
    let nw = link.modes_w();
    (&x[..nw], &x[nw..nw + link.modes_v()])
}

/// Tip deflection [w(L), v(L)] = [φ(L)ᵀq, φ(L)ᵀp] (m) of a link with modal coordinates `qp` = [q; p].
pub fn tip_deflection<S: Scalar>(link: &FlexibleLink, qp: &[S]) -> [S; 2] {
    let (q, p) = split(link, qp);
    let k = link.constants();
    [
        dot_const(k.w.tip_value.as_slice(), q),
        dot_const(k.v.tip_value.as_slice(), p),
    ]
}

/// Tip slope [w'(L), v'(L)] = [φ'(L)ᵀq, φ'(L)ᵀp] (rad); the tip section rotates by ψ = [0, −v'(L), w'(L)].
pub fn tip_slope<S: Scalar>(link: &FlexibleLink, qp: &[S]) -> [S; 2] {
    let (q, p) = split(link, qp);
    let k = link.constants();
    [
        dot_const(k.w.tip_slope.as_slice(), q),
        dot_const(k.v.tip_slope.as_slice(), p),
    ]
}

/// Axial tip displacement by foreshortening, u(L) = −½(qᵀS_w q + pᵀS_v p) (m).
pub fn tip_foreshortening<S: Scalar>(link: &FlexibleLink, qp: &[S]) -> S {
    let (q, p) = split(link, qp);
    let k = link.constants();
    let quad = |v: &[S], s: &nalgebra::DMatrix<f64>| {
        let mut acc = S::zero();
        for i in 0..v.len() {
            for j in 0..v.len() {
                acc += v[i].clone() * &v[j] * s[(i, j)];
            }
        }
        acc
    };
    -(quad(q, &k.w.slope) + quad(p, &k.v.slope)) * 0.5
}

/// Tip twist θ_t(L) = χ(L)ᵀr (rad) of a link with modal coordinates `qp` = [q; p; r] (zero for a
/// torsion-free link).
pub fn tip_twist<S: Scalar>(link: &FlexibleLink, qp: &[S]) -> S {
    let o = link.modes_w() + link.modes_v();
    match link.twist_constants() {
        Some(t) => dot_const(t.tip_value.as_slice(), &qp[o..o + link.modes_t()]),
        None => S::zero(),
    }
}

/// Twist θ_t(x) = Σ_k χ_k(x) r_k (rad) at station `x` (m from the clamp): the rotation about the deformed
/// axis that a body mounted there gains (`docs/model.md` §9).
pub fn twist<S: Scalar>(link: &FlexibleLink, qp: &[S], x: f64) -> S {
    let o = link.modes_w() + link.modes_v();
    let b = link.basis_t();
    let mut acc = S::zero();
    for (k, rk) in qp[o..o + link.modes_t()].iter().enumerate() {
        acc.add_scaled(rk, b.eval(k, x, 0));
    }
    acc
}

/// Bending strain ε = −y w''(x) − z v''(x) at station `x` (m from the clamp) and fibre (y, z) (m) of the
/// section, positive in tension. For a rectangular section the faces are at y = ±t_y/2, z = ±t_z/2.
pub fn strain<S: Scalar>(link: &FlexibleLink, qp: &[S], x: f64, y: f64, z: f64) -> S {
    let (q, p) = split(link, qp);
    let (bw, bv) = (link.basis(Plane::W), link.basis(Plane::V));
    let mut acc = S::zero();
    for (j, qj) in q.iter().enumerate() {
        acc += qj.clone() * (-y * bw.eval(j, x, 2));
    }
    for (j, pj) in p.iter().enumerate() {
        acc += pj.clone() * (-z * bv.eval(j, x, 2));
    }
    acc
}

/// End-point angle θ_e = θ_b + b w'(L) − a v'(L) (rad): the hub angle plus the tip slope in the plane of
/// rotation. At ζ_L = 0 this is the paper's eq. (26), θ_e = θ_b + Σφ'_j(L)q_j. `x` = [θ_b, q, p].
pub fn end_point_angle<S: Scalar>(model: &HubLink, x: &[S]) -> S {
    model.check_len("x", x.len());
    let [ws, vs] = tip_slope(model.link(), &x[1..]);
    let [_, a, b] = model.axis();
    x[0].clone() + ws * b - vs * a
}
