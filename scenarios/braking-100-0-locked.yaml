# The same straight-line braking as braking-100-0-abs, ABS off: the wheels
# lock and the tires slide at their sliding friction (below the peak).
name: braking-100-0-locked
description: Full braking 100-0 km/h, dry asphalt (mu 1.0), ABS off (locked wheels), Volvo S40 class sedan
vehicle: ../vehicles/sedan-1600.yaml
maneuver:
  type: braking
  initial_speed: 100 km/h
  abs: false
  brake_start: 1 s
  brake_pedal: 1.0
  brake_ramp: 0.2 s
road:
  mu: 1.0
simulation:
  dt: 1 ms
  duration: 10 s
  output_rate: 100 Hz
  format: csv.gz
criteria:
  # ECE R13-H type-0 limits (see braking-100-0-abs.yaml); locked wheels
  # still meet them on dry asphalt, and the car must brake straight.
  stopping_distance_m: {max: 76.7}
  mfdd_mps2: {min: 6.43}
  max_yaw_deg: {max: 5}
