#!/usr/bin/env python3
"""Compare the VDM -> simulator stream a receiver printed with the trace.

    udp-compare.py PACKETS.csv TRACE.csv RATE_HZ DT_S [EXPECTED_COUNT]

PACKETS.csv is examples/udp/vdtest_udp.py receive's output, TRACE.csv the
run's trace at one row a step (--format csv --rate 1/dt). Checks: sequence
numbers 0, 1, 2, ... without a gap; packet j's time is the first step at or
after j / RATE; every field the trace also has equals it within the trace's
rounding (half a unit of the last digit it prints); the odometer never
decreases. Prints the figures; exit 1 at the first mismatch.
"""
import csv
import math
import sys


def main():
    pk = list(csv.DictReader(open(sys.argv[1])))
    rate, dt = float(sys.argv[3]), float(sys.argv[4])
    tr = {}
    for r in csv.DictReader(open(sys.argv[2])):
        if r["timer"][:1].isdigit():
            tr[round(float(r["timer"]) / dt)] = r
    if len(sys.argv) > 5 and len(pk) != int(sys.argv[5]):
        sys.exit("packets: %d, expected %s" % (len(pk), sys.argv[5]))
    names = {"heading": "yaw"}  # the packet's yaw is relative to the road
    checked = worst = 0
    for j, p in enumerate(pk):
        if int(p["seq"]) != j:
            sys.exit("packet %d has sequence number %s" % (j, p["seq"]))
        k = math.ceil(j / (rate * dt) - 1e-9)
        if abs(float(p["time"]) - k * dt) > 1e-9:
            sys.exit("packet %d at t=%s, expected step %d" % (j, p["time"], k))
        row = tr[k]
        for f, v in p.items():
            col = names.get(f, f)
            if col in ("seq", "time", "watchdog", "yaw") or col not in row:
                continue
            text = row[col]
            dec = len(text.split(".")[1]) if "." in text else 0
            tol = 0.5 * 10**-dec * (1 + 1e-9) + 1e-12
            err = abs(float(v) - float(text))
            if err > tol:
                sys.exit("packet %d (t=%s): %s = %s, trace %s" % (j, p["time"], f, v, text))
            worst = max(worst, err / tol)
            checked += 1
    odo = [float(p["odometer"]) for p in pk]
    if any(b < a for a, b in zip(odo, odo[1:])):
        sys.exit("the odometer decreases")
    print("packets %d, values compared %d, largest difference %.3f of the trace's rounding,"
          " odometer %.3f m" % (len(pk), checked, worst, odo[-1] if odo else 0))


if __name__ == "__main__":
    main()
