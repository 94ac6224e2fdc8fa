//! The twist against closed forms and against an independent finite-element beam (docs/model.md §9):
//! cantilever torsion frequencies, the tip rotary inertia's frequency equation with the loaded and the
//! clamped-free shapes, the static tip torque, bending-torsion coupling by an offset tip body at rest, under
//! its weight, spinning about the link axis and in a turning frame (against `finite_element_beam`), typed
//! errors, and exact derivatives of the twisting hub link by dual numbers.

mod finite_element_beam;
mod validation_common;

use finite_element_beam::{FiniteElementBeam, TipBodyData, gyroscopic_frequencies};

use flexlink::{
    BaseMotion, BasisKind, Corrections, FlexibleLink, HubInput, HubLink, HubParams, HubWorkspace,
    LinkParams, Section, TipLoad, forward_dynamics, tip_twist, twist,
};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use std::f64::consts::PI;
use validation_common::{block, generalised_eigenvalues, jacobian_of, linearise_modal, seeded};

/// Aluminium bar 0.9 m × 10 × 20 mm: E = 70 GPa, G = 26 GPa, ρ = 2700 kg/m³.
const L: f64 = 0.9;
const E: f64 = 7e10;
const G: f64 = 2.6e10;
const RHO: f64 = 2700.0;

fn bar() -> LinkParams {
    LinkParams::new(L, E, RHO, Section::rectangle(0.01, 0.02))
}

/// GJ and ρI_p of the bar from its section data (I_p = I_y + I_z for the solid section).
fn torsion_data(p: &LinkParams) -> (f64, f64) {
    let s = &p.section;
    (G * s.torsion.unwrap(), RHO * (s.i_y + s.i_z))
}

/// The no-motion linear system of the link's modal coordinates: (K, M) with K = ∂h/∂η at rest, no
/// gravity and no tip load (duals of `modal_bias_forces`), and M the coupled modal mass.
fn at_rest(link: &FlexibleLink) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = link.modal_coordinates();
    let base = BaseMotion {
        angular_velocity: Vector3::zeros(),
        angular_acceleration: Vector3::zeros(),
        gravity: Vector3::zeros(),
    };
    let zero = vec![0.0; n];
    let (k, _, _) = linearise_modal(link, &base, &TipLoad::zero(), &zero, &zero);
    (k, link.coupled_modal_mass().unwrap().clone())
}

/// The twist block (K_t, M_t) of the rest system, after checking that bending and twist are uncoupled
/// (no offset tip body, no motion): the off-diagonal blocks vanish.
fn twist_block(link: &FlexibleLink) -> (DMatrix<f64>, DMatrix<f64>) {
    let (k, m) = at_rest(link);
    let (n, o) = (link.modal_coordinates(), link.modes_w() + link.modes_v());
    for a in [&k, &m] {
        let off = a.view((0, o), (o, n - o)).amax();
        assert!(
            off <= 1e-14 * a.amax(),
            "bending and twist coupled at rest: {off:e}"
        );
    }
    (block(&k, o, n - o), block(&m, o, n - o))
}

#[test]
fn cantilever_torsion_frequencies_are_exact_with_clamped_free_shapes() {
    // Reference: St-Venant torsion GJθ'' = ρI_pθ̈ of a clamped-free shaft has ω_k = (2k − 1)π/(2L)·√(GJ/ρI_p)
    // with the shapes sin((2k − 1)πx/2L) (the wave equation with θ(0) = 0, θ'(L) = 0): the shapes are the
    // exact modes, so the Ritz frequencies are exact. The
    // polar moment defaults to I_y + I_z and can be given.
    // A link that only twists (no bending modes) is the same shaft.
    for (polar, bending) in [(None, 2), (Some(3e-9), 2), (None, 0)] {
        let mut p = bar().with_modes(bending, bending).with_torsion(6, G);
        if let Some(ip) = polar {
            p = p.with_polar_moment(ip);
        }
        let (gj, rho_ip) = torsion_data(&p);
        let rho_ip = polar.map_or(rho_ip, |ip| RHO * ip);
        let link = FlexibleLink::new(p).unwrap();
        let (k, m) = twist_block(&link);
        let ev = generalised_eigenvalues(&k, &m);
        for (i, lam) in ev.iter().enumerate() {
            let want = (2 * i + 1) as f64 * PI / (2.0 * L) * (gj / rho_ip).sqrt();
            let err = (lam.sqrt() - want).abs() / want;
            println!(
                "I_p {polar:?}, {bending} bending modes: mode {}: {:.6} rad/s, error {err:.1e}",
                i + 1,
                lam.sqrt()
            );
            assert!(err < 1e-10, "mode {}: relative error {err:e}", i + 1);
            let f = link.twist_frequencies()[i];
            assert!((f - want).abs() < 1e-10 * want, "twist_frequencies[{i}]");
        }
    }
}

/// The k-th root (k ≥ 1) of βL tan βL = ratio on ((k − 1)π, (k − ½)π), by bisection; written here
/// independently of the crate's root finder.
fn tip_inertia_root(ratio: f64, k: usize) -> f64 {
    let (mut a, mut b) = ((k - 1) as f64 * PI + 1e-12, (k as f64 - 0.5) * PI - 1e-12);
    let f = |l: f64| l * l.tan() - ratio;
    assert!(f(a) < 0.0 && f(b) > 0.0);
    for _ in 0..200 {
        let c = 0.5 * (a + b);
        if f(c) < 0.0 { a = c } else { b = c }
    }
    0.5 * (a + b)
}

#[test]
fn tip_rotary_inertia_frequencies_exact_with_the_loaded_basis_and_from_above_with_clamped_free() {
    // Reference: the shaft with a rigid disc of inertia J_tip at its free end, GJθ'(L) = −J_tip θ̈(L), has
    // ω = β√(GJ/ρI_p) with βL tan βL = ρI_pL/J_tip (θ = sin βx in the tip condition). The
    // loaded basis consists of these modes, so its frequencies are exact, one shape each; the clamped-free
    // sines are admissible but do not satisfy the tip condition, so by the Rayleigh-Ritz minimax
    // principle their lowest frequency lies above the exact one and falls monotonically with more shapes.
    let (jx, jp) = (3e-3, 2e-3);
    let loaded = |nt: usize| {
        bar()
            .with_modes(1, 1)
            .with_torsion(nt, G)
            .with_axisymmetric_payload(0.5, jp, jx)
    };
    let (gj, rho_ip) = torsion_data(&loaded(1));
    let speed = (gj / rho_ip).sqrt();
    let ratio = rho_ip * L / jx;
    let exact: Vec<f64> = (1..=3)
        .map(|k| tip_inertia_root(ratio, k) / L * speed)
        .collect();
    // One loaded shape, then three.
    for nt in [1, 3] {
        let link = FlexibleLink::new(loaded(nt).with_basis(BasisKind::ClampedTipMass)).unwrap();
        let (k, m) = twist_block(&link);
        let ev = generalised_eigenvalues(&k, &m);
        for (i, lam) in ev.iter().enumerate() {
            let err = (lam.sqrt() - exact[i]).abs() / exact[i];
            println!(
                "loaded basis, n_t = {nt}: mode {}: {:.8} rad/s, error {err:.1e}",
                i + 1,
                lam.sqrt()
            );
            assert!(err < 1e-10, "loaded mode {}: relative error {err:e}", i + 1);
        }
    }
    // The same J_tip given directly instead of the payload's.
    let link = FlexibleLink::new(
        bar()
            .with_modes(1, 1)
            .with_torsion(1, G)
            .with_tip_inertia_t(jx),
    )
    .unwrap();
    assert!((link.twist_frequencies()[0] - exact[0]).abs() < 1e-10 * exact[0]);
    // Clamped-free sines: from above, monotonically.
    let mut last = f64::INFINITY;
    let mut errs = vec![];
    for nt in [1, 2, 4, 8, 16, 32] {
        let link = FlexibleLink::new(loaded(nt)).unwrap();
        let (k, m) = twist_block(&link);
        let w1 = generalised_eigenvalues(&k, &m)[0].sqrt();
        let err = (w1 - exact[0]) / exact[0];
        println!("clamped-free, n_t = {nt}: ω₁ = {w1:.8} rad/s, error {err:.2e}");
        assert!(
            w1 >= exact[0] * (1.0 - 1e-13),
            "below the exact frequency at n_t = {nt}"
        );
        assert!(w1 <= last * (1.0 + 1e-13), "not monotone at n_t = {nt}");
        last = w1;
        errs.push(err);
    }
    // Convergence: every sine has θ'(L) = 0 while the loaded mode's tip slope is not zero, so the
    // coefficients of its sine series fall like k⁻² and the Rayleigh quotient's error like 1/n_t: it halves
    // with each doubling.
    for pair in errs.windows(2) {
        assert!(
            pair[1] < 0.51 * pair[0],
            "convergence slower than 1/n_t: {errs:?}"
        );
    }
    assert!(errs[5] < 4e-3, "32 sines: error {:e}", errs[5]);
}

/// The static solution η = −K⁻¹h(0) of the modal equations at rest under a tip load (h is affine in η
/// there).
fn static_response(link: &FlexibleLink, tip: &TipLoad<f64>) -> DVector<f64> {
    let n = link.modal_coordinates();
    let base = BaseMotion {
        angular_velocity: Vector3::zeros(),
        angular_acceleration: Vector3::zeros(),
        gravity: Vector3::zeros(),
    };
    let zero = vec![0.0; n];
    let (k, _, h0) = linearise_modal(link, &base, tip, &zero, &zero);
    -k.lu().solve(&h0).unwrap()
}

#[test]
fn static_tip_torque_twists_the_tip_by_tl_over_gj() {
    // Reference: a shaft clamped at x = 0 under a tip torque T twists by θ(x) = Tx/GJ (St-Venant). With the
    // torque correction shape the shape set holds this field, so it is exact; with n plain sines the tip
    // twist is the truncated modal sum Σ χ_k(L)²T/(GJβ_k²L/2) = (8/π²)Σ_{k≤n}(2k − 1)⁻² · TL/GJ, below
    // TL/GJ. The bending planes do not respond to M_x.
    let torque = 0.37;
    let tip = TipLoad {
        force: Vector3::zeros(),
        moment: Vector3::new(torque, 0.0, 0.0),
    };
    let (gj, _) = torsion_data(&bar());
    let exact = torque * L / gj;
    for basis in [BasisKind::ClampedFree, BasisKind::ClampedTipMass] {
        let p = bar()
            .with_modes(2, 2)
            .with_torsion(3, G)
            .with_axisymmetric_payload(0.2, 1e-4, 1.5e-4)
            .with_corrections(Corrections::tip().with_stations([0.4 * L]))
            .with_basis(basis);
        let link = FlexibleLink::new(p).unwrap();
        let eta = static_response(&link, &tip);
        let nb = link.modes_w() + link.modes_v();
        assert!(
            eta.rows(0, nb).amax() < 1e-14 * exact,
            "bending responds to M_x"
        );
        let tip_err = (tip_twist(&link, eta.as_slice()) - exact).abs() / exact;
        println!("{basis:?} with corrections: tip twist error {tip_err:.1e}");
        assert!(tip_err < 1e-12, "tip twist error {tip_err:e}");
        for x in [0.1, 0.3, 0.5, 0.77] {
            let th = twist(&link, eta.as_slice(), x);
            assert!((th - torque * x / gj).abs() < 1e-12 * exact, "twist at {x}");
        }
    }
    for nt in [1, 2, 5, 12] {
        let link = FlexibleLink::new(bar().with_modes(1, 1).with_torsion(nt, G)).unwrap();
        let eta = static_response(&link, &tip);
        let series: f64 = (1..=nt)
            .map(|k| 1.0 / ((2 * k - 1) as f64).powi(2))
            .sum::<f64>()
            * 8.0
            / (PI * PI);
        let got = tip_twist(&link, eta.as_slice()) / exact;
        println!("{nt} sines: tip twist / (TL/GJ) = {got:.12} (series {series:.12})");
        assert!((got - series).abs() < 1e-12 && got < 1.0);
    }
}

#[test]
fn offset_tip_body_couples_bending_and_twist_as_an_independent_finite_element_beam() {
    // Reference: the natural frequencies of the clamped beam carrying a rigid body whose centre of mass is
    // off the tip point (c = [c_x, c_y, c_z]): the offset couples the twist with both bending planes
    // through the tip body's inertia. The reference is `FiniteElementBeam` above, Richardson-extrapolated
    // from 24 and 48 Hermite elements (its error falls like h⁴; the 48-element values differ from the
    // extrapolation by ≤ 1e-7, the extrapolated ones are limited by rounding near 1e-10). The crate's Ritz
    // model uses the loaded bases and tip correction shapes; at 8 normal modes per field its lowest five
    // frequencies agree with the reference to 1e-10 (measured), asserted at 1e-9. Without the coupling (the same body on the
    // axis) the frequencies differ by percents, so the comparison tests the coupling terms.
    let (mass, jp, jx) = (0.3, 2e-4, 1.5e-4);
    let offset = [0.02, -0.03, 0.04];
    let p = bar()
        .with_modes(8, 8)
        .with_torsion(8, G)
        .with_axisymmetric_payload(mass, jp, jx)
        .with_payload_offset(offset)
        .with_basis(BasisKind::ClampedTipMass)
        .with_corrections(Corrections::tip());
    let s = p.section;
    let (gj, rho_ip) = torsion_data(&p);
    let fe = |elements: usize, c: [f64; 3]| {
        let beam = FiniteElementBeam::new(
            L,
            elements,
            ((E * s.i_z, E * s.i_y, gj), (RHO * s.area, rho_ip)),
            &TipBodyData {
                mass,
                offset: Vector3::from(c),
                inertia_cm: Matrix3::from_diagonal(&Vector3::new(jx, jp, jp)),
            },
            Vector3::zeros(),
            0.0,
        );
        gyroscopic_frequencies(&beam.mass, &beam.gyro, &beam.stiffness)[..5].to_vec()
    };
    let (coarse, fine) = (fe(24, offset), fe(48, offset));
    let on_axis = fe(24, [0.0; 3]);
    let link = FlexibleLink::new(p).unwrap();
    let (k, m) = at_rest(&link);
    let model: Vec<f64> = generalised_eigenvalues(&k, &m)
        .iter()
        .take(5)
        .map(|l| l.sqrt())
        .collect();
    let mut coupling_effect = 0.0f64;
    for i in 0..5 {
        let mesh = (coarse[i] - fine[i]).abs() / fine[i];
        let reference = (16.0 * fine[i] - coarse[i]) / 15.0;
        let err = (model[i] - reference).abs() / reference;
        let err48 = (model[i] - fine[i]).abs() / reference;
        let shift = (on_axis[i] - fine[i]).abs() / fine[i];
        coupling_effect = coupling_effect.max(shift);
        println!(
            "mode {}: model {:.8} rad/s, FE {:.8} rad/s, error {err:.1e} (vs 48 el. {err48:.1e}, mesh {mesh:.1e}, on-axis body {:.6})",
            i + 1,
            model[i],
            reference,
            on_axis[i]
        );
        assert!(mesh < 1e-5, "FE reference not converging: {mesh:e}");
        assert!(err < 1e-9, "mode {}: relative error {err:e}", i + 1);
    }
    assert!(
        coupling_effect > 1e-2,
        "the offset must matter: {coupling_effect:e}"
    );
}

/// nq = 1 + 2 + 2 + 2 of the twisting hub link; z = [x, ẋ, T].
const NQ: usize = 7;
const NZ: usize = 2 * NQ + 1;

#[test]
fn dual_jacobian_of_the_twisting_hub_link_matches_central_differences() {
    // Reference: central differences of forward dynamics (error O(δ²)) against the exact Jacobian by
    // num-dual's DualDVec64 (docs/model.md §9 terms on every scalar): a twisting link with an offset
    // payload on a rolled, tilted hub with gravity and tip loads, at a deflected, moving state.
    let link = FlexibleLink::new(
        bar()
            .with_modes(2, 2)
            .with_torsion(2, G)
            .with_hub_offset(0.05)
            .with_axisymmetric_payload(0.3, 2e-4, 1.5e-4)
            .with_payload_offset([0.02, -0.03, 0.04]),
    )
    .unwrap();
    let model = HubLink::new(
        link,
        HubParams {
            inertia: 0.05,
            roll: 0.3,
            tilt: 0.2,
            gravity: [0.0, 0.0, -9.81],
            // Far from tanh's overflow: num-dual's tanh of a dual is sinh/cosh, NaN beyond |θ̇/ω_c| ≈ 710.
            coulomb_velocity: 1.0,
            ..HubParams::default()
        },
    )
    .unwrap();
    assert_eq!(model.nq(), NQ);
    let z0: [f64; NZ] = [
        0.4, 0.002, -0.001, 0.001, 0.0005, 0.01, -0.004, // θ, q, p, r
        1.3, 0.05, 0.1, -0.02, 0.03, 0.4, -0.2, // θ̇, q̇, ṗ, ṙ
        0.7,  // T
    ];
    let input = |t: f64| HubInput {
        torque: t,
        base_acceleration: Vector3::new(0.3, -0.2, 0.1),
        tip_force: Vector3::new(0.2, 0.1, -0.3),
        tip_moment: Vector3::new(0.02, 0.01, -0.01),
    };
    let f64_acc = |z: &[f64]| {
        let mut ws = HubWorkspace::<f64>::new(&model);
        forward_dynamics(&model, &mut ws, &z[..NQ], &z[NQ..2 * NQ], &input(z[2 * NQ]))
            .as_slice()
            .to_vec()
    };
    let zd = seeded(&z0, 0, NZ);
    let inp = validation_common::lift_input(&input(0.0));
    let dual_input = HubInput {
        torque: zd[2 * NQ].clone(),
        ..inp
    };
    let mut ws = HubWorkspace::<num_dual::DualDVec64>::new(&model);
    let acc = forward_dynamics(&model, &mut ws, &zd[..NQ], &zd[NQ..2 * NQ], &dual_input)
        .as_slice()
        .to_vec();
    let jac = jacobian_of(&acc, NZ);
    let values = f64_acc(&z0);
    let typical: Vec<f64> = (0..NZ)
        .map(|i| match i {
            0 | 7 | 14 => 1.0,
            1..=4 => 1e-3,
            5 | 6 => 1e-2,
            _ => 0.1,
        })
        .collect();
    // Step 1e-3 of each coordinate's typical size: the differences' truncation error (∝ δ², read off the
    // θ column at 1e-2 and 3e-3) and their rounding error (∝ 1/δ, the fast twist rows) are both ≈ 2e-7
    // there.
    let mut worst = 0.0f64;
    for j in 0..NZ {
        let d = 1e-3 * typical[j];
        let (mut zp, mut zm) = (z0, z0);
        zp[j] += d;
        zm[j] -= d;
        let (ap, am) = (f64_acc(&zp), f64_acc(&zm));
        for i in 0..NQ {
            assert_eq!(acc[i].re, values[i], "dual value differs from f64");
            let fd = (ap[i] - am[i]) / (2.0 * d);
            let scale = jac.column(j).amax().max(1e-6);
            worst = worst.max((fd - jac[(i, j)]).abs() / scale);
        }
    }
    println!("dual vs central differences: worst relative difference {worst:.1e}");
    assert!(
        worst < 2e-6,
        "Jacobian differs from differences by {worst:e}"
    );
}

#[test]
fn non_physical_torsion_parameters_are_typed_errors_naming_the_parameter() {
    // Reference: the crate's error contract (a typed error that names the parameter, never a panic or a
    // NaN), for every twist parameter.
    use flexlink::{BasisError, ModalDamping, ParamError};
    let twisting = || bar().with_modes(1, 1).with_torsion(2, G);
    let mut no_g = bar().with_modes(1, 1);
    no_g.modes_t = 2;
    let mut free_with_inertia = twisting();
    free_with_inertia.tip_inertia_t = Some(1e-3);
    let cases: Vec<(LinkParams, &str)> = vec![
        (no_g, "shear_modulus"),
        (
            LinkParams::new(L, E, RHO, Section::general(2e-4, 1.7e-9, 6.7e-9)).with_torsion(2, G),
            "section.torsion",
        ),
        (bar().with_torsion(2, -G), "shear_modulus"),
        (bar().with_torsion(2, 0.0), "shear_modulus"),
        (twisting().with_polar_moment(f64::NAN), "polar_moment"),
        (twisting().with_polar_moment(-1e-9), "polar_moment"),
        (free_with_inertia, "tip_inertia_t"),
        (twisting().with_tip_inertia_t(-1e-3), "tip_inertia_t"),
        (
            twisting().with_torsion_damping(ModalDamping::PerMode(vec![0.01, 0.02, 0.03])),
            "damping_t",
        ),
        (
            twisting().with_torsion_damping(ModalDamping::PerMode(vec![0.01, -0.02])),
            "damping_t",
        ),
        (
            twisting().with_payload_offset([0.0, f64::INFINITY, 0.0]),
            "payload.offset[1]",
        ),
        (bar().with_torsion(101, G), "modes_t"),
    ];
    for (p, field) in cases {
        let err = FlexibleLink::new(p).expect_err(field);
        let named = match &err {
            ParamError::Missing { field, .. }
            | ParamError::NotPositive { field, .. }
            | ParamError::Negative { field, .. }
            | ParamError::NotFinite { field, .. }
            | ParamError::Unphysical { field, .. }
            | ParamError::WrongLength { field, .. }
            | ParamError::Basis(BasisError::TooManyShapes { field, .. }) => *field,
            other => panic!("{field}: unexpected error {other:?}"),
        };
        assert_eq!(named, field, "{err}");
        assert!(err.to_string().contains(field), "{err}");
    }
}

#[test]
fn gravity_on_an_offset_tip_body_twists_and_bends_the_beam_as_the_finite_element_beam() {
    // Reference: `FiniteElementBeam` statics, K u = Q with the tip body's weight m g applied at its centre
    // of mass (virtual work F·δr_c, δr_c = δr_L + δφ × c): the weight's moment about the tip point,
    // m c × g, twists the beam (m(c_y g_z − c_z g_y) about the axis) and bends it. Hermite cubics hold the
    // static fields of tip loads exactly (cubic deflections, linear twist), so the reference is exact. The
    // crate's model sees the weight through the first moment σ(η) (docs/model.md §9.4); its tip force,
    // moment and torque correction shapes hold the same static fields. Two things are taken out on the
    // model's side: the beam's own weight (the difference of the link with and without the tip body, same
    // basis and stiffness) and the second-order gravity stiffness −g·G₂ (the odd part in g, at
    // g = ±10⁻³ of the direction below, leaves O(g³)). Measured agreement: 1e-12 relative.
    let (mass, jp, jx) = (0.3, 2e-4, 1.5e-4);
    let offset = [0.02, -0.03, 0.04];
    let gdir = Vector3::new(0.4, -1.0, 0.7);
    let params = |payload: bool| {
        let p = bar()
            .with_modes(3, 3)
            .with_torsion(2, G)
            .with_corrections(Corrections::tip());
        if payload {
            p.with_axisymmetric_payload(mass, jp, jx)
                .with_payload_offset(offset)
        } else {
            p
        }
    };
    let static_tip = |payload: bool, g: f64| -> Vec<f64> {
        let link = FlexibleLink::new(params(payload)).unwrap();
        let n = link.modal_coordinates();
        let base = BaseMotion {
            angular_velocity: Vector3::zeros(),
            angular_acceleration: Vector3::zeros(),
            gravity: gdir * g,
        };
        let zero = vec![0.0; n];
        let (k, _, h0) = linearise_modal(&link, &base, &TipLoad::zero(), &zero, &zero);
        let eta = -k.lu().solve(&h0).unwrap();
        let [wl, vl] = flexlink::tip_deflection(&link, eta.as_slice());
        let [ws, vs] = flexlink::tip_slope(&link, eta.as_slice());
        vec![wl, ws, vl, vs, tip_twist(&link, eta.as_slice())]
    };
    let g = 1e-3;
    let model: Vec<f64> = (0..5)
        .map(|i| {
            let odd =
                |payload| (static_tip(payload, g)[i] - static_tip(payload, -g)[i]) / (2.0 * g);
            odd(true) - odd(false)
        })
        .collect();
    let p = params(true);
    let s = p.section;
    let (gj, rho_ip) = torsion_data(&p);
    let elements = 10;
    let beam = FiniteElementBeam::new(
        L,
        elements,
        ((E * s.i_z, E * s.i_y, gj), (RHO * s.area, rho_ip)),
        &TipBodyData {
            mass,
            offset: Vector3::from(offset),
            inertia_cm: Matrix3::from_diagonal(&Vector3::new(jx, jp, jp)),
        },
        Vector3::zeros(),
        0.0,
    );
    // Q = (T − [c]×B)ᵀ m g at the tip (the reduced unknowns start after the clamped node's five).
    let tip = 6 * elements - 5;
    let nd = beam.stiffness.nrows();
    let c = Vector3::from(offset);
    let mut vel = DMatrix::<f64>::zeros(3, nd);
    vel[(1, tip)] = 1.0;
    vel[(2, tip + 2)] = 1.0;
    let mut rot = DMatrix::<f64>::zeros(3, nd);
    rot[(0, tip + 4)] = 1.0;
    rot[(1, tip + 3)] = -1.0;
    rot[(2, tip + 1)] = 1.0;
    vel -= c.cross_matrix() * &rot;
    let load = vel.transpose() * (gdir * mass);
    let u = beam.stiffness.clone().lu().solve(&load).unwrap();
    let reference: Vec<f64> = (0..5).map(|i| u[tip + i]).collect();
    let torque = mass * (c[1] * gdir[2] - c[2] * gdir[1]);
    assert!((reference[4] - torque * L / gj).abs() < 1e-12 * reference[4].abs());
    for (i, name) in ["w_L", "w'_L", "v_L", "v'_L", "θ_L"].iter().enumerate() {
        let err = (model[i] - reference[i]).abs() / reference[i].abs();
        println!(
            "{name} per m/s²: model {:.12e}, FE {:.12e}, relative error {err:.1e}",
            model[i], reference[i]
        );
        assert!(err < 1e-10, "{name}: relative error {err:e}");
    }
}

#[test]
fn spin_about_the_link_axis_matches_the_spinning_finite_element_beam() {
    // Reference: `FiniteElementBeam` in a frame spinning at Ω about the beam axis (the elbow roll at a
    // constant rate), Richardson-extrapolated from 24 and 48 elements: its centrifugal softening, Coriolis
    // coupling of the planes, the sections' polar spin terms and the offset tip body's exact second-order
    // energy (docs/model.md §9.2, §9.4), against the crate's modal equations M η̈ + G η̇ + K η = f at
    // ω = [Ω, 0, 0] (K, G by duals of `modal_bias_forces`). The spin splits each bending pair into
    // forward and backward whirl and moves the frequencies by percents; the lowest five agree to the
    // tolerance below.
    let (mass, jp, jx) = (0.3, 2e-4, 1.5e-4);
    let offset = [0.02, -0.03, 0.04];
    let spin = 15.0;
    let p = bar()
        .with_modes(8, 8)
        .with_torsion(8, G)
        .with_axisymmetric_payload(mass, jp, jx)
        .with_payload_offset(offset)
        .with_basis(BasisKind::ClampedTipMass)
        .with_corrections(Corrections::tip());
    let s = p.section;
    let (gj, rho_ip) = torsion_data(&p);
    let fe = |elements: usize, spin: f64| {
        let beam = FiniteElementBeam::new(
            L,
            elements,
            ((E * s.i_z, E * s.i_y, gj), (RHO * s.area, rho_ip)),
            &TipBodyData {
                mass,
                offset: Vector3::from(offset),
                inertia_cm: Matrix3::from_diagonal(&Vector3::new(jx, jp, jp)),
            },
            Vector3::new(spin, 0.0, 0.0),
            0.0,
        );
        gyroscopic_frequencies(&beam.mass, &beam.gyro, &beam.stiffness)[..5].to_vec()
    };
    let (coarse, fine, at_rest) = (fe(24, spin), fe(48, spin), fe(24, 0.0));
    let link = FlexibleLink::new(p).unwrap();
    let n = link.modal_coordinates();
    let base = BaseMotion {
        angular_velocity: Vector3::new(spin, 0.0, 0.0),
        angular_acceleration: Vector3::zeros(),
        gravity: Vector3::zeros(),
    };
    let zero = vec![0.0; n];
    let (k, g, _) = linearise_modal(&link, &base, &TipLoad::zero(), &zero, &zero);
    let model = gyroscopic_frequencies(link.coupled_modal_mass().unwrap(), &g, &k);
    let mut spin_effect = 0.0f64;
    for i in 0..5 {
        let reference = (16.0 * fine[i] - coarse[i]) / 15.0;
        let mesh = (fine[i] - coarse[i]).abs() / reference;
        let err = (model[i] - reference).abs() / reference;
        spin_effect = spin_effect.max((at_rest[i] - coarse[i]).abs() / coarse[i]);
        println!(
            "mode {}: model {:.8} rad/s, FE {reference:.8} rad/s, error {err:.1e} (mesh {mesh:.1e}, at rest {:.6})",
            i + 1,
            model[i],
            at_rest[i]
        );
        assert!(err < 1e-9, "mode {}: relative error {err:e}", i + 1);
    }
    assert!(spin_effect > 1e-2, "the spin must matter: {spin_effect:e}");
}

#[test]
fn a_turning_frame_matches_the_finite_element_beam_in_the_same_frame() {
    // Reference: `FiniteElementBeam` in a frame turning at a constant, general ω (spin about the link axis
    // and rotation about both transverse axes, hub offset h), Richardson-extrapolated from 24 and 48
    // elements: the centrifugal tension of the beam and of the tip body (through the foreshortening u_L),
    // the in-plane softening, the Coriolis coupling, the sections' polar terms and the offset tip body's
    // exact second-order energy (docs/model.md §9.2, §9.4, §9.5), against the crate's modal equations at
    // that ω. Without gravity; the lowest five frequencies. The tension changes the mode shapes, so the
    // Ritz model converges algebraically here: with 4, 8, 12 and 16 shapes per field its largest error is
    // 5e-8, 2e-9, 3e-10 and 2e-10 (the last at the reference's own accuracy); 12 are used.
    let (mass, jp, jx) = (0.3, 2e-4, 1.5e-4);
    let offset = [0.02, -0.03, 0.04];
    let (omega, hub) = (Vector3::new(5.0, 3.0, 7.0), 0.05);
    let p = bar()
        .with_hub_offset(hub)
        .with_modes(12, 12)
        .with_torsion(12, G)
        .with_axisymmetric_payload(mass, jp, jx)
        .with_payload_offset(offset)
        .with_basis(BasisKind::ClampedTipMass)
        .with_corrections(Corrections::tip());
    let s = p.section;
    let (gj, rho_ip) = torsion_data(&p);
    let body = TipBodyData {
        mass,
        offset: Vector3::from(offset),
        inertia_cm: Matrix3::from_diagonal(&Vector3::new(jx, jp, jp)),
    };
    let fe = |elements: usize, omega: Vector3<f64>| {
        let sections = ((E * s.i_z, E * s.i_y, gj), (RHO * s.area, rho_ip));
        let beam = FiniteElementBeam::new(L, elements, sections, &body, omega, hub);
        gyroscopic_frequencies(&beam.mass, &beam.gyro, &beam.stiffness)[..5].to_vec()
    };
    let (coarse, fine, at_rest) = (fe(24, omega), fe(48, omega), fe(24, Vector3::zeros()));
    let link = FlexibleLink::new(p).unwrap();
    let n = link.modal_coordinates();
    let base = BaseMotion {
        angular_velocity: omega,
        angular_acceleration: Vector3::zeros(),
        gravity: Vector3::zeros(),
    };
    let zero = vec![0.0; n];
    let (k, g, _) = linearise_modal(&link, &base, &TipLoad::zero(), &zero, &zero);
    let model = gyroscopic_frequencies(link.coupled_modal_mass().unwrap(), &g, &k);
    let mut effect = 0.0f64;
    for i in 0..5 {
        let reference = (16.0 * fine[i] - coarse[i]) / 15.0;
        let mesh = (fine[i] - coarse[i]).abs() / reference;
        let err = (model[i] - reference).abs() / reference;
        effect = effect.max((at_rest[i] - coarse[i]).abs() / coarse[i]);
        println!(
            "mode {}: model {:.8} rad/s, FE {reference:.8} rad/s, error {err:.1e} (mesh {mesh:.1e}, at rest {:.6})",
            i + 1,
            model[i],
            at_rest[i]
        );
        assert!(err < 1e-9, "mode {}: relative error {err:e}", i + 1);
    }
    assert!(effect > 1e-2, "the rotation must matter: {effect:e}");
}
