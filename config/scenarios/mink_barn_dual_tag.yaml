# A barn layout not in the thesis (issue 16 item 7): 16 cages, a tag every
# 2.5 m, the two readers 1.0 m apart, and a bulk drain of 8 kg/s along the
# row at 0.25 m/s, so that the tank falls from 600 kg to about 60 kg within
# 16 m and the rear tyres' effective rolling radius grows by about 4.3 mm:
# 80 kg (0.64 mm of radius) between two tags. The odometry takes its radius
# from the dual-tag estimate (readers 0 and 1), which follows the payload
# the controller books (controller.localization.dual_tag.load_model).
# summary.json reports the RMS error after the first three tags and the
# 2-sigma coverage of the estimate ("wheel_radius"). The sweep over drain,
# tag and reader spacing is config/studies/mink_radius_load_sweep.yaml.
name: mink_barn_dual_tag
vehicle: ../vehicles/mink_feeder.yaml
payload:
  initial_mass_kg: 600
initial_pose: {x_m: -8.0, y_m: 0.8, yaw_deg: 0.0}

world:
  cage_row:
    origin: [0.0, 0.0]      # the wall line, cages along +x on the right
    angle_deg: 0.0
    num_cages: 16
    cage_length_m: 1.0
    placement_length_m: 0.3
    portion_kg: 0.15
    tag_spacing_m: 2.5
    tag_offset_m: 0.8       # tags on the lane's centre line
    lane_entry_m: 3.0       # door poles 3 m before the first cage
    door_pole_gap_m: 1.4

pose_sensor:
  period_s: 0.05            # fitted but unused: the controller uses its EKF

sensors:
  imu:
    period_s: 0.01
    rate_noise_radps: 0.002
    bias_random_walk_radps_per_sqrt_s: 0.0002
  encoders:
    period_s: 0.02
    counts_per_revolution: 1024
    steer_resolution_rad: 0.002
  tag_readers:
    - {mount_offset: [0.6, 0.0], zone: ellipse, half_length_m: 0.05, half_width_m: 0.15, poll_period_s: 0.02}
    - {mount_offset: [-0.4, 0.0], zone: ellipse, half_length_m: 0.05, half_width_m: 0.15, poll_period_s: 0.02}
  vision:
    period_s: 0.1
    mount_offset: [0.8, 0.0]
    max_range_m: 10.0
    half_fov_deg: 35
    range_noise_m: 0.03
    bearing_noise_deg: 0.5
    wall_distance_noise_m: 0.01
    wall_angle_noise_deg: 0.5

controller:
  type: ekf_heading_error
  period_s: 0.05
  lookahead_m: 0.8
  heading_gain: 1.0
  cruise_speed_mps: 0.25
  goal_tolerance_m: 0.1
  # The feeding sequence on the EKF estimate: stop 0.5 m before the first
  # cage to deploy the arm, feed each cage's portion over its placement
  # area at <= 0.25 m/s, stop after the last cage to retract.
  feeding:
    outlet_offset: [0.3, -0.75]   # outlet over the cages, right of the body
    dispense_rate_kgps: 0.5
    arm_deploy_time_s: 3.0
    arm_retract_time_s: 3.0
    feeding_speed_mps: 0.25
    tolerance_m: 0.08
    bulk_rate_kgps: 8.0       # drains the tank along the row: 600 -> ~60 kg
  localization:
    wheel_radius_m: 0.1984
    radius_mode: dual_tag     # the dual-tag-reader estimate once it has one
    initial_position_sigma_m: 0.05
    initial_yaw_sigma_deg: 2.0
    speed_noise_mps: 0.03

route:
  waypoints:
    - [-8.0, 0.8]
    - [-3.0, 0.8]
    - [16.0, 0.8]
    - [19.0, 0.8]

simulation:
  duration_s: 200
  seed: 1
  log_period_s: 0.1
  integrator:
    # The four-wheel model is stiff at feeding speed: its lateral tyre
    # dynamics have eigenvalues near -1300 and -570 1/s at 0.25 m/s, which
    # would hold an explicit method to 2.5 ms steps. ROS34PW2 (L-stable,
    # exact Jacobian) takes about one step per 50 ms control tick.
    method: ros34pw2
    rel_tol: 1.0e-6
    abs_tol: 1.0e-6   # m, rad, m/s, kg: far below what any metric resolves
    max_step_s: 0.05
