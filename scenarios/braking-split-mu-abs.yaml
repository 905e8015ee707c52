# Straight-line ABS braking from 100 km/h on split mu: 1.0 (dry asphalt)
# under the left wheels, 0.3 (wet ice / snow) under the right wheels,
# steering wheel held straight (no driver correction). ABS must keep the car
# from spinning: individual control at the front, select-low at the rear.
name: braking-split-mu-abs
description: Full ABS braking 100-0 km/h on split mu (left 1.0 / right 0.3), steering held at 0
vehicle: ../vehicles/sedan-1600.yaml
maneuver:
  type: braking
  initial_speed: 100 km/h
  abs: true
  brake_start: 1 s
  brake_pedal: 1.0
  brake_ramp: 0.2 s
road:
  mu: 1.0
  friction_zones:
    - {from: 20 m, to: 1000 m, mu_left: 1.0, mu_right: 0.3}
simulation:
  dt: 1 ms
  duration: 12 s
  output_rate: 100 Hz
  format: csv.gz
max_sideslip: 20 deg       # spin-out monitor: beyond this the run stops as a spin
criteria:
  max_yaw_deg: {max: 30}   # no spin; the heading change stays bounded without steering
  stopping_distance_m: {max: 76.7}  # ECE R13-H type-0 limit still holds on split mu
