#!/usr/bin/env bats
# vdtest plot and plots/*.gp: pictures of real runs and sweep tables, drawn
# by the real gnuplot; each picture checked as a PNG (signature, IHDR size)
# and an SVG (parses as XML, has drawn paths), gnuplot's warnings checked.
bats_require_minimum_version 1.5.0

# the first clause of a run's reason (summary.json): what a title shows first
reason_of() {
    "$PY" -c 'import json, sys; print(json.load(open(sys.argv[1]))["reason"].split("; ")[0])' \
        "$1/summary.json"
}

setup_file() {
    cd "$BATS_TEST_DIRNAME/../.."
    export SRC="$PWD"
    export D="$BATS_FILE_TMPDIR"
    # Debian's python3 (.ci/deps) when there: a pyenv shim costs ~0.5 s a call
    if [ -x /usr/bin/python3 ]; then export PY=/usr/bin/python3; else export PY=python3; fi
    if ! command -v gnuplot >/dev/null 2>&1; then
        return 0 # every test skips with the reason
    fi
    # two real runs of the slalom: the paper's CG (passes) and 0.90 m (rolls over)
    "$VDTEST" run scenarios/iso-slalom-55.yaml -o "$D/s067" 2>/dev/null
    "$VDTEST" run scenarios/iso-slalom-55.yaml --set vehicle.cg_height=0.90 -o "$D/s090" \
        2>/dev/null || [ $? -eq 1 ]
    # a plain-csv trace without a course (straight braking)
    "$VDTEST" run scenarios/braking-100-0-abs.yaml --format csv -o "$D/brake" 2>/dev/null
    # sweep tables in the format of vdtest sweep's results.csv, made from real
    # runs (independent of vdtest sweep): 1-D over the CG height, 2-D CG x speed
    make_table "$D/sweep1" vehicle.cg_height=0.55,0.70,0.80,0.85,0.90
    make_table "$D/sweep2" vehicle.cg_height=0.60,0.75,0.90 \
        "maneuver.initial_speed=45 km/h,55 km/h,65 km/h"
}

# make_table DIR PATH=V1,V2,... [PATH=...]: run every grid point (row-major,
# the last path fastest) and write DIR/results.csv: point, the paths,
# verdict, reason, the KPIs of summary.json (empty for null), RFC 4180 quoting.
make_table() {
    "$PY" - "$VDTEST" "$@" <<'EOF'
import csv, itertools, json, os, subprocess, sys
vdtest, out, axes = sys.argv[1], sys.argv[2], [a.split('=', 1) for a in sys.argv[3:]]
rows, names = [], None
for k, vals in enumerate(itertools.product(*[v.split(',') for _, v in axes])):
    d = os.path.join(out, 'points', str(k))
    cmd = [vdtest, 'run', 'scenarios/iso-slalom-55.yaml', '-o', d, '--rate', '20']
    for (p, _), v in zip(axes, vals):
        cmd += ['--set', p + '=' + v]
    subprocess.run(cmd, stderr=subprocess.DEVNULL, check=False)
    s = json.load(open(os.path.join(d, 'summary.json')))
    names = names or list(s['kpis'])
    kp = ['' if s['kpis'][n] is None else repr(s['kpis'][n]) for n in names]
    rows.append([k, *vals, s['verdict'], s['reason'], *kp])
with open(os.path.join(out, 'results.csv'), 'w', newline='') as f:
    w = csv.writer(f, lineterminator='\n')
    w.writerow(['point', *[p for p, _ in axes], 'verdict', 'reason', *names])
    w.writerows(rows)
EOF
}

setup() {
    cd "$BATS_TEST_DIRNAME/../.."
    if ! command -v gnuplot >/dev/null 2>&1; then
        skip "gnuplot is not installed (sh .ci/deps installs gnuplot-nox)"
    fi
}

# a PNG: the signature, an IHDR chunk first, width and height in [minw, 4000]
png_ok() {
    "$PY" - "$1" "${2:-300}" "${3:-200}" <<'EOF'
import struct, sys
b = open(sys.argv[1], 'rb').read(33)
assert b[:8] == b'\x89PNG\r\n\x1a\n', 'no PNG signature'
n, kind, w, h = struct.unpack('>I4sII', b[8:24])
assert kind == b'IHDR' and n == 13, 'no IHDR chunk'
assert int(sys.argv[2]) <= w <= 4000 and int(sys.argv[3]) <= h <= 4000, (w, h)
EOF
}

# an SVG: well-formed XML, an <svg> root, at least min <path>/<polyline> elements
svg_ok() {
    "$PY" - "$1" "${2:-10}" <<'EOF'
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
assert root.tag.endswith('svg'), root.tag
n = sum(1 for e in root.iter() if e.tag.split('}')[-1] in ('path', 'polyline'))
assert n >= int(sys.argv[2]), n
EOF
}

# the text of an SVG (titles, tic labels, key entries)
svg_text() {
    "$PY" -c 'import sys, xml.etree.ElementTree as ET; print("\n".join(t for e in ET.parse(sys.argv[1]).getroot().iter() for t in [e.text] if t and t.strip()))' "$1"
}

@test "plot --help prints the usage and exits 0" {
    run "$VDTEST" plot --help
    [ "$status" -eq 0 ]
    [[ "$output" == "usage: vdtest plot DIR..."* ]]
    [[ "$output" == *"gnuplot-nox"* ]]
    run "$VDTEST" help plot
    [ "$status" -eq 0 ]
}

@test "a run directory: course and time histories as PNG and SVG next to the data" {
    cp -r "$D/s090" "$BATS_TEST_TMPDIR/r"
    run "$VDTEST" plot "$BATS_TEST_TMPDIR/r" --no-golden
    [ "$status" -eq 0 ]
    [[ "$output" != *"no column with header"* ]]
    [[ "$output" != *"arning"* ]]
    for f in course.png course.svg trace.png trace.svg; do
        [[ "$output" == *"$BATS_TEST_TMPDIR/r/$f"* ]]
    done
    png_ok "$BATS_TEST_TMPDIR/r/course.png" 1000 400
    png_ok "$BATS_TEST_TMPDIR/r/trace.png" 1000 700
    svg_ok "$BATS_TEST_TMPDIR/r/course.svg" 50
    svg_ok "$BATS_TEST_TMPDIR/r/trace.svg" 20
    # the course: cones and set point from course.csv, footprints, the title
    # with the verdict; the time histories: the six panels
    run svg_text "$BATS_TEST_TMPDIR/r/course.svg"
    why="$(reason_of "$D/s090")"
    [[ "$why" == "rollover at t="* ]] # the paper's result: the 0.90 m car rolls over
    [[ "$output" == *"$why"* ]]
    [[ "$output" == *"CG set point"* && "$output" == *"cone"* && "$output" == *"footprint every 0.5 s"* ]]
    run svg_text "$BATS_TEST_TMPDIR/r/trace.svg"
    for l in "speed [km/h]" "steering-wheel angle [deg]" "lateral acceleration" \
        "yaw rate [deg/s]" "roll angle [deg]" "wheel load [kN]" FL FR RL RR; do
        [[ "$output" == *"$l"* ]]
    done
    [[ "$output" != *golden* ]]
    # nothing else left behind (no temporary files)
    [ "$(ls -A "$BATS_TEST_TMPDIR/r" | grep -c '\.tmp\.')" -eq 0 ]
}

@test "a run with its golden: the golden is drawn under the run" {
    run "$VDTEST" plot "$D/s067" -o "$BATS_TEST_TMPDIR/g" --golden golden
    [ "$status" -eq 0 ]
    [[ "$output" != *"no column with header"* ]]
    png_ok "$BATS_TEST_TMPDIR/g/trace.png" 1000 700
    svg_ok "$BATS_TEST_TMPDIR/g/trace.svg" 20
    run svg_text "$BATS_TEST_TMPDIR/g/trace.svg"
    [[ "$output" == *"golden (golden)"* ]]
    # the golden found by default too (golden/ of the working directory), and
    # -o leaves the run directory alone
    run "$VDTEST" plot "$D/s067" -o "$BATS_TEST_TMPDIR/g2" --format svg
    [ "$status" -eq 0 ]
    run svg_text "$BATS_TEST_TMPDIR/g2/trace.svg"
    [[ "$output" == *"golden (golden)"* ]]
    [ ! -e "$D/s067/trace.png" ]
    # a golden directory without this scenario: a note, no overlay
    mkdir -p "$BATS_TEST_TMPDIR/nogold"
    run "$VDTEST" plot "$D/s067" -o "$BATS_TEST_TMPDIR/g3" --golden "$BATS_TEST_TMPDIR/nogold" --format svg
    [ "$status" -eq 0 ]
    [[ "$output" == *"note: no golden for iso-slalom-55"* ]]
}

@test "the golden drawn is the run's: same scenario and vehicle; an edited file drawn with a note" {
    # the SUV's slalom driven by the sedan: its golden (made with the SUV) is
    # not drawn, a warning says why
    "$VDTEST" run scenarios/iso-slalom-55.yaml --set vehicle=vehicles/sedan-1600.yaml \
        -o "$BATS_TEST_TMPDIR/sedan" 2>/dev/null
    run --separate-stderr "$VDTEST" plot "$BATS_TEST_TMPDIR/sedan" -o "$BATS_TEST_TMPDIR/p" --format svg
    [ "$status" -eq 0 ]
    [[ "$stderr" == *"warning: golden golden/iso-slalom-55 not drawn: it was made with vehicle suv-1600, the run with sedan-1600"* ]]
    run svg_text "$BATS_TEST_TMPDIR/p/trace.svg"
    [[ "$output" != *golden* ]]
    # asked for with --golden: drawn, labelled as the other vehicle's
    run --separate-stderr "$VDTEST" plot "$BATS_TEST_TMPDIR/sedan" -o "$BATS_TEST_TMPDIR/q" --format svg --golden golden
    [ "$status" -eq 0 ]
    [[ "$stderr" == *"golden golden/iso-slalom-55 drawn as --golden asks, but it was made with vehicle suv-1600"* ]]
    run svg_text "$BATS_TEST_TMPDIR/q/trace.svg"
    [[ "$output" == *"golden (golden): vehicle suv-1600"* ]]
    # the same vehicle from an edited file (a comment added): the same
    # identity, drawn, labelled, with a note naming the file
    mkdir -p "$BATS_TEST_TMPDIR/w/scenarios" "$BATS_TEST_TMPDIR/w/vehicles"
    cp scenarios/iso-slalom-55.yaml "$BATS_TEST_TMPDIR/w/scenarios/"
    cp vehicles/suv-1600.yaml "$BATS_TEST_TMPDIR/w/vehicles/"
    echo "# an edit" >>"$BATS_TEST_TMPDIR/w/vehicles/suv-1600.yaml"
    "$VDTEST" run "$BATS_TEST_TMPDIR/w/scenarios/iso-slalom-55.yaml" -o "$BATS_TEST_TMPDIR/edited" 2>/dev/null
    run --separate-stderr "$VDTEST" plot "$BATS_TEST_TMPDIR/edited" -o "$BATS_TEST_TMPDIR/e" --format svg
    [ "$status" -eq 0 ]
    [[ "$stderr" == *"note: golden golden/iso-slalom-55 drawn, but it was made from another vehicle file (vehicles/suv-1600.yaml, sha256 "* ]]
    [[ "$stderr" != *warning* ]]
    run svg_text "$BATS_TEST_TMPDIR/e/trace.svg"
    [[ "$output" == *"golden (golden): another vehicle file"* ]]
    # an override (--set) is what a comparison is for: the golden is drawn
    run --separate-stderr "$VDTEST" plot "$D/s090" -o "$BATS_TEST_TMPDIR/o" --format svg
    [ "$status" -eq 0 ]
    [[ "$stderr" != *warning* ]]
    run svg_text "$BATS_TEST_TMPDIR/o/trace.svg"
    [[ "$output" == *"golden (golden)"* ]]
}

@test "the title in two lines: the scenario, vehicle and verdict; the reason" {
    run --separate-stderr "$VDTEST" plot "$D/s090" -o "$BATS_TEST_TMPDIR/t" --format svg --no-golden
    [ "$status" -eq 0 ]
    run svg_text "$BATS_TEST_TMPDIR/t/trace.svg"
    why="$(reason_of "$D/s090")"
    [[ "$why" == "rollover at t="* ]]
    [[ "$output" == *$'\n'"iso-slalom-55 (suv-1600): fail"$'\n'"$why"* ]]
    # one key above the panels for the runs, the wheels' key in theirs
    [ "$(printf '%s\n' "$output" | grep -c '^s090$')" -eq 1 ]
    [ "$(printf '%s\n' "$output" | grep -c '^FL$')" -eq 1 ]
}

# range_holds SVG TRACE COLUMN SCALE LABEL: the panel LABEL of SVG shows the
# extremes of TRACE's COLUMN (times SCALE) with a margin of at least 3 % of
# their span above and below (the script adds 6 %; the values are read off
# the tics, exact to the 0.01 px of gnuplot's coordinates, ~0.01 % here)
range_holds() {
    "$PY" - "$@" <<'EOF'
import csv, gzip, subprocess, sys
svg, trace, col, scale, label = sys.argv[1:6]
rows = list(csv.reader((gzip.open if trace.endswith('.gz') else open)(trace, 'rt')))
k = rows[0].index(col)
v = [float(r[k]) * float(scale) for r in rows[2:]]
lo, hi = min(v), max(v)
out = subprocess.run([sys.executable, 'tests/tools/svgpanels.py', svg], capture_output=True,
                     text=True, check=True).stdout
panel = [l.split('\t') for l in out.splitlines() if l.startswith('PANEL\t' + label + '\t')]
bottom, top = float(panel[0][2]), float(panel[0][3])
print('%s: data %.4g .. %.4g, shown %.4g .. %.4g' % (label, lo, hi, bottom, top))
assert bottom <= lo - 0.03 * (hi - lo) and top >= hi + 0.03 * (hi - lo)
EOF
}

# no_clipping SVG: six panels, every curve at least 5 px inside its frame
# (the 6 % margin is ~11 px of a 203 px panel: half of it is the least a
# peak may keep), no horizontal text (key entries, titles) over a panel
no_clipping() {
    run "$PY" tests/tools/svgpanels.py "$1"
    printf '%s\n' "$output" | grep '^PANEL'
    [ "$status" -eq 0 ]
    [ "$(printf '%s\n' "$output" | grep -c '^PANEL')" -eq 6 ]
    printf '%s\n' "$output" | awk -F'\t' '/^PANEL/ && ($5 < 5 || $6 < 5) { print "too close: " $0; bad = 1 } END { exit bad }'
    ! printf '%s\n' "$output" | grep -P '^TEXT\t.*\tover$'
}

@test "each panel's y range holds every curve's peaks, no key stands on the data" {
    # the double lane change's lateral acceleration peaks at -7.8 and +7.9
    # m/s^2 (its golden); gnuplot's autoscale ended that panel at +-8, the
    # peaks on the frame, and the keys (in the panels) hid the wheel loads
    run --separate-stderr "$VDTEST" plot golden/iso3888-1-dlc-80 -o "$BATS_TEST_TMPDIR/d" --format svg
    [ "$status" -eq 0 ]
    no_clipping "$BATS_TEST_TMPDIR/d/trace.svg"
    range_holds "$BATS_TEST_TMPDIR/d/trace.svg" golden/iso3888-1-dlc-80/trace.csv.gz ay 1 \
        'lateral acceleration [m/s²]'
    # a run over its golden: the range holds both, the run rolling to 50 deg
    # and the golden's (upright) extremes
    run --separate-stderr "$VDTEST" plot "$D/s090" -o "$BATS_TEST_TMPDIR/g" --format svg
    [ "$status" -eq 0 ]
    [[ "$(svg_text "$BATS_TEST_TMPDIR/g/trace.svg")" == *"golden (golden)"* ]]
    no_clipping "$BATS_TEST_TMPDIR/g/trace.svg"
    range_holds "$BATS_TEST_TMPDIR/g/trace.svg" "$D/s090/trace.csv.gz" roll 57.29577951308232 'roll angle [deg]'
    range_holds "$BATS_TEST_TMPDIR/g/trace.svg" golden/iso-slalom-55/trace.csv.gz roll 57.29577951308232 'roll angle [deg]'
    range_holds "$BATS_TEST_TMPDIR/g/trace.svg" golden/iso-slalom-55/trace.csv.gz Fz_FL 0.001 'wheel load [kN]'
    range_holds "$BATS_TEST_TMPDIR/g/trace.svg" "$D/s090/trace.csv.gz" Fz_RR 0.001 'wheel load [kN]'
}

@test "a title too long for the picture is cut with an ellipsis, inside the picture" {
    # three runs with reasons: the second line names each run's
    run --separate-stderr "$VDTEST" plot "$D/s090" "$D/s090" "$D/s090" --label 'CG 0.90 m, first' \
        --label 'CG 0.90 m, second' --label 'CG 0.90 m, third' -o "$BATS_TEST_TMPDIR/t" --no-golden
    [ "$status" -eq 0 ]
    run svg_text "$BATS_TEST_TMPDIR/t/trace.svg"
    local t2
    t2=$(printf '%s\n' "$output" | grep -m1 '^CG 0.90 m, first (fail): rollover')
    [[ "$t2" == *"…" ]]
    # at most 140 characters (~7.7 px each at 12 pt: 1080 of the 1200 px)
    [ "$(printf "%s" "$t2" | wc -m)" -le 140 ]
    # and in both pictures: the title's two lines (the top 45 px) leave the
    # picture's 10 px borders white
    "$PY" - "$BATS_TEST_TMPDIR/t/trace.png" "$BATS_TEST_TMPDIR/t/course.png" <<'EOF'
import sys
sys.path.insert(0, 'tests/tools')
import pngread
for path in sys.argv[1:]:
    img = pngread.read(path)
    ink = [x for y in range(45) for x in range(img.w) if img.dark(x, y)]
    print('%s: title ink from x = %d to %d of %d' % (path, min(ink), max(ink), img.w))
    assert ink and min(ink) >= 10 and max(ink) < img.w - 10
EOF
}

@test "several runs drawn over one another (needs -o)" {
    run "$VDTEST" plot "$D/s067" "$D/s090"
    [ "$status" -eq 2 ]
    [[ "$output" == *"need -o OUTDIR"* ]]
    run "$VDTEST" plot "$D/s067" "$D/s090" -o "$BATS_TEST_TMPDIR/both" --format png
    [ "$status" -eq 0 ]
    [ "$(echo "$output" | grep -c '\.png$')" -eq 2 ]
    [ ! -e "$BATS_TEST_TMPDIR/both/course.svg" ]
    png_ok "$BATS_TEST_TMPDIR/both/course.png" 1000 400
    png_ok "$BATS_TEST_TMPDIR/both/trace.png" 1000 700
    run "$VDTEST" plot "$D/s067" "$D/s090" -o "$BATS_TEST_TMPDIR/both" --format svg
    [ "$status" -eq 0 ]
    run svg_text "$BATS_TEST_TMPDIR/both/trace.svg"
    [[ "$output" == *"s067 (pass)"* && "$output" == *"s090 (fail)"* ]]
}

@test "a plain-csv trace without a course: the path from above only" {
    run "$VDTEST" plot "$D/brake" -o "$BATS_TEST_TMPDIR/b" --format svg
    [ "$status" -eq 0 ]
    [[ "$output" != *"arning"* ]]
    svg_ok "$BATS_TEST_TMPDIR/b/course.svg" 10
    run svg_text "$BATS_TEST_TMPDIR/b/course.svg"
    [[ "$output" == *"CG path"* ]]
    [[ "$output" != *"cone"* ]]
}

@test "a 1-D sweep table: the verdict and each KPI against the parameter" {
    run "$VDTEST" plot "$D/sweep1" -o "$BATS_TEST_TMPDIR/s1"
    [ "$status" -eq 0 ]
    [[ "$output" != *"no column with header"* ]]
    [[ "$output" != *"arning"* ]]
    png_ok "$BATS_TEST_TMPDIR/s1/sweep.png" 1000 800
    svg_ok "$BATS_TEST_TMPDIR/s1/sweep.svg" 30
    [ ! -e "$BATS_TEST_TMPDIR/s1/map.png" ]
    run svg_text "$BATS_TEST_TMPDIR/s1/sweep.svg"
    [[ "$output" == *"sweep1: 5 points: "*" rollover"* ]]
    for l in vehicle.cg_height pass fail rollover max_roll_deg max_ay_mps2 cone_hits rollover_time_s; do
        [[ "$output" == *"$l"* ]]
    done
    # one KPI: the README's picture
    run "$VDTEST" plot "$D/sweep1" -o "$BATS_TEST_TMPDIR/s1k" --kpis max_roll_deg --format svg
    [ "$status" -eq 0 ]
    run svg_text "$BATS_TEST_TMPDIR/s1k/sweep.svg"
    [[ "$output" == *max_roll_deg* && "$output" != *max_ay_mps2* ]]
    run "$VDTEST" plot "$D/sweep1" -o "$BATS_TEST_TMPDIR/s1k" --kpis max_rol_deg
    [ "$status" -eq 2 ]
    [[ "$output" == *"'max_rol_deg' is not a KPI"*"max_roll_deg"* ]]
}

@test "a 2-D sweep table: the pass/fail map and the KPI maps" {
    run "$VDTEST" plot "$D/sweep2" -o "$BATS_TEST_TMPDIR/s2"
    [ "$status" -eq 0 ]
    [[ "$output" != *"no column with header"* ]]
    [[ "$output" != *"arning"* ]]
    png_ok "$BATS_TEST_TMPDIR/s2/map.png" 800 500
    png_ok "$BATS_TEST_TMPDIR/s2/sweep.png" 1000 800
    svg_ok "$BATS_TEST_TMPDIR/s2/map.svg" 9
    svg_ok "$BATS_TEST_TMPDIR/s2/sweep.svg" 30
    run svg_text "$BATS_TEST_TMPDIR/s2/map.svg"
    # the unit of "45 km/h" on the axis, a key entry per verdict present
    [[ "$output" == *"maneuver.initial_speed [km/h]"* ]]
    [[ "$output" == *"vehicle.cg_height"* && "$output" == *"pass"* ]]
}

@test "zipped parameters are one axis; three independent ones are refused" {
    # the 1-D table with a second column that follows the first
    "$PY" - "$D/sweep1/results.csv" "$BATS_TEST_TMPDIR/z/results.csv" <<'EOF'
import csv, os, sys
rows = list(csv.reader(open(sys.argv[1])))
os.makedirs(os.path.dirname(sys.argv[2]))
with open(sys.argv[2], 'w', newline='') as f:
    w = csv.writer(f, lineterminator='\n')
    for i, r in enumerate(rows):
        w.writerow(r[:2] + ['vehicle.mass' if i == 0 else str(1500 + 100 * i)] + r[2:])
EOF
    run "$VDTEST" plot "$BATS_TEST_TMPDIR/z" --format svg
    [ "$status" -eq 0 ]
    [ -e "$BATS_TEST_TMPDIR/z/sweep.svg" ] && [ ! -e "$BATS_TEST_TMPDIR/z/map.svg" ]
    # a parameter with text values (road.mu: dry, wet, ...): one tic per row
    mkdir -p "$BATS_TEST_TMPDIR/text"
    sed -e '1s/vehicle.cg_height/road.mu/' -e '2,$s/^\([0-9]*\),[0-9.]*,/\1,mu-\1,/' \
        "$D/sweep1/results.csv" >"$BATS_TEST_TMPDIR/text/results.csv"
    run "$VDTEST" plot "$BATS_TEST_TMPDIR/text" --format svg --kpis max_roll_deg
    [ "$status" -eq 0 ]
    run svg_text "$BATS_TEST_TMPDIR/text/sweep.svg"
    [[ "$output" == *"mu-0"* && "$output" == *"mu-4"* && "$output" == *road.mu* ]]
    mkdir -p "$BATS_TEST_TMPDIR/three"
    printf 'point,a,b,c,verdict,reason,k\n' >"$BATS_TEST_TMPDIR/three/results.csv"
    for i in 0 1 2 3 4 5 6 7; do
        printf '%d,%d,%d,%d,pass,,1\n' $i $((i / 4)) $((i / 2 % 2)) $((i % 2)) >>"$BATS_TEST_TMPDIR/three/results.csv"
    done
    run "$VDTEST" plot "$BATS_TEST_TMPDIR/three"
    [ "$status" -eq 2 ]
    [[ "$output" == *"3 independent swept parameters (a, b, c)"* ]]
}

@test "real sweeps from vdtest sweep: 1-D and 2-D" {
    if ! "$VDTEST" sweep --help >/dev/null 2>&1; then
        skip "vdtest sweep is not built yet"
    fi
    mkdir -p "$BATS_TEST_TMPDIR/sw"
    cat >"$BATS_TEST_TMPDIR/sw/cg.yaml" <<EOF
name: cg-plot-test
scenario: $SRC/scenarios/iso-slalom-55.yaml
grid:
  vehicle.cg_height: {from: 0.60, to: 0.95, step: 0.05}
EOF
    run "$VDTEST" sweep "$BATS_TEST_TMPDIR/sw/cg.yaml" -o "$BATS_TEST_TMPDIR/sw/out" -j 2
    [ "$status" -eq 0 ]
    run "$VDTEST" plot "$BATS_TEST_TMPDIR/sw/out"
    [ "$status" -eq 0 ]
    [[ "$output" != *"arning"* ]]
    png_ok "$BATS_TEST_TMPDIR/sw/out/sweep.png" 1000 800
    svg_ok "$BATS_TEST_TMPDIR/sw/out/sweep.svg" 30
    run svg_text "$BATS_TEST_TMPDIR/sw/out/sweep.svg"
    [[ "$output" == *"cg-plot-test (iso-slalom-55.yaml): 8 points"* ]]
    [[ "$output" == *max_roll_deg* && "$output" == *rollover* ]]
    # a 2-D sweep: the map
    cat >"$BATS_TEST_TMPDIR/sw/cgv.yaml" <<EOF
name: cg-speed-plot-test
scenario: $SRC/scenarios/iso-slalom-55.yaml
grid:
  vehicle.cg_height: [0.6, 0.9]
  maneuver.initial_speed: {from: 45 km/h, to: 65 km/h, step: 10 km/h}
EOF
    run "$VDTEST" sweep "$BATS_TEST_TMPDIR/sw/cgv.yaml" -o "$BATS_TEST_TMPDIR/sw/out2" -j 2
    [ "$status" -eq 0 ]
    run "$VDTEST" plot "$BATS_TEST_TMPDIR/sw/out2" --kpis max_roll_deg
    [ "$status" -eq 0 ]
    [[ "$output" != *"arning"* ]]
    png_ok "$BATS_TEST_TMPDIR/sw/out2/map.png" 800 500
    svg_ok "$BATS_TEST_TMPDIR/sw/out2/map.svg" 6
    run svg_text "$BATS_TEST_TMPDIR/sw/out2/map.svg"
    [[ "$output" == *"maneuver.initial_speed [km/h]"* && "$output" == *"6 points"* ]]
}

@test "a swept parameter written in mixed units is drawn from its SI column" {
    mkdir -p "$BATS_TEST_TMPDIR/mx"
    cat >"$BATS_TEST_TMPDIR/mx/mixed.yaml" <<EOF
name: mixed-units
scenario: $SRC/scenarios/step-steer-80.yaml
grid:
  maneuver.initial_speed: [36 km/h, 15 m/s, 72 km/h, 25]
EOF
    run "$VDTEST" sweep "$BATS_TEST_TMPDIR/mx/mixed.yaml" -o "$BATS_TEST_TMPDIR/mx/out" -j 2
    [ "$status" -eq 0 ]
    run "$VDTEST" plot "$BATS_TEST_TMPDIR/mx/out" --format svg --kpis max_ay_mps2
    [ "$status" -eq 0 ]
    run svg_text "$BATS_TEST_TMPDIR/mx/out/sweep.svg"
    # the x axis in m/s (10, 15, 20, 25 m/s), not the numbers as written (36, 15, 72, 25)
    [[ "$output" == *"maneuver.initial_speed [m/s]"* ]]
    [[ "$output" != *"70"* ]]
}

@test "gnuplot missing: a clear message, exit 3, nothing written" {
    # a PATH with what the scripts need (sh, gzip, head, tr) but no gnuplot
    mkdir -p "$BATS_TEST_TMPDIR/bin"
    for t in sh gzip head tr; do ln -s "$(command -v $t)" "$BATS_TEST_TMPDIR/bin/$t"; done
    cp -r "$D/s067" "$BATS_TEST_TMPDIR/r"
    PATH="$BATS_TEST_TMPDIR/bin" run "$VDTEST" plot "$BATS_TEST_TMPDIR/r"
    [ "$status" -eq 3 ]
    [[ "$output" == *"gnuplot not found: install gnuplot-nox"* ]]
    [ "$(ls "$BATS_TEST_TMPDIR/r" | grep -c -e png -e svg)" -eq 0 ]
}

@test "gnuplot failing: its stderr shown, exit 3, no picture left" {
    # a real failure: a trace with the header and units but no rows
    mkdir -p "$BATS_TEST_TMPDIR/e"
    cp "$D/s067/summary.json" "$BATS_TEST_TMPDIR/e/"
    gzip -dc "$D/s067/trace.csv.gz" | head -n 2 | gzip >"$BATS_TEST_TMPDIR/e/trace.csv.gz"
    run "$VDTEST" plot "$BATS_TEST_TMPDIR/e" --no-golden
    [ "$status" -eq 3 ]
    [[ "$output" == *"no valid points"* ]]
    [[ "$output" == *"gnuplot failed (exit status 1) on "*"course.gp"* ]]
    [ "$(ls -A "$BATS_TEST_TMPDIR/e" | grep -c -v -e summary.json -e trace.csv.gz)" -eq 0 ]
    # a gnuplot that writes nothing and fails
    mkdir -p "$BATS_TEST_TMPDIR/fake"
    printf '#!/bin/sh\necho "fake gnuplot: cannot draw" >&2\nexit 4\n' >"$BATS_TEST_TMPDIR/fake/gnuplot"
    chmod +x "$BATS_TEST_TMPDIR/fake/gnuplot"
    PATH="$BATS_TEST_TMPDIR/fake:$PATH" run "$VDTEST" plot "$D/s067" -o "$BATS_TEST_TMPDIR/f"
    [ "$status" -eq 3 ]
    [[ "$output" == *"fake gnuplot: cannot draw"* ]]
    [[ "$output" == *"exit status 4"* ]]
    [ -z "$(ls -A "$BATS_TEST_TMPDIR/f")" ]
}

@test "bad input: exit 2 with a message" {
    run "$VDTEST" plot "$BATS_TEST_TMPDIR/nonexistent"
    [ "$status" -eq 2 ]
    [[ "$output" == *"nonexistent: no such directory"* ]]
    mkdir -p "$BATS_TEST_TMPDIR/empty"
    run "$VDTEST" plot "$BATS_TEST_TMPDIR/empty"
    [ "$status" -eq 2 ]
    [[ "$output" == *"neither a run (summary.json) nor a sweep (results.csv)"* ]]
    run "$VDTEST" plot
    [ "$status" -eq 2 ]
    run "$VDTEST" plot "$D/s067" --format gif
    [ "$status" -eq 2 ]
    # a trace without the signals drawn
    mkdir -p "$BATS_TEST_TMPDIR/few"
    cp "$D/s067/summary.json" "$BATS_TEST_TMPDIR/few/"
    gzip -dc "$D/s067/trace.csv.gz" | cut -d, -f1-11 | gzip >"$BATS_TEST_TMPDIR/few/trace.csv.gz"
    run "$VDTEST" plot "$BATS_TEST_TMPDIR/few"
    [ "$status" -eq 2 ]
    [[ "$output" == *"lacks signals the plots draw: stw_angle, ay, yaw_vel, Fz_FL, Fz_FR, Fz_RL, Fz_RR"* ]]
    # a table that is not a sweep's
    mkdir -p "$BATS_TEST_TMPDIR/t"
    printf 'a,b\n1,2\n' >"$BATS_TEST_TMPDIR/t/results.csv"
    run "$VDTEST" plot "$BATS_TEST_TMPDIR/t"
    [ "$status" -eq 2 ]
    [[ "$output" == *"not a sweep table"* ]]
    # a summary that is not JSON
    mkdir -p "$BATS_TEST_TMPDIR/j"
    echo '{"scenario": ' >"$BATS_TEST_TMPDIR/j/summary.json"
    run "$VDTEST" plot "$BATS_TEST_TMPDIR/j"
    [ "$status" -eq 2 ]
    [[ "$output" == *"summary.json:"* ]]
}

@test "the scripts are found from the binary, wherever the working directory" {
    cp -r "$D/s067" "$BATS_TEST_TMPDIR/r"
    cd "$BATS_TEST_TMPDIR"
    run "$VDTEST" plot r --format png
    [ "$status" -eq 0 ]
    png_ok r/course.png 1000 400
    VDTEST_PLOTS="$BATS_TEST_TMPDIR" run "$VDTEST" plot r --format png
    [ "$status" -eq 3 ]
    [[ "$output" == *"VDTEST_PLOTS=$BATS_TEST_TMPDIR does not hold the gnuplot scripts"* ]]
}

@test "the scripts run on their own (gnuplot -e ... plots/NAME.gp)" {
    run gnuplot -d -e "trace='$D/brake/trace.csv'; out='$BATS_TEST_TMPDIR/t.png'" plots/trace.gp
    [ "$status" -eq 0 ]
    [[ "$output" != *"arning"* ]]
    png_ok "$BATS_TEST_TMPDIR/t.png" 1000 700
    run gnuplot -d -e "trace='$D/s067/trace.csv.gz'; course='$D/s067/course.csv'; out='$BATS_TEST_TMPDIR/c'" plots/course.gp
    [ "$status" -eq 0 ]
    png_ok "$BATS_TEST_TMPDIR/c.png" 1000 400
    svg_ok "$BATS_TEST_TMPDIR/c.svg" 50
    # the sweep scripts take their parameter and KPIs from the header
    run gnuplot -d -e "table='$D/sweep1/results.csv'; out='$BATS_TEST_TMPDIR/s.svg'" plots/sweep.gp
    [ "$status" -eq 0 ]
    svg_ok "$BATS_TEST_TMPDIR/s.svg" 30
    run gnuplot -d -e "table='$D/sweep2/results.csv'; out='$BATS_TEST_TMPDIR/m.png'" plots/map.gp
    [ "$status" -eq 0 ]
    png_ok "$BATS_TEST_TMPDIR/m.png" 800 500
    # a path with a quote and a space reaches gzip intact
    mkdir -p "$BATS_TEST_TMPDIR/it's here"
    cp "$D/s067/trace.csv.gz" "$BATS_TEST_TMPDIR/it's here/"
    run gnuplot -d -e "trace='$BATS_TEST_TMPDIR/it''s here/trace.csv.gz'; out='$BATS_TEST_TMPDIR/q.png'" plots/trace.gp
    [ "$status" -eq 0 ]
    [[ "$output" != *"arning"* ]]
    png_ok "$BATS_TEST_TMPDIR/q.png" 1000 700
}
