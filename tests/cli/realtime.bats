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

# the driver has answered every packet of the run that just ended
stop_udp() {
    kill "$BG" 2>/dev/null || true
    wait "$BG" 2>/dev/null || true
    BG=
}

json() {
    python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))' "$1" "$2"
}

# start the example end in the background, once it listens (a driver
# waits up to a minute for the run's first packet: a run under valgrind
# starts slowly)
start_udp() {
    rm -f ready
    local idle=()
    [ "$1" = drive ] && idle=(--idle 60)
    python3 "$UDP" "$@" "${idle[@]}" --ready ready >udp.out 2>udp.err &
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
    start_udp receive "$P1" --idle 60 --count 361
    run "$VDTEST" run "$STEP" -o u --format csv --rate 1000 --udp "127.0.0.1:$P1" --udp-rate 60Hz
    [ "$status" -eq 0 ]
    wait "$BG"
    BG=
    # instants t_j = j / 60 for j = 0 .. 360 over the 6 s run
    [ "$(json u/summary.json 'j["udp_out"]["packets_sent"]')" = 361 ]
    grep -q "received 361 packets, 0 malformed" udp.err
    run python3 "$SRC/tests/tools/udp-compare.py" udp.out u/trace.csv 60 0.001 361
    echo "$output"
    [ "$status" -eq 0 ]
    # the odometer: at least the chord from start to end, at most the 6 s at
    # the entry speed 80 km/h (the step steer only slows the car); road id 0
    python3 - udp.out <<'PY'
import csv, math, sys
p = list(csv.DictReader(open(sys.argv[1])))
chord = math.hypot(float(p[-1]["X"]) - float(p[0]["X"]), float(p[-1]["Y"]) - float(p[0]["Y"]))
odo = float(p[-1]["odometer"])
assert chord <= odo <= 80 / 3.6 * 6.0, (chord, odo)
assert all(float(r["road_id"]) == 0 for r in p)
PY
}

@test "--udp-in: the example driver steers the run, one packet per exchange: two runs are identical" {
    for k in 1 2; do
        start_udp drive "$P1" --to "127.0.0.1:$P2" --steer 0.3 --throttle 0.2
        run "$VDTEST" run "$STEP" -o d$k --format csv --udp "127.0.0.1:$P1" --udp-in "$P2" --udp-watchdog 10s
        [ "$status" -eq 0 ]
        stop_udp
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

@test "--udp-in: malformed and stale packets are counted and dropped, never applied" {
    start_udp drive "$P1" --to "127.0.0.1:$P2" --steer 0.3 --throttle 0.2
    run "$VDTEST" run "$STEP" -o good --format csv --udp "127.0.0.1:$P1" --udp-in "$P2" --udp-watchdog 10s
    [ "$status" -eq 0 ]
    stop_udp
    start_udp drive "$P1" --to "127.0.0.1:$P2" --steer 0.3 --throttle 0.2 --bad-every 5 --repeat-every 7
    run "$VDTEST" run "$STEP" -o bad --format csv --udp "127.0.0.1:$P1" --udp-in "$P2" --udp-watchdog 10s
    [ "$status" -eq 0 ]
    stop_udp
    # one bad magic before every 5th good packet: 361 // 5 = 72
    [ "$(json bad/summary.json 'j["udp_in"]["rejected"]["magic"]')" = 72 ]
    # and a stale copy (the same watchdog count) after every 7th: 361 // 7 = 51,
    # not taken, so the next exchange still waits for the next fresh one
    [ "$(json bad/summary.json 'j["udp_in"]["repeated"]')" = 51 ]
    [ "$(json bad/summary.json 'j["udp_in"]["datagrams"] - j["udp_in"]["accepted"]')" = 123 ]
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
    start_udp drive "$P1" --to "127.0.0.1:$P2" --steer 0.1 --tick sent
    "$VDTEST" run "$STEP" -o kill --udp "127.0.0.1:$P1" --udp-in "$P2" --realtime --udp-watchdog 0.3s 2>run.err &
    RUN=$!
    # kill the sender once it has driven 20 exchanges (however slow the run starts)
    for _ in $(seq 1200); do [ "$(cat sent 2>/dev/null || echo 0)" -ge 20 ] && break; sleep 0.05; done
    kill -9 "$BG"
    BG=
    rc=0
    wait "$RUN" || rc=$?
    [ "$rc" -eq 3 ]
    grep -q "watchdog" run.err
    # stopped well before the 6 s the scenario lasts
    [ "$(json kill/summary.json 'j["sim_time_s"] < 5.5 and j["udp_in"]["accepted"] >= 20')" = True ]
}

@test "--udp-in: the packet's friction on every wheel brakes the car as the same road friction does" {
    LOCKED="$SRC/scenarios/braking-100-0-locked.yaml"
    run "$VDTEST" run "$LOCKED" -o road --format csv --set road.mu=0.3
    run "$VDTEST" run "$LOCKED" -o dry --format csv
    start_udp drive "$P1" --to "127.0.0.1:$P2" --groups mu --mu 0.3
    run "$VDTEST" run "$LOCKED" -o pkt --format csv --udp "127.0.0.1:$P1" --udp-in "$P2" --udp-watchdog 10s
    stop_udp
    [ "$(json pkt/summary.json 'j["udp_in"]["accepted"]')" = 601 ]
    # The start is made on the road's mu 1 first, then again on the first
    # packet's 0.3: the solve from another first guess ends a few digits
    # away from the road run's, so the runs are not byte-identical but the
    # locked-wheel end speed agrees to 1e-5 (measured 1.7e-6), while on the
    # dry road the car ends at a quite other speed.
    python3 - road/summary.json pkt/summary.json dry/summary.json <<'PY'
import json, sys
r, p, d = (json.load(open(f))["kpis"]["final_speed_kmh"] for f in sys.argv[1:])
assert abs(p - r) <= 1e-5 * r, (p, r)
assert abs(d - r) > 5, (d, r)
PY
}

@test "--udp-in: a simulator's level road 2 m up carries the car as the scenario's road does, 2 m higher" {
    SIG='simulation.signals=[timer, X, Y, Z, vx, yaw_vel, Fz_FL, Fz_RR]'
    run "$VDTEST" run "$STEP" -o flat --format csv --set "$SIG"
    start_udp drive "$P1" --to "127.0.0.1:$P2" --groups road --z 2.0
    run "$VDTEST" run "$STEP" -o up --format csv --set "$SIG" --udp "127.0.0.1:$P1" --udp-in "$P2" --udp-watchdog 10s
    [ "$status" -eq 0 ]
    stop_udp
    # the start stands on the first packet's surface (no 2 m drop): every
    # row's Z is the flat run's + 2 m, and the motion is the same, within
    # the trace's resolution (a height 2 m up changes the last bits of the
    # contact's differences only)
    python3 - flat/trace.csv up/trace.csv <<'PY'
import csv, sys
a, b = ([r for r in csv.DictReader(open(f)) if r["timer"][:1].isdigit()] for f in sys.argv[1:])
assert len(a) == len(b) == 601
for x, y in zip(a, b):
    assert abs(float(y["Z"]) - float(x["Z"]) - 2.0) <= 1.5e-4, (x["timer"], x["Z"], y["Z"])
    for k in ("X", "Y", "vx", "yaw_vel", "Fz_FL", "Fz_RR"):
        res = 10 ** -len(x[k].split(".")[1]) if "." in x[k] else 1
        assert abs(float(y[k]) - float(x[k])) <= 1.01 * res, (x["timer"], k, x[k], y[k])
PY
}

@test "--udp-in: reset puts the car back at its start, once per rising edge; the clock goes on" {
    start_udp drive "$P1" --to "127.0.0.1:$P2" --steer 0.05 --throttle 0.3 --reset-at 120
    run "$VDTEST" run "$STEP" -o rs --format csv --rate 1000 --udp "127.0.0.1:$P1" --udp-in "$P2" --udp-watchdog 10s
    [ "$status" -eq 0 ]
    stop_udp
    [ "$(json rs/summary.json 'j["udp_in"]["resets"]')" = 1 ]
    # exchange 120 is at step ceil(120 / 0.06) = 2000: the next row starts
    # again from X = 0 at the entry speed, with the time going on
    python3 - rs/trace.csv <<'PY'
import csv, sys
rows = {r["timer"]: r for r in csv.DictReader(open(sys.argv[1]))}
before, after, start = rows["2"], rows["2.001"], rows["0"]
assert float(before["X"]) > 40, before["X"]
# one step of 1 ms at 22.2 m/s from the start's X
assert abs(float(after["X"]) - float(start["X"]) - 0.0222) < 0.002, after["X"]
assert abs(float(after["vx"]) - float(start["vx"])) < 0.05, (after["vx"], start["vx"])
PY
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

@test "--udp on an OpenDRIVE route: road_id is the id of the road under the car, the route's roads in turn" {
    # tests/data/road/route.yaml: road 1 (100 m), the junction's connecting
    # road 2 (50 m), road 3 driven against its s (80 m), lane -1, 40 km/h
    cp -r "$SRC/tests/data/road" .
    sed -i "s|\.\./\.\./\.\./vehicles/|$SRC/vehicles/|" road/route.yaml
    start_udp receive "$P1" --idle 60
    run "$VDTEST" run road/route.yaml -o u --udp "127.0.0.1:$P1" --udp-rate 10Hz
    [ "$status" -le 1 ]
    stop_udp
    python3 - udp.out <<'PY'
import csv, sys
p = list(csv.DictReader(open(sys.argv[1])))
ids = [int(float(r["road_id"])) for r in p]
seen = [i for k, i in enumerate(ids) if k == 0 or i != ids[k - 1]]
assert seen == [1, 2, 3], seen
# each change near the road's end on the reference line (100 m, 150 m):
# the lane's stations run 1.75 m right of it, so over the route's 0.5 rad
# of turning they differ by at most 1.75 * 0.5 = 0.9 m, and one 10 Hz
# packet is 1.1 m at 40 km/h
for a, b in zip(p, p[1:]):
    if a["road_id"] != b["road_id"]:
        end = 100.0 if int(float(a["road_id"])) == 1 else 150.0
        assert float(a["s"]) - 2.0 <= end <= float(b["s"]) + 2.0, (a["s"], b["s"])
PY
}
