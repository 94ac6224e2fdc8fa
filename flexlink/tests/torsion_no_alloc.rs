//! The twisting link's hot path performs no heap allocation once its workspace is built, like the
//! torsion-free one (`no_alloc.rs`): the counting `#[global_allocator]` (`testkit::CountingAllocator`) counts this
//! thread's allocations during each call, after one warm-up call, for `f64` and for the seeded Jacobian scalar
//! `DualSVec64<15>` (N = 2·nq + 1, nq = 1 + 2 + 2 + 2). The link twists and carries an offset payload, so
//! every term of docs/model.md §9 (the coupling form, the state-dependent hub row, the coupled Schur solve)
//! is evaluated. This binary holds a single `#[test]`.

use flexlink::{
    BaseMotion, FlexibleLink, HubInput, HubLink, HubParams, HubWorkspace, LinkParams, ModalDamping,
    ModalWorkspace, Scalar, Section, TipLoad, bias_forces, dissipated_power, forward_dynamics,
    generalized_forces, hub_angular_momentum, inverse_dynamics, kinetic_energy, mass_matrix,
    modal_bias_forces, modal_forward_dynamics, polar_momentum, potential_energy,
    prescribed_hub_dynamics, tip_twist, twist,
};
use nalgebra::Vector3;
use num_dual::DualSVec64;
use std::hint::black_box;

#[global_allocator]
static ALLOCATOR: testkit::CountingAllocator = testkit::CountingAllocator;
use testkit::count as allocations;

fn twisting_rig() -> HubLink {
    let params = LinkParams::new(0.9, 7e10, 2700.0, Section::rectangle(0.01, 0.02))
        .with_modes(2, 2)
        .with_torsion(2, 2.6e10)
        .with_hub_offset(0.05)
        .with_axisymmetric_payload(0.3, 2e-4, 1.5e-4)
        .with_payload_offset([0.02, -0.03, 0.04])
        .with_damping(ModalDamping::Uniform(0.01), ModalDamping::Uniform(0.01))
        .with_torsion_damping(ModalDamping::Uniform(0.02));
    let hub = HubParams {
        inertia: 0.05,
        viscous_friction: 0.01,
        coulomb_friction: 0.02,
        coulomb_velocity: 0.05,
        roll: 0.26,
        tilt: 0.02,
        ..HubParams::default()
    };
    HubLink::new(FlexibleLink::new(params).unwrap(), hub).unwrap()
}

fn counts<S: Scalar>(
    model: &HubLink,
    lift: impl Fn(f64, usize) -> S,
) -> Vec<(&'static str, usize)> {
    let nq = model.nq();
    let link = model.link();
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
    let mut ws = HubWorkspace::<S>::new(model);
    let mut mws = ModalWorkspace::<S>::new(link);
    let mut all = Vec::with_capacity(32);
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
    check!("tip_twist", tip_twist(link, qp));
    check!("twist", twist(link, qp, 0.4));
    check!(
        "polar_momentum",
        polar_momentum(link, qp, qpd, qpdd).relative[0].clone()
    );
    check!(
        "modal_bias_forces",
        modal_bias_forces(link, &mut mws, &base, qp, qpd, &tip)[0].clone()
    );
    check!(
        "modal_forward_dynamics",
        modal_forward_dynamics(link, &mut mws, &base, qp, qpd, &tip)[0].clone()
    );
    all
}

#[test]
fn twisting_hot_path_performs_no_heap_allocation() {
    let model = twisting_rig();
    assert_eq!(model.nq(), 7);
    // The counter works: a Vec allocates once.
    assert_eq!(allocations(|| vec![1.0f64; 8]), 1);
    let f64_counts = counts(&model, |v, _| v);
    let dual_counts = counts(&model, |v, i| DualSVec64::<15>::from_re(v).derivative(i));
    let offenders: Vec<String> = f64_counts
        .iter()
        .map(|(n, c)| ("f64", n, c))
        .chain(dual_counts.iter().map(|(n, c)| ("DualSVec64<15>", n, c)))
        .filter(|(_, _, c)| **c > 0)
        .map(|(s, n, c)| format!("{n}::<{s}>: {c} allocation(s)"))
        .collect();
    assert!(
        offenders.is_empty(),
        "hot-path functions allocate: {offenders:#?}"
    );
    assert_eq!(f64_counts.len(), 15);
    assert_eq!(dual_counts.len(), 15);
}
