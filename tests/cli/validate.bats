#!/usr/bin/env bats
# vdtest validate: good files, bad files, mixtures.
bats_require_minimum_version 1.5.0

setup() {
    : "${VDTEST:?set VDTEST to the vdtest binary (make cli does)}"
    SRC="$(cd "$BATS_TEST_DIRNAME/../.." && pwd)"
    cd "$BATS_TEST_TMPDIR"
    cp -r "$SRC/scenarios" "$SRC/vehicles" "$SRC/tires" "$SRC/roads" .
}

@test "every shipped vehicle and scenario validates" {
    run --separate-stderr "$VDTEST" validate vehicles/*.yaml scenarios/*.yaml
    [ "$status" -eq 0 ]
    [ -z "$stderr" ]
    n=$(ls vehicles/*.yaml scenarios/*.yaml | wc -l)
    [ "${#lines[@]}" -eq "$n" ]
    for f in vehicles/*.yaml scenarios/*.yaml; do
        printf '%s\n' "${lines[@]}" | grep -qxF "$f: ok"
    done
}

@test "a bad file: errors as FILE:LINE:COL: on stderr, exit 2" {
    cp vehicles/sedan-1600.yaml vehicles/bad.yaml
    printf 'colour_of_the_car: red\n' >>vehicles/bad.yaml
    line=$(wc -l <vehicles/bad.yaml)
    run --separate-stderr "$VDTEST" validate vehicles/bad.yaml
    [ "$status" -eq 2 ]
    [ -z "$output" ]
    [[ "$stderr" =~ ^vehicles/bad\.yaml:$line:1:\  ]]
    [[ "$stderr" == *colour_of_the_car* ]]
}

@test "good and bad together: ok lines for the good ones, exit 2" {
    printf 'name: [unclosed\n' >broken.yaml
    run --separate-stderr "$VDTEST" validate scenarios/braking-100-0-abs.yaml broken.yaml vehicles/suv-1600.yaml
    [ "$status" -eq 2 ]
    [ "${lines[0]}" = "scenarios/braking-100-0-abs.yaml: ok" ]
    [ "${lines[1]}" = "vehicles/suv-1600.yaml: ok" ]
    [[ "$stderr" =~ broken\.yaml:[0-9]+:[0-9]+:\  ]]
}

@test "a scenario whose vehicle has an error fails validation" {
    sed -i 's/^mass:.*/mass: -5/' vehicles/sedan-1600.yaml vehicles/suv-1600.yaml
    run --separate-stderr "$VDTEST" validate scenarios/braking-100-0-abs.yaml
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"mass"* ]]
}

@test "a missing file: exit 2, the message names it" {
    run --separate-stderr "$VDTEST" validate nope.yaml
    [ "$status" -eq 2 ]
    [[ "$stderr" == *nope.yaml* ]]
}

@test "no file: usage error" {
    run --separate-stderr "$VDTEST" validate
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"no FILE"* ]]
}
