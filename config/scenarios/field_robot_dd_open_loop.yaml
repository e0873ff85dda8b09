# The skid-steer field robot (differential drive) driven open loop by its
# side speeds; turning makes its wheels slide sideways against the skid
# friction, so it turns less than the ideal (s_R - s_L) / T.
name: field_robot_dd_open_loop
vehicle: ../vehicles/field_robot_dd.yaml
pose_sensor:
  period_s: 0.05
controller:
  type: playback
  commands: data/field_robot_dd_commands.csv
simulation:
  duration_s: 22
  log_period_s: 0.05
  integrator:
    rel_tol: 1.0e-7
    abs_tol: 1.0e-9
    max_step_s: 0.05
