<?xml version="1.0"?>
<!--
  A two-link flexible arm moving in a horizontal plane: the multi-link benchmark of
  bench/compare/two_link_exudyn.py, which compares it with fully nonlinear finite-element models (Exudyn:
  ANCF cables, and geometrically exact 3-D beams for the rolled variant). EVERY number in this file is
  assumed (a fast laboratory arm); none comes from a published rig.

  Two files describe the two variants and differ ONLY in the robot name and in the rpy of the `link2_clamp`
  joint (the roll of link 2 about its own axis):
    two_link_arm.urdf          link 2 not rolled: both links bend in the plane of motion only
                               -> link2_clamp rpy="0 0 0"
    two_link_arm_roll30.urdf   link 2 rolled 30 deg about its axis, so that the plane of motion is no
                               principal plane of its section and link 2 bends in both planes
                               -> link2_clamp rpy="0.5235987755982988 0 0" (pi/6 rad exactly)

  Chain (zero configuration: all frames parallel to the base frame, z up, the arm stretched out along +x;
  both joint axes are z, so the motion is in the horizontal x-y plane and gravity, if switched on, acts
  out of it):

    base (root, world-fixed)
      shoulder      revolute  z  -> shoulder_hub   (rigid: the driven hub, link 1's clamp)
      link1_clamp   fixed        -> link1          (FLEXIBLE, L = 1.0 m, EI_z = 40 N m^2)
      elbow_mount   fixed        -> elbow_housing  (rigid: the elbow body, 0.5 kg, on link 1's tip,
                                                     origin x = 1.0 = link 1's tip station)
      elbow         revolute  z  -> link2_flange   (a frame only, no mass: link 2's clamp)
      link2_clamp   fixed        -> link2          (FLEXIBLE, L = 0.8 m, EI_z = 20 N m^2; rolled or not)
      payload_mount fixed        -> payload        (rigid: 0.2 kg, centred on link 2's tip,
                                                     origin x = 0.8 = link 2's tip station)

  The payload is the last link in depth-first order and its frame's origin is link 2's tip station, so
  `simulate`'s ee_x, ee_y, ee_z are the world position of link 2's deformed tip.

  Sections: solid aluminium bars (E = 70e9 Pa, density 2700 kg/m^3), the short side in the plane of motion
  (along y: the w plane, stiffness E*I_z), the long side out of it (along z: the v plane, E*I_y):
    link 1: 8.0 mm x 13.392857 mm: I_z = 13.392857e-3 * 8e-3^3 / 12 = 5.7143e-10 m^4 -> E*I_z = 40.0 N m^2,
            I_y = 8e-3 * 13.392857e-3^3 / 12 = 1.6015e-9 m^4 -> E*I_y = 112.1 N m^2;
            rho*A = 0.28929 kg/m, bar mass 0.2893 kg.
    link 2: 7.0 mm x 9.995835 mm: I_z = 9.995835e-3 * 7e-3^3 / 12 = 2.8571e-10 m^4 -> E*I_z = 20.0 N m^2,
            I_y = 7e-3 * 9.995835e-3^3 / 12 = 5.8260e-10 m^4 -> E*I_y = 40.8 N m^2 (2.04x: rolled, link 2
            bends out of the plane of motion by a good fraction of its in-plane deflection);
            rho*A = 0.18892 kg/m, bar mass 0.1511 kg.
  Torsion is not modelled (the loader computes the bars' Saint-Venant constant for checks only).
  No damping: the benchmark compares undamped histories (flex:damping defaults to 0).

  Derived numbers (for checks; each bar clamped-free, non-rotating, without the bodies):
    link 1: f_w = 6.58, 41.2 Hz; f_v = 11.0, 69.0 Hz.   link 2: f_w = 9.00, 56.4 Hz; f_v = 12.8, 80.5 Hz.
  The whole arm at rest with both joints held: in-plane modes at 1.177, 5.223, 27.68, 44.01 Hz (a converged
  finite-element model; `flexrobot modes` approaches them from above as the number of modes grows).
  The benchmark manoeuvre (shoulder=cycloidal:1.2,1.6, elbow=cycloidal:0.8,0.8, gravity off, 3 s) bends
  link 1's tip by up to 11 % and link 2's by up to 4 % of their lengths.
  Basis: 2 modes in each plane loaded by what the tip carries (basis="clamped-tip-mass": link 1's by the elbow
  body, link 2 and the payload at the reference pose, link 2's by the payload; docs/model.md §3.8), no
  correction shapes, as a <flex:beam> without `basis` or `modes` has them. On the benchmark manoeuvre they are
  within 6.8e-4 (planar) and 1.9e-3 (rolled) of the converged histories (12 loaded modes); clamped-free modes
  are 2.1e-1 and 4.8e-1 off at 4 modes, 2.7e-2 and 7.0e-2 at 16. corrections="tip" captures the
  tip loads exactly: 1 mode is then within 1e-4. Curvature: nonlinear (the curvature and the sections' angles
  to third order in the slopes, docs/model.md §2.8), because the tips reach slopes of ~0.17 rad: the converged
  histories are then within 0.13 % (link 1) and 0.23 % (link 2) of the peaks of the converged fully nonlinear
  finite elements on the planar arm, and within 0.14 % and 0.25 % as shipped (2 modes, method auto); with
  curvature="linear" the converged histories are 4.3 % and 5.4 % off (BENCHMARKS.md; bench/compare/two_link_exudyn.py
  rewrites `modes` and `basis` per run). On this rolled arm, where both planes bend, the nonlinear model also
  turns each section about its tangent as a torsion-rigid beam's sections turn (docs/model.md §2.8): the
  converged histories are then within 0.14 % (w1), 0.51 % (v1), 0.24 % (w2) and 0.22 % (v2) of the 3-D
  geometrically exact beams, where without the turn link 1's out-of-plane v1 was 13 % off.
-->
<robot name="two_link_arm_roll30" xmlns:flex="urn:flexrobot:urdf:1">

  <!-- World-fixed root: the pedestal. -->
  <link name="base"/>

  <!-- Shoulder: vertical z axis on the pedestal. A geared DC motor (assumed, a small brushed servomotor):
       k_t = 0.0302 N m/A, R = 0.299 ohm, rotor 3.4e-6 kg m^2 behind an 80:1 gear, i.e. N^2 J_r = 0.0218 kg m^2
       reflected to the joint. The benchmark prescribes the angle; the reflected inertia then enters the driving
       torque only, not the motion. -->
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="shoulder_hub"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="30" velocity="4"/>
    <flex:actuator type="dc_motor" torque_constant="0.0302" resistance="0.299" rotor_inertia="3.4e-6"
                   gear_ratio="80"/>
    <flex:angle_sensor name="shoulder_angle"/>
  </joint>

  <!-- Shoulder hub / link 1's clamp: disc r = 0.04 m, H = 0.02 m about z, 0.3 kg, on the axis.
       Izz = m r^2/2 = 2.4e-4, Ixx = Iyy = m(3r^2+H^2)/12 = 1.3e-4 (assumed). With the shoulder prescribed,
       it enters the driving torque only. -->
  <link name="shoulder_hub">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="1.3e-4" ixy="0" ixz="0" iyy="1.3e-4" iyz="0" izz="2.4e-4"/>
    </inertial>
  </link>

  <!-- Link 1's clamp: on the shoulder axis (hub offset 0), no roll. -->
  <joint name="link1_clamp" type="fixed">
    <parent link="shoulder_hub"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <!-- Link 1: solid aluminium bar 8.0 mm (along y, in the plane of motion) x 13.392857 mm (along z),
       L = 1.0 m; E*I_z = 40 N m^2, E*I_y = 112 N m^2 (numbers in the header). The bar's mass is the
       distributed rho*A of flex:beam; its <inertial> is the bar's rigid limit. -->
  <link name="link1">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="0.2892857142857143"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.024107142857142855" iyz="0" izz="0.024107142857142855"/>
    </inertial>
    <visual>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="1.0 0.008 0.013392857"/>
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="1.0 0.008 0.013392857"/>
      </geometry>
    </collision>
    <flex:beam length="1.0" modes="2" basis="clamped-tip-mass" corrections="none" curvature="nonlinear">
      <flex:material youngs_modulus="70e9" density="2700"/>
      <flex:rectangle along_y="0.008" along_z="0.013392857142857143"/>
    </flex:beam>
  </link>

  <!-- The elbow body sits rigidly on link 1's tip station x = 1.0: it moves with the tip's deflection and
       turns with the tip's slope. -->
  <joint name="elbow_mount" type="fixed">
    <parent link="link1"/>
    <child link="elbow_housing"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/>
  </joint>

  <!-- Elbow body: the elbow motor and gear, cylinder r = 0.04 m, H = 0.06 m about z, 0.5 kg, centred on the
       elbow axis. Izz = m r^2/2 = 4e-4, Ixx = Iyy = m(3r^2+H^2)/12 = 3.5e-4 (assumed). -->
  <link name="elbow_housing">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="3.5e-4" ixy="0" ixz="0" iyy="3.5e-4" iyz="0" izz="4e-4"/>
    </inertial>
  </link>

  <!-- Elbow: z axis through the elbow body's centre; its axis turns with link 1's tip slope. A geared DC
       motor (assumed): k_t = 0.0229 N m/A, R = 0.99 ohm, rotor 1.1e-6 kg m^2 behind a 50:1 gear, N^2 J_r =
       2.75e-3 kg m^2 at the joint (prescribed in the benchmark: torque only). The reflected inertia also keeps
       the mass matrix well conditioned: without it, turning the elbow while link 2's first mode holds its tip
       still costs only about 1e-5 kg m^2 (against 49 for the stiffest direction), and the second-order
       truncation of the beams' kinetic energy makes M indefinite at modal amplitudes of a few mm in every
       mode. -->
  <joint name="elbow" type="revolute">
    <parent link="elbow_housing"/>
    <child link="link2_flange"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6179938779914944" upper="2.6179938779914944" effort="10" velocity="4"/>
    <flex:actuator type="dc_motor" torque_constant="0.0229" resistance="0.99" rotor_inertia="1.1e-6"
                   gear_ratio="50"/>
    <flex:angle_sensor name="elbow_angle"/>
  </joint>

  <!-- The elbow's output flange: a frame only (its mass is lumped into the elbow body), so that link 2's
       roll is a fixed joint of its own and the elbow axis stays z. -->
  <link name="link2_flange"/>

  <!-- Link 2's clamp: on the elbow axis (hub offset 0). rpy first angle = link 2's roll about its own axis:
       0 in two_link_arm.urdf, pi/6 in two_link_arm_roll30.urdf. -->
  <joint name="link2_clamp" type="fixed">
    <parent link="link2_flange"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="0.5235987755982988 0 0"/>
  </joint>

  <!-- Link 2: solid aluminium bar 7.0 mm (along y) x 9.995835 mm (along z), L = 0.8 m; E*I_z = 20 N m^2,
       E*I_y = 40.8 N m^2 (numbers in the header). Its <inertial>: the bar's rigid limit. -->
  <link name="link2">
    <inertial>
      <origin xyz="0.4 0 0" rpy="0 0 0"/>
      <mass value="0.15113702623906708"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.00806064139941691" iyz="0" izz="0.00806064139941691"/>
    </inertial>
    <visual>
      <origin xyz="0.4 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.8 0.007 0.009995835"/>
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.4 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.8 0.007 0.009995835"/>
      </geometry>
    </collision>
    <flex:beam length="0.8" modes="2" basis="clamped-tip-mass" corrections="none" curvature="nonlinear">
      <flex:material youngs_modulus="70e9" density="2700"/>
      <flex:rectangle along_y="0.007" along_z="0.009995835068721365"/>
    </flex:beam>
  </link>

  <!-- The payload sits rigidly on link 2's tip station x = 0.8. -->
  <joint name="payload_mount" type="fixed">
    <parent link="link2"/>
    <child link="payload"/>
    <origin xyz="0.8 0 0" rpy="0 0 0"/>
  </joint>

  <!-- Payload: 0.2 kg, a 40 mm cube centred on link 2's tip. Ixx = Iyy = Izz = m(2 a^2)/12 = 5.3333e-5
       (assumed). -->
  <link name="payload">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="5.3333e-5" ixy="0" ixz="0" iyy="5.3333e-5" iyz="0" izz="5.3333e-5"/>
    </inertial>
  </link>
</robot>
