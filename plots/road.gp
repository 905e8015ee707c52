# vdtest — a road from above: the sampled line (a lane's centre or the
# reference line) and the road's edges, equal scales on X and Y.
#
#   vdtest road roads/country-road.xodr --lane -1 --plot road.png
#
# The table is vdtest road --plot's CSV: s,x,y,xl,yl,xr,yr (m): the line
# and the left and right edges at each station (NaN: the road has none).
# borders (optional): x,y (m) of every lane border of an OpenDRIVE road,
# one data block per lane, NaN where the lane is absent.
#
# Variables (set with -e before the script; all but table are optional):
#   table      the CSV
#   out        the PNG (default 'road.png')
#   title      the figure's title
#   borders    the lane borders' CSV

set encoding utf8
if (!exists("table")) { print "road.gp: set table='FILE.csv'"; exit status 2 }
if (!exists("out")) out = 'road.png'
if (!exists("title")) title = ''
if (!exists("borders")) borders = ''

set terminal pngcairo size 1400,1000 font ",11"
set output out
set datafile separator ','
set datafile missing 'NaN'
set title title noenhanced
set xlabel 'X [m]'
set ylabel 'Y [m]'
set size ratio -1
set grid
set key top left
if (borders ne '') {
    plot borders using 1:2 with lines lw 0.7 dt 2 lc rgb '#999999' title 'lane borders', \
         table using 2:3 skip 1 with lines lw 2 lc rgb '#1f77b4' title 'line', \
         table using 4:5 skip 1 with lines lw 1 lc rgb '#555555' title 'left edge', \
         table using 6:7 skip 1 with lines lw 1 lc rgb '#aa5500' title 'right edge'
} else {
    plot table using 2:3 skip 1 with lines lw 2 lc rgb '#1f77b4' title 'line', \
         table using 4:5 skip 1 with lines lw 1 lc rgb '#555555' title 'left edge', \
         table using 6:7 skip 1 with lines lw 1 lc rgb '#aa5500' title 'right edge'
}
