#!/bin/sh
# Sweep throughput and per-point overhead (issue 15, item 4): what a point
# costs besides its simulation loop, sweep points per second against another
# build side by side, and the master's peak memory against the grid size.
#
#   sh tests/bench/sweep.sh [VDTEST] [BASE] [PAIRS]      (make bench-sweep)
#
#   overhead  1000 points of step-steer-80 cut to 10 ms (10 steps), -j 1:
#             the CPU of the whole process tree (GNU time: user + sys, the
#             master and its reaped workers) less the points' own loop CPU
#             (cpu_time_s of each point file: the step loop only), per
#             point; median over PAIRS runs. The rest is the point's cost
#             outside its loop: loading its inputs, the model's set-up and
#             start equilibrium, its file, the master's bookkeeping.
#   slalom    the 1000-point CG-height slalom (cg-height-slalom.yaml with
#             the axis at count 1000), -j 2: points per second (wall), VDTEST
#             and BASE alternated PAIRS times, medians and the median of the
#             per-pair ratios; their results.csv compared (cmp).
#   rss       the master's peak RSS (the sweep's closing line, ru_maxrss) at
#             10^3, 10^4 and 10^5 points of a 1 ms run (one step), -j 2
#             (BASE up to 10^4 unless BENCH_BASE_1E5 is set).
#
# BASE (default: none) is another vdtest binary (e.g. the build the issue
# compares against); without it only VDTEST is measured. BENCH_ONLY=overhead,
# slalom or rss runs one part. Timing figures say what this machine did in
# this session: compare only the side-by-side figures of one run.
set -eu

VDTEST="${1:-build/vdtest}"
BASE="${2:-}"
PAIRS="${3:-9}"
ONLY="${BENCH_ONLY:-all}"
SRC="$(cd "$(dirname "$0")/../.." && pwd)"
case "$VDTEST" in /*) ;; *) VDTEST="$PWD/$VDTEST" ;; esac
case "$BASE" in "" | /*) ;; *) BASE="$PWD/$BASE" ;; esac
[ -x "$VDTEST" ] || { echo "sweep.sh: no vdtest binary at $VDTEST" >&2; exit 2; }
[ -z "$BASE" ] || [ -x "$BASE" ] || { echo "sweep.sh: no vdtest binary at $BASE" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "sweep.sh: GNU time is not installed (sh .ci/deps installs time)" >&2; exit 2; }

cd "$SRC"
TMP="$(mktemp -d "${TMPDIR:-/tmp}/vdtest-sweepbench-XXXXXX")"
trap 'rm -rf "$TMP"' EXIT INT TERM

median() { # the median of the numbers on stdin
    sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) print "nan"; else if (NR % 2) print v[(NR + 1) / 2]; else printf "%.6g\n", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}

# loop_cpu DIR: the sum of the points' loop CPU (cpu_time_s) [s]
loop_cpu() {
    cat "$1"/points/*.json | sed -n 's/^ *"cpu_time_s": \([0-9.eE+-]*\),*$/\1/p' |
        awk '{ s += $1 } END { printf "%.6f\n", s }'
}

# overhead BIN TAG: one run; prints "TOTAL_CPU_MS_PER_POINT OVERHEAD_MS_PER_POINT WALL_MS_PER_POINT"
overhead() {
    rm -rf "$TMP/ov"
    /usr/bin/time -f '%e %U %S' -o "$TMP/ov.time" "$1" sweep "$TMP/short.yaml" -o "$TMP/ov" -j 1 \
        --set simulation.duration=0.01 >/dev/null 2>"$TMP/ov.err" || {
        cat "$TMP/ov.err" >&2
        exit 1
    }
    read -r wall user sys <"$TMP/ov.time"
    lc="$(loop_cpu "$TMP/ov")"
    awk -v w="$wall" -v u="$user" -v s="$sys" -v l="$lc" -v n=1000 \
        'BEGIN { printf "%.4f %.4f %.4f\n", (u + s) / n * 1e3, (u + s - l) / n * 1e3, w / n * 1e3 }'
}

if [ "$ONLY" = all ] || [ "$ONLY" = overhead ]; then
    cat >"$TMP/short.yaml" <<EOF
name: short
scenario: $SRC/scenarios/step-steer-80.yaml
grid:
  vehicle.cg_height: {from: 0.50, to: 0.60, count: 1000}
EOF
    echo "overhead: 1000 points of step-steer-80 cut to 10 ms (10 steps), -j 1, $PAIRS runs each"
    : >"$TMP/ov.new"
    : >"$TMP/ov.base"
    i=0
    while [ "$i" -lt "$PAIRS" ]; do
        overhead "$VDTEST" >>"$TMP/ov.new"
        [ -z "$BASE" ] || overhead "$BASE" >>"$TMP/ov.base"
        i=$((i + 1))
    done
    for t in new base; do
        [ -s "$TMP/ov.$t" ] || continue
        printf '  %-4s CPU per point %s ms, beyond the loop %s ms; wall per point %s ms\n' "$t" \
            "$(cut -d' ' -f1 "$TMP/ov.$t" | median)" "$(cut -d' ' -f2 "$TMP/ov.$t" | median)" \
            "$(cut -d' ' -f3 "$TMP/ov.$t" | median)"
    done
fi

# slalom BIN OUT: points per second of one 1000-point slalom sweep, -j 2
slalom() {
    rm -rf "$2"
    t0="$(date +%s.%N)"
    "$1" sweep "$TMP/slalom.yaml" -o "$2" -j 2 >/dev/null 2>"$TMP/sl.err" || {
        cat "$TMP/sl.err" >&2
        exit 1
    }
    t1="$(date +%s.%N)"
    awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f\n", 1000 / (b - a) }'
}

if [ "$ONLY" = all ] || [ "$ONLY" = slalom ]; then
    sed 's/{from: 0.55, to: 0.95, step: 0.01}/{from: 0.55, to: 0.95, count: 1000}/; s/^name: .*/name: cg-height-slalom-1000/' \
        scenarios/sweeps/cg-height-slalom.yaml >"$TMP/slalom.yaml"
    sed -i "s|^scenario: ../|scenario: $SRC/scenarios/|" "$TMP/slalom.yaml"
    echo "slalom: 1000-point CG-height slalom, -j 2, points per second, $PAIRS alternated pairs"
    : >"$TMP/sl.pairs"
    i=0
    while [ "$i" -lt "$PAIRS" ]; do
        a="$(slalom "$VDTEST" "$TMP/sl-new")"
        if [ -n "$BASE" ]; then
            b="$(slalom "$BASE" "$TMP/sl-base")"
            echo "$a $b" >>"$TMP/sl.pairs"
            cmp -s "$TMP/sl-new/results.csv" "$TMP/sl-base/results.csv" ||
                echo "  results.csv differs from BASE's (pair $((i + 1)))"
        else
            echo "$a" >>"$TMP/sl.pairs"
        fi
        i=$((i + 1))
    done
    printf '  new  %s points/s (median)\n' "$(cut -d' ' -f1 "$TMP/sl.pairs" | median)"
    if [ -n "$BASE" ]; then
        printf '  base %s points/s (median)\n' "$(cut -d' ' -f2 "$TMP/sl.pairs" | median)"
        printf '  new/base: median of the pair ratios %s (pairs: %s)\n' \
            "$(awk '{ printf "%.4f\n", $1 / $2 }' "$TMP/sl.pairs" | median)" \
            "$(awk '{ printf "%.2f ", $1 / $2 }' "$TMP/sl.pairs")"
    fi
fi

# rss BIN N: the master's and the largest worker's peak RSS [MiB] at N points
rss() {
    cat >"$TMP/rss.yaml" <<EOF
name: rss
scenario: $SRC/scenarios/step-steer-80.yaml
grid:
  vehicle.cg_height: {from: 0.50, to: 0.60, count: $2}
EOF
    rm -rf "$TMP/rss"
    "$1" sweep "$TMP/rss.yaml" -o "$TMP/rss" -j 2 --set simulation.duration=0.001 >/dev/null 2>"$TMP/rss.err" || {
        cat "$TMP/rss.err" >&2
        exit 1
    }
    tail -n 1 "$TMP/rss.err" | sed -n 's/.*peak RSS \([0-9.]*\) MiB, workers \([0-9.]*\) MiB.*/\1 \2/p'
}

if [ "$ONLY" = all ] || [ "$ONLY" = rss ]; then
    echo "rss: the master's peak RSS (ru_maxrss), -j 2, points of 1 ms (one step)"
    for n in 1000 10000 100000; do
        for t in new base; do
            bin="$VDTEST"
            [ "$t" = new ] || bin="$BASE"
            [ -n "$bin" ] || continue
            # BASE at 10^5: its fsync per point makes that run take many minutes
            [ "$t" = new ] || [ "$n" -le 10000 ] || [ -n "${BENCH_BASE_1E5:-}" ] || continue
            set -- $(rss "$bin" "$n")
            printf '  %-4s %6d points: master %s MiB, largest worker %s MiB\n' "$t" "$n" "$1" "$2"
        done
    done
fi
