//! Load a robot from extended URDF and simulate it: the elbow-roll arm swings its shoulder through a
//! quintic 0.5 rad move in 0.8 s under gravity while the other joints are held (the elbow roll at 0.4 rad), and the
//! forearm's two-plane tip vibration and the shoulder's driving torque are reported. The trajectory
//! is written as CSV.
//!
//! Run with `cargo run --release --example load_and_simulate [OUT.csv]`.

use flexrobot::chain::{
    self, ChainModel, Drive, OutputTimes, Profile, Simulation, SimulationOptions,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/elbow_roll_arm.urdf");
    let robot = chain::from_file(path)?;
    let model = ChainModel::new(&robot, [0.0, 0.0, -9.81])?;
    println!(
        "{}: {} coordinates: {}",
        model.name(),
        model.nq(),
        model.coordinate_names().join(", ")
    );

    let mut sim = Simulation::new(&model);
    sim.drive(
        "shoulder_pitch",
        Drive::Prescribed(Profile::quintic(0.5, 0.8)?),
    )?;
    // The other joints are held (prescribed constant motion; their holding torques are computed): the
    // elbow roll at 0.4 rad, so the forearm's section axes are rolled against the plane of the swing and
    // it vibrates in both planes (the elbow-roll wrist); the rest at zero.
    for j in robot.joints().iter().filter(|j| j.kind.is_actuated()) {
        let hold = if j.name == "elbow_roll" { 0.4 } else { 0.0 };
        if j.name != "shoulder_pitch" {
            sim.drive(&j.name, Drive::Prescribed(Profile::constant(hold)?))?;
        }
    }

    let options = SimulationOptions::new(1.5).output(OutputTimes::Even(0.005));
    let run = sim.run(&options)?;
    let forearm = run
        .header
        .flexible_links
        .iter()
        .position(|l| l == "forearm")
        .ok_or("the arm has a flexible forearm")?;
    let peak = |plane: usize| {
        run.tip_deflections
            .iter()
            .map(|d| d[forearm][plane].abs())
            .fold(0.0, f64::max)
    };
    println!(
        "{} steps, {} evaluations; forearm tip: max |w| = {:.3e} m, max |v| = {:.3e} m",
        run.stats.accepted_steps,
        run.stats.evaluations,
        peak(0),
        peak(1)
    );
    if let Some(tau) = run.driving_torque("shoulder_pitch") {
        let max = tau.iter().fold(0.0f64, |m, t| m.max(t.abs()));
        println!("max |shoulder torque| = {max:.3} N·m");
    }
    if let Some(out) = std::env::args().nth(1) {
        flexrobot::output::write_atomically(out.as_ref(), |w| run.write_csv_to(w))?;
        println!("wrote {out}");
    }
    Ok(())
}
