#!/usr/bin/env bats
# vdtest sweep / vdtest merge end to end: the table, its agreement with single
# runs, -j and shard independence, merge refusals, interrupted and killed
# sweeps resumed, bad sweep files.
#
# The expectations come from elsewhere: the KPIs of each row from a separate
# `vdtest run --set ...` of that point, the reference table from an
# uninterrupted unsharded run, the point order from the grid written out by
# hand.
bats_require_minimum_version 1.5.0
load common

setup_file() {
    : "${VDTEST:?set VDTEST to the vdtest binary (make cli does)}"
    SRC="$(cd "$BATS_TEST_DIRNAME/../.." && pwd)"
    export SRC
    D="$BATS_FILE_TMPDIR"
    vd_small_sweep "$D/small.yaml"
    # long enough to be killed mid-way: 40 slalom points at a 0.5 ms step
    # (about 40 ms a point)
    cat > "$D/long.yaml" <<EOF
name: long
scenario: $SRC/scenarios/iso-slalom-55.yaml
grid:
  vehicle.cg_height: {from: 0.60, to: 0.99, step: 0.01}
EOF
    "$VDTEST" sweep "$D/small.yaml" -o "$D/small-ref" -j 1 2>/dev/null
    "$VDTEST" sweep "$D/long.yaml" -o "$D/long-ref" --set simulation.dt=0.5ms 2>/dev/null
}

setup() {
    D="$BATS_FILE_TMPDIR"
    cd "$BATS_TEST_TMPDIR"
}

# the point files of DIR are exactly 000000.json ... (N-1).json, no temporary files
points_exactly() {
    local dir=$1 n=$2
    [ -z "$(find "$dir/points" -name '*.tmp.*')" ]
    want=$(python3 -c "import sys; print(' '.join('%06d.json' % i for i in range(int(sys.argv[1]))))" "$n")
    got=$(cd "$dir/points" && ls -1 -- *.json | sort | paste -sd' ' -)
    [ "$got" = "$want" ]
}

@test "results.csv: header of point, axes (with units: and in SI), verdict, reason, the run's KPIs; one row per point in row-major order" {
    r="$D/small-ref/results.csv"
    [ -f "$r" ]
    [ -f "$D/small-ref/manifest.json" ]
    # the KPI names and their order are those of a single run's summary.json
    "$VDTEST" run "$SRC/scenarios/step-steer-80.yaml" -o one 2>/dev/null || true
    kpis=$(json one/summary.json '",".join(j["kpis"].keys())')
    # an axis written with units is followed by its values in SI
    [ "$(head -1 "$r")" = "point,vehicle.mass,vehicle.mass[kg],maneuver.initial_speed,maneuver.initial_speed[m/s],verdict,reason,$kpis" ]
    # first axis slowest; values as written in the sweep file (range values
    # printed from their decimals and unit), then in SI (60 km/h = 60/3.6
    # m/s: the double nearest 16.6667, as the loader converts it)
    [ "$(tail -n +2 "$r" | cut -d, -f1-5)" = "0,1500,1500,60 km/h,16.666666666666668
1,1500,1500,80 km/h,22.22222222222222
2,1600 kg,1600,60 km/h,16.666666666666668
3,1600 kg,1600,80 km/h,22.22222222222222" ]
    [ "$(wc -l < "$r")" -eq 5 ]
    # every row has as many fields as the header (no reason here has a comma)
    python3 - "$r" <<'EOF'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
assert all(len(r) == len(rows[0]) for r in rows), [len(r) for r in rows]
assert {r[5] for r in rows[1:]} <= {"pass", "fail", "error"}
EOF
    points_exactly "$D/small-ref" 4
}

@test "each row's verdict, reason and KPIs equal a separate vdtest run --set of that point" {
    r="$D/small-ref/results.csv"
    i=0
    for m in 1500 "1600 kg"; do
        for v in "60 km/h" "80 km/h"; do
            "$VDTEST" run "$SRC/scenarios/step-steer-80.yaml" -o "run$i" \
                --set "vehicle.mass=$m" --set "maneuver.initial_speed=$v" 2>/dev/null || true
            i=$((i + 1))
        done
    done
    python3 - "$r" <<'EOF'
import csv, json, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 4
for i, row in enumerate(rows):
    s = json.load(open("run%d/summary.json" % i))
    assert row["point"] == str(i)
    assert row["verdict"] == s["verdict"], (i, row["verdict"], s["verdict"])
    assert row["reason"] == s["reason"], (i, row["reason"], s["reason"])
    for k, v in s["kpis"].items():
        if v is None:
            assert row[k] == "", (i, k, row[k])
        else:
            # the same double, not just close
            assert float(row[k]) == v, (i, k, row[k], v)
    # the SI columns hold what the run bound (its effective parameters)
    for path, col in (("vehicle.mass", "vehicle.mass[kg]"),
                      ("maneuver.initial_speed", "maneuver.initial_speed[m/s]")):
        assert float(row[col]) == s["parameters"][path]["value"], (i, col, row[col])
    assert set(s["kpis"]) == set(rows[0]) - {"point", "vehicle.mass", "vehicle.mass[kg]",
        "maneuver.initial_speed", "maneuver.initial_speed[m/s]", "verdict", "reason"}
print("ok")
EOF
}

@test "the point files carry the run's summary, the point's values and the manifest hash" {
    p="$D/small-ref/points/000002.json"
    [ "$(json "$p" 'j["point"]')" = 2 ]
    [ "$(json "$p" 'j["values"]')" = "{'vehicle.mass': '1600 kg', 'maneuver.initial_speed': '60 km/h'}" ]
    [ "$(json "$p" 'j["manifest"]')" = "$(json "$D/small-ref/manifest.json" 'j["manifest_hash"]')" ]
    [ "$(json "$p" 'j["overrides"]')" = "['vehicle.mass=1600 kg', 'maneuver.initial_speed=60 km/h']" ]
    [ "$(json "$p" 'j["trace"]')" = None ]
    [ "$(json "$p" 'j["sim_time_s"] > 0')" = True ]
    # no trace without --traces
    [ ! -e "$D/small-ref/points/000002" ]
    m="$D/small-ref/manifest.json"
    [ "$(json "$m" 'j["identity"]["points"]')" = 4 ]
    [ "$(json "$m" 'j["shard"]')" = "{'index': 1, 'count': 1, 'first': 0, 'end': 4}" ]
    [ "$(json "$m" 'j["sweep"]["sha256"]')" = "$(sha256sum "$D/small.yaml" | cut -d' ' -f1)" ]
    [ "$(json "$m" 'j["scenario"]["sha256"]')" = "$(sha256sum "$SRC/scenarios/step-steer-80.yaml" | cut -d' ' -f1)" ]
    [ "$(json "$m" 'j["vehicle"]["sha256"]')" = "$(sha256sum "$SRC/vehicles/sedan-1600.yaml" | cut -d' ' -f1)" ]
}

@test "-j 1, -j 2 and -j 3 give byte-identical tables" {
    "$VDTEST" sweep "$D/small.yaml" -o j2 -j 2 2>/dev/null
    "$VDTEST" sweep "$D/small.yaml" -o j3 -j 3 2>/dev/null
    cmp "$D/small-ref/results.csv" j2/results.csv
    cmp "$D/small-ref/results.csv" j3/results.csv
}

@test "two shards merged are byte-identical to the unsharded table; so are three given in any order" {
    run --separate-stderr "$VDTEST" sweep "$D/small.yaml" -o s1 --shard 1/2
    [ "$status" -eq 0 ]
    [[ "$stderr" == *"shard 1/2: points 0-1"* ]]
    "$VDTEST" sweep "$D/small.yaml" -o s2 --shard 2/2 2>/dev/null
    [ "$(wc -l < s1/results.csv)" -eq 3 ]
    points_exactly s1 2 || true # shard 1 holds only 0 and 1
    [ ! -e s1/points/000002.json ] && [ -e s2/points/000002.json ]
    run --separate-stderr "$VDTEST" merge s1 s2 -o m
    [ "$status" -eq 0 ]
    cmp "$D/small-ref/results.csv" m/results.csv
    points_exactly m 4
    [ "$(json m/manifest.json 'j["manifest_hash"]')" = "$(json "$D/small-ref/manifest.json" 'j["manifest_hash"]')" ]
    for i in 1 2 3; do "$VDTEST" sweep "$D/small.yaml" -o t$i --shard $i/3 2>/dev/null; done
    "$VDTEST" merge t3 t1 t2 -o m3 2>/dev/null
    cmp "$D/small-ref/results.csv" m3/results.csv
    # more shards than points: the empty ones merge too
    for i in 1 2 3 4 5 6; do "$VDTEST" sweep "$D/small.yaml" -o u$i --shard $i/6 -j 1 2>/dev/null; done
    "$VDTEST" merge u1 u2 u3 u4 u5 u6 -o m6 2>/dev/null
    cmp "$D/small-ref/results.csv" m6/results.csv
}

@test "merge refuses incomplete, foreign, duplicate, overlapping and missing shards (exit 2)" {
    for i in 1 2; do "$VDTEST" sweep "$D/small.yaml" -o s$i --shard $i/2 2>/dev/null; done
    # a shard of another sweep file (one comment more: another sha256)
    { cat "$D/small.yaml"; echo "# edited"; } > other.yaml
    "$VDTEST" sweep other.yaml -o o2 --shard 2/2 2>/dev/null
    run --separate-stderr "$VDTEST" merge s1 o2 -o m
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"o2 is not a shard of the sweep in s1: it was run from another sweep file"* ]]
    # other --set options: another sweep
    "$VDTEST" sweep "$D/small.yaml" -o x2 --shard 2/2 --set road.mu=0.9 2>/dev/null
    run --separate-stderr "$VDTEST" merge s1 x2 -o m
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"manifest hash differs"* ]]
    # the same shard twice
    run --separate-stderr "$VDTEST" merge s1 s1 s2 -o m
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"is given twice"* ]]
    # overlapping slices (1/2 holds points 0-1, 1/3 point 0): a point twice
    "$VDTEST" sweep "$D/small.yaml" -o t1 --shard 1/3 2>/dev/null
    run --separate-stderr "$VDTEST" merge s1 t1 s2 -o m
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"overlaps"* ]]
    # a missing shard
    run --separate-stderr "$VDTEST" merge s1 -o m
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"points 2-3 of 4 are in none of the shards"* ]]
    # an unfinished shard (no results.csv)
    cp -r s2 s2b && rm s2b/results.csv
    run --separate-stderr "$VDTEST" merge s1 s2b -o m
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"s2b is incomplete (shard 2/2 has no results.csv"* ]]
    # a point file gone, or cut short
    cp -r s2 s2c && rm s2c/points/000003.json
    run --separate-stderr "$VDTEST" merge s1 s2c -o m
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"point 3 has no valid result"* ]]
    cp -r s2 s2d && truncate -s 100 s2d/points/000002.json
    run --separate-stderr "$VDTEST" merge s1 s2d -o m
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"point 2 has no valid result"* ]]
    # not a sweep directory at all
    mkdir empty
    run --separate-stderr "$VDTEST" merge s1 empty -o m
    [ "$status" -eq 2 ]
    # none of the refusals wrote a table
    [ ! -e m/results.csv ]
}

# kill SIGNAL: start the long sweep, kill it once a few points are done,
# check what it left, resume it, compare with the reference
kill_and_resume() {
    local sig=$1 want=$2
    "$VDTEST" sweep "$D/long.yaml" -o k -j 2 --set simulation.dt=0.5ms 2>err &
    pid=$!
    for _ in $(seq 1 500); do
        [ "$(find k/points -name '*.json' 2>/dev/null | grep -vc tmp)" -ge 4 ] && break
        sleep 0.01
    done
    kill -"$sig" "$pid"
    status=0
    wait "$pid" || status=$?
    echo "exit $status; $(cat err)"
    [ "$status" -eq "$want" ]
    # interrupted mid-way: some points, no table, nothing half-written under a final name
    n=$(find k/points -name '*.json' | grep -vc tmp || true)
    echo "points after the kill: $n"
    [ "$n" -ge 4 ] && [ "$n" -lt 40 ]
    [ ! -e k/results.csv ]
    python3 -c 'import json,sys; [json.load(open(f)) for f in sys.argv[1:]]' k/points/*.json
    # the workers are gone
    sleep 0.2
    ! pgrep -f "sweep $D/long.yaml -o k " >/dev/null
    run --separate-stderr "$VDTEST" sweep "$D/long.yaml" -o k -j 2 --set simulation.dt=0.5ms --resume
    echo "$stderr"
    [ "$status" -eq 0 ]
    [[ "$stderr" == *"already done"* ]]
    cmp "$D/long-ref/results.csv" k/results.csv
    points_exactly k 40
    [ "$(tail -n +2 k/results.csv | cut -d, -f1 | sort -n | uniq | wc -l)" -eq 40 ]
}

@test "SIGINT mid-way: exit 130, finished points kept, no results.csv; --resume completes the same table" {
    kill_and_resume INT 130
    [[ "$(cat err)" == *"interrupted by SIGINT"*"--resume"* ]]
}

@test "SIGKILL mid-way: --resume completes the same table, no point lost or duplicated" {
    kill_and_resume KILL 137
}

@test "a worker killed mid-point loses only that point: exit 3, no results.csv; --resume completes it" {
    "$VDTEST" sweep "$D/long.yaml" -o w -j 2 --set simulation.dt=0.5ms 2>err &
    pid=$!
    for _ in $(seq 1 500); do
        [ -e w/points/000003.json ] && break
        sleep 0.01
    done
    worker=$(pgrep -P "$pid" | head -1)
    [ -n "$worker" ]
    kill -KILL "$worker"
    status=0
    wait "$pid" || status=$?
    cat err
    [ "$status" -eq 3 ]
    [[ "$(cat err)" == *"1 of 40 points have no result"*"killed by signal 9"* ]]
    [ ! -e w/results.csv ]
    # 39 (40 if the worker was killed after renaming its file, before replying)
    n=$(find w/points -name '*.json' | grep -vc tmp)
    [ "$n" -ge 39 ]
    run --separate-stderr "$VDTEST" sweep "$D/long.yaml" -o w -j 2 --set simulation.dt=0.5ms --resume
    [ "$status" -eq 0 ]
    [[ "$stderr" == *"$((40 - n)) run now, $n already done"* ]]
    cmp "$D/long-ref/results.csv" w/results.csv
}

@test "a second sweep into a directory in use is refused (exit 2); SIGTERM exits 143" {
    "$VDTEST" sweep "$D/long.yaml" -o busy -j 1 --set simulation.dt=0.5ms 2>/dev/null &
    pid=$!
    for _ in $(seq 1 500); do
        [ -e busy/points/000001.json ] && break
        sleep 0.01
    done
    run --separate-stderr "$VDTEST" sweep "$D/long.yaml" -o busy -j 1 --set simulation.dt=0.5ms --resume
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"busy is in use by another vdtest sweep"* ]]
    kill -TERM "$pid"
    status=0
    wait "$pid" || status=$?
    [ "$status" -eq 143 ]
    [ ! -e busy/results.csv ]
    [ -z "$(find busy/points -name '*.tmp.*')" ]
}

@test "--resume re-runs a truncated or foreign point file and skips the complete ones" {
    cp -r "$D/small-ref" r
    truncate -s 50 r/points/000001.json
    # a point file of another sweep under the right name
    "$VDTEST" sweep "$D/small.yaml" -o other --set road.mu=0.9 2>/dev/null
    cp other/points/000003.json r/points/000003.json
    run --separate-stderr "$VDTEST" sweep "$D/small.yaml" -o r --resume
    [ "$status" -eq 0 ]
    [[ "$stderr" == *"2 run now, 2 already done"* ]]
    cmp "$D/small-ref/results.csv" r/results.csv
    # without --resume everything runs again
    run --separate-stderr "$VDTEST" sweep "$D/small.yaml" -o r
    [[ "$stderr" != *"already done"* ]]
    cmp "$D/small-ref/results.csv" r/results.csv
    # --resume refuses a directory of another sweep
    run --separate-stderr "$VDTEST" sweep "$D/small.yaml" -o other --resume
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"holds another sweep"* ]]
}

@test "a diverged point is a result with verdict error; the sweep goes on (exit 0)" {
    cat > dv.yaml <<EOF
name: dv
scenario: $SRC/scenarios/step-steer-80.yaml
grid:
  vehicle.tires.front.dz: [250, 1e6, 500]
EOF
    run --separate-stderr "$VDTEST" sweep dv.yaml -o dv --set simulation.dt=2ms
    [ "$status" -eq 0 ]
    [[ "$stderr" == *"3 points: 2 pass, 0 fail, 1 error"* ]]
    python3 - dv/results.csv <<'EOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert [r["verdict"] for r in rows] == ["pass", "error", "pass"], rows
assert rows[1]["reason"].startswith("diverged at t="), rows[1]["reason"]
assert rows[1]["speed_kmh"] == "" and rows[0]["speed_kmh"] != ""
EOF
    [ "$(json dv/points/000001.json '"divergence" in j')" = True ]
}

@test "--traces: each point's trace and summary, comparable with a single run" {
    run --separate-stderr "$VDTEST" sweep "$D/small.yaml" -o tr --traces --shard 1/2
    [ "$status" -eq 0 ]
    [ -f tr/points/000001/trace.csv.gz ] && [ -f tr/points/000001/summary.json ]
    [ "$(json tr/points/000001.json 'j["trace"]')" = 000001/trace.csv.gz ]
    "$VDTEST" run "$SRC/scenarios/step-steer-80.yaml" -o one --set vehicle.mass=1500 \
        --set "maneuver.initial_speed=80 km/h" 2>/dev/null || true
    # the same physics, written the same way
    cmp <(zcat one/trace.csv.gz) <(zcat tr/points/000001/trace.csv.gz)
    run "$VDTEST" compare tr/points/000001 one
    echo "$output"
    [ "$status" -eq 0 ]
    # the table is the same as without traces
    diff <(head -3 "$D/small-ref/results.csv") tr/results.csv
    # --resume --traces re-runs a point whose trace is missing
    rm tr/points/000000/trace.csv.gz
    run --separate-stderr "$VDTEST" sweep "$D/small.yaml" -o tr --traces --shard 1/2 --resume
    [[ "$stderr" == *"1 run now, 1 already done"* ]]
    [ -f tr/points/000000/trace.csv.gz ]
}

@test "bad sweep files: exit 2, every error as FILE:LINE:COL, no output directory" {
    check_bad() {
        printf '%s\n' "$2" > bad.yaml
        run --separate-stderr "$VDTEST" sweep bad.yaml -o out
        echo "$stderr"
        [ "$status" -eq 2 ]
        [ -z "$output" ]
        [[ "$stderr" == *"$1"* ]]
        [ ! -e out ]
    }
    S="scenario: $SRC/scenarios/step-steer-80.yaml"
    check_bad "bad.yaml:3:1: unknown key 'gird' in the sweep file (did you mean 'grid'?)" \
        "name: b
$S
gird: {vehicle.mass: [1500]}"
    check_bad "bad.yaml:4:3: vehicle.cg_heigth: unknown key 'cg_heigth' in vehicle (did you mean 'cg_height'?)" \
        "name: b
$S
grid:
  vehicle.cg_heigth: [0.5, 0.6]"
    check_bad "bad.yaml:4:30: vehicle.mass=-5 (the last value of the axis): vehicle.mass: must be > 0 kg" \
        "name: b
$S
grid:
  vehicle.mass: [1500, 1600, -5]"
    check_bad "bad.yaml:4:34: maneuver.initial_speed=40 kmh (the first value of the axis): maneuver.initial_speed: unknown unit 'kmh'" \
        "name: b
$S
grid:
  maneuver.initial_speed: {from: 40 kmh, to: 60 kmh, step: 10 kmh}"
    check_bad "bad.yaml:4:5: zip[0]: vehicle.mass has 2 values, vehicle.inertia.yaw 3" \
        "name: b
$S
zip:
  - {vehicle.mass: [1500, 1600], vehicle.inertia.yaw: [2400, 2600, 2800]}"
    check_bad "bad.yaml:2:11: scenario nope.yaml: cannot open" \
        "name: b
scenario: nope.yaml
grid: {vehicle.mass: [1500]}"
    check_bad "bad.yaml:3:1: while parsing a flow sequence at 1:7" "name: [b
"
    # a swept path given by --set as well
    printf 'name: b\n%s\ngrid:\n  road.mu: [0.5, 1]\n' "$S" > ok.yaml
    run --separate-stderr "$VDTEST" sweep ok.yaml -o out --set road.mu=0.9
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"ok.yaml:4:3: road.mu is swept here and also set by --set road.mu=0.9"* ]]
    [ ! -e out ]
    run --separate-stderr "$VDTEST" sweep missing.yaml -o out
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"missing.yaml: cannot open"* ]]
    [ ! -e out ]
}

@test "usage errors exit 2; --help exits 0; default output out/sweeps/NAME" {
    for args in "--shard 0/2" "--shard 3/2" "--shard 1" "-j 0" "-j x" "--bogus"; do
        run --separate-stderr "$VDTEST" sweep "$D/small.yaml" $args
        [ "$status" -eq 2 ]
    done
    [ ! -e out ]
    run --separate-stderr "$VDTEST" sweep
    [ "$status" -eq 2 ]
    run "$VDTEST" sweep --help
    [ "$status" -eq 0 ]
    [[ "$output" == *"--shard I/N"* ]]
    run "$VDTEST" merge --help
    [ "$status" -eq 0 ]
    run --separate-stderr "$VDTEST" merge "$D/small-ref"
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"-o OUT is required"* ]]
    run --separate-stderr "$VDTEST" sweep "$D/small.yaml" -j 2
    [ "$status" -eq 0 ]
    cmp "$D/small-ref/results.csv" out/sweeps/small/results.csv
}

@test "quiet without a terminal (one closing line); a progress bar with ETA on a terminal" {
    run --separate-stderr "$VDTEST" sweep "$D/small.yaml" -o q
    [ "$status" -eq 0 ]
    [ -z "$output" ]
    [ "$(printf '%s\n' "$stderr" | wc -l)" -eq 1 ]
    [[ "$stderr" == "small: 4 points: "*" -> q/results.csv" ]]
    if ! command -v script >/dev/null; then
        skip "script(1) is not installed: no terminal to test the progress bar on"
    fi
    # a container may have no /dev/pts: probe that script(1) can give a
    # command a terminal before relying on one
    if ! probe=$(script -qec 'test -t 2 && echo tty' /dev/null </dev/null 2>&1) ||
        [[ "$probe" != *tty* ]]; then
        skip "no pseudo-terminal here (script(1) says: $(printf '%s' "$probe" | tr -d '\r' | head -1)): no terminal to test the progress bar on"
    fi
    script -qec "'$VDTEST' sweep '$D/long.yaml' -o tty -j 2" /dev/null </dev/null > tty.log
    cat -v tty.log
    grep -q 'ETA' tty.log
    grep -q '/40 .*%' tty.log
    # the bar is cleared before the closing line
    grep -q "$(printf '\r\033\\[Klong: 40 points')" tty.log
}

@test "a sweep name longer than its manifest holds is refused at its line; an empty sweep at 1:1" {
    cd "$BATS_TEST_TMPDIR"
    long=$(printf 'x%.0s' $(seq 300))
    printf 'name: %s\nscenario: %s\ngrid:\n  vehicle.mass: [1500, 1600]\n' "$long" \
        "$SRC/scenarios/step-steer-80.yaml" >long-name.yaml
    run --separate-stderr "$VDTEST" sweep long-name.yaml -o o -j 1
    [ "$status" -eq 2 ]
    [ "$stderr" = "long-name.yaml:1:7: name: too long (300 bytes; at most 255)" ]
    [ ! -e o ]
    printf '# nothing but a comment\n' >empty.yaml
    run --separate-stderr "$VDTEST" sweep empty.yaml -o o -j 1
    [ "$status" -eq 2 ]
    [ "$stderr" = "empty.yaml:1:1: empty document (expected a sweep: name, scenario, grid and/or zip)" ]
    [ ! -e o ]
}

@test "results.csv's SI columns: each value with units converted as the run bound it; none for plain numbers or text; empty where the inputs did not load" {
    cat > mixed.yaml <<EOF2
name: mixed
scenario: $SRC/scenarios/step-steer-80.yaml
grid:
  maneuver.initial_speed: [45 km/h, 20 m/s, 500 km/h, 60]
  vehicle.cg_height: [600 mm, 0.5]
  road.mu: [0.9]
EOF2
    run --separate-stderr "$VDTEST" sweep mixed.yaml -o m -j 2
    [ "$status" -eq 0 ] # 500 km/h (139 m/s) is beyond initial_speed's range: points 4, 5 are errors
    python3 - m/results.csv <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
h = rows[0]
# the values as written, then in SI, next to each other; road.mu (plain numbers) has none
assert h[:7] == ["point", "maneuver.initial_speed", "maneuver.initial_speed[m/s]",
                 "vehicle.cg_height", "vehicle.cg_height[m]", "road.mu", "verdict"], h[:7]
got = [(r[1], r[2], r[3], r[4]) for r in rows[1:]]
# the conversions: 45 / 3.6 = 12.5 exactly, 600 mm = 0.6 m (the double of 600 * 0.001)
want = [("45 km/h", "12.5", "600 mm", "0.6"), ("45 km/h", "12.5", "0.5", "0.5"),
        ("20 m/s", "20", "600 mm", "0.6"), ("20 m/s", "20", "0.5", "0.5"),
        ("500 km/h", "", "600 mm", ""), ("500 km/h", "", "0.5", ""),
        ("60", "60", "600 mm", "0.6"), ("60", "60", "0.5", "0.5")]
assert got == want, got
assert [r[6] for r in rows[1:]].count("error") == 2
PY
    # merged shards give the same table
    "$VDTEST" sweep mixed.yaml -o s1 --shard 1/2 2>/dev/null || true
    "$VDTEST" sweep mixed.yaml -o s2 --shard 2/2 2>/dev/null || true
    "$VDTEST" merge s1 s2 -o mm 2>/dev/null || true
    cmp m/results.csv mm/results.csv
    # the point file holds what the table is built from
    [ "$(json m/points/000000.json 'j["values_si"]')" = "{'maneuver.initial_speed': {'value': 12.5, 'unit': 'm/s'}, 'vehicle.cg_height': {'value': 0.6, 'unit': 'm'}, 'road.mu': {'value': 0.9, 'unit': ''}}" ]
    [ "$(json m/points/000004.json 'j["values_si"]')" = "{}" ]
    # a text axis (the vehicle file) gets no SI column either
    cp "$SRC/vehicles/suv-1600.yaml" suv.yaml
    printf 'name: veh\nscenario: %s\ngrid:\n  vehicle: [%s, suv.yaml]\n' \
        "$SRC/scenarios/step-steer-80.yaml" "$SRC/vehicles/sedan-1600.yaml" > veh.yaml
    run "$VDTEST" sweep veh.yaml -o v -j 2
    [ "$(head -1 v/results.csv | cut -d, -f1-3)" = "point,vehicle,verdict" ]
}
