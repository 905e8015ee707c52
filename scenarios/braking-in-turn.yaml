# ISO 7975 braking in a turn: steady state on a 100 m circle at 4 m/s^2
# lateral acceleration (72 km/h), then the steering wheel is held, the
# throttle released and the brake stepped to a pedal that gives 4 m/s^2 on
# a straight road; the values 1 s after the brake (t0 + 1 s) are compared
# with those at t0: yaw-rate and lateral-acceleration ratios, sideslip
# change, and the deviation from the circle the unbraked car would have
# kept (+ inside). ISO 7975 sets no limits; the criteria below mark a car
# that stays controllable (no yaw-rate surge, a moderate sideslip change).
name: braking-in-turn
description: ISO 7975 braking in a turn, R 100 m, a_y 4 m/s^2, brake step to 4 m/s^2, sedan
vehicle: ../vehicles/sedan-1600.yaml
maneuver:
  type: braking-in-turn
  radius: 100 m
  initial_speed: 72 km/h       # v^2/R = 4 m/s^2
  brake_start: 8 s             # settle on the circle first
  brake_ramp: 0.15 s
  brake_decel: 4 m/s^2
  abs: true
road:
  mu: 1.0
simulation:
  dt: 1 ms
  duration: 12 s
  output_rate: 100 Hz
  format: csv.gz
criteria:
  ay_initial_mps2: {min: 3.6, max: 4.4}
  yaw_rate_ratio: {max: 1.5}
  sideslip_change_deg: {min: -5, max: 5}
