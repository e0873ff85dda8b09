<?xml version="1.0"?>
<!-- ASuBot: Massey Ferguson MF 38-15SD garden (lawn) tractor retrofitted as
     a robot (thesis ch. 3, "Exploring Controller Solutions"). Front-axle
     steering, rear-wheel drive; Furrow models it as a dynamic bicycle.
     Frame: base_link at the rear-axle centre at axle height (0.254 m above
     the ground), x forward, y left, z up.
     The thesis gives no dimensions or masses: EVERY number below is an
     estimate for a 38-inch-deck, 15 hp lawn tractor of this class and is
     derived in config/vehicles/README.md (section "ASuBot").
     Tyres: front 15x6.00-6, rear 20x8.00-8 (usual sizes for the class).
     Mass: tractor 191 kg (body 165 + wheels 23 + knuckles 3) plus 35 kg of
     robot equipment = 226 kg. -->
<robot name="asubot_mf38_15sd">
  <!-- Tractor body without wheels, knuckles or mower deck: frame, engine
       (front), transaxle (rear), seat, bonnet, fuel. 165 kg, CG 0.565 m
       ahead of the rear axle and 0.18 m above it (0.434 m above ground).
       Inertia: solid box 1.4 x 0.7 x 0.6 m (x, y, z): ixx = m(y^2+z^2)/12 etc. -->
  <link name="base_link">
    <inertial>
      <origin xyz="0.565 0 0.18" rpy="0 0 0"/>
      <mass value="165"/>
      <inertia ixx="11.69" ixy="0" ixz="0" iyy="31.9" iyz="0" izz="33.69"/>
    </inertial>
    <collision>
      <origin xyz="0.565 0 0.18" rpy="0 0 0"/>
      <geometry><box size="1.4 0.7 0.6"/></geometry>
    </collision>
  </link>

  <!-- Robot equipment, lumped: Topcon AES-25 steering-wheel motor, FroboMind
       computer (under the seat), SICK LMS111 laser and row camera with
       mounts, extra battery, load-displacement mechanism frame. 35 kg
       (estimate), CG 0.35 m ahead of and 0.25 m above the rear axle.
       Inertia: solid box 1 x 0.5 x 0.4 m (x, y, z): ixx = m(y^2+z^2)/12 etc. -->
  <link name="robot_equipment">
    <inertial>
      <origin xyz="0.35 0 0.25" rpy="0 0 0"/>
      <mass value="35"/>
      <inertia ixx="1.196" ixy="0" ixz="0" iyy="3.383" iyz="0" izz="3.646"/>
    </inertial>
  </link>
  <joint name="robot_equipment_joint" type="fixed">
    <parent link="base_link"/><child link="robot_equipment"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <!-- Rear axle: driven wheels.
       20x8.00-8 turf tyres: R0 = 20 in / 2 = 0.254 m, width 8.00 in =
       0.2032 m, rim radius 4 in = 0.1016 m; tyre + rim 8 kg; track 0.74 m.
       Wheel inertia: thick-walled cylinder between the rim and tyre radii,
       iyy = m(R0^2+ri^2)/2, ixx = izz = m(3(R0^2+ri^2)+w^2)/12. -->
  <link name="rear_left_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.1772" ixy="0" ixz="0" iyy="0.2994" iyz="0" izz="0.1772"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.254" length="0.2032"/></geometry>
    </collision>
  </link>
  <link name="rear_right_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.1772" ixy="0" ixz="0" iyy="0.2994" iyz="0" izz="0.1772"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.254" length="0.2032"/></geometry>
    </collision>
  </link>
  <joint name="rear_left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="rear_left_wheel"/>
    <origin xyz="0 0.37 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="rear_right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="rear_right_wheel"/>
    <origin xyz="0 -0.37 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <!-- Front axle: steered knuckles (kingpins).
       Limit +-40 deg (0.6981 rad), steer rate 0.9 rad/s
       (AES-25 turning the hand wheel, ~1.5 hand-wheel turns lock to lock).
       Front wheel centres are 0.254 - 0.1905 = 0.0635 m below the rear axle.
       Knuckle (stub axle, kingpin, steering arm): 1.5 kg, solid box
       0.08 x 0.06 x 0.15 m. -->
  <link name="front_left_knuckle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.003262" ixy="0" ixz="0" iyy="0.003612" iyz="0" izz="0.00125"/>
    </inertial>
  </link>
  <link name="front_right_knuckle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.003262" ixy="0" ixz="0" iyy="0.003612" iyz="0" izz="0.00125"/>
    </inertial>
  </link>
  <joint name="front_left_steer_joint" type="revolute">
    <parent link="base_link"/><child link="front_left_knuckle"/>
    <origin xyz="1.2 0.3 -0.0635" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6981" upper="0.6981" effort="150" velocity="0.9"/>
  </joint>
  <joint name="front_right_steer_joint" type="revolute">
    <parent link="base_link"/><child link="front_right_knuckle"/>
    <origin xyz="1.2 -0.3 -0.0635" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6981" upper="0.6981" effort="150" velocity="0.9"/>
  </joint>

  <!-- Front wheels.
       15x6.00-6 turf tyres: R0 = 15 in / 2 = 0.1905 m, width 6.00 in =
       0.1524 m, rim radius 3 in = 0.0762 m; tyre + rim 3.5 kg; track 0.72 m. -->
  <link name="front_left_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.04361" ixy="0" ixz="0" iyy="0.07367" iyz="0" izz="0.04361"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.1905" length="0.1524"/></geometry>
    </collision>
  </link>
  <link name="front_right_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.04361" ixy="0" ixz="0" iyy="0.07367" iyz="0" izz="0.04361"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.1905" length="0.1524"/></geometry>
    </collision>
  </link>
  <joint name="front_left_wheel_joint" type="continuous">
    <parent link="front_left_knuckle"/><child link="front_left_wheel"/>
    <origin xyz="0 0.06 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="front_right_wheel_joint" type="continuous">
    <parent link="front_right_knuckle"/><child link="front_right_wheel"/>
    <origin xyz="0 -0.06 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
</robot>
