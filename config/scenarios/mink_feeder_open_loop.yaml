# The mink-feeding robot (four-wheel model with roll, load transfer and a
# payload) driven open loop along a cage row, dispensing 60 kg of fodder in
# three portions from a full 600 kg tank: the mass, the wheel loads and the
# rear rolling radius follow the payload (trace columns mass, payload,
# rear_*_radius).
name: mink_feeder_open_loop
vehicle: ../vehicles/mink_feeder.yaml
payload:
  initial_mass_kg: 600
pose_sensor:
  period_s: 0.05
controller:
  type: playback
  commands: data/mink_feeder_commands.csv
simulation:
  duration_s: 65
  log_period_s: 0.1
  integrator:
    rel_tol: 1.0e-7
    abs_tol: 1.0e-9
    max_step_s: 0.05
