# ISO 4138 steady-state circular driving, constant-radius method: R = 100 m,
# speed raised in steps; at each speed the steering holds the radius (a
# curvature controller, the "open-loop steer sweep" of this issue) and the
# means over the last 30 % of each hold give steering angle, roll angle and
# sideslip against lateral acceleration. Gradients are fitted in the linear
# range (a_y <= 0.4 g).
name: steady-circle-r100
description: ISO 4138 constant radius 100 m, speeds 30-90 km/h, Volvo S40 class sedan
vehicle: ../vehicles/sedan-1600.yaml
maneuver:
  type: steady-circle
  radius: 100 m
  speeds: [30 km/h, 40 km/h, 50 km/h, 60 km/h, 70 km/h, 80 km/h, 90 km/h]   # up to 0.64 g: the radius can still be held
  hold_time: 6 s
road:
  mu: 1.0
simulation:
  dt: 1 ms
  duration: 42 s            # 7 points x hold_time
  output_rate: 50 Hz
  format: csv.gz
criteria:
  understeer_gradient_deg_per_g: {min: 0.0, max: 6.0}   # stable, not excessively understeering
  roll_gradient_deg_per_g: {min: 2.0, max: 8.0}         # passenger-car range
  max_radius_error_pct: {max: 5}
