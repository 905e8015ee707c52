# Endurance: one hour (3600 s simulated) of laps of a closed handling
# course with the closed-loop VEDYNA driver, the speed set point computed
# online from the course's curvature and the road's mu. It checks that a
# long run stays sound -- the lap joins of the track system, no drift of the
# driver or the monitors over ~35 laps, finite outputs -- and that memory
# stays flat in simulated time (tests/bench/memory.sh, tests/cli/memory.bats).
#
# The lap (1988.41 m): two identical halves, each turning exactly +180 deg
# (left), so the second half is the first turned by 180 deg and the lap
# closes on itself whatever the half's shape (end point = start point,
# heading continuous; the loader checks 1 mm / 1e-6 rad). A half: the
# second half of the start/finish straight, a 90 deg left-hander (R 80 m),
# a straight, esses (right then left, R 62.5 m, no net turn: the line moves
# 2.6 m outward), a straight, a tighter 90 deg left-hander (R 50 m) and
# the first half of the back straight. Every curve is entered and left by
# clothoids (curvature linear in station), as a road is built.
name: endurance-1h
description: 1 h of laps of a 1988 m closed handling course (R 80/62.5/50 m, clothoids), online speed, sedan
vehicle: ../vehicles/sedan-1600.yaml  # the Volvo S40 class sedan of the ISO tests
maneuver:
  type: path                 # follow the road centre line (no offset table: r_d = 0)
  initial_speed: 90 km/h     # starts at speed on the straight; also the cap of the online speed (a brisk but not racing pace)
  start_station: 0 m         # the whole run is the test section (path error and min speed from the start)
driver:
  mode: vedyna               # the closed-loop CG position controller
  throttle: control          # the driver keeps the pedals throughout (no held-throttle test section)
  online_speed: true         # speed set point from the curvature 1 s ahead and mu: v = sqrt(ay_fraction mu g / kappa)
  ay_fraction: 0.5           # 0.5 g on mu 1: an endurance pace with half the grip in reserve (R 50 m -> 56 km/h, R 80 m -> 71 km/h)
road:
  mu: dry                    # dry asphalt, mu 1.0, the whole lap
  half_width: 5 m            # a 10 m wide track: beyond 5 m from the centre line is off the road (a failed verdict)
  closed: true               # the centre line is a lap: stations wrap, laps repeat it (memory does not grow with laps)
  start: {x: 0 m, y: 0 m, heading: 0 deg}  # the start/finish line, heading +X; the car starts here
  centerline:
    # ---- first half (turns +180 deg) ----
    - {type: line, length: 150 m}                                          # start/finish straight, second half
    - {type: clothoid, length: 50 m, curvature_end: 0.0125}                # into turn 1: 0 -> 1/80 m (turns 0.3125 rad)
    - {type: arc, length: 75.66370614359172 m, radius: 80 m}               # turn 1: 80 (pi/2 - 0.625) m, so the corner turns 90 deg with its clothoids
    - {type: clothoid, length: 50 m, curvature_end: 0}                     # out of turn 1 (0.3125 rad)
    - {type: line, length: 100 m}                                          # straight
    - {type: clothoid, length: 40 m, curvature_end: -0.016}                # into the esses, right: 0 -> -1/62.5 m (-0.32 rad)
    - {type: arc, length: 30 m, radius: -62.5 m}                           # right-hander (-0.48 rad)
    - {type: clothoid, length: 40 m, curvature_end: 0}                     # -0.32 rad: the right part turns -1.12 rad
    - {type: clothoid, length: 40 m, curvature_end: 0.016}                 # the left part mirrors it: +1.12 rad, no net turn
    - {type: arc, length: 30 m, radius: 62.5 m}                            # left-hander
    - {type: clothoid, length: 40 m, curvature_end: 0}                     # out of the esses
    - {type: line, length: 80 m}                                           # straight
    - {type: clothoid, length: 40 m, curvature_end: 0.02}                  # into turn 2: 0 -> 1/50 m (0.4 rad)
    - {type: arc, length: 38.539816339744824 m, radius: 50 m}              # turn 2: 50 (pi/2 - 0.8) m, 90 deg with its clothoids
    - {type: clothoid, length: 40 m, curvature_end: 0}                     # out of turn 2 (0.4 rad)
    - {type: line, length: 150 m}                                          # back straight, first half
    # ---- second half: the same segments (the lap is point-symmetric) ----
    - {type: line, length: 150 m}
    - {type: clothoid, length: 50 m, curvature_end: 0.0125}
    - {type: arc, length: 75.66370614359172 m, radius: 80 m}
    - {type: clothoid, length: 50 m, curvature_end: 0}
    - {type: line, length: 100 m}
    - {type: clothoid, length: 40 m, curvature_end: -0.016}
    - {type: arc, length: 30 m, radius: -62.5 m}
    - {type: clothoid, length: 40 m, curvature_end: 0}
    - {type: clothoid, length: 40 m, curvature_end: 0.016}
    - {type: arc, length: 30 m, radius: 62.5 m}
    - {type: clothoid, length: 40 m, curvature_end: 0}
    - {type: line, length: 80 m}
    - {type: clothoid, length: 40 m, curvature_end: 0.02}
    - {type: arc, length: 38.539816339744824 m, radius: 50 m}
    - {type: clothoid, length: 40 m, curvature_end: 0}
    - {type: line, length: 150 m}
simulation:
  dt: 2 ms                   # the largest step the harness allows: it halves the cost of the hour (CI runs it at -O0, under ASan and valgrind); a lap is slow dynamics (corners of 5-10 s, <= 0.6 g) and the KPIs move by <= 1.5 % from 1 ms (max_path_error_m 0.0413 -> 0.0419 m, distance 0.01 %)
  duration: 3600 s           # one hour of simulated driving, ~35 laps
  output_rate: 10 Hz         # 36,000 rows: the laps' motion (corners last 5-10 s) at a tenth of the ISO tests' trace cost
  format: csv.gz
  # the car's motion, the driver's commands, the powertrain and the tire
  # side forces and loads (27 of the 39 default signals: no per-wheel Fx,
  # slip or spin): what an hour of laps can go wrong in, station s continuous
  # over the laps, and a golden of ~280 KiB at its 1 Hz (golden/endurance-1h/)
  signals: [s, r, X, Y, yaw, roll, pitch, vx, vy, ax, ay, yaw_vel, sideslip, stw_angle, throttle,
            brake_pedal, eng_torq, engine_rps, gear, Fy_FL, Fy_FR, Fy_RL, Fy_RR, Fz_FL, Fz_FR,
            Fz_RL, Fz_RR]
criteria:
  max_path_error_m: {max: 0.5}   # the driver keeps the CG within 0.5 m of the centre line all hour (a 10 m track)
  min_speed_kmh: {min: 40}       # never slower than 40 km/h: the online speed (56 km/h in the tightest turn) is held
  mean_speed_kmh: {min: 70}      # the pace (~78 km/h, ~39 laps in the hour): slower means the car got stuck or the speed set point broke; holds for a truncated run too
