#!/usr/bin/env bats
# Controller plug-ins end to end (docs/control.md, "Plug-ins"): the test
# plug-ins of tests/plugins/ (built by the Makefile into $(BUILD)/plugins,
# VDTEST_PLUGINS) loaded by a scenario's `controllers:` list, and the
# example plug-in (examples/controllers/yaw-limiter, built by its own
# Makefile) against its built-in twin.
#
# A plug-in that is refused at load (no symbol, another ABI, a broken
# parameter declaration, a file that does not load) is exit 2 at the line
# that names it, with no output directory; one that fails during the run
# (NaN, a crash, an overrun) is exit 3 with the controller's name and the
# simulated time, and leaves nothing that looks complete: no summary.json,
# no trace under its final name, no temporary file.
bats_require_minimum_version 1.5.0

setup() {
    : "${VDTEST:?set VDTEST to the vdtest binary (make cli does)}"
    SRC="$(cd "$BATS_TEST_DIRNAME/../.." && pwd)"
    PLUGINS="${VDTEST_PLUGINS:-$(dirname "$VDTEST")/plugins}"
    EXAMPLE="$SRC/examples/controllers/yaw-limiter"
    [ -f "$PLUGINS/libcrash.so" ] || skip "no test plug-ins in $PLUGINS (make plugins)"
    cd "$BATS_TEST_TMPDIR"
}

# scenario NAME CONTROLLER-ENTRY: NAME.yaml, the step steer of
# scenarios/step-steer-80.yaml (6 s, 1 ms steps) with one controller
scenario() {
    sed -e "s|^vehicle: \.\./|vehicle: $SRC/|" -e "s|^name: .*|name: $1|" \
        "$SRC/scenarios/step-steer-80.yaml" >"$1.yaml"
    printf 'controllers:\n  - %s\n' "$2" >>"$1.yaml"
}

# nothing_left DIR: no summary, no trace under either name, no temporaries
nothing_left() {
    [ ! -e "$1/summary.json" ]
    [ ! -e "$1/trace.csv.gz" ]
    [ ! -e "$1/trace.csv" ]
    [ -z "$(find . -name '*.tmp.*' -print)" ]
}

@test "a library without vd_controller_entry: exit 2 at its line, no output" {
    scenario nosym "{library: $PLUGINS/libnosym.so, period: 10 ms}"
    run --separate-stderr "$VDTEST" run nosym.yaml -o out
    [ "$status" -eq 2 ]
    line=$(grep -n 'libnosym' nosym.yaml | cut -d: -f1)
    [[ "$stderr" == *"nosym.yaml:$line:"*": $PLUGINS/libnosym.so: no symbol vd_controller_entry (is it a vdtest controller? see include/vdtest/controller.h)"* ]]
    [ ! -e out ]
}

@test "a library built for ABI 2: exit 2, refused before any of its code runs" {
    scenario abi2 "{library: $PLUGINS/libabi2.so, period: 10 ms}"
    run --separate-stderr "$VDTEST" run abi2.yaml -o out
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"abi2.yaml:"*": $PLUGINS/libabi2.so: built for ABI 2, this vdtest speaks 1"* ]]
    [ ! -e out ]
}

@test "a broken parameter declaration: exit 2 naming the parameter" {
    scenario badparam "{library: $PLUGINS/libbadparam.so, period: 10 ms}"
    run --separate-stderr "$VDTEST" run badparam.yaml -o out
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"badparam.yaml:"*": $PLUGINS/libbadparam.so: parameter 'gain': default 5 is outside its range 0 .. 2"* ]]
    [ ! -e out ]
}

@test "a library that does not exist: exit 2 with the loader's reason" {
    scenario missing "{library: $BATS_TEST_TMPDIR/libnothere.so, period: 10 ms}"
    run --separate-stderr "$VDTEST" run missing.yaml -o out
    [ "$status" -eq 2 ]
    [[ "$stderr" == *"missing.yaml:"*"libnothere.so"*"No such file"* ]]
    [ ! -e out ]
}

@test "a NaN request: exit 3 naming the controller, the time and the output; nothing left" {
    scenario nan "{library: $PLUGINS/libnan.so, period: 10 ms}"
    run --separate-stderr "$VDTEST" run nan.yaml -o out
    [ "$status" -eq 3 ]
    [[ "$stderr" == *"controller nan-out: t=0.3000 s: wheel_pressure[FR] = nan (allowed 0 .. 1.5e+07 Pa)"* ]]
    nothing_left out
}

@test "a crash (NULL write at t = 0.5 s): exit 3 naming it and the time; nothing left" {
    [ -z "${VDTEST_VALGRIND:-}" ] || skip "valgrind reports the deliberate invalid write"
    scenario crash "{library: $PLUGINS/libcrash.so, period: 10 ms}"
    run --separate-stderr "$VDTEST" run crash.yaml -o out
    [ "$status" -eq 3 ]
    [[ "$stderr" == *"controller crasher: t=0.5000 s: crashed (SIGSEGV)"* ]]
    nothing_left out
    # an earlier complete result in the same directory does not survive either
    scenario fine "{builtin: yaw-limiter, period: 10 ms}"
    run "$VDTEST" run fine.yaml -o out
    [ "$status" -le 1 ] # a verdict, pass or fail: a complete result
    [ -f out/summary.json ]
    run --separate-stderr "$VDTEST" run crash.yaml -o out
    [ "$status" -eq 3 ]
    nothing_left out
}

@test "a crash in fini, after the last step: exit 3 naming it; nothing left" {
    [ -z "${VDTEST_VALGRIND:-}" ] || skip "valgrind reports the deliberate invalid write"
    # the run completed, but its controller's end crashed: its results are
    # not committed (fini runs before the trace and summary are written)
    scenario finicrash "{library: $PLUGINS/libfaults.so, period: 10 ms, params: {fault: 11}}"
    run --separate-stderr "$VDTEST" run finicrash.yaml -o out
    [ "$status" -eq 3 ]
    [[ "$stderr" == *"controller faults: fini crashed (SIGSEGV)"* ]] || { echo "got: $stderr"; return 1; }
    nothing_left out
}

@test "a sweep whose plug-in crashes at most points: each such point an error, none lost, a fresh worker after each" {
    [ -z "${VDTEST_VALGRIND:-}" ] || skip "valgrind reports the deliberate invalid write"
    # the crasher faults from t = 0.5 s: 18 points of 0.6 s crash, the two
    # of 0.3 s do not. A worker whose plug-in crashed stops after that
    # point (its memory is not to be trusted) and the master starts another;
    # 18 replacements, more than the 16 the master allows for workers that
    # die, so a retirement must not count as a death
    scenario crash "{library: $PLUGINS/libcrash.so, period: 10 ms}"
    d="[0.3 s"
    for i in $(seq 18); do d="$d, 0.6 s"; done
    printf 'name: crashes\nscenario: crash.yaml\ngrid:\n  simulation.duration: %s, 0.3 s]\n' "$d" >sw.yaml
    run "$VDTEST" sweep sw.yaml -j 1 -o j1
    [ "$(grep -c ',error,controller crasher: t=0.5000 s: crashed (SIGSEGV)' j1/results.csv)" -eq 18 ]
    [ "$(grep -c ',fail,\|,pass,' j1/results.csv)" -eq 2 ]
    [[ "$output" == *"20 points: 0 pass, 2 fail, 18 error"* ]] || { echo "got: $output"; return 1; }
    run "$VDTEST" sweep sw.yaml -j 2 -o j2
    cmp j1/results.csv j2/results.csv
}

@test "a call over its budget (50 ms of CPU against 1 ms): exit 3 at the first call; nothing left" {
    scenario spin "{library: $PLUGINS/libspin.so, period: 10 ms, budget: 1 ms}"
    run --separate-stderr "$VDTEST" run spin.yaml -o out
    [ "$status" -eq 3 ]
    # the stop timer's signal may arrive only as the call returns on a
    # loaded machine: then the guard says that the call used more than the stop time
    [[ "$stderr" == *"controller spinner: t=0.0000 s: call stopped after 10000 us of CPU time, budget 1000 us"* ||
       "$stderr" == *"controller spinner: t=0.0000 s: call took more than 10000 us of CPU time (its stop), budget 1000 us"* ||
       "$stderr" =~ "controller spinner: t=0.0000 s: call took "[0-9]{4,}" us, budget 1000 us" ]]
    nothing_left out
}

@test "the example plug-in, built by its own Makefile, gives the built-in twin's trace byte for byte" {
    [ -f "$EXAMPLE/libyawlimit.so" ] || make -C "$EXAMPLE" libyawlimit.so
    cp "$EXAMPLE/sine-with-dwell-yawlimit.yaml" plugin.yaml
    sed -i -e "s|^vehicle: \.\./\.\./\.\./|vehicle: $SRC/|" \
        -e "s|library: \./libyawlimit.so|library: $EXAMPLE/libyawlimit.so|" plugin.yaml
    sed -e "s|{library: [^,]*,|{builtin: yaw-limiter,|" plugin.yaml >builtin.yaml
    grep -q 'builtin: yaw-limiter' builtin.yaml
    "$VDTEST" run plugin.yaml -o p --format csv
    "$VDTEST" run builtin.yaml -o b --format csv
    cmp p/trace.csv b/trace.csv
    # and the example's own scenario runs from its directory as a user runs
    # it (its library: ./libyawlimit.so resolves to a name without a slash,
    # which must still be the file, not a search of the library path); the
    # limiter passes FMVSS 126 at 6.5 A, where the car alone fails
    cd "$EXAMPLE"
    run --separate-stderr "$VDTEST" run sine-with-dwell-yawlimit.yaml -o "$BATS_TEST_TMPDIR/ex"
    [ "$status" -eq 0 ]
    [[ "$stderr" == "sine-with-dwell-yawlimit: pass "* ]] # the result line is on stderr
}

@test "make install: controller.h and the example under PREFIX; the installed example builds against it and runs" {
    P="$BATS_TEST_TMPDIR/prefix"
    make -s --no-print-directory -C "$SRC" INSTALL_BIN="$VDTEST" DESTDIR= PREFIX="$P" install
    cmp "$SRC/include/vdtest/controller.h" "$P/include/vdtest/controller.h"
    grep -qx 'f include/vdtest/controller.h' "$P/share/vdtest/installed.txt"
    EX="$P/share/vdtest/examples/controllers/yaw-limiter"
    for f in yawlimit.c Makefile README.md sine-with-dwell-yawlimit.yaml; do cmp "$SRC/examples/controllers/yaw-limiter/$f" "$EX/$f"; done
    # as a user: a copy of the installed example, built against PREFIX/include
    # (there is no source tree around it), run by the installed vdtest
    cp -r "$EX" mine
    sed -i "s|^vehicle: \.\./\.\./\.\./|vehicle: $P/share/vdtest/|" mine/sine-with-dwell-yawlimit.yaml
    run make -C mine PREFIX="$P"
    echo "$output"
    [ "$status" -eq 0 ]
    [[ "$output" == *"-I$P/include"* ]]
    cd mine
    run --separate-stderr "$P/bin/vdtest" run sine-with-dwell-yawlimit.yaml -o out
    [ "$status" -eq 0 ]
    [ -f out/summary.json ]
}
