# The mink-feeding robot with feeding arms (the thesis' contribution 6) in a
# double-sided barn: 20 cages either side of the lane, the left row's tops
# 0.15 m higher. The vehicle is the double-sided prismatic candidate (two
# arms half a cage apart, one pump); config/studies/mink_feeding_arms.yaml
# compares it with the other three. Everything else is mink_feeding.yaml:
# steered by the heading-error tracker on its EKF estimate. The EKF predicts
# with the rear wheel encoders and the IMU, and corrects with the door poles
# seen by the camera, the side wall inside the feeding area and the RFID
# tags under its two readers. Its odometry assumes the thesis' "Static"
# rolling radius, the mean of the empty (0.2008 m) and full (0.1960 m)
# effective radii, so with the full tank it reads about 1.2 % long.
# summary.json reports the localisation error against the true pose, the
# feeding measures b_tot and b_suc over both rows, and the collision checks
# of the body and the arm links against cages, walls and door poles.
name: mink_feeding_arms
vehicle: ../vehicles/mink_feeder_arm_double_prismatic.yaml
payload:
  initial_mass_kg: 600
initial_pose: {x_m: -8.0, y_m: 0.8, yaw_deg: 0.0}

world:
  cage_row:
    origin: [0.0, 0.0]      # the wall line, cages along +x on the right
    angle_deg: 0.0
    num_cages: 20
    cage_length_m: 1.0
    placement_length_m: 0.3
    portion_kg: 0.15
    tag_spacing_m: 2.0
    tag_offset_m: 0.8       # tags on the lane's centre line
    lane_entry_m: 3.0       # door poles 3 m before the first cage
    lane_exit_m: 1.5        # and 1.5 m after the last: the arms retract first
    door_pole_gap_m: 1.4
    cage_height_m: 0.9      # the right-hand row's cage tops
    double_sided: true      # a second row on the left, fronts 1.6 m apart
    second_row_cage_height_m: 1.05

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
    - {mount_offset: [-0.3, 0.0], zone: ellipse, half_length_m: 0.05, half_width_m: 0.15, poll_period_s: 0.02}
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
  # The feeding sequence on the EKF estimate: stop before the first cage
  # to deploy the arms (inverse kinematics to 0.15 m inside the cage
  # fronts, 0.1 m above the tops), feed each cage's portion over its
  # placement area at <= 0.25 m/s, one pump for both rows, stop after the
  # last cage to retract.
  feeding:
    dispense_rate_kgps: 0.5
    feeding_speed_mps: 0.25
    tolerance_m: 0.08
    outlet_height_above_cage_m: 0.1
    placement_inset_m: 0.15
  localization:
    wheel_radius_m: 0.1984
    initial_position_sigma_m: 0.05
    initial_yaw_sigma_deg: 2.0
    speed_noise_mps: 0.03

route:
  waypoints:
    - [-8.0, 0.8]
    - [-3.0, 0.8]
    - [20.0, 0.8]
    - [23.0, 0.8]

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
