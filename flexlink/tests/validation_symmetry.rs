//! Validation by symmetry and conservation: roll symmetries of simulated manoeuvres (docs/model.md §8.5–8.7,
//! §8.16), the 3-D base-motion component against the hub link (§6), the Jacobi integral under constant
//! 3-D rotation (docs/model.md §8.17, Jacobi integral), and the paper's published form against the corrected one (§3).
//!
//! Simulations use DOP853 from `differential-equations` with rtol = atol = 1e-12 unless stated.

mod validation_common;

use differential_equations::prelude::*;
use flexlink::{
    BaseMotion, FlexibleLink, HubInput, HubLink, HubParams, HubWorkspace, LinkParams, ModalDamping,
    PaperModalForm, Section, TipLoad, forward_dynamics, inverse_dynamics, mass_matrix,
    prescribed_hub_dynamics,
};
use nalgebra::{DMatrix, DVector, Vector3};
use std::f64::consts::{PI, TAU};
use validation_common::{
    ModalOde, Rng, TorqueDriven, base_motion_against_hub, block, integrate, linearise_modal,
    link_frame_gravity, linspace, rel_diff,
};

// ---------------------------------------------------------------------------------------------------
// 5. Roll symmetries
// ---------------------------------------------------------------------------------------------------

/// A smooth rest-to-rest torque pulse: T₀ sin(2πt/τ)(1 − cos(2πt/τ))/2 on [0, τ], zero after; it starts
/// and ends with zero torque and zero torque rate, and has zero net impulse (accelerate, then brake).
fn pulse(t0: f64, tau: f64) -> impl Fn(f64) -> f64 {
    move |t| {
        if t < tau {
            let s = TAU * t / tau;
            t0 * s.sin() * (1.0 - s.cos()) * 0.5
        } else {
            0.0
        }
    }
}

/// The rig (2 + 2 modes, 1 % modal damping) on a hub J_h = 0.05 kg·m², roll `roll`, no gravity.
fn rig(roll: f64) -> HubLink {
    let link = FlexibleLink::new(
        LinkParams::paper_rig()
            .with_modes(2, 2)
            .with_damping(ModalDamping::Uniform(0.01), ModalDamping::Uniform(0.01)),
    )
    .unwrap();
    HubLink::new(
        link,
        HubParams {
            inertia: 0.05,
            roll,
            gravity: [0.0; 3],
            ..HubParams::default()
        },
    )
    .unwrap()
}

fn simulate_torque(model: &HubLink, y0: Vec<f64>, tf: f64, samples: usize) -> Vec<Vec<f64>> {
    let ode = TorqueDriven::new(model, pulse(1.0, 1.0));
    integrate(&ode, y0, &linspace(tf, samples), 1e-12, 1e-12)
}

#[test]
fn zero_roll_keeps_the_out_of_plane_modes_at_rest() {
    // Reference: at ζ_L = 0, ζ_A = 0 and without gravity the v rows are homogeneous in (p, ṗ, p̈): no θ̈
    // drive (−a c θ̈ with a = 0), no centrifugal w–v coupling (ab = 0) (docs/model.md §5.6 "Expected results", §8.5).
    // From p(0) = ṗ(0) = 0, p stays zero — exactly, not just to the integration tolerance.
    let model = rig(0.0);
    let nq = model.nq();
    let ys = simulate_torque(&model, vec![0.0; 2 * nq], 2.0, 200);
    let mut q_max: f64 = 0.0;
    for y in &ys {
        for i in 3..5 {
            assert!(
                y[i].abs() <= 1e-14 && y[nq + i].abs() <= 1e-14,
                "p, ṗ = {y:?}"
            );
        }
        q_max = q_max.max(y[1].abs());
    }
    // The manoeuvre is not trivial: the in-plane mode is strongly excited.
    assert!(q_max > 1e-2, "max |q1| = {q_max}");
}

#[test]
fn roll_sign_flip_mirrors_the_out_of_plane_response() {
    // Reference: ζ_L → −ζ_L flips a = sin ζ_L and keeps b; the equations are invariant under
    // (θ, q, p, a) → (θ, q, −p, −a) (the p rows are odd in a and p, the θ and q rows even), so the response
    // maps (θ, q, p) → (θ, q, −p) (docs/model.md §8.6). Compared to the integration tolerance (bound 1e-12);
    // measured difference exactly 0 (the mirrored integrations take identical steps).
    let plus = simulate_torque(&rig(0.26), vec![0.0; 10], 2.0, 200);
    let minus = simulate_torque(&rig(-0.26), vec![0.0; 10], 2.0, 200);
    // Per group against its own scale: the even coordinates (θ, q and rates) and the odd ones (p, ṗ).
    let even = |y: &[f64]| -> Vec<f64> { [&y[0..3], &y[5..8]].concat() };
    let odd = |y: &[f64]| -> Vec<f64> { [&y[3..5], &y[8..10]].concat() };
    let (ep, em): (Vec<f64>, Vec<f64>) = (
        plus.iter().flat_map(|y| even(y)).collect(),
        minus.iter().flat_map(|y| even(y)).collect(),
    );
    let (op, om): (Vec<f64>, Vec<f64>) = (
        plus.iter().flat_map(|y| odd(y)).collect(),
        minus
            .iter()
            .flat_map(|y| odd(y).into_iter().map(|v| -v))
            .collect(),
    );
    assert!(
        rel_diff(&ep, &em) <= 1e-12,
        "θ, q differ: {:e}",
        rel_diff(&ep, &em)
    );
    assert!(
        rel_diff(&op, &om) <= 1e-12,
        "p not mirrored: {:e}",
        rel_diff(&op, &om)
    );
    let p_max = op.iter().step_by(4).fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(
        p_max > 1e-5,
        "the out-of-plane response must be nonzero, max |p1| = {p_max}"
    );
}

/// A square-section aluminium link (10 × 10 mm, EI_y = EI_z), 2 + 2 modes, equal damping in both planes.
fn square(roll: f64) -> HubLink {
    let a: f64 = 0.01;
    let i = a.powi(4) / 12.0;
    let link = FlexibleLink::new(
        LinkParams::new(1.2, 70e9, 2700.0, Section::general(a * a, i, i))
            .with_modes(2, 2)
            .with_damping(ModalDamping::Uniform(0.01), ModalDamping::Uniform(0.01)),
    )
    .unwrap();
    HubLink::new(
        link,
        HubParams {
            inertia: 0.05,
            roll,
            gravity: [0.0; 3],
            ..HubParams::default()
        },
    )
    .unwrap()
}

/// The state of the square link in roll-free coordinates, [θ, θ̇, y₂, z₂, ẏ₂, ż₂] with y₂ = bq − ap (in
/// plane) and z₂ = aq + bp (out of plane), from y = [θ, q, p, θ̇, q̇, ṗ] (2 + 2 modes).
fn in_plane_out_of_plane(roll: f64, s: &[f64]) -> Vec<f64> {
    let (a, b) = roll.sin_cos();
    let mut out = vec![s[0], s[5]];
    for off in [1, 6] {
        for i in 0..2 {
            out.push(b * s[off + i] - a * s[off + 2 + i]);
            out.push(a * s[off + i] + b * s[off + 2 + i]);
        }
    }
    out
}

/// The inverse map: the state y = [θ, q, p, θ̇, q̇, ṗ] of roll `roll` for given θ, θ̇ and (y, z, ẏ, ż) per
/// mode, with q = b y + a z, p = −a y + b z.
fn from_in_plane_out_of_plane(roll: f64, theta: f64, theta_d: f64, yz: &[[f64; 4]; 2]) -> Vec<f64> {
    let (a, b) = roll.sin_cos();
    let mut s = vec![0.0; 10];
    s[0] = theta;
    s[5] = theta_d;
    for (i, [y, z, yd, zd]) in yz.iter().enumerate() {
        s[1 + i] = b * y + a * z;
        s[3 + i] = -a * y + b * z;
        s[6 + i] = b * yd + a * zd;
        s[8 + i] = -a * yd + b * zd;
    }
    s
}

#[test]
fn square_section_response_does_not_depend_on_roll() {
    // Reference: for I_y = I_z the Lagrangian (docs/model.md §4.1) written in y = bq − ap (in plane) and
    // z = aq + bp (out of plane) no longer contains ζ_L: J depends on yᵀM_t y and on qᵀK_c q + pᵀK_c p =
    // yᵀK_c y + zᵀK_c z, the hub coupling is cᵀẏ, and the elastic, kinetic and damping forms are rotation
    // invariant (docs/model.md §8.7). So θ(t), y₂(t), z₂(t) are the same for every roll.
    //
    // (a) Exactly, on the vector field: at random states given in (y, z), the accelerations mapped back to
    //     (ÿ, z̈) and θ̈ agree for ζ_L = 0, 0.3, 1.0 to rounding (measured ≤ 1.5e-15 relative).
    let torque = pulse(1.0, 1.0);
    let mut rng = Rng::new(3);
    for _ in 0..20 {
        let (theta, theta_d) = (rng.uniform(-3.0, 3.0), rng.uniform(-2.0, 2.0));
        let yz = [
            [
                rng.uniform(-5e-3, 5e-3),
                rng.uniform(-5e-3, 5e-3),
                rng.uniform(-0.1, 0.1),
                rng.uniform(-0.1, 0.1),
            ],
            [
                rng.uniform(-5e-4, 5e-4),
                rng.uniform(-5e-4, 5e-4),
                rng.uniform(-0.1, 0.1),
                rng.uniform(-0.1, 0.1),
            ],
        ];
        let t = rng.uniform(0.0, 1.0);
        let mut reference: Option<Vec<f64>> = None;
        for roll in [0.0, 0.3, 1.0] {
            let model = square(roll);
            let s = from_in_plane_out_of_plane(roll, theta, theta_d, &yz);
            let mut ws = HubWorkspace::<f64>::new(&model);
            let acc = forward_dynamics(
                &model,
                &mut ws,
                &s[..5],
                &s[5..],
                &HubInput::torque(torque(t)),
            )
            .as_slice()
            .to_vec();
            // [θ̈, (ÿ, z̈) per mode] through the same map as the rates.
            let mut as_state = s.clone();
            as_state[5..].copy_from_slice(&acc);
            let mapped = in_plane_out_of_plane(roll, &as_state);
            let acc_yz = [&mapped[1..2], &mapped[6..10]].concat();
            match &reference {
                None => reference = Some(acc_yz),
                Some(r) => {
                    let d = rel_diff(r, &acc_yz);
                    assert!(d < 1e-14, "roll {roll}: vector fields differ by {d:e}");
                }
            }
        }
    }
    // (b) Along a simulated manoeuvre (torque pulse, initial in-plane and out-of-plane deflections and a hub
    //     rate), to the integration tolerance: each group (θ, θ̇, modal coordinates, modal rates) against
    //     its own largest value. These differences are integration error: they shrink with the tolerance.
    //     Measured with DOP853 at rtol = atol = 1e-13, for ζ_L = 0.3 / 1.0 against ζ_L = 0: θ 5.8e-13 /
    //     2.9e-12, θ̇ 1.8e-10 / 1.1e-9, (y, z) 5.5e-10 / 2.6e-9, (ẏ, ż) 3.5e-9 / 1.9e-8 (dominated by the
    //     36 Hz second mode; 6e-8 at rtol = 1e-12). A real roll dependence shows at once: with EI_y 1 % off EI_z
    //     the coordinates differ by 6e-3.
    let yz0 = [[3e-3, 2e-3, 0.0, -0.01], [-4e-4, 5e-4, 0.02, 0.0]];
    let run = |roll: f64| -> Vec<Vec<f64>> {
        let model = square(roll);
        let y0 = from_in_plane_out_of_plane(roll, 0.0, 0.5, &yz0);
        let ode = TorqueDriven::new(&model, pulse(1.0, 1.0));
        integrate(&ode, y0, &linspace(2.0, 100), 1e-13, 1e-13)
            .iter()
            .map(|s| in_plane_out_of_plane(roll, s))
            .collect()
    };
    let group = |v: &[Vec<f64>], r: std::ops::Range<usize>| -> Vec<f64> {
        v.iter().flat_map(|s| s[r.clone()].to_vec()).collect()
    };
    let reference = run(0.0);
    for roll in [0.3, 1.0] {
        let other = run(roll);
        for (name, r, tol) in [
            ("θ", 0..1, 1e-11),
            ("θ̇", 1..2, 1e-8),
            ("y, z", 2..6, 1e-8),
            ("ẏ, ż", 6..10, 1e-7),
        ] {
            let d = rel_diff(&group(&reference, r.clone()), &group(&other, r));
            assert!(
                d < tol,
                "roll {roll}, {name}: max relative difference {d:e}"
            );
        }
    }
    // The out-of-plane response is not trivial (z₂ of mode 1 stays of the order of its initial value).
    let z_max = reference.iter().fold(0.0f64, |m, s| m.max(s[3].abs()));
    assert!(z_max > 1e-3);
}

#[test]
fn misalignment_drive_ratio_is_minus_tan_roll() {
    // Reference: the θ̈ drive of the modal rows is −M_mθ θ̈ = [−b c; +a c]θ̈, i.e. +bα θ̈ on q and −aα θ̈ on p
    // after dividing by μ (c = −μα, eq. 23 corrected): the p-to-q drive ratio is −tan ζ_L = −0.268 at 15°
    // (docs/model.md §5.6 and §8.16).
    let roll = 15f64.to_radians();
    let model = rig(roll);
    let c = model.link().constants();
    let alpha = c.w.alpha();
    let mu = c.mu;
    let mut ws = HubWorkspace::<f64>::new(&model);
    let z = vec![0.0; model.nq()];
    let m = mass_matrix(&model, &mut ws, &z).clone();
    for i in 0..2 {
        let ratio = m[(3 + i, 0)] / m[(1 + i, 0)];
        assert!(
            (ratio + roll.tan()).abs() < 1e-14,
            "mode {}: {ratio}",
            i + 1
        );
        assert!((-m[(1 + i, 0)] / mu - roll.cos() * alpha[i]).abs() < 1e-14 * alpha[i].abs());
        assert!((-m[(3 + i, 0)] / mu + roll.sin() * alpha[i]).abs() < 1e-14 * alpha[i].abs());
    }
    assert!((-roll.tan() + 0.2679).abs() < 1e-4);
    // The same through the prescribed-hub dynamics at rest, θ̈ = 1 (M_qq = μI here): p̈/q̈ = −tan ζ_L.
    let (acc, _) = prescribed_hub_dynamics(&model, &mut ws, &z, &z, &1.0, &HubInput::zero());
    for i in 0..2 {
        assert!((acc[3 + i] / acc[1 + i] + roll.tan()).abs() < 1e-14);
        assert!((acc[3 + i] + roll.sin() * alpha[i]).abs() < 1e-14 * alpha[i].abs());
    }
}

/// Quasi-static out-of-plane deflection p₁ under the current in-plane motion: p = −K_v⁻¹ r_p, with r_p the
/// p rows of M ẍ + h − Q at p = ṗ = p̈ = 0 and the simulated θ, q, θ̇, q̇, θ̈, q̈ (for the single mode p₁,
/// ignoring the p₁–p₂ centrifugal coupling, which is below 1e-4 here).
fn quasi_static_p1(model: &HubLink, y: &[f64], torque: f64) -> f64 {
    let nq = model.nq();
    let mut ws = HubWorkspace::<f64>::new(model);
    let acc = forward_dynamics(
        model,
        &mut ws,
        &y[..nq],
        &y[nq..],
        &HubInput::torque(torque),
    )
    .as_slice()
    .to_vec();
    let mut x = y[..nq].to_vec();
    let mut xd = y[nq..].to_vec();
    let mut xdd = acc;
    for v in [&mut x, &mut xd, &mut xdd] {
        v[3] = 0.0;
        v[4] = 0.0;
    }
    let r = inverse_dynamics(model, &mut ws, &x, &xd, &xdd, &HubInput::zero())[3];
    -r / model.link().constants().v.stiffness[(0, 0)]
}

#[test]
fn fifteen_degree_roll_excites_p1_quasi_statically() {
    // Reference: at ζ_L = 15° p₁ is driven by −aα₁θ̈ (plus the small centrifugal ab θ̇² coupling), far below
    // its natural frequency f_v1 = 22.85 Hz, so it follows the quasi-static deflection −r_p/K_v (error of
    // order (f_drive/f_v1)² plus the residual free oscillation); and it is proportional to sin ζ_L for small
    // angles (docs/model.md §5.6, §8.16). The torque pulse is released at t = 1 s, so the drive keeps θ̈ ≠ 0.
    let run = |roll: f64, tf: f64| {
        let model = rig(roll);
        let ys = simulate_torque(&model, vec![0.0; 10], tf, 400);
        (model, ys)
    };
    let (model, ys) = run(15f64.to_radians(), 1.0);
    let torque = pulse(1.0, 1.0);
    let mut p_max: f64 = 0.0;
    let mut dev: f64 = 0.0;
    for (t, y) in linspace(1.0, 400).iter().zip(&ys) {
        let qs = quasi_static_p1(&model, y, torque(*t));
        p_max = p_max.max(y[3].abs());
        dev = dev.max((y[3] - qs).abs());
    }
    // Measured: max |p1| = 2.68e-4 m over the pulse; max |p1 − p1_qs| = 1.9e-6 m = 0.72 % of it.
    assert!(p_max > 1e-5, "max |p1| = {p_max}");
    assert!(
        dev < 0.01 * p_max,
        "max |p1 − p1_qs| = {dev:e}, max |p1| = {p_max:e}"
    );
    // Linear in sin ζ_L for small ζ_L: max|p1| at 0.02 rad is twice that at 0.01 rad to O(ζ_L²).
    let peak = |roll: f64| {
        run(roll, 1.0)
            .1
            .iter()
            .fold(0.0f64, |m, y| m.max(y[3].abs()))
    };
    let (p1, p2) = (peak(0.01), peak(0.02));
    let ratio = p2 / p1;
    let want = 0.02f64.sin() / 0.01f64.sin();
    // Measured: 1.99977 against sin(0.02)/sin(0.01) = 1.99990, a difference of 1.3e-4 (O(ζ_L²) = 4e-4).
    assert!(
        (ratio - want).abs() < 4e-4,
        "ratio {ratio}, sin ratio {want}"
    );
}

// ---------------------------------------------------------------------------------------------------
// 6. 3-D base motion
// ---------------------------------------------------------------------------------------------------

#[test]
fn base_motion_component_equals_hub_link_modal_rows() {
    // Reference: docs/model.md §6.2: the general link PDEs reduce to §2.6 for ω = θ̇_b n, ω̇ = θ̈_b n, n⁽³⁾ =
    // [0, sin ζ_L, cos ζ_L] (docs/model.md §6.2-§6.3), with the base acceleration in g = g_eff⁽³⁾. So
    // `modal_bias_forces` must equal the HubLink's modal rows M_mθ θ̈ + h_m − Q_m (= the modal part of
    // inverse dynamics with ẍ_m = 0) to rounding, at random states, rolls, tilts, base accelerations and
    // tip wrenches, with a payload with rotary inertia, a hub offset, damping and unequal mode counts.
    let mut rng = Rng::new(0x5eed);
    for draw in 0..40 {
        let (nw, nv) = [(3, 2), (2, 3), (4, 4), (1, 2)][draw % 4];
        let roll = rng.uniform(-PI, PI);
        let tilt = rng.uniform(-0.5, 0.5);
        let gravity = [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), -9.81];
        let link = FlexibleLink::new(
            LinkParams::paper_rig()
                .with_modes(nw, nv)
                .with_hub_offset(0.05)
                .with_axisymmetric_payload(0.12, 3e-4, 1e-4)
                .with_damping(ModalDamping::Uniform(0.02), ModalDamping::Uniform(0.01)),
        )
        .unwrap();
        let model = HubLink::new(
            link.clone(),
            HubParams {
                inertia: 0.05,
                viscous_friction: 0.1,
                coulomb_friction: 0.05,
                roll,
                tilt,
                gravity,
                ..HubParams::default()
            },
        )
        .unwrap();
        let nq = model.nq();
        let (x, xd) = rng.hub_state(nq, 0.05);
        let theta_dd = rng.uniform(-5.0, 5.0);
        let input = HubInput {
            torque: rng.uniform(-1.0, 1.0),
            base_acceleration: rng.vec3(3.0),
            tip_force: rng.vec3(2.0),
            tip_moment: rng.vec3(0.5),
        };
        let d = base_motion_against_hub(&model, &x, &xd, theta_dd, &input);
        assert!(d < 1e-12, "draw {draw}: relative difference {d:e}");
    }
}

/// The Jacobi-integral link of docs/model.md §8.17: ρA = 0.3 kg/m, EI_z = 2, EI_y = 5 N·m², L = 1.2 m,
/// h = 0.15 m, payload 0.25 kg with J_p = 3e-3 kg·m², 3 + 3 modes, no damping.
fn jacobi_link() -> FlexibleLink {
    FlexibleLink::new(
        LinkParams::new(1.2, 1.0, 0.3, Section::general(1.0, 5.0, 2.0))
            .with_modes(3, 3)
            .with_hub_offset(0.15)
            .with_axisymmetric_payload(0.25, 3e-3, 1e-3),
    )
    .unwrap()
}

/// Relative drift max|H(t) − H(0)| / max|H| of H = ½ẋᵀMẋ + ½xᵀK_s x − fᵀx along the sampled states.
fn jacobi_drift(ys: &[Vec<f64>], m: &DMatrix<f64>, ks: &DMatrix<f64>, f: &DVector<f64>) -> f64 {
    let n = f.len();
    let hs: Vec<f64> = ys
        .iter()
        .map(|y| {
            let x = DVector::from_column_slice(&y[..n]);
            let v = DVector::from_column_slice(&y[n..]);
            0.5 * v.dot(&(m * &v)) + 0.5 * x.dot(&(ks * &x)) - f.dot(&x)
        })
        .collect();
    let scale = hs.iter().fold(0.0f64, |a, h| a.max(h.abs()));
    hs.iter().fold(0.0f64, |a, h| a.max((h - hs[0]).abs())) / scale
}

/// A linear modal system M ẍ + G ẋ + K x = f as an ODE (for the mutation check).
struct Linear {
    minv: DMatrix<f64>,
    g: DMatrix<f64>,
    k: DMatrix<f64>,
    f: DVector<f64>,
}

impl ODE<f64, Vec<f64>> for Linear {
    fn diff(&self, _t: f64, y: &Vec<f64>, dydt: &mut Vec<f64>) {
        let n = self.f.len();
        let x = DVector::from_column_slice(&y[..n]);
        let v = DVector::from_column_slice(&y[n..]);
        let a = &self.minv * (&self.f - &self.g * &v - &self.k * &x);
        dydt[..n].copy_from_slice(&y[n..]);
        dydt[n..].copy_from_slice(a.as_slice());
    }
}

#[test]
fn jacobi_integral_is_conserved_under_constant_3d_rotation() {
    // Reference: for constant ω (including the spin ω₁ about the link axis) and constant g parallel to ω
    // (so that gravity is steady in the rotating frame), the modal equations are M ẍ + G ẋ + K x = f with
    // G skew (gyroscopic 2ω₁M_t) and K symmetric, so the Jacobi integral H = ½ẋᵀMẋ + ½xᵀKx − fᵀx is
    // conserved (docs/model.md §8.17, ω = [1.3, 0.7, −0.9] rad/s, g = 2ω/|ω|, F = [0.4, 0.1, −0.2] N,
    // M = [0.07, 0.05, 0.03] N·m). K, G, f are read from the model by duals of `modal_bias_forces`; the
    // trajectory is the model's own `modal_forward_dynamics` (DOP853, rtol 1e-12, atol 1e-13). Measured drift
    // 1.6e-10 over 10 s; with the gyroscopic term made symmetric (one sign flipped) H drifts by 1.0 (relative).
    let link = jacobi_link();
    let omega = Vector3::new(1.3, 0.7, -0.9);
    let base = BaseMotion {
        angular_velocity: omega,
        angular_acceleration: Vector3::zeros(),
        gravity: omega * (2.0 / omega.norm()),
    };
    let tip = TipLoad {
        force: Vector3::new(0.4, 0.1, -0.2),
        moment: Vector3::new(0.07, 0.05, 0.03),
    };
    let n = 6;
    let zero = vec![0.0; n];
    let (k, g, h0) = linearise_modal(&link, &base, &tip, &zero, &zero);
    let f = -h0;
    // Structure: G skew and nonzero (spin ω₁ ≠ 0), K symmetric.
    assert!((&g + g.transpose()).amax() < 1e-15 * g.amax() && g.amax() > 0.1);
    assert!((&k - k.transpose()).amax() < 1e-14 * k.amax());
    let ks = (&k + k.transpose()) * 0.5;
    let mq = &link.constants().w.modal_mass;
    let mut m = DMatrix::zeros(n, n);
    m.view_mut((0, 0), (3, 3)).copy_from(&block(mq, 0, 3));
    m.view_mut((3, 3), (3, 3)).copy_from(&block(mq, 0, 3));
    let mut y0 = vec![0.0; 2 * n];
    y0[0] = 0.05; // q1
    y0[3] = -0.02; // p1
    y0[n + 1] = 0.3; // q̇2
    let times = linspace(10.0, 400);
    let ode = ModalOde::new(&link, base, tip);
    let ys = integrate(&ode, y0.clone(), &times, 1e-12, 1e-13);
    let drift = jacobi_drift(&ys, &m, &ks, &f);
    assert!(drift <= 1e-9, "Jacobi integral drift {drift:e}");
    // The check can fail: the same system with the gyroscopic coupling made symmetric (the sign of the
    // 2ω₁M_t ṗ term of the w rows flipped) does not conserve H.
    let mut g_mut = g.clone();
    for i in 0..3 {
        for j in 3..6 {
            g_mut[(i, j)] = -g_mut[(i, j)];
        }
    }
    let mutated = Linear {
        minv: m.clone().try_inverse().unwrap(),
        g: g_mut,
        k: k.clone(),
        f: f.clone(),
    };
    let ys_mut = integrate(&mutated, y0, &times, 1e-12, 1e-13);
    let drift_mut = jacobi_drift(&ys_mut, &m, &ks, &f);
    assert!(drift_mut > 1e-4, "mutated drift {drift_mut:e}");
}

// ---------------------------------------------------------------------------------------------------
// 7. The paper's published form
// ---------------------------------------------------------------------------------------------------

fn paper_case(mp: f64, roll: f64) -> (FlexibleLink, HubLink) {
    let link = FlexibleLink::new(
        LinkParams::paper_rig()
            .with_modes(3, 3)
            .with_hub_offset(0.05)
            .with_payload(mp, 0.0)
            .with_damping(ModalDamping::Uniform(0.02), ModalDamping::Uniform(0.01)),
    )
    .unwrap();
    let model = HubLink::new(
        link.clone(),
        HubParams {
            inertia: 0.05,
            roll,
            ..HubParams::default()
        },
    )
    .unwrap();
    (link, model)
}

/// Paper and corrected modal accelerations at a random state, with θ̈ an input; g_x = 0 and F_x = 0
/// (the paper has neither the axial gravity nor the axial force stiffness) and no tip moment.
fn paper_vs_corrected(mp: f64, rng: &mut Rng) -> (Vec<f64>, Vec<f64>) {
    let roll = rng.uniform(-1.0, 1.0);
    let (link, model) = paper_case(mp, roll);
    let paper = PaperModalForm::new(&link, roll).unwrap();
    let nq = model.nq();
    let (x, xd) = rng.hub_state(nq, 0.05);
    let theta_dd = rng.uniform(-5.0, 5.0);
    // ζ_A = 0 and a vertical base acceleration keep g⁽³⁾ = [0, g_y, g_z].
    let input = HubInput {
        base_acceleration: Vector3::new(0.0, 0.0, rng.uniform(-3.0, 3.0)),
        tip_force: Vector3::new(0.0, rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)),
        ..HubInput::zero()
    };
    let g3 = link_frame_gravity(
        roll,
        0.0,
        x[0],
        model.hub().gravity,
        &input.base_acceleration,
    );
    assert!(g3[0].abs() < 1e-15);
    let mut ws = HubWorkspace::<f64>::new(&model);
    let (acc, _) = prescribed_hub_dynamics(&model, &mut ws, &x, &xd, &theta_dd, &input);
    let corrected = acc.as_slice()[1..].to_vec();
    let mut scratch = vec![0.0; nq - 1];
    let mut out = vec![0.0; nq - 1];
    paper.accelerations(
        &xd[0],
        &theta_dd,
        &x[1..],
        &xd[1..],
        &g3,
        &input.tip_force,
        &Vector3::zeros(),
        &mut scratch,
        &mut out,
    );
    (out, corrected)
}

#[test]
fn paper_form_equals_corrected_form_without_payload() {
    // Reference: the paper's errors (docs/model.md §3, §7: mass matrix I − G, H = diag(1 + Σβ), κ's payload term,
    // β's sign, the tip-moment sign) all vanish for m_p = 0 and no tip moment, so eqs. (23)-(24) as printed
    // equal the corrected modal rows with θ̈ as input (the rig of the experiments).
    let mut rng = Rng::new(7);
    for _ in 0..20 {
        let (paper, corrected) = paper_vs_corrected(0.0, &mut rng);
        let d = rel_diff(&paper, &corrected);
        assert!(d < 1e-12, "relative difference {d:e}");
    }
}

#[test]
fn paper_form_with_payload_has_mass_matrix_i_minus_g() {
    // Reference: docs/model.md §3, §7: with a payload the paper's eq. (23) has "+G q̈" on the right, i.e. the mass
    // matrix (I − G); the Lagrangian gives (I + G), G = (m_p/μ)φ(L)φ(L)ᵀ. At rest, driven by θ̈ alone, both
    // forms have the same right-hand side bα θ̈ (q rows) and −aα θ̈ (p rows), so (I − G)q̈_paper =
    // (I + G)q̈_corrected = bαθ̈ exactly, and the accelerations differ.
    let mp = 0.1;
    let roll = 0.3;
    let (link, model) = paper_case(mp, roll);
    let paper = PaperModalForm::new(&link, roll).unwrap();
    let c = link.constants();
    let n = 3;
    let gm = block(&c.w.g(), 0, n);
    let ident = DMatrix::<f64>::identity(n, n);
    let alpha = c.w.alpha().rows(0, n).into_owned();
    let (a, b) = roll.sin_cos();
    let theta_dd = 2.0;
    let z = vec![0.0; 2 * n];
    let mut scratch = z.clone();
    let mut out = z.clone();
    paper.accelerations(
        &0.0,
        &theta_dd,
        &z,
        &z,
        &Vector3::zeros(),
        &Vector3::zeros(),
        &Vector3::zeros(),
        &mut scratch,
        &mut out,
    );
    let free = HubLink::new(
        link.clone(),
        HubParams {
            gravity: [0.0; 3],
            ..*model.hub()
        },
    )
    .unwrap();
    let mut ws = HubWorkspace::<f64>::new(&free);
    let zq = vec![0.0; free.nq()];
    let (acc, _) = prescribed_hub_dynamics(&free, &mut ws, &zq, &zq, &theta_dd, &HubInput::zero());
    let qc = acc.rows(1, n).into_owned();
    let pc = acc.rows(1 + n, n).into_owned();
    let qp = DVector::from_column_slice(&out[..n]);
    let pp = DVector::from_column_slice(&out[n..]);
    let rhs_q = &alpha * (b * theta_dd);
    let rhs_p = &alpha * (-a * theta_dd);
    let tol = 1e-12 * rhs_q.amax();
    assert!(((&ident - &gm) * &qp - &rhs_q).amax() < tol);
    assert!(((&ident - &gm) * &pp - &rhs_p).amax() < tol);
    assert!(((&ident + &gm) * &qc - &rhs_q).amax() < tol);
    assert!(((&ident + &gm) * &pc - &rhs_p).amax() < tol);
    assert!(rel_diff(qp.as_slice(), qc.as_slice()) > 1e-2);
    // And at general states the two forms differ (H, κ, β and the mass matrix all change).
    let mut rng = Rng::new(11);
    for _ in 0..5 {
        let (paper, corrected) = paper_vs_corrected(mp, &mut rng);
        assert!(rel_diff(&paper, &corrected) > 1e-3);
    }
}

#[test]
fn prescribed_hub_and_torque_driven_agree_along_a_manoeuvre() {
    // Reference: the cascade form (θ̈ prescribed, modal rows of eq. (23)) and the full system are the same
    // equations: prescribing the θ̈(t) of a torque-driven run reproduces its modal response, and the
    // torque returned by prescribed_hub_dynamics is the applied one (docs/model.md §4.6).
    let model = rig(0.26);
    let nq = model.nq();
    let torque = pulse(1.0, 1.0);
    let times = linspace(1.0, 50);
    let ys = integrate(
        &TorqueDriven::new(&model, &torque),
        vec![0.0; 2 * nq],
        &times,
        1e-12,
        1e-12,
    );
    let mut ws = HubWorkspace::<f64>::new(&model);
    for (t, y) in times.iter().zip(&ys) {
        let acc = forward_dynamics(
            &model,
            &mut ws,
            &y[..nq],
            &y[nq..],
            &HubInput::torque(torque(*t)),
        )
        .as_slice()
        .to_vec();
        let (acc2, t_req) = prescribed_hub_dynamics(
            &model,
            &mut ws,
            &y[..nq],
            &y[nq..],
            &acc[0],
            &HubInput::zero(),
        );
        assert!(rel_diff(&acc, acc2.as_slice()) < 1e-12);
        assert!((t_req - torque(*t)).abs() < 1e-12);
    }
}
