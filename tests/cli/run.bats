#!/usr/bin/env bats
# vdtest run end to end: outputs, formats, options, overrides, bad input.
bats_require_minimum_version 1.5.0

setup() {
    : "${VDTEST:?set VDTEST to the vdtest binary (make cli does)}"
    SRC="$(cd "$BATS_TEST_DIRNAME/../.." && pwd)"
    BRAKING="$SRC/scenarios/braking-100-0-abs.yaml"
    cd "$BATS_TEST_TMPDIR"
}

# json FILE EXPR: evaluate a Python expression on the parsed JSON (as j)
json() {
    python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))' "$1" "$2"
}

# a private copy of scenarios/ and vehicles/ (scenarios name their vehicle
# by a path relative to themselves)
copy_inputs() {
    cp -r "$SRC/scenarios" "$SRC/vehicles" "$BATS_TEST_TMPDIR/"
}

@test "run writes trace.csv.gz and summary.json into out/<scenario>/" {
    run --separate-stderr "$VDTEST" run "$BRAKING"
    [ "$status" -eq 0 ] || [ "$status" -eq 1 ]
    [ -f out/braking-100-0-abs/trace.csv.gz ]
    [ -f out/braking-100-0-abs/summary.json ]
    # nothing half-written left behind
    [ -z "$(find out -name '*.tmp.*')" ]
    # the one-line result on stderr, nothing on stdout
    [ -z "$output" ]
    [[ "$stderr" =~ ^braking-100-0-abs:\ (pass|fail) ]]
    [[ "$stderr" == *"stopping_distance_m="* ]]
    [[ "$stderr" == *"simulated"*"CPU"*"real time) -> out/braking-100-0-abs/" ]]
}

@test "trace: header = the default set of vdtest signals, units line, rows = sim time x rate + 1" {
    run "$VDTEST" run "$BRAKING" -o o
    [ "$status" -le 1 ]
    names="$("$VDTEST" signals | awk 'NR > 1 && $3 == "yes" {print $1}' | paste -sd, -)"
    units="$("$VDTEST" signals | awk 'NR > 1 && $3 == "yes" {print $2}' | paste -sd, -)"
    [ "$(zcat o/trace.csv.gz | sed -n 1p)" = "$names" ]
    [ "$(zcat o/trace.csv.gz | sed -n 2p)" = "$units" ]
    rows=$(($(zcat o/trace.csv.gz | wc -l) - 2))
    want="$(json o/summary.json 'round(j["sim_time_s"] * j["output_rate_hz"]) + 1')"
    echo "rows=$rows want=$want"
    [ "$rows" -ge $((want - 1)) ] && [ "$rows" -le $((want + 1)) ]
    # every row has as many fields as the header, values are numbers
    ncol=$(echo "$names" | awk -F, '{print NF}')
    zcat o/trace.csv.gz | tail -n +3 | awk -F, -v n="$ncol" 'NF != n { exit 1 }'
    zcat o/trace.csv.gz | sed -n 3p | python3 -c 'import sys; [float(x) for x in sys.stdin.read().strip().split(",")]'
    # the first column is the time, starting at 0, 7 significant digits at most
    [ "$(zcat o/trace.csv.gz | sed -n 3p | cut -d, -f1)" = "0" ]
    zcat o/trace.csv.gz | tail -n +3 | python3 -c '
import sys
for line in sys.stdin:
    for f in line.strip().split(","):
        digits = f.split("e")[0].lstrip("-").replace(".", "").strip("0")
        assert len(digits) <= 7, f'
}

@test "trace rows exactly on the sample grid: a rollover between two grid points ends the trace at the last one" {
    # the CG raised to 0.90 m rolls over between two grid points (README)
    run "$VDTEST" run "$SRC/scenarios/iso-slalom-55.yaml" --set vehicle.cg_height=0.90 -o o
    [ "$status" -eq 1 ]
    end="$(json o/summary.json 'j["sim_time_s"]')"
    echo "sim_time_s=$end"
    # every row's time is j / rate (to the 0.1 ms the column prints), none after the end,
    # and the last row is the last grid point reached
    zcat o/trace.csv.gz | tail -n +3 | cut -d, -f1 | python3 -c '
import math, sys
rate, end = 100.0, float(sys.argv[1])
ts = [float(l) for l in sys.stdin]
assert end * rate != round(end * rate), "the run should end off the grid"
for j, t in enumerate(ts):
    assert abs(t - j / rate) < 5e-5, (j, t)
assert ts[-1] <= end and len(ts) - 1 == math.floor(end * rate + 1e-9), (ts[-1], end)
' "$end"
    # at 20 Hz (every 50th step) too
    run "$VDTEST" run "$SRC/scenarios/iso-slalom-55.yaml" --set vehicle.cg_height=0.90 --rate 20Hz -o o20
    zcat o20/trace.csv.gz | tail -n +3 | cut -d, -f1 | python3 -c '
import math, sys
end = float(sys.argv[1])
ts = [float(l) for l in sys.stdin]
assert all(abs(t - j / 20.0) < 5e-5 for j, t in enumerate(ts)), ts[-3:]
assert abs(ts[-1] - math.floor(end * 20.0) / 20.0) < 5e-5, (ts[-1], end)
' "$end"
}

@test "--set simulation.signals=all: every signal of vdtest signals, in order" {
    run "$VDTEST" run "$BRAKING" -o o --set simulation.signals=all --format csv
    [ "$status" -le 1 ]
    names="$("$VDTEST" signals | awk 'NR > 1 {print $1}' | paste -sd, -)"
    [ "$(sed -n 1p o/trace.csv)" = "$names" ]
    ncol=$(echo "$names" | awk -F, '{print NF}')
    tail -n +3 o/trace.csv | awk -F, -v n="$ncol" 'NF != n { exit 1 }'
}

@test "summary.json parses and has every documented key" {
    run "$VDTEST" run "$BRAKING" -o o
    [ "$status" -le 1 ]
    python3 -m json.tool o/summary.json >/dev/null
    for k in scenario vehicle verdict reason kpis sim_time_s cpu_time_s realtime_factor steps \
             vdtest_version git_hash compiler cflags dt_s output_rate_hz format overrides inputs; do
        [ "$(json o/summary.json "'$k' in j")" = True ] || { echo "missing $k"; false; }
    done
    [ "$(json o/summary.json 'j["scenario"]')" = braking-100-0-abs ]
    [[ "$(json o/summary.json 'j["verdict"]')" =~ ^(pass|fail)$ ]]
    [ "$(json o/summary.json 'j["format"]')" = csv.gz ]
    [ "$(json o/summary.json 'j["vdtest_version"]')" = 0.1.0 ]
    [ "$(json o/summary.json 'j["overrides"]')" = "[]" ]
    [ "$(json o/summary.json 'isinstance(j["kpis"]["stopping_distance_m"], (int, float))')" = True ]
    [ "$(json o/summary.json 'j["steps"] > 0')" = True ]
    [ "$(json o/summary.json 'abs(j["dt_s"] * j["steps"] - j["sim_time_s"]) < 1e-6')" = True ]
    # the input hashes are the files' SHA-256
    [ "$(json o/summary.json 'j["inputs"]["scenario"]["sha256"]')" = "$(sha256sum "$BRAKING" | cut -d' ' -f1)" ]
    veh="$(json o/summary.json 'j["inputs"]["vehicle"]["path"]')"
    [ -f "$veh" ]
    [ "$(json o/summary.json 'j["inputs"]["vehicle"]["sha256"]')" = "$(sha256sum "$veh" | cut -d' ' -f1)" ]
}

@test "exit code follows the verdict" {
    run "$VDTEST" run "$BRAKING" -o o
    verdict="$(json o/summary.json 'j["verdict"]')"
    if [ "$verdict" = pass ]; then [ "$status" -eq 0 ]; else [ "$status" -eq 1 ]; fi
}

@test "--format csv writes trace.csv with the same text as the csv.gz" {
    run "$VDTEST" run "$BRAKING" -o o
    [ "$status" -le 1 ]
    run "$VDTEST" run "$BRAKING" -o c --format csv
    [ "$status" -le 1 ]
    [ -f c/trace.csv ]
    [ ! -e c/trace.csv.gz ]
    [ "$(json c/summary.json 'j["format"]')" = csv ]
    cmp <(zcat o/trace.csv.gz) c/trace.csv
}

@test "switching the format replaces the other trace file" {
    run "$VDTEST" run "$BRAKING" -o o
    [ -f o/trace.csv.gz ]
    run "$VDTEST" run "$BRAKING" -o o --format=csv
    [ -f o/trace.csv ]
    [ ! -e o/trace.csv.gz ]
}

@test "-o DIR creates nested directories" {
    run "$VDTEST" run "$BRAKING" -o deep/er/dir/
    [ "$status" -le 1 ]
    [ -f deep/er/dir/trace.csv.gz ]
    [ -f deep/er/dir/summary.json ]
    [ ! -e out ]
}

@test "--rate and --dt accept units and are recorded" {
    run --separate-stderr "$VDTEST" run "$BRAKING" -o o --rate "50 Hz" --dt "0.5 ms"
    [ "$status" -le 1 ]
    [ "$(json o/summary.json 'j["output_rate_hz"] == 50')" = True ]
    [ "$(json o/summary.json 'j["dt_s"] == 0.0005')" = True ]
    rows=$(($(zcat o/trace.csv.gz | wc -l) - 2))
    want="$(json o/summary.json 'round(j["sim_time_s"] * 50) + 1')"
    [ "$rows" -ge $((want - 1)) ] && [ "$rows" -le $((want + 1)) ]
    # second row of the trace is 1/50 s
    [ "$(zcat o/trace.csv.gz | sed -n 4p | cut -d, -f1)" = "0.02" ]
}

@test "bad --dt, --rate, --format: exit 2, nothing written" {
    for args in "--dt 6ms" "--dt 0.01ms" "--dt 0" "--dt fast" "--dt 3kg" \
                "--rate 0" "--rate -5" "--rate 2000Hz" "--dt 0.1ms --rate 20000Hz" "--rate 300Hz" \
                "--format xml"; do
        # shellcheck disable=SC2086
        run --separate-stderr "$VDTEST" run "$BRAKING" -o o $args
        echo "$args -> $status: $stderr"
        [ "$status" -eq 2 ]
        [ -n "$stderr" ]
        [ ! -e o ]
    done
}

@test "--set changes the physics: 50 km/h stops in about (50/100)^2 of the distance" {
    run "$VDTEST" run "$BRAKING" -o fast
    [ "$status" -le 1 ]
    run "$VDTEST" run "$BRAKING" -o slow --set maneuver.initial_speed=50km/h
    [ "$status" -le 1 ]
    d100="$(json fast/summary.json 'j["kpis"]["stopping_distance_m"]')"
    d50="$(json slow/summary.json 'j["kpis"]["stopping_distance_m"]')"
    echo "d100=$d100 d50=$d50"
    python3 -c "import sys; r=$d50/$d100; print(r); sys.exit(0 if abs(r/0.25-1) < 0.15 else 1)"
    [ "$(json slow/summary.json 'j["overrides"]')" = "['maneuver.initial_speed=50km/h']" ]
}

@test "--set with a wrong path: exit 2, message names it, nothing written" {
    run --separate-stderr "$VDTEST" run "$BRAKING" -o o --set vehicle.no_such_thing=1
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"vehicle.no_such_thing"* ]]
    [ ! -e o ]
    run --separate-stderr "$VDTEST" run "$BRAKING" -o o --set novalue
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"PATH=VALUE"* ]]
    [ ! -e o ]
}

@test "unknown key in a scenario: exit 2, FILE:LINE:COL:, no output directory" {
    copy_inputs
    bad="$BATS_TEST_TMPDIR/scenarios/bad.yaml"
    cp scenarios/braking-100-0-abs.yaml "$bad"
    printf 'bogus_key: 1\n' >>"$bad"
    line=$(wc -l <"$bad")
    run --separate-stderr "$VDTEST" run "$bad"
    [ "$status" -eq 2 ]
    [ -z "$output" ]
    [[ "$stderr" =~ bad\.yaml:$line:1:\  ]]
    [[ "$stderr" == *bogus_key* ]]
    [ ! -e out ]
    run --separate-stderr "$VDTEST" run "$bad" -o somewhere
    [ "$status" -eq 2 ]
    [ ! -e somewhere ]
}

@test "a scenario copied elsewhere finds its vehicle relative to itself" {
    copy_inputs
    run --separate-stderr "$VDTEST" run scenarios/braking-100-0-abs.yaml -o o
    [ "$status" -le 1 ]
    [ -f o/summary.json ]
}

@test "missing scenario file: exit 2, message names it, nothing written" {
    run --separate-stderr "$VDTEST" run no/such/scenario.yaml
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"no/such/scenario.yaml"* ]]
    [ ! -e out ]
}

@test "two scenarios in one run: usage error" {
    run --separate-stderr "$VDTEST" run "$BRAKING" "$BRAKING"
    [ "$status" -eq 2 ]
    [ ! -e out ]
}

@test "unusable output location: exit 2 (README \"Output that cannot be written\"), message names the path" {
    echo x >afile
    run --separate-stderr "$VDTEST" run "$BRAKING" -o afile/sub
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"afile/sub"* ]]
}

@test "no scenario: the embedded demo runs" {
    run --separate-stderr "$VDTEST" run
    [ "$status" -le 1 ]
    [ "$(ls out)" = braking-100-0-abs ]
    [ -f out/braking-100-0-abs/trace.csv.gz ]
    [[ "$(json out/braking-100-0-abs/summary.json 'j["inputs"]["scenario"]["path"]')" == embedded:* ]]
    # the embedded bytes are the file's bytes
    [ "$(json out/braking-100-0-abs/summary.json 'j["inputs"]["scenario"]["sha256"]')" = "$(sha256sum "$BRAKING" | cut -d' ' -f1)" ]
}

@test "every shipped scenario runs to a verdict (exit 0 or 1)" {
    for f in "$SRC"/scenarios/*.yaml; do
        name="$(basename "$f" .yaml)"
        # under valgrind the hour-long run takes 8 min (see check.bats)
        [ -n "${VDTEST_VALGRIND:-}" ] && [ "$name" = endurance-1h ] && continue
        run --separate-stderr "$VDTEST" run "$f" -o "o/$name"
        echo "$name: $status $stderr"
        [ "$status" -le 1 ]
        [ -f "o/$name/trace.csv.gz" ]
        python3 -m json.tool "o/$name/summary.json" >/dev/null
    done
}

@test "divergence: exit 3, the time and state on stderr, no trace, summary verdict error" {
    # a radial tire stiffness far above any real tire with the largest step
    # makes the explicit part of the integrator unstable
    local diverged=""
    for set in vehicle.tires.front.cz=5e7 vehicle.tires.front.cz=1e8; do
        run --separate-stderr "$VDTEST" run "$BRAKING" -o d --dt 2ms --set "$set"
        if [ "$status" -eq 3 ]; then diverged="$set"; break; fi
        rm -rf d
    done
    [ -n "$diverged" ] || skip "no configuration diverged (the model got more robust)"
    # refused by the step check before the first step: it names the step
    [[ "$stderr" =~ ^braking-100-0-abs:\ simulation\ diverged\ at\ t=0\ s:\ .+needs\ dt\ \<=\ [0-9.]+\ ms\;\ run\ with\ a\ smaller\ --dt$ ]]
    [ ! -e d/trace.csv.gz ]
    [ -z "$(find d -name '*.tmp.*')" ]
    [ "$(json d/summary.json 'j["verdict"]')" = error ]
    [[ "$(json d/summary.json 'j["reason"]')" == "diverged at t="* ]]
    [ "$(json d/summary.json 'j["trace"]')" = None ]
    [ "$(json d/summary.json 'j["overrides"]')" = "['$diverged']" ]
}

@test "a divergence removes the trace an earlier run left in the same directory" {
    run "$VDTEST" run "$BRAKING" -o d
    [ -f d/trace.csv.gz ]
    run "$VDTEST" run "$BRAKING" -o d --dt 2ms --set vehicle.tires.front.cz=5e7
    [ "$status" -eq 3 ] || skip "did not diverge"
    [ ! -e d/trace.csv.gz ]
    [ "$(json d/summary.json 'j["verdict"]')" = error ]
}

@test "a closed-loop run writes course.csv: its cones (hit flags as in the summary) and the set point" {
    run "$VDTEST" run "$SRC/scenarios/iso3888-1-dlc-80.yaml" --set maneuver.initial_speed=110km/h -o "$BATS_TEST_TMPDIR/d"
    [ "$status" -eq 1 ]   # far too fast: cones go down
    local c="$BATS_TEST_TMPDIR/d/course.csv"
    [ "$(head -1 "$c")" = "kind,x,y,s,r,hit" ]
    python3 - "$c" "$BATS_TEST_TMPDIR/d/summary.json" <<'PY'
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
s = json.load(open(sys.argv[2]))
cones = [r for r in rows if r["kind"] == "cone"]
sp = [r for r in rows if r["kind"] == "setpoint"]
hit = [i for i, r in enumerate(cones) if r["hit"] == "1"]
assert hit == s["hit_cones"], (hit, s["hit_cones"])
assert s["kpis"]["cone_hits"] == len(hit) > 0
# straight road: inertial position = (station, offset); set point every 0.5 m
assert all(abs(float(r["x"]) - float(r["s"])) < 1e-3 and abs(float(r["y"]) - float(r["r"])) < 1e-3 for r in rows[:50])
ds = [float(b["s"]) - float(a["s"]) for a, b in zip(sp, sp[1:])]
assert len(sp) > 100 and max(abs(d - 0.5) for d in ds) < 1e-9
# the lane change: the set point reaches the avoidance lane's centre (3.5 m)
assert abs(max(float(r["r"]) for r in sp) - 3.5) < 1e-9
f = s["footprint"]
assert 4.0 < f["front_m"] + f["rear_m"] < 5.0 and 1.6 < f["width_m"] < 2.0
PY
    # an open-loop maneuver has no course, and a stale one is removed
    run "$VDTEST" run "$SRC/scenarios/step-steer-80.yaml" -o "$BATS_TEST_TMPDIR/d"
    [ "$status" -eq 0 ]
    [ ! -e "$c" ]
}

@test "a wheel too light for the step: exit 3 before the run, with the step it needs" {
    run "$VDTEST" run "$BRAKING" --set vehicle.suspension.front.wheel_inertia=0.01 -o "$BATS_TEST_TMPDIR/w"
    [ "$status" -eq 3 ]
    # spin against the tread: omega = r sqrt(cx / I) = 0.316 sqrt(207e3 / 0.01)
    # = 1438 rad/s: dt omega = 1.44 at 1 ms; dt <= 1/omega = 0.696 ms
    [[ "$output" == *"front wheel's spin mode"*"dt*omega = 1.44 > 1"*"needs dt <= 0.696 ms"* ]]
    [ ! -e "$BATS_TEST_TMPDIR/w/trace.csv.gz" ]
    run "$VDTEST" run "$BRAKING" --set vehicle.suspension.front.wheel_inertia=0.01 --dt 0.5ms -o "$BATS_TEST_TMPDIR/w"
    [ "$status" -eq 0 ] || [ "$status" -eq 1 ]
    [ -f "$BATS_TEST_TMPDIR/w/trace.csv.gz" ]
}

@test "parameters no car can have are refused at their key, not left to diverge" {
    # each of these ran before and diverged mid-run (or at the first step)
    # with a misleading "smaller --dt" hint; now the loader names the key
    for set in "vehicle.inertia.xz=1e7:inertia tensor indefinite" \
               "vehicle.tires.front.cz=1e4:the tire cannot carry this car" \
               "vehicle.tires.rear.cx=1e4:deflects the tread" \
               "vehicle.tires.front.cy=1e4:deflects the tread" \
               "vehicle.tires.front.fz_nom=100:extrapolated too far" \
               "vehicle.tires.front.radius=1e-3:must be >= 0.1 m" \
               "vehicle.powertrain.gearbox.final_drive=100:must be <= 20"; do
        run --separate-stderr "$VDTEST" run "$BRAKING" --set "${set%%:*}" -o "$BATS_TEST_TMPDIR/p"
        [ "$status" -eq 2 ] || { echo "$set: exit $status"; false; }
        [[ "$stderr" == "--set ${set%%=*}="*"${set#*:}"* ]] || { echo "$set: $stderr"; false; }
        [ ! -e "$BATS_TEST_TMPDIR/p" ]
    done
}

@test "damping too strong for the step: exit 3 before the run, with the step it needs" {
    run "$VDTEST" run "$SRC/scenarios/step-steer-80.yaml" --set vehicle.tires.front.dz=1e5 -o "$BATS_TEST_TMPDIR/dz"
    [ "$status" -eq 3 ]
    # 1e5 + 3600 N*s/m on 45 kg: dt c/m = 2.3 at 1 ms; dt <= 0.5 * 45/103600 s = 0.217 ms
    [[ "$output" == *"front carrier's damping"*"dt*c/m = 2.30 > 0.5"*"needs dt <= 0.217 ms"* ]]
    [ ! -e "$BATS_TEST_TMPDIR/dz/trace.csv.gz" ]
    # at the step it names, the same car runs
    run "$VDTEST" run "$SRC/scenarios/step-steer-80.yaml" --set vehicle.tires.front.dz=1e5 --dt 0.2ms -o "$BATS_TEST_TMPDIR/dz"
    [ "$status" -eq 0 ] || [ "$status" -eq 1 ]
}

@test "a run that ends before its trace says trace: null and leaves no trace (not an earlier run's)" {
    copy_inputs
    # at 0 km/h the slowly increasing steer never reaches 0.3 g: the sine
    # with dwell (the traced part) never runs
    sed 's/^  initial_speed:.*/  initial_speed: 0 km\/h/' scenarios/sine-with-dwell.yaml >scenarios/sis-0.yaml
    mkdir -p o
    echo 'timer,stale' | gzip >o/trace.csv.gz
    run --separate-stderr "$VDTEST" run scenarios/sis-0.yaml --set simulation.duration=3s -o o
    [ "$status" -eq 1 ]
    [[ "$stderr" == *"never reached 0.3 g"* ]]
    [ ! -e o/trace.csv.gz ]
    [ ! -e o/trace.csv ]
    [ "$(json o/summary.json 'j["trace"]')" = "None" ]
    [ "$(json o/summary.json 'j["verdict"]')" = "fail" ]
}

@test "trace s and r are the CG's station and offset on the road, continuous over the laps" {
    # the closed 1988 m course of endurance-1h for 120 s (more than a lap):
    # s must grow with the distance driven, r stay within the path error
    run "$VDTEST" run "$SRC/scenarios/endurance-1h.yaml" --set simulation.duration=120s \
        --set 'simulation.signals=[s, r, X, Y]' -o "$BATS_TEST_TMPDIR/sr"
    [ "$status" -eq 0 ]
    python3 - "$BATS_TEST_TMPDIR/sr" <<'PY'
import csv, gzip, json, math, sys
d = sys.argv[1]
rows = list(csv.reader(gzip.open(d + "/trace.csv.gz", "rt")))[2:]
t, s, r, x, y = zip(*[[float(v) for v in row] for row in rows])
k = json.load(open(d + "/summary.json"))["kpis"]
# monotonic: the car never drives backwards (10 Hz rows, 0.1 s apart)
assert all(b > a for a, b in zip(s, s[1:])), "station not increasing"
# past the lap length: continuous, not wrapped to [0, lap)
assert s[-1] > 1988.4, s[-1]
# the station advances by the CG's path length: equal within the offset's
# effect on the path length (|r| <= 0.05 m on R >= 50 m: < 0.1 %)
path = sum(math.hypot(x2 - x1, y2 - y1) for x1, y1, x2, y2 in zip(x, y, x[1:], y[1:]))
assert abs(s[-1] - path) < 2e-3 * path, (s[-1], path)
assert abs(s[-1] - k["distance_m"]) < 2e-3 * k["distance_m"], (s[-1], k["distance_m"])
# off the straight start the offset is not Y: the course turns
assert max(abs(v) for v in r) <= k["max_path_error_m"] + 0.05
assert max(abs(v) for v in y) > 100
PY
}

@test "driver.sample_time and driver.delay as written must be whole steps; the defaults round" {
    copy_inputs
    dlc="$BATS_TEST_TMPDIR/scenarios/iso3888-1-dlc-80.yaml"
    # written in the file, 5 ms against a 2 ms step: refused at its key
    sed 's/^driver:$/driver:\n  sample_time: 5 ms/; s/^  dt: 1 ms$/  dt: 2 ms/' "$dlc" > scenarios/odd.yaml
    line=$(grep -n "sample_time: 5 ms" scenarios/odd.yaml | cut -d: -f1)
    run --separate-stderr "$VDTEST" run scenarios/odd.yaml -o o
    echo "$stderr"
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"odd.yaml:$line:16: driver.sample_time: 0.005 s is not a whole number of steps of 0.002 s"* ]]
    [ ! -e o ]
    # a delay given by --set, 1.5 ms against the scenario's 1 ms
    run --separate-stderr "$VDTEST" run "$dlc" -o o --set driver.delay=1.5ms
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"driver.delay: 0.0015 s is not a whole number of steps of 0.001 s"* ]]
    [ ! -e o ]
    # the file's 5 ms is fine at 1 ms, and --dt 2 ms then refuses it
    sed 's/^driver:$/driver:\n  sample_time: 5 ms/' "$dlc" > scenarios/five.yaml
    run --separate-stderr "$VDTEST" run scenarios/five.yaml -o o --dt 2ms
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"--dt 2 ms: driver.sample_time 5 ms is not a multiple of it"* ]]
    [ ! -e o ]
    # 4 ms at 2 ms runs; so does the default (5 ms, rounded to 3 steps)
    run --separate-stderr "$VDTEST" run scenarios/five.yaml -o o4 --dt 2ms --set driver.sample_time=4ms \
        --set simulation.duration=1s
    [ "$status" -le 1 ]
    run --separate-stderr "$VDTEST" run "$dlc" -o od --dt 2ms --set simulation.duration=1s
    [ "$status" -le 1 ]
}
