//! Validation against static closed forms and the tip-mass frequency equation.
//!
//! * Static deflection of a cantilever under a uniform load (q L⁴/8EI) and a tip force (P L³/3EI), in both
//!   bending planes, with gravity and with base acceleration as fictive gravity (g_eff = g − a_b).
//! * First frequency of a clamped beam with a tip mass (Ritz with clamped-free modes converges from above;
//!   the clamped-tip-mass eigenfunction is exact with one mode).
//!
//! Every matrix is taken from the model's own public functions (duals of `inverse_dynamics`, the modal
//! constants), never re-derived here.

mod validation_common;

use flexlink::{
    BasisKind, FlexibleLink, HubInput, HubLink, HubParams, HubWorkspace, LinkParams,
    inverse_dynamics, tip_deflection,
};
use nalgebra::{DVector, Vector3};
use validation_common::{bisect, block, generalised_eigenvalues, linearise_hub, rel_diff};

const G: f64 = 9.81;

fn rig(n: usize, gravity: [f64; 3]) -> HubLink {
    let link = FlexibleLink::new(LinkParams::paper_rig().with_modes(n, n)).unwrap();
    HubLink::new(
        link,
        HubParams {
            inertia: 0.05,
            gravity,
            ..HubParams::default()
        },
    )
    .unwrap()
}

/// Static equilibrium at θ_b = 0, ẋ = 0: the modal rows of M ẍ + h − Q are exactly linear in (q, p) there,
/// τ_m(x) = τ_m(0) + K x, with K from duals of the model's `inverse_dynamics`; x = −K⁻¹ τ_m(0). The
/// solution is checked by re-evaluating the f64 model (the modal residual must vanish).
fn static_equilibrium(model: &HubLink, input: &HubInput<f64>) -> Vec<f64> {
    let nq = model.nq();
    let zero = vec![0.0; nq];
    let lin = linearise_hub(model, &zero, &zero, &zero, input);
    let k = block(&lin.stiffness, 1, nq - 1);
    let r0 = lin.residual.rows(1, nq - 1).into_owned();
    let qp: DVector<f64> = -k.lu().solve(&r0).expect("bending stiffness is nonsingular");
    let mut x = vec![0.0; nq];
    x[1..].copy_from_slice(qp.as_slice());
    let mut ws = HubWorkspace::<f64>::new(model);
    let tau = inverse_dynamics(model, &mut ws, &x, &zero, &zero, input);
    let scale = r0.amax();
    for i in 1..nq {
        assert!(
            tau[i].abs() <= 1e-12 * scale,
            "static residual of row {i}: {:e} (load scale {scale:e})",
            tau[i]
        );
    }
    x
}

fn tip(model: &HubLink, x: &[f64]) -> [f64; 2] {
    tip_deflection(model.link(), &x[1..])
}

#[test]
fn base_acceleration_is_fictive_gravity() {
    // Reference: frame (1) does not rotate, so a base acceleration a_b acts exactly as the gravity
    // g_eff = g − a_b (docs/model.md §1.7, eq. 11). The static deflection, and the whole vector M ẍ + h − Q at an
    // arbitrary moving, deformed state with roll and tilt, are the same whether g_eff comes from gravity,
    // from −a_b, or from a mix of both.
    let cases: [([f64; 3], Vector3<f64>); 3] = [
        ([0.3, -G, -G], Vector3::zeros()),
        ([0.0, 0.0, 0.0], Vector3::new(-0.3, G, G)),
        ([0.1, -4.0, -2.5], Vector3::new(-0.2, G - 4.0, G - 2.5)),
    ];
    let mut tips = Vec::new();
    let mut taus = Vec::new();
    for (gravity, a_b) in cases {
        let input = HubInput {
            base_acceleration: a_b,
            ..HubInput::zero()
        };
        let model = rig(4, gravity);
        tips.push(tip(&model, &static_equilibrium(&model, &input)));
        let link = FlexibleLink::new(LinkParams::paper_rig().with_modes(3, 2)).unwrap();
        let tilted = HubLink::new(
            link,
            HubParams {
                inertia: 0.05,
                roll: 0.2,
                tilt: 0.1,
                gravity,
                ..HubParams::default()
            },
        )
        .unwrap();
        let nq = tilted.nq();
        let x: Vec<f64> = (0..nq).map(|i| 0.3 + 0.01 * i as f64).collect();
        let xd: Vec<f64> = (0..nq).map(|i| 0.5 - 0.02 * i as f64).collect();
        let xdd: Vec<f64> = (0..nq).map(|i| 0.1 * i as f64).collect();
        let mut ws = HubWorkspace::<f64>::new(&tilted);
        taus.push(
            inverse_dynamics(&tilted, &mut ws, &x, &xd, &xdd, &input)
                .as_slice()
                .to_vec(),
        );
    }
    for k in 1..3 {
        assert!(rel_diff(&tips[0], &tips[k]) < 1e-14, "tips {tips:?}");
        assert!(rel_diff(&taus[0], &taus[k]) < 1e-14, "{taus:?}");
    }
    // The sag is along g_eff in both planes (negative y₃ and z₃).
    assert!(tips[0][0] < 0.0 && tips[0][1] < 0.0);
}

/// Relative tip errors for 1, 2, 4, 8 modes of (uniform load w, uniform load v, tip force w, tip force v).
fn static_errors() -> Vec<[f64; 4]> {
    let p = LinkParams::paper_rig();
    let rho_a = p.density * p.section.area;
    let (l, ei_z, ei_y) = (
        p.length,
        p.youngs_modulus * p.section.i_z,
        p.youngs_modulus * p.section.i_y,
    );
    // Closed forms (Euler-Bernoulli cantilever, e.g. Roark table 8.1 cases 1a and 2a):
    // uniform load q: δ = qL⁴/(8EI); tip force P: δ = PL³/(3EI).
    let force = 0.7;
    let uniform_w = -G * rho_a * l.powi(4) / (8.0 * ei_z);
    let uniform_v = -G * rho_a * l.powi(4) / (8.0 * ei_y);
    let point_w = force * l.powi(3) / (3.0 * ei_z);
    let point_v = force * l.powi(3) / (3.0 * ei_y);
    [1usize, 2, 4, 8]
        .iter()
        .map(|&n| {
            // Uniform load: gravity along −y₃ (w) and −z₃ (v) at θ_b = 0, ζ_L = ζ_A = 0, g_x = 0.
            let mw = rig(n, [0.0, -G, 0.0]);
            let mv = rig(n, [0.0, 0.0, -G]);
            let zero = HubInput::zero();
            let sw = tip(&mw, &static_equilibrium(&mw, &zero))[0];
            let sv = tip(&mv, &static_equilibrium(&mv, &zero))[1];
            // Tip force, no gravity.
            let m0 = rig(n, [0.0; 3]);
            let fw = HubInput {
                tip_force: Vector3::new(0.0, force, 0.0),
                ..HubInput::zero()
            };
            let fv = HubInput {
                tip_force: Vector3::new(0.0, 0.0, force),
                ..HubInput::zero()
            };
            let pw = tip(&m0, &static_equilibrium(&m0, &fw));
            let pv = tip(&m0, &static_equilibrium(&m0, &fv));
            // A load in one plane deflects only that plane (ζ_L = 0).
            assert!(pw[1] == 0.0 && pv[0] == 0.0);
            [
                (sw - uniform_w) / uniform_w,
                (sv - uniform_v) / uniform_v,
                (pw[0] - point_w) / point_w,
                (pv[1] - point_v) / point_v,
            ]
        })
        .collect()
}

#[test]
fn static_deflection_converges_to_cantilever_closed_forms() {
    // Reference: qL⁴/(8EI) (uniform load q = ρA g) and PL³/(3EI) (tip force), Euler-Bernoulli cantilever
    // (Roark, table 8.1 cases 1a and 2a); docs/model.md §8.11. Rig link, w plane (EI_z) and v plane (EI_y).
    // Measured relative tip errors for 1, 2, 4, 8 clamped-free modes:
    //   uniform load: +1.34e-2, −9.1e-4, −4.2e-5, −1.5e-6   (≈ n⁻⁵ from 4 to 8 modes);
    //   tip force:    −2.93e-2, −4.6e-3, −6.2e-4, −8.0e-5   (≈ n⁻³; from below: for a single point load the
    //   Ritz compliance at the load point is a lower bound, increasing with nested subspaces).
    // Both planes give the same relative error: the shapes are the same, only EI differs.
    let e = static_errors();
    for col in 0..4 {
        for k in 1..4 {
            assert!(
                e[k][col].abs() < e[k - 1][col].abs(),
                "error must decrease with the mode count: column {col}, {e:?}"
            );
        }
    }
    for row in &e {
        assert!(
            (row[0] - row[1]).abs() < 1e-12 && (row[2] - row[3]).abs() < 1e-12,
            "planes differ: {row:?}"
        );
        assert!(
            row[2] < 0.0,
            "tip-force deflection must be a lower bound: {row:?}"
        );
    }
    // 8 modes: uniform load within 2e-6, tip force within 1e-4 (measured 1.51e-6 and 7.96e-5).
    assert!(e[3][0].abs() < 2e-6 && e[3][2].abs() < 1e-4, "{e:?}");
}

/// The clamped-tip-mass frequency function 1 + cos λ cosh λ + rλ(cos λ sinh λ − sin λ cosh λ)
/// (Blevins, Formulas for Natural Frequency and Mode Shape, table 8-8; docs/model.md §8.3).
fn tip_mass_function(lam: f64, r: f64) -> f64 {
    1.0 + lam.cos() * lam.cosh() + r * lam * (lam.cos() * lam.sinh() - lam.sin() * lam.cosh())
}

/// λ₁ = L (ω₁² ρA/EI_z)^(1/4) from the w-plane pencil (K_w, M_qq) of a link's modal constants.
fn first_lambda(link: &FlexibleLink) -> f64 {
    let c = link.constants();
    let n = link.modes_w();
    let w2 =
        generalised_eigenvalues(&block(&c.w.stiffness, 0, n), &block(&c.w.modal_mass, 0, n))[0];
    link.params().length * (w2 * link.mass_per_length() / link.bending_stiffness_w()).powf(0.25)
}

#[test]
fn tip_mass_frequency_converges_from_above_and_is_exact_with_its_own_basis() {
    // Reference: the root of 1 + cos λ cosh λ + rλ(cos λ sinh λ − sin λ cosh λ) = 0 for r = m_p/(ρAL) = 1,
    // λ₁ = 1.24792 (Blevins table 8-8), computed here by bisection to 1e-14. Rayleigh-Ritz on nested
    // subspaces (clamped-free modes, mass matrix μ(I + G)) bounds it from above, monotonically.
    let exact = bisect(|l| tip_mass_function(l, 1.0), 1.0, 1.5, 1e-14);
    assert!((exact - 1.24792).abs() < 5e-6, "root {exact}");
    let base = LinkParams::paper_rig();
    let rho_al = base.density * base.section.area * base.length;
    let mut last = f64::INFINITY;
    let mut errs = Vec::new();
    for n in 1..=8 {
        let link =
            FlexibleLink::new(base.clone().with_payload(rho_al, 0.0).with_modes(n, n)).unwrap();
        let lam = first_lambda(&link);
        assert!(
            lam > exact,
            "Ritz bound from above violated, n = {n}: {lam} ≤ {exact}"
        );
        assert!(lam < last, "not monotone at n = {n}: {lam} ≥ {last}");
        last = lam;
        errs.push((lam - exact) / exact);
    }
    // Measured relative λ₁ errors, n = 1..8: 4.8e-3, 7.5e-4, 2.4e-4, 1.0e-4, 5.3e-5, 3.1e-5, 1.9e-5,
    // 1.30e-5. The convergence is slow, ≈ n⁻³ (the clamped-free shapes have zero tip shear, the true mode
    // carries the payload's inertia force there): 8 modes within 1.5e-5, and 4 → 8 modes gains ≥ 6×.
    assert!(errs[7] < 1.5e-5, "{errs:?}");
    assert!(errs[3] / errs[7] > 6.0, "{errs:?}");
    // With one clamped-tip-mass mode (the exact eigenfunction), the Rayleigh quotient is the root itself.
    let link = FlexibleLink::new(
        base.clone()
            .with_payload(rho_al, 0.0)
            .with_modes(1, 1)
            .with_basis(BasisKind::ClampedTipMass),
    )
    .unwrap();
    let lam = first_lambda(&link);
    assert!(
        ((lam - exact) / exact).abs() < 1e-12,
        "tip-mass basis, one mode: {lam} vs {exact}"
    );
}
