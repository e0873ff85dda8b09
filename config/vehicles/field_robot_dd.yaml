# Small four-wheel skid-steer field robot: what the URDF cannot hold.
# Wheelbase (0.40 m), track (0.50 m), wheel radius (0.15 m), mass (50 kg),
# CG and inertia come from field_robot_dd.urdf. No steering: it turns by a
# left/right wheel speed difference. Not a thesis vehicle; every number is an
# estimate, see README.md ("Skid-steer field robot").
name: field_robot_dd
model: differential_drive
urdf: field_robot_dd.urdf
drive:
  time_constant_s: 0.15   # wheel speed servos, 24-48 V hub/gear motors (estimate)
  max_speed_mps: 1.5      # vehicle speed limit (estimate)
  max_accel_mps2: 1.0     # servo force limit F <= m * 1.0 (estimate)
  dead_time_s: 0.0
tyres:
  friction: 0.7           # longitudinal, same default as the ASuBot
  # front/rear = front and rear wheel pair of each side. Per tyre, at
  # Fz = 50 kg * 9.81 / 4 = 123 N: C = 8/rad * Fz (estimate); k_z gives 3 mm deflection.
  front: {cornering_stiffness_n_per_rad: 1000, vertical_stiffness_n_per_m: 40000}
  rear:  {cornering_stiffness_n_per_rad: 1000, vertical_stiffness_n_per_m: 40000}
skid:
  lateral_friction: 0.5   # sideways sliding while turning (estimate; identify from a pivot test)
