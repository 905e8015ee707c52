# A drive along vdtest's own OpenDRIVE country road (roads/country-road.xodr,
# written by roads/mkroads.py): the VEDYNA driver follows the centre of the
# right-hand driving lane (lane -1, 1.625 m right of the reference line) at
# 80 km/h through a left-hander (R 200 m) and a right-hander (R 150 m), each
# entered and left by clothoids and banked 0.04 rad, over a 9 m hill, and
# through the paramPoly3 S at the end. Friction is the lanes' material
# (asphalt 0.95, gravel shoulders 0.6); the road edge is the outer border
# of the driving lanes (docs/model.md, "OpenDRIVE roads").
name: country-road-80
description: OpenDRIVE country road (clothoids, R 200/150 m, hill, superelevation), lane -1 at 80 km/h, sedan
vehicle: ../vehicles/sedan-1600.yaml
maneuver:
  type: path
  initial_speed: 80 km/h     # a rural road's limit
  start_station: 0 m
driver:
  mode: vedyna
  throttle: control
road:
  mu: wet                    # off the lanes' materials (nowhere on this road)
  opendrive: ../roads/country-road.xodr
  road: "10"
  lane: -1                   # the right-hand driving lane
simulation:
  dt: 1 ms
  duration: 40 s             # 889 m at 80 km/h: to the S at the road's end
  output_rate: 20 Hz         # 800 rows: the curves last 5-10 s
  format: csv.gz
criteria:
  max_path_error_m: {max: 0.3}
