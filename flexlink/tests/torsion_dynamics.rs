//! The twisting link's equations are the Lagrange equations of one energy (docs/model.md §9): the base-motion
//! rows equal the hub link's modal rows, energy and the hub's angular momentum are conserved in free
//! motion, the Jacobi integral under a steady 3-D rotation with spin about the link axis, and the free
//! elbow roll (a rotor turning the link about its own axis) conserves energy and its angular momentum
//! about that axis when composed from the modal rows and the sections' polar momentum, as a chain composes
//! them. Integration: DOP853 of `differential-equations` 0.7.

mod validation_common;

use differential_equations::prelude::ODE;
use flexlink::{
    BaseMotion, BasisKind, Corrections, FlexibleLink, HubInput, HubLink, HubParams, HubWorkspace,
    LinkParams, ModalDamping, ModalWorkspace, Plane, Section, TipLoad, dissipated_power,
    forward_dynamics, hub_angular_momentum, inverse_dynamics, kinetic_energy, modal_bias_forces,
    polar_momentum, potential_energy,
};
use nalgebra::{DMatrix, DVector, Vector3};
use std::cell::RefCell;
use std::f64::consts::PI;
use validation_common::{
    ModalOde, Rng, base_motion_against_hub, dop853_states, linearise_modal, linspace,
};

/// The rig's aluminium strip (1.2 m × 40 × 2 mm, E = 70 GPa, G = 26 GPa, ρ = 2700 kg/m³; GJ = 2.7 N·m²,
/// soft enough in twist for an explicit integrator) with a 0.1 kg payload whose centre of mass is off the
/// tip point in all three directions.
fn strip(modes: (usize, usize, usize), basis: BasisKind, corrections: Corrections) -> LinkParams {
    let (nw, nv, nt) = modes;
    let p = LinkParams::paper_rig()
        .with_modes(nw, nv)
        .with_torsion(nt, 2.6e10)
        .with_hub_offset(0.05)
        .with_axisymmetric_payload(0.1, 2e-5, 1e-5)
        .with_payload_offset([0.01, -0.02, 0.03])
        .with_corrections(corrections);
    match basis {
        BasisKind::ClampedTipMass => p.with_basis(BasisKind::ClampedTipMass),
        _ => p,
    }
}

/// An aluminium bar 0.9 m × 10 × 20 mm (E = 70 GPa, G = 26 GPa, ρ = 2700 kg/m³) that bends in both planes
/// and twists, carrying a payload whose centre of mass is off the tip point in all three directions.
fn twisting_link(
    modes: (usize, usize, usize),
    basis: BasisKind,
    corrections: Corrections,
) -> LinkParams {
    let (nw, nv, nt) = modes;
    let p = LinkParams::new(0.9, 7e10, 2700.0, Section::rectangle(0.01, 0.02))
        .with_modes(nw, nv)
        .with_torsion(nt, 2.6e10)
        .with_hub_offset(0.05)
        .with_axisymmetric_payload(0.3, 2e-4, 1.5e-4)
        .with_payload_offset([0.02, -0.03, 0.04])
        .with_corrections(corrections);
    match basis {
        BasisKind::ClampedTipMass => p.with_basis(BasisKind::ClampedTipMass),
        _ => p,
    }
}

#[test]
fn base_motion_rows_equal_the_hub_links_modal_rows_with_twist_and_offset_payload() {
    // Reference: docs/model.md §6.3, §9: for ω = θ̇_b n and ω̇ = θ̈_b n the base-motion component and the hub
    // link are the same Lagrangian, so `modal_bias_forces` equals the modal rows M_ηθ θ̈ + h_η − Q_η of the
    // hub link's inverse dynamics at η̈ = 0 (the hub column of M is state-dependent), to rounding, at
    // random states, rolls, tilts, base accelerations and tip wrenches, with damping, both bases and
    // correction shapes.
    let mut rng = Rng::new(0x7a15);
    for draw in 0..24 {
        let modes = [(3, 2, 2), (2, 3, 1), (2, 2, 3), (1, 1, 2)][draw % 4];
        let basis = [BasisKind::ClampedFree, BasisKind::ClampedTipMass][draw % 2];
        let corr = if draw % 3 == 0 {
            Corrections::tip()
        } else {
            Corrections::none()
        };
        let link = FlexibleLink::new(
            twisting_link(modes, basis, corr)
                .with_damping(ModalDamping::Uniform(0.02), ModalDamping::Uniform(0.01))
                .with_torsion_damping(ModalDamping::Uniform(0.03)),
        )
        .unwrap();
        let (roll, tilt) = (rng.uniform(-PI, PI), rng.uniform(-0.5, 0.5));
        let gravity = [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), -9.81];
        let model = HubLink::new(
            link.clone(),
            HubParams {
                inertia: 0.05,
                viscous_friction: 0.1,
                roll,
                tilt,
                gravity,
                ..HubParams::default()
            },
        )
        .unwrap();
        let nq = model.nq();
        let (x, xd) = rng.hub_state(nq, 0.02);
        let theta_dd = rng.uniform(-5.0, 5.0);
        let input = HubInput {
            torque: 0.0,
            base_acceleration: rng.vec3(3.0),
            tip_force: rng.vec3(2.0),
            tip_moment: rng.vec3(0.5),
        };
        let d = base_motion_against_hub(&model, &x, &xd, theta_dd, &input);
        assert!(d < 1e-12, "draw {draw}: relative difference {d:e}");
    }
}

#[test]
fn inverse_dynamics_undoes_forward_dynamics_and_m_is_the_hessian_of_t() {
    // Reference: M ẍ + h = Q (docs/model.md §4.5, §9): τ(FD(x, ẋ, T)) = [T, 0]; and T = ½ẋᵀMẋ, with M
    // symmetric (exactly) and positive definite, at states with the state-dependent hub row.
    let mut rng = Rng::new(0xfd1d);
    for draw in 0..16 {
        let link = FlexibleLink::new(twisting_link(
            [(3, 2, 2), (2, 2, 3)][draw % 2],
            BasisKind::ClampedFree,
            Corrections::none(),
        ))
        .unwrap();
        let model = HubLink::new(
            link,
            HubParams {
                inertia: 0.02,
                roll: rng.uniform(-PI, PI),
                tilt: rng.uniform(-0.3, 0.3),
                ..HubParams::default()
            },
        )
        .unwrap();
        let nq = model.nq();
        let mut x = rng.vec(nq, 0.01);
        x[0] = rng.uniform(-PI, PI);
        let xd = rng.vec(nq, 0.5);
        let input = HubInput {
            torque: rng.uniform(-1.0, 1.0),
            base_acceleration: rng.vec3(1.0),
            tip_force: rng.vec3(1.0),
            tip_moment: rng.vec3(0.2),
        };
        let mut ws = HubWorkspace::<f64>::new(&model);
        let xdd = forward_dynamics(&model, &mut ws, &x, &xd, &input).clone();
        let m = ws.mass.clone();
        let tau = inverse_dynamics(&model, &mut ws, &x, &xd, xdd.as_slice(), &input).clone();
        for i in 0..nq {
            let scale = (0..nq).map(|k| (m[(i, k)] * xdd[k]).abs()).sum::<f64>()
                + ws.bias[i].abs()
                + ws.forces[i].abs()
                + input.torque.abs();
            let want = if i == 0 { input.torque } else { 0.0 };
            assert!(
                (tau[i] - want).abs() <= 1e-12 * scale,
                "draw {draw}, row {i}: {}",
                tau[i]
            );
            for k in 0..nq {
                assert_eq!(m[(i, k)], m[(k, i)], "M not symmetric at ({i}, {k})");
            }
        }
        assert!(m.clone().cholesky().is_some(), "M not positive definite");
        let v = DVector::from_column_slice(&xd);
        let t = kinetic_energy(&model, &mut ws, &x, &xd);
        assert!((t - 0.5 * v.dot(&(&m * &v))).abs() < 1e-13 * t);
    }
}

/// The torque-free hub link as an ODE, y = [x, ẋ, W] with W' = −dissipated power.
struct FreeHub<'a> {
    model: &'a HubLink,
    ws: RefCell<HubWorkspace<f64>>,
}

impl ODE<f64, Vec<f64>> for FreeHub<'_> {
    fn diff(&self, _t: f64, y: &Vec<f64>, dydt: &mut Vec<f64>) {
        let nq = self.model.nq();
        let (x, xd) = (&y[..nq], &y[nq..2 * nq]);
        let mut ws = self.ws.borrow_mut();
        let xdd = forward_dynamics(self.model, &mut ws, x, xd, &HubInput::zero());
        dydt[..nq].copy_from_slice(xd);
        dydt[nq..2 * nq].copy_from_slice(xdd.as_slice());
        dydt[2 * nq] = -dissipated_power(self.model, xd);
    }
}

/// max_t |f(t) − f(0)| / scale.
fn drift(f: &[f64], scale: f64) -> f64 {
    f.iter().map(|v| (v - f[0]).abs()).fold(0.0, f64::max) / scale
}

#[test]
fn free_hub_link_with_twist_conserves_energy_and_hub_momentum() {
    // Reference: docs/model.md §4.7, §9: with no torque, damping or tip loads E = T + V is conserved, and
    // with gravity along the (untilted) axis or none θ_b is cyclic and p_θ = ∂T/∂θ̇_b is conserved; with
    // twist damping the energy falls by exactly the dissipated work (dissipated_power includes ṙᵀD_tṙ).
    // The link twists and carries an offset payload; the hub spins at 4 rad/s with roll 15°.
    for (damping, gravity) in [
        (0.0, [0.0, 0.0, 0.0]),
        (0.0, [0.0, 0.0, -9.81]),
        (0.02, [0.0, 0.0, -9.81]),
    ] {
        let link = FlexibleLink::new(
            strip((3, 3, 3), BasisKind::ClampedFree, Corrections::none())
                .with_torsion_damping(ModalDamping::Uniform(damping)),
        )
        .unwrap();
        let model = HubLink::new(
            link,
            HubParams {
                inertia: 0.05,
                roll: 15f64.to_radians(),
                gravity,
                ..HubParams::default()
            },
        )
        .unwrap();
        let nq = model.nq();
        let mut y0 = vec![0.0; 2 * nq + 1];
        y0[nq] = 4.0;
        y0[1] = 0.004;
        y0[1 + 3] = -0.002;
        let o = 1 + model.link().modes_w() + model.link().modes_v();
        y0[o] = 0.01; // r1
        y0[nq + o + 1] = 0.5; // ṙ2
        let ode = FreeHub {
            model: &model,
            ws: RefCell::new(HubWorkspace::new(&model)),
        };
        let times = linspace(0.5, 100);
        let ys = dop853_states(&ode, y0, &times);
        let mut ws = HubWorkspace::<f64>::new(&model);
        let (mut e, mut p, mut t) = (vec![], vec![], vec![]);
        for y in &ys {
            let (x, xd) = (&y[..nq], &y[nq..2 * nq]);
            let k = kinetic_energy(&model, &mut ws, x, xd);
            e.push(k + potential_energy(&model, &mut ws, x, &Vector3::zeros()) - y[2 * nq]);
            p.push(hub_angular_momentum(&model, &mut ws, x, xd));
            t.push(k);
        }
        let scale = t.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let (de, dp) = (drift(&e, scale), drift(&p, p[0].abs()));
        let twist_max = ys
            .iter()
            .map(|y| flexlink::tip_twist(model.link(), &y[1..nq]).abs())
            .fold(0.0, f64::max);
        println!(
            "ζ = {damping}, g = {gravity:?}: drift E {de:.2e}, p_θ {dp:.2e}; max tip twist {twist_max:.3e} rad, \
             dissipated {:.3e} J",
            -ys.last().unwrap()[2 * nq]
        );
        assert!(de < 1e-9, "energy drift {de:e}");
        assert!(dp < 1e-9, "momentum drift {dp:e}");
        assert!(twist_max > 1e-3, "the link must twist");
        // The kinetic energy swings by a good part of the initial deformation energy.
        let x0 = &ys[0][..nq];
        let mut rigid = x0.to_vec();
        rigid[1..].fill(0.0);
        let zero = Vector3::zeros();
        let deformation = potential_energy(&model, &mut ws, x0, &zero)
            - potential_energy(&model, &mut ws, &rigid, &zero);
        let swing = drift(&t, 1.0);
        assert!(
            swing > 0.1 * deformation.abs(),
            "energy must be exchanged: {swing:e} of {deformation:e}"
        );
    }
}

#[test]
fn jacobi_integral_is_conserved_under_steady_rotation_with_spin_about_the_link_axis() {
    // Reference: docs/model.md §8.17, §9: for constant ω with spin ω₁ ≠ 0 and constant g parallel to ω the
    // modal equations of the twisting link with an offset payload are M η̈ + G η̇ + K η = f with G skew and
    // K symmetric (read by duals of `modal_bias_forces`), and H = ½η̇ᵀMη̇ + ½ηᵀKη − fᵀη is conserved along
    // the model's own `modal_forward_dynamics` (DOP853, rtol 1e-12).
    let link = FlexibleLink::new(twisting_link(
        (3, 3, 2),
        BasisKind::ClampedTipMass,
        Corrections::none(),
    ))
    .unwrap();
    let omega = Vector3::new(2.5, 0.7, -0.9);
    let base = BaseMotion {
        angular_velocity: omega,
        angular_acceleration: Vector3::zeros(),
        gravity: omega * (2.0 / omega.norm()),
    };
    let tip = TipLoad {
        force: Vector3::new(0.4, 0.1, -0.2),
        moment: Vector3::new(0.03, 0.05, 0.03),
    };
    let n = link.modal_coordinates();
    let zero = vec![0.0; n];
    let (k, g, h0) = linearise_modal(&link, &base, &tip, &zero, &zero);
    let f = -h0;
    assert!(
        (&g + g.transpose()).amax() < 1e-13 * g.amax() && g.amax() > 1e-3,
        "G skew"
    );
    assert!(
        (&k - k.transpose()).amax() < 1e-12 * k.amax(),
        "K symmetric"
    );
    // The twist rows are coupled to bending by the spin and the offset (G, K off-diagonal blocks).
    let o = n - 2;
    assert!(k.view((0, o), (o, 2)).amax() > 0.0 && g.view((0, o), (o, 2)).amax() > 0.0);
    let m = link.coupled_modal_mass().unwrap().clone();
    let mut y0 = vec![0.0; 2 * n];
    y0[0] = 0.01;
    y0[3] = -0.005;
    y0[o] = 0.02;
    y0[n + 1] = 0.3;
    let ode = ModalOde::new(&link, base, tip);
    let ys = dop853_states(&ode, y0, &linspace(0.5, 100));
    let hs: Vec<f64> = ys
        .iter()
        .map(|y| {
            let x = DVector::from_column_slice(&y[..n]);
            let v = DVector::from_column_slice(&y[n..]);
            0.5 * v.dot(&(&m * &v)) + 0.5 * x.dot(&(&k * &x)) - f.dot(&x)
        })
        .collect();
    let scale = hs.iter().fold(0.0f64, |a, h| a.max(h.abs()));
    let d = drift(&hs, scale);
    println!("Jacobi integral drift {d:.2e}");
    assert!(d < 1e-9, "Jacobi integral drift {d:e}");
}

/// The free elbow roll: a rotor of inertia J_R about the link axis x₃ through O carries a bare twisting
/// beam (no payload, as a chain's beams are), under an axial gravity g_x. Coordinates y = [φ, η]; the
/// beam's frame turns with ω = [φ̇, 0, 0]. The roll row is d/dt ∂T/∂φ̇ = 0 with
/// ∂T/∂φ̇ = (J_R + I_xx(η))φ̇ + h_x(η, η̇), I_xx and h_x the beam's inertia about its axis and relative
/// momentum: ∫m(w² + v²) and ∫m(w v̇ − v ẇ) (docs/model.md §6.6) plus the sections' polar terms
/// (`polar_momentum`). The modal rows are `modal_bias_forces` at ω̇ = [φ̈, 0, 0].
struct ElbowRoll<'a> {
    link: &'a FlexibleLink,
    rotor: f64,
    gx: f64,
    ws: RefCell<ModalWorkspace<f64>>,
}

impl ElbowRoll<'_> {
    fn base(&self, rate: f64, acc: f64) -> BaseMotion<f64> {
        BaseMotion {
            angular_velocity: Vector3::new(rate, 0.0, 0.0),
            angular_acceleration: Vector3::new(acc, 0.0, 0.0),
            gravity: Vector3::new(self.gx, 0.0, 0.0),
        }
    }
    /// ∫m(w² + v²), ∫m(w v̇ − v ẇ) and their rates at η̈ = 0 (the bending part of I_xx and h_x).
    fn bending(&self, eta: &[f64], etad: &[f64]) -> (f64, f64, f64, DVector<f64>) {
        let k = self.link.constants();
        let (nw, nv) = (self.link.modes_w(), self.link.modes_v());
        let (q, p) = (
            DVector::from_column_slice(&eta[..nw]),
            DVector::from_column_slice(&eta[nw..nw + nv]),
        );
        let (qd, pd) = (
            DVector::from_column_slice(&etad[..nw]),
            DVector::from_column_slice(&etad[nw..nw + nv]),
        );
        let (mw, mv, mwv) = (
            &k.w.mass_translational,
            &k.v.mass_translational,
            &k.mass_translational_wv,
        );
        let ixx = q.dot(&(mw * &q)) + p.dot(&(mv * &p));
        let ixx_dot = 2.0 * (q.dot(&(mw * &qd)) + p.dot(&(mv * &pd)));
        let hx = q.dot(&(mwv * &pd)) - p.dot(&(mwv.transpose() * &qd));
        // ∂h_x/∂η̇: [−M_t^wv p; M_t^vw q; 0].
        let mut d = DVector::zeros(eta.len());
        d.rows_mut(0, nw).copy_from(&(-(mwv * &p)));
        d.rows_mut(nw, nv).copy_from(&(mwv.transpose() * &q));
        (ixx, ixx_dot, hx, d)
    }
    /// (∂T/∂φ̇, the mass row [J_R + I_xx, ∂h_x/∂η̇], the roll row's bias İ_xxφ̇ + ḣ_x|η̈=0).
    fn roll_row(&self, rate: f64, eta: &[f64], etad: &[f64]) -> (f64, DVector<f64>, f64) {
        let n = eta.len();
        let (ixx_b, ixx_b_dot, hx_b, d_b) = self.bending(eta, etad);
        let zero = vec![0.0; n];
        // The sections' polar momentum at (η, η̇), from the products the modal rows form.
        let polar = |etad: &[f64]| {
            let mut ws = ModalWorkspace::new(self.link);
            let base = self.base(0.0, 0.0);
            modal_bias_forces(self.link, &mut ws, &base, eta, etad, &TipLoad::zero());
            polar_momentum(self.link, &ws, eta, etad, &zero)
        };
        let pol = polar(etad);
        let mut row = DVector::zeros(n + 1);
        row[0] = self.rotor + ixx_b + pol.inertia[(0, 0)];
        for j in 0..n {
            let mut e = vec![0.0; n];
            e[j] = 1.0;
            row[1 + j] = d_b[j] + polar(&e).relative[0];
        }
        let momentum = row[0] * rate + hx_b + pol.relative[0];
        let bias = (ixx_b_dot + pol.inertia_rate[(0, 0)]) * rate + pol.relative_rate[0];
        (momentum, row, bias)
    }
    fn energy(&self, rate: f64, eta: &[f64], etad: &[f64]) -> f64 {
        let (_, row, _) = self.roll_row(rate, eta, etad);
        let (nw, nv) = (self.link.modes_w(), self.link.modes_v());
        let m = self.link.coupled_modal_mass().unwrap();
        let v = DVector::from_column_slice(etad);
        let x = DVector::from_column_slice(eta);
        let k = self.link.constants();
        let t = self.link.twist_constants().unwrap();
        let (q, p, r) = (
            x.rows(0, nw),
            x.rows(nw, nv),
            x.rows(nw + nv, x.len() - nw - nv),
        );
        let kinetic = 0.5 * row[0] * rate * rate
            + rate * row.rows(1, x.len()).dot(&v)
            + 0.5 * v.dot(&(m * &v));
        let elastic = 0.5
            * (q.dot(&(&k.w.stiffness * q))
                + p.dot(&(&k.v.stiffness * p))
                + r.dot(&(&t.stiffness * r)));
        let gravity = -self.gx
            * (k.first_moment
                - 0.5
                    * (q.dot(&(&k.w.axial_gravity_stiffness * q))
                        + p.dot(&(&k.v.axial_gravity_stiffness * p))));
        kinetic + elastic + gravity
    }
}

/// ∂h/∂ω̇₁ of `modal_bias_forces` at (η, η̇), exactly by a dual number in ω̇₁.
fn phi_dd_column(
    link: &FlexibleLink,
    base: &BaseMotion<f64>,
    eta: &[f64],
    etad: &[f64],
) -> DVector<f64> {
    use num_dual::Dual64;
    let lift = |v: &Vector3<f64>| v.map(Dual64::from);
    let mut acc = lift(&base.angular_acceleration);
    acc[0] = Dual64::new(acc[0].re, 1.0);
    let b = BaseMotion {
        angular_velocity: lift(&base.angular_velocity),
        angular_acceleration: acc,
        gravity: lift(&base.gravity),
    };
    let c = |x: &[f64]| x.iter().map(|&v| Dual64::from(v)).collect::<Vec<_>>();
    let mut ws = ModalWorkspace::<Dual64>::new(link);
    let h = modal_bias_forces(link, &mut ws, &b, &c(eta), &c(etad), &TipLoad::zero());
    DVector::from_iterator(h.len(), h.iter().map(|v| v.eps))
}

impl ODE<f64, Vec<f64>> for ElbowRoll<'_> {
    fn diff(&self, _t: f64, y: &Vec<f64>, dydt: &mut Vec<f64>) {
        let n = self.link.modal_coordinates();
        let (eta, rate, etad) = (&y[1..1 + n], y[1 + n], &y[2 + n..]);
        let mut ws = self.ws.borrow_mut();
        let tip = TipLoad::zero();
        let h0 =
            modal_bias_forces(self.link, &mut ws, &self.base(rate, 0.0), eta, etad, &tip).clone();
        let h1 =
            modal_bias_forces(self.link, &mut ws, &self.base(rate, 1.0), eta, etad, &tip).clone();
        let (_, row, bias) = self.roll_row(rate, eta, etad);
        let mut a = DMatrix::zeros(n + 1, n + 1);
        a.row_mut(0).copy_from(&row.transpose());
        a.view_mut((1, 0), (n, 1)).copy_from(&(&h1 - &h0));
        a.view_mut((1, 1), (n, n))
            .copy_from(self.link.coupled_modal_mass().unwrap());
        let mut rhs = DVector::zeros(n + 1);
        rhs[0] = -bias;
        rhs.rows_mut(1, n).copy_from(&(-&h0));
        let acc = a.lu().solve(&rhs).unwrap();
        dydt[0] = rate;
        dydt[1..1 + n].copy_from_slice(etad);
        dydt[1 + n] = acc[0];
        dydt[2 + n..].copy_from_slice(&acc.as_slice()[1..]);
    }
}

#[test]
fn free_elbow_roll_conserves_energy_and_angular_momentum_about_the_link_axis() {
    // Reference: docs/model.md §9 (what a chain composes): a rotor turning a bare twisting beam about the
    // beam's own axis, with the roll angle cyclic, conserves p_φ = ∂T/∂φ̇ and E = T + V. The modal rows'
    // response to φ̈ (read from `modal_bias_forces`) must equal the momentum's ∂h_x/∂η̇ (M symmetric), and
    // the twist is driven by ω̇₁ through ρI_p∫χ: a spin-up of the rotor twists the beam.
    let link = FlexibleLink::new(
        LinkParams::paper_rig()
            .with_modes(3, 3)
            .with_torsion(3, 2.6e10),
    )
    .unwrap();
    let n = link.modal_coordinates();
    let sys = ElbowRoll {
        link: &link,
        rotor: 2e-4,
        gx: 4.0,
        ws: RefCell::new(ModalWorkspace::new(&link)),
    };
    // Symmetry: the φ̈ column of the modal rows is the roll row's ∂h_x/∂η̇.
    let mut rng = Rng::new(0xe1b0);
    let eta = rng.vec(n, 0.01);
    let etad = rng.vec(n, 0.2);
    let tip = TipLoad::zero();
    let col = phi_dd_column(&link, &sys.base(3.0, 0.0), &eta, &etad);
    let (_, row, _) = sys.roll_row(3.0, &eta, &etad);
    let asym = (col - row.rows(1, n)).amax() / row.rows(1, n).amax();
    println!("M asymmetry between the roll row and column: {asym:.1e}");
    assert!(asym < 1e-12, "roll row and column differ by {asym:e}");
    // Free motion: the rotor spins at 20 rad/s, the beam starts bent and twisted.
    let mut y0 = vec![0.0; 2 * n + 2];
    y0[1] = 0.005;
    y0[1 + 3] = -0.004;
    y0[1 + 6] = 0.01;
    y0[1 + n] = 20.0;
    y0[2 + n + 1] = 0.3;
    let ys = dop853_states(&sys, y0, &linspace(0.5, 100));
    let (mut e, mut p) = (vec![], vec![]);
    for y in &ys {
        let (eta, rate, etad) = (&y[1..1 + n], y[1 + n], &y[2 + n..]);
        e.push(sys.energy(rate, eta, etad));
        p.push(sys.roll_row(rate, eta, etad).0);
    }
    let kin = 0.5 * sys.rotor * 400.0;
    let (de, dp) = (drift(&e, kin), drift(&p, p[0].abs()));
    let rate_change = ys
        .iter()
        .map(|y| (y[1 + n] - 20.0).abs())
        .fold(0.0, f64::max);
    println!(
        "elbow roll, 0.5 s: drift E {de:.2e}, p_φ {dp:.2e}; roll rate varies by {rate_change:.3e} rad/s"
    );
    assert!(de < 1e-9, "energy drift {de:e}");
    assert!(dp < 1e-9, "angular momentum drift {dp:e}");
    assert!(
        rate_change > 1e-4,
        "the beam must exchange momentum with the rotor"
    );
    // A spin-up twists the beam: at rest, ω̇₁ = 1 rad/s² loads the twist rows with ρI_p∫χ.
    let zero = vec![0.0; n];
    let mut ws = ModalWorkspace::<f64>::new(&link);
    let h = modal_bias_forces(&link, &mut ws, &sys.base(0.0, 1.0), &zero, &zero, &tip);
    let t = link.twist_constants().unwrap();
    for k in 0..3 {
        let want = t.polar_inertia * t.integral[k];
        assert!(
            (h[6 + k] - want).abs() < 1e-15 * want.abs().max(1e-30),
            "twist row {k}"
        );
    }
    let _ = Plane::W;
}
