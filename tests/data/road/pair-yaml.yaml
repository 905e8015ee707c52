# The same course as tests/data/road/pair-course.xodr, as a YAML centre line
# (roads/mkroads.py writes the .xodr from these segments): the two runs must
# give byte-identical traces (tests/cli/road.bats).
name: pair-yaml
description: a 610 m course of lines, clothoids and arcs (R 100 m, R 80 m), path at 70 km/h
vehicle: ../../../vehicles/sedan-1600.yaml
maneuver:
  type: path
  initial_speed: 70 km/h
  start_station: 0 m
driver:
  mode: vedyna
  throttle: control
road:
  mu: 0.9
  half_width: 3.5 m
  start: {x: 0 m, y: 0 m, heading: 0 deg}
  centerline:
    - {type: line, length: 100 m}
    - {type: clothoid, length: 50 m, curvature_end: 0.01}
    - {type: arc, length: 60 m, curvature: 0.01}
    - {type: clothoid, length: 50 m, curvature_end: 0}
    - {type: line, length: 80 m}
    - {type: clothoid, length: 40 m, curvature_end: -0.0125}
    - {type: arc, length: 40 m, curvature: -0.0125}
    - {type: clothoid, length: 40 m, curvature_end: 0}
    - {type: line, length: 150 m}
simulation:
  dt: 1 ms
  duration: 25 s
  output_rate: 50 Hz
  format: csv
