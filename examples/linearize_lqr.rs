//! Linearize a robot and design a controller, as a controls engineer would: the paper's rig at ζ_L = 15°
//! is linearized about rest with the hub torque as input (exact A, B by dual numbers, named states), an LQR
//! that weights the hub angle and the tip's in-plane deflection is designed on it, and the *nonlinear*
//! model (both planes, centrifugal terms) is simulated under that state feedback, sampled at 1 kHz, for a
//! 0.3 rad step of the hub.
//!
//! Run with `cargo run --release --example linearize_lqr`.

use flexrobot::chain::{
    self, ChainModel, Controller, Drive, Input, JointDrive, Linearization, OperatingPoint, Output,
    Simulation, SimulationOptions,
};
use flexrobot::control::lqr;
use nalgebra::DMatrix;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/paper_rig_roll15.urdf");
    let robot = chain::from_file(path)?;
    let model = ChainModel::new(&robot, [0.0; 3])?;

    // 1. Linearize about rest: x = [q; q̇] of all five coordinates, u = the hub torque, y = θ_e and w(L).
    let mut lin = Linearization::new(&model);
    lin.drive("motor", JointDrive::Torque)?;
    lin.inputs(&[Input::parse("tau:motor")?])?;
    lin.outputs(&[Output::parse("theta_e:beam")?, Output::parse("tip_w:beam")?])?;
    let sys = lin.linearize(&OperatingPoint::rest(&model))?;
    println!("states {:?}", sys.state_names);
    println!(
        "inputs {:?}, outputs {:?}",
        sys.input_names, sys.output_names
    );

    // 2. LQR: J = ∫ (θ²/0.05² + w(L)²/0.01² + small rate weights + T²/0.5²) dt.
    let n = sys.nx();
    let mut q = DMatrix::<f64>::zeros(n, n);
    q[(
        sys.state("q:motor").ok_or("q:motor")?,
        sys.state("q:motor").ok_or("q:motor")?,
    )] = 1.0 / 0.05f64.powi(2);
    let w_row = sys.c.row(1).clone_owned(); // w(L) as a function of the state
    q += w_row.transpose() * &w_row / 0.01f64.powi(2);
    for k in n / 2..n {
        q[(k, k)] += 1e-2;
    }
    let r = DMatrix::from_element(1, 1, 1.0 / 0.5f64.powi(2));
    let design = lqr(&sys.a, &sys.b, &q, &r, None)?;
    let slowest = design
        .closed_loop_eigenvalues
        .iter()
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let gains: Vec<String> = design.k.iter().map(|g| format!("{g:.4}")).collect();
    println!(
        "LQR: K = [{}], Riccati residual {:.1e}, slowest closed-loop pole Re = {slowest:.3} 1/s",
        gains.join(", "),
        design.relative_residual
    );

    // 3. The nonlinear rig under u = −K(x − x_ref), sampled every millisecond.
    let reference = 0.3;
    let k = design.k.clone();
    let hub = sys.state("q:motor").ok_or("q:motor")?;
    let mut sim = Simulation::new(&model);
    sim.drive("motor", Drive::Torque(0.0.into()))?;
    sim.controller(Controller::new(1e-3, &["motor"], move |_t, q, qd| {
        let mut u = 0.0;
        for (j, (x, xd)) in q.iter().zip(qd).enumerate() {
            let target = if j == hub { reference } else { 0.0 };
            u -= k[(0, j)] * (x - target) + k[(0, q.len() + j)] * xd;
        }
        vec![u]
    }))?;
    let run = sim.run(&SimulationOptions::new(4.0))?;
    let last = run.len() - 1;
    let tip = |k: usize| run.tip_deflections[k][0];
    let peak_w = (0..run.len()).map(|k| tip(k)[0].abs()).fold(0.0, f64::max);
    let peak_v = (0..run.len()).map(|k| tip(k)[1].abs()).fold(0.0, f64::max);
    println!(
        "closed loop: hub at {:.5} rad after 4 s (step {reference} rad); peak tip w {peak_w:.3e} m, v {peak_v:.3e} m",
        run.q[last][0]
    );
    println!(
        "(the small offset is the joint's Coulomb friction, which state feedback without integral action does \
         not remove; `flexrobot paper` adds the integral state)"
    );
    Ok(())
}
