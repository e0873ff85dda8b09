# Coverage of a virtual field by the LEGO micro-tractor (thesis, LEGO test
# platform): back-and-forth passes at 0 deg with a 0.250 m working width,
# bulb turns in a four-pass headland (the passes are closer than the
# tractor's 0.62 m turning diameter), then the headland passes. summary.json
# reports the thesis' coverage measures: worked, overlapped and missed
# area, non-working distance and operational time.
name: lego_coverage
vehicle: ../vehicles/lego_nxt.yaml
pose_sensor:
  period_s: 0.05
controller:
  type: path_tracker
  method: pure_pursuit
  period_s: 0.05
  lookahead_m: 0.25
  cruise_speed_mps: 0.20
  max_accel_mps2: 0.5
  goal_tolerance_m: 0.05
route:
  coverage:
    field: [[0.0, 0.0], [8.0, 0.0], [8.0, 3.0], [0.0, 3.0]]
    working_width_m: 0.25
    driving_angle_deg: 0.0
    headland_passes: 4
    turn_radius_m: 0.35
initial_pose: {x_m: 1.0, y_m: 1.125, yaw_deg: 0.0}
simulation:
  duration_s: 900
  seed: 1
  log_period_s: 0.05
  integrator:
    rel_tol: 1.0e-6
    abs_tol: 1.0e-9
    max_step_s: 0.05
