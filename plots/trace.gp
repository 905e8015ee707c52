# vdtest — time histories of one run as a PNG.
#   gnuplot -e "trace='out/step-steer-80/trace.csv.gz'; out='step.png'" plots/trace.gp
# Reads a vdtest trace (line 1 names, line 2 units; .csv or .csv.gz) and
# draws speed, steering-wheel angle, lateral acceleration, yaw rate, roll
# and the four wheel loads against time. Columns are found by name, so any
# signal selection that contains them works.
if (!exists("trace")) trace = 'out/braking-100-0-abs/trace.csv.gz'
if (!exists("out")) out = 'trace.png'
src = (trace[strlen(trace)-2:] eq '.gz') ? '< gzip -dc "'.trace.'"' : trace
set datafile separator ','
set datafile columnheaders   # line 1: names; the units line is skipped by 'every ::1'
set terminal pngcairo size 1200,900 noenhanced font ',10'
set output out
set multiplot layout 3,2 title trace
set grid
set key top right
set xlabel 'time [s]'
set ylabel 'speed [km/h]'
plot src every ::1 using 'timer':(column('vx')*3.6) with lines title 'vx'
set ylabel 'steering-wheel angle [deg]'
plot src every ::1 using 'timer':(column('stw_angle')*180/pi) with lines title 'stw_angle'
set ylabel 'lateral acceleration [m/s^2]'
plot src every ::1 using 'timer':'ay' with lines title 'ay'
set ylabel 'yaw rate [deg/s]'
plot src every ::1 using 'timer':(column('yaw_vel')*180/pi) with lines title 'yaw_vel'
set ylabel 'roll [deg]'
plot src every ::1 using 'timer':(column('roll')*180/pi) with lines title 'roll'
set ylabel 'wheel load [N]'
plot src every ::1 using 'timer':'Fz_FL' with lines title 'FL', \
     '' every ::1 using 'timer':'Fz_FR' with lines title 'FR', \
     '' every ::1 using 'timer':'Fz_RL' with lines title 'RL', \
     '' every ::1 using 'timer':'Fz_RR' with lines title 'RR'
unset multiplot
