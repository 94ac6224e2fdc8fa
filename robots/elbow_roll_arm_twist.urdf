<?xml version="1.0"?>
<!--
  The elbow-roll arm of robots/elbow_roll_arm.urdf (every body, joint and number as there; its comments
  explain them) with both tubes twisting: St-Venant torsion with 1 twist mode per tube (docs/model.md §9),
  aluminium G = 26 GPa, the sections' torsion constants as given, 1 % damping on the twist modes too.

  The elbow roll turns the forearm about its own axis, so its acceleration drives the forearm's twist
  directly, and every body mounted on a tube (the elbow housing on the upper arm's tip, the wrist on the
  forearm's) turns with the tube's twist at its station. The twist shapes use the default loaded basis: each
  tube's tip carries the rotary inertia about its axis of everything outboard, at the reference pose.
  Compare the two files to see what torsion changes (docs/urdf-extension.md, `modes_t`).
-->
<robot name="elbow_roll_arm_twist" xmlns:flex="urn:flexrobot:urdf:1">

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
      <inertia ixx="3.69198e-5" ixy="0" ixz="0" iyy="0.003777187500000001" iyz="0" izz="0.003777187500000001"/>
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
    <flex:beam length="0.5" modes="2" modes_t="1">
      <flex:material youngs_modulus="70e9" density="2700" shear_modulus="26e9"/>
      <flex:section area="1.3430e-4" i_y="1.3674e-8" i_z="1.3674e-8" torsion="2.7347e-8"/>
      <flex:damping w="0.01" v="0.01" t="0.01"/>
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
      <inertia ixx="2.26190475e-5" ixy="0" ixz="0" iyy="0.0025833937500000003" iyz="0" izz="0.0025833937500000003"/>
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
    <flex:beam length="0.45" modes="2" modes_t="1">
      <flex:material youngs_modulus="70e9" density="2700" shear_modulus="26e9"/>
      <flex:section area="1.26e-4" i_y="1.4067e-8" i_z="4.5495e-9" torsion="1.0574e-8"/>
      <flex:damping w="0.01" v="0.01" t="0.01"/>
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
