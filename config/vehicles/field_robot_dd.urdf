<?xml version="1.0"?>
<!-- Small four-wheel skid-steer (differential-drive) field robot. Not from
     the thesis: a generic ~50 kg research platform of the kind used for
     field scouting, included as Furrow's differential_drive example.
     Two wheels per side on continuous joints; the two wheels of a side are
     driven together. No steering joints: it turns by a left/right speed
     difference, the tyres skidding sideways (skid.lateral_friction in the
     YAML). Front and rear wheel pairs are told apart by x only.
     Frame: base_link at the rear-axle centre at axle height (0.15 m above
     the ground), x forward, y left, z up. The geometric centre (the nominal
     centre of rotation when turning on the spot) is at x = 0.20 m.
     Every number is an estimate, derived in config/vehicles/README.md. -->
<robot name="field_robot_dd">
  <!-- Chassis with four hub/gear motors, batteries (~10 kg), computer and
       sensors: 42 kg, CG at the geometric centre x = 0.20 m, 0.10 m above
       the axles (0.25 m above ground).
       Inertia: solid box 0.7 x 0.4 x 0.25 m (x, y, z): ixx = m(y^2+z^2)/12 etc. -->
  <link name="base_link">
    <inertial>
      <origin xyz="0.2 0 0.1" rpy="0 0 0"/>
      <mass value="42"/>
      <inertia ixx="0.7788" ixy="0" ixz="0" iyy="1.934" iyz="0" izz="2.275"/>
    </inertial>
    <collision>
      <origin xyz="0.2 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.7 0.4 0.25"/></geometry>
    </collision>
  </link>

  <!-- Wheels: 300 mm x 80 mm pneumatic, R0 = 0.15 m, rim radius 0.05 m,
       2.0 kg each. Wheelbase 0.40 m, track 0.50 m.
       Wheel inertia: thick-walled cylinder, iyy = m(R0^2+ri^2)/2,
       ixx = izz = m(3(R0^2+ri^2)+w^2)/12. -->
  <link name="rear_left_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.01357" ixy="0" ixz="0" iyy="0.025" iyz="0" izz="0.01357"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.15" length="0.08"/></geometry>
    </collision>
  </link>
  <link name="rear_right_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.01357" ixy="0" ixz="0" iyy="0.025" iyz="0" izz="0.01357"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.15" length="0.08"/></geometry>
    </collision>
  </link>
  <link name="front_left_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.01357" ixy="0" ixz="0" iyy="0.025" iyz="0" izz="0.01357"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.15" length="0.08"/></geometry>
    </collision>
  </link>
  <link name="front_right_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.01357" ixy="0" ixz="0" iyy="0.025" iyz="0" izz="0.01357"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.15" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="rear_left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="rear_left_wheel"/>
    <origin xyz="0 0.25 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="rear_right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="rear_right_wheel"/>
    <origin xyz="0 -0.25 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="front_left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="front_left_wheel"/>
    <origin xyz="0.4 0.25 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="front_right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="front_right_wheel"/>
    <origin xyz="0.4 -0.25 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
</robot>
