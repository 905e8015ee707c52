#!/bin/sh
# Memory flat in simulated time and in grid size (issue 6): peak resident
# set and wall time of
#   - the 1-hour endurance run, scenarios/endurance-1h.yaml (vdtest run),
#     and its regression check (vdtest check, the golden at 1 Hz);
#   - a sweep of 10^3 and of 10^4 short points (the ISO slalom cut to 1 s
#     of simulated time, CG height swept): the master process (which holds
#     the results table) and the largest worker, as `vdtest sweep` reports
#     them (ru_maxrss), and GNU time's figure for the whole process tree.
# Fails (exit 1) when any peak exceeds 50 MiB.
#   usage: sh tests/bench/memory.sh [VDTEST] [JOBS]   (make bench runs it)
# Needs GNU time (/usr/bin/time, package `time`, installed by .ci/deps).
set -eu

VDTEST="${1:-build/vdtest}"
JOBS="${2:-2}"
LIMIT_KIB=51200 # 50 MiB
SRC="$(cd "$(dirname "$0")/../.." && pwd)"
case "$VDTEST" in /*) ;; *) VDTEST="$PWD/$VDTEST" ;; esac
[ -x "$VDTEST" ] || { echo "memory.sh: no vdtest binary at $VDTEST" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "memory.sh: GNU time is not installed (sh .ci/deps installs time)" >&2; exit 2; }

cd "$SRC"
TMP="$(mktemp -d "${TMPDIR:-/tmp}/vdtest-memory-XXXXXX")"
trap 'rm -rf "$TMP"' EXIT INT TERM
fail=0

# measure NAME CMD...: run CMD under GNU time, keep its stderr in
# $TMP/NAME.err; sets WALL (s) and RSS (KiB, the whole process tree)
measure() {
    name="$1"
    shift
    /usr/bin/time -f '%e %M' -o "$TMP/$name.time" "$@" >"$TMP/$name.out" 2>"$TMP/$name.err" || {
        rc=$?
        echo "memory.sh: $name failed (exit $rc):" >&2
        cat "$TMP/$name.err" >&2
        exit 1
    }
    read -r WALL RSS <"$TMP/$name.time"
}

mib() {
    awk -v k="$1" 'BEGIN { printf "%.1f MiB", k / 1024 }'
}

judge() { # judge KIB WHAT
    if [ "$1" -ge "$LIMIT_KIB" ]; then
        echo "  FAIL: $2 $(mib "$1") >= 50 MiB"
        fail=1
    fi
}

echo "memory: peak RSS (GNU time %M / ru_maxrss) and wall time; bound 50 MiB each"

measure endurance "$VDTEST" run "$SRC/scenarios/endurance-1h.yaml" -o "$TMP/endurance"
laps="$(sed -n 's/.*"laps_completed": \([0-9.]*\).*/\1/p' "$TMP/endurance/summary.json")"
printf '  %-44s %10s  %7s s  (%s laps, verdict: %s)\n' "vdtest run endurance-1h (3600 s)" \
    "$(mib "$RSS")" "$WALL" "${laps:-?}" "$(sed -n 's/.*"verdict": "\([a-z]*\)".*/\1/p' "$TMP/endurance/summary.json")"
judge "$RSS" "endurance-1h"
measure endurance-check "$VDTEST" check -j 1 scenarios/endurance-1h.yaml
printf '  %-44s %10s  %7s s\n' "vdtest check endurance-1h (golden at 1 Hz)" "$(mib "$RSS")" "$WALL"
judge "$RSS" "endurance-1h check"

for n in 1000 10000; do
    cat >"$TMP/sweep-$n.yaml" <<EOF
# $n short points: the ISO slalom cut to 1 s (--set simulation.duration),
# CG height from 0.55 m to 0.75 m
name: memory-$n
scenario: $SRC/scenarios/iso-slalom-55.yaml
grid:
  vehicle.cg_height: {from: 0.55, to: 0.75, count: $n}
EOF
    measure "sweep-$n" "$VDTEST" sweep "$TMP/sweep-$n.yaml" -o "$TMP/sweep-$n" -j "$JOBS" \
        --set "simulation.duration=1 s"
    # "... (-j 2; peak RSS 3.5 MiB, workers 3.0 MiB) -> ..."
    line="$(tail -n 1 "$TMP/sweep-$n.err")"
    master="$(printf '%s\n' "$line" | sed -n 's/.*peak RSS \([0-9.]*\) MiB, workers \([0-9.]*\) MiB.*/\1/p')"
    worker="$(printf '%s\n' "$line" | sed -n 's/.*peak RSS \([0-9.]*\) MiB, workers \([0-9.]*\) MiB.*/\2/p')"
    rows="$(($(wc -l <"$TMP/sweep-$n/results.csv") - 1))"
    printf '  %-44s %10s  %7s s  (master %s MiB, largest worker %s MiB; %s rows)\n' \
        "vdtest sweep, $n points, -j $JOBS" "$(mib "$RSS")" "$WALL" "${master:-?}" "${worker:-?}" "$rows"
    judge "$RSS" "sweep of $n points"
    [ "$rows" -eq "$n" ] || { echo "  FAIL: $rows result rows for $n points"; fail=1; }
    eval "rss_$n=$RSS"
    rm -rf "$TMP/sweep-$n"
done
# shellcheck disable=SC2154 # set by the eval above
echo "  sweep growth 10^3 -> 10^4 points: $((rss_10000 - rss_1000)) KiB" \
    "($(awk -v a="$rss_1000" -v b="$rss_10000" 'BEGIN { printf "%.0f", (b - a) * 1024 / 9000 }') bytes per point)"
exit "$fail"
