#!/usr/bin/env bats
# The controller runtime's YAML: controllers lists on the vehicle and the
# scenario, control: switches, sensors: disturbances. Every mistake is
# FILE:LINE:COL at its own line, exit 2, and nothing is written.
bats_require_minimum_version 1.5.0

setup() {
    : "${VDTEST:?set VDTEST to the vdtest binary (make cli does)}"
    SRC="$(cd "$BATS_TEST_DIRNAME/../.." && pwd)"
    cd "$BATS_TEST_TMPDIR"
    cp -r "$SRC/scenarios" "$SRC/vehicles" "$SRC/tires" .
}

# A braking scenario with the given lines at its end (line 5 on).
scenario() {
    printf 'name: ctl\nvehicle: vehicles/sedan-1600.yaml\nmaneuver: {type: braking}\nsimulation: {duration: 5 s}\n' >s.yaml
    printf '%s\n' "$@" >>s.yaml
}

# exit 2, the message at LINE:COL, nothing written
refused() {
    local where="$1" text="$2"
    run --separate-stderr "$VDTEST" run s.yaml -o out
    [ "$status" -eq 2 ]
    [[ "$stderr" == "s.yaml:$where: "*"$text"* ]] || { echo "got: $stderr"; return 1; }
    [ ! -e out ]
}

@test "an unknown built-in: did you mean, at its line" {
    scenario 'controllers:' '  - {builtin: abs-p}'
    refused 6:15 "no built-in controller 'abs-p' (did you mean 'abs-pi'?)"
}

@test "an unknown parameter: did you mean, at its key" {
    scenario 'controllers:' '  - builtin: abs-pi' '    params: {target_slp: 0.2}'
    refused 7:14 "unknown key 'target_slp'"
    [[ "$stderr" == *"did you mean 'target_slip'?"* ]]
}

@test "a parameter out of its declared range, and one with a wrong unit" {
    scenario 'controllers:' '  - {builtin: abs-pi, params: {target_slip: 2}}'
    refused 6:45 "target_slip: must be <= 0.9"
    scenario 'controllers:' '  - {builtin: abs-pi, params: {min_speed: 3 bar}}'
    refused 6:43 "min_speed"
}

@test "a parameter given with a unit of its dimension (18 km/h for m/s) runs" {
    scenario 'controllers:' '  - {builtin: abs-pi, params: {min_speed: 18 km/h}}'
    run "$VDTEST" run s.yaml -o out
    [ "$status" -eq 0 ]
    grep -q '"name": "abs-pi"' out/summary.json
}

@test "a period that is not a multiple of the step, at the period" {
    scenario 'controllers:' '  - {builtin: abs-pi, period: 1.5 ms}'
    refused 6:31 "period 0.0015 s is not a multiple of the step 0.001 s"
}

@test "builtin and library together, and neither" {
    scenario 'controllers:' '  - {builtin: abs-pi, library: ./x.so}'
    refused 6:6 "give one of builtin: NAME or library: PATH, not both"
    scenario 'controllers:' '  - {period: 10 ms}'
    refused 6:5 "give one of builtin: NAME or library: PATH"
}

@test "a library that is not there: at its line" {
    scenario 'controllers:' '  - {library: ./libnothere.so}'
    refused 6:15 "controllers[0].library:"
}

@test "control: a name not in the chain lists the chain" {
    scenario 'control: {esc: off}'
    refused 5:11 "no controller 'esc' in this run"
}

@test "control.abs contradicting maneuver.abs" {
    printf 'name: ctl\nvehicle: vehicles/sedan-1600.yaml\nmaneuver: {type: braking, abs: on}\ncontrol: {abs: off}\n' >s.yaml
    refused 4:11 "control.abs: off contradicts maneuver.abs: on"
}

@test "sensors: unknown sensor and key, a delay off the step" {
    scenario 'sensors: {yaw_rat: {noise: 1 deg/s}}'
    refused 5:11 "unknown key 'yaw_rat' in sensors (did you mean 'yaw_rate'?)"
    scenario 'sensors:' '  yaw_rate: {nois: 1 deg/s}'
    refused 6:14 "unknown key 'nois' in sensors.yaw_rate (did you mean 'noise'?)"
    scenario 'sensors:' '  yaw_rate: {delay: 1.5 ms}'
    refused 6:21 "sensors.yaw_rate.delay: 0.0015 s is not a multiple of the step"
}

@test "summary.json lists the chain: the abs block's abs-pi, called every step" {
    run "$VDTEST" run scenarios/braking-100-0-abs.yaml -o out
    [ "$status" -eq 0 ]
    steps=$(python3 -c 'import json; print(json.load(open("out/summary.json"))["steps"])')
    python3 - "$steps" <<'PY'
import json, sys
c = json.load(open("out/summary.json"))["controllers"]
assert len(c) == 1, c
assert c[0]["name"] == "abs-pi" and c[0]["from"] == "vehicle abs block", c
assert c[0]["period_s"] == 0.001 and c[0]["calls"] == int(sys.argv[1]), c
PY
}

@test "a vehicle list and a scenario controller at 10 ms; control: off drops it" {
    printf 'base: sedan-1600.yaml\nname: listed\ncontrollers:\n  - {builtin: abs-pi}\n' >vehicles/listed.yaml
    printf 'name: ctl\nvehicle: vehicles/listed.yaml\nmaneuver: {type: braking}\nsimulation: {duration: 5 s}\ncontrollers:\n  - {builtin: abs-pi, period: 10 ms}\n' >s.yaml
    run "$VDTEST" run s.yaml -o out
    [ "$status" -eq 0 ]
    python3 - <<'PY'
import json
s = json.load(open("out/summary.json"))
c = s["controllers"]
assert [x["from"] for x in c] == ["vehicle", "scenario"], c
# the 10 ms one: at t = 0, 0.01, ... while the run lasts: ceil(steps / 10)
assert c[1]["calls"] == (s["steps"] + 9) // 10, (c, s["steps"])
PY
    printf 'control: {abs-pi: off}\n' >>s.yaml
    run "$VDTEST" run s.yaml -o out2
    [ "$status" -eq 0 ]
    python3 -c 'import json; assert json.load(open("out2/summary.json"))["controllers"] == []'
}

@test "help controllers lists the built-ins with their parameters" {
    run "$VDTEST" help controllers
    [ "$status" -eq 0 ]
    [[ "$output" == *"abs-pi:"* ]]
    [[ "$output" == *"target_slip"*"0.15"* ]]
}

@test "sensor noise: the same seed the same trace, another seed another, all-zero settings the ideal bus" {
    base='maneuver: {type: braking, initial_speed: 100 km/h}
simulation: {duration: 5 s, format: csv}'
    printf 'name: n\nvehicle: vehicles/sedan-1600.yaml\n%s\n' "$base" >ideal.yaml
    printf 'name: n\nvehicle: vehicles/sedan-1600.yaml\n%s\nsensors: {wheel_slip: {noise: 0, offset: 0}}\n' "$base" >zero.yaml
    for s in 5 5 6; do
        printf 'name: n\nvehicle: vehicles/sedan-1600.yaml\n%s\nsensors: {seed: %s, wheel_slip: {noise: 0.01}}\n' "$base" "$s" >noisy$s.yaml
    done
    "$VDTEST" run ideal.yaml -o a 2>/dev/null
    "$VDTEST" run zero.yaml -o b 2>/dev/null
    "$VDTEST" run noisy5.yaml -o c 2>/dev/null
    "$VDTEST" run noisy5.yaml -o d 2>/dev/null
    "$VDTEST" run noisy6.yaml -o e 2>/dev/null
    cmp a/trace.csv b/trace.csv
    cmp c/trace.csv d/trace.csv
    run cmp -s c/trace.csv e/trace.csv
    [ "$status" -ne 0 ]
    run cmp -s a/trace.csv c/trace.csv
    [ "$status" -ne 0 ]
}

@test "--dt that breaks a controller's period or a sensor delay: exit 2 before anything is written" {
    scenario 'controllers:' '  - {builtin: abs-pi, period: 15 ms}'
    run --separate-stderr "$VDTEST" run s.yaml --dt 2ms --rate 100 -o out
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"--dt 2 ms: the period 15 ms of controller abs-pi is not a multiple of it"* ]]
    [ ! -e out ]
    scenario 'sensors: {yaw_rate: {delay: 3 ms}}'
    run --separate-stderr "$VDTEST" run s.yaml --dt 2ms --rate 100 -o out
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"the delay 3 ms of sensor yaw_rate"* ]]
    [ ! -e out ]
}

@test "an abs-pi in a vehicle's list is the abs block's controller: vehicle.abs.* reaches it" {
    # a car listing [esc, abs-pi] without abs-pi params: the PI servo
    # holds the block's target slip (0.15; its mean runs ~0.03 above the
    # target, docs/control.md), and a lower target moves the mean slip
    # down with it -- were the block ignored, both runs would be the same
    printf 'base: sedan-1600.yaml\nname: sedan-pi\ncontrollers:\n  - {builtin: esc, period: 10 ms}\n  - {builtin: abs-pi}\n' >vehicles/sedan-pi.yaml
    slip() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["kpis"]["abs_slip_mean"])' "$1"; }
    run "$VDTEST" run scenarios/braking-100-0-abs.yaml --set vehicle=vehicles/sedan-pi.yaml -o a
    [ "$status" -eq 0 ]
    run "$VDTEST" run scenarios/braking-100-0-abs.yaml --set vehicle=vehicles/sedan-pi.yaml \
        --set vehicle.abs.target_slip=0.05 -o b
    [ "$status" -le 1 ]
    a=$(slip a/summary.json) b=$(slip b/summary.json)
    echo "mean slip: target 0.15 -> $a, target 0.05 -> $b"
    awk -v a="$a" -v b="$b" 'BEGIN { exit !(a > 0.13 && a < 0.22 && b > 0.03 && b < 0.11) }'
}

@test "--set control.NAME=off and --set sensors.NAME.FIELD=... reach the switches and the bus; a wrong name is refused" {
    # the same switch as control: {esc: off} in the file: the ESC-off run
    # is the sedan without ESC, whose FMVSS 126 series fails (exit 1)
    run --separate-stderr "$VDTEST" run scenarios/sine-with-dwell.yaml --set control.esc=off -o off
    [ "$status" -eq 1 ]
    grep -q '"name": "esc"' off/summary.json && false
    run --separate-stderr "$VDTEST" run scenarios/sine-with-dwell.yaml --set control.escc=off -o bad
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"no controller 'escc' in this run (its controllers: tcs, esc, abs)"* ]]
    [ ! -e bad ]
    run --separate-stderr "$VDTEST" run scenarios/step-steer-80.yaml --set sensors.yaw_rat.noise=0.5deg/s -o bad
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"did you mean 'yaw_rate'?"* ]]
    [ ! -e bad ]
}

@test "a scenario's controller with before: NAME runs just before the vehicle's NAME; without it, after the chain" {
    # suv-1600-esc's chain is [tcs, esc, abs]: a user's yaw limiter placed
    # before the car's ABS (so the ABS, last, limits the slip of a wheel
    # it brakes), a second controller at the end
    printf 'base: scenarios/iso-slalom-55.yaml\nvehicle: vehicles/suv-1600-esc.yaml\nsimulation: {duration: 2 s}\ncontrollers:\n  - {builtin: yaw-limiter, period: 10 ms, before: abs}\n  - {builtin: abs-pi}\n' >s.yaml
    run "$VDTEST" run s.yaml -o out
    [ "$status" -le 1 ]
    order=$(python3 -c 'import json; print(" ".join(c["name"] + "/" + c["from"] for c in json.load(open("out/summary.json"))["controllers"]))')
    echo "chain: $order"
    [ "$order" = "tcs/vehicle esc/vehicle yaw-limiter/scenario abs/vehicle abs-pi/scenario" ]
}

@test "before: naming no controller of the vehicle, or written in a vehicle's list: exit 2 at its line" {
    printf 'base: scenarios/iso-slalom-55.yaml\nvehicle: vehicles/suv-1600-esc.yaml\ncontrollers:\n  - {builtin: yaw-limiter, before: abz}\n' >s.yaml
    run --separate-stderr "$VDTEST" run s.yaml -o out
    [ "$status" -eq 2 ]
    [[ "$stderr" == "s.yaml:4:36: controllers[0] (yaw-limiter): before: 'abz' is not a controller of the vehicle (its controllers: tcs, esc, abs)"* ]] || { echo "got: $stderr"; return 1; }
    [ ! -e out ]
    printf 'base: sedan-1600.yaml\nname: v\ncontrollers:\n  - {builtin: esc, before: abs-pi}\n  - {builtin: abs-pi}\n' >vehicles/v.yaml
    printf 'base: scenarios/iso-slalom-55.yaml\nvehicle: vehicles/v.yaml\n' >s.yaml
    run --separate-stderr "$VDTEST" run s.yaml -o out
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"vehicles/v.yaml:4:20: "*"before: places a scenario's controller in the vehicle's chain"* ]] || { echo "got: $stderr"; return 1; }
    [ ! -e out ]
}
