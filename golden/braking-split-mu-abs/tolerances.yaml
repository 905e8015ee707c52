# Tolerances for a braking maneuver with ABS or locking wheels (replaces
# golden/tolerances.yaml for this scenario; see there for the reasoning of
# the defaults).
#
# ABS and wheel lock-up are switching processes whose decisions fall on the
# 1 ms integration step: moving the brake onset by one step moves every
# later ABS decision and lock-up instant by up to a step, which is not a
# time shift of the whole curve. Measured with --set maneuver.brake_start=
# (+-1 ms) on the four braking scenarios: wheel slip, tire forces and engine
# torque then differ by up to 3x the default band of 0.1 % (23x for a slip
# near zero), the car's motion (split mu: yaw and drift, built by the ABS
# cycling) by up to 1.5x, the peak KPIs by up to 0.3 %. Hence 0.5 % here,
# and an absolute band for slip; a 2 % change of mass still fails through
# the wheel loads and the stopping distance (4x and more outside).
defaults:
  atol: auto
  rtol: 0.5 %
  nominal: auto
  dt: auto
signals:
  "slip_*": {atol: 0.003}      # 0.3 % slip; locking wheels run from 10 % to 100 % within a few steps
  # the engine torque has a sharp peak where the gearbox shifts down near
  # the stop (3 -> 2 at 4.319 s): it climbs to 8.2 N*m and falls by
  # 1.2 N*m within the step after the shift (a 1 kHz trace shows it, the
  # same curve shifted by the onset for brake_start 0.999/1/1.001 s). A
  # 100 Hz row lands on the peak or a step after it, so a 1 ms earlier
  # onset leaves the golden's peak row 1.25 N*m above every row of the
  # result within 10 ms: 2.1 % of the signal's peak (58.4 N*m), which the
  # tube's time window cannot absorb (measured 1.3 % with the first-order
  # step, whose shift fell 1 ms later relative to the rows). Hence 3 %
  eng_torq: {rtol: 3 %}
  # near the stop (where in the last row before rest the stopped tread
  # starts to stick, wheels.c, measured 1.7x the 0.5 % band alone) the
  # rear wheels' select-low ABS and the compliance steer
  # of the yawing car meet: a step later, Fx_RR 14 N off of 1527 N at
  # 4.51 s (0.9 %, 1.5x the 0.5 % band)
  "Fx_*": {rtol: 1.5 %}
kpis:
  defaults: {atol: 0.002, rtol: 0.5 %}
  final_speed_kmh: {atol: 0.05}  # speed at the stop detection: a step of 10 m/s^2 deceleration is 0.036 km/h
  sideslip_change_deg: {atol: 0.005}  # read at t0 + 1 s while changing at ~2.5 deg/s: one step is 0.0025 deg
