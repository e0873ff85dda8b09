# ASuBot (Massey Ferguson MF 38-15SD garden tractor): what the URDF cannot hold.
# Wheelbase (1.20 m), track, tyre radii, mass (226 kg), CG and inertia, and
# the steering angle and rate limits (40 deg, 0.9 rad/s) come from asubot.urdf.
# Every number is an estimate; README.md ("ASuBot") says how each was made.
# The thesis' CG-shift study (a = a0 + dcg, 0-0.4 m backwards) is a study
# parameter, not part of this file; a0 = 1.20 - 0.520 = 0.680 m from the URDF.
name: asubot
model: dynamic_bicycle
urdf: asubot.urdf
steering:
  axle: front
  time_constant_s: 0.15   # Topcon AES-25 hand-wheel motor + column lag (estimate)
  dead_time_s: 0.0        # the thesis models none
drive:
  time_constant_s: 0.5    # retrofitted speed servo on the transmission (estimate)
  max_speed_mps: 2.5      # top forward speed of the class, ~9 km/h (estimate); thesis runs 1-2 m/s
  max_accel_mps2: 1.0     # servo force limit F <= m * 1.0 (estimate)
  dead_time_s: 0.0
tyres:
  friction: 0.7           # upper end of the thesis' 0.55-0.7 sweep (Wong 2008)
  # Per tyre, at the nominal static load (front 480 N, rear 628 N per tyre):
  # cornering stiffness C = k * Fz, k = 6 /rad front, 7 /rad rear (estimate for
  # small low-pressure turf tyres); vertical stiffness gives 6-7 mm deflection.
  front: {cornering_stiffness_n_per_rad: 2900, vertical_stiffness_n_per_m: 70000}
  rear:  {cornering_stiffness_n_per_rad: 4400, vertical_stiffness_n_per_m: 100000}
