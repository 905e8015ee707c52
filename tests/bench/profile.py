#!/usr/bin/env python3
"""Where a step's cost goes: callgrind's instruction counts by module.

usage: profile.py [--set KEY=VALUE]... [--dt STEP] VDTEST SCENARIO [SCENARIO...]

--set and --dt are passed through to every `vdtest run` as they are (a
relative vehicle path is taken from the cwd, as vdtest takes it), so the
default model of issue 15 is profiled with
`--set vehicle=$PWD/vehicles/sedan-1600-esc.yaml`.

Runs `VDTEST run SCENARIO` under `valgrind --tool=callgrind` (the real
binary, optimised and link-time inlined as benchmarked) and attributes every
instruction to the source line it came from -- callgrind keeps the line of
inlined code (its fi=/fe= records), so the tire model inlined into the step
is still counted as the tire model. Lines of src/vehicle/model.c are split by
the function they lie in and, inside vd_model_step, by its "---- stage ----"
comments; the table below maps those and the other source files to modules.
Instructions are a machine-independent measure (this machine's speed drifts
by a third); the ns figures of `vdtest bench` say what they cost in time.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

SRC = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))

# model.c stage (step section title or function name) -> module
MODEL_MAP = [
    (r"^steering", "steering"),
    (r"^kinematics|^axle_of|^track_of|^side_of", "kinematics + contact geometry"),
    # inlined everywhere: callgrind counts them at their own lines
    (r"^rotation|^mulv|^cross|^dot", "3-vector algebra (inlined in every stage)"),
    (r"^brakes", "brakes + ABS"),
    (r"^powertrain", "powertrain"),
    (r"^tires", "tires (slip, deflection, wheel spin)"),
    (r"^generalised|^strut_force", "suspension + generalised forces (MBS)"),
    (r"^mass matrix|^chol6|^mass_factor", "mass matrix + solve (MBS)"),
    (r"^integrate", "integration (MBS)"),
    (r"^outputs|^diverged", "outputs + guards"),
    (r"^vd_model_step", "kinematics + contact geometry"),  # the step's prologue
]
# source file (relative to SRC, or a library) -> module; the model's stages
# are files of their own (src/vehicle/internal.h lists them)
FILE_MAP = [
    (r"src/vehicle/tire_tmeasy\.c$|src/vehicle/tire\.c$", "tires (TMeasy characteristic)"),
    (r"src/vehicle/tire_mf\.c$|src/vehicle/tir\.c$", "tires (Magic Formula characteristic)"),
    (r"src/vehicle/wheels\.c$", "tires (slip, deflection, wheel spin)"),
    (r"src/vehicle/steering\.c$", "steering"),
    (r"src/vehicle/contact\.c$", "kinematics + contact geometry"),
    (r"src/vehicle/kinematics\.c$", "suspension K&C (toe, camber, roll-centre path)"),
    (r"src/vehicle/equilibrium\.c$", "start equilibrium (set-up)"),
    (r"src/vehicle/internal\.h$", "3-vector algebra (inlined in every stage)"),
    (r"src/vehicle/brakes\.c$", "brakes + ABS"),
    (r"src/control/esc\.c$", "controller: esc"),
    (r"src/control/", "controllers: runtime (chain, sensors) and other built-ins"),
    (r"src/vehicle/powertrain\.c$", "powertrain"),
    (r"src/vehicle/params\.c$", "tables (vd_curve_eval: engine map, K&C curves)"),
    (r"src/vehicle/suspension\.c$|src/vehicle/aero\.c$", "suspension + generalised forces (MBS)"),
    (r"src/vehicle/bodies\.c$", "bodies: forces, mass matrix, solve, integration (MBS)"),
    (r"src/vehicle/guard\.c$", "outputs + guards"),
    (r"src/driver/", "driver (VEDYNA)"),
    (r"src/road/", "road queries"),
    (r"include/vdtest/vmath\.h$", "trig (vmath)"),
    (r"src/io/|libz\.so", "output (trace format + deflate)"),
    (r"src/maneuver/|src/sim/", "maneuver, monitors, KPIs"),
    (r"src/config/|src/yaml/|libyaml", "set-up (YAML, schema)"),
    (r"libm\.so|/math/|sysdeps/ieee754", "libm"),
    (r"ld-linux|/elf/|dl-", "dynamic loader"),
]
# the four headings
ROLLUP = [
    ("tires", r"^tires"),
    ("MBS solve", r"\(MBS\)"),
    ("driver", r"^driver"),
    ("output", r"^output"),
    ("rest of the model", r"^steering|^kinematics|^suspension K&C|^tables|^brakes|^powertrain|^road|^trig|^outputs \+ guards|^libm"),
    ("monitors + set-up + other", r"."),
]


def model_stages(path):
    """[(first_line, name)] of model.c: its functions, and vd_model_step's
    stages (a '/* ---- name ----' comment starts one)."""
    marks = []
    in_step = False
    with open(path) as f:
        for no, line in enumerate(f, 1):
            m = re.match(r"^(?:static\s+)?(?:inline\s+)?[a-z_][\w\s\*]*?\b(\w+)\(", line)
            if m and not line.startswith(" "):
                marks.append((no, m.group(1)))
                in_step = m.group(1) == "vd_model_step"
                continue
            m = re.match(r"^\s*/\* ---- (.+?) -+", line)
            if m and in_step:
                marks.append((no, m.group(1)))
    return marks


def classify(path, line, stages):
    if path.endswith("src/vehicle/model.c"):
        name = "vd_model_step"
        for first, n in stages:
            if first > line:
                break
            name = n
        for rx, mod in MODEL_MAP:
            if re.search(rx, name):
                return mod
        return "model (other)"
    for rx, mod in FILE_MAP:
        if re.search(rx, path):
            return mod
    if "libc" in path or path.startswith("./") or "glibc" in path:
        return "libc"
    return "other"


def parse_callgrind(fname):
    """self cost (Ir) by (file, line); calls' inclusive lines are skipped"""
    # callgrind compresses names per namespace: files, functions, objects
    names = {"fl": {}, "fn": {}, "ob": {}}
    space = {"fl": "fl", "fi": "fl", "fe": "fl", "cfi": "fl", "cfl": "fl",
             "fn": "fn", "cfn": "fn", "ob": "ob", "cob": "ob"}
    cost = {}
    cur_file = cur_fl = cur_ob = "???"
    last_line = 0
    skip_next = False

    def name_of(kind, spec):
        tab = names[space[kind]]
        m = re.match(r"\((\d+)\)(?:\s+(.*))?$", spec)
        if not m:
            return spec
        if m.group(2) is not None:
            tab[m.group(1)] = m.group(2)
        return tab.get(m.group(1), "???")

    with open(fname) as f:
        for raw in f:
            line = raw.rstrip("\n")
            if not line or line[0] == "#":
                continue
            c = line[0]
            if c.isdigit() or c in "+-*":
                parts = line.split()
                p = parts[0]
                if p == "*":
                    ln = last_line
                elif p[0] in "+-":
                    ln = last_line + int(p)
                else:
                    ln = int(p)
                last_line = ln
                if skip_next:
                    skip_next = False
                    continue
                ir = int(parts[1]) if len(parts) > 1 else 0
                # no line info (a library without debug symbols): its object
                key = (cur_file if cur_file != "???" else cur_ob, ln)
                cost[key] = cost.get(key, 0) + ir
                continue
            k, _, v = line.partition("=")
            if k == "fl":
                cur_fl = cur_file = name_of(k, v)
            elif k in ("fi", "fe"):
                cur_file = name_of(k, v)
            elif k == "ob":
                cur_ob = name_of(k, v)
            elif k == "fn":
                cur_file = cur_fl
                name_of(k, v)
            elif k in space:
                name_of(k, v)
            elif k == "calls":
                skip_next = True
    return cost


def profile(vdtest, scenario, stages, extra):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "cg.out")
        run_dir = os.path.join(tmp, "run")
        cmd = ["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out,
               vdtest, "run", scenario, "-o", run_dir] + extra
        p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if not os.path.exists(out):
            sys.exit("profile.py: callgrind failed:\n" + p.stderr)
        with open(os.path.join(run_dir, "summary.json")) as f:
            steps = json.load(f)["steps"]
        cost = parse_callgrind(out)
    mods = {}
    for (path, line), ir in cost.items():
        mod = classify(path, line, stages)
        mods[mod] = mods.get(mod, 0) + ir
    return steps, mods


def parse_args(argv):
    """(pass-through run options, vdtest, scenarios); --set/--dt anywhere
    before the scenarios, as `--set K=V` or `--set=K=V`"""
    extra, rest = [], []
    i = 0
    while i < len(argv):
        a = argv[i]
        opt = a.split("=", 1)[0]
        if opt in ("--set", "--dt"):
            if "=" in a:
                extra += [opt, a.split("=", 1)[1]]
            elif i + 1 < len(argv):
                i += 1
                extra += [opt, argv[i]]
            else:
                sys.exit("profile.py: %s needs a value\n%s" % (a, __doc__))
        elif a.startswith("-"):
            sys.exit("profile.py: unknown option %s\n%s" % (a, __doc__))
        else:
            rest.append(a)
        i += 1
    if len(rest) < 2:
        sys.exit(__doc__)
    return extra, rest[0], rest[1:]


def main():
    extra, vdtest, scenarios = parse_args(sys.argv[1:])
    stages = model_stages(os.path.join(SRC, "src", "vehicle", "model.c"))
    for scenario in scenarios:
        steps, mods = profile(vdtest, scenario, stages, extra)
        total = sum(mods.values())
        print("\n%s%s: %d steps, %.0f instructions per step (whole process, callgrind Ir)"
              % (os.path.basename(scenario), "".join(" " + e for e in extra), steps, total / steps))
        print("  %-44s %12s %8s" % ("module", "instr/step", "share"))
        for mod, ir in sorted(mods.items(), key=lambda x: -x[1]):
            print("  %-44s %12.0f %7.1f%%" % (mod, ir / steps, 100.0 * ir / total))
        roll = {}
        for mod, ir in mods.items():
            for name, rx in ROLLUP:
                if re.search(rx, mod):
                    roll[name] = roll.get(name, 0) + ir
                    break
        print("  by heading: " + ", ".join(
            "%s %.0f%%" % (name, 100.0 * roll.get(name, 0) / total) for name, _ in ROLLUP))


if __name__ == "__main__":
    main()
