# Straight-ahead full-throttle acceleration from standstill (the thesis's
# "Straight Ahead Acceleration", Tables E.1/E.2: 0-60 km/h 5.62 s, 0-100
# 12.97 s, 80-120 10.25 s, 402 m in 18.93 s, max 150 km/h in its run).
name: accel-full-throttle
description: Full-throttle acceleration from standstill, automatic gearbox, Volvo S40 class sedan
vehicle: ../vehicles/sedan-1600.yaml
maneuver:
  type: acceleration
  throttle: 1.0
road:
  mu: 1.0
simulation:
  dt: 1 ms
  duration: 40 s
  output_rate: 100 Hz
  format: csv.gz
criteria:
  # A 125 kW, 1.6 t automatic sedan: 0-100 km/h in 8.5-10 s in road tests
  # of the class; the thesis's own model took 12.97 s.
  t_0_100_kmh_s: {min: 7.0, max: 13.0}
  t_402_m_s: {max: 19.0}
