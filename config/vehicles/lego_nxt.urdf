<?xml version="1.0"?>
<!-- LEGO Mindstorms NXT micro-tractor (about 1:14 scale): rear-wheel drive,
     front-axle steering. Frame: base_link at the rear-axle centre, x forward,
     y left, z up. Furrow reads the wheelbase from the wheel joints, the rear
     wheel radius from the rear wheel cylinders, the mass from the links and
     the steering limits from the steering joints' <limit>. -->
<robot name="lego_nxt_tractor">
  <link name="base_link">
    <inertial>
      <origin xyz="0.07 0 0.05"/>
      <mass value="0.62"/>
      <inertia ixx="0.0012" ixy="0" ixz="0" iyy="0.0030" iyz="0" izz="0.0034"/>
    </inertial>
    <collision>
      <origin xyz="0.07 0 0.06"/>
      <geometry><box size="0.24 0.11 0.08"/></geometry>
    </collision>
  </link>

  <!-- Rear axle: driven wheels, 81.6 mm diameter tyres. -->
  <link name="rear_left_wheel">
    <inertial><mass value="0.06"/>
      <inertia ixx="3e-5" ixy="0" ixz="0" iyy="5e-5" iyz="0" izz="3e-5"/></inertial>
    <collision><origin rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0408" length="0.038"/></geometry></collision>
  </link>
  <link name="rear_right_wheel">
    <inertial><mass value="0.06"/>
      <inertia ixx="3e-5" ixy="0" ixz="0" iyy="5e-5" iyz="0" izz="3e-5"/></inertial>
    <collision><origin rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0408" length="0.038"/></geometry></collision>
  </link>
  <joint name="rear_left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="rear_left_wheel"/>
    <origin xyz="0 0.065 0"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="rear_right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="rear_right_wheel"/>
    <origin xyz="0 -0.065 0"/><axis xyz="0 1 0"/>
  </joint>

  <!-- Front axle: steered knuckles, 30 degrees either way, 2 rad/s servo. -->
  <link name="front_left_knuckle">
    <inertial><mass value="0.02"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
  </link>
  <link name="front_right_knuckle">
    <inertial><mass value="0.02"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
  </link>
  <joint name="front_left_steer_joint" type="revolute">
    <parent link="base_link"/><child link="front_left_knuckle"/>
    <origin xyz="0.18 0.055 -0.012"/><axis xyz="0 0 1"/>
    <limit lower="-0.5236" upper="0.5236" effort="0.3" velocity="2.0"/>
  </joint>
  <joint name="front_right_steer_joint" type="revolute">
    <parent link="base_link"/><child link="front_right_knuckle"/>
    <origin xyz="0.18 -0.055 -0.012"/><axis xyz="0 0 1"/>
    <limit lower="-0.5236" upper="0.5236" effort="0.3" velocity="2.0"/>
  </joint>
  <link name="front_left_wheel">
    <inertial><mass value="0.03"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="2e-5" iyz="0" izz="1e-5"/></inertial>
    <collision><origin rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0288" length="0.026"/></geometry></collision>
  </link>
  <link name="front_right_wheel">
    <inertial><mass value="0.03"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="2e-5" iyz="0" izz="1e-5"/></inertial>
    <collision><origin rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.0288" length="0.026"/></geometry></collision>
  </link>
  <joint name="front_left_wheel_joint" type="continuous">
    <parent link="front_left_knuckle"/><child link="front_left_wheel"/>
    <origin xyz="0 0.015 0"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="front_right_wheel_joint" type="continuous">
    <parent link="front_right_knuckle"/><child link="front_right_wheel"/>
    <origin xyz="0 -0.015 0"/><axis xyz="0 1 0"/>
  </joint>
</robot>
