//! The design model against central finite differences of the nonlinear forward dynamics, the
//! end-point-angle row against docs/model.md §5.3, the decoupling of p at ζ_L = 0, and the signal
//! helpers on closed forms.

use super::*;
use chain::forward_dynamics;
use chain::{ChainModel, ChainWorkspace, RobotDescription, mass_matrix};
use nalgebra::DMatrix;

fn rig0() -> (RobotDescription, ChainModel) {
    let robot = chain::from_str(RIG_ROLL0_URDF).unwrap();
    let model = ChainModel::new(&robot, [0.0; 3]).unwrap();
    (robot, model)
}

#[test]
fn design_model_equals_finite_differences_of_the_nonlinear_dynamics() {
    // Reference: central differences (step δ, error O(δ²)) of q̈ = M⁻¹(τ − h) at rest, restricted to
    // (θ_b, q1, q2). The motor's electrical part is not in forward_dynamics, so the back-EMF damping is
    // removed from D0 and the voltage input is compared as a torque, B_τ = M0⁻¹e_θ = B/k_u.
    let (robot, model) = rig0();
    let d = design_model(&robot, &model).unwrap();
    let nq = model.nq();
    let mut ws = ChainWorkspace::<f64>::new(&model);
    let mut qdd = |q: &[f64], qd: &[f64], tau: &[f64]| -> Vec<f64> {
        let a = forward_dynamics(&model, &mut ws, q, qd, tau).unwrap();
        d.coordinates.iter().map(|&c| a[c]).collect()
    };
    let zero = vec![0.0; nq];
    let delta = 1e-6;
    let mut a_fd = DMatrix::<f64>::zeros(3, 7);
    for (col, &c) in d.coordinates.iter().enumerate() {
        for (block, offset) in [(0, 0), (1, 3)] {
            let (mut plus, mut minus) = (zero.clone(), zero.clone());
            plus[c] = delta;
            minus[c] = -delta;
            let (fp, fm) = if block == 0 {
                (qdd(&plus, &zero, &zero), qdd(&minus, &zero, &zero))
            } else {
                (qdd(&zero, &plus, &zero), qdd(&zero, &minus, &zero))
            };
            for i in 0..3 {
                a_fd[(i, offset + col)] = (fp[i] - fm[i]) / (2.0 * delta);
            }
        }
    }
    let (mut tp, mut tm) = (zero.clone(), zero.clone());
    tp[d.coordinates[0]] = delta;
    tm[d.coordinates[0]] = -delta;
    let (fp, fm) = (qdd(&zero, &zero, &tp), qdd(&zero, &zero, &tm));
    for i in 0..3 {
        a_fd[(i, 6)] = (fp[i] - fm[i]) / (2.0 * delta);
    }
    // The design model's mechanical part: rows 3..6 of A without the back-EMF term, and B/k_u.
    let mut d_mech = d.d0.clone();
    d_mech[(0, 0)] -= d.back_emf_damping;
    let m_inv = d.m0.clone().try_inverse().unwrap();
    let mut a_design = DMatrix::<f64>::zeros(3, 7);
    a_design
        .view_mut((0, 0), (3, 3))
        .copy_from(&(-(&m_inv * &d.k0)));
    a_design
        .view_mut((0, 3), (3, 3))
        .copy_from(&(-(&m_inv * &d_mech)));
    a_design
        .view_mut((0, 6), (3, 1))
        .copy_from(&(d.b.rows(3, 3) / d.b0[(0, 0)]));
    let err = (&a_fd - &a_design).norm() / a_design.norm();
    println!("design model vs central differences: relative difference {err:e}");
    assert!(
        err <= 1e-6,
        "relative difference {err:e}\nFD {a_fd}\ndesign {a_design}"
    );
    // The stiffness is the modal stiffness μω² (clamped-free basis: K_w = μ diag(ω²), docs/model.md §3.6).
    let link = model
        .bodies()
        .iter()
        .find_map(|b| b.flexible.as_ref())
        .unwrap();
    let omega = link.basis_frequencies(flexlink::Plane::W);
    let mu = d.m0[(1, 1)];
    for (j, w) in omega.iter().take(2).enumerate() {
        let k = d.k0[(1 + j, 1 + j)];
        assert!(
            (k - mu * w * w).abs() <= 1e-9 * k,
            "K0[{j}] = {k} vs μω² = {}",
            mu * w * w
        );
    }
    assert_eq!(d.k0[(0, 0)], 0.0, "θ_b is cyclic");
    // The motor: k_u = N k_t/R and (N k_t)²/R from the URDF's data (50, 0.0302 N·m/A, 0.299 Ω).
    let kn: f64 = 50.0 * 0.0302;
    assert!((d.b0[(0, 0)] - kn / 0.299).abs() <= 1e-12 * d.b0[(0, 0)]);
    assert!((d.back_emf_damping - kn * kn / 0.299).abs() <= 1e-12 * d.back_emf_damping);
}

#[test]
fn out_of_plane_coordinates_decouple_at_zero_roll() {
    // docs/model.md §5.6: at ζ_L = 0 (a = 0) M couples θ to p by −a c = 0 and nothing else couples them at
    // rest, so dropping p from the design model is exact. Exact zeros, not small numbers.
    let (_, model) = rig0();
    let nq = model.nq();
    let mut ws = ChainWorkspace::<f64>::new(&model);
    let m = mass_matrix(&model, &mut ws, &vec![0.0; nq]).clone();
    let v = ["beam.v1", "beam.v2"].map(|n| {
        model
            .coordinate_names()
            .iter()
            .position(|c| c == n)
            .unwrap()
    });
    for &p in &v {
        for c in ["motor", "beam.w1", "beam.w2"] {
            let i = model
                .coordinate_names()
                .iter()
                .position(|x| x == c)
                .unwrap();
            assert_eq!(m[(p, i)], 0.0, "M[{p}, {c}]");
        }
    }
}

#[test]
fn end_point_angle_row_is_eq_26() {
    // docs/model.md §5.3: C = [1, 1.1471, −3.9840, 0, 0, 0] for L = 1.2 m (φ_j'(L) of the clamped-free basis
    // with generalised mass ρAL/4, i.e. |φ_j(L)| = 1, printed to 4 decimals), and H C = C_e up to the
    // round-off of inverting the 2 × 2 gauge matrix.
    let (robot, model) = rig0();
    let d = design_model(&robot, &model).unwrap();
    let s = Sensors::new(&robot, &model, d.coordinates).unwrap();
    let c_e = s.end_point_angle_row().unwrap() * s.measurement_matrix();
    let reference = [1.0, 1.1471, -3.9840, 0.0, 0.0, 0.0];
    for (j, r) in reference.iter().enumerate() {
        assert!((c_e[j] - r).abs() <= 5e-5, "C_e[{j}] = {} vs {r}", c_e[j]);
    }
    let exact = DMatrix::from_row_slice(
        1,
        6,
        &[1.0, s.tip_slopes[0], s.tip_slopes[1], 0.0, 0.0, 0.0],
    );
    assert!((&c_e - &exact).norm() <= 1e-12 * exact.norm());
    assert_eq!(s.gauges, ["sg_w1".to_string(), "sg_w2".to_string()]);
    // The gauges at the interior zeros of φ_3'' are not blind to modes 1, 2 (an invertible G).
    let g = s.gauge_rows;
    assert!((g[0][0] * g[1][1] - g[0][1] * g[1][0]).abs() > 1e-9);
}

#[test]
fn printed_order_is_a_permutation_onto_eq_25() {
    // Printed [θ_b, θ̇_b, q1, q2, q̇1, q̇2] from ours [θ_b, q1, q2, θ̇_b, q̇1, q̇2].
    let ours = ["θ_b", "q1", "q2", "θ̇_b", "q̇1", "q̇2"];
    let printed: Vec<&str> = PRINTED_ORDER.iter().map(|&i| ours[i]).collect();
    assert_eq!(printed, ["θ_b", "θ̇_b", "q1", "q2", "q̇1", "q̇2"]);
}

#[test]
fn signal_helpers_on_closed_forms() {
    // A sine of 23.1 Hz on a slow ramp and a 200 Hz ripple (the held input's): the band-pass and the
    // zero crossings recover 23.1 Hz to 0.1 %.
    let dt = 1e-3;
    let t: Vec<f64> = (0..1000).map(|k| k as f64 * dt).collect();
    let f = 23.1;
    let x: Vec<f64> = t
        .iter()
        .map(|&t| {
            (std::f64::consts::TAU * f * t).sin()
                + 3.0 * t
                + 0.3 * (std::f64::consts::TAU * 200.0 * t).sin()
        })
        .collect();
    let y = band_pass(&x, dt, 5e-3, 22.85);
    let measured = zero_crossing_frequency(&t, &y, 0.1, 0.9).unwrap();
    assert!((measured / f - 1.0).abs() <= 1e-3, "{measured}");
    // A pure sine needs no filter: crossings exactly every half period.
    let s: Vec<f64> = t
        .iter()
        .map(|&t| (std::f64::consts::TAU * 10.0 * t + 0.3).sin())
        .collect();
    assert!((zero_crossing_frequency(&t, &s, 0.0, 1.0).unwrap() - 10.0).abs() <= 1e-3);
    assert!(zero_crossing_frequency(&t, &vec![1.0; 1000], 0.0, 1.0).is_none());
    // A damped sine e^{−ζωt} sin(ω_d t), ζ = 0.05 at 23 Hz: the decay of its extrema gives ζ back (the
    // extrema on 1 ms samples are off the true peaks by up to half a sample: 1 % on ζ).
    let (zeta, w) = (0.05_f64, std::f64::consts::TAU * 23.0);
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let d: Vec<f64> = t
        .iter()
        .map(|&t| (-zeta * w * t).exp() * (wd * t).sin())
        .collect();
    let z = decay_damping_ratio(&t, &d, 0.0, 0.5, wd / std::f64::consts::TAU).unwrap();
    assert!((z / zeta - 1.0).abs() <= 0.01, "{z}");
}
