#!/usr/bin/env bats
# plots/trace.gp renders a run's trace (a real gnuplot run, real trace).

setup() {
    cd "$BATS_TEST_DIRNAME/../.."
}

@test "plots/trace.gp turns a run's csv.gz trace into a PNG" {
    if ! command -v gnuplot >/dev/null 2>&1; then
        skip "gnuplot is not installed (sh .ci/deps installs gnuplot-nox)"
    fi
    run "$VDTEST" run scenarios/step-steer-80.yaml -o "$BATS_TEST_TMPDIR/ss"
    [ "$status" -eq 0 ]
    run gnuplot -e "trace='$BATS_TEST_TMPDIR/ss/trace.csv.gz'; out='$BATS_TEST_TMPDIR/ss.png'" plots/trace.gp
    [ "$status" -eq 0 ]
    # a PNG signature and a plausible size (six panels with curves)
    [ "$(head -c 8 "$BATS_TEST_TMPDIR/ss.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]
    [ "$(stat -c %s "$BATS_TEST_TMPDIR/ss.png")" -gt 20000 ]
    # gnuplot warns (and draws nothing) when a column name is not in the trace
    [[ "$output" != *"no column with header"* ]]
}

@test "plots/trace.gp reads a plain csv trace too" {
    if ! command -v gnuplot >/dev/null 2>&1; then
        skip "gnuplot is not installed (sh .ci/deps installs gnuplot-nox)"
    fi
    run "$VDTEST" run scenarios/braking-100-0-abs.yaml --format csv -o "$BATS_TEST_TMPDIR/b"
    [ "$status" -eq 0 ]
    run gnuplot -e "trace='$BATS_TEST_TMPDIR/b/trace.csv'; out='$BATS_TEST_TMPDIR/b.png'" plots/trace.gp
    [ "$status" -eq 0 ]
    [[ "$output" != *"no column with header"* ]]
    [ "$(stat -c %s "$BATS_TEST_TMPDIR/b.png")" -gt 20000 ]
}
