//! The default inputs and outputs of a linearization (`flexrobot linearize` without `--inputs` or
//! `--outputs`).

use chain::{ChainModel, Input, JointDrive, Linearization, LinearizeError, OperatingPoint, Output};

/// The default inputs: each joint's motor voltage (`u:JOINT`) if it has a DC motor, else its torque
/// (`tau:JOINT`); the joints in `prescribed` have none. A voltage input puts the joint's voltage drive on
/// `lin` (as the input itself would).
pub fn default_inputs(lin: &mut Linearization<'_>, prescribed: &[String]) -> Vec<Input> {
    let joints: Vec<String> = lin.joint_names().iter().map(|s| s.to_string()).collect();
    let mut v = Vec::new();
    for j in &joints {
        if prescribed.contains(j) {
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
}

/// The default outputs: every joint angle (of `lin`'s joints) and every flexible link's tip deflections.
pub fn default_outputs(model: &ChainModel, lin: &Linearization<'_>) -> Vec<Output> {
    let mut v: Vec<Output> = lin
        .joint_names()
        .iter()
        .map(|j| Output::JointAngle(j.to_string()))
        .collect();
    for b in model.bodies() {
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
}

/// Drives and inputs of a linearization as the command line sets them up: each joint in `prescribed` is
/// prescribed; the inputs are `names` parsed (`tau:JOINT`, `u:JOINT`, `a_base:x`, …) or, when `names` is
/// empty, [`default_inputs`]; a voltage input puts the joint's voltage drive on, and a prescribed
/// acceleration input its prescribed drive. Returns the inputs, which are set on `lin`.
pub fn set_up_inputs(
    lin: &mut Linearization<'_>,
    prescribed: &[String],
    names: &[String],
) -> Result<Vec<Input>, LinearizeError> {
    for j in prescribed {
        lin.drive(j, JointDrive::Prescribed)?;
    }
    let inputs: Vec<Input> = if names.is_empty() {
        default_inputs(lin, prescribed)
    } else {
        names
            .iter()
            .map(|n| Input::parse(n))
            .collect::<Result<_, _>>()?
    };
    for i in &inputs {
        match i {
            Input::Voltage(j) => {
                lin.drive(j, JointDrive::Voltage)?;
            }
            Input::PrescribedAcceleration(j) => {
                lin.drive(j, JointDrive::Prescribed)?;
            }
            _ => {}
        }
    }
    lin.inputs(&inputs)?;
    Ok(inputs)
}

/// The outputs of a linearization: `names` parsed, or [`default_outputs`] when `names` is empty; set on
/// `lin` (after its end point, which the `ee_*` outputs need).
pub fn set_up_outputs(
    model: &ChainModel,
    lin: &mut Linearization<'_>,
    names: &[String],
) -> Result<(), LinearizeError> {
    let outputs: Vec<Output> = if names.is_empty() {
        default_outputs(model, lin)
    } else {
        names
            .iter()
            .map(|n| Output::parse(n))
            .collect::<Result<_, _>>()?
    };
    lin.outputs(&outputs)?;
    Ok(())
}

/// The operating point `op` with the generalised forces `tau` (one per coordinate) as the joints' torque
/// inputs. A modal coordinate has no input, so its entry must be 0: otherwise the error is its name.
pub fn with_joint_torques(
    model: &ChainModel,
    mut op: OperatingPoint,
    tau: &[f64],
) -> Result<OperatingPoint, String> {
    let names = model.coordinate_names();
    for (c, t) in tau.iter().enumerate() {
        match model.bodies().iter().find(|b| b.coordinate == Some(c)) {
            Some(b) => op = op.with_input(Input::JointTorque(b.joint.clone()), *t),
            None if *t != 0.0 => return Err(names[c].to_string()),
            None => {}
        }
    }
    Ok(op)
}

/// Name lists as the command line takes them: each entry may hold several comma-separated names; blanks
/// around them and empty names are dropped (`--inputs tau:a,tau:b --inputs u:c`).
pub fn split_names<S: AsRef<str>>(lists: &[S]) -> Vec<String> {
    lists
        .iter()
        .flat_map(|s| s.as_ref().split(','))
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(String::from)
        .collect()
}
