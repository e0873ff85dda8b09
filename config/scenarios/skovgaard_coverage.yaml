# Coverage of a real-shaped field by the ASuBot: "Skovgaard mark 7", a
# 1.88 ha field north of Aarhus, Denmark (1.81 ha without its 672 m2 pond;
# the shape is made up for Furrow, not surveyed), with a notch around a farmyard on
# its north side and a pond near its east side, drawn in WGS84 as GIS tools
# export it (config/fields/skovgaard.geojson: a FeatureCollection of the
# field and a farm track; `feature` picks the field by its name). The
# field is converted to a local east-north-up frame at the centre of its
# bounding box (summary.json's coverage.field says where), cut into cells
# along the driving direction around the notch and the pond, each worked
# by east-west passes of a 3.0 m towed gang mower with semicircle turns,
# then two headland loops around the field and the pond.
name: skovgaard_coverage
vehicle: ../vehicles/asubot.yaml
pose_sensor:
  period_s: 0.05
controller:
  type: path_tracker
  method: pure_pursuit
  period_s: 0.05
  lookahead_m: 2.5
  cruise_speed_mps: 1.5
  max_accel_mps2: 0.5
  goal_tolerance_m: 0.5
route:
  coverage:
    field:
      geojson: ../fields/skovgaard.geojson
      feature: Skovgaard mark 7
    working_width_m: 3.0
    driving_angle_deg: 0.0
    headland_passes: 2
    turn_radius_m: 1.5
initial_pose: {x_m: 34.66, y_m: -58.73, yaw_deg: 0.0}
simulation:
  duration_s: 9000
  seed: 1
  log_period_s: 0.1
  integrator:
    rel_tol: 1.0e-5
    abs_tol: 1.0e-6
    max_step_s: 0.05
