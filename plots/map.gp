# vdtest — a 2-D sweep: the pass/fail map over the two swept parameters,
# and optionally each KPI as a coloured map.
#
#   gnuplot -d -e "table='out/sweep/results.csv'; out='out/sweep/map'" plots/map.gp
#
# The table is vdtest sweep's results.csv (point, the swept parameter
# paths, verdict, reason, the KPIs by name); columns are found by name.
#
# Variables (set with -e before the script; all but table are optional):
#   table          results.csv
#   xparam, yparam the columns on the axes (default: the table's second and
#                  third columns); numbers, possibly with a unit ("55 km/h")
#   xlabel, ylabel their axis labels (default: the column names)
#   kpis           KPI columns to draw as maps after the verdict map,
#                  separated by spaces (default: none, the verdict map only)
#   title          the figure's title
#   cols           panels per row when kpis are given (default 3)
#   out            output file without extension (default 'map'); a name
#                  ending in .png or .svg writes only that file
#   formats        'png svg' (default), 'png' or 'svg'
#   width_px, panel_px   picture width, height per row of panels
#
# Each point is a cell as wide as the smallest step between the parameter
# values: green pass, orange fail, red a fail whose reason says rollover,
# grey error; a mark per class in the cell for print in black and white.

set encoding utf8
if (!exists("table")) { print "map.gp: set table='DIR/results.csv'"; exit status 2 }
if (!exists("out")) out = 'map'
if (!exists("formats")) formats = 'png svg'
if (!exists("title")) title = ''
if (!exists("kpis")) kpis = ''

shq(s) = (_p = strstrt(s, "'"), _p == 0 ? s : s[1:_p-1] . "'\\''" . shq(s[_p+1:]))
ext(f) = strlen(f) > 4 ? f[strlen(f)-3:] : ''
if (ext(out) eq '.png' || ext(out) eq '.svg') { formats = ext(out)[2:]; outfile(fmt) = out } \
else { outfile(fmt) = out . '.' . fmt }

_hdr = system("head -n 1 '" . shq(table) . "' | tr -d '\\r' | tr ',' ' '")
if (!exists("xparam")) { xparam = word(_hdr, 2) }
if (!exists("yparam")) { yparam = word(_hdr, 3) }
if (!exists("xlabel")) { xlabel = xparam }
if (!exists("ylabel")) { ylabel = yparam }
colno(name) = (_c = 0, sum [_i = 1:words(_hdr)] (_c == 0 && word(_hdr, _i) eq name ? (_c = _i, 0) : 0), _c)
nk = words(kpis)

cls(v, r) = v eq 'pass' ? 1 : (v eq 'fail' ? (strstrt(r, 'rollover') > 0 ? 3 : 2) : 4)
array clsname[4] = ['pass', 'fail', 'fail: rollover', 'error']
array clsrgb[4] = [0x2a9d3a, 0xf07800, 0xd00000, 0x9a9a9a]
array clspt[4] = [7, 9, 5, 2]

# ---- the table into datablocks: $t (x, y, class), $kN (x, y, class, KPI N) ---
set datafile separator ','
set datafile columnheaders
set table $t
plot table using (column(xparam)):(column(yparam)):(cls(strcol('verdict'), strcol('reason'))) with table
unset table
array kvalid[nk > 0 ? nk : 1]
do for [k = 1:nk] {
    _col = colno(word(kpis, k))
    if (_col == 0) { print sprintf("map.gp: no column with header \"%s\" in %s", word(kpis, k), table); exit status 2 }
    stats table using (valid(_col)) nooutput
    kvalid[k] = STATS_sum
    if (kvalid[k] > 0) {
        eval sprintf('set table $k%d', k)
        plot table using (column(xparam)):(column(yparam)): \
            (cls(strcol('verdict'), strcol('reason'))):(column(_col)) with table
        unset table
    }
}
set datafile separator whitespace
set datafile nocolumnheaders

# the cell size: half the smallest step between distinct values on each axis
set table $ux
plot $t using 1:(1) smooth unique with table
set table $uy
plot $t using 2:(1) smooth unique with table
unset table
_dmin = 1e300; _prev = 0
stats $ux using (_d = $1 - _prev, _prev = $1, $0 > 0 && _d > 0 && _d < _dmin ? (_dmin = _d) : 0) nooutput
xh = _dmin < 1e300 ? _dmin / 2 : 0.5
_dmin = 1e300; _prev = 0
stats $uy using (_d = $1 - _prev, _prev = $1, $0 > 0 && _d > 0 && _d < _dmin ? (_dmin = _d) : 0) nooutput
yh = _dmin < 1e300 ? _dmin / 2 : 0.5
stats $t using 1 nooutput
xlo = STATS_min; xhi = STATS_max
stats $t using 2 nooutput
ylo = STATS_min; yhi = STATS_max
# the colour range of each KPI (a constant one gets a range of its own: no
# "empty cb range")
array cblo[nk > 0 ? nk : 1]; array cbhi[nk > 0 ? nk : 1]
do for [k = 1:nk] {
    if (kvalid[k] > 0) {
        stats '$k' . k using 4 nooutput
        _a = abs(STATS_min) > abs(STATS_max) ? abs(STATS_min) : abs(STATS_max)
        _h = _a > 0 ? 5e-3 * _a : 1
        _c = (STATS_min + STATS_max) / 2
        _const = STATS_max - STATS_min <= 1e-4 * _a
        cblo[k] = _const ? _c - _h : STATS_min
        cbhi[k] = _const ? _c + _h : STATS_max
    }
}
array present[4]
do for [c = 1:4] {
    stats $t using ($3 == c ? 1 : 0) nooutput
    present[c] = STATS_sum > 0
}

npanels = 1 + nk
if (!exists("cols")) { cols = npanels == 1 ? 1 : (npanels == 2 ? 2 : 3) }
rows = ceil(npanels * 1.0 / cols)
if (!exists("width_px")) { width_px = cols == 1 ? 900 : (cols == 2 ? 1200 : 1500) }
if (!exists("panel_px")) { panel_px = cols == 1 ? 600 : 380 }
height_px = rows * panel_px + 50

set palette defined (0 '#30123b', 1 '#4662d7', 2 '#36aaf9', 3 '#1ae4b6', 4 '#72fe5e', \
                     5 '#c8ef34', 6 '#faba39', 7 '#f66b19', 8 '#ca2a04', 9 '#7a0403')

do for [fmt in formats] {
    if (fmt eq 'png') {
        set terminal pngcairo size width_px, height_px noenhanced font 'sans,10' background '#ffffff'
    } else {
        set terminal svg size width_px, height_px noenhanced font 'sans,10' background '#ffffff'
    }
    set output outfile(fmt)
    set multiplot layout rows, cols title title font 'sans,12'
    set xlabel xlabel offset 0, 0.4
    set ylabel ylabel
    set xrange [xlo - xh : xhi + xh]
    set yrange [ylo - yh : yhi + yh]
    set tics out nomirror
    set style fill solid 1.0 noborder
    set key outside top center horizontal samplen 1.5 font 'sans,9'
    # the verdict
    unset colorbox
    set title (nk > 0 ? 'verdict' : '')
    plot $t using 1:2:(xh):(yh):(clsrgb[int($3)]) with boxxyerror lc rgb variable notitle, \
        for [c = 1:4] $t using 1:($3 == c ? $2 : NaN) with points pt clspt[c] ps 0.8 \
            lc rgb '#ffffff' notitle, \
        for [c = 1:4] keyentry with boxes lc rgb clsrgb[c] title (present[c] ? clsname[c] : '')
    # each KPI, the rollovers marked
    set colorbox
    unset key
    do for [k = 1:nk] {
        set title word(kpis, k)
        if (kvalid[k] > 0) {
            set cbrange [cblo[k] : cbhi[k]]
            plot $t using 1:2:(xh):(yh) with boxxyerror lc rgb '#e0e0e0' notitle, \
                '$k' . k using 1:2:(xh):(yh):4 with boxxyerror lc palette notitle, \
                '$k' . k using 1:($3 == 3 ? $2 : NaN) with points pt 2 ps 0.8 lc rgb '#ffffff' notitle
        } else {
            plot $t using 1:2:(xh):(yh) with boxxyerror lc rgb '#e0e0e0' notitle
        }
    }
    unset multiplot
    set output
}
