# The ASuBot garden tractor (dynamic bicycle) driven open loop by recorded
# commands, crossing from dry ground (mu from the vehicle file) onto a wet
# patch (mu 0.3): the friction switches at the located crossing of each
# axle.
name: asubot_open_loop
vehicle: ../vehicles/asubot.yaml
pose_sensor:
  period_s: 0.05
terrain:
  regions:
    - name: wet_grass
      friction: 0.3
      polygon: [[-20.0, 12.0], [40.0, 12.0], [40.0, 40.0], [-20.0, 40.0]]
controller:
  type: playback
  commands: data/asubot_commands.csv
simulation:
  duration_s: 35
  log_period_s: 0.05
  integrator:
    rel_tol: 1.0e-6
    abs_tol: 1.0e-9
    max_step_s: 0.05
