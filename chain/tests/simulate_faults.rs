//! Faults in the numerics: a run that diverges stops with a typed error naming the time and the
//! coordinate, in every integration method.
//!
//! The divergence: the rotating beam (robots/rotating_beam.urdf: a free hub of 6.25e-4 kg·m² carrying a
//! 10 m beam, four shapes per plane, gravity off) released with a large rate of its fourth in-plane
//! shape. The truncated model's M(q) loses positive definiteness once a high shape's amplitude passes a
//! fraction of a percent of the length (flexlink's forward dynamics documents the margin), and the motion
//! reaches that amplitude within a quarter period. The reference time t_c is found apart from the
//! simulator: along the linear free vibration q_w4(t) = (v/ω₄)·sin(ω₄t), the first time at which
//! nalgebra's Cholesky factorisation of M(q(t)) fails. The simulated motion is not quite that one (the
//! hub turns, the shapes couple, and the loss comes sooner), so the fault is expected in
//! [0.9 t_c, t_c + one step]. Near it the accelerations grow without bound (M turns singular): the
//! adaptive methods' step size collapses in front of it, generalized-α's Newton iteration fails on the step
//! across it, and RK4 steps into the indefinite region.

use chain::{ChainModel, ChainWorkspace, Method, Simulation, SimulationError, SimulationOptions};
use flexlink::Plane;

/// The index of `beam.w4` in the coordinates (hub, w1..w4, v1..v4).
const W4: usize = 4;

fn beam() -> ChainModel {
    let robot = chain::from_file(testkit::robots::robot_path("rotating_beam.urdf")).unwrap();
    ChainModel::new(&robot, [0.0; 3]).unwrap()
}

fn omega4(model: &ChainModel) -> f64 {
    let f = model
        .bodies()
        .iter()
        .find_map(|b| b.flexible.as_ref())
        .unwrap();
    f.basis_frequencies(Plane::W)[3]
}

/// The first time (to 1e-6 s) at which M(q) along the linear free vibration of `beam.w4` with initial
/// rate `rate` is not positive definite (nalgebra's Cholesky).
fn definiteness_lost(model: &ChainModel, rate: f64) -> f64 {
    let w = omega4(model);
    let mut ws = ChainWorkspace::new(model);
    let mut q = vec![0.0; model.nq()];
    (1..)
        .map(|k| k as f64 * 1e-6)
        .take_while(|t| *t < std::f64::consts::FRAC_PI_2 / w)
        .find(|&t| {
            q[W4] = rate / w * (w * t).sin();
            chain::mass_matrix(model, &mut ws, &q)
                .clone()
                .cholesky()
                .is_none()
        })
        .expect("the amplitude rate/ω₄ is beyond the definiteness limit")
}

/// The smallest relative Cholesky pivot l_jj²/M_jj of M at rest (nalgebra's factor).
fn rest_pivot(model: &ChainModel) -> f64 {
    let mut ws = ChainWorkspace::new(model);
    let m = chain::mass_matrix(model, &mut ws, &vec![0.0; model.nq()]).clone();
    let l = m.clone().cholesky().unwrap().l();
    (0..model.nq())
        .map(|j| l[(j, j)].powi(2) / m[(j, j)])
        .fold(f64::INFINITY, f64::min)
}

fn run(model: &ChainModel, method: Method, rate: f64, t_end: f64) -> Result<(), SimulationError> {
    let mut qd0 = vec![0.0; model.nq()];
    qd0[W4] = rate;
    let mut options = SimulationOptions::new(t_end).method(method);
    options.deflection_limit = None;
    options.qd0 = Some(qd0);
    Simulation::new(model).run(&options).map(|_| ())
}

#[test]
fn a_divergence_is_a_typed_error_with_time_and_coordinate_in_every_method() {
    let model = beam();
    let rate = 10.0;
    let t_c = definiteness_lost(&model, rate);
    // The linear path's bound: ω₄t_c is well inside the quarter period, so the limit is reached.
    assert!(
        t_c > 1e-3 && t_c < 0.9 * std::f64::consts::FRAC_PI_2 / omega4(&model),
        "{t_c}"
    );
    let h = 1e-4;
    let rest = rest_pivot(&model);
    let methods = [
        ("DOP853", Method::dop853(1e-8, 1e-10)),
        ("RODAS4", Method::rodas(1e-8, 1e-10)),
        ("EXPRB43", Method::exponential(1e-8, 1e-10)),
        ("ROS34PW2", Method::rosenbrock_w(1e-8, 1e-10)),
        ("generalized-α", Method::generalized_alpha(h, 0.9)),
        ("RK4", Method::rk4(h)),
    ];
    let names = model.coordinate_names();
    for (name, method) in methods {
        let e = run(&model, method, rate, 0.5).expect_err(name);
        match &e {
            SimulationError::StepSizeCollapse {
                time,
                coordinate,
                acceleration,
                pivot_coordinate,
                pivot,
                ..
            } => {
                assert!(*time > 0.9 * t_c && *time < t_c + h, "{name}: {e}");
                assert!(coordinate.starts_with("beam."), "{name}: {e}");
                assert!(names.contains(pivot_coordinate), "{name}: {e}");
                assert!(
                    acceleration.is_finite() && acceleration.abs() > 1e5,
                    "{name}: {e}"
                );
                if name == "generalized-α" {
                    // The step across fails from a state where M is still as well conditioned as at rest.
                    assert!(*pivot > 0.5 * rest, "{name}: {e}");
                } else {
                    // In front of the loss of definiteness: the smallest pivot is a small fraction of its
                    // value at rest (0.029).
                    assert!(*pivot > 0.0 && *pivot < 1e-3 * rest, "{name}: {e}");
                }
            }
            // RK4 steps into the indefinite region: a stage evaluation fails, at the last shape's pivot.
            SimulationError::NotPositiveDefinite {
                time,
                coordinate,
                pivot,
            } => {
                assert_eq!(name, "RK4", "{e}");
                assert!(*time > 0.9 * t_c && *time < t_c + h, "{name}: {e}");
                assert_eq!(coordinate, "beam.w4", "{name}: {e}");
                assert!(*pivot <= 0.0, "{name}: {e}");
            }
            other => panic!("{name}: {other}"),
        }
        let text = e.to_string();
        assert!(
            text.contains("t = ") && text.contains("`beam."),
            "{name}: {text}"
        );
    }
    // The control: a tenth of the rate stays inside the range, and every method runs past t_c.
    for method in [
        Method::dop853(1e-8, 1e-10),
        Method::generalized_alpha(h, 0.9),
        Method::rk4(h),
    ] {
        run(&model, method, 1.0, 2.0 * t_c).unwrap();
    }
}

/// An exhausted step budget names the free coordinate with the largest acceleration at the last accepted
/// state. The beam released with a rate of its fourth in-plane shape stops after 20 DOP853 steps with
/// `SimulationError::MaxSteps`; the reference is a second run of the same set-up to that time, whose last
/// row's q̈ has its largest |entry| at the named coordinate, with the same value (the second run's steps
/// end on that time, so its state differs at the level of the tolerance: 1e-6 relative).
#[test]
fn an_exhausted_step_budget_names_the_fastest_coordinate() {
    let model = beam();
    let mut qd0 = vec![0.0; model.nq()];
    qd0[W4] = 1e-3;
    let method = |max_steps| Method::Adaptive {
        rtol: 1e-10,
        atol: 1e-12,
        max_steps,
    };
    let mut options = SimulationOptions::new(10.0).method(method(20));
    options.qd0 = Some(qd0.clone());
    let e = Simulation::new(&model).run(&options).unwrap_err();
    let SimulationError::MaxSteps {
        time,
        coordinate: Some(coordinate),
        acceleration,
        ..
    } = &e
    else {
        panic!("{e:?}");
    };
    assert!(
        e.to_string()
            .contains(&format!("`{coordinate}` has the largest acceleration")),
        "{e}"
    );
    let mut to_there = SimulationOptions::new(*time).method(method(10_000));
    to_there.qd0 = Some(qd0);
    let run = Simulation::new(&model).run(&to_there).unwrap();
    let qdd = run.qdd.last().unwrap();
    // No drive: every coordinate is free.
    let (k, largest) = qdd
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        .unwrap();
    assert_eq!(&model.coordinate_names()[k], coordinate, "{e}");
    assert!(
        (largest - acceleration).abs() <= 1e-6 * largest.abs(),
        "{largest} against {acceleration}"
    );
}
