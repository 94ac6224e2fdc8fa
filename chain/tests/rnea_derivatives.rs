//! The analytical inverse-dynamics derivatives of all-rigid models (`chain::inverse_dynamics_derivatives`,
//! Carpentier & Mansard 2018) against independent references:
//!
//! * the forward-mode dual derivatives of `chain::inverse_dynamics` (`Jet`, exact to round-off; a different
//!   algorithm: body-frame Newton-Euler differentiated operation by operation), proptest over random states;
//! * central finite differences of `chain::inverse_dynamics` in f64;
//! * laws: the gravity stiffness ∂g/∂q = ∂²V/∂q² is symmetric; h(q, q̇) − g(q) is quadratic in q̇, so
//!   (∂τ/∂q̇ − friction)·q̇ = 2(τ(q, q̇, 0) − τ(q, 0, 0));
//! * Pinocchio 4.1.0's `rnea` τ at the ten committed states of `bench/reference/pinocchio_ur5.json` (the file
//!   holds no derivatives, so the peer checks the τ the derivatives come with);
//! * `chain::Linearization`: A, B, C with the analytical path equal the dual path's.
//!
//! The robots: the UR5 (the only all-rigid shipped robot) and a rigid tree written here to reach what the
//! UR5 lacks: branching, prismatic joints on oblique axes, fixed joints with rotations, off-diagonal and
//! rotated inertias, viscous friction, reflected rotor inertia and a DC motor.

use chain::{
    ChainModel, ChainWorkspace, Input, Jet, JointDrive, Linearization, OperatingPoint, Output,
    RneaDerivativesError, RneaDerivativesWorkspace, inverse_dynamics, inverse_dynamics_derivatives,
};
use nalgebra::DMatrix;
use proptest::prelude::*;

/// A rigid tree: base → j1 (revolute, DC motor, damping) → l1; l1 → j2 (prismatic, oblique axis) → l2 →
/// j3 (revolute) → l3; l1 → j4 (fixed, rotated) → l4 → j5 (revolute, oblique) → l5 → j6 (continuous) → l6.
const RIGID_TREE: &str = r#"<?xml version="1.0"?>
<robot name="rigid_tree" xmlns:flex="urn:flexrobot:urdf:1">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0.1 -0.05 0.2" rpy="0.1 0.2 0.3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="100" velocity="5"/>
    <dynamics damping="0.3"/>
    <flex:actuator type="dc_motor" torque_constant="0.05" resistance="1.2" rotor_inertia="2e-5" gear_ratio="30"/>
  </joint>
  <link name="l1">
    <inertial>
      <origin xyz="0.05 0.02 -0.03" rpy="0.3 -0.2 0.5"/>
      <mass value="2.0"/>
      <inertia ixx="0.02" ixy="0.001" ixz="-0.002" iyy="0.03" iyz="0.0015" izz="0.025"/>
    </inertial>
  </link>
  <joint name="j2" type="prismatic">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.3 0.1 0" rpy="0 0.4 0"/>
    <axis xyz="0.6 0 0.8"/>
    <limit lower="-1" upper="1" effort="100" velocity="1"/>
    <dynamics damping="1.5"/>
  </joint>
  <link name="l2">
    <inertial>
      <origin xyz="0.1 0 0.02" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.004" ixy="0" ixz="0.0003" iyy="0.01" iyz="0" izz="0.011"/>
    </inertial>
  </link>
  <joint name="j3" type="revolute">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0.2 0 0.05" rpy="-0.5 0 0.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="5"/>
  </joint>
  <link name="l3">
    <inertial>
      <origin xyz="0.15 0.01 0" rpy="0 0.1 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.001" ixy="0.0001" ixz="0" iyy="0.006" iyz="0" izz="0.0065"/>
    </inertial>
  </link>
  <joint name="j4" type="fixed">
    <parent link="l1"/><child link="l4"/>
    <origin xyz="-0.1 0.2 0.05" rpy="0.7 0 -0.3"/>
  </joint>
  <link name="l4">
    <inertial>
      <origin xyz="0 0.05 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0008" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="j5" type="revolute">
    <parent link="l4"/><child link="l5"/>
    <origin xyz="0 0.1 0" rpy="0 0 0"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="5"/>
  </joint>
  <link name="l5">
    <inertial>
      <origin xyz="0.02 0.12 -0.01" rpy="0.2 0.2 0.2"/>
      <mass value="0.7"/>
      <inertia ixx="0.003" ixy="-0.0002" ixz="0.0001" iyy="0.001" iyz="0.0002" izz="0.0032"/>
    </inertial>
  </link>
  <joint name="j6" type="continuous">
    <parent link="l5"/><child link="l6"/>
    <origin xyz="0 0.25 0" rpy="1.2 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="l6">
    <inertial>
      <origin xyz="0.01 0 0.04" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
</robot>
"#;

fn ur5() -> chain::RobotDescription {
    chain::from_file(testkit::robots::robot_path("ur5.urdf")).unwrap()
}

fn tree() -> chain::RobotDescription {
    chain::from_str(RIGID_TREE).unwrap()
}

fn model(r: &chain::RobotDescription) -> ChainModel {
    // A gravity with all three components, so no axis is special.
    ChainModel::new(r, [0.8, -1.1, -9.81]).unwrap()
}

/// (τ, ∂τ/∂q, ∂τ/∂q̇) by the analytical path.
fn analytical(
    m: &ChainModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> (Vec<f64>, DMatrix<f64>, DMatrix<f64>) {
    let n = m.nq();
    let mut ws = RneaDerivativesWorkspace::new(m).unwrap();
    let (mut dq, mut dqd) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
    inverse_dynamics_derivatives(m, &mut ws, q, qd, qdd, &mut dq, &mut dqd).unwrap();
    (ws.tau.iter().copied().collect(), dq, dqd)
}

/// (τ, ∂τ/∂q, ∂τ/∂q̇) by one pass of `inverse_dynamics` on `Jet<16>` (2·nq ≤ 16 directions).
fn dual(
    m: &ChainModel,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> (Vec<f64>, DMatrix<f64>, DMatrix<f64>) {
    let n = m.nq();
    assert!(2 * n <= 16);
    let qj: Vec<Jet<16>> = (0..n).map(|i| Jet::seeded(q[i], i)).collect();
    let qdj: Vec<Jet<16>> = (0..n).map(|i| Jet::seeded(qd[i], n + i)).collect();
    let qddj: Vec<Jet<16>> = qdd.iter().map(|&a| Jet::from(a)).collect();
    let mut ws = ChainWorkspace::<Jet<16>>::new(m);
    let tau = inverse_dynamics(m, &mut ws, &qj, &qdj, &qddj);
    (
        tau.iter().map(|t| t.re).collect(),
        DMatrix::from_fn(n, n, |i, j| tau[i].eps[j]),
        DMatrix::from_fn(n, n, |i, j| tau[i].eps[n + j]),
    )
}

/// max |X − Y| / max(1, max |Y|).
fn rel(x: &DMatrix<f64>, y: &DMatrix<f64>) -> f64 {
    (x - y).amax() / y.amax().max(1.0)
}

fn rel_vec(x: &[f64], y: &[f64]) -> f64 {
    let d = x
        .iter()
        .zip(y)
        .fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
    d / y.iter().fold(1.0f64, |a, v| a.max(v.abs()))
}

/// A state from uniform samples in [-1, 1]: q ∈ [-π, π] (prismatic in [-0.5, 0.5] m), q̇, q̈ ∈ [-3, 3].
fn state(m: &ChainModel, u: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = m.nq();
    let prismatic: Vec<bool> = (0..n)
        .map(|c| {
            m.bodies()
                .iter()
                .any(|b| b.coordinate == Some(c) && b.motion == chain::Motion::Prismatic)
        })
        .collect();
    let q = (0..n)
        .map(|i| {
            u[i] * if prismatic[i] {
                0.5
            } else {
                std::f64::consts::PI
            }
        })
        .collect();
    let qd = (0..n).map(|i| 3.0 * u[n + i]).collect();
    let qdd = (0..n).map(|i| 3.0 * u[2 * n + i]).collect();
    (q, qd, qdd)
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: proptest::test_runner::RngSeed::Fixed(5),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// Analytical = dual derivatives to 1e-12 of the largest entry (both exact; only round-off differs).
    #[test]
    fn analytical_equals_dual_derivatives(u in prop::collection::vec(-1.0f64..1.0, 18)) {
        for r in [ur5(), tree()] {
            let m = model(&r);
            let (q, qd, qdd) = state(&m, &u);
            let (ta, aq, aqd) = analytical(&m, &q, &qd, &qdd);
            let (td, dq, dqd) = dual(&m, &q, &qd, &qdd);
            prop_assert!(rel_vec(&ta, &td) < 1e-13, "{}: τ {:e}", m.name(), rel_vec(&ta, &td));
            prop_assert!(rel(&aq, &dq) < 1e-12, "{}: ∂τ/∂q {:e}", m.name(), rel(&aq, &dq));
            prop_assert!(rel(&aqd, &dqd) < 1e-12, "{}: ∂τ/∂q̇ {:e}", m.name(), rel(&aqd, &dqd));
        }
    }

    /// Laws: ∂g/∂q is symmetric (the Hessian of the potential energy), and the velocity terms are quadratic
    /// in q̇: (∂τ/∂q̇ − diag(b))·q̇ = 2(τ(q, q̇, 0) − τ(q, 0, 0)).
    #[test]
    fn gravity_stiffness_is_symmetric_and_velocity_terms_are_quadratic(
        u in prop::collection::vec(-1.0f64..1.0, 18)
    ) {
        for r in [ur5(), tree()] {
            let m = model(&r);
            let n = m.nq();
            let (q, qd, _) = state(&m, &u);
            let z = vec![0.0; n];
            let (g, kq, _) = analytical(&m, &q, &z, &z);
            prop_assert!(rel(&kq, &kq.transpose()) < 1e-13, "{}: {:e}", m.name(), rel(&kq, &kq.transpose()));
            let (h, _, dqd) = analytical(&m, &q, &qd, &z);
            let mut lhs = &dqd * nalgebra::DVector::from_column_slice(&qd);
            for b in m.bodies() {
                if let Some(c) = b.coordinate {
                    lhs[c] -= b.viscous_friction * qd[c];
                }
            }
            // τ(q, q̇, 0) − τ(q, 0, 0) includes the friction b q̇ once; remove it too.
            let rhs: Vec<f64> = (0..n)
                .map(|i| {
                    let b = m.bodies().iter().find(|b| b.coordinate == Some(i)).unwrap();
                    2.0 * (h[i] - g[i] - b.viscous_friction * qd[i])
                })
                .collect();
            prop_assert!(rel_vec(lhs.as_slice(), &rhs) < 1e-12, "{}: {:e}", m.name(), rel_vec(lhs.as_slice(), &rhs));
        }
    }
}

#[test]
fn analytical_equals_central_differences() {
    // Central differences of chain::inverse_dynamics (f64), step h = 1e-5: truncation O(h²) and round-off
    // O(ε|τ|/h), both below 1e-8 of the entries here.
    let h = 1e-5;
    let mut seed = 0x2545f4914f6cdd1du64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for r in [ur5(), tree()] {
        let m = model(&r);
        let n = m.nq();
        let mut ws = ChainWorkspace::<f64>::new(&m);
        for _ in 0..5 {
            let u: Vec<f64> = (0..3 * n).map(|_| next()).collect();
            let (q, qd, qdd) = state(&m, &u);
            let (_, aq, aqd) = analytical(&m, &q, &qd, &qdd);
            let mut fq = DMatrix::zeros(n, n);
            let mut fqd = DMatrix::zeros(n, n);
            for j in 0..n {
                for (which, f) in [(0, &mut fq), (1, &mut fqd)] {
                    let (mut xp, mut xm) = if which == 0 {
                        (q.clone(), q.clone())
                    } else {
                        (qd.clone(), qd.clone())
                    };
                    xp[j] += h;
                    xm[j] -= h;
                    let tp: Vec<f64> = if which == 0 {
                        inverse_dynamics(&m, &mut ws, &xp, &qd, &qdd)
                    } else {
                        inverse_dynamics(&m, &mut ws, &q, &xp, &qdd)
                    }
                    .iter()
                    .copied()
                    .collect();
                    let tm = if which == 0 {
                        inverse_dynamics(&m, &mut ws, &xm, &qd, &qdd)
                    } else {
                        inverse_dynamics(&m, &mut ws, &q, &xm, &qdd)
                    };
                    for i in 0..n {
                        f[(i, j)] = (tp[i] - tm[i]) / (2.0 * h);
                    }
                }
            }
            println!(
                "{}: central differences ∂τ/∂q {:.1e}, ∂τ/∂q̇ {:.1e}",
                m.name(),
                rel(&aq, &fq),
                rel(&aqd, &fqd)
            );
            assert!(
                rel(&aq, &fq) < 1e-8,
                "{}: ∂τ/∂q {:e}",
                m.name(),
                rel(&aq, &fq)
            );
            assert!(
                rel(&aqd, &fqd) < 1e-8,
                "{}: ∂τ/∂q̇ {:e}",
                m.name(),
                rel(&aqd, &fqd)
            );
        }
    }
}

#[test]
fn tau_equals_pinocchio_rnea_at_the_committed_states() {
    // bench/reference/pinocchio_ur5.json: Pinocchio 4.1.0 rnea(q, v, a) on robots/ur5.urdf, gravity
    // [0, 0, −9.81], joint order matched by name.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../bench/reference/pinocchio_ur5.json"
    ))
    .unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let r = ur5();
    let m = ChainModel::new(&r, [0.0, 0.0, -9.81]).unwrap();
    let names: Vec<String> = json["model"]["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap().to_string())
        .collect();
    let ours: Vec<usize> = names
        .iter()
        .map(|j| OperatingPoint::coordinate(&m, j).unwrap())
        .collect();
    let vec_of = |v: &serde_json::Value| -> Vec<f64> {
        let pin: Vec<f64> = v
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let mut out = vec![0.0; pin.len()];
        for (k, &c) in ours.iter().enumerate() {
            out[c] = pin[k];
        }
        out
    };
    let states = json["states"].as_array().unwrap();
    assert_eq!(states.len(), 10);
    for s in states {
        let (q, v, a, tau) = (
            vec_of(&s["q"]),
            vec_of(&s["v"]),
            vec_of(&s["a"]),
            vec_of(&s["rnea_tau"]),
        );
        let (t, _, _) = analytical(&m, &q, &v, &a);
        println!("Pinocchio rnea τ {:.1e}", rel_vec(&t, &tau));
        assert!(rel_vec(&t, &tau) < 1e-12, "{:e}", rel_vec(&t, &tau));
    }
}

#[test]
fn a_flexible_model_is_refused_naming_the_link() {
    let r = chain::from_file(testkit::robots::robot_path("elbow_roll_arm.urdf")).unwrap();
    let m = model(&r);
    let e = RneaDerivativesWorkspace::new(&m).unwrap_err();
    let RneaDerivativesError::FlexibleLink { link } = &e else {
        panic!("{e}");
    };
    assert!(
        m.bodies()
            .iter()
            .any(|b| &b.name == link && b.flexible.is_some())
    );
}

#[test]
fn wrong_sizes_are_errors() {
    let m = model(&ur5());
    let mut ws = RneaDerivativesWorkspace::new(&m).unwrap();
    let (mut a, mut a2, mut b) = (
        DMatrix::zeros(6, 6),
        DMatrix::zeros(6, 6),
        DMatrix::zeros(6, 5),
    );
    let z = [0.0; 6];
    assert_eq!(
        inverse_dynamics_derivatives(&m, &mut ws, &z[..5], &z, &z, &mut a, &mut a2),
        Err(RneaDerivativesError::Dimension {
            what: "q",
            expected: 6,
            given: 5
        })
    );
    assert!(matches!(
        inverse_dynamics_derivatives(&m, &mut ws, &z, &z, &z, &mut a, &mut b),
        Err(RneaDerivativesError::Dimension {
            what: "dtau_dqd",
            ..
        })
    ));
}

/// max |X − Y| / max(1, max |Y|) over A, B, C, x₀ and y₀ of the two paths.
fn paths_agree(lin: &mut Linearization<'_>, op: &OperatingPoint) -> f64 {
    lin.analytical_rigid_derivatives(false);
    let jet = lin.linearize(op).unwrap();
    lin.analytical_rigid_derivatives(true);
    let ana = lin.linearize(op).unwrap();
    assert_eq!(ana.state_names, jet.state_names);
    let v = |x: &[f64]| DMatrix::from_column_slice(x.len(), 1, x);
    [
        rel(&ana.a, &jet.a),
        rel(&ana.b, &jet.b),
        rel(&ana.c, &jet.c),
        rel(&v(&ana.output0), &v(&jet.output0)),
        rel(&v(&ana.state_derivative0), &v(&jet.state_derivative0)),
        rel(&ana.second_order.stiffness, &jet.second_order.stiffness),
        rel(&ana.second_order.damping, &jet.second_order.damping),
    ]
    .into_iter()
    .fold(0.0, f64::max)
}

#[test]
fn linearization_analytical_path_equals_the_dual_path() {
    // UR5: every joint torque-driven, torque and base-acceleration inputs, angle, rate and end-effector
    // outputs, at a general non-equilibrium state.
    let r = ur5();
    let m = model(&r);
    let mut lin = Linearization::new(&m);
    let mut inputs: Vec<Input> = lin
        .joint_names()
        .iter()
        .map(|j| Input::JointTorque(j.to_string()))
        .collect();
    inputs.push(Input::BaseAcceleration(1));
    lin.inputs(&inputs).unwrap();
    lin.outputs(&[
        Output::JointAngle("elbow_joint".into()),
        Output::JointRate("wrist_1_joint".into()),
        Output::EndPointPosition {
            point: Some(chain::EndPoint::Link("wrist_3_link".into())),
            axis: 0,
        },
        Output::EndPointPosition {
            point: Some(chain::EndPoint::Link("tool0".into())),
            axis: 2,
        },
    ])
    .unwrap();
    let mut op = OperatingPoint::rest(&m)
        .with_input(Input::JointTorque("shoulder_lift_joint".into()), 12.0)
        .with_input(Input::BaseAcceleration(0), 0.7);
    op.q = vec![0.1, -1.0, 1.2, -0.4, 0.9, 0.3];
    op.qd = vec![0.5, -0.2, 0.3, 1.0, -0.7, 0.2];
    let e = paths_agree(&mut lin, &op);
    println!("UR5: analytical vs dual linearization {e:.1e}");
    assert!(e < 1e-12, "UR5: {e:e}");

    // The rigid tree: j1 voltage-driven (back-EMF), j3 prescribed with an acceleration input, j6 with a
    // Coulomb law, outputs on the fixed-mounted branch and a prismatic joint.
    let r = tree();
    let m = model(&r);
    let mut lin = Linearization::new(&m);
    lin.drive("j1", JointDrive::Voltage)
        .unwrap()
        .drive("j3", JointDrive::Prescribed)
        .unwrap();
    lin.inputs(&[
        Input::Voltage("j1".into()),
        Input::JointTorque("j2".into()),
        Input::PrescribedAcceleration("j3".into()),
        Input::BaseAcceleration(2),
    ])
    .unwrap();
    lin.outputs(&[
        Output::JointAngle("j2".into()),
        Output::JointRate("j3".into()),
        Output::EndPointPosition {
            point: Some(chain::EndPoint::Link("l3".into())),
            axis: 1,
        },
        Output::EndPointPosition {
            point: Some(chain::EndPoint::Link("l6".into())),
            axis: 0,
        },
        Output::EndPointPosition {
            point: Some(chain::EndPoint::Link("l4".into())),
            axis: 2,
        },
    ])
    .unwrap();
    lin.coulomb_friction(Some(0.05)).unwrap();
    let mut op = OperatingPoint::rest(&m)
        .with_input(Input::Voltage("j1".into()), 3.0)
        .with_input(Input::PrescribedAcceleration("j3".into()), -0.8);
    op.q = vec![0.4, 0.15, -0.7, 1.1, -0.3];
    op.qd = vec![0.6, -0.3, 0.8, -1.2, 0.9];
    assert_eq!(m.nq(), 5);
    let e = paths_agree(&mut lin, &op);
    println!("rigid tree: analytical vs dual linearization {e:.1e}");
    assert!(e < 1e-12, "rigid tree: {e:e}");

    // The same with motor inductance: the current is a state, the back-EMF enters through its own row.
    let r = chain::from_str(&RIGID_TREE.replace(
        r#"resistance="1.2""#,
        r#"resistance="1.2" inductance="0.004""#,
    ))
    .unwrap();
    let m = model(&r);
    let mut lin = Linearization::new(&m);
    lin.drive("j1", JointDrive::Voltage).unwrap();
    lin.inputs(&[Input::Voltage("j1".into()), Input::JointTorque("j5".into())])
        .unwrap();
    lin.outputs(&[Output::EndPointPosition {
        point: Some(chain::EndPoint::Link("l6".into())),
        axis: 1,
    }])
    .unwrap();
    let mut op = op.clone();
    op.inputs.clear();
    op.currents = vec![("j1".into(), 0.7)];
    let e = paths_agree(&mut lin, &op);
    assert_eq!(
        lin.linearize(&op).unwrap().state_names.last().unwrap(),
        "i:j1"
    );
    println!("rigid tree with inductance: analytical vs dual linearization {e:.1e}");
    assert!(e < 1e-12, "rigid tree with inductance: {e:e}");
}
