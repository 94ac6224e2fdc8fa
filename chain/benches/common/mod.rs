//! What the linearization benchmarks share: the linearization with every joint's torque as an input, and
//! the general operating point they linearize about.

use chain::{ChainModel, Input, Linearization, OperatingPoint};

/// A general non-equilibrium state: joint angles 0.3 rad and up, modal coordinates a thousandth of that
/// (m or rad), rates of both signs.
pub fn state(model: &ChainModel) -> OperatingPoint {
    let mut op = OperatingPoint::rest(model);
    for i in 0..model.nq() {
        let modal = model.coordinate_names()[i].contains('.');
        op.q[i] = (0.3 + 0.01 * i as f64) * if modal { 1e-3 } else { 1.0 };
        op.qd[i] = 0.2 - 0.03 * i as f64;
    }
    op
}

/// The linearization of `model` with one joint-torque input per moving joint.
pub fn torque_linearization(model: &ChainModel) -> Linearization<'_> {
    let mut lin = Linearization::new(model);
    let inputs: Vec<Input> = lin
        .joint_names()
        .iter()
        .map(|j| Input::JointTorque(j.to_string()))
        .collect();
    lin.inputs(&inputs).expect("inputs");
    lin
}
