# A route through a junction on tests/data/road/route.xodr: road 1, the
# junction's connecting road 2, road 3 driven against its s (road.bats).
name: route
description: three OpenDRIVE roads joined by their links, lane -1, path at 40 km/h
vehicle: ../../../vehicles/sedan-1600.yaml
maneuver:
  type: path
  initial_speed: 40 km/h
  start_station: 0 m
driver:
  mode: vedyna
  throttle: control
road:
  opendrive: route.xodr
  route: ["1", "2", "3"]
  lane: -1
simulation:
  dt: 1 ms
  duration: 18 s
  output_rate: 50 Hz
  format: csv
