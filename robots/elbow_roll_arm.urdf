<?xml version="1.0"?>
<!--
  The elbow-roll wrist concept from the paper's introduction: "If the first roll motion is moved back to the
  elbow joint this excess load may be reduced. However, in this case it will be necessary to study
  two-dimensional transverse vibrations in the outer link." The paper describes no such arm; EVERY number
  in this file is assumed (a plausible lightweight 5-DOF arm of about 3 kg moving mass).

  Chain (zero configuration: all frames parallel to the base frame, z up, the arm stretched out
  horizontally along +x, so every beam's +x points along the arm with no rpy needed):

    base (root, world-fixed)
      base_yaw        revolute  z   -> yaw_housing      (rigid: yaw output + shoulder-pitch motor)
      shoulder_pitch  revolute  y   -> shoulder_hub     (rigid: shoulder output hub / clamp)
      upper_clamp     fixed         -> upper_arm        (FLEXIBLE, L = 0.50 m, round tube)
      elbow_pitch     revolute  y   -> elbow_housing    (rigid: elbow-pitch motor + elbow-roll motor)
                      origin x = 0.5 = the upper arm's tip station
      elbow_roll      revolute  x   -> roll_flange      (rigid: roll output flange / clamp)
                      axis = the forearm's own axis: the wrist's first roll moved back to the elbow
      fore_clamp      fixed         -> forearm          (FLEXIBLE, L = 0.45 m, rectangular tube, I_y != I_z)
      wrist_pitch     revolute  y   -> wrist_housing    (rigid: wrist-pitch motor)
                      origin x = 0.45 = the forearm's tip station; its axis rolls with the forearm
      payload_mount   fixed         -> payload          (rigid payload, standard <inertial>)

  Because elbow_roll turns the forearm about its own axis, the forearm's weak (w) and strong (v) bending
  planes rotate relative to gravity and to the pitch motions, so both planes are excited (docs/model.md
  section 6: this roll rate is the omega_1 spin about the link axis).

  Modelling choices (assumed):
  * Motor stators are lumped into the rigid body on the side that carries them. The elbow-pitch and
    wrist-pitch stators physically sit on the tip of a flexible link; they are lumped into the child
    housing (same location; only their small rotary inertia about the joint axis is misattributed), so that
    each tube's <inertial> is the tube alone.
  * Housings are approximated as solid cylinders or boxes (formulas in each comment).
  * Tubes are aluminium: E = 70e9 Pa, density 2700 kg/m^3.
  * 2 modes per plane of the default basis (clamped-tip-mass: each beam's modes loaded by everything outboard
    of its tip at the reference pose, docs/urdf-extension.md). On the README's manoeuvre (base yaw 0.5 rad and
    shoulder pitch 0.8 rad cycloidal in 1 s, the other joints held, gravity off, 1.5 s), against the same
    basis at 16 modes, the peak tip deflection errors are 4.2e-3 (1 mode), 4.8e-5 (2 modes), 3.7e-6
    (3 modes); 2 bare clamped-free modes are 27 % off (docs/model.md §3.8).
  * Damping 1% in every mode of both beams: the ratios act at each beam's own basis frequencies, here the
    loaded modes (8-400 Hz). Undamped, these 2 modes are within 6.3e-5 of 24 clamped-free modes with tip
    corrections; damped, that basis damps the arm's vibration at its bare beam frequencies (115-931 Hz and
    kHz correction shapes) and its histories sit 4.8e-2 from these.
  * Joint limits are plausible values; effort limits are 2.5-4.5x the static gravity torque with the arm
    stretched out (shoulder ~15.3 N m, elbow ~5.5 N m, wrist ~0.5 N m).

  Masses (kg): yaw_housing 0.9, shoulder_hub 0.3, upper_arm tube 0.181, elbow_housing 0.7, roll_flange 0.1,
  forearm tube 0.153, wrist_housing 0.3, payload 0.5; total moving mass 3.13 kg.
  First bending modes (rough, tip mass + 0.24 beam mass on a clamped cantilever): upper arm ~18 Hz;
  forearm ~18 Hz in w (weak plane), ~31 Hz in v (strong plane). Bare clamped-free: 115 Hz; 85 / 149 Hz.
  The loaded basis (the outboard arm's rotary inertia about each tip included): first modes upper arm 8.2 Hz,
  forearm 14.8 Hz (w) and 26.1 Hz (v); highest (flexrobot info) 81 Hz, 226 Hz (w) and 398 Hz (v).
-->
<robot name="elbow_roll_arm" xmlns:flex="urn:flexrobot:urdf:1">

  <!-- World-fixed root: the pedestal. -->
  <link name="base"/>

  <!-- Base yaw on top of a 0.10 m pedestal (assumed). -->
  <joint name="base_yaw" type="revolute">
    <parent link="base"/>
    <child link="yaw_housing"/>
    <origin xyz="0 0 0.10" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="20" velocity="3"/>
    <flex:actuator type="torque"/>
    <flex:angle_sensor name="base_yaw_angle"/>
  </joint>

  <!-- Yaw housing with the shoulder-pitch motor: cylinder r = 0.05, H = 0.12 about z, 0.9 kg, centre 0.06 m
       above the yaw bearing. Izz = m r^2/2 = 1.125e-3, Ixx = Iyy = m(3r^2+H^2)/12 = 1.6425e-3 (assumed). -->
  <link name="yaw_housing">
    <inertial>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="1.6425e-3" ixy="0" ixz="0" iyy="1.6425e-3" iyz="0" izz="1.125e-3"/>
    </inertial>
  </link>

  <!-- Shoulder pitch about y, 0.12 m above the yaw bearing (assumed). Positive angle lowers the arm. -->
  <joint name="shoulder_pitch" type="revolute">
    <parent link="yaw_housing"/>
    <child link="shoulder_hub"/>
    <origin xyz="0 0 0.12" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="40" velocity="3"/>
    <flex:actuator type="torque"/>
    <flex:angle_sensor name="shoulder_pitch_angle"/>
  </joint>

  <!-- Shoulder output hub / tube clamp: cylinder r = 0.04, H = 0.06 about y, 0.3 kg, on the axis.
       Iyy = m r^2/2 = 2.4e-4, Ixx = Izz = m(3r^2+H^2)/12 = 2.1e-4 (assumed). -->
  <link name="shoulder_hub">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="2.1e-4" ixy="0" ixz="0" iyy="2.4e-4" iyz="0" izz="2.1e-4"/>
    </inertial>
  </link>

  <!-- Upper-arm clamp: hub offset h = 0.04 m from the shoulder axis (assumed), no roll. -->
  <joint name="upper_clamp" type="fixed">
    <parent link="shoulder_hub"/>
    <child link="upper_arm"/>
    <origin xyz="0.04 0 0" rpy="0 0 0"/>
  </joint>

  <!--
    Upper arm: aluminium round tube, OD 30 mm, wall 1.5 mm, L = 0.5 m (assumed).
    A = pi(r_o^2 - r_i^2) = 1.3430e-4 m^2, I_y = I_z = pi(r_o^4 - r_i^4)/4 = 1.3674e-8 m^4,
    J = 2I = 2.7347e-8 m^4; rho*A = 0.3626 kg/m, tube mass 0.181 kg (distributed; its <inertial> is the tube's rigid limit, docs/urdf-extension.md).
  -->
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="0.18130500000000002"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.003777187500000001" iyz="0" izz="0.003777187500000001"/>
    </inertial>
    <visual>
      <origin xyz="0.25 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.015" length="0.5"/>
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.25 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry>
        <cylinder radius="0.015" length="0.5"/>
      </geometry>
    </collision>
    <flex:beam length="0.5" modes="2">
      <flex:material youngs_modulus="70e9" density="2700"/>
      <flex:section area="1.3430e-4" i_y="1.3674e-8" i_z="1.3674e-8" torsion="2.7347e-8"/>
      <flex:damping w="0.01" v="0.01"/>
    </flex:beam>
  </link>

  <!-- Elbow pitch about y, at the upper arm's tip station x = L_upper = 0.5. -->
  <joint name="elbow_pitch" type="revolute">
    <parent link="upper_arm"/>
    <child link="elbow_housing"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6179938779914944" upper="2.6179938779914944" effort="15" velocity="3"/>
    <flex:actuator type="torque"/>
    <flex:angle_sensor name="elbow_pitch_angle"/>
  </joint>

  <!-- Elbow housing: elbow-pitch motor + gear (lumped, see header) and the elbow-roll motor + gear.
       Box 0.08 (x) x 0.07 (y) x 0.07 (z), 0.7 kg, centre 0.03 m along x (assumed).
       Ixx = m(b^2+c^2)/12 = 5.7167e-4, Iyy = Izz = m(a^2+c^2)/12 = 6.5917e-4. -->
  <link name="elbow_housing">
    <inertial>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <mass value="0.7"/>
      <inertia ixx="5.7167e-4" ixy="0" ixz="0" iyy="6.5917e-4" iyz="0" izz="6.5917e-4"/>
    </inertial>
  </link>

  <!-- ELBOW ROLL about x = the forearm's own axis, 0.07 m past the elbow-pitch axis (assumed). -->
  <joint name="elbow_roll" type="revolute">
    <parent link="elbow_housing"/>
    <child link="roll_flange"/>
    <origin xyz="0.07 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="5" velocity="4"/>
    <flex:actuator type="torque"/>
    <flex:angle_sensor name="elbow_roll_angle"/>
  </joint>

  <!-- Roll output flange / forearm clamp: disc r = 0.03, thickness 0.02 about x, 0.1 kg, centre 0.01 m
       along x. Ixx = m r^2/2 = 4.5e-5, Iyy = Izz = m(3r^2+H^2)/12 = 2.5833e-5 (assumed). -->
  <link name="roll_flange">
    <inertial>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="4.5e-5" ixy="0" ixz="0" iyy="2.5833e-5" iyz="0" izz="2.5833e-5"/>
    </inertial>
  </link>

  <!-- Forearm clamp: hub offset h = 0.02 m from the roll flange (assumed), no roll misalignment. -->
  <joint name="fore_clamp" type="fixed">
    <parent link="roll_flange"/>
    <child link="forearm"/>
    <origin xyz="0.02 0 0" rpy="0 0 0"/>
  </joint>

  <!--
    Forearm: aluminium rectangular tube 15 mm (along y) x 30 mm (along z), wall 1.5 mm, L = 0.45 m (assumed).
    A = 15*30 - 12*27 mm^2 = 1.26e-4 m^2;
    I_z = (0.030*0.015^3 - 0.027*0.012^3)/12 = 4.5495e-9 m^4  (w, weak plane, bending in x-y);
    I_y = (0.015*0.030^3 - 0.012*0.027^3)/12 = 1.4067e-8 m^4  (v, strong plane, bending in x-z);
    I_y / I_z = 3.09, so the two planes have clearly different frequencies.
    J (thin-walled, Bredt) = 4 A_m^2 t / perimeter_m = 1.0574e-8 m^4; rho*A = 0.3402 kg/m, mass 0.153 kg.
  -->
  <link name="forearm">
    <inertial>
      <origin xyz="0.225 0 0" rpy="0 0 0"/>
      <mass value="0.15309"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.0025833937500000003" iyz="0" izz="0.0025833937500000003"/>
    </inertial>
    <visual>
      <origin xyz="0.225 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.45 0.015 0.030"/>
      </geometry>
    </visual>
    <collision>
      <origin xyz="0.225 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.45 0.015 0.030"/>
      </geometry>
    </collision>
    <flex:beam length="0.45" modes="2">
      <flex:material youngs_modulus="70e9" density="2700"/>
      <flex:section area="1.26e-4" i_y="1.4067e-8" i_z="4.5495e-9" torsion="1.0574e-8"/>
      <flex:damping w="0.01" v="0.01"/>
    </flex:beam>
  </link>

  <!-- Wrist pitch about the forearm's y, at the forearm's tip station x = L_fore = 0.45. -->
  <joint name="wrist_pitch" type="revolute">
    <parent link="forearm"/>
    <child link="wrist_housing"/>
    <origin xyz="0.45 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" effort="2" velocity="4"/>
    <flex:actuator type="torque"/>
    <flex:angle_sensor name="wrist_pitch_angle"/>
  </joint>

  <!-- Wrist housing with the wrist-pitch motor (lumped, see header): cylinder r = 0.025, H = 0.05 about y,
       0.3 kg, centre 0.025 m along x. Iyy = m r^2/2 = 9.375e-5, Ixx = Izz = m(3r^2+H^2)/12 = 1.09375e-4. -->
  <link name="wrist_housing">
    <inertial>
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="1.09375e-4" ixy="0" ixz="0" iyy="9.375e-5" iyz="0" izz="1.09375e-4"/>
    </inertial>
  </link>

  <!-- Payload flange 0.05 m past the wrist-pitch axis (assumed). -->
  <joint name="payload_mount" type="fixed">
    <parent link="wrist_housing"/>
    <child link="payload"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
  </joint>

  <!-- Payload: 0.5 kg, a 60 mm cube (e.g. a small gripper with its part), centre 0.03 m along x.
       Ixx = Iyy = Izz = m(2 a^2)/12 = 3e-4 (assumed). -->
  <link name="payload">
    <inertial>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="3e-4" ixy="0" ixz="0" iyy="3e-4" iyz="0" izz="3e-4"/>
    </inertial>
  </link>
</robot>
