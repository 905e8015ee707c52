#!/usr/bin/env bats
# tests/bench/accuracy.py (make accuracy, docs/performance.md "Accuracy per
# step"): its tolerance arithmetic must be vdtest check's. Two rows with
# tolerance files of their own kinds: step-steer-80 (golden/step-steer-80/
# tolerances.yaml: the 0.1 % defaults, an Fx_* entry) and mf/braking-in-turn
# (golden/mf/braking-in-turn/tolerances.yaml: 0.5 %, per-KPI atol entries),
# each run at 1 ms against a reference at 1 ms. Real vdtest processes.
bats_require_minimum_version 1.5.0

setup() {
    : "${VDTEST:?set VDTEST to the vdtest binary (make cli does)}"
    ROOT="$(cd "$BATS_TEST_DIRNAME/../.." && pwd)"
    cd "$ROOT"
    export TMPDIR="$BATS_TEST_TMPDIR"
    W="$BATS_TEST_TMPDIR/acc"
    ROWS='step-steer-80,mf/braking-in-turn'
    unset GITHUB_STEP_SUMMARY
}

acc() {
    python3 tests/bench/accuracy.py --vdtest "$VDTEST" --only "$ROWS" --steps 1 --ref 1 \
        --ref-check '' --no-diag --jobs 2 --work "$W" "$@"
}

@test "accuracy: a step run identical to its reference has zero error, no flag, no signal outside" {
    run acc
    [ "$status" -eq 0 ]
    # the same binary, step and inputs give the same bytes (the project's
    # determinism), so every error is exactly 0: no tolerance to justify
    run python3 - "$W/accuracy.json" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
assert [r["id"] for r in d["rows"]] == ["step-steer-80", "mf/braking-in-turn"], d["rows"]
assert not d["tolerance_mismatches"] and not d["errors"]
for row in d["rows"]:
    (run,) = row["runs"]
    assert run["status"] == "ok" and run["kpis"], row["id"]
    for name, k in run["kpis"].items():
        assert k["err"] == 0 and k["ratio"] == 0 and not k["flag"], (row["id"], name, k)
    assert run["trace"]["outside"] == 0 and run["trace"]["signals"] > 30, run["trace"]
    assert not run["verdict_changed"] and not run["cones_changed"]
print("ok")
EOF
    [ "$status" -eq 0 ]
    [ "$output" = ok ]
    # --reuse keeps every run (same command) and gives the same numbers
    cp "$W/accuracy.json" "$W/first.json"
    run acc --reuse
    [ "$status" -eq 0 ]
    run python3 - "$W/first.json" "$W/accuracy.json" <<'EOF'
import json, sys
a, b = (json.load(open(p))["rows"] for p in sys.argv[1:])
assert all(r["reused"] for row in b for r in row["runs"]), b
assert [x["runs"][0]["kpis"] for x in a] == [x["runs"][0]["kpis"] for x in b]
EOF
    [ "$status" -eq 0 ]
    # the markdown table says so: no bold ratio, no n/a
    grep -q '^| step-steer-80 | 0.00 / 0 |' "$W/accuracy.md"
    ! grep '^|' "$W/accuracy.md" | grep -q '\*\*'
}

@test "accuracy: a perturbed run is flagged exactly where vdtest check against the same reference fails" {
    # 1 % more mass: some KPIs of each row leave their tolerance, most stay
    # (checked below: a flag set that is neither empty nor everything)
    run acc --args "--set vehicle.mass=1616kg"
    [ "$status" -eq 0 ]
    for row in step-steer-80 mf/braking-in-turn; do
        tol="golden/$row/tolerances.yaml"
        [ -f "$tol" ]
        # the reference runs are laid out as a golden directory (DIR/NAME)
        run "$VDTEST" check --golden "$W/runs/ref/$(dirname "$row")" --tol "$tol" \
            --set vehicle.mass=1616kg --json "$W/check.json" "scenarios/$row.yaml"
        [ "$status" -eq 1 ]
        run python3 - "$W/accuracy.json" "$W/check.json" "$row" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
c = json.loads(open(sys.argv[2]).readline())
(row,) = [r for r in d["rows"] if r["id"] == sys.argv[3]]
(run,) = row["runs"]
flagged = {n for n, k in run["kpis"].items() if k["flag"]}
failed = {k["name"] for k in c["kpis"] if not k["pass"]}
assert flagged == failed, (flagged, failed)
assert 0 < len(flagged) < len(run["kpis"]), flagged
# the same allowed difference, to the last bit but rounding
for k in c["kpis"]:
    mine = run["kpis"][k["name"]]["allowed"]
    assert abs(mine - k["allowed"]) <= 1e-12 * abs(k["allowed"]), (k, mine)
outside = {s["name"] for s in c["signals"] if not s["pass"]}
assert set(run["trace"]["outside_names"]) == outside and outside, (run["trace"], outside)
print(len(flagged), "of", len(run["kpis"]), "KPIs,", len(outside), "signals")
EOF
        echo "# $row: $output" >&3
        [ "$status" -eq 0 ]
    done
}

@test "accuracy: a refused step is n/a with the binary's reason, not a hidden row" {
    # braking-100-0-valve-abs's ABS runs every 1 ms: 2 ms is refused by
    # vdtest run (a short stop: cheap under valgrind too)
    ROWS=braking-100-0-valve-abs
    run acc --steps 2
    [ "$status" -eq 0 ]
    run python3 - "$W/accuracy.json" <<'EOF'
import json, sys
(row,) = json.load(open(sys.argv[1]))["rows"]
(run,) = row["runs"]
assert run["status"] == "n/a" and run["exit"] == 2, run
print(run["reason"])
EOF
    [ "$status" -eq 0 ]
    [[ "$output" == *"period 1 ms of controller abs is not a multiple of it"* ]]
    grep -q '^| braking-100-0-valve-abs | n/a |' "$W/accuracy.md"
}

@test "accuracy: --out writes only between the markers, and refuses a file without them" {
    printf 'head\n<!-- accuracy:begin -->\nold\n<!-- accuracy:end -->\ntail\n' >"$W.md"
    ROWS=step-steer-80
    run acc --out "$W.md"
    [ "$status" -eq 0 ]
    [ "$(head -2 "$W.md")" = "$(printf 'head\n<!-- accuracy:begin -->')" ]
    [ "$(tail -2 "$W.md")" = "$(printf '<!-- accuracy:end -->\ntail')" ]
    ! grep -q '^old$' "$W.md"
    grep -q '^| step-steer-80 |' "$W.md"
    txt="$W.txt"
    echo plain >"$txt"
    W="$BATS_TEST_TMPDIR/acc2"
    run acc --out "$txt"
    [ "$status" -eq 2 ]
    [[ "$output" == *"no <!-- accuracy:begin -->"* ]]
    [ ! -e "$W" ]
    [ "$(cat "$txt")" = plain ]
}
