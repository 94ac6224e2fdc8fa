//! `flexrobot linearize`: A, B, C, D (and Φ, Γ with --dt) about an operating point, with names.

use super::{linearize_failure, rows};
use crate::{Failure, OnOff, bad, emit, failed, load, values};
use chain::{ChainModel, Input, JointDrive, LinearSystem, Linearization, OperatingPoint, Output};
use std::path::{Path, PathBuf};

/// The `linearize` command's arguments.
pub struct Args {
    /// The robot file.
    pub robot: PathBuf,
    /// STATE.json.
    pub at: Option<PathBuf>,
    /// --q value lists.
    pub q: Vec<String>,
    /// --qd value lists.
    pub qd: Vec<String>,
    /// --tau value lists.
    pub tau: Vec<String>,
    /// Input names, comma-separated, repeatable.
    pub inputs: Vec<String>,
    /// Output names.
    pub outputs: Vec<String>,
    /// Joints with prescribed motion.
    pub prescribe: Vec<String>,
    /// ZOH sample time (s).
    pub dt: Option<f64>,
    /// Gravity.
    pub gravity: OnOff,
    /// JSON output.
    pub json: bool,
}

fn split(lists: &[String]) -> Vec<String> {
    lists
        .iter()
        .flat_map(|s| s.split(','))
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(String::from)
        .collect()
}

/// Reads STATE.json: `{"q": {COORD: value}, "qd": {COORD: value}, "inputs": {INPUT: value},
/// "currents": {JOINT: amperes}}`, every member optional.
fn operating_point(path: &Path, model: &ChainModel) -> Result<OperatingPoint, Failure> {
    let text =
        std::fs::read_to_string(path).map_err(|e| bad(format!("{}: {e}", path.display())))?;
    let v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| bad(format!("{}: not JSON: {e}", path.display())))?;
    let obj = v
        .as_object()
        .ok_or_else(|| bad(format!("{}: expected a JSON object", path.display())))?;
    for k in obj.keys() {
        if !["q", "qd", "inputs", "currents"].contains(&k.as_str()) {
            return Err(bad(format!(
                "{}: unknown member `{k}` (expected q, qd, inputs, currents)",
                path.display()
            )));
        }
    }
    let members = |key: &str| -> Result<Vec<(String, f64)>, Failure> {
        let Some(m) = obj.get(key) else {
            return Ok(Vec::new());
        };
        let m = m.as_object().ok_or_else(|| {
            bad(format!(
                "{}: `{key}` must map names to numbers",
                path.display()
            ))
        })?;
        m.iter()
            .map(|(n, x)| {
                x.as_f64()
                    .filter(|x| x.is_finite())
                    .map(|x| (n.clone(), x))
                    .ok_or_else(|| {
                        bad(format!(
                            "{}: `{key}.{n}` is not a finite number",
                            path.display()
                        ))
                    })
            })
            .collect()
    };
    let mut op = OperatingPoint::rest(model);
    let at = |n: &str| OperatingPoint::coordinate(model, n).map_err(linearize_failure);
    for (n, x) in members("q")? {
        op.q[at(&n)?] = x;
    }
    for (n, x) in members("qd")? {
        op.qd[at(&n)?] = x;
    }
    for (n, x) in members("inputs")? {
        op = op.with_input(Input::parse(&n).map_err(linearize_failure)?, x);
    }
    op.currents = members("currents")?;
    Ok(op)
}

/// Runs the command.
pub fn run(a: &Args) -> Result<(), Failure> {
    let robot = load(&a.robot)?;
    let model = ChainModel::new(&robot, a.gravity.vector())
        .map_err(|e| bad(format!("{}: {e}", a.robot.display())))?;
    let mut lin = Linearization::new(&model);
    for j in &a.prescribe {
        lin.drive(j, JointDrive::Prescribed)
            .map_err(linearize_failure)?;
    }
    let joints: Vec<String> = lin.joint_names().iter().map(|s| s.to_string()).collect();
    // Inputs: given, or each joint's voltage (if it has a DC motor) or torque; prescribed joints none.
    let inputs: Vec<Input> = if a.inputs.is_empty() {
        let mut v = Vec::new();
        for j in &joints {
            if a.prescribe.contains(j) {
                continue;
            }
            let volt = lin.drive(j, JointDrive::Voltage).is_ok();
            v.push(if volt {
                Input::Voltage(j.clone())
            } else {
                Input::JointTorque(j.clone())
            });
        }
        v
    } else {
        split(&a.inputs)
            .iter()
            .map(|n| Input::parse(n))
            .collect::<Result<_, _>>()
            .map_err(linearize_failure)?
    };
    for i in &inputs {
        match i {
            Input::Voltage(j) => {
                lin.drive(j, JointDrive::Voltage)
                    .map_err(linearize_failure)?;
            }
            Input::PrescribedAcceleration(j) => {
                lin.drive(j, JointDrive::Prescribed)
                    .map_err(linearize_failure)?;
            }
            _ => {}
        }
    }
    lin.inputs(&inputs).map_err(linearize_failure)?;
    // Outputs: given, or every joint angle and every flexible link's tip deflections.
    let outputs: Vec<Output> = if a.outputs.is_empty() {
        let mut v: Vec<Output> = joints
            .iter()
            .map(|j| Output::JointAngle(j.clone()))
            .collect();
        for b in &model.bodies {
            if b.flexible.is_some() {
                for plane in [chain::flexlink::Plane::W, chain::flexlink::Plane::V] {
                    v.push(Output::TipDeflection {
                        link: b.name.clone(),
                        plane,
                    });
                }
            }
        }
        v
    } else {
        split(&a.outputs)
            .iter()
            .map(|n| Output::parse(n))
            .collect::<Result<_, _>>()
            .map_err(linearize_failure)?
    };
    lin.outputs(&outputs).map_err(linearize_failure)?;
    let mut op = match &a.at {
        Some(p) => operating_point(p, &model)?,
        None => OperatingPoint::rest(&model),
    };
    let names = &model.coordinate_names;
    if let Some(q) = values("q", &a.q, names)? {
        op.q = q;
    }
    if let Some(qd) = values("qd", &a.qd, names)? {
        op.qd = qd;
    }
    if let Some(tau) = values("tau", &a.tau, names)? {
        for (c, t) in tau.iter().enumerate() {
            match model.bodies.iter().find(|b| b.coordinate == Some(c)) {
                Some(b) => op = op.with_input(Input::JointTorque(b.joint.clone()), *t),
                None if *t != 0.0 => {
                    return Err(bad(format!(
                        "--tau: `{}` is a modal coordinate; its generalised force must be 0",
                        names[c]
                    )));
                }
                None => {}
            }
        }
    }
    let sys = lin.linearize(&op).map_err(linearize_failure)?;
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
        let s = serde_json::to_string_pretty(&v)
            .map_err(|e| failed(format!("cannot write JSON: {e}")))?;
        emit(&format!("{s}\n"));
    } else {
        let mut t = text(&sys);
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

fn text(sys: &LinearSystem) -> String {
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
    let drift = sys
        .state_derivative0
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    s.push_str(&format!(
        "max |f(x0, u0)| = {drift:.3e} (0 at an equilibrium)\n"
    ));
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
where spin.json is {\"qd\": {\"hub_joint\": 4.0}}.";
