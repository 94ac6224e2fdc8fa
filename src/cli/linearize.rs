//! `flexrobot linearize`: A, B, C, D (and Φ, Γ with --dt) about an operating point, with names.

use super::args::{Gravity, values};
use super::common::{Failure, bad, emit, emit_json, linearize_failure, load, rows};
use super::pose::{Drift, PoseArgs};
use chain::{ChainModel, EndPoint, LinearSystem, Linearization, LinearizeError};
use std::path::PathBuf;

/// Linearize a robot about an operating point: A, B, C, D with named states, inputs and outputs.
///
/// States are q then q̇ of the free coordinates, then the currents of voltage-driven motors with
/// inductance (`q:motor`, `qd:beam.w1`, `i:motor`). Default inputs: each joint's motor voltage
/// (u:JOINT) if it has a DC motor, else its torque (tau:JOINT); default outputs: joint angles and tip
/// deflections. The report gives max |f(x0, u0)|, the operating point's distance from an equilibrium,
/// and warns when it exceeds 1e-6 g (with gravity on, the undeflected beams sag: --from-equilibrium).
#[derive(clap::Args, Debug)]
#[command(after_long_help = EXAMPLES, allow_negative_numbers = true)]
pub struct LinearizeArgs {
    /// The robot file.
    robot: PathBuf,
    #[command(flatten)]
    load: super::args::Loading,
    #[command(flatten)]
    pose: PoseArgs,
    /// Rates of the operating point, one per coordinate.
    #[arg(long, value_name = "VALUES", num_args = 1.., allow_negative_numbers = true)]
    qd: Vec<String>,
    /// Joint torques of the operating point, one per coordinate (zero on modal coordinates).
    #[arg(long, value_name = "VALUES", num_args = 1.., allow_negative_numbers = true)]
    tau: Vec<String>,
    /// Inputs, comma-separated: tau:JOINT, u:JOINT, f_x|f_y|f_z:LINK, a_base:x|y|z, qdd:JOINT.
    #[arg(long, value_name = "NAMES")]
    inputs: Vec<String>,
    /// Outputs, comma-separated: q:JOINT, qd:JOINT, tip_w|tip_v:LINK, theta_e:LINK, SENSOR,
    /// ee_x|ee_y|ee_z (the --end-point's world position) or ee_x|ee_y|ee_z:SPEC (another end point).
    #[arg(long, value_name = "NAMES")]
    outputs: Vec<String>,
    /// The end point of the ee_x, ee_y, ee_z outputs: LINK (its beam tip if flexible, else its
    /// origin), tip:LINK, origin:LINK, LINK@S or a <flex:frame>'s name [default: the last link's end].
    #[arg(long, value_name = "SPEC")]
    end_point: Option<String>,
    /// Hold a joint at its operating motion (prescribed; repeatable).
    #[arg(long, value_name = "JOINT")]
    prescribe: Vec<String>,
    /// Also discretize with a zero-order hold of this sample time (s).
    #[arg(long, value_name = "DT")]
    dt: Option<f64>,
    #[command(flatten)]
    gravity: Gravity,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

/// Runs the command.
pub fn run(a: &LinearizeArgs) -> Result<(), Failure> {
    let robot = load(&a.robot, a.load)?;
    let model = ChainModel::new(&robot, a.gravity.vector())
        .map_err(|e| bad(format!("{}: {e}", a.robot.display())))?;
    let mut lin = Linearization::new(&model);
    // Inputs: given, or each joint's voltage (if it has a DC motor) or torque; prescribed joints none.
    flexrobot::run::set_up_inputs(
        &mut lin,
        &a.prescribe,
        &flexrobot::run::split_names(&a.inputs),
    )
    .map_err(linearize_failure)?;
    if let Some(spec) = &a.end_point {
        EndPoint::parse(spec)
            .map_err(LinearizeError::from)
            .and_then(|p| lin.end_point(p).map(|_| ()))
            .map_err(|e| bad(format!("--end-point: {e}")))?;
    }
    // Outputs: given, or every joint angle and every flexible link's tip deflections.
    flexrobot::run::set_up_outputs(&model, &mut lin, &flexrobot::run::split_names(&a.outputs))
        .map_err(linearize_failure)?;
    let mut op = a.pose.operating_point(&model)?;
    let names = &model.coordinate_names();
    if let Some(qd) = values("qd", &a.qd, names)? {
        op.qd = qd;
    }
    if let Some(tau) = values("tau", &a.tau, names)? {
        op = flexrobot::run::with_joint_torques(&model, op, &tau).map_err(|c| {
            bad(format!(
                "--tau: `{c}` is a modal coordinate; its generalised force must be 0"
            ))
        })?;
    }
    a.pose.settle(&model, &mut op)?;
    let sys = lin.linearize(&op).map_err(linearize_failure)?;
    let drift = Drift::new(&sys.state_names, &sys.state_derivative0);
    drift.warn(a.gravity.vector() != [0.0; 3]);
    let discrete = match a.dt {
        Some(dt) => Some(sys.discretize(dt).map_err(|e| bad(format!("--dt: {e}")))?),
        None => None,
    };
    if a.json {
        let mut v = serde_json::json!({
            "robot": sys.robot,
            "states": sys.state_names,
            "inputs": sys.input_names,
            "outputs": sys.output_names,
            "A": rows(&sys.a),
            "B": rows(&sys.b),
            "C": rows(&sys.c),
            "D": rows(&sys.d),
            "x0": sys.state0,
            "u0": sys.input0,
            "y0": sys.output0,
            "xdot0": sys.state_derivative0,
            "equilibrium": drift.json(),
            "second_order": {
                "coordinates": sys.second_order.coordinates,
                "M": rows(&sys.second_order.mass),
                "D": rows(&sys.second_order.damping),
                "K": rows(&sys.second_order.stiffness),
                "B": rows(&sys.second_order.input),
            },
        });
        if let Some(d) = &discrete {
            v["dt"] = serde_json::json!(d.sample_time);
            v["Phi"] = serde_json::json!(rows(&d.phi));
            v["Gamma"] = serde_json::json!(rows(&d.gamma));
        }
        emit_json(&v)?;
    } else {
        let mut t = text(&sys, &drift);
        if let Some(d) = &discrete {
            t.push_str(&format!("\nZOH, T = {} s\n", d.sample_time));
            t.push_str(&matrix("Phi", &d.phi, &sys.state_names, &sys.state_names));
            t.push_str(&matrix(
                "Gamma",
                &d.gamma,
                &sys.state_names,
                &sys.input_names,
            ));
        }
        emit(&t);
    }
    Ok(())
}

fn matrix(name: &str, m: &nalgebra::DMatrix<f64>, rows: &[String], cols: &[String]) -> String {
    let mut s = format!(
        "{name} ({} × {}), columns: {}\n",
        m.nrows(),
        m.ncols(),
        cols.join(", ")
    );
    for (i, r) in rows.iter().enumerate() {
        s.push_str(&format!("  {r:>16}"));
        for j in 0..m.ncols() {
            s.push_str(&format!(" {:>12.5e}", m[(i, j)]));
        }
        s.push('\n');
    }
    s
}

fn text(sys: &LinearSystem, drift: &Drift) -> String {
    let mut s = format!(
        "{}: {} states, {} inputs, {} outputs (ẋ = Ax + Bu, y = Cx + Du about the operating point; SI units)\n",
        sys.robot,
        sys.nx(),
        sys.input_names.len(),
        sys.output_names.len()
    );
    s.push_str(&format!("states:  {}\n", sys.state_names.join(", ")));
    s.push_str(&format!("inputs:  {}\n", sys.input_names.join(", ")));
    s.push_str(&format!("outputs: {}\n", sys.output_names.join(", ")));
    s.push_str(&drift.line());
    s.push_str(&matrix("A", &sys.a, &sys.state_names, &sys.state_names));
    s.push_str(&matrix("B", &sys.b, &sys.state_names, &sys.input_names));
    s.push_str(&matrix("C", &sys.c, &sys.output_names, &sys.state_names));
    s.push_str(&matrix("D", &sys.d, &sys.output_names, &sys.input_names));
    s
}

/// `flexrobot linearize --help` examples.
pub const EXAMPLES: &str = "\
Examples:
  flexrobot linearize robots/paper_rig_roll0.urdf --outputs q:motor,qd:motor,theta_e:beam,sg_w1,sg_w2
  flexrobot linearize robots/elbow_roll_arm.urdf --inputs tau:shoulder_pitch,a_base:z --json
  flexrobot linearize robots/rotating_beam.urdf --prescribe hub_joint --at spin.json --dt 0.01
  flexrobot linearize robots/ur5.urdf --q 0,-1,1,0,1,0 --qd 0.5,0,0,0,0,0 --tau 0,20,5,0,0,0 --json
  flexrobot linearize robots/paper_rig_roll0.urdf --from-equilibrium   # about the beam's static sag
where spin.json is {\"qd\": {\"hub_joint\": 4.0}}.";
