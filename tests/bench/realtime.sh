#!/bin/sh
# The real-time validation run of issue 14 (docs/udp.md, "Timing on this
# machine"): 60 s of the endurance lap (the VEDYNA driver on the course) at
# --realtime with the 60 Hz stream to the example receiver on loopback.
#
#   sh tests/bench/realtime.sh [VDTEST]      (make bench-realtime)
#
# Prints the figures and checks them against the issue's acceptance: wall
# time 60 s +- 20 ms, jitter p99 <= 1 ms, 3,600 +- 1 packets whose contents
# equal the trace, the trace byte-identical to the batch run's. A timing
# figure outside its bound is reported (exit 1), not hidden: on a loaded
# machine it says the machine could not give the run its deadlines.
set -eu
VDTEST=${1:-build/vdtest}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
PORT=$((30000 + $$ % 20000))
SC="$SRC/scenarios/endurance-1h.yaml"
SET="--set simulation.duration=60s --format csv --rate 500"

# shellcheck disable=SC2086
"$VDTEST" run "$SC" $SET -o "$DIR/batch" 2>/dev/null || true
python3 "$SRC/examples/udp/vdtest_udp.py" receive "$PORT" --idle 3 --ready "$DIR/ready" \
    >"$DIR/packets.csv" 2>"$DIR/recv.err" &
RECV=$!
while [ ! -e "$DIR/ready" ]; do sleep 0.05; done
# shellcheck disable=SC2086
"$VDTEST" run "$SC" $SET -o "$DIR/rt" --realtime --udp "127.0.0.1:$PORT" 2>/dev/null || true
wait "$RECV"

fail=0
if cmp -s "$DIR/batch/trace.csv" "$DIR/rt/trace.csv"; then
    echo "trace: byte-identical to the batch run's"
else
    echo "FAIL trace differs from the batch run's"
    fail=1
fi
python3 "$SRC/tests/tools/udp-compare.py" "$DIR/packets.csv" "$DIR/rt/trace.csv" 60 0.002 || fail=1
python3 - "$DIR/rt/summary.json" "$DIR/packets.csv" <<'PY' || fail=1
import json, sys
j = json.load(open(sys.argv[1]))
r, u = j["realtime"], j["udp_out"]
n = sum(1 for _ in open(sys.argv[2])) - 1
print("wall %.4f s for %.1f s simulated; jitter median %.1f us, p99 %.1f us, worst %.1f us; "
      "overruns %d of %d steps; packets sent %d, received %d"
      % (r["wall_time_s"], j["sim_time_s"], 1e6 * r["jitter_median_s"], 1e6 * r["jitter_p99_s"],
         1e6 * r["jitter_worst_s"], r["overruns"], r["steps_paced"], u["packets_sent"], n))
ok = True
for what, good in (("wall time 60 s +- 20 ms", abs(r["wall_time_s"] - 60) <= 0.02),
                   ("jitter p99 <= 1 ms", r["jitter_p99_s"] <= 1e-3),
                   ("packets 3,600 +- 1", abs(n - 3600) <= 1)):
    print(("ok   " if good else "FAIL ") + what)
    ok = ok and good
sys.exit(0 if ok else 1)
PY
exit $fail
