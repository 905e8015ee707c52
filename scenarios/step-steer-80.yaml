# ISO 7401 step steer at 80 km/h: steering-wheel step in 0.15 s to the angle
# that gives about 4 m/s^2 steady lateral acceleration, throttle held at the
# value it had before the step. Results: response times, overshoot, gains.
name: step-steer-80
description: ISO 7401 step steer at 80 km/h to ~4 m/s^2, Volvo S40 class sedan
vehicle: ../vehicles/sedan-1600.yaml
maneuver:
  type: step-steer
  initial_speed: 80 km/h
  steer_start: 1 s
  steer_amplitude: 30 deg     # steering wheel; ~4 m/s^2 at 80 km/h for this car
  steer_ramp: 0.15 s          # ISO 7401: 0.08-0.2 s step
road:
  mu: 1.0
simulation:
  dt: 1 ms
  duration: 6 s
  output_rate: 100 Hz
  format: csv.gz
criteria:
  # ISO 7401 defines no limits; these catch a car that no longer behaves like
  # a stable passenger car (sluggish, oscillatory or oversteering).
  response_time_s: {max: 0.5}
  yaw_overshoot_pct: {max: 40}
  understeer_gradient_deg_per_g: {min: 0}
