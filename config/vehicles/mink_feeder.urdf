<?xml version="1.0"?>
<!-- Mink-feeding robot (thesis ch. 2, "Case Study: Animal Feeding System";
     the FixRobo robot of Conpleks Innovation): four wheels, front steering
     with equal left/right angles (trapezoid steering), rear drive through an
     open differential, encoders on the rear wheels and front kingpins, a
     fodder tank carrying up to 600 kg. Furrow models it as four_wheel.
     Frame: base_link at the rear-axle centre at axle height (0.2032 m above
     the ground), x forward, y left, z up.
     The thesis gives no dimensions or masses of the vehicle: EVERY number
     below is an estimate for a compact battery-electric feeding vehicle and
     is derived in config/vehicles/README.md (section "Mink feeder").
     This file holds the EMPTY vehicle (359 kg). The fodder (0-600 kg) is the
     payload in mink_feeder.yaml, not a link here. -->
<robot name="mink_feeder">
  <!-- Chassis: frame, traction batteries, electric drive motor and rear
       axle with open differential, steering actuator, controller,
       vision, RFID reader, IMU. 250 kg, CG 0.55 m ahead of and 0.22 m
       above the rear axle (0.423 m above ground).
       Inertia: solid box 1.6 x 0.7 x 0.5 m (x, y, z): ixx = m(y^2+z^2)/12 etc. -->
  <link name="base_link">
    <inertial>
      <origin xyz="0.55 0 0.22" rpy="0 0 0"/>
      <mass value="250"/>
      <inertia ixx="15.42" ixy="0" ixz="0" iyy="58.54" iyz="0" izz="63.54"/>
    </inertial>
    <collision>
      <origin xyz="0.55 0 0.22" rpy="0 0 0"/>
      <geometry><box size="1.6 0.7 0.5"/></geometry>
    </collision>
  </link>

  <!-- Empty fodder tank (shell, agitator): 45 kg. Inner volume 1.00 x 0.70 x
       0.86 m = 0.60 m^3 (600 kg of fodder at ~1000 kg/m^3), bottom 0.42 m
       above ground, centre 0.85 m above ground (z = 0.85 - 0.2032 =
       0.647 m), x from 0 to 1.0 m (centre 0.50 m). A solid-box inertia
       is used for the shell (it underestimates a thin shell's; negligible
       at vehicle scale).
       Inertia: solid box 1 x 0.7 x 0.86 m (x, y, z): ixx = m(y^2+z^2)/12 etc. -->
  <link name="fodder_tank">
    <inertial>
      <origin xyz="0.5 0 0.647" rpy="0 0 0"/>
      <mass value="45"/>
      <inertia ixx="4.611" ixy="0" ixz="0" iyy="6.523" iyz="0" izz="5.587"/>
    </inertial>
  </link>
  <joint name="fodder_tank_joint" type="fixed">
    <parent link="base_link"/><child link="fodder_tank"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <!-- Fodder pump and single-sided prismatic feeding arm, retracted, on the
       centreline (the thesis does not say which side): 30 kg, CG 1.05 m
       ahead of the rear axle, 0.85 m above ground.
       Inertia: solid box 0.4 x 0.6 x 0.4 m (x, y, z): ixx = m(y^2+z^2)/12 etc. -->
  <link name="feeding_arm">
    <inertial>
      <origin xyz="1.05 0 0.647" rpy="0 0 0"/>
      <mass value="30"/>
      <inertia ixx="1.3" ixy="0" ixz="0" iyy="0.8" iyz="0" izz="1.3"/>
    </inertial>
  </link>
  <joint name="feeding_arm_joint" type="fixed">
    <parent link="base_link"/><child link="feeding_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <!-- Rear axle: driven wheels.
       16x6.50-8 tyres: R0 = 16 in / 2 = 0.2032 m, width 6.50 in =
       0.1651 m, rim radius 4 in = 0.1016 m; tyre + rim 7 kg; track 0.80 m.
       Encoders on both rear wheels.
       Wheel inertia: thick-walled cylinder between the rim and tyre radii,
       iyy = m(R0^2+ri^2)/2, ixx = izz = m(3(R0^2+ri^2)+w^2)/12. -->
  <link name="rear_left_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="7"/>
      <inertia ixx="0.1062" ixy="0" ixz="0" iyy="0.1806" iyz="0" izz="0.1062"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.2032" length="0.1651"/></geometry>
    </collision>
  </link>
  <link name="rear_right_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="7"/>
      <inertia ixx="0.1062" ixy="0" ixz="0" iyy="0.1806" iyz="0" izz="0.1062"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.2032" length="0.1651"/></geometry>
    </collision>
  </link>
  <joint name="rear_left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="rear_left_wheel"/>
    <origin xyz="0 0.4 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="rear_right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="rear_right_wheel"/>
    <origin xyz="0 -0.4 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <!-- Front axle: steered knuckles (kingpins).
       Trapezoid steering: equal left/right angles.
       Limit +-35 deg (0.6109 rad), rate 25 deg/s (0.4363 rad/s) from an
       electric linear actuator. Kingpin encoders.
       Knuckle (stub axle, kingpin, steering arm): 3 kg, solid box
       0.1 x 0.08 x 0.18 m. -->
  <link name="front_left_knuckle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.0097" ixy="0" ixz="0" iyy="0.0106" iyz="0" izz="0.0041"/>
    </inertial>
  </link>
  <link name="front_right_knuckle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.0097" ixy="0" ixz="0" iyy="0.0106" iyz="0" izz="0.0041"/>
    </inertial>
  </link>
  <joint name="front_left_steer_joint" type="revolute">
    <parent link="base_link"/><child link="front_left_knuckle"/>
    <origin xyz="1.2 0.32 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6109" upper="0.6109" effort="400" velocity="0.4363"/>
  </joint>
  <joint name="front_right_steer_joint" type="revolute">
    <parent link="base_link"/><child link="front_right_knuckle"/>
    <origin xyz="1.2 -0.32 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6109" upper="0.6109" effort="400" velocity="0.4363"/>
  </joint>

  <!-- Front wheels.
       Same 16x6.50-8 tyres as the rear (R0 0.2032 m), track 0.80 m. -->
  <link name="front_left_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="7"/>
      <inertia ixx="0.1062" ixy="0" ixz="0" iyy="0.1806" iyz="0" izz="0.1062"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.2032" length="0.1651"/></geometry>
    </collision>
  </link>
  <link name="front_right_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="7"/>
      <inertia ixx="0.1062" ixy="0" ixz="0" iyy="0.1806" iyz="0" izz="0.1062"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.2032" length="0.1651"/></geometry>
    </collision>
  </link>
  <joint name="front_left_wheel_joint" type="continuous">
    <parent link="front_left_knuckle"/><child link="front_left_wheel"/>
    <origin xyz="0 0.08 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="front_right_wheel_joint" type="continuous">
    <parent link="front_right_knuckle"/><child link="front_right_wheel"/>
    <origin xyz="0 -0.08 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
</robot>
