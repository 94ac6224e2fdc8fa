//! The sections' frames of a beam bent in both planes with `curvature="nonlinear"` (docs/model.md §2.8):
//! a beam without twist modes has no twist strain, so its sections turn about the tangent by
//! γ(s) = −∫₀ˢ w''v' beyond the angles' frame R_z(α)R_y(β). Each test names its reference.

use chain::{
    ChainModel, ChainWorkspace, EndPoint, end_point_pose, forward_kinematics, from_str,
    position_kinematics,
};
use nalgebra::{Matrix3, Vector3};

/// A cantilever along x (L = 1 m, a 10 × 20 mm aluminium bar: EI_z ≠ EI_y) with 3 clamped-free shapes
/// per plane, carrying a rigid body on a revolute joint at its tip (so that the tip's frame turns a
/// child).
fn beam(curvature: &str) -> ChainModel {
    let t = format!(
        r#"<robot name="bent" xmlns:flex="urn:flexrobot:urdf:1">
  <link name="base"/>
  <joint name="clamp" type="fixed"><parent link="base"/><child link="beam"/></joint>
  <link name="beam">
    <flex:beam length="1.0" modes="3" basis="clamped-free" corrections="none" curvature="{curvature}">
      <flex:material youngs_modulus="70e9" density="2700"/>
      <flex:rectangle along_y="0.01" along_z="0.02"/>
    </flex:beam>
  </link>
  <joint name="wrist" type="revolute"><parent link="beam"/><child link="tool"/>
    <origin xyz="1.0 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="5"/></joint>
  <link name="tool"><inertial><origin xyz="0.1 0.02 0.03"/><mass value="0.5"/>
    <inertia ixx="1e-3" ixy="0" ixz="0" iyy="2e-3" iyz="0" izz="3e-3"/></inertial></link>
</robot>"#
    );
    ChainModel::new(&from_str(&t).unwrap(), [0.0, 0.0, 0.0]).unwrap()
}

/// The modal coordinates [q; p] scaled by `amplitude` (m), the joint at 0.3 rad: a shape mixing all modes
/// of both planes with unequal signs.
fn state(m: &ChainModel, amplitude: f64) -> Vec<f64> {
    let shape = [1.0, -0.3, 0.1, -0.7, 0.25, -0.08];
    let mut k = 0;
    m.coordinate_names()
        .iter()
        .map(|n| {
            if n.starts_with("beam.") {
                k += 1;
                amplitude * shape[k - 1]
            } else {
                0.3
            }
        })
        .collect()
}

/// The section frame's rotation (world axes) at station s of the beam.
fn frame(m: &ChainModel, ws: &mut ChainWorkspace<f64>, q: &[f64], s: f64) -> Matrix3<f64> {
    let end = EndPoint::parse(&format!("beam@{s}"))
        .unwrap()
        .resolve(m)
        .unwrap();
    position_kinematics(m, ws, q);
    end_point_pose(ws, &end, q).1
}

/// The largest twist strain κ_x = (RᵀR')_{zy} over ten stations, R' by central differences in s
/// (h = 1e-4 m: the difference's error, about h²|R'''|, is below 1e-9 of κ here).
fn largest_twist_strain(m: &ChainModel, amplitude: f64) -> f64 {
    let q = state(m, amplitude);
    let mut ws = ChainWorkspace::new(m);
    let h = 1e-4;
    (1..=10)
        .map(|i| {
            let s = 0.095 * i as f64;
            let r = frame(m, &mut ws, &q, s);
            let d = (frame(m, &mut ws, &q, s + h) - frame(m, &mut ws, &q, s - h)) / (2.0 * h);
            (r.transpose() * d)[(2, 1)].abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn bent_sections_do_not_twist() {
    // Reference: a section without twist strain turns with the frame carried along the line without spin
    // about its tangent (docs/model.md §2.8), κ_x = θ' − α' sin β = 0 for R_z(α)R_y(β)R_x(θ). With the
    // turn γ the residual is of fourth order in the slopes (α, β to third order, γ to second): halving
    // the amplitude divides it by about 16. The first-order angles without the turn leave
    // κ_x ≈ w''v', of second order: a ratio of about 4.
    let nonlinear = beam("nonlinear");
    let linear = beam("linear");
    let (a, b) = (0.04, 0.02);
    let (n_a, n_b) = (
        largest_twist_strain(&nonlinear, a),
        largest_twist_strain(&nonlinear, b),
    );
    let (l_a, l_b) = (
        largest_twist_strain(&linear, a),
        largest_twist_strain(&linear, b),
    );
    eprintln!("twist strain (1/m): nonlinear {n_a:e} -> {n_b:e}, linear {l_a:e} -> {l_b:e}");
    assert!(
        (3.6..4.4).contains(&(l_a / l_b)),
        "linear: ratio {}",
        l_a / l_b
    );
    assert!(
        (13.0..19.0).contains(&(n_a / n_b)),
        "nonlinear: ratio {}",
        n_a / n_b
    );
    assert!(n_a < 0.05 * l_a, "nonlinear {n_a:e} against linear {l_a:e}");
}

/// vee(A) of a skew-symmetric A.
fn vee(a: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        0.5 * (a[(2, 1)] - a[(1, 2)]),
        0.5 * (a[(0, 2)] - a[(2, 0)]),
        0.5 * (a[(1, 0)] - a[(0, 1)]),
    )
}

#[test]
fn the_tool_turns_at_the_rates_of_the_mount_map() {
    // Reference: the derivatives of the pose along the path q(t) = q + tq̇ + ½t²q̈, by central differences
    // (h = 1e-5 s): the body-frame angular velocity ω = vee(RᵀṘ) of the tool on the bent tip, and its
    // rate ω̇ = dω/dt, against forward_kinematics at t = 0. The turn γ and its rates enter both.
    let m = beam("nonlinear");
    let tool = m.bodies().iter().position(|b| b.name == "tool").unwrap();
    let q0 = state(&m, 0.05);
    let qd: Vec<f64> = (0..m.nq()).map(|i| 0.3 - 0.11 * i as f64).collect();
    let qdd: Vec<f64> = (0..m.nq()).map(|i| -0.5 + 0.23 * i as f64).collect();
    let at = |t: f64| -> (Vec<f64>, Vec<f64>) {
        (
            (0..m.nq())
                .map(|i| q0[i] + t * qd[i] + 0.5 * t * t * qdd[i])
                .collect(),
            (0..m.nq()).map(|i| qd[i] + t * qdd[i]).collect(),
        )
    };
    let mut ws = ChainWorkspace::new(&m);
    let mut kin = |t: f64| {
        let (q, v) = at(t);
        forward_kinematics(&m, &mut ws, &q, &v, &qdd);
        let st = &ws.bodies[tool];
        (
            st.rotation_world,
            st.angular_velocity,
            st.angular_acceleration,
        )
    };
    let h = 1e-5;
    let (r0, w0, wd0) = kin(0.0);
    let ((rp, wp, _), (rm, wm, _)) = (kin(h), kin(-h));
    let w_fd = vee(&(r0.transpose() * (rp - rm) / (2.0 * h)));
    let wd_fd = (wp - wm) / (2.0 * h);
    eprintln!("ω {w0:?} vs {w_fd:?}; ω̇ {wd0:?} vs {wd_fd:?}");
    assert!(
        (w0 - w_fd).norm() < 1e-8 * w0.norm(),
        "ω {w0:?} against {w_fd:?}"
    );
    assert!(
        (wd0 - wd_fd).norm() < 1e-6 * wd0.norm(),
        "ω̇ {wd0:?} against {wd_fd:?}"
    );
}
