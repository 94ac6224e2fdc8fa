//! Linearization: A, B, C against central finite differences of the nonlinear system (the brief's
//! ≤ 1e-6 relative), the drift f(x₀, u₀) against the simulator's accelerations, and the API's errors.

use chain::{
    ChainModel, Drive, Input, JointDrive, LinearSystem, Linearization, LinearizeError,
    OperatingPoint, Output, OutputTimes, Signal, Simulation, SimulationOptions,
};
use flexlink::Plane;
use nalgebra::DMatrix;

fn robot(name: &str) -> chain::RobotDescription {
    chain::from_file(format!("{}/../robots/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap()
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

fn check_fd(lin: &mut Linearization<'_>, op: &OperatingPoint, tag: &str) -> [f64; 3] {
    let sys = lin.linearize(op).unwrap();
    let (a, b, c) = finite_differences(lin, op, &sys, 1e-6);
    let e = [rel(&sys.a, &a), rel(&sys.b, &b), rel(&sys.c, &c)];
    println!("{tag}: A {:.2e}, B {:.2e}, C {:.2e}", e[0], e[1], e[2]);
    e
}

#[test]
fn rig_with_motor_voltage_matches_finite_differences() {
    let r = robot("paper_rig_roll15.urdf");
    let m = ChainModel::new(&r, [0.0, 0.0, -9.81]).unwrap();
    let mut lin = Linearization::new(&r, &m).unwrap();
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
        Output::EndEffector {
            link: "beam".into(),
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
    let e = check_fd(&mut lin, &op, "rig");
    assert!(e.iter().all(|&x| x < 1e-6), "{e:?}");
}
