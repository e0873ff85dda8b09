# The thesis' feeding-robot study (ch. 3): how far apart may the RFID tags
# be? Twelve configurations, rear tyre radius change {1, 20, 40} mm x the
# radius estimate {Static, Pre-calibration, Estimator} (the thesis' nine)
# plus the dual-tag-reader estimate for each tyre, each searched by golden
# section over the tag spacing d_t in [0.3, 20] m of the thesis' cost
# f = -b_suc^2 / b_tot per tag interval, separately in every instance of
# the full min-mean-max test set: load {6, 300, 600} kg x friction
# {0.3, 0.5, 0.7} x initial pose x {-0.5, 0, 0.5} m, y {-0.1, 0, 0.1} m,
# yaw {-15, 0, 15} deg about the nominal start (3^5 = 243 instances). The box
# plots of the best d_t per configuration are the thesis' result figure.
# This is 32 076 runs (about 12 minutes on two cores: docs/studies.md, "The
# thesis' mink-feeding tag-spacing study");
# mink_tag_spacing_quick.yaml runs a 27-instance subset.
name: mink_tag_spacing
scenario: ../scenarios/mink_feeding.yaml
seed: 1
# Changes to mink_feeding.yaml for every run:
set:
  # The EKF believes the robot starts at the nominal place, wherever the
  # test set really puts it (the operator's placement error).
  controller.localization.initial_pose: {x_m: -8.0, y_m: 0.8, yaw_deg: 0}
  # Its initial uncertainty covers that placement error (0.5 m, 15 deg as
  # 1.5 sigma). With mink_feeding.yaml's 0.05 m and 2 deg, a start 15 deg
  # towards the wall is a 7-sigma surprise: the landmark corrections that
  # would reveal it are gated out and the robot drives into the wall.
  controller.localization.initial_position_sigma_m: 0.5
  controller.localization.initial_yaw_sigma_deg: 10
  # Innovations up to 10 sigma pass the EKF's gate (chi-square 100, 2 dof).
  # With the default 99.9 % gate (13.8) an odometry scale error of a few
  # per cent, which its speed noise does not describe, outgrows the
  # covariance on the 8 m approach; the door poles and then every tag are
  # gated out and the estimate never recovers (0 of 20 portions placed at
  # any spacing), so the search would only measure that divergence.
  controller.localization.gate_chi2: 100
design:
  # Rear tyre radius change from the empty to the full (600 kg) robot: the
  # thesis' three tyres. Each replaces the rear tyre mapping of
  # mink_feeder.yaml (same cornering stiffness, vertical stiffness from the
  # radius change).
  - name: rear_tyre
    alternatives:
      - {name: 1 mm, set: {vehicle.tyres.rear: {cornering_stiffness_n_per_rad: 10400, radius_change_full_load_m: 0.001}}}
      - {name: 20 mm, set: {vehicle.tyres.rear: {cornering_stiffness_n_per_rad: 10400, radius_change_full_load_m: 0.02}}}
      - {name: 40 mm, set: {vehicle.tyres.rear: {cornering_stiffness_n_per_rad: 10400, radius_change_full_load_m: 0.04}}}
  # The vehicle-state estimate of the rolling radius the odometry uses.
  - name: radius_estimate
    alternatives:
      - name: Static              # mean of the empty and full radius
        set:
          controller.localization.radius_mode: static
          controller.localization.wheel_radius_m: auto
      - name: Pre-calibration     # table by load, +0.001 m
        set:
          controller.localization.radius_mode: precalibration
          controller.localization.wheel_radius_m: auto
          controller.localization.precalibration: auto
          controller.localization.precalibration_error_m: 0.001
      - name: Estimator           # vision before the feeding area, -0.005 m
        set:
          controller.localization.radius_mode: estimator
          controller.localization.wheel_radius_m: auto
          sensors.radius_estimator: {period_s: 1.0, bias_m: -0.005, noise_m: 0.0005}
      - name: DualTag             # the two readers' online estimate
        set:
          controller.localization.radius_mode: dual_tag
          controller.localization.wheel_radius_m: auto
  # The tag spacing d_t, searched per test instance.
  - name: d_t_m
    path: world.cage_row.tag_spacing_m
    range: {min: 0.3, max: 20.0, step: 0.1}
test_set:
  product:
    - {name: load_kg, path: payload.initial_mass_kg, values: [6, 300, 600]}
    - {name: friction, path: terrain.default_friction, values: [0.3, 0.5, 0.7]}
    # The operator's placement error about the nominal start (-8, 0.8, 0);
    # the EKF believes the nominal start.
    - {name: x_m, path: initial_pose.x_m, values: [-8.5, -8.0, -7.5]}
    - {name: y_m, path: initial_pose.y_m, values: [0.7, 0.8, 0.9]}
    - {name: yaw_deg, path: initial_pose.yaw_deg, values: [-15, 0, 15]}
criterion:
  # No wall touched, the row finished and nearly every portion within its
  # placement tolerance (+-0.08 m).
  constraints:
    - {metric: collisions, le: 0}
    - {metric: route_complete, ge: 1}
    - {metric: success_rate, ge: 0.9}   # at least 90 % of the portions placed
  cost: {feeding_success: {per_tag_interval: true}}
  over_test_set: mean
search:
  method: golden_section
  parameters: [d_t_m]
  per: instance
  # The cost is flat (0) where every placement fails, at spacings beyond
  # the best: a tie between two probes means the minimum lies to the left.
  ties: smaller
  tolerance: 0.25
plots:
  metrics: [cost, b_suc, loc_error_max_m]
path_spacing_m: 0.5
