# LEGO NXT micro-tractor: what the URDF cannot hold.
# Wheelbase, rear wheel radius, mass and the steering angle and rate limits
# come from lego_nxt.urdf.
name: lego_nxt
model: kinematic_bicycle
urdf: lego_nxt.urdf
steering:
  time_constant_s: 0.05   # servo lag of the NXT steering motor
drive:
  time_constant_s: 0.10   # drive motor speed lag
  max_speed_mps: 0.40     # NXT motor limit at this gearing
