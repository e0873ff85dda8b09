# The thesis' ASuBot study (ch. 2): which speed is viable for each backward
# shift of the centre of gravity? The heading-error tracker of
# asubot_route.yaml is a locked component; the design parameters are the
# CG shift (a = a0 + dcg, 0-0.4 m) and the cruise speed (1-2 m/s in
# 0.2 m/s steps, refined to 0.1 m/s where viability changes), and every
# candidate faces the friction test set 0.55-0.7. A candidate is viable
# when its maximum cross-track error stays within 0.3 m in every
# condition. The result, the largest viable speed for each CG shift, is
# written as speed_schedule.yaml: the adaptive speed table that a
# scenario's controller.speed_schedule reads.
name: asubot_speed_cg
scenario: ../scenarios/asubot_route.yaml
seed: 1
design:
  - name: cg_shift_back_m            # the scenario's design parameter of that name
    path: cg_shift_back_m
    range: {min: 0.0, max: 0.4, step: 0.1}
  - name: speed_mps
    path: controller.cruise_speed_mps
    range: {min: 1.0, max: 2.0, step: 0.2}
test_set:
  product:
    - name: friction
      path: terrain.default_friction
      values: [0.55, 0.625, 0.7]     # min, mean, max
criterion:
  constraints:
    - {metric: xte_max_m, le: 0.3}
    - {metric: route_complete, ge: 1}
  cost: {metric: xte_max_m}
  over_test_set: max
search:
  method: refine
  parameters: [speed_mps]
  levels: 1
tables:
  - {x: cg_shift_back_m, y: speed_mps, file: speed_schedule.yaml}
plots:
  map: [cg_shift_back_m, speed_mps]
  metrics: [xte_max_m, cost]
