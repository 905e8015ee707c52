#!/usr/bin/env bats
# Sweeps not bound by start-up (issue 15): a worker parses the base scenario
# and vehicle once and applies each point's values to a copy of the tree,
# range axes are generated on the fly (the master and the manifest hold
# nothing per value), point files are written without an fsync each.
#
# The expectations come from elsewhere: a point's error row from a separate
# `vdtest run --set` of that point (its stderr), a point's KPIs from a
# separate run, a range's values from Python's own decimal arithmetic, the
# memory bound from the size of what a materialised grid would hold.
bats_require_minimum_version 1.5.0
load common

setup_file() {
    : "${VDTEST:?set VDTEST to the vdtest binary (make cli does)}"
    SRC="$(cd "$BATS_TEST_DIRNAME/../.." && pwd)"
    export SRC
}

setup() {
    cd "$BATS_TEST_TMPDIR"
}

# master_rss STDERR_FILE: the master's peak RSS of the closing line [MiB]
master_rss() {
    sed -n 's/.*peak RSS \([0-9.]*\) MiB, workers.*/\1/p' "$1" | tail -1
}

@test "a 10^6-point axis is not materialised: the master's peak RSS and the manifest are those of a 10-point axis" {
    for n in 10 1000000; do
        cat >"g$n.yaml" <<EOF
name: g$n
scenario: $SRC/scenarios/step-steer-80.yaml
grid:
  vehicle.cg_height: {from: 0.5, to: 0.5999999, count: $n}
EOF
    done
    # the same 10 points of each (one shard of the big one), one step each
    "$VDTEST" sweep g10.yaml -o s10 -j 1 --set simulation.duration=1ms 2>e10
    "$VDTEST" sweep g1000000.yaml -o sbig -j 1 --shard 1/100000 --set simulation.duration=1ms 2>ebig
    cat e10 ebig
    # a materialised grid holds each value's text (>= 16 bytes of malloc'd
    # string and an 8-byte pointer: 24 MB for 10^6 values), its manifest's
    # list of them (~13 MB of JSON, read back into a parsed tree several
    # times that) and the identity text hashed (another 13 MB): the bound of
    # 4 MiB over the 10-point sweep leaves room for allocator noise (and
    # valgrind's) but not for any of those
    a=$(master_rss e10)
    b=$(master_rss ebig)
    [ -n "$a" ] && [ -n "$b" ]
    python3 -c "import sys; a, b = float(sys.argv[1]), float(sys.argv[2]); assert b < a + 4, (a, b)" "$a" "$b"
    # the manifest holds the range, not its values (a 10^6 list is ~13 MB)
    [ "$(stat -c %s sbig/manifest.json)" -lt 4096 ]
    [ "$(json sbig/manifest.json 'j["identity"]["axes"][0]["range"]["count"]')" = 1000000 ]
    # the shard's values are the range's: from + i (to - from)/(count - 1),
    # printed with the fewest decimals (at least the bounds' 7) that give
    # the spacing to 3e-14 of itself: 7 for a spacing of 0.0999999/999999 =
    # 1e-7; recomputed in Python's decimal arithmetic; points 0-9 of 10^6
    python3 - sbig/results.csv <<'EOF'
import csv, sys
from decimal import Decimal
rows = list(csv.DictReader(open(sys.argv[1])))
assert [int(r["point"]) for r in rows] == list(range(10)), rows
for r in rows:
    i = int(r["point"])
    want = (Decimal("0.5") + Decimal(i) * Decimal("0.0999999") / Decimal(999999)).quantize(Decimal("1e-7"))
    want = format(want.normalize(), "f")
    assert r["vehicle.cg_height"] == want, (i, r["vehicle.cg_height"], want)
EOF
}

@test "the last value of a generated range is exactly to; its points equal a sweep of the same values as a list" {
    cat >r.yaml <<EOF
name: r
scenario: $SRC/scenarios/step-steer-80.yaml
grid:
  maneuver.initial_speed: {from: 60 km/h, to: 70 km/h, count: 4}
EOF
    cat >l.yaml <<EOF
name: l
scenario: $SRC/scenarios/step-steer-80.yaml
grid:
  maneuver.initial_speed: [60 km/h, 63.3333333333333 km/h, 66.6666666666667 km/h, 70 km/h]
EOF
    "$VDTEST" sweep r.yaml -o r -j 2 --set simulation.duration=0.5s 2>/dev/null
    "$VDTEST" sweep l.yaml -o l -j 1 --set simulation.duration=0.5s 2>/dev/null
    # the spacing 10/3 to 3e-14 of itself takes 13 decimals (12 would be
    # 1e-13 off); the last value is `to` itself; the unit after a blank
    cmp r/results.csv l/results.csv
    [ "$(sed -n 5p r/results.csv | cut -d, -f2)" = "70 km/h" ]
}

@test "a point whose values do not load is an error row with the loader's FILE:LINE:COL message, as vdtest run prints it; the points after it are unaffected" {
    cat >bad.yaml <<EOF
name: bad
scenario: $SRC/scenarios/step-steer-80.yaml
grid:
  maneuver.type: [step-steer, braking, step-steer]
  vehicle.mass: [1500, -3, 1600]
EOF
    run --separate-stderr "$VDTEST" sweep bad.yaml -o bad -j 2 --set simulation.duration=1s
    [ "$status" -eq 0 ]
    # the same inputs through vdtest run: its first message
    run --separate-stderr "$VDTEST" run "$SRC/scenarios/step-steer-80.yaml" -o one \
        --set maneuver.type=braking --set vehicle.mass=1500 --set simulation.duration=1s
    [ "$status" -eq 2 ]
    braking_err=$(printf '%s\n' "$stderr" | head -1)
    [[ "$braking_err" == "$SRC/scenarios/step-steer-80.yaml:"[0-9]*:[0-9]*": criteria: unknown KPI"* ]]
    run --separate-stderr "$VDTEST" run "$SRC/scenarios/step-steer-80.yaml" -o one \
        --set maneuver.type=step-steer --set vehicle.mass=-3 --set simulation.duration=1s
    [ "$status" -eq 2 ]
    mass_err=$(printf '%s\n' "$stderr" | head -1)
    [ "$mass_err" = "--set vehicle.mass=-3: vehicle.mass: must be > 0 kg (got -3); allowed: (0, 100000] kg" ]
    "$VDTEST" run "$SRC/scenarios/step-steer-80.yaml" -o ref --set vehicle.mass=1600 \
        --set simulation.duration=1s 2>/dev/null || true
    python3 - bad/results.csv ref/summary.json "$braking_err" "$mass_err" <<'EOF'
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
ref = json.load(open(sys.argv[2]))["kpis"]
by = {(r["maneuver.type"], r["vehicle.mass"]): r for r in rows}
assert len(rows) == 9, len(rows)
# every braking point: the loader's first message (the files' errors come
# before the --set's; more follow)
for m in ("1500", "-3", "1600"):
    r = by[("braking", m)]
    assert r["verdict"] == "error", r
    want = "input: " + sys.argv[3] + " (and more)"
    assert r["reason"] == want, (r["reason"], want)
r = by[("step-steer", "-3")]
assert r["verdict"] == "error" and r["reason"] == "input: " + sys.argv[4], r["reason"]
# the last point, after two error points in this worker, as a run of its own
r = by[("step-steer", "1600")]
assert r["verdict"] != "error", r
for k, v in ref.items():
    got = r[k]
    assert (got == "" and v is None) or float(got) == v, (k, got, v)
EOF
}

@test "point files are complete under their name and synced before the table: -j 1 and -j 2 give the same bytes, with no temporaries left" {
    vd_small_sweep small.yaml
    "$VDTEST" sweep small.yaml -o j1 -j 1 2>/dev/null
    "$VDTEST" sweep small.yaml -o j2 -j 2 2>/dev/null
    cmp j1/results.csv j2/results.csv
    [ -z "$(find j1 j2 -name '*.tmp.*')" ]
    for f in j1/points/*.json; do
        python3 -c 'import json,sys; json.load(open(sys.argv[1]))' "$f"
        cmp <(json "$f" 'sorted((k, str(v)) for k, v in j["kpis"].items())') \
            <(json "j2/points/${f##*/}" 'sorted((k, str(v)) for k, v in j["kpis"].items())')
    done
}

@test "a first point without KPIs (diverged at t=0): the table still has every KPI column, that row empty" {
    cat >dv.yaml <<EOF2
name: dv
scenario: $SRC/scenarios/step-steer-80.yaml
grid:
  vehicle.tires.front.dz: [1e6, 250, 1e6, 500]
EOF2
    run --separate-stderr "$VDTEST" sweep dv.yaml -o dv -j 2 --set simulation.dt=2ms --set simulation.duration=1s
    [ "$status" -eq 0 ]
    # the table is written in one pass when the first row knows every KPI
    # name; here the names come with the second point, so it takes two
    [ "$(json dv/points/000000.json 'len(j["kpis"])')" = 0 ]
    "$VDTEST" run "$SRC/scenarios/step-steer-80.yaml" -o one --set vehicle.tires.front.dz=250 \
        --set simulation.dt=2ms --set simulation.duration=1s 2>/dev/null || true
    kpis=$(json one/summary.json '",".join(j["kpis"].keys())')
    [ "$(head -1 dv/results.csv)" = "point,vehicle.tires.front.dz,verdict,reason,$kpis" ]
    python3 - dv/results.csv one/summary.json <<'EOF2'
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
ref = json.load(open(sys.argv[2]))["kpis"]
assert [r["verdict"] == "error" for r in rows] == [True, False, True, False], rows
for k in ref:
    assert rows[0][k] == "" and rows[2][k] == "", (k, rows[0][k])
    assert (rows[1][k] == "" and ref[k] is None) or float(rows[1][k]) == ref[k], (k, rows[1][k], ref[k])
EOF2
}
