#!/usr/bin/env bats
# Output that cannot be written: an output directory that cannot be used
# (exit 2, before anything runs) and a write that fails half-way through
# (exit 3): disk full (a 64 KiB tmpfs, when mount works) and a file size
# limit (`ulimit -f`: the kernel's SIGXFSZ must be ignored so that write()
# fails with EFBIG and the error path runs).
#
# Every test asserts the exit code, a message naming the path and the OS
# reason, and that nothing is left that looks complete: no file under its
# final name unless it is a summary that says "error", no temporaries
# (NAME.tmp.PID, the probe file). The suite runs as root, for whom chmod'ed
# directories are writable: unwritable places are a path under a regular
# file (ENOTDIR), /proc and /sys.
bats_require_minimum_version 1.5.0

setup() {
    : "${VDTEST:?set VDTEST to the vdtest binary (make cli does)}"
    SRC="$(cd "$BATS_TEST_DIRNAME/../.." && pwd)"
    BRAKING="$SRC/scenarios/braking-100-0-abs.yaml"
    SLALOM="$SRC/scenarios/iso-slalom-55.yaml"
    SWEEP="$SRC/scenarios/sweeps/cg-height-slalom.yaml"
    # Debian's python3 (.ci/deps) when there: a pyenv shim costs ~0.5 s a call
    if [ -x /usr/bin/python3 ]; then PY=/usr/bin/python3; else PY=python3; fi
    cd "$BATS_TEST_TMPDIR"
    touch plainfile
}

teardown() {
    if [ -n "${MNT:-}" ] && mountpoint -q "$MNT"; then
        umount "$MNT"
    fi
}

# limited KIB CMD...: `run` CMD under a file size limit of KIB KiB (bash's
# ulimit -f counts 1024-byte blocks). Only the command is limited: bats
# captures its output through a pipe.
limited() {
    local kib=$1
    shift
    run bash -c 'ulimit -f "$0" && exec "$@"' "$kib" "$@"
}

# json FILE EXPR: a Python expression on the parsed JSON (as j)
json() {
    "$PY" -c 'import json,sys; j=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))' "$1" "$2"
}

# no_leftovers DIR: no temporary files and no probe file anywhere under DIR
no_leftovers() {
    local left
    left="$(find "$1" \( -name '*.tmp.*' -o -name '.vdtest-probe*' \) -print)"
    if [ -n "$left" ]; then
        echo "left behind: $left"
        return 1
    fi
}

# one_line: the output is a single line
one_line() {
    [ "$(printf '%s\n' "$output" | wc -l)" -eq 1 ]
}

# ---- an output location that cannot be used: exit 2, nothing written --------------

@test "run -o under a regular file: exit 2, one line naming the path and ENOTDIR" {
    run "$VDTEST" run "$BRAKING" -o plainfile/out
    [ "$status" -eq 2 ]
    one_line
    [[ "$output" == "plainfile/out: "*"plainfile: Not a directory" ]]
    [ -f plainfile ] && [ ! -s plainfile ]
}

@test "run -o in /proc and /sys: exit 2, one line naming the path and the reason" {
    # a directory that cannot be made
    run "$VDTEST" run "$BRAKING" -o /proc/vdtest-no-such-dir
    [ "$status" -eq 2 ]
    one_line
    [[ "$output" == "/proc/vdtest-no-such-dir: cannot create directory /proc/vdtest-no-such-dir: "* ]]
    # a directory that exists but takes no files: refused before the run
    run "$VDTEST" run "$BRAKING" -o /proc
    [ "$status" -eq 2 ]
    one_line
    [[ "$output" == "/proc: cannot create files in this directory: "* ]]
    [[ "$output" != *"pass"* ]]
    if [ -d /sys/kernel ]; then
        run "$VDTEST" run "$BRAKING" -o /sys/kernel/vdtest-no-such-dir
        [ "$status" -eq 2 ]
        one_line
        [[ "$output" == "/sys/kernel/vdtest-no-such-dir: cannot create directory "* ]]
    fi
}

@test "sweep, merge, golden, plot: an unusable output directory is exit 2 naming it" {
    run "$VDTEST" sweep "$SWEEP" -o plainfile/sw
    [ "$status" -eq 2 ]
    one_line
    [[ "$output" == "plainfile/sw: cannot create directory plainfile: Not a directory" ]]
    run "$VDTEST" sweep "$SWEEP" -o /proc
    [ "$status" -eq 2 ]
    [[ "$output" == "/proc: cannot create files in this directory: "* ]]

    "$VDTEST" sweep "$SWEEP" -o sw -j 2 2>/dev/null
    run "$VDTEST" merge sw -o plainfile/merged
    [ "$status" -eq 2 ]
    one_line
    [[ "$output" == "plainfile/merged: cannot create directory plainfile: Not a directory" ]]

    run "$VDTEST" golden --golden plainfile/g "$BRAKING"
    [ "$status" -eq 2 ]
    one_line
    [[ "$output" == "plainfile/g: cannot create directory plainfile: Not a directory" ]]

    run "$VDTEST" plot sw -o plainfile/pics
    one_line
    if command -v gnuplot >/dev/null 2>&1; then
        [ "$status" -eq 2 ]
        [[ "$output" == "plainfile/pics: cannot create directory plainfile: Not a directory" ]]
    else # plot looks for gnuplot before it makes its directory (nothing made)
        [ "$status" -eq 3 ]
        [[ "$output" == "vdtest plot: gnuplot not found: "* ]]
    fi
    [ -z "$(ls sw | grep -v -e '^points$' -e '^manifest.json$' -e '^results.csv$')" ]
    no_leftovers .
}

@test "check: --junit, --json, --keep that cannot be written are exit 2 before any run" {
    G="$SRC/golden"
    for opt in --junit --json; do
        run "$VDTEST" check --golden "$G" "$BRAKING" $opt plainfile/report
        [ "$status" -eq 2 ]
        one_line
        [[ "$output" == "plainfile/report: cannot create the file: Not a directory" ]]
        run "$VDTEST" check --golden "$G" "$BRAKING" $opt /proc/vdtest-report
        [ "$status" -eq 2 ]
        one_line
        [[ "$output" == "/proc/vdtest-report: cannot create the file: "* ]]
        mkdir -p adir
        run "$VDTEST" check --golden "$G" "$BRAKING" $opt adir
        [ "$status" -eq 2 ]
        [[ "$output" == "adir: cannot write: Is a directory" ]]
    done
    run "$VDTEST" check --golden "$G" "$BRAKING" --keep plainfile/keep
    [ "$status" -eq 2 ]
    one_line
    [[ "$output" == "plainfile/keep: cannot create directory plainfile: Not a directory" ]]
    # nothing ran: no result line, no report
    [[ "$output" != *"check:"* ]]
    [ -z "$(ls adir)" ]
    no_leftovers .
}

# ---- a file size limit: exit 3, nothing left that looks complete --------------------

@test "run: the trace hits the file size limit: exit 3, no trace, summary says error" {
    for fmt in csv.gz csv; do
        # a complete earlier run in the same directory: it must not survive
        "$VDTEST" run "$BRAKING" -o o --format "$fmt" 2>/dev/null
        [ "$(json o/summary.json 'j["verdict"]')" = pass ]
        # 32 KiB: the trace (40 KB gzip'ed) does not fit, the summary (25 KB,
        # most of it the effective parameters) does
        limited 32 "$VDTEST" run "$BRAKING" -o o --format "$fmt"
        [ "$status" -eq 3 ] # killed by SIGXFSZ would be 153
        one_line
        [ "$output" = "o/trace.$fmt: write failed: File too large" ]
        [ ! -e o/trace.csv.gz ] && [ ! -e o/trace.csv ]
        [ "$(json o/summary.json 'j["verdict"]')" = error ]
        [ "$(json o/summary.json 'j["reason"]')" = "o/trace.$fmt: write failed: File too large" ]
        [ "$(json o/summary.json 'j["trace"]')" = None ]
        no_leftovers o
        [ "$(ls o)" = summary.json ]
    done
}

@test "run: the summary hits the file size limit: exit 3, nothing left, not even the trace" {
    "$VDTEST" run "$BRAKING" -o o 2>/dev/null
    # 1 KiB: the trace at 1 row/s (~1 KB gzip'ed) fits, the summary (~2 KB) does not
    limited 1 "$VDTEST" run "$BRAKING" -o o --rate 1
    [ "$status" -eq 3 ]
    one_line
    [ "$output" = "o/summary.json: write failed: File too large" ]
    # a trace without its summary would be a result without a verdict: gone,
    # and the earlier run's summary with it
    [ -z "$(ls -A o)" ]
}

@test "run: course.csv hits the file size limit: exit 3, no trace, no course, summary error" {
    # 32 KiB at 1 row/s: the trace (3 KB) and summary (24 KB) of a slalom of
    # 30 cones fit, its course (51 KB) does not
    limited 32 "$VDTEST" run "$SLALOM" -o o --rate 1 --set maneuver.cones_count=30
    [ "$status" -eq 3 ]
    one_line
    [ "$output" = "o/course.csv: write failed: File too large" ]
    [ ! -e o/course.csv ] && [ ! -e o/trace.csv.gz ]
    [ "$(json o/summary.json 'j["verdict"]')" = error ]
    [[ "$(json o/summary.json 'j["reason"]')" == "o/course.csv: "* ]]
    no_leftovers o
}

@test "sweep: results.csv, the manifest, the traces hit the file size limit: exit 3, no results.csv" {
    # 4 KiB: the manifest and the point files (2 KB) fit, results.csv (9 KB) not
    limited 4 "$VDTEST" sweep "$SWEEP" -o sw -j 2
    [ "$status" -eq 3 ]
    one_line
    [ "$output" = "sw/results.csv: write failed: File too large" ]
    [ ! -e sw/results.csv ]
    no_leftovers sw
    # what is there is whole: every point file parses (--resume reuses them)
    [ "$(ls sw/points/*.json | wc -l)" -eq 41 ]
    "$PY" -c 'import json,sys; [json.load(open(f))["verdict"] for f in sys.argv[1:]]' sw/points/*.json
    # and --resume without the limit finishes the table
    run "$VDTEST" sweep "$SWEEP" -o sw -j 2 --resume
    [ "$status" -eq 0 ]
    [ -f sw/results.csv ]

    # 1 KiB: not even the manifest
    limited 1 "$VDTEST" sweep "$SWEEP" -o sw1 -j 2
    [ "$status" -eq 3 ]
    one_line
    [ "$output" = "sw1/manifest.json: write failed: File too large" ]
    [ ! -e sw1/manifest.json ] && [ ! -e sw1/results.csv ]
    [ -z "$(ls -A sw1/points)" ]
    no_leftovers sw1

    # --traces, 16 KiB: every trace (200 KB) fails; the sweep stops at the
    # first failure instead of running the other 40 points into the same wall
    limited 16 "$VDTEST" sweep "$SWEEP" -o swt -j 2 --traces
    [ "$status" -eq 3 ]
    one_line
    [[ "$output" == *"41 of 41 points have no result (first: point 0: swt/points/000000/trace.csv.gz: write failed: File too large); stopped at the first write that failed; no results.csv"* ]]
    [ ! -e swt/results.csv ]
    [ -z "$(find swt/points -type f)" ]
    no_leftovers swt
}

@test "merge: results.csv hits the file size limit: exit 3, no results.csv in OUT" {
    "$VDTEST" sweep "$SWEEP" -o sw -j 2 2>/dev/null
    limited 4 "$VDTEST" merge sw -o merged
    [ "$status" -eq 3 ]
    one_line
    [ "$output" = "merged/results.csv: write failed: File too large" ]
    [ ! -e merged/results.csv ]
    no_leftovers merged
}

@test "golden: a run that hits the file size limit replaces nothing and leaves nothing" {
    G="$BATS_TEST_TMPDIR/g"
    "$VDTEST" golden --golden "$G" "$BRAKING" >/dev/null
    before="$(cd "$G" && find . -type f | sort | xargs sha256sum)"
    limited 8 "$VDTEST" golden --golden "$G" "$BRAKING"
    [ "$status" -eq 3 ]
    [[ "$output" == *"braking-100-0-abs.yaml: the run did not complete (exit 3); $G/braking-100-0-abs/ unchanged"* ]]
    [[ "$output" == *"/trace.csv.gz: write failed: File too large"* ]]
    # the old golden, byte for byte, and no .NAME.new.PID or .logs.PID left
    [ "$(cd "$G" && find . -type f | sort | xargs sha256sum)" = "$before" ]
    [ "$(ls -A "$G")" = braking-100-0-abs ]
    no_leftovers "$G"
}

@test "plot: gnuplot's picture cut short by the file size limit is not kept: exit 3" {
    command -v gnuplot >/dev/null 2>&1 || skip "gnuplot is not installed (sh .ci/deps installs gnuplot-nox)"
    "$VDTEST" sweep "$SWEEP" -o sw -j 2 2>/dev/null
    for fmt in png svg; do
        # an older picture of the same name goes too: it would not be this one
        "$VDTEST" plot sw --format "$fmt" >/dev/null
        [ -s "sw/sweep.$fmt" ]
        # 8 KiB: the picture (more than 100 KB) does not fit
        limited 8 "$VDTEST" plot sw --format "$fmt"
        [ "$status" -eq 3 ]
        [[ "$output" == *"vdtest plot: sw/sweep.$fmt: gnuplot wrote an incomplete $fmt"* ]]
        [ ! -e "sw/sweep.$fmt" ]
        [ -z "$(find sw -name '.sweep.tmp.*')" ]
        no_leftovers sw
    done
}

@test "standard output that cannot be written is exit 3 with a message" {
    [ -w /dev/full ] || skip "no /dev/full"
    run bash -c '"$0" signals > /dev/full' "$VDTEST"
    [ "$status" -eq 3 ]
    [[ "$output" == "vdtest signals: cannot write the standard output: No space left on device" ]]
}

# ---- a full disk: a 64 KiB tmpfs ------------------------------------------------------

@test "disk full (64 KiB tmpfs): trace and report fail with ENOSPC, exit 3, nothing complete left" {
    MNT="$BATS_TEST_TMPDIR/mnt"
    mkdir -p "$MNT"
    if ! mount -t tmpfs -o size=64k tmpfs "$MNT" 2>mount.err; then
        skip "cannot mount a tmpfs here (needs root and mount rights): $(cat mount.err)"
    fi
    # the slalom's trace (200 KB) does not fit; the error summary does
    # once the temporary trace is removed
    run "$VDTEST" run "$SLALOM" -o "$MNT/run"
    [ "$status" -eq 3 ]
    one_line
    [ "$output" = "$MNT/run/trace.csv.gz: write failed: No space left on device" ]
    [ ! -e "$MNT/run/trace.csv.gz" ] && [ ! -e "$MNT/run/course.csv" ]
    [ "$(json "$MNT/run/summary.json" 'j["verdict"]')" = error ]
    no_leftovers "$MNT"
    rm -r "$MNT/run"

    # a full disk: the check runs elsewhere, its report cannot be written
    dd if=/dev/zero of="$MNT/fill" bs=4k count=64 2>/dev/null || true
    run "$VDTEST" check --golden "$SRC/golden" "$BRAKING" -q --junit "$MNT/junit.xml"
    [ "$status" -eq 3 ]
    [[ "$output" == *"$MNT/junit.xml: write failed: No space left on device"* ]]
    [ ! -e "$MNT/junit.xml" ]
    run "$VDTEST" check --golden "$SRC/golden" "$BRAKING" -q --json "$MNT/check.json"
    [ "$status" -eq 3 ]
    [[ "$output" == *"$MNT/check.json: write failed: No space left on device"* ]]
    [ ! -e "$MNT/check.json" ]
    [ "$(ls -A "$MNT")" = fill ]
}

# ---- and when everything fits ---------------------------------------------------------

@test "successful run, sweep, merge, check, golden leave no temporaries or probe files" {
    run "$VDTEST" run "$SLALOM" -o o
    [ "$status" -eq 0 ]
    [ -s o/trace.csv.gz ] && [ -s o/summary.json ] && [ -s o/course.csv ]
    "$VDTEST" sweep "$SWEEP" -o sw -j 2 --traces 2>/dev/null
    [ -s sw/results.csv ]
    "$VDTEST" merge sw -o merged 2>/dev/null
    [ -s merged/results.csv ]
    "$VDTEST" golden --golden g "$BRAKING" >/dev/null
    run "$VDTEST" check --golden g "$BRAKING" -q --junit j.xml --json c.json --keep k
    [ "$status" -eq 0 ]
    [ -s j.xml ] && [ -s c.json ]
    no_leftovers .
}
