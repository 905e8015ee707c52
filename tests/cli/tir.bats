#!/usr/bin/env bats
# Magic Formula tires from .tir files in vehicle files: `tir:` relative to
# the file that says it, overrides beside it and by --set, the .tir's
# errors at its FILE:LINE:COL (exit 2, nothing written), unknown keys as
# notes, the range counters in summary.json (docs/tires.md).
bats_require_minimum_version 1.5.0

setup() {
    : "${VDTEST:?set VDTEST to the vdtest binary (make cli does)}"
    SRC="$(cd "$BATS_TEST_DIRNAME/../.." && pwd)"
    cd "$BATS_TEST_TMPDIR"
    cp -r "$SRC/scenarios" "$SRC/vehicles" "$SRC/tires" .
    mkdir -p data && cp "$SRC"/tests/data/tir/*.tir data/
}

json() {
    python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))' "$1" "$2"
}

# a car in cars/ whose front tire is data/FILE (relative path, another dir)
car_on() {
    mkdir -p cars
    cat >cars/car.yaml <<EOF
base: ../vehicles/sedan-1600.yaml
name: car-on-$1
tires:
  front: {tir: ../data/$1${2:+, $2}}
EOF
}

@test "tir: the shipped MF car runs, and summary.json counts its tire ranges per wheel" {
    run --separate-stderr "$VDTEST" run -o mf scenarios/braking-100-0-abs.yaml \
        --set vehicle=vehicles/sedan-1600-mf.yaml
    echo "$stderr"
    # a verdict (it stops in 42.08 m against the scenario's 42 m: fail, 1)
    [ "$status" -le 1 ]
    [ "$(json mf/summary.json 'j["verdict"]')" != error ]
    [ "$(json mf/summary.json 'j["vehicle"]')" = sedan-1600-mf ]
    [ "$(json mf/summary.json 'sorted(j["tire_ranges"])')" = "['FL', 'FR', 'RL', 'RR']" ]
    # the built-in copy of the car finds the built-in copy of its .tir
    run --separate-stderr "$VDTEST" validate embedded:vehicles/sedan-1600-mf.yaml
    [ "$status" -eq 0 ]
    # the TMeasy car's summary has no such object
    run --separate-stderr "$VDTEST" run -o tm scenarios/braking-100-0-abs.yaml
    [ "$(json tm/summary.json '"tire_ranges" in j')" = False ]
}

@test "tir: a load above the file's FZMAX is counted on the wheels that carry it" {
    # the sedan's static front wheel load is 4.6 kN, the rear 3.2 kN: with
    # FZMAX 4 kN the front wheels are above it every step, the rear never
    run --separate-stderr "$VDTEST" run -o r scenarios/braking-100-0-abs.yaml \
        --set vehicle=vehicles/sedan-1600-mf.yaml --set 'vehicle.tires.*.FZMAX=4000'
    echo "$stderr"
    # the fronts' braking force is that of 4 kN: the stop may miss its limit
    [ "$status" -le 1 ]
    steps=$(json r/summary.json 'j["steps"]')
    fl=$(json r/summary.json 'j["tire_ranges"]["FL"]["fz_above_max"]')
    rl=$(json r/summary.json 'j["tire_ranges"]["RL"]["fz_above_max"]')
    echo "steps $steps FL $fl RL $rl"
    [ "$fl" -gt $((steps / 2)) ]
    [ "$rl" -eq 0 ]
}

@test "tir: keys beside tir: override the file, --set after them; show names each source" {
    car_on pac2002-si.tir "LMUY: 0.9"
    run --separate-stderr "$VDTEST" show cars/car.yaml --set vehicle.tires.front.PKY1=-20
    echo "$output"
    [ "$status" -eq 0 ]
    [[ "$output" == *"vehicle.tires.front.model "*"= mf "*"data/pac2002-si.tir"* ]]
    [[ "$output" == *"vehicle.tires.front.LMUY "*"= 0.9 "*"cars/car.yaml:4:"* ]]
    [[ "$output" == *"vehicle.tires.front.PKY1 "*"= -20 "*"--set vehicle.tires.front.PKY1=-20"* ]]
    [[ "$output" == *"vehicle.tires.front.FNOMIN "*"= 4000 N "*"data/pac2002-si.tir"* ]]
    # the rear keeps the base's TMeasy tire
    [[ "$output" == *"vehicle.tires.rear.model "*"= tmeasy "* ]]
}

@test "tir: a --set path is relative to the working directory" {
    run --separate-stderr "$VDTEST" show vehicles/sedan-1600.yaml \
        --set vehicle.tires.rear.tir=data/mf62.tir
    echo "$stderr"
    [ "$status" -eq 0 ]
    [[ "$output" == *"vehicle.tires.rear.FITTYP "*"= 62 "* ]]
}

@test "tir: unknown keys in the .tir are notes on stderr at FILE:LINE:COL, the run goes on" {
    car_on pac2002-mm-kn-deg.tir
    run --separate-stderr "$VDTEST" validate cars/car.yaml
    echo "$stderr"
    [ "$status" -eq 0 ]
    [[ "$stderr" == *"data/pac2002-mm-kn-deg.tir:21:1: unknown key 'TREAD_DEPTH' in [GOODYEAR] (ignored)"* ]]
}

@test "tir: each malformed .tir is exit 2 at its FILE:LINE:COL and writes nothing" {
    while read -r f where msg; do
        car_on "$f"
        run --separate-stderr "$VDTEST" run -o out scenarios/braking-100-0-abs.yaml \
            --set vehicle=cars/car.yaml
        echo "$f: $stderr"
        [ "$status" -eq 2 ]
        [[ "$stderr" == *"data/$f:$where: $msg"* ]]
        [ ! -e out ]
    done <<'EOF'
bad-not-a-number.tir 94:8 PKY1: expected a number, found '-15.3x4'
bad-fittyp.tir 15:10 FITTYP 7 is not a Magic Formula version
bad-duplicate.tir 87:1 PCY1 given twice in [LATERAL_COEFFICIENTS] (first at line 86)
bad-header.tir 128:1 section header without ']'
bad-cut.tir 130:8 QBZ2: expected a number, found '-1.3e'
bad-no-fnomin.tir 25:1 missing FNOMIN in [VERTICAL]
bad-no-lateral.tir 157:1 missing section [LATERAL_COEFFICIENTS]
EOF
}

@test "tir: a file that cannot be read is an error at the tir: key" {
    car_on no-such.tir
    run --separate-stderr "$VDTEST" validate cars/car.yaml
    echo "$stderr"
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"cars/car.yaml:4:16: vehicle.tires.front.tir: cannot read '../data/no-such.tir' (resolved to data/no-such.tir): No such file or directory"* ]]
}
