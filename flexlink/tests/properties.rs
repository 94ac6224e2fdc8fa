//! Property tests of the single-link model over random physical parameters and small random states.
//!
//! Reference: docs/model.md §4.2 "Properties of M" and §8.9: M is symmetric, and positive definite
//! because J_h + J_0 − cᵀM_qq⁻¹c > 0 (Bessel: cᵀM_qq⁻¹c is the m-weighted projection of (h + x) onto the
//! mode span, ≤ J_0) while the foreshortening terms of J are second order in the deflection; the equations
//! are M ẍ + h = Q, so inverse dynamics undoes forward dynamics; T = ½ẋᵀMẋ.
//!
//! "Small" states: modal amplitudes |q_j|, |p_j| ≤ 0.01·L/(n·j), so that the tip deflection is ≤ 1% of L
//! and the slopes (φ'_j(L) ≈ (j − ½)π/L) stay below ~5%. Larger high-mode amplitudes are not small for
//! this second-order model: with J_h = 0 the positive margin J_0 − cᵀM_qq⁻¹c is only the part of the
//! inertia outside the mode span (≈ 6e-5 ρAL³ for six modes), which the foreshortening term qᵀK_c q
//! exceeds already for 0.3% of L in mode 6 alone (rig, six modes: M is then indefinite).
//!
//! Each property runs 128 random cases; `cargo test -- --nocapture` prints the worst case seen.

use flexlink::{
    FlexibleLink, HubInput, HubLink, HubParams, HubWorkspace, LinkParams, ModalDamping, Section,
    forward_dynamics, inverse_dynamics, kinetic_energy, mass_matrix,
};
use nalgebra::{DVector, Vector3};
use proptest::prelude::*;
use proptest::test_runner::{TestCaseError, TestRunner};
use std::cell::Cell;

/// A random link and hub, with the physical scales used to draw states.
#[derive(Debug, Clone)]
struct Setup {
    params: LinkParams,
    hub: HubParams,
}

fn setup() -> impl Strategy<Value = Setup> {
    (
        (
            0.2f64..3.0,
            0.001f64..0.05,
            0.001f64..0.05,
            1e9f64..2.1e11,
            1000f64..8000.0,
        ),
        (
            0.0f64..2.0,
            0.0f64..0.02,
            0.0f64..0.3,
            0usize..=6,
            0usize..=6,
        ),
        (
            prop_oneof![Just(0.0), 0.0f64..1.0],
            0.0f64..0.05,
            -std::f64::consts::PI..std::f64::consts::PI,
            -std::f64::consts::FRAC_PI_2..std::f64::consts::FRAC_PI_2,
            0.0f64..0.05,
        ),
    )
        .prop_map(
            |(
                (length, along_y, along_z, e, rho),
                (mp_r, jp_r, h_r, nw, nv),
                (jh_r, zeta, roll, tilt, fric),
            )| {
                let section = Section::rectangle(along_y, along_z);
                let rho_a = rho * section.area;
                let params = LinkParams::new(length, e, rho, section)
                    .with_hub_offset(h_r * length)
                    // payload 0–2 ρAL; rotary inertia 0–0.02 ρAL³.
                    .with_payload(mp_r * rho_a * length, jp_r * rho_a * length.powi(3))
                    .with_modes(nw, nv)
                    .with_damping(
                        ModalDamping::Uniform(zeta),
                        ModalDamping::Uniform(zeta / 2.0),
                    );
                let hub = HubParams {
                    // J_h 0–1 ρAL³, and exactly 0 in a share of the cases.
                    inertia: jh_r * rho_a * length.powi(3),
                    viscous_friction: fric,
                    coulomb_friction: fric,
                    coulomb_velocity: 0.1,
                    roll,
                    tilt,
                    gravity: [0.0, 0.0, -9.81],
                };
                Setup { params, hub }
            },
        )
}

/// A small state and an input drawn from the unit numbers `r` (each in [−1, 1]).
fn state(model: &HubLink, r: &[f64]) -> (Vec<f64>, Vec<f64>, HubInput<f64>) {
    let link = model.link();
    let l = link.params().length;
    let (nw, nv) = (link.modes_w(), link.modes_v());
    let nq = model.nq();
    let wf = link.basis_frequencies(flexlink::Plane::W);
    let vf = link.basis_frequencies(flexlink::Plane::V);
    let mut x = vec![0.0; nq];
    let mut xd = vec![0.0; nq];
    x[0] = std::f64::consts::PI * r[0];
    xd[0] = 5.0 * r[1];
    for j in 0..nw {
        let amp = 0.01 * l / (nw * (j + 1)) as f64;
        x[1 + j] = amp * r[2 + j];
        xd[1 + j] = amp * wf[j] * r[8 + j];
    }
    for j in 0..nv {
        let amp = 0.01 * l / (nv * (j + 1)) as f64;
        x[1 + nw + j] = amp * r[14 + j];
        xd[1 + nw + j] = amp * vf[j] * r[20 + j];
    }
    let m = link.constants().mass;
    let weight = m * 9.81;
    let input = HubInput {
        torque: weight * l * r[26],
        base_acceleration: Vector3::new(r[27], r[28], r[29]) * 2.0,
        tip_force: Vector3::new(r[30], r[31], r[26] * r[27]) * 0.1 * weight,
        tip_moment: Vector3::new(0.0, r[28] * r[29], r[30] * r[31]) * 0.1 * weight * l,
    };
    (x, xd, input)
}

fn build(s: &Setup) -> HubLink {
    HubLink::new(FlexibleLink::new(s.params.clone()).unwrap(), s.hub).unwrap()
}

/// Runs `check` on 128 random (setup, unit numbers) cases; `check` returns the figure of merit of the case
/// (an error to be maximised, or a margin to be minimised by returning its negative), printed at the end.
fn run_cases(what: &str, check: impl Fn(&Setup, &[f64]) -> Result<f64, TestCaseError>) -> f64 {
    let mut runner = TestRunner::new(ProptestConfig {
        cases: 128,
        // A failure panics with the shrunk minimal case; nothing is written to disk.
        failure_persistence: None,
        ..ProptestConfig::default()
    });
    let worst = Cell::new(f64::NEG_INFINITY);
    let strategy = (setup(), proptest::collection::vec(-1.0f64..1.0, 32));
    let result = runner.run(&strategy, |(s, r)| {
        let e = check(&s, &r)?;
        worst.set(worst.get().max(e));
        Ok(())
    });
    if let Err(e) = result {
        panic!("{what}: {e}");
    }
    println!("{what}: worst over 128 cases {:.3e}", worst.get());
    worst.get()
}

#[test]
fn mass_matrix_is_symmetric_and_positive_definite() {
    // Reference: docs/model.md §4.2 "Properties of M" (symmetric; PD for small deflections), §8.9.
    run_cases("M: −(smallest eigenvalue / largest)", |s, r| {
        let model = build(s);
        let (x, _, _) = state(&model, r);
        let m = mass_matrix(&model, &mut HubWorkspace::new(&model), &x).clone();
        let nq = model.nq();
        for i in 0..nq {
            for j in 0..i {
                // Exactly: both triangles are filled from the same numbers.
                prop_assert_eq!(m[(i, j)], m[(j, i)], "M not symmetric at ({}, {})", i, j);
            }
        }
        prop_assert!(
            m.clone().cholesky().is_some(),
            "Cholesky of M failed: {}",
            m
        );
        let eig = m.clone().symmetric_eigen().eigenvalues;
        let min = eig.iter().copied().fold(f64::INFINITY, f64::min);
        let max = eig.iter().copied().fold(0.0, f64::max);
        prop_assert!(min > 0.0, "smallest eigenvalue of M is {:e}", min);
        Ok(-min / max)
    });
}

#[test]
fn inverse_dynamics_undoes_forward_dynamics() {
    // Reference: M ẍ + h = Q (docs/model.md §4.5): τ = Mẍ + h − Q_loads at ẍ = FD(x, ẋ, T) must return τ₀ = T
    // and zero modal forces. Tolerance 1e-9 relative to the size of the terms of each row,
    // Σ_k|M_ik ẍ_k| + |h_i| + |Q_i| (a Schur-complement solve in f64 leaves ~1e-15 of that).
    run_cases("ID(FD): |τ − [T, 0]| / row scale", |s, r| {
        let model = build(s);
        let (x, xd, input) = state(&model, r);
        let mut ws = HubWorkspace::<f64>::new(&model);
        let xdd: Vec<f64> = forward_dynamics(&model, &mut ws, &x, &xd, &input)
            .iter()
            .copied()
            .collect();
        let tau = inverse_dynamics(&model, &mut ws, &x, &xd, &xdd, &input).clone();
        let nq = model.nq();
        let mut worst = 0.0f64;
        for i in 0..nq {
            let scale = (0..nq)
                .map(|k| (ws.mass[(i, k)] * xdd[k]).abs())
                .sum::<f64>()
                + ws.bias[i].abs()
                + ws.forces[i].abs()
                + if i == 0 { input.torque.abs() } else { 0.0 };
            let want = if i == 0 { input.torque } else { 0.0 };
            let e = (tau[i] - want).abs() / scale;
            prop_assert!(
                e <= 1e-9,
                "row {}: τ = {:e}, expected {:e} (scale {:e})",
                i,
                tau[i],
                want,
                scale
            );
            worst = worst.max(e);
        }
        Ok(worst)
    });
}

#[test]
fn kinetic_energy_is_the_mass_matrix_quadratic_form() {
    // Reference: T = ½ẋᵀM(x)ẋ (docs/model.md §4.7), ≥ 0 since M is PD (> 0 for ẋ ≠ 0). Tolerance
    // 1e-12 of ½|ẋ|ᵀ|M||ẋ|: the two sums differ only in rounding.
    run_cases("T vs ½ẋᵀMẋ: relative difference", |s, r| {
        let model = build(s);
        let (x, xd, _) = state(&model, r);
        let mut ws = HubWorkspace::<f64>::new(&model);
        let t = kinetic_energy(&model, &mut ws, &x, &xd);
        let m = mass_matrix(&model, &mut ws, &x).clone();
        let v = DVector::from_column_slice(&xd);
        let quad = 0.5 * v.dot(&(&m * &v));
        let scale = 0.5 * v.abs().dot(&(m.abs() * v.abs()));
        let e = (t - quad).abs() / scale;
        prop_assert!(e <= 1e-12, "T = {:e}, ½ẋᵀMẋ = {:e}", t, quad);
        prop_assert!(t >= 0.0, "T = {:e} < 0", t);
        if v.amax() > 0.0 {
            prop_assert!(t > 0.0, "T = 0 for ẋ ≠ 0");
        }
        Ok(e)
    });
}
