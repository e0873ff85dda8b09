# Mink-feeding robot with feeding arm(s) (single_prismatic; config/vehicles/README.md, "Feeding arms"): mink_feeder.yaml with its arm URDF.
# Wheelbase (1.20 m), tracks (0.80 m), tyre radii (0.2032 m), the EMPTY mass
# (359 kg), its CG and inertia, and the steering limits (35 deg, 25 deg/s)
# come from mink_feeder.urdf. The fodder is the payload below.
# Every number is an estimate unless marked "thesis"; README.md ("Mink feeder")
# says how each was made.
name: mink_feeder_arm_single_prismatic
model: four_wheel
urdf: mink_feeder_arm_single_prismatic.urdf
steering:
  axle: front
  time_constant_s: 0.2    # electric linear steering actuator (estimate)
  dead_time_s: 0.0
  ackermann: false        # thesis: trapezoid steering, equal left/right angles
drive:
  time_constant_s: 0.3    # electric rear drive through an open differential (estimate)
  max_speed_mps: 0.25     # thesis: at most 0.25 m/s (ISO 10218)
  max_accel_mps2: 0.25    # servo force limit F <= m * 0.25 (estimate)
  dead_time_s: 0.0
tyres:
  friction: 0.5           # middle of the thesis test set {0.3, 0.5, 0.7}
  # Per tyre (16x6.50-8). Cornering stiffness C = 6/rad * Fz at the thesis'
  # mean load of 300 kg (front 1494 N, rear 1738 N per tyre; estimate).
  # Vertical stiffness k_z = 120 kN/m: with R_e = R0 - Fz/(3 k_z) the rear
  # effective radius falls from 0.20076 m (empty) to 0.19599 m (600 kg).
  front: {cornering_stiffness_n_per_rad: 9000, vertical_stiffness_n_per_m: 120000}
  rear:  {cornering_stiffness_n_per_rad: 10400, vertical_stiffness_n_per_m: 120000}
roll:
  stiffness_nm_per_rad: 76800  # K_r = 2 axles * k_z T^2 / 2 = 120000 * 0.80^2 (no suspension)
  damping_nms_per_rad: 1300    # roll damping ratio ~0.22 full, ~0.37 empty, roll inertia about the CG (estimate)
payload:
  max_mass_kg: 600        # thesis: tank up to 600 kg in the study
  cg_x_m: 0.50            # fodder CG 0.50 m ahead of the rear axle (tank centre)
  cg_z_m: 0.85            # fodder CG height above ground, full tank (estimate)
  initial_mass_kg: 600    # a feeding run starts with a full tank
arms:
  prismatic_acceleration_mps2: 0.5   # estimate: 0.2 m/s reached in 0.4 s
