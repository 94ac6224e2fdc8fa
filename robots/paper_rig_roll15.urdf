<?xml version="1.0"?>
<!--
  The paper's 1-DOF flexible-link rig ("Modelling and Experimental Validation of Two-Dimensional Transverse
  Vibrations in a Flexible Robot Link", Section 3; see docs/model.md sections 1 and 5).

  Two files describe the two experiments and differ ONLY in the robot name and in the rpy of the `clamp`
  joint (the roll misalignment zeta_L):
    paper_rig_roll0.urdf   Experiment 1: zeta_A = 0, zeta_L = 0,   m_p = 0  -> clamp rpy="0 0 0"
    paper_rig_roll15.urdf  Experiment 2: zeta_A = 0, zeta_L = 15 deg, m_p = 0
                           -> clamp rpy="0.2617993877991494 0 0" (15 deg = pi/12 rad exactly)

  What the paper gives: an aluminium link 1200 x 40 x 2 mm clamped to a rigid hub on a vertical actuator
  axis; a DC motor with an analog tacho, a backlash-free gear, the hub and the link; a potentiometer on the
  output shaft measuring theta_b; two pairs of strain gauges (one pair per vibration plane) placed so that
  they are blind to mode 3; no payload in either experiment.
  Everything else below is marked "assumed": the paper gives neither the material data, nor the section's
  orientation, nor the hub offset h, hub inertia J_h, actuator, gear, friction, damping, or gauge data.

  Frames (docs/urdf-extension.md): z is up (gravity along -z). `base` is the world-fixed root. The `motor`
  joint turns `hub` about the vertical z axis with origin rpy 0 (zeta_A = 0). The beam starts at the clamp
  and runs along the beam link's +x; w is along y (bending in x-y, E*I_z) and v along z (bending in x-z,
  E*I_y). With zeta_L = 0 the x-y plane is the (horizontal) plane of rotation.

  Derived numbers (for checks; clamped-free, non-rotating):
    A = 8e-5 m^2, rho*A = 0.216 kg/m, beam mass 0.2592 kg (the distributed rho*A of flex:beam; the beam
    link's <inertial> is the bar's rigid limit, which tools that ignore flex: read, docs/urdf-extension.md).
    E*I_z = 1.8667 N m^2 -> f_w = 1.142, 7.159 Hz;  E*I_y = 746.67 N m^2 -> f_v = 22.85, 143.2 Hz.
    Beam inertia about the motor axis J_0 = rho*A*((h+L)^3 - h^3)/3 = 0.1406 kg m^2 for h = 0.05 m.
-->
<robot name="paper_rig_roll15" xmlns:flex="urn:flexrobot:urdf:1">

  <!-- World-fixed root (the rig's frame). No joint to a world link is needed. -->
  <link name="base"/>

  <!--
    Rigid hub/clamp block on the gear output shaft. Mass and inertia are assumed: an aluminium/steel clamp
    block approximated by a solid cylinder of radius 0.06 m and height 0.04 m, 0.8 kg, centred on the axis:
    Izz = m r^2/2 = 1.44e-3 kg m^2, Ixx = Iyy = m(3r^2+H^2)/12 = 8.2667e-4 kg m^2 (assumed).
    The gear-reflected rotor inertia N^2*J_r = 50^2 * 1.42e-5 = 0.0355 kg m^2 is NOT in here: flexrobot adds
    it from the actuator's rotor_inertia and gear_ratio, so the total hub-side inertia is about 0.037 kg m^2.
  -->
  <link name="hub">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="8.2667e-4" ixy="0" ixz="0" iyy="8.2667e-4" iyz="0" izz="1.44e-3"/>
    </inertial>
  </link>

  <!--
    Vertical actuator axis (zeta_A = 0): origin rpy 0, axis z.
    DC motor + backlash-free gear. All values assumed, typical of a ~150 W brushed DC servo motor with a
    50:1 backlash-free reduction (the paper gives none of them):
      k_t = 0.0302 N m/A (= back-EMF constant, V s/rad), R = 0.299 ohm, L = 8.2e-5 H,
      J_r = 1.42e-5 kg m^2 at the motor shaft, N = 50 (motor angle / joint angle),
      viscous friction 0.01 N m s/rad and Coulomb friction 0.05 N m at the joint (the paper adds an integral
      state because of stiction and Coulomb friction, so some friction is present; size assumed).
    Sensors:
      pot   - the potentiometer on the output shaft (theta_b), gain 1 (signal in rad; the rig's V/rad
              calibration is not given).
      tacho - the rig's analog tachometer sits on the MOTOR shaft, but flexrobot's tachometer measures the
              joint rate, so its gain includes the gear ratio: signal = K_tach * N * dtheta_b/dt with an
              assumed K_tach = 0.03 V s/rad at the motor (about 3.1 V per 1000 rpm), i.e.
              gain = 0.03 * 50 = 1.5 V per rad/s of the joint (assumed).
  -->
  <joint name="motor" type="continuous">
    <parent link="base"/>
    <child link="hub"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <flex:actuator type="dc_motor" torque_constant="0.0302" resistance="0.299" inductance="8.2e-5"
                   rotor_inertia="1.42e-5" gear_ratio="50" viscous_friction="0.01" coulomb_friction="0.05"/>
    <flex:angle_sensor name="pot"/>
    <flex:tachometer name="tacho" gain="1.5"/>
  </joint>

  <!--
    Clamp between hub and beam. xyz = hub offset h along the hub's x: h = 0.05 m is ASSUMED (the paper says
    the hub "has a spatial dimension" but gives no value). rpy first angle = roll misalignment zeta_L:
    0 in Experiment 1 (paper_rig_roll0), 0.2617993877991494 rad = 15 deg in Experiment 2 (paper_rig_roll15).
  -->
  <joint name="clamp" type="fixed">
    <parent link="hub"/>
    <child link="beam"/>
    <origin xyz="0.05 0 0" rpy="0.2617993877991494 0 0"/>
  </joint>

  <!--
    The aluminium link, 1200 x 40 x 2 mm (paper). E = 70e9 Pa and density 2700 kg/m^3 are assumed (standard
    aluminium; the paper gives no material data). The 2 mm side lies along y, i.e. in the plane of rotation
    (assumed orientation, forced by physics: with a vertical axis the 40 mm side must carry gravity, else the
    link would sag about 0.29 m under its own weight).
    modes = 2 in each plane (the paper's design model and gauges use two modes).
    Damping assumed (the paper gives none): zeta = 1% for every w mode, 0.5% for every v mode.
    Strain gauges: stations 0.159 m and 0.596 m are the interior zeros of phi_3'' for L = 1.2 m (blind to
    mode 3, docs/model.md section 5.2; the paper gives no positions). sg_w* on face +y measure w (offset = half
    of along_y = 1 mm, the default), sg_v* on face +z measure v (offset = half of along_z = 20 mm, the
    default). gauge_factor 2.1 is assumed (typical constantan foil gauge).
  -->
  <link name="beam">
    <inertial>
      <origin xyz="0.6 0 0" rpy="0 0 0"/>
      <mass value="0.25920000000000004"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.031104000000000007" iyz="0" izz="0.031104000000000007"/>
    </inertial>
    <visual>
      <origin xyz="0.6 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="1.2 0.002 0.040"/>
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.6 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="1.2 0.002 0.040"/>
      </geometry>
    </collision>
    <flex:beam length="1.2" modes="2" basis="clamped-free" corrections="none">
      <flex:material youngs_modulus="70e9" density="2700"/>
      <flex:rectangle along_y="0.002" along_z="0.040"/>
      <flex:damping w="0.01" v="0.005"/>
    </flex:beam>
    <flex:strain_gauge name="sg_w1" station="0.159" face="+y" gauge_factor="2.1"/>
    <flex:strain_gauge name="sg_w2" station="0.596" face="+y" gauge_factor="2.1"/>
    <flex:strain_gauge name="sg_v1" station="0.159" face="+z" gauge_factor="2.1"/>
    <flex:strain_gauge name="sg_v2" station="0.596" face="+z" gauge_factor="2.1"/>
  </link>

  <!-- No payload: both experiments have m_p = 0. -->
</robot>
