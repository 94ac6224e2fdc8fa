<?xml version="1.0"?>
<!--
  The conventional wrist that robots/elbow_roll_arm.urdf is compared against: the same links, motors and
  total mass, with the wrist's first roll joint where arms usually have it, at the end of the forearm.
  Every number is assumed, as in the elbow-roll arm; only the roll unit moves.

  Chain (zero configuration as in the elbow-roll arm: all frames parallel to the base frame, z up, the arm
  stretched out along +x):

    base (root, world-fixed)
      base_yaw          revolute  z   -> yaw_housing        (rigid, as in the elbow-roll arm)
      shoulder_pitch    revolute  y   -> shoulder_hub       (rigid, as in the elbow-roll arm)
      upper_clamp       fixed         -> upper_arm          (FLEXIBLE, L = 0.50 m, as in the elbow-roll arm)
      elbow_pitch       revolute  y   -> elbow_housing      (rigid: the elbow-pitch motor only)
      fore_clamp        fixed         -> forearm            (FLEXIBLE, L = 0.45 m, as in the elbow-roll arm)
      wrist_roll_mount  fixed         -> wrist_roll_housing (rigid: the roll motor, on the forearm's tip)
      wrist_roll        revolute  x   -> roll_flange        (rigid: roll output flange)
      wrist_pitch       revolute  y   -> wrist_housing      (rigid: the wrist-pitch motor, as before)
      payload_mount     fixed         -> payload            (rigid payload, as before)

  What moves and what stays (against the elbow-roll arm):
  * The roll motor and gear (0.25 kg of the elbow-roll arm's 0.7 kg elbow housing) sit on the forearm's
    tip instead of at the elbow. The elbow housing keeps the elbow-pitch motor (0.45 kg).
  * The roll flange (0.1 kg) follows the roll joint to the wrist.
  * The forearm clamp is 0.03 m past the elbow-pitch axis instead of 0.09 m. The roll unit adds 0.06 m at
    the wrist, so the payload flange sits 0.59 m past the elbow-pitch axis in both arms: the same reach.
  * Total mass 3.134 kg in both (flexrobot info). The forearm carries 1.15 kg at its tip here, 0.8 kg in
    the elbow-roll arm, so its first bending frequencies are lower.
  * The roll joint turns only the wrist and the payload, so the forearm's bending planes stay fixed
    relative to the pitch motions: the roll angle changes the payload's orientation, not the forearm's
    stiffness seen by the motion.

  Masses (kg): yaw_housing 0.9, shoulder_hub 0.3, upper_arm tube 0.181, elbow_housing 0.45, forearm tube
  0.153, wrist_roll_housing 0.25, roll_flange 0.1, wrist_housing 0.3, payload 0.5; total 3.134.
-->
<robot name="conventional_wrist_arm" xmlns:flex="urn:flexrobot:urdf:1">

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

  <!-- Elbow housing: the elbow-pitch motor and gear. Box 0.05 (x) x 0.07 (y) x 0.07 (z), 0.45 kg, centre
       0.015 m along x (assumed). Ixx = m(b^2+c^2)/12 = 3.675e-4, Iyy = Izz = m(a^2+c^2)/12 = 2.775e-4. -->
  <link name="elbow_housing">
    <inertial>
      <origin xyz="0.015 0 0" rpy="0 0 0"/>
      <mass value="0.45"/>
      <inertia ixx="3.675e-4" ixy="0" ixz="0" iyy="2.775e-4" iyz="0" izz="2.775e-4"/>
    </inertial>
  </link>

  <!-- Forearm clamp 0.03 m past the elbow-pitch axis (assumed), no roll misalignment. -->
  <joint name="fore_clamp" type="fixed">
    <parent link="elbow_housing"/>
    <child link="forearm"/>
    <origin xyz="0.03 0 0" rpy="0 0 0"/>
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

  <!-- The roll unit on the forearm's tip station x = L_fore = 0.45. -->
  <joint name="wrist_roll_mount" type="fixed">
    <parent link="forearm"/>
    <child link="wrist_roll_housing"/>
    <origin xyz="0.45 0 0" rpy="0 0 0"/>
  </joint>

  <!-- Roll motor and gear: cylinder r = 0.025, H = 0.04 about x, 0.25 kg, centre 0.02 m along x (assumed).
       Ixx = m r^2/2 = 7.8125e-5, Iyy = Izz = m(3r^2+H^2)/12 = 7.2396e-5. -->
  <link name="wrist_roll_housing">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="7.8125e-5" ixy="0" ixz="0" iyy="7.2396e-5" iyz="0" izz="7.2396e-5"/>
    </inertial>
  </link>

  <!-- WRIST ROLL about x = the forearm's axis, at the end of the roll unit. -->
  <joint name="wrist_roll" type="revolute">
    <parent link="wrist_roll_housing"/>
    <child link="roll_flange"/>
    <origin xyz="0.04 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="5" velocity="4"/>
    <flex:actuator type="torque"/>
    <flex:angle_sensor name="wrist_roll_angle"/>
  </joint>

  <!-- Roll output flange: disc r = 0.03, thickness 0.02 about x, 0.1 kg, centre 0.01 m along x (as in the
       elbow-roll arm). Ixx = m r^2/2 = 4.5e-5, Iyy = Izz = m(3r^2+H^2)/12 = 2.5833e-5. -->
  <link name="roll_flange">
    <inertial>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="4.5e-5" ixy="0" ixz="0" iyy="2.5833e-5" iyz="0" izz="2.5833e-5"/>
    </inertial>
  </link>

  <!-- Wrist pitch about the flange's y, 0.02 m past the roll joint. -->
  <joint name="wrist_pitch" type="revolute">
    <parent link="roll_flange"/>
    <child link="wrist_housing"/>
    <origin xyz="0.02 0 0" rpy="0 0 0"/>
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
