#!/usr/bin/env python3
"""vdtest -- two binaries side by side (docs/performance.md, "Side by side").

    python3 tests/bench/pairs.py [-n PAIRS] [--new-args "OPTIONS"] OLD NEW SCENARIO
                                 [vdtest run options...]

--new-args: options for NEW's runs only (split at blanks), as `--dt 2.5ms`
to set a step against OLD's at its own: the speed at equal accuracy, which
`make accuracy` decides.

Runs OLD and NEW alternately on the same scenario PAIRS times (default 9),
each a whole process, and prints per binary the medians of the summary's
cpu_time_s (the simulation loop: model, driver, monitors, trace) and of the
whole process's user + system CPU time (os.wait4's rusage, microseconds:
set-up, YAML, start-up and exit too), then NEW's speed-up over OLD in
simulated seconds per CPU second. The machine drifts by a third over
minutes: only pairs run in one go, alternated, compare.
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile


def one(binary, args, out):
    """One whole process: (cpu_time_s, user+sys of the process, sim_time_s)."""
    p = subprocess.Popen([binary, "run", *args, "-o", out],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, ru = os.wait4(p.pid, 0)
    rc = os.waitstatus_to_exitcode(status)
    if rc not in (0, 1):
        sys.exit("pairs.py: %s run %s exited %d" % (binary, " ".join(args), rc))
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    return s["cpu_time_s"], ru.ru_utime + ru.ru_stime, s["sim_time_s"]


def main(argv):
    pairs, extra = 9, []
    while argv[:1] in (["-n"], ["--new-args"]):
        if argv[0] == "-n":
            pairs = int(argv[1])
        else:
            extra = argv[1].split()
        argv = argv[2:]
    if len(argv) < 3:
        sys.exit("usage: python3 tests/bench/pairs.py [-n PAIRS] [--new-args \"OPTIONS\"] OLD NEW "
                 "SCENARIO [run options...]")
    bins, args = {"old": argv[0], "new": argv[1]}, argv[2:]
    run_args = {"old": args, "new": args + extra}
    rows = {"old": [], "new": []}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(pairs):
            for who in ("old", "new"):
                rows[who].append(one(bins[who], run_args[who], os.path.join(tmp, who)))
    med = {}
    for who in ("old", "new"):
        r = rows[who]
        med[who] = (statistics.median(x[0] for x in r), statistics.median(x[1] for x in r))
        sim = r[0][2]
        print("%-3s %s%s: %d runs of %.2f s simulated; median cpu_time_s %.2f ms (%.0fx real "
              "time), median process user+sys %.2f ms" %
              (who, bins[who], " " + " ".join(extra) if who == "new" and extra else "", len(r),
               sim, med[who][0] * 1e3, sim / med[who][0], med[who][1] * 1e3))
    print("new over old, simulated seconds per CPU second: loop %.3fx, whole process %.3fx" %
          (med["old"][0] / med["new"][0], med["old"][1] / med["new"][1]))


if __name__ == "__main__":
    main(sys.argv[1:])
