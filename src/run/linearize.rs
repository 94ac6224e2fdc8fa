//! The default inputs and outputs of a linearization (`flexrobot linearize` without `--inputs` or
//! `--outputs`).

use chain::{ChainModel, Input, JointDrive, Linearization, Output};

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
