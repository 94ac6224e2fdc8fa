//! Derivatives of the forward dynamics by automatic differentiation (num-dual 0.15), checked against
//! central finite differences and across dual-number types.
//!
//! The model code is generic over `flexlink::Scalar`; evaluating it on dual numbers gives exact
//! derivatives (docs/model.md §8.15: "The automatic-differentiation A matrix equals finite
//! differences"). The function differentiated is z = [x, ẋ, T] ↦ ẍ = M(x)⁻¹(Q(x, T) − h(x, ẋ)) with every
//! term of the model switched on: gravity on a tilted axis (θ-dependence), roll misalignment, payload
//! with rotary inertia, modal damping, viscous and smooth Coulomb hub friction and constant tip loads.

use flexlink::{
    FlexibleLink, HubInput, HubLink, HubParams, HubWorkspace, LinkParams, ModalDamping, Scalar,
    forward_dynamics, mass_matrix,
};
use nalgebra::{Const, DVector, SVector, Vector3};
use num_dual::{Derivative, Dual2_64, Dual64, DualDVec64, DualSVec64, HyperDual64};

/// nq = 1 + 3 + 3; z = [x (7), ẋ (7), T (1)].
const NQ: usize = 7;
const NZ: usize = 2 * NQ + 1;

fn model() -> HubLink {
    let d = ModalDamping::Uniform(0.02);
    let link = FlexibleLink::new(
        LinkParams::paper_rig()
            .with_hub_offset(0.05)
            .with_payload(0.1, 2e-4)
            .with_modes(3, 3)
            .with_damping(d.clone(), d),
    )
    .unwrap();
    HubLink::new(
        link,
        HubParams {
            inertia: 0.05,
            viscous_friction: 0.02,
            coulomb_friction: 0.01,
            coulomb_velocity: 0.5,
            roll: 15f64.to_radians(),
            tilt: 0.3,
            gravity: [0.0, 0.0, -9.81],
        },
    )
    .unwrap()
}

/// The point of evaluation: a deflected, moving state and a torque.
fn z0() -> [f64; NZ] {
    [
        0.4, 0.02, -0.003, 0.001, 0.002, -0.0005, 0.0002, // θ, q, p
        1.3, 0.05, 0.1, -0.02, 0.03, 0.05, -0.01, // θ̇, q̇, ṗ
        0.7,   // T
    ]
}

/// Typical magnitudes of the entries of z (rad, m, rad/s, m/s, N·m): they set the finite-difference steps
/// and the scale against which Jacobian entries are compared.
fn typical() -> [f64; NZ] {
    let mut s = [0.0; NZ];
    s[0] = 1.0;
    s[1..NQ].fill(0.01);
    s[NQ] = 1.0;
    s[NQ + 1..2 * NQ].fill(0.1);
    s[2 * NQ] = 1.0;
    s
}

/// ẍ(z), generic over the scalar.
fn accel<S: Scalar>(model: &HubLink, z: &[S]) -> Vec<S> {
    let mut ws = HubWorkspace::<S>::new(model);
    let input = HubInput {
        torque: z[2 * NQ].clone(),
        base_acceleration: Vector3::zeros(),
        tip_force: Vector3::new(S::from(0.8), S::from(-0.3), S::from(0.2)),
        tip_moment: Vector3::new(S::from(0.0), S::from(0.05), S::from(-0.04)),
    };
    forward_dynamics(model, &mut ws, &z[..NQ], &z[NQ..2 * NQ], &input)
        .iter()
        .cloned()
        .collect()
}

fn accel_f64(model: &HubLink, z: &[f64]) -> Vec<f64> {
    accel::<f64>(model, z)
}

/// Jacobian ∂ẍ/∂z (NQ × NZ) by DualSVec64<NZ>: one pass, seeds e_j on z_j.
fn jacobian_svec(model: &HubLink, z: &[f64]) -> (Vec<f64>, [[f64; NZ]; NQ]) {
    let zd: Vec<DualSVec64<NZ>> = (0..NZ)
        .map(|j| {
            let mut e = SVector::<f64, NZ>::zeros();
            e[j] = 1.0;
            DualSVec64::new(z[j], Derivative::some(e))
        })
        .collect();
    let out = accel(model, &zd);
    let mut jac = [[0.0; NZ]; NQ];
    for (i, o) in out.iter().enumerate() {
        let eps = o.eps.unwrap_generic(Const::<NZ>, Const::<1>);
        for j in 0..NZ {
            jac[i][j] = eps[j];
        }
    }
    (out.iter().map(|o| o.re).collect(), jac)
}

/// Central finite differences, h_j = 1e-6·max(|z_j|, typical_j). Also returns, per entry, the round-off
/// floor of the difference, 4ε·max|ẍ_i(z ± h_j e_j)|/(2h_j): a central difference cannot resolve a
/// derivative more finely than the rounding of the two values it subtracts.
fn jacobian_fd(model: &HubLink, z: &[f64]) -> ([[f64; NZ]; NQ], [[f64; NZ]; NQ]) {
    let s = typical();
    let mut jac = [[0.0; NZ]; NQ];
    let mut floor = [[0.0; NZ]; NQ];
    for j in 0..NZ {
        let h = 1e-6 * z[j].abs().max(s[j]);
        let (mut zp, mut zm) = (z.to_vec(), z.to_vec());
        zp[j] += h;
        zm[j] -= h;
        let (fp, fm) = (accel_f64(model, &zp), accel_f64(model, &zm));
        let h2 = zp[j] - zm[j]; // the representable step
        for i in 0..NQ {
            jac[i][j] = (fp[i] - fm[i]) / h2;
            floor[i][j] = ROUNDOFF * fp[i].abs().max(fm[i].abs()) / h2;
        }
    }
    (jac, floor)
}

/// Round-off allowance of one evaluation, in units of |value|: 4 ulps.
const ROUNDOFF: f64 = 4.0 * f64::EPSILON;

/// Relative tolerance of the derivative checks against finite differences.
const FD_TOL: f64 = 1e-6;

/// Compares an exact derivative with a central difference: returns (|Δ| / (FD_TOL·|exact| + floor),
/// |Δ|/|exact|). The first must be ≤ 1: the difference agrees to FD_TOL relative, or to within its own
/// round-off where that is coarser.
fn fd_check(exact: f64, fd: f64, floor: f64) -> (f64, f64) {
    let d = (exact - fd).abs();
    (d / (FD_TOL * exact.abs() + floor), d / exact.abs())
}

/// Entry-wise error of `a` against `b` in scaled variables Ĵ_ij = J_ij·typical_j: |Δ| / max(|Ĵ_ij|,
/// 1e-6·max_k|Ĵ_ik|), for comparisons of two exact derivatives (round-off level agreement expected).
fn jac_err(a: &[[f64; NZ]; NQ], b: &[[f64; NZ]; NQ]) -> f64 {
    let s = typical();
    let mut worst = 0.0f64;
    for i in 0..NQ {
        let row = (0..NZ).fold(0.0f64, |m, j| m.max((b[i][j] * s[j]).abs()));
        for j in 0..NZ {
            let (x, y) = (a[i][j] * s[j], b[i][j] * s[j]);
            worst = worst.max((x - y).abs() / y.abs().max(1e-6 * row));
        }
    }
    worst
}

#[test]
fn dual_jacobian_matches_central_differences() {
    // Reference: central differences, step h = 1e-6 relative to max(|z_j|, typical_j). Expected FD error:
    // truncation (h/s)²·O(1) ≈ 1e-12, and round-off ≈ ε·|ẍ_i|/h_j, which dominates where an entry is small
    // next to its row (e.g. ∂p̈₃/∂q̇: ẍ_i ≈ 760 m/s², h = 1e-7, entry ≈ 6e-3 → ~1e-4 relative at worst).
    // So each entry must agree to FD_TOL = 1e-6 relative or to within 4 ulps of round-off of the
    // difference, whichever is coarser; any error in a derivative would be O(1) relative.
    let model = model();
    let z = z0();
    let (val, jac) = jacobian_svec(&model, &z);
    let f = accel_f64(&model, &z);
    for i in 0..NQ {
        // The real part follows the same arithmetic as f64 up to the last bit of the elementary functions.
        assert!(
            (val[i] - f[i]).abs() <= 4.0 * f64::EPSILON * f[i].abs(),
            "dual real part {} differs from the f64 evaluation {}",
            val[i],
            f[i]
        );
    }
    let (fd, floor) = jacobian_fd(&model, &z);
    let (mut worst_ratio, mut worst_rel, mut worst_rel_resolved) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..NQ {
        for j in 0..NZ {
            let (ratio, rel) = fd_check(jac[i][j], fd[i][j], floor[i][j]);
            assert!(
                ratio <= 1.0,
                "∂ẍ_{i}/∂z_{j}: dual {} vs FD {} (rel. {rel:.2e}, round-off floor {:.2e})",
                jac[i][j],
                fd[i][j],
                floor[i][j] / jac[i][j].abs()
            );
            worst_ratio = worst_ratio.max(ratio);
            worst_rel = worst_rel.max(rel);
            if floor[i][j] <= 0.1 * FD_TOL * jac[i][j].abs() {
                worst_rel_resolved = worst_rel_resolved.max(rel);
            }
        }
    }
    println!(
        "∂ẍ/∂[x, ẋ, T] ({NQ}×{NZ}), DualSVec64 vs central differences: max rel. error {worst_rel:.2e} \
         ({worst_rel_resolved:.2e} over the entries FD resolves to 1e-7), max error/allowance {worst_ratio:.3}"
    );
    // The derivative w.r.t. the torque is M⁻¹e₀, exactly (Q is linear in T).
    let m = mass_matrix(&model, &mut HubWorkspace::new(&model), &z[..NQ]).clone();
    let minv = m.try_inverse().unwrap();
    let col_err = (0..NQ)
        .map(|i| (jac[i][2 * NQ] - minv[(i, 0)]).abs() / minv[(0, 0)].abs())
        .fold(0.0, f64::max);
    println!("∂ẍ/∂T vs M⁻¹e₀: {col_err:.2e}");
    assert!(col_err <= 1e-12, "∂ẍ/∂T ≠ M⁻¹e₀ ({col_err:.2e})");
    // Non-trivial structure: gravity about the tilted axis makes ẍ depend on θ (∂²V/∂θ² is of order
    // g sin ζ_A ∫m(h+x) ≈ 0.85 N·m/rad; it acts mostly through the modal rows, the flexible link passing
    // it to the hub only through its deflection).
    let theta_col = (0..NQ).fold(0.0f64, |m, i| m.max(jac[i][0].abs()));
    assert!(theta_col > 0.1, "∂ẍ/∂θ = {theta_col}");
}

#[test]
fn every_dual_type_gives_the_same_first_derivatives() {
    // Reference: the DualSVec64 Jacobian of `dual_jacobian_matches_central_differences`. The dual types
    // carry the same chain rule through the same operations, so they agree to round-off (1e-13).
    let model = model();
    let z = z0();
    let (_, jac) = jacobian_svec(&model, &z);

    // DualDVec64: the same Jacobian with a run-time number of directions.
    let zd: Vec<DualDVec64> = (0..NZ)
        .map(|j| {
            let mut e = DVector::zeros(NZ);
            e[j] = 1.0;
            DualDVec64::new(z[j], Derivative::some(e))
        })
        .collect();
    let out = accel(&model, &zd);
    let mut jd = [[0.0; NZ]; NQ];
    for (i, o) in out.iter().enumerate() {
        let eps = o.eps.clone().unwrap_generic(nalgebra::Dyn(NZ), Const::<1>);
        for j in 0..NZ {
            jd[i][j] = eps[j];
        }
    }
    let e_dvec = jac_err(&jd, &jac);

    // One direction v: Dual64, Dual2_64 and HyperDual64 (eps1 = eps2 = v) all give J·v.
    let v: Vec<f64> = (0..NZ)
        .map(|j| typical()[j] * (0.3 + 0.1 * j as f64) * if j % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    let jv: Vec<f64> = (0..NQ)
        .map(|i| (0..NZ).map(|j| jac[i][j] * v[j]).sum())
        .collect();
    let jv_scale: Vec<f64> = (0..NQ)
        .map(|i| (0..NZ).map(|j| (jac[i][j] * v[j]).abs()).sum())
        .collect();
    let z1: Vec<Dual64> = (0..NZ).map(|j| Dual64::new(z[j], v[j])).collect();
    let d1: Vec<f64> = accel(&model, &z1).iter().map(|o| o.eps).collect();
    let z2: Vec<Dual2_64> = (0..NZ).map(|j| Dual2_64::new(z[j], v[j], 0.0)).collect();
    let d2: Vec<f64> = accel(&model, &z2).iter().map(|o| o.v1).collect();
    let zh: Vec<HyperDual64> = (0..NZ)
        .map(|j| HyperDual64::new(z[j], v[j], v[j], 0.0))
        .collect();
    let oh = accel(&model, &zh);
    let dh1: Vec<f64> = oh.iter().map(|o| o.eps1).collect();
    let dh2: Vec<f64> = oh.iter().map(|o| o.eps2).collect();
    let dir_err = |d: &[f64]| {
        (0..NQ)
            .map(|i| (d[i] - jv[i]).abs() / jv_scale[i])
            .fold(0.0, f64::max)
    };
    let errs = [
        ("DualDVec64 Jacobian", e_dvec),
        ("Dual64 J·v", dir_err(&d1)),
        ("Dual2_64 J·v", dir_err(&d2)),
        ("HyperDual64 ε₁ J·v", dir_err(&dh1)),
        ("HyperDual64 ε₂ J·v", dir_err(&dh2)),
    ];
    for (what, e) in errs {
        println!("{what} vs DualSVec64: {e:.2e}");
        assert!(e <= 1e-13, "{what} differs from DualSVec64 by {e:.2e}");
    }
}

/// First derivative of ẍ along the unit direction e_a at z, by Dual64.
fn partial(model: &HubLink, z: &[f64], a: usize) -> Vec<f64> {
    let zd: Vec<Dual64> = (0..NZ)
        .map(|j| Dual64::new(z[j], if j == a { 1.0 } else { 0.0 }))
        .collect();
    accel(model, &zd).iter().map(|o| o.eps).collect()
}

#[test]
fn second_derivatives_match_differences_of_the_dual_first_derivative() {
    // Reference: ∂²ẍ/∂z_a∂z_b by HyperDual64 (ε₁ on z_a, ε₂ on z_b) against the central difference in z_b
    // of the exact first derivative ∂ẍ/∂z_a (Dual64), step 1e-6 relative as above; and along a direction
    // v, Dual2_64's second derivative vᵀ(∂²ẍ)v against the difference of Dual64's J·v. Entries chosen for
    // the physics they carry:
    //   (θ̇, θ̇):  centrifugal terms θ̇²[(I+G)(b²q − ab p) + Kq] of the modal rows (eq. 23);
    //   (θ̇, q̇₁): the hub-row Coriolis coupling 2θ̇[yᵀM ẏ − qᵀK_c q̇ − pᵀK_c ṗ];
    //   (θ, θ):   gravity about the tilted axis;
    //   (q₁, T):  the state dependence of M⁻¹ through J(q, p);
    //   (p₁, q̇₂): the roll-coupled Coriolis term −2θ̇ab pᵀ(∫mφφᵀ)q̇ of the hub row.
    // (θ̇, θ̇) also carries the curvature of the smooth Coulomb law T_c tanh(θ̇/ω_c).
    let model = model();
    let z = z0();
    let s = typical();
    let pairs = [(NQ, NQ), (NQ, NQ + 1), (0, 0), (1, 2 * NQ), (4, NQ + 2)];
    let (mut worst, mut worst_rel) = (0.0f64, 0.0f64);
    for (a, b) in pairs {
        let zh: Vec<HyperDual64> = (0..NZ)
            .map(|j| {
                HyperDual64::new(
                    z[j],
                    if j == a { 1.0 } else { 0.0 },
                    if j == b { 1.0 } else { 0.0 },
                    0.0,
                )
            })
            .collect();
        let hd: Vec<f64> = accel(&model, &zh).iter().map(|o| o.eps1eps2).collect();
        // Symmetry of the Hessian: swapping the seeds gives the same entry.
        let zs: Vec<HyperDual64> = zh
            .iter()
            .map(|d| HyperDual64::new(d.re, d.eps2, d.eps1, 0.0))
            .collect();
        let hs: Vec<f64> = accel(&model, &zs).iter().map(|o| o.eps1eps2).collect();
        let hstep = 1e-6 * z[b].abs().max(s[b]);
        let (mut zp, mut zm) = (z.to_vec(), z.to_vec());
        zp[b] += hstep;
        zm[b] -= hstep;
        let (gp, gm) = (partial(&model, &zp, a), partial(&model, &zm, a));
        let h2 = zp[b] - zm[b];
        for i in 0..NQ {
            let fd = (gp[i] - gm[i]) / h2;
            let floor = ROUNDOFF * gp[i].abs().max(gm[i].abs()) / h2;
            let (ratio, rel) = fd_check(hd[i], fd, floor);
            worst = worst.max(ratio);
            worst_rel = worst_rel.max(rel);
            assert!(
                ratio <= 1.0,
                "∂²ẍ_{i}/∂z_{a}∂z_{b}: hyper-dual {} vs FD {fd} (rel. {rel:.2e}, round-off floor {:.2e})",
                hd[i],
                floor / hd[i].abs()
            );
            assert!(
                (hd[i] - hs[i]).abs() <= 1e-12 * hd[i].abs(),
                "Hessian not symmetric in ({a}, {b}): {} vs {}",
                hd[i],
                hs[i]
            );
        }
        let row_max = hd.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(row_max > 0.0, "({a}, {b}): all second derivatives vanish");
    }
    println!(
        "Hessian entries (HyperDual64) vs FD of the dual gradient: max rel. error {worst_rel:.2e}, \
         max error/allowance {worst:.3}"
    );

    // Second directional derivative by Dual2_64 vs the difference of Dual64's J·v along v.
    let v: Vec<f64> = (0..NZ).map(|j| s[j] * (0.5 - 0.07 * j as f64)).collect();
    let z2: Vec<Dual2_64> = (0..NZ).map(|j| Dual2_64::new(z[j], v[j], 0.0)).collect();
    let d2: Vec<f64> = accel(&model, &z2).iter().map(|o| o.v2).collect();
    let jv = |zz: &[f64]| -> Vec<f64> {
        let zd: Vec<Dual64> = (0..NZ).map(|j| Dual64::new(zz[j], v[j])).collect();
        accel(&model, &zd).iter().map(|o| o.eps).collect()
    };
    // Step t·v with t chosen so that the largest component is 1e-6 relative, like the steps above.
    let t = 1e-6
        / (0..NZ)
            .map(|j| v[j].abs() / z[j].abs().max(s[j]))
            .fold(0.0, f64::max);
    let zp: Vec<f64> = (0..NZ).map(|j| z[j] + t * v[j]).collect();
    let zm: Vec<f64> = (0..NZ).map(|j| z[j] - t * v[j]).collect();
    let (gp, gm) = (jv(&zp), jv(&zm));
    let mut worst2 = (0.0f64, 0.0f64);
    for i in 0..NQ {
        let fd = (gp[i] - gm[i]) / (2.0 * t);
        let floor = ROUNDOFF * gp[i].abs().max(gm[i].abs()) / (2.0 * t);
        let (ratio, rel) = fd_check(d2[i], fd, floor);
        worst2 = (worst2.0.max(ratio), worst2.1.max(rel));
        assert!(
            ratio <= 1.0,
            "vᵀ∂²ẍ_{i}v: Dual2 {} vs FD {fd} (rel. {rel:.2e})",
            d2[i]
        );
    }
    println!(
        "Dual2_64 second directional derivative vs FD of Dual64 J·v: max rel. error {:.2e}, max \
         error/allowance {:.3}",
        worst2.1, worst2.0
    );
}
