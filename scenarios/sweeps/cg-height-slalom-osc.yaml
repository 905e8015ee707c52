# The CG-height slalom (cg-height-slalom.yaml) with its grid taken from an
# OpenSCENARIO parameter value distribution (cg-height-slalom.xosc): the
# same 41 points, the same results.csv byte for byte.
#   vdtest sweep scenarios/sweeps/cg-height-slalom-osc.yaml
name: cg-height-slalom-osc
description: ISO slalom at 55 km/h, SUV, CG height 0.55-0.95 m from an OpenSCENARIO DistributionRange (41 points)
scenario: ../iso-slalom-55.yaml
openscenario:
  file: cg-height-slalom.xosc
  map:
    CgHeight: vehicle.cg_height
