#!/usr/bin/env bats
# vdtest run --realtime, --udp, --udp-in (docs/udp.md) with the shipped
# example end (examples/udp/vdtest_udp.py) as a real process on loopback.
# No test here asserts a duration from above: the timing figures are
# tests/bench/realtime.sh's (a loaded machine would fail them).
bats_require_minimum_version 1.5.0

setup() {
    : "${VDTEST:?set VDTEST to the vdtest binary (make cli does)}"
    SRC="$(cd "$BATS_TEST_DIRNAME/../.." && pwd)"
    STEP="$SRC/scenarios/step-steer-80.yaml"
    UDP="$SRC/examples/udp/vdtest_udp.py"
    # two ports of our own for this test (another bats job may run beside)
    P1=$((20000 + ($$ * 13 + BATS_TEST_NUMBER * 101) % 40000))
    P2=$((P1 + 1))
    cd "$BATS_TEST_TMPDIR"
}

teardown() {
    [ -z "${BG:-}" ] || kill "$BG" 2>/dev/null || true
}

json() {
    python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))' "$1" "$2"
}

# start the example end in the background, once it listens
start_udp() {
    rm -f ready
    python3 "$UDP" "$@" --ready ready >udp.out 2>udp.err &
    BG=$!
    for _ in $(seq 200); do [ -e ready ] && return 0; sleep 0.05; done
    return 1
}

@test "--realtime: the trace is byte-identical to the batch run's, and the summary has the pacing figures" {
    run "$VDTEST" run "$STEP" -o batch --format csv --rate 1000
    [ "$status" -eq 0 ]
    run "$VDTEST" run "$STEP" -o rt --format csv --rate 1000 --realtime --speed 4
    [ "$status" -eq 0 ]
    cmp batch/trace.csv rt/trace.csv
    # every step paced; absolute deadlines cannot end before T / speed = 6 s / 4
    [ "$(json rt/summary.json 'j["realtime"]["steps_paced"] == j["steps"] == 6000')" = True ]
    [ "$(json rt/summary.json 'j["realtime"]["wall_time_s"] >= 1.5')" = True ]
    [ "$(json rt/summary.json '0 <= j["realtime"]["jitter_median_s"] <= j["realtime"]["jitter_p99_s"] <= j["realtime"]["jitter_worst_s"]')" = True ]
    # a batch run says nothing of real time
    [ "$(json batch/summary.json '"realtime" in j or "udp_out" in j')" = False ]
}

@test "--udp: the receiver gets one packet per 60 Hz instant, sequence numbered, equal to the trace at its time" {
    start_udp receive "$P1" --idle 3
    run "$VDTEST" run "$STEP" -o u --format csv --rate 1000 --udp "127.0.0.1:$P1" --udp-rate 60Hz
    [ "$status" -eq 0 ]
    wait "$BG"
    BG=
    # instants t_j = j / 60 for j = 0 .. 360 over the 6 s run
    [ "$(json u/summary.json 'j["udp_out"]["packets_sent"]')" = 361 ]
    grep -q "received 361 packets, 0 malformed" udp.err
    python3 - udp.out u/trace.csv <<'PY'
import csv, sys
pk = list(csv.DictReader(open(sys.argv[1])))
tr = {r["timer"]: r for r in csv.DictReader(open(sys.argv[2]))}
assert [int(p["seq"]) for p in pk] == list(range(361))
# the first step at or after j / 60 (dt = 1 ms)
import math
for j, p in enumerate(pk):
    k = math.ceil(j / 0.06 - 1e-9)
    assert abs(float(p["time"]) - k * 1e-3) < 1e-12, (j, p["time"])
names = {"heading": "yaw"}
checked = 0
for p in pk:
    row = tr["%.4f" % float(p["time"])] if "%.4f" % float(p["time"]) in tr else tr[("%.4f" % float(p["time"])).rstrip("0").rstrip(".")]
    for f in p:
        col = names.get(f, f)
        if col in ("seq", "time", "watchdog", "yaw") or col not in row:
            continue
        text = row[col]
        dec = len(text.split(".")[1]) if "." in text else 0
        # the trace rounds to its resolution: half a unit of its last digit
        tol = 0.5 * 10 ** -dec * (1 + 1e-9) + 1e-12
        assert abs(float(p[f]) - float(text)) <= tol, (p["time"], f, p[f], text)
        checked += 1
assert checked > 361 * 20, checked
odo = [float(p["odometer"]) for p in pk]
assert odo[0] == 0 and all(b >= a for a, b in zip(odo, odo[1:]))
# 6 s at about 22 m/s: the distance the speed integrates to
assert 125 < odo[-1] < 135, odo[-1]
assert all(float(p["road_id"]) == 0 for p in pk)
PY
}

@test "--udp-in: the example driver steers the run, one packet per exchange: two runs are identical" {
    for k in 1 2; do
        start_udp drive "$P1" --to "127.0.0.1:$P2" --steer 0.3 --throttle 0.2
        run "$VDTEST" run "$STEP" -o d$k --format csv --udp "127.0.0.1:$P1" --udp-in "$P2"
        [ "$status" -eq 0 ]
        wait "$BG" || true
        BG=
    done
    cmp d1/trace.csv d2/trace.csv
    [ "$(json d1/summary.json 'j["udp_in"]["accepted"]')" = 361 ]
    # after t = 0 the driver's wheel and pedal hold, not the scenario's step
    python3 - d1/trace.csv <<'PY'
import csv, sys
# the rows after t = 0 (the line under the header holds the units)
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["timer"][0].isdigit() and float(r["timer"]) > 0]
assert rows and all(float(r["stw_angle"]) == 0.3 and float(r["throttle"]) == 0.2 for r in rows)
PY
    # the gear it sends is reported once as what the automatic box does with it
    [ "$(json d1/summary.json 'len(j["udp_in"]["notes"])')" = 1 ]
}

@test "--udp-in: malformed packets are counted and dropped, never applied" {
    start_udp drive "$P1" --to "127.0.0.1:$P2" --steer 0.3 --throttle 0.2
    run "$VDTEST" run "$STEP" -o good --format csv --udp "127.0.0.1:$P1" --udp-in "$P2"
    [ "$status" -eq 0 ]
    wait "$BG" || true
    start_udp drive "$P1" --to "127.0.0.1:$P2" --steer 0.3 --throttle 0.2 --bad-every 5
    run "$VDTEST" run "$STEP" -o bad --format csv --udp "127.0.0.1:$P1" --udp-in "$P2"
    [ "$status" -eq 0 ]
    wait "$BG" || true
    BG=
    # one bad magic before every 5th good packet: 361 // 5 = 72
    [ "$(json bad/summary.json 'j["udp_in"]["rejected"]["magic"]')" = 72 ]
    [ "$(json bad/summary.json 'j["udp_in"]["datagrams"] - j["udp_in"]["accepted"]')" = 72 ]
    cmp good/trace.csv bad/trace.csv
}

@test "--udp-in: a sender that falls silent stops the run on the watchdog: exit 3, summary says why, no trace" {
    start_udp drive "$P1" --to "127.0.0.1:$P2" --steer 0.1 --stop-after 30
    run --separate-stderr "$VDTEST" run "$STEP" -o wd --udp "127.0.0.1:$P1" --udp-in "$P2" --udp-watchdog 0.2s
    [ "$status" -eq 3 ]
    [[ "$stderr" == *"watchdog: no fresh packet"* ]]
    [ "$(json wd/summary.json 'j["verdict"]')" = error ]
    [[ "$(json wd/summary.json 'j["udp_in"]["stopped"]')" == watchdog:* ]]
    [ "$(json wd/summary.json 'j["udp_in"]["accepted"]')" = 30 ]
    [ ! -e wd/trace.csv.gz ]
}

@test "--realtime --udp-in: a killed sender process stops the run on the watchdog" {
    start_udp drive "$P1" --to "127.0.0.1:$P2" --steer 0.1
    "$VDTEST" run "$STEP" -o kill --udp "127.0.0.1:$P1" --udp-in "$P2" --realtime --udp-watchdog 0.3s 2>run.err &
    RUN=$!
    sleep 1
    kill -9 "$BG"
    BG=
    rc=0
    wait "$RUN" || rc=$?
    [ "$rc" -eq 3 ]
    grep -q "watchdog" run.err
    # stopped well before the 6 s the scenario lasts
    [ "$(json kill/summary.json 'j["sim_time_s"] < 5.5 and j["udp_in"]["accepted"] > 10')" = True ]
}

@test "bad options are exit 2 before anything is written" {
    run "$VDTEST" run "$STEP" -o x --speed 2
    [ "$status" -eq 2 ] && [[ "$output" == *"--speed needs --realtime"* ]]
    run "$VDTEST" run "$STEP" -o x --udp-watchdog 1s
    [ "$status" -eq 2 ] && [[ "$output" == *"--udp-watchdog needs --udp-in"* ]]
    run "$VDTEST" run "$STEP" -o x --udp nohost
    [ "$status" -eq 2 ] && [[ "$output" == *"expected HOST:PORT"* ]]
    run "$VDTEST" run "$STEP" -o x --udp 127.0.0.1:70000
    [ "$status" -eq 2 ] && [[ "$output" == *"1 to 65535"* ]]
    run "$VDTEST" run "$STEP" -o x --udp 127.0.0.1:9 --udp-rate 5000Hz
    [ "$status" -eq 2 ] && [[ "$output" == *"above the step rate"* ]]
    run "$VDTEST" run "$STEP" -o x --realtime --speed 0
    [ "$status" -eq 2 ]
    # a port another process holds
    start_udp receive "$P1" --idle 5
    run "$VDTEST" run "$STEP" -o x --udp-in "$P1"
    [ "$status" -eq 2 ] && [[ "$output" == *"cannot bind"* ]]
    [ ! -e x ]
}
