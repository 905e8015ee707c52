# The same course as tests/data/road/pair-course.xodr, as OpenDRIVE (pair-yaml.yaml is the YAML twin)
# (roads/mkroads.py writes the .xodr from these segments): the two runs must
# give byte-identical traces (tests/cli/road.bats).
name: pair-xodr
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
  mu: 0.5                    # outside the lane; the lane's material says 0.9
  opendrive: pair-course.xodr
  road: "1"
  lane: -1
simulation:
  dt: 1 ms
  duration: 25 s
  output_rate: 50 Hz
  format: csv
