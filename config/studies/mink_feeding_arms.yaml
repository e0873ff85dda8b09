# The thesis' feeding-arm study (contribution 6): the four candidates,
# single- or double-sided outputs with two prismatic or two revolute joints
# per arm (config/vehicles/mink_feeder_arm_*.urdf), in the double-sided barn
# of mink_feeding_arms.yaml, over a min-mean-max test set of load, friction,
# start pose and the two rows' cage heights: 81 instances x 4 candidates,
# 324 runs (about 15 s on two cores).
#
# A single-sided robot feeds the row on its side (20 portions); a
# double-sided one feeds both rows in the same pass (40 portions, one pump,
# its arms half a cage apart). The cost is the thesis' -b_suc^2 / b_tot;
# a candidate is viable when in every instance no link touches a cage, wall
# or door pole, the route is completed and at least 90 % of its portions
# land within +-0.08 m of their placement centres. The study reports per
# candidate the feeding time per cage, the portions placed, the least
# clearance and the contacts (candidates.csv: *_min, *_mean, *_max).
name: mink_feeding_arms
scenario: ../scenarios/mink_feeding_arms.yaml
seed: 1
set:
  # As in mink_tag_spacing.yaml: the EKF believes the nominal start,
  # wherever the test set puts the robot, with an uncertainty that covers
  # the placement error, and a gate wide enough for the odometry's scale
  # error at full load.
  controller.localization.initial_pose: {x_m: -8.0, y_m: 0.8, yaw_deg: 0}
  controller.localization.initial_position_sigma_m: 0.5
  controller.localization.initial_yaw_sigma_deg: 10
  controller.localization.gate_chi2: 100
design:
  - name: arm
    alternatives:
      - {name: single prismatic, set: {vehicle: ../vehicles/mink_feeder_arm_single_prismatic.yaml}}
      - {name: single revolute, set: {vehicle: ../vehicles/mink_feeder_arm_single_revolute.yaml}}
      - {name: double prismatic, set: {vehicle: ../vehicles/mink_feeder_arm_double_prismatic.yaml}}
      - {name: double revolute, set: {vehicle: ../vehicles/mink_feeder_arm_double_revolute.yaml}}
test_set:
  product:
    - {name: load_kg, path: payload.initial_mass_kg, values: [6, 300, 600]}
    - {name: friction, path: terrain.default_friction, values: [0.3, 0.5, 0.7]}
    - name: initial_pose
      paths: [initial_pose.x_m, initial_pose.y_m, initial_pose.yaw_deg]
      tuples: [[-8.5, 0.7, -15], [-8.0, 0.8, 0], [-7.5, 0.9, 15]]
    # Cage tops of the right-hand and the left-hand row (m): low, as in
    # mink_feeding_arms.yaml, and high.
    - name: cage_heights
      paths: [world.cage_row.cage_height_m, world.cage_row.second_row_cage_height_m]
      tuples: [[0.7, 0.9], [0.9, 1.05], [1.05, 0.7]]
criterion:
  constraints:
    - {metric: contacts, le: 0}
    - {metric: route_complete, ge: 1}
    - {metric: success_rate, ge: 0.9}
  cost: {feeding_success: {}}
  over_test_set: mean
search:
  method: grid
plots:
  metrics: [cost, b_suc, min_clearance_m, feeding_time_per_cage_s]
path_spacing_m: 0.5
