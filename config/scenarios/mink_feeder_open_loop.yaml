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
    # The four-wheel model is stiff at feeding speed: its lateral tyre
    # dynamics have eigenvalues near -1300 and -570 1/s at 0.25 m/s, which
    # would hold an explicit method to 2.5 ms steps. ROS34PW2 (L-stable,
    # exact Jacobian) takes about one step per 50 ms control tick.
    method: ros34pw2
    rel_tol: 1.0e-7
    abs_tol: 1.0e-6   # m, rad, m/s, kg: far below what any metric resolves
    max_step_s: 0.05
