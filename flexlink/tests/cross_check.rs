//! Cross-check of the single-link model against Lagrange's equations derived independently from the
//! energies.
//!
//! Reference: `tests/reference/lagrange_model.py` (derivation in `lagrange_derivation.py`), which writes
//! its numbers into `tests/reference/lagrange_model.rs` (committed; this test needs no Python). It starts
//! from the kinetic energy ½∫m|v_P|² of the displaced point [h + x + u, w, v], u = −½∫₀ˣ(w'² + v'²), in
//! the rotating, rolled and tilted frames, the tip payload's translational and rotary kinetic energy, the
//! strain energy ½∫(EI_z w''² + EI_y v''²) and the gravity potential; truncates them to second order in
//! the deflections (docs/model.md §2); and lets sympy form Lagrange's equations, with the base motion,
//! modal damping, hub friction and the virtual work of the tip loads (§4). Its mode shapes come from its
//! own boundary-value problem (clamped-free, or clamped with the payload, §3) and every spatial integral
//! from Gauss-Legendre quadrature of its own, so M(x), h(x, ẋ), Q(x), ẍ, E and p_θ below check flexlink's
//! basis, its closed-form integrals (and its quadrature route for the tip-mass basis), its modal constants
//! and its hand-derived equations of docs/model.md §4. The reference is evaluated in 40-digit arithmetic
//! and rounded to f64.
//!
//! Cases: the rig and four other links (0.6 to 2.5 m, 2 to 5 modes per plane, unequal counts, ζ_L from
//! −35° to 80°, hub offsets, payloads with and without rotary inertia), torque-driven without gravity, and
//! with gravity about a vertical or tilted axis, base acceleration, tip force and moment (M_y, M_z),
//! damping, friction, the tip-mass basis and the variant without foreshortening.

use flexlink::{
    BasisKind, FlexibleLink, HubInput, HubLink, HubParams, HubWorkspace, LinkParams, ModalDamping,
    Plane, Section, bias_forces, forward_dynamics, generalized_forces, hub_angular_momentum,
    inverse_dynamics, kinetic_energy, mass_matrix, potential_energy, prescribed_hub_dynamics,
};
use nalgebra::Vector3;

// Generated data: angles such as 45° are written out as decimals.
#[allow(dead_code, clippy::approx_constant)]
mod reference {
    include!("reference/lagrange_model.rs");
}
use reference::{CASES, GENERATOR_VERSIONS, RefBasis, RefCase, RefSection, RefState};

/// Agreement required with the reference (relative, see `rel_err`). The observed agreement is reported by
/// `cargo test --test cross_check -- --nocapture`.
const TOL: f64 = 1e-12;

fn build(case: &RefCase) -> HubLink {
    let section = match case.section {
        RefSection::Rectangle { along_y, along_z } => Section::rectangle(along_y, along_z),
        RefSection::General { area, i_y, i_z } => Section::general(area, i_y, i_z),
    };
    let basis = match case.basis {
        RefBasis::ClampedFree => BasisKind::ClampedFree,
        RefBasis::ClampedTipMass => BasisKind::ClampedTipMass,
    };
    let [m_p, j_p, j_x] = case.payload;
    let mut params = LinkParams::new(case.length, case.youngs_modulus, case.density, section)
        .with_hub_offset(case.hub_offset)
        .with_axisymmetric_payload(m_p, j_p, j_x)
        .with_modes(case.modes_w, case.modes_v)
        .with_damping(
            ModalDamping::PerMode(case.damping_w.to_vec()),
            ModalDamping::PerMode(case.damping_v.to_vec()),
        )
        .with_basis(basis);
    if !case.foreshortening {
        params = params.without_foreshortening();
    }
    let link = FlexibleLink::new(params).expect("valid link");
    HubLink::new(
        link,
        HubParams {
            inertia: case.hub_inertia,
            viscous_friction: case.viscous_friction,
            coulomb_friction: case.coulomb_friction,
            coulomb_velocity: case.coulomb_velocity,
            roll: case.roll,
            tilt: case.tilt,
            gravity: case.gravity,
        },
    )
    .expect("valid hub")
}

fn input(st: &RefState) -> HubInput<f64> {
    HubInput {
        torque: st.torque,
        base_acceleration: Vector3::from(st.base_acceleration),
        tip_force: Vector3::from(st.tip_force),
        tip_moment: Vector3::from(st.tip_moment),
    }
}

/// Entry-wise relative error max_i |a_i − b_i| / max(|b_i|, floor), with the floor 1e-9·max|b| so that
/// entries that are zero (structural zeros) or tiny (cancellations) are judged against the vector's scale.
fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let floor = (1e-9 * scale).max(f64::MIN_POSITIVE);
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / y.abs().max(floor))
        .fold(0.0, f64::max)
}

/// Error of a symmetric positive definite matrix, entry by entry against its natural scale:
/// max_ij |a_ij − b_ij| / √(b_ii b_jj) (Cauchy-Schwarz bounds |b_ij| by that; on the diagonal this is the
/// relative error). Entries that vanish by orthogonality (the modal block of the tip-mass basis) are sums of
/// terms of that size and carry their rounding, which an entry-relative measure would count as an error.
fn spd_err(a: &[f64], b: &[f64], n: usize) -> f64 {
    assert_eq!((a.len(), b.len()), (n * n, n * n));
    (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| (a[i * n + j] - b[i * n + j]).abs() / (b[i * n + i] * b[j * n + j]).sqrt())
        .fold(0.0, f64::max)
}

/// Reports the worst error per quantity and asserts each against `tol`.
struct Worst<const N: usize> {
    names: [&'static str; N],
    worst: [f64; N],
}

impl<const N: usize> Worst<N> {
    fn new(names: [&'static str; N]) -> Self {
        Self {
            names,
            worst: [0.0; N],
        }
    }
    fn check(&mut self, what: &str, errs: [f64; N], tol: f64) {
        let line: Vec<String> = self
            .names
            .iter()
            .zip(errs)
            .map(|(n, e)| format!("{n} {e:.1e}"))
            .collect();
        println!("{what}: rel. err. {}", line.join(", "));
        for ((w, e), n) in self.worst.iter_mut().zip(errs).zip(self.names) {
            *w = w.max(e);
            assert!(
                e <= tol,
                "{what}: {n} differs from the reference by {e:.2e} > {tol:.0e}"
            );
        }
    }
    fn report(&self) {
        let line: Vec<String> = self
            .names
            .iter()
            .zip(self.worst)
            .map(|(n, e)| format!("{n} {e:.1e}"))
            .collect();
        println!("worst: {}", line.join(", "));
    }
}

#[test]
fn mode_basis_matches_the_reference_boundary_value_problem() {
    // Reference: the roots λ_j of the determinant of the 4×4 boundary matrix (clamped-free, or clamped with
    // the payload's shear and moment balance at the tip), and φ_j(L), φ'_j(L) of the null vector scaled to
    // generalised mass ρAL/4 (docs/model.md §3).
    println!("reference generated with {GENERATOR_VERSIONS}");
    let mut worst = Worst::new(["λ", "φ(L)", "φ'(L)"]);
    for case in CASES {
        let model = build(case);
        let link = model.link();
        // Each plane has its own shape set; the reference's shapes are those of the plane with more modes,
        // and a plane with fewer uses the leading ones (the payload is the same tip body in both planes).
        assert_eq!(
            link.modes_w().max(link.modes_v()),
            case.lambda.len(),
            "{}: number of modes",
            case.name
        );
        for (plane, k) in [
            (Plane::W, &link.constants().w),
            (Plane::V, &link.constants().v),
        ] {
            let basis = link.basis(plane);
            let n = basis.len();
            let lambda: Vec<f64> = (0..n).map(|j| basis.lambda(j)).collect();
            worst.check(
                case.name,
                [
                    rel_err(&lambda, &case.lambda[..n]),
                    rel_err(k.tip_value.as_slice(), &case.tip_value[..n]),
                    rel_err(k.tip_slope.as_slice(), &case.tip_slope[..n]),
                ],
                TOL,
            );
        }
    }
    worst.report();
}

#[test]
fn mass_matrix_bias_forces_and_accelerations_match_the_lagrange_derivation() {
    // Reference: M = ∂²L/∂ẋ∂ẋ (compared by `spd_err`), h = the rest of d/dt ∂L/∂ẋ − ∂L/∂x + ∂R/∂ẋ
    // (+ Coulomb friction), Q from the virtual work of torque and tip loads, ẍ = M⁻¹(Q − h):
    // lagrange_model.py via lagrange_model.rs.
    let mut worst = Worst::new(["M", "h", "Q", "ẍ"]);
    for case in CASES {
        let model = build(case);
        let nq = model.nq();
        let mut ws = HubWorkspace::<f64>::new(&model);
        for (k, st) in case.states.iter().enumerate() {
            assert_eq!(st.x.len(), nq, "{}: state length", case.name);
            let u = input(st);
            let m = mass_matrix(&model, &mut ws, st.x).clone();
            // nalgebra is column-major; the reference is row-major.
            let m_rows: Vec<f64> = (0..nq)
                .flat_map(|i| (0..nq).map(move |j| (i, j)))
                .map(|(i, j)| m[(i, j)])
                .collect();
            let h = bias_forces(&model, &mut ws, st.x, st.xd, &u).clone();
            let q = generalized_forces(&model, &mut ws, st.x, st.xd, &u).clone();
            let acc = forward_dynamics(&model, &mut ws, st.x, st.xd, &u).clone();
            worst.check(
                &format!("{} state {k}", case.name),
                [
                    spd_err(&m_rows, st.mass, nq),
                    rel_err(h.as_slice(), st.bias),
                    rel_err(q.as_slice(), st.forces),
                    rel_err(acc.as_slice(), st.accel),
                ],
                TOL,
            );
        }
    }
    worst.report();
}

#[test]
fn energy_and_hub_momentum_match_the_lagrange_derivation() {
    // Reference: E = T + V relative to the base, with V = strain energy − ∫m (g − a_b)·r, and
    // p_θ = ∂T/∂θ̇, from the same energies as the equations of motion (lagrange_model.rs).
    let mut worst = Worst::new(["E", "p_θ"]);
    for case in CASES {
        let model = build(case);
        let mut ws = HubWorkspace::<f64>::new(&model);
        for (k, st) in case.states.iter().enumerate() {
            let a_b = Vector3::from(st.base_acceleration);
            let e = kinetic_energy(&model, &mut ws, st.x, st.xd)
                + potential_energy(&model, &mut ws, st.x, &a_b);
            let p = hub_angular_momentum(&model, &mut ws, st.x, st.xd);
            worst.check(
                &format!("{} state {k}", case.name),
                [rel_err(&[e], &[st.energy]), rel_err(&[p], &[st.p_theta])],
                TOL,
            );
        }
    }
    worst.report();
}

#[test]
fn inverse_and_prescribed_hub_dynamics_reproduce_the_reference_motion() {
    // Reference: the reference's ẍ solves M ẍ + h = Q, so inverse dynamics at ẍ must return the torque in
    // the hub row and zero modal forces, and with θ̈ prescribed the modal rows must return the modal part
    // of ẍ and the torque. Each residual is judged against the size of its row's terms.
    let mut worst = Worst::new(["τ", "ẍ_m", "T"]);
    for case in CASES {
        let model = build(case);
        let nq = model.nq();
        let mut ws = HubWorkspace::<f64>::new(&model);
        for (k, st) in case.states.iter().enumerate() {
            let u = input(st);
            let tau = inverse_dynamics(&model, &mut ws, st.x, st.xd, st.accel, &u).clone();
            let row_scale = |i: usize| {
                (0..nq)
                    .map(|j| (st.mass[i * nq + j] * st.accel[j]).abs())
                    .sum::<f64>()
                    + st.bias[i].abs()
                    + st.forces[i].abs()
            };
            let mut want = vec![0.0; nq];
            want[0] = st.torque;
            let e_tau = (0..nq)
                .map(|i| (tau[i] - want[i]).abs() / row_scale(i))
                .fold(0.0, f64::max);
            let (acc, torque) =
                prescribed_hub_dynamics(&model, &mut ws, st.x, st.xd, &st.accel[0], &u);
            let e_acc = rel_err(&acc.as_slice()[1..], &st.accel[1..]);
            let e_torque = (torque - st.torque).abs() / row_scale(0);
            worst.check(
                &format!("{} state {k}", case.name),
                [e_tau, e_acc, e_torque],
                TOL,
            );
        }
    }
    worst.report();
}
