//! A one-link chain equals flexlink's single-link model to 1e-12, bending and twisting.
//!
//! Reference: flexlink's [`HubLink`], the Lagrangian of docs/model.md §4, built from the same data as the
//! shipped rig files: hub inertia = the hub link's I_zz plus the reflected rotor inertia N²J_r, hub offset =
//! the clamp joint's x, roll ζ_L = the clamp's roll, the same beam, damping and gravity. The chain computes
//! the same equations by a completely different route (recursive Newton-Euler with the beam's momentum).

use chain::{ChainModel, ChainWorkspace, bias_forces, from_file, inverse_dynamics, mass_matrix};
use flexlink::{FlexibleLink, HubInput, HubLink, HubParams, HubWorkspace, ModalDamping};
use testkit::SplitMix;

fn rig(file: &str) -> (ChainModel, HubLink) {
    let path = testkit::robots::robot_path(file);
    let robot = from_file(&path).unwrap();
    let model = ChainModel::new(&robot, [0.0, 0.0, -9.81]).unwrap();
    let hub = robot.link("hub").unwrap();
    let motor = robot.joint("motor").unwrap();
    let clamp = robot.joint("clamp").unwrap();
    let beam = robot.link("beam").unwrap().beam().cloned().unwrap();
    let reflected = match motor.actuator {
        Some(chain::Actuator::DcMotor {
            rotor_inertia,
            gear_ratio,
            ..
        }) => gear_ratio * gear_ratio * rotor_inertia,
        _ => 0.0,
    };
    let params = beam
        .link_params()
        .with_hub_offset(clamp.origin.xyz[0])
        .with_damping(
            ModalDamping::PerMode(beam.damping_w.clone()),
            ModalDamping::PerMode(beam.damping_v.clone()),
        );
    let link = FlexibleLink::new(params).unwrap();
    let hub_params = HubParams {
        inertia: hub.inertial.unwrap().inertia[5] + reflected,
        viscous_friction: motor.viscous_friction,
        roll: clamp.origin.rpy[0],
        ..HubParams::default()
    };
    (model, HubLink::new(link, hub_params).unwrap())
}

/// The worst relative difference between the chain and the hub link, over 20 random states (the hub angle
/// O(1) rad, modal coordinates O(`eps`), rates ten times, accelerations O(1)): of inverse dynamics, of M and
/// of h, each over its own scale.
fn worst_difference(model: &ChainModel, hub: &HubLink, rng: &mut SplitMix, eps: f64) -> f64 {
    let n = model.nq();
    assert_eq!(n, hub.nq());
    let mut cw = ChainWorkspace::<f64>::new(model);
    let mut hw = HubWorkspace::<f64>::new(hub);
    let mut worst: f64 = 0.0;
    for _ in 0..20 {
        let q: Vec<f64> = (0..n)
            .map(|i| rng.symmetric(if i == 0 { 3.0 } else { eps }))
            .collect();
        let qd: Vec<f64> = (0..n)
            .map(|i| rng.symmetric(if i == 0 { 2.0 } else { 10.0 * eps }))
            .collect();
        let qdd: Vec<f64> = (0..n).map(|_| rng.symmetric(3.0)).collect();
        let tc = inverse_dynamics(model, &mut cw, &q, &qd, &qdd).clone();
        let th = flexlink::inverse_dynamics(hub, &mut hw, &q, &qd, &qdd, &HubInput::zero()).clone();
        worst = worst.max((&tc - &th).amax() / th.amax().max(1.0));
        let mc = mass_matrix(model, &mut cw, &q).clone();
        let mh = flexlink::mass_matrix(hub, &mut hw, &q).clone();
        worst = worst.max((&mc - &mh).amax() / mh.amax());
        let hc = bias_forces(model, &mut cw, &q, &qd).clone();
        let hh = flexlink::bias_forces(hub, &mut hw, &q, &qd, &HubInput::zero()).clone();
        worst = worst.max((&hc - &hh).amax() / hh.amax().max(1.0));
    }
    worst
}

#[test]
fn one_link_chain_equals_the_hub_link_model() {
    for file in ["paper_rig_roll0.urdf", "paper_rig_roll15.urdf"] {
        let (model, hub) = rig(file);
        assert_eq!(
            model.coordinate_names(),
            ["motor", "beam.w1", "beam.w2", "beam.v1", "beam.v2"]
        );
        let mut rng = SplitMix(0x9e37_79b9_7f4a_7c15);
        let worst = worst_difference(&model, &hub, &mut rng, 0.02);
        eprintln!("{file}: worst relative difference {worst:e}");
        assert!(worst < 1e-12, "{file}: worst relative difference {worst:e}");
    }
}

/// The rig with a rigid payload fixed at the beam's tip (a locked child).
fn rig_with_payload(roll: f64, mass: f64, jp: f64, jx: f64) -> String {
    format!(
        r#"<robot name="rig_payload" xmlns:flex="urn:flexrobot:urdf:1">
  <link name="base"/>
  <link name="hub"><inertial><mass value="0.8"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.04"/></inertial></link>
  <link name="beam">
    <flex:beam length="1.2" modes="3" basis="clamped-free">
      <flex:material youngs_modulus="70e9" density="2700"/>
      <flex:rectangle along_y="0.002" along_z="0.040"/>
    </flex:beam>
  </link>
  <link name="payload"><inertial><mass value="{mass}"/><inertia ixx="{jx}" ixy="0" ixz="0" iyy="{jp}" iyz="0" izz="{jp}"/></inertial></link>
  <joint name="motor" type="continuous"><parent link="base"/><child link="hub"/><axis xyz="0 0 1"/></joint>
  <joint name="clamp" type="fixed"><parent link="hub"/><child link="beam"/><origin xyz="0.05 0 0" rpy="{roll} 0 0"/></joint>
  <joint name="tip" type="fixed"><parent link="beam"/><child link="payload"/><origin xyz="1.2 0 0"/></joint>
</robot>"#
    )
}

#[test]
fn locked_rigid_child_equals_the_link_with_that_payload() {
    // Reference: flexlink's HubLink with an axisymmetric tip payload (m_p, J_p, J_x) — the second-order
    // Lagrangian T₂ of docs/model.md §4 with the payload terms of flexlink's base_motion docs. The chain
    // moves the locked child with the exact mount map (its kinetic energy is not truncated), so the two
    // agree to the order of T₂: the hub row (∂T/∂θ̇ exact to ε²) to O(ε³), the modal rows (∂T/∂q exact to
    // ε¹) to O(ε²) — the orders of docs/model.md §8.13 for a locked point-mass child. Halving the
    // deflection ε must divide the hub-row difference by ≈ 8 and the modal-row difference by ≈ 4.
    let (mass, jp, jx, roll) = (0.3, 2e-3, 1e-3, 0.3);
    let robot = chain::from_str(&rig_with_payload(roll, mass, jp, jx)).unwrap();
    let model = ChainModel::new(&robot, [0.0, 0.0, -9.81]).unwrap();
    let link = FlexibleLink::new(
        flexlink::LinkParams::paper_rig()
            .with_modes(3, 3)
            .with_hub_offset(0.05)
            .with_axisymmetric_payload(mass, jp, jx),
    )
    .unwrap();
    let hub = HubLink::new(
        link,
        HubParams {
            inertia: 0.04,
            roll,
            ..HubParams::default()
        },
    )
    .unwrap();
    let mut cw = ChainWorkspace::<f64>::new(&model);
    let mut hw = HubWorkspace::<f64>::new(&hub);
    let mut diff = |eps: f64| {
        let mut rng = SplitMix(12345);
        let (mut hub_row, mut modal_rows): (f64, f64) = (0.0, 0.0);
        for _ in 0..10 {
            let q: Vec<f64> = (0..7)
                .map(|i| rng.symmetric(if i == 0 { 3.0 } else { eps }))
                .collect();
            let qd: Vec<f64> = (0..7)
                .map(|i| rng.symmetric(if i == 0 { 2.0 } else { 10.0 * eps }))
                .collect();
            let qdd: Vec<f64> = (0..7)
                .map(|i| rng.symmetric(if i == 0 { 3.0 } else { 100.0 * eps }))
                .collect();
            let tc = inverse_dynamics(&model, &mut cw, &q, &qd, &qdd).clone();
            let th =
                flexlink::inverse_dynamics(&hub, &mut hw, &q, &qd, &qdd, &HubInput::zero()).clone();
            let d = &tc - &th;
            hub_row = hub_row.max(d[0].abs());
            modal_rows = modal_rows.max(d.rows(1, 6).amax());
        }
        (hub_row, modal_rows)
    };
    let (d1, d2, d3) = (diff(4e-3), diff(2e-3), diff(1e-3));
    eprintln!(
        "locked payload: hub row {:e}, {:e}, {:e}; modal rows {:e}, {:e}, {:e} (ε = 4, 2, 1 mm)",
        d1.0, d2.0, d3.0, d1.1, d2.1, d3.1
    );
    for (a, b) in [(d1, d2), (d2, d3)] {
        let (hub_ratio, modal_ratio) = (a.0 / b.0, a.1 / b.1);
        assert!(
            (6.5..9.5).contains(&hub_ratio),
            "hub row does not converge like ε³: ratio {hub_ratio}"
        );
        assert!(
            (3.3..4.7).contains(&modal_ratio),
            "modal rows do not converge like ε²: ratio {modal_ratio}"
        );
    }
}

/// A hub turning about z, and a 0.9 m aluminium strip clamped to it at 5 cm with roll `roll`, bending with
/// 3 shapes per plane and twisting with 2.
fn twisting_rig(roll: f64) -> String {
    format!(
        r#"<robot name="twist_rig" xmlns:flex="urn:flexrobot:urdf:1">
  <link name="base"/>
  <link name="hub"><inertial><mass value="0.8"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.04"/></inertial></link>
  <link name="beam">
    <flex:beam length="0.9" modes="3" modes_t="2" basis="clamped-free">
      <flex:material youngs_modulus="70e9" density="2700" shear_modulus="26e9"/>
      <flex:rectangle along_y="0.004" along_z="0.030"/>
      <flex:damping w="0.01" v="0.02" t="0.03"/>
    </flex:beam>
  </link>
  <joint name="motor" type="continuous"><parent link="base"/><child link="hub"/><axis xyz="0 0 1"/></joint>
  <joint name="clamp" type="fixed"><parent link="hub"/><child link="beam"/><origin xyz="0.05 0 0" rpy="{roll} 0 0"/></joint>
</robot>"#
    )
}

#[test]
fn one_twisting_link_in_a_chain_equals_flexlinks_twisting_hub_link() {
    // Reference: flexlink's HubLink with the same twisting link (the Lagrangian of docs/model.md §4 with
    // the sections' canonical form of §9.5, checked there against a finite-element beam), hub inertia the
    // hub link's I_zz, offset and roll from the clamp. The chain computes the same equations by recursive
    // Newton-Euler with the beam's momentum and the sections' I_pol, h_pol (§9.6): equal to round-off.
    for roll in [0.0, 0.3] {
        let robot = chain::from_str(&twisting_rig(roll)).unwrap();
        let model = ChainModel::new(&robot, [0.0, 0.0, -9.81]).unwrap();
        let beam = robot.link("beam").unwrap().beam().unwrap();
        let link = FlexibleLink::new(beam.link_params().with_hub_offset(0.05)).unwrap();
        let hub_params = HubParams {
            inertia: 0.04,
            roll,
            ..HubParams::default()
        };
        let hub = HubLink::new(link, hub_params).unwrap();
        let worst = worst_difference(&model, &hub, &mut SplitMix(0x5eed_0f7a), 0.02);
        eprintln!("twisting, roll {roll}: worst relative difference {worst:e}");
        assert!(worst < 1e-12, "roll {roll}: {worst:e}");
    }
}
