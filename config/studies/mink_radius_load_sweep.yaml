# The dual-tag radius estimate against the drain (issue 16 item 7): the
# barn layout mink_barn_dual_tag.yaml (16 cages, 0.25 m/s, 600 kg) over
# the bulk drain, the tag spacing and the reader spacing, with the old
# one-parameter window (load_model: constant) and the payload-following
# fit (load_model: linear). A double-sided robot unloads twice as fast per
# metre: its drain d is the single-sided robot's drain 2 d, so one drain
# axis of 1-20 kg/s holds both: single-sided 1, 2, 4, 6, 8, 10 kg/s and
# double-sided 2, 4, 8, 12, 16, 20 kg/s (1, 2, 4, 6, 8, 10 kg/s a side).
# 2 x 9 x 7 x 4 = 504 runs, one instance each (about 3 minutes on two
# cores). The metrics: radius_rms_error_after_3_tags_m and
# radius_coverage_2sigma (share of the samples from the third pass on with
# |R used - R true| <= 2 x the reported sigma).
#   furrow study config/studies/mink_radius_load_sweep.yaml --out out/radius_sweep
name: mink_radius_load_sweep
scenario: ../scenarios/mink_barn_dual_tag.yaml
seed: 1
design:
  - name: estimator
    alternatives:
      - {name: window, set: {controller.localization.dual_tag.load_model: constant}}
      - {name: load, set: {controller.localization.dual_tag.load_model: linear}}
  - name: drain_kgps
    path: controller.feeding.bulk_rate_kgps
    values: [1, 2, 4, 6, 8, 10, 12, 16, 20]
  - name: d_t_m
    path: world.cage_row.tag_spacing_m
    values: [0.3, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0]
  # Reader 0 stays at body x 0.6 m; reader 1 sits D behind it.
  - name: reader_d_m
    alternatives:
      - {name: '0.5', set: {sensors.tag_readers.1.mount_offset: [0.1, 0.0]}}
      - {name: '0.9', set: {sensors.tag_readers.1.mount_offset: [-0.3, 0.0]}}
      - {name: '1.0', set: {sensors.tag_readers.1.mount_offset: [-0.4, 0.0]}}
      - {name: '1.5', set: {sensors.tag_readers.1.mount_offset: [-0.9, 0.0]}}
criterion:
  constraints:
    - {metric: radius_rms_error_after_3_tags_m, lt: 0.001}
    - {metric: radius_coverage_2sigma, ge: 0.95}
  cost: {metric: radius_rms_error_after_3_tags_m}
path_spacing_m: 0
