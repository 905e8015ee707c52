#!/usr/bin/env bats
# Open-loop inputs through the binary: tables of any length, and bad input
# to them refused at FILE:LINE:COL with exit 2 and nothing written.
bats_require_minimum_version 1.5.0

setup() {
    : "${VDTEST:?set VDTEST to the vdtest binary (make cli does)}"
    SRC="$(cd "$BATS_TEST_DIRNAME/../.." && pwd)"
    cd "$BATS_TEST_TMPDIR"
    cp "$SRC/vehicles/sedan-1600.yaml" car.yaml
}

# scenario FILE MANEUVER-LINES...: an open-loop scenario for the sedan at
# 80 km/h, 3 s, a plain CSV trace at 1 kHz of the steering and pedals
scenario() {
    f=$1
    shift
    {
        printf 'name: ol\nvehicle: car.yaml\nmaneuver:\n  type: open-loop\n  initial_speed: 80 km/h\n'
        for l in "$@"; do printf '  %s\n' "$l"; done
        printf 'simulation: {duration: 3 s, output_rate: 1000 Hz, format: csv, signals: [timer, speed, stw_angle, throttle, brake_pedal, gear]}\n'
    } >"$f"
}

# refused FILE LINE COL TEXT: exit 2, FILE:LINE:COL: ... TEXT first on stderr, no output
refused() {
    run --separate-stderr "$VDTEST" run "$1" -o out
    echo "status=$status stderr=$stderr"
    [ "$status" -eq 2 ]
    [[ "$stderr" == "$1:$2:$3: "*"$4"* ]]
    [ ! -e out ]
}

@test "a steering table of 20 000 points: the run follows it" {
    # a 5 deg, 1 Hz sine sampled every 0.15 ms for 3 s
    pts="$(python3 -c '
import math
print(",".join("[%.5f,%.6f]" % (i * 1.5e-4, 0.0872665 * math.sin(2 * math.pi * i * 1.5e-4)) for i in range(20000)))')"
    scenario s.yaml "steering: [$pts]"
    run --separate-stderr "$VDTEST" run s.yaml -o o
    [ "$status" -le 1 ]
    # the row at t holds the input of the step that ended there (from t - 1
    # ms): the maneuver's law at that step's midpoint, t - 0.5 ms (the step
    # applies its input's mean: docs/model.md#integration)
    python3 - o/trace.csv <<'EOF'
import csv, math, sys
rows = list(csv.reader(open(sys.argv[1])))[2:]
worst = 0.0
for r in rows[1:]:
    t = float(r[0]) - 0.5e-3
    worst = max(worst, abs(float(r[2]) - 0.0872665 * math.sin(2 * math.pi * t)))
print("worst", worst)
# the column's resolution (5e-6 rad) plus the chord error of the samples (< 1e-8 rad)
assert worst < 1e-5, worst
assert len(rows) == 3001
EOF
}

@test "a table whose x stops increasing at point 12345: exit 2 at that point, nothing written" {
    pts="$(python3 -c '
print(",".join("[%d.%03d,0]" % divmod(i if i != 12345 else 12343, 1000) for i in range(15000)))')"
    scenario s.yaml "steering: [$pts]"
    col="$(python3 -c '
import sys
line = open("s.yaml").read().splitlines()[5]
print(line.index("[12.343,0]", line.index("[12.344,0]")) + 2)')"
    refused s.yaml 6 "$col" "maneuver.steering[12345][0]: x must be strictly increasing (got 12.343 after 12.344)"
}

@test "a table of no points, a point that is no pair, a pedal above 1: exit 2 at the value" {
    scenario s.yaml "throttle_table: []"
    refused s.yaml 6 19 "maneuver.throttle_table: needs at least 1 point [x, y], found 0"
    scenario s.yaml "brake_table: [[0, 0], [1 s]]"
    refused s.yaml 6 25 "maneuver.brake_table[1]: expected a point [x, y], found a list of 1"
    scenario s.yaml "brake_table: [[0, 0], [1 s, 1.5]]"
    refused s.yaml 6 31 "maneuver.brake_table[1][1]: must be <= 1"
}

@test "speed_hold_until, then coasting in neutral: the trace shows the hold, the pedals released and gear 0" {
    scenario s.yaml "speed_hold_until: 1 s" "neutral_from: 1 s"
    run --separate-stderr "$VDTEST" run s.yaml -o o
    [ "$status" -le 1 ]
    python3 - o/trace.csv <<'PY'
import csv, sys
rows = [list(map(float, r)) for r in list(csv.reader(open(sys.argv[1])))[2:]]
# columns: timer, speed, stw_angle, throttle, brake_pedal, gear
hold = [r for r in rows if 0.1 <= r[0] <= 1.0]
coast = [r for r in rows if r[0] >= 1.002]
assert all(r[3] > 0.1 and r[5] > 0 for r in hold), "the speed controller holds to 1 s"
assert all(abs(r[1] - 80 / 3.6) < 0.05 for r in hold)
assert all(r[3] == 0 and r[4] == 0 and r[5] == 0 for r in coast), "released, in neutral"
# coasting at 80 km/h loses ~0.25 m/s^2 (road load): slower, never faster
assert coast[-1][1] < coast[0][1] - 0.3 and all(b[1] <= a[1] for a, b in zip(coast, coast[1:]))
PY
}

@test "a steering sine and an acceleration demand through vdtest run" {
    scenario s.yaml "steering_sine: {amplitude: 20 deg, frequency: 1 Hz, start: 0.5 s, cycles: 2}" \
        "speed_hold_until: 0.5 s" "accel_table: [[0, -2 m/s^2]]"
    run --separate-stderr "$VDTEST" run s.yaml -o o
    [ "$status" -le 1 ]
    python3 - o/trace.csv <<'PY'
import csv, math, sys
rows = [list(map(float, r)) for r in list(csv.reader(open(sys.argv[1])))[2:]]
# the row at t holds the input of the step from t - 1 ms: the law at its
# midpoint, t - 0.5 ms
for r in rows[1:]:
    tau = r[0] - 0.5e-3 - 0.5
    want = math.radians(20) * math.sin(2 * math.pi * tau) if 0 <= tau < 2 else 0.0
    assert abs(r[2] - want) < 1e-5, (r[0], r[2], want)
# braking from 0.5 s on: the brake only
assert all(r[3] == 0 and r[4] > 0 for r in rows if r[0] > 0.6)
PY
}

@test "bad open-loop input: exit 2 at FILE:LINE:COL, nothing written" {
    scenario s.yaml "steering_sine: {amplitude: 10 deg, frequency: 1 Hz, frequency_end: -1 Hz, cycles: 3}"
    refused s.yaml 6 70 "maneuver.steering_sine.frequency_end: must be >= 0 Hz"
    scenario s.yaml "steering_sine: {amplitude: 10 deg, frequency: 1 Hz, cycles: 0}"
    refused s.yaml 6 63 "maneuver.steering_sine.cycles: must be > 0"
    scenario s.yaml "steering_sine: {amplitude: 10 deg, frequency: 1 Hz, cycles: -2}"
    refused s.yaml 6 63 "maneuver.steering_sine.cycles: must be > 0"
    scenario s.yaml "steering_sine: {amplitude: 10 deg, frequency: 1 Hz, cycles: 1.3}"
    refused s.yaml 6 63 "maneuver.steering_sine.cycles: must be a whole or half number"
    scenario s.yaml "steering_sine: {amplitude: 10 deg, frequency: 1 Hz}"
    refused s.yaml 6 18 "maneuver.steering_sine: give how long it lasts: cycles or duration"
    scenario s.yaml "steering_sine: {amplitude: 10 deg, frequency: 1 Hz, cycles: 1, duration: 2 s}"
    refused s.yaml 6 76 "maneuver.steering_sine.duration: give cycles or duration, not both"
    scenario s.yaml "steering_sine: {amplitude: 10 deg, frequency: 1 Hz, duration: 0.2 s}"
    refused s.yaml 6 65 "maneuver.steering_sine.duration: 0.2 s holds no half cycle"
    scenario s.yaml "steering_sine: {amplitude: 10 deg, frequency: 1 Hz, cycles: 1, phase: 90 deg}"
    refused s.yaml 6 66 "unknown key 'phase' in maneuver.steering_sine"
    scenario s.yaml "steering_sine: {amplitude: 10 deg, frequency: fast, cycles: 1}"
    refused s.yaml 6 49 "maneuver.steering_sine.frequency: expected a number in Hz, found 'fast'"
    scenario s.yaml "steering_sine: {frequency: 1 Hz, cycles: 1}"
    refused s.yaml 6 18 "missing required key 'amplitude' in maneuver.steering_sine"
    scenario s.yaml "steering: [[0, 0]]" "steering_sine: {amplitude: 10 deg, frequency: 1 Hz, cycles: 1}"
    refused s.yaml 7 18 "maneuver.steering_sine: the steering wheel follows a table (steering) or a sine"
    scenario s.yaml "accel_table: [[0, -4 m/s^2]]" "throttle_table: [[0, 0.2]]"
    refused s.yaml 6 16 "maneuver.accel_table: the acceleration demand drives both pedals: not together with throttle_table"
    scenario s.yaml "brake_table: [[0, 0.2]]" "accel_table: [[0, -4 m/s^2]]"
    refused s.yaml 7 16 "maneuver.accel_table: the acceleration demand drives both pedals: not together with brake_table"
    scenario s.yaml "accel_table: [[0, -4 s]]"
    refused s.yaml 6 21 "maneuver.accel_table[0][1]: "
    scenario s.yaml "speed_hold_until: 3 s" "neutral_from: 1 s"
    refused s.yaml 6 21 "maneuver.speed_hold_until: 3 s is after neutral_from (1 s)"
    scenario s.yaml "speed_hold_until: -1 s"
    refused s.yaml 6 21 "maneuver.speed_hold_until: must be >= 0 s"
    scenario s.yaml "neutral_from: [1 s]"
    refused s.yaml 6 17 "maneuver.neutral_from: expected a number in s, found a list"
    scenario s.yaml "neutral: true"
    refused s.yaml 6 3 "unknown key 'neutral' in maneuver"
}
