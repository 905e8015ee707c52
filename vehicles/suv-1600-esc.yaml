# The compact SUV of suv-1600.yaml with the chain of a production ESC unit:
# traction control, electronic stability control and the valve-cycling ABS
# (docs/control.md), in that order (the ABS, last, limits the slip of a wheel
# the ESC or the TCS brakes). The VEDYNA paper's car had none of them (its
# slalom runs suv-1600.yaml, with the PI ABS); SUVs of the CR-V II / RAV4 II
# class offered ESC from about 2003.
base: suv-1600.yaml
name: suv-1600-esc
description: VEDYNA paper's standard sports utility car with TCS, ESC and the valve-cycling ABS
controllers:
  - builtin: tcs
    period: 10 ms              # the 10 ms loop of a production ESC/TCS unit
  - builtin: esc
    period: 10 ms              # production ESC units run at 5-20 ms
    params:
      measured_k: 1            # the reference calibrated on the car
      understeer_gradient: 2.53   # deg/g: the car's on the ISO 4138 100 m circle (steady-circle-r100)
  - builtin: abs
    period: 1 ms               # every step (production ABS loops run at 5-10 ms; the logic works at 5 ms too: tests/unit/test_ctl_abs.c)
    params: {yaw_rate: 10 bar/s}   # the yaw-moment build-up rate of suv-1600.yaml's abs block (abs.yaw_moment_rate)
