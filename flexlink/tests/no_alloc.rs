//! Proof that the hot path performs no heap allocation once the workspace is built.
//!
//! A counting `#[global_allocator]` (`testkit::CountingAllocator`) wraps `System` and counts `alloc`, `alloc_zeroed` and `realloc` calls
//! made on the current thread while counting is switched on (a thread-local flag, so the test harness's
//! other threads cannot add to the count). This binary holds a single `#[test]` so that nothing else runs
//! in it. Every model function documented "performs no heap allocation" is evaluated, for `f64` and for
//! `DualSVec64<11>` (the seeded Jacobian scalar of the rig, N = 2·nq + 1 for 2 + 2 modes), after one
//! warm-up call; each must allocate nothing. (Drake's `LimitMalloc`, RBD.jl's `@ballocated`.) The same on a
//! twisting link with an offset payload, so that every term of docs/model.md §9 (the coupling form, the
//! state-dependent hub row, the coupled Schur solve) is evaluated, for `f64` and `DualSVec64<15>`
//! (nq = 1 + 2 + 2 + 2).

use flexlink::{
    BaseMotion, FlexibleLink, HubInput, HubLink, HubParams, HubWorkspace, LinkParams, ModalDamping,
    ModalWorkspace, Scalar, Section, TipLoad, bias_forces, dissipated_power, end_point_angle,
    forward_dynamics, generalized_forces, hub_angular_momentum, inverse_dynamics, kinetic_energy,
    mass_matrix, modal_bias_forces, modal_forward_dynamics, polar_momentum, potential_energy,
    prescribed_hub_dynamics, tip_deflection, tip_foreshortening, tip_slope, tip_twist, twist,
};
use nalgebra::Vector3;
use num_dual::{DualDVec64, DualSVec64};
use std::hint::black_box;

#[global_allocator]
static ALLOCATOR: testkit::CountingAllocator = testkit::CountingAllocator;
use testkit::count as allocations;

/// A hub with every term: inertia, viscous and Coulomb friction, roll and tilt.
fn hub() -> HubParams {
    HubParams {
        inertia: 0.05,
        viscous_friction: 0.01,
        coulomb_friction: 0.02,
        coulomb_velocity: 0.05,
        roll: 0.26,
        tilt: 0.02,
        ..HubParams::default()
    }
}

/// The rig with every term switched on: payload, hub offset, roll, tilt, damping, friction, gravity.
fn rig() -> HubLink {
    let params = LinkParams::paper_rig()
        .with_modes(2, 2)
        .with_hub_offset(0.05)
        .with_payload(0.1, 2e-5)
        .with_damping(ModalDamping::Uniform(0.01), ModalDamping::Uniform(0.01));
    HubLink::new(FlexibleLink::new(params).unwrap(), hub()).unwrap()
}

/// The rig with the nonlinear curvature: the curvature's energy and the payload's third-order angles.
fn nonlinear_rig() -> HubLink {
    let params = LinkParams::paper_rig()
        .with_modes(2, 2)
        .with_hub_offset(0.05)
        .with_payload(0.1, 2e-5)
        .with_nonlinear_curvature();
    HubLink::new(FlexibleLink::new(params).unwrap(), hub()).unwrap()
}

/// A twisting link with every term: twist with damping, an offset payload, hub offset, roll, tilt; with
/// `nonlinear`, the curvature's energy and the twist's turn of the flat section's principal axes too.
fn twisting_rig(nonlinear: bool) -> HubLink {
    let params = LinkParams::new(0.9, 7e10, 2700.0, Section::rectangle(0.01, 0.02))
        .with_modes(2, 2)
        .with_torsion(2, 2.6e10)
        .with_hub_offset(0.05)
        .with_axisymmetric_payload(0.3, 2e-4, 1.5e-4)
        .with_payload_offset([0.02, -0.03, 0.04])
        .with_damping(ModalDamping::Uniform(0.01), ModalDamping::Uniform(0.01))
        .with_torsion_damping(ModalDamping::Uniform(0.02));
    let params = if nonlinear {
        params.with_nonlinear_curvature()
    } else {
        params
    };
    HubLink::new(FlexibleLink::new(params).unwrap(), hub()).unwrap()
}

/// Allocation counts of every hot-path function on scalar `S`, `lift(value, seed)` making the state.
fn counts<S: Scalar>(
    model: &HubLink,
    lift: impl Fn(f64, usize) -> S,
) -> Vec<(&'static str, usize)> {
    let nq = model.nq();
    let link = model.link();
    let nm = nq - 1;
    let val = |i: usize, s: f64| 0.01 * (s * (i + 1) as f64).sin();
    let x: Vec<S> = (0..nq).map(|i| lift(val(i, 1.7) + 0.3, i)).collect();
    let xd: Vec<S> = (0..nq).map(|i| lift(val(i, 2.3), nq + i)).collect();
    let xdd: Vec<S> = (0..nq).map(|i| S::from(val(i, 0.7))).collect();
    let c = |v: f64| S::from(v);
    let input = HubInput {
        torque: lift(0.4, 2 * nq),
        base_acceleration: Vector3::new(c(0.1), c(-0.2), c(0.05)),
        tip_force: Vector3::new(c(0.5), c(0.1), c(-0.1)),
        tip_moment: Vector3::new(c(0.03), c(0.01), c(0.02)),
    };
    let theta_dd = c(1.5);
    let base = BaseMotion {
        angular_velocity: Vector3::new(c(0.2), c(0.3), x[0].clone()),
        angular_acceleration: Vector3::new(c(-0.1), c(0.4), xd[0].clone()),
        gravity: Vector3::new(c(0.3), c(-9.7), c(0.2)),
    };
    let tip = TipLoad {
        force: input.tip_force.clone(),
        moment: input.tip_moment.clone(),
    };
    let (qp, qpd, qpdd) = (&x[1..], &xd[1..], &xdd[1..]);
    assert_eq!(qp.len(), nm);

    let mut ws = HubWorkspace::<S>::new(model);
    let mut mws = ModalWorkspace::<S>::new(link);
    let mut all = Vec::with_capacity(32);
    // Each closure runs twice: a warm-up call (lazy initialisation, if any, is not the hot path), then the
    // counted call.
    macro_rules! check {
        ($name:literal, $body:expr) => {{
            let _ = black_box($body);
            all.push(($name, allocations(|| $body)));
        }};
    }
    check!(
        "mass_matrix",
        mass_matrix(model, &mut ws, &x)[(0, 0)].clone()
    );
    check!(
        "bias_forces",
        bias_forces(model, &mut ws, &x, &xd, &input)[0].clone()
    );
    check!(
        "generalized_forces",
        generalized_forces(model, &mut ws, &x, &xd, &input)[0].clone()
    );
    check!(
        "forward_dynamics",
        forward_dynamics(model, &mut ws, &x, &xd, &input)[0].clone()
    );
    check!(
        "prescribed_hub_dynamics",
        prescribed_hub_dynamics(model, &mut ws, &x, &xd, &theta_dd, &input).1
    );
    check!(
        "inverse_dynamics",
        inverse_dynamics(model, &mut ws, &x, &xd, &xdd, &input)[0].clone()
    );
    check!("kinetic_energy", kinetic_energy(model, &mut ws, &x, &xd));
    check!(
        "potential_energy",
        potential_energy(model, &mut ws, &x, &input.base_acceleration)
    );
    check!(
        "hub_angular_momentum",
        hub_angular_momentum(model, &mut ws, &x, &xd)
    );
    check!("dissipated_power", dissipated_power(model, &xd));
    check!("end_point_angle", end_point_angle(model, &x));
    check!("tip_deflection", tip_deflection(link, qp));
    check!("tip_slope", tip_slope(link, qp));
    check!("tip_foreshortening", tip_foreshortening(link, qp));
    check!("tip_twist", tip_twist(link, qp));
    check!("twist", twist(link, qp, 0.4));
    check!(
        "modal_bias_forces",
        modal_bias_forces(link, &mut mws, &base, qp, qpd, &tip)[0].clone()
    );
    check!(
        "polar_momentum",
        polar_momentum(link, &mws, qp, qpd, qpdd).relative[0].clone()
    );
    check!(
        "modal_forward_dynamics",
        modal_forward_dynamics(link, &mut mws, &base, qp, qpd, &tip)[0].clone()
    );
    all
}

#[test]
fn hot_path_performs_no_heap_allocation() {
    let model = rig();
    // The counter itself works: a Vec allocates once, and the model evaluated on a dual whose derivative
    // lives on the heap (DualDVec64) is seen to allocate.
    assert_eq!(allocations(|| vec![1.0f64; 8]), 1);
    let n_dyn = 2 * model.nq() + 1;
    let heap_duals = counts(&model, |v, i| DualDVec64::from_re(v).derivative(n_dyn, i));
    assert!(
        heap_duals
            .iter()
            .any(|(name, c)| *name == "forward_dynamics" && *c > 0)
    );

    let twisting = twisting_rig(false);
    assert_eq!(twisting.nq(), 7);
    let twisting_nonlinear = twisting_rig(true);
    let nonlinear = nonlinear_rig();
    let runs = [
        ("f64", counts(&model, |v, _| v)),
        (
            "DualSVec64<11>",
            counts(&model, |v, i| DualSVec64::<11>::from_re(v).derivative(i)),
        ),
        ("f64, nonlinear", counts(&nonlinear, |v, _| v)),
        (
            "DualSVec64<11>, nonlinear",
            counts(&nonlinear, |v, i| {
                DualSVec64::<11>::from_re(v).derivative(i)
            }),
        ),
        ("f64, twisting", counts(&twisting, |v, _| v)),
        (
            "DualSVec64<15>, twisting",
            counts(&twisting, |v, i| DualSVec64::<15>::from_re(v).derivative(i)),
        ),
        (
            "f64, twisting, nonlinear",
            counts(&twisting_nonlinear, |v, _| v),
        ),
        (
            "DualSVec64<15>, twisting, nonlinear",
            counts(&twisting_nonlinear, |v, i| {
                DualSVec64::<15>::from_re(v).derivative(i)
            }),
        ),
    ];
    let offenders: Vec<String> = runs
        .iter()
        .flat_map(|(s, c)| c.iter().map(move |(n, c)| (s, n, c)))
        .filter(|(_, _, c)| **c > 0)
        .map(|(s, n, c)| format!("{n}::<{s}>: {c} allocation(s)"))
        .collect();
    assert!(
        offenders.is_empty(),
        "hot-path functions allocate: {offenders:#?}"
    );
    // Every function was counted for every scalar and link.
    for (s, c) in &runs {
        assert_eq!(c.len(), 19, "{s}");
    }
}
