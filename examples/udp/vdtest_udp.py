#!/usr/bin/env python3
"""A tiny simulator end for `vdtest run --udp / --udp-in` (docs/udp.md).

    vdtest_udp.py receive PORT [--host H] [--count N] [--idle S]
        print the VDM -> simulator stream as CSV (one line a packet) on stdout
    vdtest_udp.py drive PORT --to HOST:PORT [--steer RAD] [--throttle X]
                  [--brake X] [--mu X] [--z Z] [--groups LIST] [--reset-at N]
                  [--stop-after N] [--bad-every N] [--repeat-every N]
        for every VDM packet received on PORT, send one simulator -> VDM
        packet to HOST:PORT (the run's --udp-in): a driver that holds the
        steering wheel, pedals (and friction) it is given

Only the Python 3 standard library; the layouts are docs/udp.md's, little
endian, read with struct (no vdtest code).
"""
import argparse
import socket
import struct
import sys

OUT_FIELDS = (
    "odometer road_id s r yaw vx vy ax ay yaw_vel eng_torq engine_rps throttle "
    "brake_pedal stw_angle stw_torq gear X Y Z heading roll pitch speed "
    "omega_FL omega_FR omega_RL omega_RR Fz_FL Fz_FR Fz_RL Fz_RR "
    "p_brake_FL p_brake_FR p_brake_RL p_brake_RR"
).split()
OUT_HEADER = struct.Struct("<4sHHIId")  # magic, version, size, seq, watchdog echo, time
OUT = struct.Struct("<4sHHIId%dd" % len(OUT_FIELDS))
IN = struct.Struct("<4sHHIIII32d")  # magic, version, size, seq, flags, watchdog, reset, numbers
DRIVER, FORCE, ROAD, MU, BRAKE, VXMAX = 1, 2, 4, 8, 16, 32


def decode_out(data):
    """The packet's (seq, watchdog echo, time, {field: value}), or None."""
    if len(data) != OUT.size:
        return None
    v = OUT.unpack(data)
    if v[0] != b"VDMO" or v[1] != 1 or v[2] != OUT.size:
        return None
    return v[3], v[4], v[5], dict(zip(OUT_FIELDS, v[6:]))


def receive(a):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 << 20)
    s.bind((a.host, a.port))
    s.settimeout(a.idle)
    print("seq,time,watchdog," + ",".join(OUT_FIELDS), flush=True)
    if a.ready:
        open(a.ready, "w").close()
    n = bad = 0
    while a.count == 0 or n < a.count:
        try:
            data = s.recv(65536)
        except socket.timeout:
            break
        p = decode_out(data)
        if p is None:
            bad += 1
            continue
        seq, wd, t, f = p
        print("%d,%.17g,%d," % (seq, t, wd) + ",".join("%.17g" % f[k] for k in OUT_FIELDS))
        n += 1
    print("received %d packets, %d malformed" % (n, bad), file=sys.stderr)


GROUPS = {"driver": DRIVER, "force": FORCE, "road": ROAD, "mu": MU, "brake": BRAKE,
          "vxmax": VXMAX}


def input_packet(seq, a, bad):
    nums = [0.0] * 32
    nums[6] = a.steer  # steering-wheel angle [rad]
    nums[7] = 1.0  # gear: drive (the automatic chooses)
    nums[9] = a.throttle
    nums[10] = a.brake
    for w in range(4):  # z, dz/dX, dz/dY under each wheel
        nums[11 + 3 * w] = a.z
    nums[23:27] = [a.mu if a.mu is not None else 1.0] * 4
    flags = 0
    for g in a.groups.split(","):
        flags |= GROUPS[g]
    if a.mu is not None:
        flags |= MU
    reset = 1 if a.reset_at and seq >= a.reset_at else 0
    magic = b"XXXX" if bad else b"VDMI"
    return IN.pack(magic, 1, IN.size, seq, flags, seq + 1, reset, *nums)


def drive(a):
    host, port = a.to.rsplit(":", 1)
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind((a.host, a.port))
    s.settimeout(a.idle)
    if a.ready:
        open(a.ready, "w").close()
    seq = 0
    while a.stop_after == 0 or seq < a.stop_after:
        try:
            data = s.recv(65536)
        except socket.timeout:
            break
        if decode_out(data) is None:
            continue
        if a.bad_every and seq % a.bad_every == a.bad_every - 1:
            s.sendto(input_packet(seq, a, True), (host, int(port)))  # counted, dropped
        s.sendto(input_packet(seq, a, False), (host, int(port)))
        if a.repeat_every and seq % a.repeat_every == a.repeat_every - 1:
            s.sendto(input_packet(seq, a, False), (host, int(port)))  # same watchdog: stale
        seq += 1
        if a.tick:
            with open(a.tick, "w") as t:
                t.write("%d\n" % seq)
    print("sent %d packets" % seq, file=sys.stderr)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    for name in ("receive", "drive"):
        p = sub.add_parser(name)
        p.add_argument("port", type=int)
        p.add_argument("--host", default="127.0.0.1")
        p.add_argument("--idle", type=float, default=5.0, help="stop after S without packets")
        p.add_argument("--ready", help="create this file once listening")
    r = sub.choices["receive"]
    r.add_argument("--count", type=int, default=0, help="stop after N packets")
    d = sub.choices["drive"]
    d.add_argument("--to", required=True, help="HOST:PORT of the run's --udp-in")
    d.add_argument("--steer", type=float, default=0.0)
    d.add_argument("--throttle", type=float, default=0.0)
    d.add_argument("--brake", type=float, default=0.0)
    d.add_argument("--mu", type=float, default=None)
    d.add_argument("--z", type=float, default=0.0, help="surface height under every wheel "
                   "(level; the road group)")
    d.add_argument("--groups", default="driver", help="what the packets override: "
                   + ",".join(GROUPS) + " (comma-separated; default driver)")
    d.add_argument("--reset-at", type=int, default=0, help="raise reset from packet N on")
    d.add_argument("--stop-after", type=int, default=0, help="fall silent after N packets")
    d.add_argument("--tick", help="write the number of packets sent into this file")
    d.add_argument("--repeat-every", type=int, default=0,
                   help="send every Nth packet twice (the copy is stale: same watchdog)")
    d.add_argument("--bad-every", type=int, default=0, help="also send a bad magic every N")
    a = ap.parse_args()
    receive(a) if a.cmd == "receive" else drive(a)


if __name__ == "__main__":
    main()
