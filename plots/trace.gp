# vdtest — a run's time histories: speed, steering-wheel angle, lateral
# acceleration, yaw rate, roll and the four wheel loads, with the golden
# reference drawn underneath when one is given.
#
#   gnuplot -d -e "trace='out/step-steer-80/trace.csv.gz'; \
#                  golden='golden/step-steer-80/trace.csv.gz'; out='step'" plots/trace.gp
#
# Variables (set with -e before the script; all but trace are optional):
#   trace          the run's trace (.csv or .csv.gz; line 1 names, line 2
#                  units); the columns timer, vx, stw_angle, ay, yaw_vel,
#                  roll, Fz_FL, Fz_FR, Fz_RL, Fz_RR are found by name
#   label          the run's name in the key (default 'run')
#   trace2..trace9 more runs drawn over the first, label2..label9 their names
#   golden         a golden trace of the same scenario, drawn wide and grey
#                  under the runs; golden_label its name (default 'golden')
#   title          the figure's title
#   out            output file without extension (default 'trace'); a name
#                  ending in .png or .svg writes only that file
#   formats        'png svg' (default), 'png' or 'svg'
#   width_px, height_px   picture size (default 1200 x 900)

set encoding utf8
if (!exists("trace")) { print "trace.gp: set trace='DIR/trace.csv.gz'"; exit status 2 }
if (!exists("out")) out = 'trace'
if (!exists("formats")) formats = 'png svg'
if (!exists("label")) label = 'run'
if (!exists("golden_label")) golden_label = 'golden'
if (!exists("title")) title = ''
if (!exists("width_px")) width_px = 1200
if (!exists("height_px")) height_px = 900

shq(s) = (_p = strstrt(s, "'"), _p == 0 ? s : s[1:_p-1] . "'\\''" . shq(s[_p+1:]))
isgz(f) = strlen(f) > 3 && f[strlen(f)-2:] eq '.gz'
src(f) = isgz(f) ? "< gzip -dc '" . shq(f) . "'" : f
ext(f) = strlen(f) > 4 ? f[strlen(f)-3:] : ''
if (ext(out) eq '.png' || ext(out) eq '.svg') { formats = ext(out)[2:]; outfile(fmt) = out } \
else { outfile(fmt) = out . '.' . fmt }

nruns = 1
do for [i = 2:9] { if (exists('trace' . i)) { nruns = i } }
tr(i) = i == 1 ? trace : value('trace' . i)
lab(i) = i == 1 ? label : (exists('label' . i) ? value('label' . i) : sprintf('run %d', i))
has_golden = exists("golden") && golden ne ''
array runcolor[6] = ['#1f5fbf', '#c0203f', '#2a9d3a', '#8a4fbf', '#b07a00', '#404040']
rc(i) = runcolor[(i - 1) % 6 + 1]
array wheelcolor[4] = ['#1f5fbf', '#c0203f', '#2a9d3a', '#b07a00']
array wheel[4] = ['FL', 'FR', 'RL', 'RR']
gcolor = '#b4b4b4'

# ---- read each trace once: the ten columns, in SI, into $runN / $golden ----
set datafile separator ','
set datafile columnheaders
do for [i = 1:nruns] {
    eval sprintf('set table $run%d', i)
    plot src(tr(i)) every ::1 using 'timer':'vx':'stw_angle':'ay':'yaw_vel':'roll': \
        'Fz_FL':'Fz_FR':'Fz_RL':'Fz_RR' with table
    unset table
}
if (has_golden) {
    set table $golden
    plot src(golden) every ::1 using 'timer':'vx':'stw_angle':'ay':'yaw_vel':'roll': \
        'Fz_FL':'Fz_FR':'Fz_RL':'Fz_RR' with table
    unset table
}
set datafile separator whitespace
set datafile nocolumnheaders
run(i) = '$run' . i
gsrc = has_golden ? '$golden' : '$run1'   # drawn only when has_golden

# one panel: column c of every run scaled by k; the golden underneath
array ylab[5] = ['speed [km/h]', 'steering-wheel angle [deg]', 'lateral acceleration [m/s²]', \
                 'yaw rate [deg/s]', 'roll angle [deg]']
array col[5] = [2, 3, 4, 5, 6]
array scale[5] = [3.6, 180 / pi, 1, 180 / pi, 180 / pi]

# a signal that is constant in every trace (no steering while braking
# straight) gets a range of its own instead of gnuplot's "empty y range"
array yfix[5]
do for [p = 1:5] {
    _lo = 1e300; _hi = -1e300
    do for [i = 1:nruns + has_golden] {
        stats (i <= nruns ? run(i) : gsrc) using (column(col[p]) * scale[p]) nooutput
        _lo = STATS_min < _lo ? STATS_min : _lo; _hi = STATS_max > _hi ? STATS_max : _hi
    }
    _a = abs(_lo) > abs(_hi) ? abs(_lo) : abs(_hi)
    yfix[p] = (_hi - _lo <= 1e-9 + 1e-6 * _a) ? (_lo + _hi) / 2 : NaN
}

do for [fmt in formats] {
    if (fmt eq 'png') {
        set terminal pngcairo size width_px, height_px noenhanced font 'sans,10' background '#ffffff'
    } else {
        set terminal svg size width_px, height_px noenhanced font 'sans,10' background '#ffffff'
    }
    set output outfile(fmt)
    set multiplot layout 3, 2 title title font 'sans,12' margins 0.07, 0.98, 0.06, 0.93 spacing 0.07, 0.07
    set grid lt 1 lc rgb '#e2e2e2' lw 1
    set key top right font 'sans,9' samplen 2.5 opaque box lc rgb '#cccccc'
    set xlabel 'time [s]' offset 0, 0.4
    do for [p = 1:5] {
        set ylabel ylab[p]
        if (yfix[p] == yfix[p]) { set yrange [yfix[p] - 1 : yfix[p] + 1] } else { set yrange [*:*] }
        plot for [g = 1:has_golden] gsrc using 1:(column(col[p]) * scale[p]) \
                with lines lw 4 lc rgb gcolor title golden_label, \
            for [i = 1:nruns] run(i) using 1:(column(col[p]) * scale[p]) \
            with lines lw 1.5 lc rgb rc(i) title lab(i)
    }
    set ylabel 'wheel load [kN]'
    set yrange [*:*]
    if (nruns > 1) {
        set key top center horizontal maxrows 2 width -1
    }
    # one run: a colour per wheel; several: the same colours, a dash per run
    plot for [g = 1:has_golden] for [w = 1:4] gsrc using 1:(column(6 + w) / 1000) \
            with lines lw 4 lc rgb gcolor title (w == 1 ? golden_label : ''), \
        for [i = 1:nruns] for [w = 1:4] run(i) using 1:(column(6 + w) / 1000) \
            with lines lw 1.3 dt i lc rgb wheelcolor[w] title (nruns == 1 ? wheel[w] : ''), \
        for [w = 1:4 * (nruns > 1)] keyentry with lines lw 1.3 lc rgb wheelcolor[w] title wheel[w], \
        for [i = 1:nruns * (nruns > 1)] keyentry with lines lw 1.3 dt i lc rgb '#000000' title lab(i)
    unset multiplot
    set output
}
