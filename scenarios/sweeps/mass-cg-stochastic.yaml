# The ISO slalom over 20 cars drawn from an OpenSCENARIO stochastic
# distribution (mass-cg-stochastic.xosc: mass normal 1600 kg +- 80 kg cut to
# 1450-1750 kg, CG height uniform 0.60-0.85 m, seed 42).
#   vdtest sweep scenarios/sweeps/mass-cg-stochastic.yaml
name: mass-cg-stochastic
description: ISO slalom at 55 km/h, SUV, mass and CG height drawn from an OpenSCENARIO distribution (20 runs, seed 42)
scenario: ../iso-slalom-55.yaml
openscenario:
  file: mass-cg-stochastic.xosc
  map:
    Mass: vehicle.mass
    CgHeight: vehicle.cg_height
