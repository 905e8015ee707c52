#!/bin/sh
# vdtest — seed corpus for tests/fuzz/fuzz_config.c from the real files:
# one byte for the loader (0 vehicle, 1 scenario, 2 sweep, 3 tolerances)
# followed by the file's text.   tests/fuzz/seeds.sh OUTDIR
set -eu
out=$1
mkdir -p "$out"
k=0
seed() { # MODE FILE
    k=$((k + 1))
    { printf "\\$(printf '%03o' "$1")"; cat "$2"; } > "$out/seed-$k"
}
for f in vehicles/*.yaml; do seed 0 "$f"; done
for f in scenarios/*.yaml; do seed 1 "$f"; done
for f in scenarios/sweeps/*.yaml; do seed 2 "$f"; done
for f in golden/tolerances.yaml golden/*/tolerances.yaml; do [ -f "$f" ] && seed 3 "$f"; done
echo "tests/fuzz/seeds.sh: $k seeds in $out"
