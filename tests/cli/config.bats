#!/usr/bin/env bats
# The configuration loader through `vdtest validate`: exact error lines,
# every error shown, hostile files rejected fast.
bats_require_minimum_version 1.5.0

setup() {
    : "${VDTEST:?set VDTEST to the vdtest binary (make cli does)}"
    cd "$BATS_TEST_TMPDIR"
    cat >car.yaml <<'EOF'
name: test car
mass: 1600 kg
cg_height: 0.55 m
wheelbase: 2.6 m
cg_to_front_axle: 1.05 m
track_front: 1.54 m
track_rear: 1.54 m
EOF
}

@test "config: typo gets a did-you-mean at its line and column" {
    sed -i 's/^wheelbase:/wheelbse:/' car.yaml
    run --separate-stderr "$VDTEST" validate car.yaml
    [ "$status" -eq 2 ]
    [ "$stderr" = "car.yaml:4:1: unknown key 'wheelbse' in vehicle (did you mean 'wheelbase'?)" ]
}

@test "config: every error is shown, sorted by position" {
    cat >bad.yaml <<'EOF'
name: x
mass: -5
cg_height: 0.55 km/h
wheelbase: .nan
cg_to_front_axle: 1.05
track_front: 1.5
track_rear: 1.5
mass: 1
EOF
    run --separate-stderr "$VDTEST" validate bad.yaml
    [ "$status" -eq 2 ]
    [ -z "$output" ]
    want="bad.yaml:2:7: vehicle.mass: must be > 0 kg (got -5); allowed: (0, 100000] kg
bad.yaml:3:12: vehicle.cg_height: 'km/h' is a speed; cg_height takes a length: m, mm, cm, km
bad.yaml:4:12: vehicle.wheelbase: value must be finite (got '.nan')
bad.yaml:8:1: duplicate key 'mass' (first at 2:1)"
    [ "$stderr" = "$want" ]
}

@test "config: a scenario's vehicle errors carry the vehicle file's name" {
    mkdir -p v s
    sed 's/^mass:.*/mass: 0/' car.yaml >v/car.yaml
    printf 'name: s\nvehicle: ../v/car.yaml\nmaneuver: {type: braking}\n' >s/s.yaml
    run --separate-stderr "$VDTEST" validate s/s.yaml
    [ "$status" -eq 2 ]
    [ "$stderr" = "v/car.yaml:2:7: vehicle.mass: must be > 0 kg (got 0); allowed: (0, 100000] kg" ]
}

@test "config: a missing vehicle file is reported at the scenario's key" {
    mkdir -p s
    printf 'name: s\nvehicle: ../vehicles/x.yaml\nmaneuver: {type: braking}\n' >s/s.yaml
    run --separate-stderr "$VDTEST" validate s/s.yaml
    [ "$status" -eq 2 ]
    [ "$stderr" = "s/s.yaml:2:10: vehicle: cannot open '../vehicles/x.yaml' (resolved to $PWD/vehicles/x.yaml): No such file or directory" ]
}

@test "config: empty file, neither vehicle nor scenario" {
    : >empty.yaml
    printf 'name: x\ncolour: red\n' >what.yaml
    run --separate-stderr "$VDTEST" validate empty.yaml what.yaml
    [ "$status" -eq 2 ]
    [ "${#stderr_lines[@]}" -eq 2 ]
    [ "${stderr_lines[0]}" = "empty.yaml:1:1: empty document (expected a mapping)" ]
    [ "${stderr_lines[1]}" = "what.yaml:1:1: cannot tell whether this is a vehicle or a scenario file (no 'maneuver' or 'mass' key)" ]
}

@test "config: binary garbage and non-UTF-8 text" {
    head -c 2048 /dev/urandom >junk.yaml
    printf 'name: caf\xe9\n' >latin1.yaml
    run --separate-stderr "$VDTEST" validate junk.yaml latin1.yaml
    [ "$status" -eq 2 ]
    [[ "${stderr_lines[0]}" =~ ^junk\.yaml:[0-9]+:[0-9]+:\ while\ reading\ the\ file\ as\ UTF-8\ text ]]
    [ "${stderr_lines[1]}" = "latin1.yaml:1:10: while reading the file as UTF-8 text: incomplete UTF-8 octet sequence (the file must be UTF-8 encoded)" ]
}

@test "config: hostile files fail fast (alias bomb, deep nesting, 100 MB)" {
    {
        echo 'a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]'
        for i in 1 2 3 4 5 6 7 8 9; do
            p=$((i - 1))
            echo "a$i: &a$i [*a$p, *a$p, *a$p, *a$p, *a$p, *a$p, *a$p, *a$p, *a$p, *a$p]"
        done
    } >bomb.yaml
    { printf 'a: '; head -c 10000 /dev/zero | tr '\0' '['; echo; } >deep.yaml
    truncate -s 100M huge.yaml
    SECONDS=0
    run --separate-stderr timeout 5 "$VDTEST" validate bomb.yaml deep.yaml huge.yaml
    [ "$status" -eq 2 ]
    [ "$SECONDS" -le 2 ]
    [[ "${stderr_lines[0]}" == "bomb.yaml:5:"*"too many YAML nodes (more than 100000"* ]]
    [ "${stderr_lines[1]}" = "deep.yaml:1:35: nesting deeper than 32 levels of mappings and lists" ]
    [ "${stderr_lines[2]}" = "huge.yaml:1:1: file too large (104857600 bytes or more; at most 1048576)" ]
}

@test "config: a steady circle without its speeds is refused at the maneuver (found by UBSan in the bad-input suite)" {
    # before: accepted, and the maneuver indexed speeds[-1]
    mkdir -p s v
    cp car.yaml v/car.yaml
    printf 'name: s\nvehicle: ../v/car.yaml\nmaneuver:\n  type: steady-circle\n  radius: 100 m\n' >s/s.yaml
    run --separate-stderr "$VDTEST" run s/s.yaml -o o
    [ "$status" -eq 2 ]
    [ "$stderr" = "s/s.yaml:3:1: maneuver.speeds: a steady-circle maneuver needs the list of speeds it holds, e.g. speeds: [40 km/h, 60 km/h]" ]
    [ ! -e o ]
}
