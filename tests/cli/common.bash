# Fixtures shared by the CLI tests (bats: `load common`).

# vd_small_sweep FILE: a sweep of 2 masses x 2 speeds of the step steer
# (about 5 ms a point), on the scenario in $SRC; the table sweep.bats and
# resume.bats take as their reference.
vd_small_sweep() {
    cat >"$1" <<EOF2
name: small
scenario: $SRC/scenarios/step-steer-80.yaml
grid:
  vehicle.mass: [1500, 1600 kg]
  maneuver.initial_speed: {from: 60 km/h, to: 80 km/h, step: 20 km/h}
EOF2
}

# json FILE EXPR: a Python expression on the parsed JSON (as j)
json() {
    python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))' "$1" "$2"
}
