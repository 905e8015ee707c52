# The sedan of sedan-1600.yaml as it is sold: the chain of a production
# ESC unit -- traction control, electronic stability control and the
# valve-cycling ABS (docs/control.md) -- in place of the thesis's PI ABS
# (sedan-1600.yaml keeps that one, as the thesis's Table 4.1 gives it). The
# order is the unit's: each controller works on the requests of the ones
# before it, so the ABS, last, limits the slip of a wheel the ESC or the TCS
# brakes. The S40 II this car stands for had DSTC, Volvo's ESC, from 2004.
base: sedan-1600.yaml
name: sedan-1600-esc
description: Volvo S40 class FWD sedan, 1.6 t, with TCS, ESC and the valve-cycling ABS
controllers:
  - builtin: tcs
    period: 10 ms              # the 10 ms loop of a production ESC/TCS unit
  - builtin: esc
    period: 10 ms              # production ESC units run at 5-20 ms
    params:
      measured_k: 1            # the reference calibrated on the car, as production units are
      understeer_gradient: 2.36   # deg/g: the car's on the ISO 4138 100 m circle (steady-circle-r100)
  - builtin: abs
    period: 1 ms               # every step (production ABS loops run at 5-10 ms; the logic works at 5 ms too: tests/unit/test_ctl_abs.c)
    params: {yaw_rate: 20 bar/s}   # the yaw-moment build-up rate of sedan-1600.yaml's abs block (abs.yaw_moment_rate)
