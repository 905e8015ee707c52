#!/usr/bin/env bats
# Memory flat in simulated time: nothing may be kept per step, per trace
# row or per set point for the whole run (the trace writer flushes 32 KiB
# chunks, the road stores one lap, the monitors keep maxima). The figures
# for the full hour and for 10^3 / 10^4-point sweeps: tests/bench/memory.sh
# (make bench).
bats_require_minimum_version 1.5.0

setup() {
    : "${VDTEST:?set VDTEST to the vdtest binary (make cli does)}"
    SRC="$(cd "$BATS_TEST_DIRNAME/../.." && pwd)"
    cd "$BATS_TEST_TMPDIR"
}

# peak_rss FILE: the KiB GNU time wrote into FILE
peak_rss() {
    sed -n 's/^rss \([0-9][0-9]*\)$/\1/p' "$1"
}

@test "peak RSS does not grow with simulated time: endurance-1h for 60 s and for 600 s" {
    [ -x /usr/bin/time ] || skip "GNU time is not installed (sh .ci/deps installs time)"
    # the endurance laps cut to 60 s and 600 s, both traced at 100 Hz (the
    # golden rate of the ISO tests) so that the trace writer is exercised
    for d in 60 600; do
        run /usr/bin/time -f 'rss %M' -o "rss.$d" "$VDTEST" run "$SRC/scenarios/endurance-1h.yaml" \
            --set "simulation.duration=$d s" --rate 100 -o "out.$d"
        [ "$status" -eq 0 ]
    done
    a="$(peak_rss rss.60)"
    b="$(peak_rss rss.600)"
    echo "peak RSS: 60 s $a KiB, 600 s $b KiB" >&3
    # the longer run did ten times the work: 270,000 more 2 ms steps and
    # 54,000 more trace rows (plus the two header lines)
    [ "$(gzip -dc out.600/trace.csv.gz | wc -l)" -eq 60003 ]
    [ "$(gzip -dc out.60/trace.csv.gz | wc -l)" -eq 6003 ]
    # Margin 512 KiB: repeated identical runs differ by up to ~110 KiB here
    # (page-granular heap and libc start-up); anything kept per step of at
    # least 2 bytes (540 KB) or per trace row of at least 10 bytes would
    # exceed it. And far below the 50 MiB bound of the contract.
    [ "$((b - a))" -lt 512 ]
    # under valgrind (make valgrind) the RSS is valgrind's own, shadow
    # memory included: only the growth is the program's
    [ -n "${VDTEST_VALGRIND:-}" ] || [ "$b" -lt 51200 ]
}
