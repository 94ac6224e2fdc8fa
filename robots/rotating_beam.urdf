<?xml version="1.0"?>
<!--
  A uniform cantilever beam clamped to a driven hub: the classic spin-up benchmark of
    T. R. Kane, R. R. Ryan and A. K. Banerjee, "Dynamics of a cantilever beam attached to a moving base",
    J. Guidance, Control, and Dynamics 10(2), 139-151, 1987.
  The benchmark prescribes the hub's angle theta(t) (spin-up to Omega_s in T_s = 15 s, e.g.
  Omega_s = 4 rad/s or 6 rad/s, no gravity) and compares tip deflections; a model that linearises away the
  foreshortening terms diverges in this manoeuvre (docs/model.md section 6.9). The manoeuvre and g = 0 belong to
  the simulation set-up, not to this file.

  Beam data (KRB 1987, as reproduced in the rotating-beam literature):
    length L = 10 m, E = 7e10 Pa, A = 4e-4 m^2, I = 2e-7 m^4 (E*I = 1.4e4 N m^2, E*A = 2.8e7 N),
    mass per length rho*A = 1.2 kg/m, i.e. density rho = 1.2 / 4e-4 = 3000 kg/m^3.
  NOTE on a variant of these data: L = 8 m with density 2.7667e3 kg/m^3 "so that rho*A = 1.2 kg/m with
  A = 4e-4 m^2". Those numbers contradict each other (2766.7 * 4e-4 = 1.107 kg/m) and
  seem to mix in another rotating-beam benchmark (an 8 m beam of density 2766.67 kg/m^3 with a different
  section appears elsewhere in the flexible-multibody literature). This file keeps the KRB beam: rho*A = 1.2 kg/m exactly (density 3000) and L = 10 m.
  To get an 8 m beam instead, change only flex:beam length.
  The section is an idealised one (I_y = I_z = 2e-7 m^4 with A = 4e-4 m^2 is no real solid shape), so it is
  given as flex:section; both planes have the same stiffness. No torsion constant (torsion is not modelled).

  Derived numbers (clamped-free, non-rotating): beam mass 12 kg; f_1 = 0.604 Hz, f_2 = 3.79 Hz in both
  planes; beam inertia about the hub axis J_0 = rho*A*L^3/3 = 400 kg m^2.
  modes = 4 clamped-free modes in each plane, no correction shapes (the tip carries nothing). No damping (the benchmark is undamped; flex:damping defaults to 0).
-->
<robot name="rotating_beam" xmlns:flex="urn:flexrobot:urdf:1">

  <!-- World-fixed root. -->
  <link name="base"/>

  <!--
    Hub: small and rigid, assumed (KRB prescribe the hub motion, so its inertia does not enter the
    benchmark result): a 0.5 kg disc of radius 0.05 m and thickness 0.02 m on the axis,
    Izz = 6.25e-4, Ixx = Iyy = 3.2917e-4 kg m^2 (about 1.6e-6 of the beam's J_0).
  -->
  <link name="hub">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="3.2917e-4" ixy="0" ixz="0" iyy="3.2917e-4" iyz="0" izz="6.25e-4"/>
    </inertial>
  </link>

  <!-- The driven hub axis: vertical z, an ideal torque source (the benchmark drives it with a prescribed
       angle; flexrobot can prescribe theta(t) or apply a torque). -->
  <joint name="hub_joint" type="continuous">
    <parent link="base"/>
    <child link="hub"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <flex:actuator type="torque"/>
  </joint>

  <!-- Clamp: hub offset 0 (KRB's beam is clamped on the axis), no roll. -->
  <joint name="clamp" type="fixed">
    <parent link="hub"/>
    <child link="beam"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <!-- The beam: its mass is the distributed rho*A of flex:beam; its <inertial> is the beam's rigid limit. -->
  <link name="beam">
    <!-- Viewers' box: the idealised section's radii of gyration, sqrt(12 I/A) = 0.0775 m each way. -->
    <inertial>
      <origin xyz="5.0 0 0" rpy="0 0 0"/>
      <mass value="12.0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="100.0" iyz="0" izz="100.0"/>
    </inertial>
    <visual>
      <origin xyz="5 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="10 0.0775 0.0775"/>
      </geometry>
    </visual>
    <collision>
      <origin xyz="5 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="10 0.0775 0.0775"/>
      </geometry>
    </collision>
    <flex:beam length="10" modes="4" basis="clamped-free" corrections="none">
      <flex:material youngs_modulus="7e10" density="3000"/>
      <flex:section area="4e-4" i_y="2e-7" i_z="2e-7"/>
    </flex:beam>
  </link>
</robot>
