# The ASuBot evaluation route (thesis, ch. 2 "Case Study: Common
# Agricultural Ground-vehicle Platforms"): one loop with straights in
# opposite directions, anticlockwise turns at both ends, and two lane
# changes (each a clockwise and an anticlockwise arc) on the return
# straight. The thesis' heading-error tracker (method 1) steers, a locked
# component; the CG shift and the speed are the design parameters its
# study varies (CG 0-0.4 m back, 1-2 m/s; viable when max XTE <= 0.3 m).
name: asubot_route
vehicle: ../vehicles/asubot.yaml
cg_shift_back_m: 0.0
initial_pose: {x_m: 0.0, y_m: 0.0, yaw_deg: 0.0}
pose_sensor:
  period_s: 0.05
controller:
  type: heading_error
  period_s: 0.05
  lookahead_m: 2.0
  heading_gain: 1.0
  cruise_speed_mps: 1.5
  goal_tolerance_m: 0.3
route:
  start: [0.0, 0.0]
  heading_deg: 0.0
  elements:
    - line_m: 30.0
    - arc: {radius_m: 8.0, sweep_deg: 180, turn: left}
    - line_m: 8.0
    - arc: {radius_m: 10.0, sweep_deg: 30, turn: right}   # lane change 1
    - arc: {radius_m: 10.0, sweep_deg: 30, turn: left}
    - line_m: 4.0
    - arc: {radius_m: 10.0, sweep_deg: 30, turn: left}    # lane change 2
    - arc: {radius_m: 10.0, sweep_deg: 30, turn: right}
    - line_m: 2.0
    - arc: {radius_m: 8.0, sweep_deg: 180, turn: left}
    - line_m: 4.0                                         # back at the start
simulation:
  duration_s: 200
  seed: 1
  log_period_s: 0.05
  integrator:
    rel_tol: 1.0e-5
    abs_tol: 1.0e-6   # m, rad, m/s: far below what any metric resolves
    max_step_s: 0.05
