#!/usr/bin/env python3
"""Re-solves the four problems and compares the outputs with a reference set, ignoring what
may differ between two correct runs: timings and file paths.

A refactoring that claims "same plans" shows it with this script. It runs
    tangle solve scenarios/P.yaml --seed S --strategy X --out OUT/P-S-X
for every problem x seed x strategy (one at a time: a solve uses both cores itself), then
compares OUT/P-S-X/{plan.json,report.json,scene.xml} with REFERENCE/P-S-X/ exactly: every
number to the last bit, every string, every key. Ignored: report.json `time` and `scenario`,
plan.json `scenario` (paths as typed on the command line).

--execute N also plays the first N plans in physics (`tangle execute`) with the new binary on
the new run and with --reference-tangle on a copy of the reference run, and compares the two
execution.json files, ignoring `wall_time_s`, `realtime_factor` and the `plan` / `model` paths.

--disturb SPEC (repeatable) with --replans N: for the first N runs also `tangle solve --execute
--disturb SPEC...` with both binaries (replanning after the disturbances), comparing
execution.json (replan wall times ignored) and executed_plan.json, the plan as spliced.

Usage:
  scripts/compare_solves.py --reference /work/baseline/solve [--tangle build/bin/tangle]
      [--out out/compare] [--problems takeout,...] [--seeds 1,2,3] [--strategies lazy,eager]
      [--execute N --reference-tangle /work/baseline/bin/tangle]
      [--replans N --disturb "frac=0.4,target=ring,slip=0.01" ...]
Exit status: 0 when everything compared equal, 1 otherwise, 2 on bad arguments.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time

PROBLEMS = ["takeout", "flipreinsert", "changehole", "centerhook"]
IGNORED = {
    "report.json": [("time",), ("scenario",)],
    "plan.json": [("scenario",)],
    "execution.json": [("wall_time_s",), ("realtime_factor",), ("plan",), ("model",)],
    "executed_plan.json": [("scenario",)],
}


def drop(doc, paths):
    for path in paths:
        node = doc
        for key in path[:-1]:
            node = node.get(key, {}) if isinstance(node, dict) else {}
        if isinstance(node, dict):
            node.pop(path[-1], None)
    # Replan records carry their own wall time.
    for r in doc.get("replans", []) if isinstance(doc, dict) else []:
        r.pop("seconds", None)
    return doc


def first_difference(a, b, where=""):
    """The path of the first difference between two JSON values, or None."""
    if type(a) is not type(b):
        return f"{where or '/'}: {type(a).__name__} vs {type(b).__name__}"
    if isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                return f"{where}/{k}: only in the {'reference' if k in b else 'new run'}"
            d = first_difference(a[k], b[k], f"{where}/{k}")
            if d:
                return d
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{where}: {len(a)} vs {len(b)} entries"
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, f"{where}[{i}]")
            if d:
                return d
        return None
    return None if a == b else f"{where}: {a!r} vs {b!r}"


def compare_json(new, ref, name):
    if not os.path.exists(new) and not os.path.exists(ref):
        return None  # neither made one (e.g. no replan, no executed_plan.json)
    try:
        with open(new) as f:
            a = drop(json.load(f), IGNORED[name])
    except OSError as e:
        return f"{name}: new run has none ({e.strerror})"
    try:
        with open(ref) as f:
            b = drop(json.load(f), IGNORED[name])
    except OSError as e:
        return f"{name}: reference has none ({e.strerror})"
    d = first_difference(a, b)
    return None if d is None else f"{name}: {d}"


def compare_text(new, ref, name):
    try:
        with open(new, "rb") as f:
            a = f.read()
        with open(ref, "rb") as f:
            b = f.read()
    except OSError as e:
        return f"{name}: {e.filename}: {e.strerror}"
    return None if a == b else f"{name}: differs"


def run(cmd, log):
    t0 = time.monotonic()
    with open(log, "w") as f:
        rc = subprocess.call(cmd, stdout=f, stderr=subprocess.STDOUT)
    return rc, time.monotonic() - t0


def compare_replans(a, source, problem, seed, strategy, name):
    """Solve, disturb and replan with both binaries; compare what was played."""
    scenario = os.path.join(source, "scenarios", problem + ".yaml")
    disturb = [x for d in a.disturb for x in ("--disturb", d)]
    dirs = []
    for binary, tag in ((a.tangle, "replan"), (a.reference_tangle, "replan-reference")):
        out = os.path.join(a.out, f"{name}-{tag}")
        shutil.rmtree(out, ignore_errors=True)
        os.makedirs(out)
        run([binary, "solve", scenario, "--seed", seed, "--strategy", strategy, "--out", out, "--execute"] + disturb,
            os.path.join(out, "solve.log"))
        dirs.append(out)
    diffs = [compare_json(os.path.join(dirs[0], f), os.path.join(dirs[1], f), f)
             for f in ("execution.json", "executed_plan.json")]
    return [d and "replanned " + d for d in diffs]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--reference", required=True, help="folder of P-S-X run folders to compare with")
    p.add_argument("--tangle", default="build/bin/tangle")
    p.add_argument("--out", default="out/compare")
    p.add_argument("--problems", default=",".join(PROBLEMS))
    p.add_argument("--seeds", default="1,2,3")
    p.add_argument("--strategies", default="lazy,eager")
    p.add_argument("--execute", type=int, default=0, help="also compare execution.json for the first N runs")
    p.add_argument("--reference-tangle", help="the binary that plays the reference plans (with --execute)")
    p.add_argument("--replans", type=int, default=0, help="also compare disturbed, replanned runs for the first N")
    p.add_argument("--disturb", action="append", default=[], help="a --disturb of `tangle solve` (with --replans)")
    a = p.parse_args()
    problems = [x for x in a.problems.split(",") if x]
    for x in problems:
        if x not in PROBLEMS:
            p.error(f"--problems: unknown problem '{x}'")
    if (a.execute or a.replans) and not a.reference_tangle:
        p.error("--execute and --replans need --reference-tangle")
    if a.replans and not a.disturb:
        p.error("--replans needs at least one --disturb")
    source = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    os.makedirs(a.out, exist_ok=True)

    failures, executed, replanned, total = 0, 0, 0, 0
    for problem in problems:
        for seed in [s for s in a.seeds.split(",") if s]:
            for strategy in [s for s in a.strategies.split(",") if s]:
                name = f"{problem}-{seed}-{strategy}"
                out, ref = os.path.join(a.out, name), os.path.join(a.reference, name)
                shutil.rmtree(out, ignore_errors=True)
                os.makedirs(out)
                scenario = os.path.join(source, "scenarios", problem + ".yaml")
                rc, secs = run([a.tangle, "solve", scenario, "--seed", seed, "--strategy", strategy, "--out", out],
                               os.path.join(out, "solve.log"))
                diffs = [compare_json(os.path.join(out, f), os.path.join(ref, f), f)
                         for f in ("report.json", "plan.json")]
                diffs.append(compare_text(os.path.join(out, "scene.xml"), os.path.join(ref, "scene.xml"), "scene.xml"))
                checked = "report.json plan.json scene.xml"
                if executed < a.execute and os.path.exists(os.path.join(out, "plan.json")):
                    executed += 1
                    ref_copy = os.path.join(a.out, name + "-reference")
                    shutil.rmtree(ref_copy, ignore_errors=True)
                    shutil.copytree(ref, ref_copy)
                    run([a.tangle, "execute", out], os.path.join(out, "execute.log"))
                    run([a.reference_tangle, "execute", ref_copy], os.path.join(ref_copy, "execute.log"))
                    diffs.append(compare_json(os.path.join(out, "execution.json"),
                                              os.path.join(ref_copy, "execution.json"), "execution.json"))
                    checked += " execution.json"
                if replanned < a.replans:
                    replanned += 1
                    diffs += compare_replans(a, source, problem, seed, strategy, name)
                    checked += " replans"
                diffs = [d for d in diffs if d]
                total += 1
                failures += bool(diffs)
                verdict = "same" if not diffs else "DIFFERENT: " + "; ".join(diffs)
                print(f"{name:24s} exit {rc}  {secs:6.2f} s  {checked}: {verdict}", flush=True)
    print(f"compare_solves: {total - failures}/{total} runs identical to {a.reference} "
          f"(timings and paths ignored; {executed} executed, {replanned} disturbed and replanned)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
