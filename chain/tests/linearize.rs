//! Linearization: A, B, C against central finite differences of the nonlinear system (to
//! ≤ 1e-6 relative), the drift f(x₀, u₀) against the simulator's accelerations, and the API's errors.

use chain::{
    ChainModel, Drive, Input, JointDrive, LinearSystem, Linearization, LinearizeError,
    OperatingPoint, Output, OutputTimes, Signal, Simulation, SimulationOptions,
};
use flexlink::Plane;
use nalgebra::DMatrix;

fn robot(name: &str) -> chain::RobotDescription {
    chain::from_file(testkit::robots::robot_path(name)).unwrap()
}

/// Central differences of (f, g) in x and u with steps h·max(1, |x_j|); returns (A, B, C).
fn finite_differences(
    lin: &mut Linearization<'_>,
    op: &OperatingPoint,
    sys: &LinearSystem,
    h: f64,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let (nx, nu, ny) = (sys.nx(), sys.b.ncols(), sys.c.nrows());
    let (mut a, mut b, mut c) = (
        DMatrix::zeros(nx, nx),
        DMatrix::zeros(nx, nu),
        DMatrix::zeros(ny, nx),
    );
    let x0 = sys.state0.clone();
    let u0 = sys.input0.clone();
    for j in 0..nx + nu {
        let (mut xp, mut xm, mut up, mut um) = (x0.clone(), x0.clone(), u0.clone(), u0.clone());
        let step = if j < nx {
            let s = h * x0[j].abs().max(1.0);
            xp[j] += s;
            xm[j] -= s;
            s
        } else {
            let s = h * u0[j - nx].abs().max(1.0);
            up[j - nx] += s;
            um[j - nx] -= s;
            s
        };
        let (fp, yp) = lin.evaluate(op, &xp, &up).unwrap();
        let (fm, ym) = lin.evaluate(op, &xm, &um).unwrap();
        for i in 0..nx {
            let d = (fp[i] - fm[i]) / (2.0 * step);
            if j < nx {
                a[(i, j)] = d;
            } else {
                b[(i, j - nx)] = d;
            }
        }
        if j < nx {
            for i in 0..ny {
                c[(i, j)] = (yp[i] - ym[i]) / (2.0 * step);
            }
        }
    }
    (a, b, c)
}

/// max |X − Y| / max |X| over the matrix (0 for an empty or zero matrix).
fn rel(x: &DMatrix<f64>, y: &DMatrix<f64>) -> f64 {
    let s = x.amax();
    if s == 0.0 {
        (x - y).amax()
    } else {
        (x - y).amax() / s
    }
}

/// Relative errors of (A, B, C) against central differences with relative step `h` (the differences'
/// own error is O(h²) truncation plus O(ε/h) round-off).
fn check_fd(lin: &mut Linearization<'_>, op: &OperatingPoint, tag: &str, h: f64) -> [f64; 3] {
    let sys = lin.linearize(op).unwrap();
    let (a, b, c) = finite_differences(lin, op, &sys, h);
    let e = [rel(&sys.a, &a), rel(&sys.b, &b), rel(&sys.c, &c)];
    println!("{tag}: A {:.2e}, B {:.2e}, C {:.2e}", e[0], e[1], e[2]);
    e
}

#[test]
fn rig_with_motor_voltage_matches_finite_differences() {
    // Reference: central differences of the nonlinear system (f64 forward dynamics) at a general state
    // with a voltage-driven motor (current state), tip forces, base acceleration and every output kind.
    let r = robot("paper_rig_roll15.urdf");
    let m = ChainModel::new(&r, [0.0, 0.0, -9.81]).unwrap();
    let mut lin = Linearization::new(&m);
    lin.drive("motor", JointDrive::Voltage).unwrap();
    lin.inputs(&[
        Input::Voltage("motor".into()),
        Input::TipForce {
            link: "beam".into(),
            axis: 1,
        },
        Input::BaseAcceleration(2),
    ])
    .unwrap();
    lin.outputs(&[
        Output::JointAngle("motor".into()),
        Output::Sensor("tacho".into()),
        Output::EndPointAngle("beam".into()),
        Output::Sensor("sg_w1".into()),
        Output::Sensor("sg_v2".into()),
        Output::TipDeflection {
            link: "beam".into(),
            plane: Plane::V,
        },
        Output::EndPointPosition {
            point: Some(chain::EndPoint::Link("beam".into())),
            axis: 1,
        },
    ])
    .unwrap();
    let op = OperatingPoint::rest(&m)
        .with_coordinate(&m, "motor", 0.3, 1.2)
        .unwrap()
        .with_coordinate(&m, "beam.w1", 0.01, -0.2)
        .unwrap()
        .with_coordinate(&m, "beam.v1", -0.004, 0.05)
        .unwrap()
        .with_input(Input::Voltage("motor".into()), 2.0)
        .with_input(
            Input::TipForce {
                link: "beam".into(),
                axis: 2,
            },
            0.3,
        );
    let e = check_fd(&mut lin, &op, "rig", 1e-6);
    assert!(e.iter().all(|&x| x < 1e-6), "{e:?}");
}

#[test]
fn elbow_roll_arm_with_torques_friction_and_base_motion_matches_finite_differences() {
    // Reference: central differences, at a non-equilibrium state with smooth Coulomb friction.
    let r = robot("elbow_roll_arm.urdf");
    let m = ChainModel::new(&r, [0.0, 0.0, -9.81]).unwrap();
    let mut lin = Linearization::new(&m);
    let joints: Vec<String> = lin.joint_names().iter().map(|s| s.to_string()).collect();
    let mut inputs: Vec<Input> = joints
        .iter()
        .map(|j| Input::JointTorque(j.clone()))
        .collect();
    inputs.extend([
        Input::BaseAcceleration(0),
        Input::BaseAcceleration(2),
        Input::TipForce {
            link: "forearm".into(),
            axis: 2,
        },
    ]);
    lin.inputs(&inputs).unwrap();
    lin.outputs(&[
        Output::EndPointPosition {
            point: Some(chain::EndPoint::Link("payload".into())),
            axis: 0,
        },
        Output::EndPointPosition {
            point: Some(chain::EndPoint::Link("forearm".into())),
            axis: 2,
        },
        Output::TipDeflection {
            link: "upper_arm".into(),
            plane: Plane::W,
        },
        Output::EndPointAngle("forearm".into()),
        Output::JointRate("elbow_roll".into()),
    ])
    .unwrap();
    lin.coulomb_friction(Some(0.05)).unwrap();
    // A general, non-equilibrium state with deflections, rates, torques and a base acceleration.
    let mut op = OperatingPoint::rest(&m);
    for (k, v) in op.q.iter_mut().enumerate() {
        *v = 0.3
            * ((k as f64) * 1.7).sin()
            * if m.coordinate_names()[k].contains('.') {
                0.01
            } else {
                1.0
            };
    }
    for (k, v) in op.qd.iter_mut().enumerate() {
        *v = 0.5
            * ((k as f64) * 0.9).cos()
            * if m.coordinate_names()[k].contains('.') {
                0.1
            } else {
                1.0
            };
    }
    let op = op
        .with_input(Input::JointTorque("shoulder_pitch".into()), 3.0)
        .with_input(Input::BaseAcceleration(1), 0.7);
    // The arm's A spans 1e-2 … 2e8 (the light wrist on the forearm's strong-plane mode), so the differences
    // are at their best near h = 1e-5: measured max error of A relative to max |A| 1.1e-5, 1.1e-7, 2.7e-7,
    // 2.7e-6 for h = 1e-4, 1e-5, 1e-6, 1e-7 (h² truncation, then ε/h round-off): the duals are exact.
    let e = check_fd(&mut lin, &op, "elbow-roll arm", 1e-5);
    assert!(e.iter().all(|&x| x < 1e-6), "{e:?}");
}

#[test]
fn steady_spin_with_a_prescribed_acceleration_input_matches_finite_differences() {
    // Reference: central differences; the hub's q and q̇ become states with q̈ = u.
    let r = robot("rotating_beam.urdf");
    let m = ChainModel::new(&r, [0.0, 0.0, -9.81]).unwrap();
    let mut lin = Linearization::new(&m);
    lin.drive("hub_joint", JointDrive::Prescribed).unwrap();
    lin.inputs(&[Input::PrescribedAcceleration("hub_joint".into())])
        .unwrap();
    lin.outputs(&[Output::TipDeflection {
        link: "beam".into(),
        plane: Plane::W,
    }])
    .unwrap();
    let op = OperatingPoint::rest(&m)
        .with_coordinate(&m, "hub_joint", 0.4, 2.0)
        .unwrap()
        .with_coordinate(&m, "beam.w1", 0.05, 0.01)
        .unwrap()
        .with_input(Input::PrescribedAcceleration("hub_joint".into()), 0.3);
    let sys = lin.linearize(&op).unwrap();
    assert_eq!(sys.state_names[0], "q:hub_joint");
    assert_eq!(sys.nx(), 2 * 9);
    let e = check_fd(&mut lin, &op, "rotating beam", 1e-6);
    assert!(e.iter().all(|&x| x < 1e-6), "{e:?}");
    // Without the input the hub has no state; more outputs after a first linearization resize the scratch.
    lin.inputs(&[]).unwrap();
    lin.outputs(&[
        Output::TipDeflection {
            link: "beam".into(),
            plane: Plane::W,
        },
        Output::TipDeflection {
            link: "beam".into(),
            plane: Plane::V,
        },
        Output::JointAngle("hub_joint".into()),
    ])
    .unwrap();
    let sys = lin.linearize(&op).unwrap();
    assert_eq!((sys.nx(), sys.c.nrows()), (2 * 8, 3));
    assert!(
        sys.c.row(2).amax() == 0.0,
        "a held joint's angle does not deviate"
    );
}

#[test]
fn the_drift_equals_the_simulators_accelerations() {
    // Reference: the simulator's own right-hand side (chain::simulate), which solves M_FF q̈_F = τ − h with
    // its own drive code: f(x₀, u₀) must equal its q̈ at t = 0 (currents start at 0 A in the simulator).
    let r = robot("paper_rig_roll15.urdf");
    let m = ChainModel::new(&r, [0.0, 0.0, -9.81]).unwrap();
    let q0 = vec![0.2, 0.003, -0.001, 0.002, 0.0005];
    let qd0 = vec![0.8, 0.05, 0.01, -0.02, 0.0];
    let mut sim = Simulation::new(&m);
    sim.drive("motor", Drive::Voltage(Signal::Constant(1.5)))
        .unwrap();
    let run = sim
        .run(
            &SimulationOptions::new(1e-3)
                .output(OutputTimes::Times(vec![0.0]))
                .initial_state(q0.clone(), qd0.clone()),
        )
        .unwrap();
    let mut lin = Linearization::new(&m);
    lin.drive("motor", JointDrive::Voltage).unwrap();
    lin.coulomb_friction(Some(chain::DEFAULT_COULOMB_VELOCITY))
        .unwrap();
    let op = OperatingPoint {
        q: q0,
        qd: qd0,
        inputs: vec![(Input::Voltage("motor".into()), 1.5)],
        currents: vec![("motor".into(), 0.0)],
    };
    let sys = lin.linearize(&op).unwrap();
    let ns = 5;
    for k in 0..ns {
        let (a, b) = (sys.state_derivative0[ns + k], run.qdd[0][k]);
        assert!(
            (a - b).abs() <= 1e-12 * b.abs().max(1.0),
            "{}: {a} vs {b}",
            sys.state_names[ns + k]
        );
    }
}

#[test]
fn torque_columns_are_the_inverse_mass_matrix() {
    // Reference: ∂q̈/∂τ = M⁻¹ (independent: chain::mass_matrix and nalgebra's LU inverse).
    let r = robot("ur5.urdf");
    let m = ChainModel::new(&r, [0.0, 0.0, -9.81]).unwrap();
    let mut lin = Linearization::new(&m);
    let joints: Vec<String> = lin.joint_names().iter().map(|s| s.to_string()).collect();
    let inputs: Vec<Input> = joints
        .iter()
        .map(|j| Input::JointTorque(j.clone()))
        .collect();
    lin.inputs(&inputs).unwrap();
    let mut op = OperatingPoint::rest(&m);
    op.q = vec![0.1, -1.0, 1.2, -0.4, 0.9, 0.3];
    op.qd = vec![0.5, -0.2, 0.3, 1.0, -0.7, 0.2];
    let sys = lin.linearize(&op).unwrap();
    let mut ws = chain::ChainWorkspace::<f64>::new(&m);
    let minv = chain::mass_matrix(&m, &mut ws, &op.q)
        .clone()
        .lu()
        .try_inverse()
        .unwrap();
    let b = sys.b.rows(6, 6).into_owned();
    assert!(rel(&minv, &b) < 1e-12, "{:e}", rel(&minv, &b));
    let e = check_fd(&mut lin, &op, "UR5", 1e-6);
    assert!(e.iter().all(|&x| x < 1e-6), "{e:?}");
}

#[test]
fn truncation_keeps_the_named_states_and_their_blocks() {
    // The paper's design model: the ζ_L = 0 rig with voltage input, two in-plane modes only.
    let r = robot("paper_rig_roll0.urdf");
    let m = ChainModel::new(&r, [0.0, 0.0, -9.81]).unwrap();
    let mut lin = Linearization::new(&m);
    lin.drive("motor", JointDrive::Voltage).unwrap();
    lin.inputs(&[Input::Voltage("motor".into())]).unwrap();
    lin.outputs(&[
        Output::JointAngle("motor".into()),
        Output::JointRate("motor".into()),
        Output::EndPointAngle("beam".into()),
        Output::Sensor("sg_w1".into()),
        Output::Sensor("sg_w2".into()),
    ])
    .unwrap();
    let full = lin.linearize(&OperatingPoint::rest(&m)).unwrap();
    let design = full
        .keep_coordinates(&["motor", "beam.w1", "beam.w2"])
        .unwrap();
    assert_eq!(
        design.state_names,
        [
            "q:motor",
            "q:beam.w1",
            "q:beam.w2",
            "qd:motor",
            "qd:beam.w1",
            "qd:beam.w2",
            "i:motor"
        ]
    );
    for (i, ni) in design.state_names.iter().enumerate() {
        let fi = full.state(ni).unwrap();
        assert_eq!(design.b[(i, 0)], full.b[(fi, 0)]);
        for (j, nj) in design.state_names.iter().enumerate() {
            assert_eq!(design.a[(i, j)], full.a[(fi, full.state(nj).unwrap())]);
        }
    }
    assert_eq!(design.second_order.mass.shape(), (3, 3));
    // θ_e = θ_b + Σφ'_j(L) q_j at ζ_L = 0 (eq. (26)): C's θ_e row has 1 on q:motor and φ'(L) on the modes.
    let f = r.link("beam").unwrap().flexible().unwrap();
    let dphi = &f.constants().w.tip_slope;
    assert_eq!(design.c[(2, 0)], 1.0);
    assert!((design.c[(2, 1)] - dphi[0]).abs() < 1e-12 * dphi[0].abs());
    assert!((design.c[(2, 2)] - dphi[1]).abs() < 1e-12 * dphi[1].abs());
    // ZOH: Φ = e^{AT} = I + AT + (AT)²/2 + R with |R| ≤ ‖AT‖³e^{‖AT‖}/6 (Taylor remainder, ∞-norm).
    let t = 1e-7;
    let d = design.discretize(t).unwrap();
    let at = &design.a * t;
    let n = (0..7).map(|i| at.row(i).abs().sum()).fold(0.0, f64::max);
    let taylor = DMatrix::identity(7, 7) + &at + &at * &at * 0.5;
    assert!(
        (d.phi - taylor).amax() <= n.powi(3) * n.exp() / 6.0,
        "‖AT‖ = {n}"
    );
    assert!(design.select_states(&["q:motr"]).is_err());
}

#[test]
fn errors_name_the_place() {
    let r = robot("paper_rig_roll0.urdf");
    let m = ChainModel::new(&r, [0.0, 0.0, -9.81]).unwrap();
    let mut lin = Linearization::new(&m);
    let e = lin.drive("motr", JointDrive::Voltage).unwrap_err();
    assert!(e.to_string().contains("did you mean `motor`"), "{e}");
    let e = lin.inputs(&[Input::Voltage("motor".into())]).unwrap_err();
    assert!(
        matches!(e, LinearizeError::DriveMismatch { ref joint, .. } if joint == "motor"),
        "{e}"
    );
    let e = lin.outputs(&[Output::Sensor("sg_w3".into())]).unwrap_err();
    assert!(
        e.to_string().contains("did you mean `sg_w1`")
            || e.to_string().contains("did you mean `sg_w2`"),
        "{e}"
    );
    let e = lin
        .outputs(&[Output::TipDeflection {
            link: "hub".into(),
            plane: Plane::W,
        }])
        .unwrap_err();
    assert!(
        matches!(e, LinearizeError::NotFlexible { ref link, .. } if link == "hub"),
        "{e}"
    );
    assert!(Input::parse("volt:motor").is_err());
    assert_eq!(
        Input::parse("u:motor").unwrap(),
        Input::Voltage("motor".into())
    );
    assert_eq!(
        Output::parse("sg_w1").unwrap(),
        Output::Sensor("sg_w1".into())
    );
    let mut op = OperatingPoint::rest(&m);
    op.q[1] = f64::NAN;
    let e = lin.linearize(&op).unwrap_err();
    assert!(
        matches!(e, LinearizeError::NonFinite { ref name, .. } if name == "beam.w1"),
        "{e}"
    );
    // A free joint without inertia: M is singular, and the error names the state.
    let r = chain::from_str(
        r#"<robot name="bare"><link name="a"/><link name="b"/>
        <joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint></robot>"#,
    )
    .unwrap();
    let m = ChainModel::new(&r, [0.0; 3]).unwrap();
    let e = Linearization::new(&m)
        .linearize(&OperatingPoint::rest(&m))
        .unwrap_err();
    assert!(
        matches!(e, LinearizeError::NotPositiveDefinite { ref state, .. } if state == "qd:j"),
        "{e}"
    );
}
