//! The end point in world axes (`chain::EndPoint`, docs/model.md "The end point and its orientation
//! error"): the rigid limit, a cantilever's closed form at a rotated hub, a pure twist, a frame at the
//! tip station against the tip, named frames and their load errors, and the linearization's derivative
//! of the end point against central differences. Each test names its reference.

use chain::{
    ChainModel, EndPoint, EndPointError, EndPointProbe, EquilibriumOptions, Input, Linearization,
    LoadError, OperatingPoint, Output, from_str, rotation_vector, static_equilibrium,
};
use nalgebra::{Matrix3, Rotation3, Vector3};

fn text(file: &str) -> String {
    testkit::robots::robot_text(file)
}

fn model(text: &str, gravity: [f64; 3]) -> ChainModel {
    ChainModel::new(&from_str(text).unwrap(), gravity).unwrap()
}

fn probe(m: &ChainModel, spec: &str) -> EndPointProbe {
    let frame = EndPoint::parse(spec).unwrap().resolve(m).unwrap();
    EndPointProbe::new(m, frame)
}

fn joint_coordinates(m: &ChainModel) -> Vec<usize> {
    m.moving_joints().iter().map(|j| j.coordinate()).collect()
}

/// Rigid limit: with every modal coordinate zero the pose is the rigid pose computed the same way, so
/// the deviation and the orientation error are exactly zero (R R_rigidᵀ with R = R_rigid is exactly
/// symmetric: its entries are the same products summed in the same order), at any joint angles.
#[test]
fn rigid_limit_gives_exactly_zero_deviation_and_orientation_error() {
    for file in [
        "paper_rig_roll15.urdf",
        "two_link_arm.urdf",
        "elbow_roll_arm.urdf",
        "elbow_roll_arm_twist.urdf",
        "rotating_beam.urdf",
    ] {
        let m = model(&text(file), [0.0; 3]);
        let mut q = vec![0.0; m.nq()];
        for (k, c) in joint_coordinates(&m).into_iter().enumerate() {
            q[c] = 0.3 + 0.7 * k as f64;
        }
        let mut p = EndPointProbe::new(&m, EndPoint::Last.resolve(&m).unwrap());
        let s = p.sample(&m, &q);
        assert_eq!(s.deviation, Vector3::zeros(), "{file}");
        assert_eq!(s.rotation_error, Vector3::zeros(), "{file}");
        assert!(s.position.norm() > 0.1, "{file}: {}", s.position);
    }
}

/// A cantilever under a static tip load P (Euler-Bernoulli): tip deflection δ = PL³/3EI and tip slope
/// ψ = PL²/2EI, plus q L⁴/8EI and q L³/6EI for the beam's own weight q per length. The rig's beam with
/// tip corrections (which make a static tip load exact, docs/model.md §3.8), a 1 kg point payload at
/// its tip, density 1 kg/m³ (q = ρAg), gravity −z, the hub held at θ = 0.7 rad: the deviation is
/// −δ e_z in world axes, the orientation error ψ about R_z(θ) e_y, and the horizontal deviation is the
/// foreshortening, of order δ²/L.
#[test]
fn cantilever_tip_load_in_world_axes_at_a_rotated_hub() {
    const L: f64 = 1.2;
    const EI: f64 = 70e9 * 0.002 * 0.04 * 0.04 * 0.04 / 12.0; // v plane, along z
    const RHO_A: f64 = 1.0 * 0.04 * 0.002;
    const G: f64 = 9.81;
    // The beam alone: the shipped <inertial> (the 2700 kg/m³ strip's rigid limit) is dropped with the
    // density changed (docs/urdf-extension.md, "The standard <inertial> of a flexible link").
    let shipped = text("paper_rig_roll0.urdf");
    let (head, rest) = shipped.split_once("<link name=\"beam\">").unwrap();
    let (_, tail) = rest.split_once("</inertial>").unwrap();
    let t = format!("{head}<link name=\"beam\">{tail}")
        .replace("corrections=\"none\"", "corrections=\"tip\"")
        .replace("density=\"2700\"", "density=\"1\"")
        .replace(
            "</robot>",
            r#"<joint name="tip" type="fixed"><parent link="beam"/><child link="payload"/>
               <origin xyz="1.2 0 0"/></joint>
               <link name="payload"><inertial><mass value="1"/>
               <inertia ixx="1e-12" ixy="0" ixz="0" iyy="1e-12" iyz="0" izz="1e-12"/></inertial></link>
               </robot>"#,
        );
    let m = model(&t, [0.0, 0.0, -G]);
    let theta = 0.7;
    let mut q = vec![0.0; m.nq()];
    q[joint_coordinates(&m)[0]] = theta;
    let eq = static_equilibrium(&m, &q, &EquilibriumOptions::default()).unwrap();
    let (p, w) = (G, RHO_A * G);
    let delta = p * L.powi(3) / (3.0 * EI) + w * L.powi(4) / (8.0 * EI);
    let psi = p * L * L / (2.0 * EI) + w * L.powi(3) / (6.0 * EI);
    let s = probe(&m, "tip:beam").sample(&m, &eq.q);
    // Measured to 2e-15 relative: the static shapes span both loads here; 1e-12 leaves round-off room.
    assert!(
        (s.deviation[2] + delta).abs() < 1e-12 * delta,
        "{} vs {}",
        s.deviation[2],
        -delta
    );
    assert!(
        s.deviation.xy().norm() < delta * delta / L,
        "{}",
        s.deviation
    );
    let axis = Vector3::new(-theta.sin(), theta.cos(), 0.0);
    assert!(
        (s.rotation_error - axis * psi).norm() < 1e-12 * psi,
        "{} vs {}",
        s.rotation_error,
        axis * psi
    );
    // The default end point of this robot is its last link, the rigid payload, at the same tip.
    let last = EndPointProbe::new(&m, EndPoint::Last.resolve(&m).unwrap()).sample(&m, &eq.q);
    assert!((last.position - s.position).norm() < 1e-15);
}

/// A pure twist θ_t(L) = χ(L)ᵀr turns the tip section about the undeformed beam axis (docs/model.md
/// §9.6: R_ψ = R_x(θ_t) with no bending), so the orientation error is θ_t times the beam's axis in world
/// axes and the tip does not move.
#[test]
fn pure_twist_is_a_rotation_about_the_beam_axis() {
    let m = model(&text("elbow_roll_arm_twist.urdf"), [0.0; 3]);
    let (body, f) = m
        .flexible_bodies()
        .find(|(b, _)| b.name == "forearm")
        .unwrap();
    let mut q = vec![0.0; m.nq()];
    for (k, c) in joint_coordinates(&m).into_iter().enumerate() {
        q[c] = 0.2 + 0.3 * k as f64;
    }
    let r = body.modal_offset + f.modes_w() + f.modes_v();
    q[r] = 0.05;
    let o = body.modal_offset;
    let theta_t = flexlink::tip_twist(f, &q[o..o + f.modal_coordinates()]);
    assert!(theta_t.abs() > 1e-3);
    let mut pr = probe(&m, "tip:forearm");
    let s = pr.sample(&m, &q);
    // The beam axis in world axes: the link frame's x at the rigid pose (every modal coordinate zero
    // leaves the link frame where it is, the twist being the forearm's own).
    let mut ws = chain::ChainWorkspace::new(&m);
    chain::position_kinematics(&m, &mut ws, &q);
    let bi = m.bodies().iter().position(|b| b.name == "forearm").unwrap();
    let axis = ws.bodies[bi].rotation_world.column(0).into_owned();
    assert!(
        (s.rotation_error - axis * theta_t).norm() < 1e-15,
        "{} vs {}",
        s.rotation_error,
        axis * theta_t
    );
    assert!(s.deviation.norm() < 1e-16, "{}", s.deviation);
}

/// rotation_vector inverts the exponential map at small, moderate and near-π angles (Rodrigues).
#[test]
fn rotation_vector_inverts_rodrigues() {
    for phi in [
        Vector3::new(1e-9, -2e-9, 3e-9),
        Vector3::new(1e-3, 2e-4, -5e-4),
        Vector3::new(0.3, -1.1, 0.5),
        Vector3::new(0.0, 0.0, 3.1),
        Vector3::new(1.0, 2.0, -2.0).normalize() * (std::f64::consts::PI - 1e-7),
    ] {
        let r: Matrix3<f64> = Rotation3::new(phi).into_inner();
        let back = rotation_vector(&r);
        assert!(
            (back - phi).norm() < 1e-9 * phi.norm().max(1e-9) + 1e-15,
            "{phi} -> {back}"
        );
    }
}

/// The rig with three named frames: at the tip station (the same section as tip:beam, so the same pose
/// to the bit), at mid-span offset by 20 mm along the section's z and rolled, and on the rigid hub.
fn rig_with_frames() -> String {
    text("paper_rig_roll15.urdf")
        .replace(
            "<flex:strain_gauge name=\"sg_w1\"",
            r#"<flex:frame name="end" station="1.2"/>
               <flex:frame name="mid" station="0.6" xyz="0 0 0.02" rpy="0.1 0 0"/>
               <flex:strain_gauge name="sg_w1""#,
        )
        .replace(
            "<link name=\"hub\">",
            r#"<link name="hub"><flex:frame name="marker" xyz="0.01 0.02 0.03" rpy="0 0 0.5"/>"#,
        )
}

#[test]
fn frame_at_station_l_is_the_tip_and_frames_ride_on_their_section() {
    let m = model(&rig_with_frames(), [0.0; 3]);
    let mut q: Vec<f64> = (0..m.nq()).map(|c| 1e-3 * (c as f64 + 1.0)).collect();
    q[joint_coordinates(&m)[0]] = 0.9;
    let a = probe(&m, "end").sample(&m, &q);
    let b = probe(&m, "tip:beam").sample(&m, &q);
    let c = probe(&m, "beam@1.2").sample(&m, &q);
    let d = probe(&m, "beam").sample(&m, &q);
    assert_eq!(a, b);
    assert_eq!(b, c);
    assert_eq!(b, d);
    // Mid-span frame: the section at 0.6 (beam@0.6) plus its offset turned by the section's rotation.
    let mut ws = chain::ChainWorkspace::new(&m);
    chain::position_kinematics(&m, &mut ws, &q);
    let frame = |spec: &str| EndPoint::parse(spec).unwrap().resolve(&m).unwrap();
    let (p_mid, r_mid) = chain::end_point_pose(&ws, &frame("mid"), &q);
    let (p_sec, r_sec) = chain::end_point_pose(&ws, &frame("beam@0.6"), &q);
    let roll: Matrix3<f64> = Rotation3::from_euler_angles(0.1, 0.0, 0.0).into_inner();
    assert!((p_mid - (p_sec + r_sec * Vector3::new(0.0, 0.0, 0.02))).norm() < 1e-15);
    assert!((r_mid - r_sec * roll).norm() < 1e-15);
    // The hub marker is fixed in the hub's frame.
    let hub = m.bodies().iter().position(|b| b.name == "hub").unwrap();
    let (p_m, r_m) = chain::end_point_pose(&ws, &frame("marker"), &q);
    let st = &ws.bodies[hub];
    let yaw: Matrix3<f64> = Rotation3::from_euler_angles(0.0, 0.0, 0.5).into_inner();
    assert!(
        (p_m - (st.position_world + st.rotation_world * Vector3::new(0.01, 0.02, 0.03))).norm()
            < 1e-15
    );
    assert!((r_m - st.rotation_world * yaw).norm() < 1e-15);
    // A frame on a rigid link does not deviate from its rigid pose.
    let s = probe(&m, "marker").sample(&m, &q);
    assert_eq!(s.deviation, Vector3::zeros());
}

#[test]
fn bad_end_points_are_typed_errors_with_suggestions() {
    let m = model(&rig_with_frames(), [0.0; 3]);
    let resolve = |spec: &str| EndPoint::parse(spec).and_then(|p| p.resolve(&m).map(|_| ()));
    match resolve("tip:bem") {
        Err(EndPointError::UnknownName {
            name, suggestion, ..
        }) => {
            assert_eq!(name, "bem");
            assert_eq!(suggestion.0.as_deref(), Some("beam"));
        }
        other => panic!("{other:?}"),
    }
    match resolve("markr") {
        Err(e @ EndPointError::UnknownName { .. }) => {
            assert!(e.to_string().contains("did you mean `marker`"), "{e}")
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        resolve("tip:hub"),
        Err(EndPointError::RigidLink { link, .. }) if link == "hub"
    ));
    assert!(matches!(
        resolve("beam@1.3"),
        Err(EndPointError::StationOffBeam { station, length, .. }) if station == 1.3 && length == 1.2
    ));
    for bad in ["", "tip:", "top:beam", "beam@x", "beam@inf", "@0.3"] {
        assert!(
            matches!(resolve(bad), Err(EndPointError::Syntax { .. })),
            "{bad}: {:?}",
            resolve(bad)
        );
    }
}

fn frame_error(frame: &str, link: &str) -> LoadError {
    let t = text("paper_rig_roll15.urdf").replace(
        &format!("<link name=\"{link}\">"),
        &format!("<link name=\"{link}\">{frame}"),
    );
    from_str(&t).unwrap_err()
}

/// `<flex:frame>` errors name the element, the attribute and the line.
#[test]
fn frame_elements_are_checked() {
    let e = frame_error(r#"<flex:frame name="f" station="1.5"/>"#, "beam");
    assert!(
        matches!(&e, LoadError::NonPhysical { element, attribute, .. }
            if element == "flex:frame" && attribute == "station"),
        "{e}"
    );
    assert!(e.to_string().contains("line"), "{e}");
    let e = frame_error(r#"<flex:frame name="f" station="0.01"/>"#, "hub");
    assert!(
        matches!(&e, LoadError::NonPhysical { attribute, reason, .. }
            if attribute == "station" && reason.contains("flexible link")),
        "{e}"
    );
    let e = frame_error(r#"<flex:frame name="f" xyz="1 2"/>"#, "hub");
    assert!(
        matches!(&e, LoadError::InvalidValue { attribute, .. } if attribute == "xyz"),
        "{e}"
    );
    let e = frame_error(r#"<flex:frame name="f" rpy="0 nan 0"/>"#, "hub");
    assert!(
        matches!(&e, LoadError::NonPhysical { attribute, .. } | LoadError::InvalidValue { attribute, .. }
            if attribute == "rpy"),
        "{e}"
    );
    let e = frame_error(r#"<flex:frame name="f" size="1"/>"#, "hub");
    assert!(matches!(&e, LoadError::UnknownAttribute { .. }), "{e}");
    let e = frame_error(r#"<flex:frame xyz="0 0 0"/>"#, "hub");
    assert!(
        matches!(&e, LoadError::MissingAttribute { attribute, .. } if attribute == "name"),
        "{e}"
    );
    for dup in [
        r#"<flex:frame name="f"/><flex:frame name="f"/>"#,
        r#"<flex:frame name="beam"/>"#,
    ] {
        let e = frame_error(dup, "hub");
        assert!(matches!(&e, LoadError::Duplicate { .. }), "{e}");
    }
}

/// The linearization's ee_x, ee_y, ee_z rows of C (one Jet pass through end_point_pose) equal central
/// differences of the f64 end point (position_kinematics + end_point_pose, through EndPointProbe) to
/// the differences' truncation, at a deformed, twisted operating point, for a beam station.
#[test]
fn linearized_end_point_equals_central_differences() {
    let m = model(&text("elbow_roll_arm_twist.urdf"), [0.0; 3]);
    let nq = m.nq();
    let mut op = OperatingPoint::rest(&m);
    for c in 0..nq {
        op.q[c] = 2e-3 * (1.0 + c as f64) * if c % 2 == 0 { 1.0 } else { -1.0 };
    }
    for (k, c) in joint_coordinates(&m).into_iter().enumerate() {
        op.q[c] = 0.3 + 0.4 * k as f64;
    }
    for spec in ["forearm@0.3", "tip:upper_arm"] {
        let mut lin = Linearization::new(&m);
        lin.end_point(EndPoint::parse(spec).unwrap()).unwrap();
        let first = lin.joint_names()[0].to_string();
        lin.inputs(&[Input::JointTorque(first)]).unwrap();
        lin.outputs(&[
            Output::parse("ee_x").unwrap(),
            Output::parse("ee_y").unwrap(),
            Output::parse("ee_z").unwrap(),
        ])
        .unwrap();
        let sys = lin.linearize(&op).unwrap();
        assert_eq!(sys.nx(), 2 * nq, "{:?}", sys.state_names);
        let mut pr = probe(&m, spec);
        let y0 = pr.sample(&m, &op.q).position;
        for i in 0..3 {
            assert!((sys.output0[i] - y0[i]).abs() < 1e-15, "{spec}");
        }
        let h = 1e-6;
        for c in 0..nq {
            let (mut qp, mut qm) = (op.q.clone(), op.q.clone());
            qp[c] += h;
            qm[c] -= h;
            let fd = (pr.sample(&m, &qp).position - pr.sample(&m, &qm).position) / (2.0 * h);
            for i in 0..3 {
                // Central differences: O(h²) truncation and 1e-16/h round-off on O(1) positions.
                assert!(
                    (sys.c[(i, c)] - fd[i]).abs() < 1e-8,
                    "{spec} ee_{i} / {}: {} vs {}",
                    m.coordinate_names()[c],
                    sys.c[(i, c)],
                    fd[i]
                );
            }
        }
    }
}
