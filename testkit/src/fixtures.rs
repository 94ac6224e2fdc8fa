//! Robot files written by tests: small models whose answers are known in closed form.

/// The extended URDF of a uniform beam, E I = 1 in both planes, ρA = 1, L = 1 (so that ω comes out in units
/// of √(EI/ρAL⁴)), with `modes` clamped-free shapes per plane, clamped on the origin of a hub that the
/// continuous joint `joint` turns about `axis` (`"0 0 1"`). The hub has mass 1 and the isotropic
/// rotary inertia `hub_inertia` (kg·m²); at 0 it has no `<inertial>`, so the joint carries the beam
/// alone.
pub fn unit_beam_on_hub(
    robot: &str,
    joint: &str,
    axis: &str,
    hub_inertia: f64,
    modes: usize,
) -> String {
    let j = hub_inertia;
    let inertial = if j > 0.0 {
        format!(
            r#"<inertial><mass value="1"/><inertia ixx="{j}" ixy="0" ixz="0" iyy="{j}" iyz="0" izz="{j}"/></inertial>"#
        )
    } else {
        String::new()
    };
    format!(
        r#"<?xml version="1.0"?>
<robot name="{robot}" xmlns:flex="urn:flexrobot:urdf:1">
  <link name="base"/>
  <link name="hub">{inertial}</link>
  <joint name="{joint}" type="continuous">
    <parent link="base"/><child link="hub"/><axis xyz="{axis}"/>
  </joint>
  <joint name="clamp" type="fixed"><parent link="hub"/><child link="beam"/></joint>
  <link name="beam">
    <flex:beam length="1" modes="{modes}" basis="clamped-free">
      <flex:material youngs_modulus="1" density="1"/>
      <flex:section area="1" i_y="1" i_z="1"/>
    </flex:beam>
  </link>
</robot>"#
    )
}
