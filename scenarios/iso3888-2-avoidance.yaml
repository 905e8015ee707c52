# ISO 3888-2 obstacle avoidance ("moose test"): sections 12 m (lane
# 1.1 w + 0.25) / 13.5 m / 11 m (lane w + 1, its right edge 1 m left of
# lane 1's left edge) / 12.5 m / 12 m (lane 1.3 w + 0.25, at least 3 m, right
# edge in line with lane 1's) (docs/model.md, ISO 3888-2 [6]; to verify against the
# standard). The car enters coasting (throttle released at the entry gate);
# the entry-speed procedure runs the course at each speed listed and reports
# the highest entry speed without a cone hit (max_pass_speed_kmh); the trace
# is the run at that speed. The driver follows a planned line (docs/model.md,
# "The ISO 3888-2 line"): the body kept line_margin clear of every cone, the
# least peak curvature with the curvature reversing over at least
# line_transition. The speeds: 40, 44, then 2 km/h steps from 48 km/h (the old line's
# pass speed) to 72 km/h (above the 65-70 km/h of the class).
name: iso3888-2-avoidance
description: ISO 3888-2 obstacle avoidance, coasting, entry speeds 40-72 km/h, Volvo S40 class sedan with ESC
# production cars of the class are tested with their ESC on (it is standard
# equipment: every new car in the EU since November 2014, FMVSS 126 for US
# light vehicles from model year 2012)
vehicle: ../vehicles/sedan-1600-esc.yaml
maneuver:
  type: iso3888-2
  start_station: 60 m
  # the driver's aim (the cone check is on the real body, its yaw and
  # sideslip included): the steady sideslip at the line's peak moves the
  # body's ends ~0.015 m, the rest is left for the tracking error beside
  # the cones (docs/model.md, "The ISO 3888-2 line")
  line_margin: 0.05 m
  # the sedan's yaw rate peaks 0.445 s after a steering step (ISO 7401 at
  # 80 km/h, golden/step-steer-80); at 65 km/h (18 m/s) that is 8 m
  line_transition: 8 m
  speeds: [40 km/h, 44 km/h, 48 km/h, 50 km/h, 52 km/h, 54 km/h, 56 km/h, 58 km/h, 60 km/h, 62 km/h, 64 km/h, 66 km/h, 68 km/h, 70 km/h, 72 km/h]
driver:
  mode: vedyna
  throttle: coast
road:
  mu: 1.0
simulation:
  dt: 1 ms
  duration: 15 s
  output_rate: 100 Hz
  format: csv.gz
criteria:
  max_pass_speed_kmh: {min: 40}
