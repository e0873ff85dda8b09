# Open-loop playback and model validation: the LEGO micro-tractor driven by
# recorded commands (no controller), its path compared with a recorded one.
# The "recording" here is synthetic: an independent RK4 implementation of
# the same kinematic bicycle (scripts/make_reference_path.py), so the
# reported error measures the agreement of two implementations.
name: lego_open_loop
vehicle: ../vehicles/lego_nxt.yaml
pose_sensor:
  period_s: 0.05
controller:
  type: playback
  commands: data/lego_commands.csv
simulation:
  duration_s: 23
  log_period_s: 0.05
  integrator:
    rel_tol: 1.0e-8
    abs_tol: 1.0e-10
    max_step_s: 0.05
validation:
  recorded_path: data/lego_reference_path.csv
