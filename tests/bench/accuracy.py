#!/usr/bin/env python3
"""Accuracy per step: every shipped scenario's KPIs and traces against a
reference run at a fine step (issue 15; docs/performance.md "Accuracy per
step").

usage: accuracy.py [--vdtest BIN] [--args "..."]
                   [--ref-args "..."] [--steps 5,2.5,2,1,0.5,0.25] [--ref 0.05]
                   [--ref-check 0.025] [--jobs 2] [--only PATTERNS]
                   [--skip PATTERNS] [--out FILE.md] [--work DIR] [--no-diag]
                   [--ref-vdtest BIN] [--reuse]

For every scenario of scenarios/*.yaml (row NAME, golden golden/NAME) and
scenarios/mf/*.yaml (row mf/NAME, golden golden/mf/NAME), and for the
default model (rows esc/iso-slalom-55 and esc/iso3888-1-dlc-80: those
scenarios with the K&C sedan whose controllers are on,
vehicles/sedan-1600-esc.yaml), it runs `vdtest run SCEN -o DIR --dt X
--rate R` at the reference step and at each of --steps (ms), R the
golden's trace rate (as `vdtest check` runs it). Then, per run:

- each KPI of summary.json against the reference's: the error, the
  tolerance `vdtest check` would allow (golden/NAME/tolerances.yaml, else
  golden/tolerances.yaml, else the built-in defaults; the first file found
  replaces the others, as src/cli/check.c loads it; in it the KPI's own
  entry, exact name first, else the first matching pattern, else
  kpis.defaults: allowed = max(atol, rtol * |reference|), as
  src/golden/tol.c and compare.c apply it), the error as a multiple of
  it, flagged where > 1; a verdict, reason or cone list other than the
  reference's is flagged too;
- the trace: `vdtest compare RUN REF --tol FILE --signals GOLDEN_SIGNALS
  --json -`, the project's own tube test, with the run's reference in the
  golden's place: the signals outside the tube, the worst excess beyond it
  (in tube half-heights) and the first time a signal leaves it; and the
  KPI tolerances that compare applied, which must equal this script's own
  (a disagreement is an error, exit 1);
- cpu_time_s and steps of the summary;
- with diagnostics (default; --no-diag leaves them out), a second run at
  the same step with the controllers' and powertrain's signals at 1 kHz:
  the first intervention of ABS, ESC and TCS (ctl_active bits), how many
  times each one starts, the gear shifts.

A step the binary refuses (a controller period not a multiple of it, a
trace rate not a whole number of steps) is recorded "n/a" with the
binary's reason. The reference runs use --ref-vdtest and --ref-args
(default: --vdtest and none; --args goes to the step runs only, so that a
scheme switch is measured against the fine reference of the shipped
scheme). --reuse keeps the runs of an earlier study in DIR made by the
same command. For the default-model rows the reference itself is run
again at --ref-check (ms) and compared with it: is the reference
converged?

Writes DIR/accuracy.json (every number), DIR/accuracy.csv (one line per
row, step and KPI) and DIR/accuracy.md (DIR: --work, default
build/accuracy); with --out FILE the tables go into FILE between the
lines "<!-- accuracy:begin -->" and "<!-- accuracy:end -->" (the whole
file is written when it has no such markers). Exit 0 when everything
ran and agreed, 1 when a tolerance disagreed with vdtest compare or a
run failed in an unexpected way (exit 3, a crash), 2 usage.
"""
import argparse
import concurrent.futures
import csv
import datetime
import fnmatch
import glob
import gzip
import json
import math
import os
import shlex
import shutil
import subprocess
import sys

import yaml

SRC = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
DEFAULT_VEHICLE = "vehicles/sedan-1600-esc.yaml"
DEFAULT_MODEL_SCENARIOS = ["iso-slalom-55", "iso3888-1-dlc-80"]
# the built-in KPI tolerances (include/vdtest/golden.h VD_TOL_DEFAULT_KPI_*)
KPI_ATOL, KPI_RTOL = 2e-3, 1e-3
BEGIN, END = "<!-- accuracy:begin -->", "<!-- accuracy:end -->"
DIAG_SIGNALS = ["ctl_active", "gear", "engine_rps", "torq_red",
                "mode_FL", "mode_FR", "mode_RL", "mode_RR"]
DIAG_RATE = 1000  # Hz: the controllers decide every 1 ms (ABS) or 10 ms (ESC, TCS)
WHEELS = ["FL", "FR", "RL", "RR"]
CTL_BITS = [(1, "ABS"), (2, "ESC"), (4, "TCS"), (8, "user")]


# ---- tolerances (src/golden/tol.c) ---------------------------------------
def tol_file(golden):
    """The file `vdtest check` loads for this golden dir, or None."""
    for path in (os.path.join(golden, "tolerances.yaml"),
                 os.path.join(os.path.dirname(golden), "tolerances.yaml")):
        if os.path.exists(path):
            return path
    return None


def tol_number(v, rel):
    """A tolerance value: a number, or for rtol "0.1 %" / "0.1%"."""
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return float(v)
    s = str(v).strip()
    if rel and s.endswith("%"):
        return float(s[:-1].strip()) / 100.0
    return float(s)


def load_kpi_tol(path):
    """(defaults (atol, rtol), [(name, {atol?, rtol?}), ...] in file order)."""
    atol, rtol, entries = KPI_ATOL, KPI_RTOL, []
    if path is None:
        return (atol, rtol), entries
    with open(path, encoding="utf-8") as f:
        doc = yaml.safe_load(f) or {}
    for name, val in (doc.get("kpis") or {}).items():
        val = val or {}
        got = {k: tol_number(val[k], k == "rtol") for k in ("atol", "rtol") if k in val}
        if name == "defaults":
            atol, rtol = got.get("atol", atol), got.get("rtol", rtol)
        else:
            entries.append((str(name), got))
    return (atol, rtol), entries


def kpi_tol(tol, name):
    """(atol, rtol) for a KPI: its exact entry, else the first matching
    pattern, over the defaults (vd_tol_kpi)."""
    (atol, rtol), entries = tol
    hit = next((e for n, e in entries if n == name), None)
    if hit is None:
        hit = next((e for n, e in entries
                    if any(c in n for c in "*?[") and fnmatch.fnmatchcase(name, n)), None)
    if hit:
        atol, rtol = hit.get("atol", atol), hit.get("rtol", rtol)
    return atol, rtol


def is_num(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def kpi_error(tol, name, ref, val):
    """One KPI against the reference as compare_summaries judges it."""
    atol, rtol = kpi_tol(tol, name)
    allowed = max(atol, rtol * abs(ref)) if is_num(ref) else 0.0
    if not is_num(ref) or not is_num(val):
        same = not is_num(ref) and not is_num(val)
        return {"ref": ref, "value": val, "err": 0.0 if same else None, "allowed": allowed,
                "ratio": 0.0 if same else math.inf, "flag": not same}
    err = val - ref
    ratio = abs(err) / allowed if allowed > 0 else (0.0 if err == 0 else math.inf)
    return {"ref": ref, "value": val, "err": err, "allowed": allowed, "ratio": ratio,
            "flag": abs(err) > allowed}


# ---- the rows ------------------------------------------------------------
def golden_signals(golden):
    path = os.path.join(golden, "trace.csv.gz")
    with gzip.open(path, "rt", encoding="utf-8") as f:
        return [s for s in f.readline().strip().split(",") if s != "timer"]


def golden_rate(golden):
    with open(os.path.join(golden, "summary.json"), encoding="utf-8") as f:
        return json.load(f).get("output_rate_hz") or 100


def make_rows():
    rows = []
    for sub, prefix in (("", ""), ("mf", "mf/")):
        for scen in sorted(glob.glob(os.path.join(SRC, "scenarios", sub, "*.yaml"))):
            name = os.path.basename(scen)[:-5]
            rows.append({"id": prefix + name, "scenario": scen,
                         "golden": os.path.join(SRC, "golden", sub, name), "set": [],
                         "default_model": False})
    for name in DEFAULT_MODEL_SCENARIOS:
        rows.append({"id": "esc/" + name,
                     "scenario": os.path.join(SRC, "scenarios", name + ".yaml"),
                     "golden": os.path.join(SRC, "golden", name),
                     "set": ["--set", "vehicle=" + os.path.join(SRC, DEFAULT_VEHICLE)],
                     "default_model": True})
    for r in rows:
        r["tol_file"] = tol_file(r["golden"])
        r["rate"] = golden_rate(r["golden"])
        r["signals"] = golden_signals(r["golden"])
    return rows


def select(rows, only, skip):
    def match(rid, pats):
        return any(fnmatch.fnmatchcase(rid, p) for p in pats)
    only = [p for p in (only or "").split(",") if p]
    skip = [p for p in (skip or "").split(",") if p]
    return [r for r in rows if (not only or match(r["id"], only)) and not match(r["id"], skip)]


# ---- running ---------------------------------------------------------------
def fmt_ms(ms):
    return ("%g" % ms) + "ms"


def run_dir(work, row, label):
    return os.path.join(work, "runs", label, row["id"])


def run_cmd(binary, row, dt_ms, outdir, args, diag):
    rate = min(DIAG_RATE, 1e3 / dt_ms) if diag else row["rate"]
    cmd = [binary, "run", row["scenario"], "-o", outdir, "--dt", "%g ms" % dt_ms,
           "--rate", "%g" % rate] + row["set"] + args
    if diag:
        cmd += ["--set", "simulation.signals=[%s]" % ", ".join(DIAG_SIGNALS)]
    return cmd


def reusable(cmd, outdir):
    """--reuse: a finished run of the same command (its .stamp file), or,
    without a stamp, one whose summary has the same step, rate and --set
    options. The binary file is not compared: every commit relinks it (the
    git hash is built in), so --reuse is for a change of this script or of
    the study's selection, not of the model."""
    summ = os.path.join(outdir, "summary.json")
    if not os.path.exists(summ):
        return False
    if os.path.exists(outdir + ".stamp"):
        with open(outdir + ".stamp", encoding="utf-8") as f:
            return json.load(f) == {"cmd": cmd}
    with open(summ, encoding="utf-8") as f:
        s = json.load(f)
    sets = [cmd[i + 1] for i in range(len(cmd) - 1) if cmd[i] == "--set"]
    dt = float(cmd[cmd.index("--dt") + 1].split()[0]) * 1e-3
    rate = float(cmd[cmd.index("--rate") + 1])
    return (s.get("overrides") == sets and math.isclose(s.get("dt_s", 0), dt)
            and math.isclose(s.get("output_rate_hz", 0), rate) and len(cmd) == 9 + 2 * len(sets))


def vdtest_run(binary, row, dt_ms, outdir, args, diag, reuse=False):
    """One `vdtest run`; returns the run's record (summary or n/a)."""
    cmd = run_cmd(binary, row, dt_ms, outdir, args, diag)
    rec = {"dt_ms": dt_ms, "dir": outdir, "cmd": cmd}
    summ = os.path.join(outdir, "summary.json")
    if reuse and reusable(cmd, outdir):
        with open(summ, encoding="utf-8") as f:
            rec["summary"] = json.load(f)
        rec.update({"status": "ok", "exit": 0 if rec["summary"]["verdict"] == "pass" else 1,
                    "reused": True})
        return rec
    for old in (outdir, outdir + ".stamp"):
        if os.path.isdir(old):
            shutil.rmtree(old)
        elif os.path.exists(old):
            os.remove(old)
    os.makedirs(os.path.dirname(outdir), exist_ok=True)
    p = subprocess.run(cmd, cwd=SRC, capture_output=True, text=True)
    rec["exit"] = p.returncode
    if p.returncode in (0, 1) and os.path.exists(summ):
        with open(summ, encoding="utf-8") as f:
            rec["summary"] = json.load(f)
        rec["status"] = "ok"
        with open(outdir + ".stamp", "w", encoding="utf-8") as f:
            json.dump({"cmd": cmd}, f)
    else:
        lines = [ln for ln in p.stderr.splitlines() if ln and not ln.startswith("Try ")]
        why = lines[0] if lines else "exit %d" % p.returncode
        if why.startswith("vdtest run: "):
            why = why[len("vdtest run: "):]
        rec["status"] = "n/a" if p.returncode == 2 else "error"
        rec["reason"] = why
        if os.path.exists(summ):
            with open(summ, encoding="utf-8") as f:
                rec["summary"] = json.load(f)
    return rec


def vdtest_compare(binary, row, run, ref):
    cmd = [binary, "compare", run, ref, "--json", "-", "--signals", ",".join(row["signals"])]
    if row["tol_file"]:
        cmd += ["--tol", row["tol_file"]]
    p = subprocess.run(cmd, cwd=SRC, capture_output=True, text=True)
    if p.returncode not in (0, 1):
        return {"error": (p.stderr.strip().splitlines() or ["exit %d" % p.returncode])[0]}
    # the JSON line comes after the human lines on stdout
    line = next((ln for ln in p.stdout.splitlines() if ln.startswith("{")), None)
    return json.loads(line) if line else {"error": "no JSON report from vdtest compare"}


# ---- what a run says ---------------------------------------------------------
def trace_figure(cmp):
    """The tube test in a few numbers: signals outside, the worst excess
    beyond the tube in half-heights (inf: a signal of zero tolerance, the
    gear, differs), the earliest time a signal leaves it."""
    if "error" in cmp:
        return {"error": cmp["error"]}
    out = [s for s in cmp["signals"] if not s["pass"]]
    worst = None
    for s in out:
        r = s["max_excess_ratio"]
        r = math.inf if r is None else r
        if worst is None or r > worst[1]:
            worst = (s["name"], r, s["max_excess_t"])
    firsts = [(s["first"]["t"], s["name"]) for s in out if s.get("first")]
    first = min(firsts) if firsts else None
    checked = sum(s["checked"] for s in cmp["signals"])
    return {"signals": cmp["signals_compared"], "outside": len(out),
            "samples_outside": sum(s["outside"] for s in cmp["signals"]) / checked if checked else 0.0,
            "outside_names": [s["name"] for s in out],
            "worst_signal": worst[0] if worst else None,
            "worst_excess": worst[1] if worst else 0.0,
            "worst_t": worst[2] if worst else None,
            "first_t": first[0] if first else None,
            "first_signal": first[1] if first else None,
            "status": cmp["status"]}


def kpi_figures(row, tol, ref_sum, run_sum, cmp):
    """Every KPI of the reference against the run's, and this script's
    tolerance against the one compare applied (they must be equal)."""
    kpis, mismatches = {}, []
    by_name = {k["name"]: k for k in (cmp.get("kpis") or [])}
    for name, ref in ref_sum["kpis"].items():
        k = kpi_error(tol, name, ref, run_sum["kpis"].get(name))
        kpis[name] = k
        c = by_name.get(name)
        if c is None:
            mismatches.append("%s: %s: not in vdtest compare's report" % (row["id"], name))
            continue
        same_allowed = math.isclose(c["allowed"], k["allowed"], rel_tol=1e-12, abs_tol=1e-300)
        if not same_allowed or c["pass"] == k["flag"]:
            mismatches.append("%s: %s: allowed %r flag %r here, vdtest compare %r pass %r" %
                              (row["id"], name, k["allowed"], k["flag"], c["allowed"], c["pass"]))
    return kpis, mismatches


def diag_read(path):
    """The diagnostic trace: {time in us: (ctl bits, modes, gear, engine_rps)}."""
    rows = {}
    with gzip.open(os.path.join(path, "trace.csv.gz"), "rt", encoding="utf-8") as f:
        rd = csv.reader(f)
        ix = {n: i for i, n in enumerate(next(rd))}
        next(rd)
        for r in rd:
            rows[round(float(r[0]) * 1e6)] = (
                int(float(r[ix["ctl_active"]])),
                tuple(int(float(r[ix["mode_" + w]])) for w in WHEELS),
                int(float(r[ix["gear"]])), float(r[ix["engine_rps"]]))
    return rows


def diag_figure(rows):
    """First intervention and number of starts per controller, gear shifts."""
    first = {name: None for _, name in CTL_BITS}
    starts = {name: 0 for _, name in CTL_BITS}
    shifts, prev_bits, prev_gear = [], 0, None
    for us in sorted(rows):
        bits, _, gear, _ = rows[us]
        for bit, name in CTL_BITS:
            if bits & bit and not prev_bits & bit:
                starts[name] += 1
                if first[name] is None:
                    first[name] = us * 1e-6
        if prev_gear is not None and gear != prev_gear:
            shifts.append([us * 1e-6, prev_gear, gear])
        prev_bits, prev_gear = bits, gear
    return {"first": first, "starts": starts, "shifts": shifts}


def diag_diff(ref, run):
    """The first sample (at the times both traces have) where a controller
    decides otherwise than in the reference: the active bits or a wheel's
    hydraulic mode, or the gear; with both engine speeds there."""
    common = sorted(set(ref) & set(run))
    ndiff = sum(1 for us in common if ref[us][:3] != run[us][:3])
    for us in common:
        a, b = ref[us], run[us]
        if a[:3] != b[:3]:
            what = []
            if a[0] != b[0]:
                what.append("ctl_active %d (reference %d)" % (b[0], a[0]))
            what += ["mode_%s %d (reference %d)" % (w, y, x)
                     for w, x, y in zip(WHEELS, a[1], b[1]) if x != y]
            if a[2] != b[2]:
                what.append("gear %d (reference %d)" % (b[2], a[2]))
            return {"t": us * 1e-6, "what": ", ".join(what), "engine_rps": b[3],
                    "engine_rps_ref": a[3], "samples_differing": ndiff, "samples": len(common)}
    return None


def evaluate(row, ref, run, cmp, tol, mism):
    """The record of one run at one step against the reference."""
    rec = {k: run[k] for k in ("dt_ms", "status", "exit", "reused") if k in run}
    if run.get("reason"):
        rec["reason"] = run["reason"]
    if run["status"] != "ok" or ref["status"] != "ok":
        return rec
    s, rs = run["summary"], ref["summary"]
    rec.update({"cpu_time_s": s["cpu_time_s"], "steps": s["steps"], "sim_time_s": s["sim_time_s"],
                "verdict": s["verdict"], "reason_text": s["reason"]})
    rec["kpis"], bad = kpi_figures(row, tol, rs, s, cmp)
    mism.extend(bad)
    rec["verdict_changed"] = s["verdict"] != rs["verdict"]
    rec["reason_changed"] = bool((cmp.get("reason") or {}).get("changed"))
    rec["cones_changed"] = bool((cmp.get("cones") or {}).get("changed"))
    rec["trace"] = trace_figure(cmp)
    rec["kpis_flagged"] = sorted(n for n, k in rec["kpis"].items() if k["flag"])
    rec["worst_ratio"] = max([k["ratio"] for k in rec["kpis"].values()] or [0.0])
    rec["worst_kpi"] = max(rec["kpis"], key=lambda n: rec["kpis"][n]["ratio"]) if rec["kpis"] else None
    return rec


def orders(row_rec, steps):
    """Per KPI the measured order: the least-squares slope of log|error|
    over log(dt) through the steps that ran with a non-zero error."""
    out = {}
    runs = {r["dt_ms"]: r for r in row_rec["runs"] if r.get("kpis")}
    names = next((list(r["kpis"]) for r in runs.values()), [])
    for n in names:
        pts = [(math.log(dt), math.log(abs(runs[dt]["kpis"][n]["err"])))
               for dt in steps if dt in runs and runs[dt]["kpis"][n]["err"]]
        if len(pts) < 3:
            out[n] = None
            continue
        mx = sum(p[0] for p in pts) / len(pts)
        my = sum(p[1] for p in pts) / len(pts)
        sxx = sum((p[0] - mx) ** 2 for p in pts)
        out[n] = sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx
    return out


# ---- the study ----------------------------------------------------------------
def plan(rows, a):
    """Every vdtest run, longest first (the hour-long references at the
    finest step first, so that two workers finish together)."""
    jobs = []
    for r in rows:
        jobs.append((r, "ref", a.ref, a.ref_vdtest, a.ref_args, False))
        if r["default_model"] and a.ref_check:
            jobs.append((r, "refcheck", a.ref_check, a.ref_vdtest, a.ref_args, False))
            if a.diag:
                jobs.append((r, "diag-refcheck", a.ref_check, a.ref_vdtest, a.ref_args, True))
        for dt in a.steps:
            jobs.append((r, fmt_ms(dt), dt, a.vdtest, a.args, False))
            if a.diag and r["rate"] >= 100:
                jobs.append((r, "diag-" + fmt_ms(dt), dt, a.vdtest, a.args, True))
        if a.diag and r["rate"] >= 100:
            jobs.append((r, "diag-ref", a.ref, a.ref_vdtest, a.ref_args, True))

    def cost(j):
        dur = 3600 if "endurance" in j[0]["id"] else 40 if "country" in j[0]["id"] else 10
        return -dur / j[2] * (2.3 if j[0]["id"].startswith("mf/") else 1)
    return sorted(jobs, key=cost)


def study(rows, a):
    results = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        futs = {ex.submit(vdtest_run, b, r, dt, run_dir(a.work, r, lab), args, diag, a.reuse):
                (r["id"], lab)
                for r, lab, dt, b, args, diag in plan(rows, a)}
        for fu in concurrent.futures.as_completed(futs):
            results[futs[fu]] = fu.result()
            rid, lab = futs[fu]
            print("accuracy: %-32s %-12s %s" % (rid, lab, results[futs[fu]]["status"]),
                  file=sys.stderr, flush=True)
        return collect(rows, a, results, ex)


def collect(rows, a, results, ex):
    out, mism, errors = [], [], []
    cmps = {}
    for r in rows:
        ref = results[(r["id"], "ref")]
        labels = [fmt_ms(dt) for dt in a.steps] + (["refcheck"] if (r["id"], "refcheck") in results else [])
        for lab in labels:
            run = results[(r["id"], lab)]
            if run["status"] == "ok" and ref["status"] == "ok":
                cmps[(r["id"], lab)] = ex.submit(vdtest_compare, a.vdtest, r, run["dir"], ref["dir"])
    for r in rows:
        tol = load_kpi_tol(r["tol_file"])
        ref = results[(r["id"], "ref")]
        rec = {"id": r["id"], "scenario": os.path.relpath(r["scenario"], SRC),
               "golden": os.path.relpath(r["golden"], SRC),
               "tolerances": os.path.relpath(r["tol_file"], SRC) if r["tol_file"] else None,
               "vehicle_override": DEFAULT_VEHICLE if r["default_model"] else None,
               "rate_hz": r["rate"], "ref": ref_record(ref), "runs": []}
        for res in [ref] + [results[(r["id"], lab)] for lab in
                            [fmt_ms(dt) for dt in a.steps] +
                            (["refcheck"] if (r["id"], "refcheck") in results else [])]:
            if res["status"] == "error":
                errors.append("%s at %g ms: %s" % (r["id"], res["dt_ms"], res.get("reason")))
        diags = {lab: diag_read(res["dir"]) for (rid, lab), res in results.items()
                 if rid == r["id"] and lab.startswith("diag-") and res["status"] == "ok"}
        for dt in a.steps:
            lab = fmt_ms(dt)
            cmp = cmps[(r["id"], lab)].result() if (r["id"], lab) in cmps else {}
            e = evaluate(r, ref, results[(r["id"], lab)], cmp, tol, mism)
            d = diags.get("diag-" + lab)
            if d is not None:
                e["controllers"] = diag_figure(d)
                if diags.get("diag-ref") is not None:
                    e["controllers"]["first_difference"] = diag_diff(diags["diag-ref"], d)
            rec["runs"].append(e)
        if diags.get("diag-ref") is not None:
            rec["ref"]["controllers"] = diag_figure(diags["diag-ref"])
        if (r["id"], "refcheck") in cmps:
            rec["refcheck"] = evaluate(r, ref, results[(r["id"], "refcheck")],
                                       cmps[(r["id"], "refcheck")].result(), tol, mism)
            d = diags.get("diag-refcheck")
            if d is not None:
                rec["refcheck"]["controllers"] = diag_figure(d)
                if diags.get("diag-ref") is not None:
                    rec["refcheck"]["controllers"]["first_difference"] = diag_diff(diags["diag-ref"], d)
        rec["order"] = orders(rec, a.steps)
        out.append(rec)
    return out, mism, errors


def ref_record(ref):
    rec = {"dt_ms": ref["dt_ms"], "status": ref["status"]}
    if ref.get("reason"):
        rec["reason"] = ref["reason"]
    if ref["status"] == "ok":
        s = ref["summary"]
        rec.update({"cpu_time_s": s["cpu_time_s"], "steps": s["steps"], "verdict": s["verdict"],
                    "reason_text": s["reason"], "kpis": s["kpis"],
                    "git_hash": s.get("git_hash")})
    return rec


# ---- reports --------------------------------------------------------------------
def jnum(v):
    """JSON has no inf: write it as a string."""
    if isinstance(v, float) and not math.isfinite(v):
        return "inf" if v > 0 else "-inf" if v < 0 else "nan"
    if isinstance(v, dict):
        return {k: jnum(x) for k, x in v.items()}
    if isinstance(v, list):
        return [jnum(x) for x in v]
    return v


def write_csv(path, rows):
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["row", "dt_ms", "status", "kpi", "ref", "value", "err", "allowed", "ratio",
                    "flag", "cpu_time_s", "steps", "verdict_changed", "trace_outside",
                    "trace_worst_excess", "reason"])
        for r in rows:
            for run in r["runs"] + ([dict(r["refcheck"], dt_ms=r["refcheck"]["dt_ms"])]
                                    if r.get("refcheck") else []):
                base = [r["id"], run["dt_ms"], run["status"]]
                tail = [run.get("cpu_time_s"), run.get("steps"), run.get("verdict_changed"),
                        (run.get("trace") or {}).get("outside"),
                        (run.get("trace") or {}).get("worst_excess"), run.get("reason", "")]
                if not run.get("kpis"):
                    w.writerow(base + [""] * 7 + tail)
                    continue
                for n, k in run["kpis"].items():
                    w.writerow(base + [n, k["ref"], k["value"], k["err"], k["allowed"], k["ratio"],
                                       int(k["flag"])] + tail)


def fr(x):
    """An error/tolerance ratio, bold when > 1."""
    if x is None:
        return "—"
    if math.isinf(x):
        return "**∞**"
    s = "%.2f" % x if x < 10 else "%.0f" % x
    return "**%s**" % s if x > 1 else s


def cell_summary(run):
    if run["status"] != "ok":
        return "n/a"
    if not run.get("kpis"):
        return "—"
    s = fr(run["worst_ratio"])
    nf = len(run["kpis_flagged"])
    if nf:
        s += " (%d KPI%s)" % (nf, "" if nf == 1 else "s")
    if run["verdict_changed"]:
        s += " verdict!"
    elif run["cones_changed"]:
        s += " cones!"
    tr = run.get("trace") or {}
    if "error" in tr:
        s += " / trace: error"
    else:
        s += " / %d" % tr.get("outside", 0)
    return s


def verdict_cell(run):
    if not run.get("kpis"):
        return "n/a" if run["status"] == "n/a" else "—"
    changed = run["verdict_changed"] or run["reason_changed"] or run["cones_changed"]
    text = run["verdict"] + ((": " + run["reason_text"][:60]) if run["reason_text"] else "")
    return "**%s**" % text if changed else run["verdict"]


def ctl_line(r, run, c):
    """A row of the controllers' table."""
    tr = run.get("trace") or {}
    is_ref = run is r["ref"]
    if is_ref:
        leaves = "(reference)"
    elif tr.get("first_t") is not None:
        leaves = "%.2f s (%s)" % (tr["first_t"], tr["first_signal"])
    else:
        leaves = "never"
    d = c.get("first_difference")
    other = "(reference)" if is_ref else "none" if d is None else \
        "%.3f s: %s; %.1f (%.1f) rad/s; %.1f %% of the samples differ" % (
            d["t"], d["what"], d["engine_rps"], d["engine_rps_ref"],
            100.0 * d["samples_differing"] / d["samples"])
    firsts = ["%s (%d)" % ("%.3f" % c["first"][n] if c["first"][n] is not None else "—",
                           c["starts"][n]) for n in ("ESC", "TCS", "ABS")]
    return "| %s | %g ms | %s | %d | %s | %s |" % (r["id"], run["dt_ms"], " | ".join(firsts),
                                                   len(c["shifts"]), other, leaves)


def markdown(rows, meta, steps):
    L = []
    L.append("Measured **%s** with `%s` (commit %s, vdtest %s), reference %g ms%s, "
             "`make accuracy` (%s)." % (meta["date"], meta["command"], meta["commit"],
                                        meta["git_hash"], meta["ref_ms"],
                                        (", step runs with `%s`" % meta["args"]) if meta["args"] else "",
                                        meta["host"]))
    L.append("")
    L.append("Each cell: the worst KPI error as a multiple of its golden tolerance (bold: > 1; "
             "how many KPIs are outside), then the golden signals outside the reference's tube; "
             "`verdict!`: a verdict other than the reference's; n/a: the binary refuses the step. "
             "CPU: ms of `cpu_time_s` at each step.")
    L.append("")
    hdr = "| scenario | " + " | ".join("%g ms" % dt for dt in steps) + " | CPU ms (ref; " + \
          ", ".join("%g" % dt for dt in steps) + ") |"
    L.append(hdr)
    L.append("|---" * (len(steps) + 2) + "|")
    for r in rows:
        cpu = [r["ref"].get("cpu_time_s")] + [run.get("cpu_time_s") for run in r["runs"]]
        L.append("| %s | %s | %s |" % (r["id"], " | ".join(cell_summary(run) for run in r["runs"]),
                                        "; ".join("%.0f" % (c * 1e3) if c is not None else "n/a"
                                                  for c in cpu)))
    refc = [r for r in rows if r.get("refcheck")]
    if refc:
        L.append("")
        L.append("The reference against itself at %g ms (worst KPI error/tolerance, KPIs "
                 "outside, signals outside the tube):" % refc[0]["refcheck"]["dt_ms"])
        L.append("")
        for r in refc:
            L.append("- %s: %s" % (r["id"], cell_summary(r["refcheck"])))
    ctl = [r for r in rows if r["id"].startswith("esc/") and r["ref"].get("controllers")]
    if ctl:
        L.append("")
        L.append("The default model's controllers (`ctl_active`, the hydraulic unit's modes "
                 "and the gear at 1 kHz): the first ESC, TCS and ABS intervention (s) and how "
                 "often each starts, the gear shifts, the first sample where a controller decides "
                 "otherwise than in the reference (the engine speed there, reference in "
                 "brackets), and the first time a golden signal leaves the reference's tube:")
        L.append("")
        L.append("| row | dt | ESC first (starts) | TCS first (starts) | ABS first (starts) | "
                 "shifts | first other decision | leaves the tube |")
        L.append("|---|---|---|---|---|---|---|---|")
        for r in ctl:
            runs = [r["ref"]] + ([r["refcheck"]] if r.get("refcheck") else []) + r["runs"]
            for run in sorted(runs, key=lambda x: x["dt_ms"]):
                c = run.get("controllers")
                if c:
                    L.append(ctl_line(r, run, c))
    L.append("")
    L.append("<details><summary>Every KPI: reference value, tolerance, error/tolerance per "
             "step, measured order</summary>")
    L.append("")
    L.append("| scenario | KPI | ref | tol | " + " | ".join("%g ms" % dt for dt in steps) + " | order |")
    L.append("|---" * (len(steps) + 5) + "|")
    for r in rows:
        names = list((r["ref"].get("kpis") or {}).keys())
        for n in names:
            ref = r["ref"]["kpis"][n]
            tol = next((run["kpis"][n]["allowed"] for run in r["runs"] if run.get("kpis")), None)
            cells = []
            for run in r["runs"]:
                cells.append(fr(run["kpis"][n]["ratio"]) if run.get("kpis") else
                             ("n/a" if run["status"] == "n/a" else "—"))
            o = r["order"].get(n)
            L.append("| %s | %s | %s | %s | %s | %s |" % (
                r["id"], n, "%.6g" % ref if is_num(ref) else "null",
                "%.3g" % tol if tol is not None else "—", " | ".join(cells),
                "%.1f" % o if o is not None else "—"))
        if any(run.get("verdict_changed") or run.get("reason_changed") or run.get("cones_changed")
               for run in r["runs"]):
            L.append("| %s | *verdict* | %s | | %s | |" % (
                r["id"], r["ref"].get("verdict", "—"),
                " | ".join(verdict_cell(run) for run in r["runs"])))
    L.append("")
    L.append("</details>")
    na = [(r["id"], run["dt_ms"], run["reason"]) for r in rows for run in [r["ref"]] + r["runs"]
          if run["status"] != "ok" and run.get("reason")]
    if na:
        L.append("")
        L.append("Steps refused or failed: " + "; ".join(
            "%s at %g ms: %s" % x for x in na) + ".")
    return "\n".join(L) + "\n"


def write_out(path, text):
    old = open(path, encoding="utf-8").read() if os.path.exists(path) else None
    if old is not None and (BEGIN not in old or END not in old):
        raise SystemExit("accuracy.py: %s has no %s ... %s lines to write between; "
                         "nothing written there" % (path, BEGIN, END))
    if old is not None:
        head, rest = old.split(BEGIN, 1)
        _, tail = rest.split(END, 1)
        new = head + BEGIN + "\n" + text + END + tail
    else:
        new = text
    with open(path, "w", encoding="utf-8") as f:
        f.write(new)


def parse_args(argv):
    p = argparse.ArgumentParser(
        description="every shipped scenario's KPIs and traces at several steps against a fine "
                    "reference, as multiples of the goldens' tolerances (docs/performance.md, "
                    "\"Accuracy per step\")")
    p.add_argument("--vdtest", default=os.path.join(SRC, "build", "vdtest"),
                   help="the binary of the step runs (default: build/vdtest)")
    p.add_argument("--ref-vdtest", help="binary of the reference runs (default: --vdtest)")
    p.add_argument("--args", default="",
                   help="options added to every step run (not the reference's), e.g. "
                        "\"--set simulation.X=Y\"")
    p.add_argument("--ref-args", default="", help="arguments added to the reference runs")
    p.add_argument("--steps", default="5,2.5,2,1,0.5,0.25",
                   help="steps in ms, comma separated (default 5,2.5,2,1,0.5,0.25)")
    p.add_argument("--ref", type=float, default=0.05, help="reference step in ms (default 0.05)")
    p.add_argument("--ref-check", default="0.025",
                   help="second reference step (ms) for the default-model rows; '' for none")
    p.add_argument("--jobs", "-j", type=int, default=2, help="runs at a time (default 2)")
    p.add_argument("--only", help="row ids or patterns, comma separated (mf/*, esc/*, ...)")
    p.add_argument("--skip", help="row ids or patterns to leave out")
    p.add_argument("--out", help="markdown file to write the tables into (between markers)")
    p.add_argument("--work", default=os.path.join(SRC, "build", "accuracy"),
                   help="runs, accuracy.json, accuracy.csv, accuracy.md (default build/accuracy)")
    p.add_argument("--reuse", action="store_true",
                   help="keep the runs of an earlier study in --work made by the same command "
                        "(the binary file is not compared)")
    p.add_argument("--no-diag", dest="diag", action="store_false",
                   help="no second run with the controllers' signals")
    a = p.parse_args(argv)
    try:
        a.steps = [float(x) for x in a.steps.split(",") if x]
        a.ref_check = float(a.ref_check) if a.ref_check else None
    except ValueError as e:
        p.error("--steps/--ref-check: %s" % e)
    if not a.steps or a.jobs < 1:
        p.error("--steps needs a step and --jobs at least 1")
    if a.out and os.path.exists(a.out):
        text = open(a.out, encoding="utf-8").read()
        if BEGIN not in text or END not in text:
            p.error("--out %s: no %s ... %s lines to write between" % (a.out, BEGIN, END))
    a.vdtest = os.path.abspath(a.vdtest)
    a.ref_vdtest = os.path.abspath(a.ref_vdtest) if a.ref_vdtest else a.vdtest
    a.args, a.ref_args = shlex.split(a.args), shlex.split(a.ref_args)
    a.work = os.path.abspath(a.work)
    return a


def short(path):
    """A path inside the repository relative to it (for the report)."""
    return os.path.relpath(path, SRC) if path.startswith(SRC + os.sep) else path


def meta_of(a, rows):
    def git(*cmd):
        p = subprocess.run(["git"] + list(cmd), cwd=SRC, capture_output=True, text=True)
        return p.stdout.strip() if p.returncode == 0 else "?"
    ref = next((r["ref"] for r in rows if r["ref"].get("git_hash")), {})
    return {"date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
            "commit": git("rev-parse", "--short", "HEAD"), "git_hash": ref.get("git_hash", "?"),
            "vdtest": a.vdtest, "ref_vdtest": a.ref_vdtest, "args": " ".join(a.args),
            "ref_args": " ".join(a.ref_args), "steps_ms": a.steps, "ref_ms": a.ref,
            "ref_check_ms": a.ref_check, "jobs": a.jobs,
            "command": " ".join(["tests/bench/accuracy.py"] + [shlex.quote(short(x))
                                                               for x in sys.argv[1:]]),
            "host": "%d-core %s" % (os.cpu_count() or 0, os.uname().machine)}


def main(argv):
    a = parse_args(argv)
    rows = select(make_rows(), a.only, a.skip)
    if not rows:
        print("accuracy.py: no scenario selected", file=sys.stderr)
        return 2
    os.makedirs(a.work, exist_ok=True)
    out, mism, errors = study(rows, a)
    meta = meta_of(a, out)
    with open(os.path.join(a.work, "accuracy.json"), "w", encoding="utf-8") as f:
        json.dump(jnum({"meta": meta, "rows": out, "tolerance_mismatches": mism,
                        "errors": errors}), f, indent=1)
    write_csv(os.path.join(a.work, "accuracy.csv"), out)
    md = markdown(out, meta, a.steps)
    with open(os.path.join(a.work, "accuracy.md"), "w", encoding="utf-8") as f:
        f.write(md)
    if a.out:
        write_out(a.out, md)
    for m in mism:
        print("accuracy.py: tolerance disagrees with vdtest compare: " + m, file=sys.stderr)
    for e in errors:
        print("accuracy.py: run failed: " + e, file=sys.stderr)
    print("accuracy.py: %d rows; %s" % (len(out), os.path.join(a.work, "accuracy.json")),
          file=sys.stderr)
    return 1 if mism or errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
