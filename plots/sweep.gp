# vdtest — a 1-D sweep: the verdict and each KPI against the swept parameter.
#
#   gnuplot -d -e "table='out/sweep/results.csv'; out='out/sweep/sweep'" plots/sweep.gp
#
# The table is vdtest sweep's results.csv: point, the swept parameter
# paths, verdict, reason, then the KPIs by name (empty for null); a reason
# with commas is a quoted field. Columns are found by name.
#
# Variables (set with -e before the script; all but table are optional):
#   table          results.csv
#   param          the column on the x axis (default: the table's second column)
#   xlabel         its axis label (default: param)
#   xnumeric       1: param is a number, possibly with a unit ("0.9",
#                  "55 km/h"; default); 0: text values, one tic per row
#   kpis           the KPI columns to draw, separated by spaces (default:
#                  every column after reason)
#   title          the figure's title
#   cols           panels per row (default: 1 for up to two panels, 2 up to
#                  six, else 3)
#   out            output file without extension (default 'sweep'); a name
#                  ending in .png or .svg writes only that file
#   formats        'png svg' (default), 'png' or 'svg'
#   width_px, panel_px   picture width, height per row of panels
#
# Marks: pass a green dot, fail an orange triangle, a fail whose reason
# says rollover a red square, error (no KPIs) a black cross on the verdict
# panel. A grey line joins the points in the order of the parameter.

set encoding utf8
if (!exists("table")) { print "sweep.gp: set table='DIR/results.csv'"; exit status 2 }
if (!exists("out")) out = 'sweep'
if (!exists("formats")) formats = 'png svg'
if (!exists("title")) title = ''
if (!exists("xnumeric")) xnumeric = 1

shq(s) = (_p = strstrt(s, "'"), _p == 0 ? s : s[1:_p-1] . "'\\''" . shq(s[_p+1:]))
ext(f) = strlen(f) > 4 ? f[strlen(f)-3:] : ''
if (ext(out) eq '.png' || ext(out) eq '.svg') { formats = ext(out)[2:]; outfile(fmt) = out } \
else { outfile(fmt) = out . '.' . fmt }

# the header line: column numbers by name, and the defaults (names never
# hold spaces or commas)
_hdr = system("head -n 1 '" . shq(table) . "' | tr -d '\r' | tr ',' ' '")
if (!exists("param")) { param = word(_hdr, 2) }
if (!exists("kpis")) {
    kpis = ''; _after = 0
    do for [_i = 1:words(_hdr)] {
        if (_after) { kpis = kpis . ' ' . word(_hdr, _i) }
        if (word(_hdr, _i) eq 'reason') { _after = 1 }
    }
}
colno(name) = (_c = 0, sum [_i = 1:words(_hdr)] (_c == 0 && word(_hdr, _i) eq name ? (_c = _i, 0) : 0), _c)
if (!exists("xlabel")) xlabel = param
nk = words(kpis)

# verdict classes: 1 pass, 2 fail, 3 fail by rollover, 4 error (or anything else)
cls(v, r) = v eq 'pass' ? 1 : (v eq 'fail' ? (strstrt(r, 'rollover') > 0 ? 3 : 2) : 4)
array clsname[4] = ['pass', 'fail', 'fail: rollover', 'error']
array clscolor[4] = ['#2a9d3a', '#f07800', '#d00000', '#000000']
array clspt[4] = [7, 9, 5, 2]
array clsps[4] = [1.1, 1.3, 1.1, 1.5]

# ---- the table into datablocks: $t (x, class), $kN (x, class, KPI N) ---------
set datafile separator ','
set datafile columnheaders
xval(r) = xnumeric ? column(param) : r
set table $t
plot table using (xval($0)):(cls(strcol('verdict'), strcol('reason'))) with table
unset table
# a KPI's rows with a value (an empty field is no point; valid() rather than
# strcol(), which returns stale text for an empty last field)
array kvalid[nk > 0 ? nk : 1]
do for [k = 1:nk] {
    _col = colno(word(kpis, k))
    if (_col == 0) { print sprintf("sweep.gp: no column with header \"%s\" in %s", word(kpis, k), table); exit status 2 }
    stats table using (valid(_col)) nooutput
    kvalid[k] = STATS_sum
    if (kvalid[k] > 0) {
        eval sprintf('set table $k%d', k)
        plot table using (xval($0)):(cls(strcol('verdict'), strcol('reason'))):(column(_col)) with table
        unset table
    }
}
set table $labels
plot table using (strcol(param)) with table
unset table
set datafile separator whitespace
set datafile nocolumnheaders
n = |$t|

# one x range for every panel (a KPI with values at a few points only
# must not get a range of its own)
stats $t using 1 nooutput
_xp = STATS_max > STATS_min ? 0.03 * (STATS_max - STATS_min) : (STATS_max != 0 ? 0.05 * abs(STATS_max) : 0.5)
xlo = xnumeric ? STATS_min - _xp : -0.5; xhi = xnumeric ? STATS_max + _xp : STATS_max + 0.5

npanels = 1 + nk
if (!exists("cols")) { cols = npanels <= 2 ? 1 : (npanels <= 6 ? 2 : 3) }
rows = ceil(npanels * 1.0 / cols)
if (!exists("width_px")) { width_px = cols == 1 ? 900 : (cols == 2 ? 1200 : 1500) }
if (!exists("panel_px")) { panel_px = cols == 1 ? 300 : 240 }
# one column: the verdict panel a strip above the KPIs, each panel placed by
# hand; more columns: a grid of equal panels
vstrip = 0.6
head_px = 40.0
height_px = cols == 1 ? ceil((vstrip + nk) * panel_px + head_px) : rows * panel_px + 50
place(j) = cols > 1 ? 0 : (_h = (j == 0 ? vstrip : 1.0) * panel_px / height_px, \
    _y = 1 - head_px / height_px - (j == 0 ? vstrip : vstrip + j) * 1.0 * panel_px / height_px, 1)

do for [fmt in formats] {
    if (fmt eq 'png') {
        set terminal pngcairo size width_px, height_px noenhanced font 'sans,10' background '#ffffff'
    } else {
        set terminal svg size width_px, height_px noenhanced font 'sans,10' background '#ffffff'
    }
    set output outfile(fmt)
    if (cols > 1) {
        set multiplot layout rows, cols title title font 'sans,12'
    } else {
        set multiplot title title font 'sans,12'
    }
    set grid lt 1 lc rgb '#e2e2e2' lw 1
    set lmargin 10
    set xlabel xlabel offset 0, 0.4
    unset key
    set offsets 0, 0, graph 0.05, graph 0.05
    set xrange [xlo:xhi]
    if (!xnumeric) {
        set xtics rotate by -45 ()
        do for [_r = 1:n] { set xtics add ($labels[_r] _r - 1) }
    }
    # the verdict
    set ylabel 'verdict'
    set yrange [0.5:4.5] reverse
    if (place(0)) { set origin 0, _y; set size 1, _h }
    set ytics ('pass' 1, 'fail' 2, 'rollover' 3, 'error' 4)
    plot $t using 1:2 smooth unique with lines lc rgb '#c8c8c8', \
        for [c = 1:4] $t using 1:($2 == c ? $2 : NaN) with points pt clspt[c] ps clsps[c] \
            lc rgb clscolor[c] title clsname[c]
    set yrange [*:*] noreverse
    set ytics autofreq
    # each KPI
    do for [k = 1:nk] {
        set ylabel word(kpis, k)
        if (place(k)) { set origin 0, _y; set size 1, _h }
        # a constant KPI (cone_hits 0 everywhere) gets a range of its own
        # instead of gnuplot's "empty y range" adjustment; no values: an
        # empty panel that says so
        set yrange [*:*]
        if (kvalid[k] > 0) {
            stats '$k' . k using 3 nooutput
            _a = abs(STATS_min) > abs(STATS_max) ? abs(STATS_min) : abs(STATS_max)
            if (STATS_max - STATS_min <= 1e-4 * _a || STATS_max == STATS_min) {
                _h = _a > 0 ? 5e-3 * _a : 1
                set yrange [(STATS_min + STATS_max) / 2 - _h : (STATS_min + STATS_max) / 2 + _h]
            } else {
                set yrange [*:*]
            }
            plot '$k' . k using 1:3 smooth unique with lines lc rgb '#c8c8c8', \
                for [c = 1:4] '$k' . k using 1:($2 == c ? $3 : NaN) with points \
                    pt clspt[c] ps clsps[c] lc rgb clscolor[c]
        } else {
            set yrange [0:1]
            set label 1 'no values' at graph 0.5, graph 0.5 center
            plot '$t' using 1:(NaN) notitle, 2 notitle
            unset label 1
        }
    }
    unset multiplot
    set output
}
