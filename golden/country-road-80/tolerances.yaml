# Tolerances of country-road-80 (replaces golden/tolerances.yaml for this
# scenario; the defaults below are those, see there for their reasoning).
#
# golden_rate: `vdtest golden` stores this scenario's trace at 10 rows per
# simulated second instead of 100. At 100 Hz the 40 s drive is 4000 rows,
# 456 KiB gz, most of the golden set's 8 MiB budget; at 10 Hz it is ~50 KiB.
# Its curves and crests last 5-10 s, so each is still sampled 50-100 times,
# and the KPIs (path error, speeds, peaks) come from every 1 ms step.
# dt auto is one golden row: 0.1 s.
golden_rate: 10 Hz
defaults:
  atol: auto
  rtol: 0.1 %
  nominal: auto
  dt: auto
kpis:
  defaults: {atol: 0.002, rtol: 0.1 %}
