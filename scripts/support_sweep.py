#!/usr/bin/env python3
"""Real supports on instances never seen (docs/physics.md, "Supports: real", "Unseen instances").

A measurement, not a test. For every scenario file under --instances (e.g. the output of
`tangle instances all --count 6 --seed 7 --out DIR`: DIR/<family>/<family>-<k>.yaml) and every
--supports word it runs
    tangle solve FILE --seed S --support WORD --execute --out OUT/<family>-<k>-<word>
one at a time (or --jobs N at once), then re-checks plan.json (and executed_plan.json after a
replan) with the test-side validator `plan_check DIR FAMILY --tolerance 0` (tests/plan_check.cpp
over tests/plan_validator.hpp: no planner code; the plan's own `support_contacts` marks are the
only ring-support contact it allows). It tabulates per family x support: solved, validator
passed, physics passed, input refusals (exit 2), and the failures by class.

Exit 2 is the right answer when a resting end has nothing under it (a TakeOut goal free in front
of the card with `real`); those are counted apart as `no support (exit 2)`, and the script
checks that the one-line message names the file and the field (ring.start / ring.goal).

Usage:
  scripts/support_sweep.py --from-json FILE          # the table of a former run again
  scripts/support_sweep.py --instances DIR [--tangle build/bin/tangle] [--plan-check build/bin/plan_check]
      [--supports real,real:fixture,fixture:real] [--seed 1] [--out /tmp/support-sweep] [--jobs 1]
      [--json FILE] [--only REGEX] [--time-limit S]
(`real:fixture` is passed as `--support real,fixture`.) executed_plan.json, the plan as spliced
after replans, is re-checked too and counted apart (a replan after the ring moved off the plan
splices in a jump the validator refuses by design). Prints one line per run and a Markdown
table; --json writes every run's record. Exit status 0 when every run ended as counted (it
does not judge the rates), 1 when an input refusal's message did not name file and field or
a run crashed (signal, exit code not 0/1/2), 2 on bad arguments.
"""
import argparse
import collections
import concurrent.futures
import json
import os
import re
import shutil
import subprocess
import sys
import time

FAMILIES = ["takeout", "changehole", "flipreinsert", "centerhook"]


def message_class(text):
    """A failure message with its numbers, sample indices and geom names' digits taken out."""
    text = text.strip().splitlines()[0] if text.strip() else ""
    text = re.sub(r"/\S+\.yaml", "FILE", text)
    text = re.sub(r"-?\d+(\.\d+)?(e-?\d+)?", "N", text)
    return text[:140]


# Short names of the failure classes seen (docs/physics.md "Unseen instances"); anything else is
# named by its message with the numbers taken out.
SHORT = [
    (r"does not come to rest", "settle: never rests"),
    (r"inside \S+ \(more than", "settle: wedged into the card"),
    (r"linking", "settle: linking changes"),
    (r"neither a translation", "free pose: none"),
    (r"cannot be connected to any of its", "level 1: free pose not joined to the roadmap (time limit)"),
    (r"^first_grasp", "first grasp: none reaches the resting ring"),
    (r"^time_limit: time limit reached", "level 2: time limit"),
    (r"^physics: final ring position", "physics: the drop ends off the settled goal"),
]


def short_class(cls):
    for pattern, name in SHORT:
        if re.search(pattern, cls):
            return name
    return cls


def run_one(args, scenario, family, word):
    name = os.path.splitext(os.path.basename(scenario))[0] + "-" + word.replace(":", "-")
    out = os.path.join(args.out, name)
    shutil.rmtree(out, ignore_errors=True)
    cmd = ["nice", "-n", "19", args.tangle, "solve", scenario, "--seed", str(args.seed), "--support",
           word.replace(":", ","), "--execute", "--out", out] + (["--time-limit", str(args.time_limit)] if args.time_limit else [])
    t0 = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    log = proc.stdout.read()
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    wall = time.monotonic() - t0
    rec = {"name": name, "family": family, "support": word, "scenario": scenario, "exit": proc.returncode,
           "wall_s": round(wall, 2), "cpu_s": round(usage.ru_utime + usage.ru_stime, 2)}
    os.makedirs(args.out, exist_ok=True)
    with open(out + ".log", "w") as f:
        f.write(log)

    def load(p):
        try:
            with open(os.path.join(out, p)) as f:
                return json.load(f)
        except (OSError, ValueError):
            return None

    report, execution = load("report.json"), load("execution.json")
    if proc.returncode == 2:
        line = [l for l in log.splitlines() if l.startswith("tangle: ")]
        msg = line[0] if line else log.strip()[-300:]
        rec["outcome"] = "input"
        rec["message"] = msg
        no_support = "nothing under it" in msg or "nothing close under it" in msg
        rec["class"] = "no support (exit 2)" if no_support else "input: " + message_class(msg)
        rec["names_file_and_field"] = (scenario in msg or os.path.abspath(scenario) in msg) and bool(
            re.search(r": ring\.(start|goal): ", msg)) and len(line) == 1 and not os.path.exists(os.path.join(out, "plan.json"))
        return rec
    if proc.returncode not in (0, 1):
        rec["outcome"] = "crash"
        rec["class"] = f"crash (exit {proc.returncode})"
        rec["message"] = log[-400:]
        return rec
    solved = bool(report and report.get("success"))
    rec["solved"] = solved
    if report:
        rec["time_total_s"] = report.get("time", {}).get("total")
        sup = report.get("supports") or {}
        for end in ("start", "goal"):
            if end in sup:
                rec[end] = {k: sup[end].get(k) for k in ("support", "drop_m", "lift_m", "turned_rad", "touching")}
    if not solved:
        rec["outcome"] = "unsolved"
        phase = (report or {}).get("failed_phase", "?")
        rec["message"] = (report or {}).get("failure", log[-300:])
        rec["class"] = phase + ": " + message_class(rec["message"])
        return rec
    checks = {"plan.json": out}
    if os.path.exists(os.path.join(out, "executed_plan.json")):
        spliced = out + "-spliced"
        shutil.rmtree(spliced, ignore_errors=True)
        os.makedirs(spliced)
        shutil.copy(os.path.join(out, "executed_plan.json"), os.path.join(spliced, "plan.json"))
        with open(os.path.join(spliced, "plan.json")) as f:
            model = json.load(f).get("model", "scene.xml")
        shutil.copy(os.path.join(out, model), os.path.join(spliced, model))
        checks["executed_plan.json"] = spliced
    rec["validator"] = {}
    for what, d in checks.items():
        r = subprocess.run(["nice", "-n", "19", args.plan_check, d, family, "--tolerance", "0"],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            v = json.loads(r.stdout.strip().splitlines()[-1])
        except (ValueError, IndexError):
            v = {"ok": False, "problems": ["plan_check: " + r.stdout[-200:]]}
        rec["validator"][what] = v
    valid = rec["validator"]["plan.json"]["ok"]
    rec["valid"] = valid
    if "executed_plan.json" in rec["validator"]:
        sv = rec["validator"]["executed_plan.json"]
        rec["spliced_valid"] = sv["ok"]
        if not sv["ok"]:
            rec["spliced_class"] = message_class(sv["problems"][0] if sv["problems"] else "")
    passed = bool(execution and execution.get("passed"))
    rec["physics"] = passed
    rec["replans"] = len((execution or {}).get("replans", []))
    if execution:
        rec["final_vs_goal_m"] = (execution.get("final_ring") or {}).get("position_error_m")
    if not valid:
        bad = rec["validator"]["plan.json"]
        rec["outcome"] = "invalid"
        rec["message"] = "; ".join(bad["problems"][:2])
        rec["class"] = "validator: " + message_class(bad["problems"][0] if bad["problems"] else "")
    elif not passed:
        rec["outcome"] = "physics"
        reasons = (execution or {}).get("reasons", ["no execution.json"])
        rec["message"] = "; ".join(reasons[:2])
        rec["class"] = "physics: " + message_class(reasons[0] if reasons else "")
    else:
        rec["outcome"] = "passed"
    return rec


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--instances")
    ap.add_argument("--tangle", default="build/bin/tangle")
    ap.add_argument("--plan-check", default="build/bin/plan_check")
    ap.add_argument("--supports", default="real,real:fixture,fixture:real")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="/tmp/support-sweep")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--json")
    ap.add_argument("--only", help="run only the files whose name matches this regex")
    ap.add_argument("--time-limit", type=float, help="tangle solve --time-limit (wall seconds; default the scenario's)")
    ap.add_argument("--from-json", help="only tabulate the records a former run wrote with --json")
    args = ap.parse_args()
    if args.from_json:
        with open(args.from_json) as f:
            return tabulate(json.load(f))
    if not args.instances:
        ap.error("--instances DIR (or --from-json FILE) is needed")
    words = args.supports.split(",")
    for w in words:
        if any(p not in ("real", "fixture", "resting") for p in w.split(":")) or len(w.split(":")) > 2:
            ap.error(f"--supports: '{w}' is not real|fixture or START:GOAL")
    for tool in (args.tangle, args.plan_check):
        if not os.access(tool, os.X_OK):
            ap.error(f"no executable {tool}")
    runs = []
    for family in FAMILIES:
        d = os.path.join(args.instances, family)
        if not os.path.isdir(d):
            continue
        files = sorted((f for f in os.listdir(d) if f.endswith(".yaml")),
                       key=lambda f: [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", f)])
        for f in files:
            if args.only and not re.search(args.only, f):
                continue
            for w in words:
                runs.append((os.path.join(d, f), family, w))
    if not runs:
        ap.error(f"--instances: no DIR/<family>/*.yaml under {args.instances}")
    os.makedirs(args.out, exist_ok=True)
    records = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        for rec in pool.map(lambda r: run_one(args, *r), runs):
            records.append(rec)
            print(f"{rec['name']}: {rec['outcome']} {rec.get('class', '')} ({rec['wall_s']} s wall, {rec['cpu_s']} s CPU)"
                  + (f" -- {rec['message'][:200]}" if rec.get("message") and rec["outcome"] != "passed" else ""),
                  flush=True)
            if args.json:
                with open(args.json, "w") as f:
                    json.dump(records, f, indent=1)
    return tabulate(records)


def tabulate(records):
    for r in records:
        if "class" in r:
            r["class"] = short_class(r["class"])
    table = collections.OrderedDict()
    for rec in records:
        table.setdefault((rec["family"], rec["support"]), []).append(rec)
    print("\n| family | support | files | no support (exit 2) | solved | validator (tol 0) | physics passed "
          "| replanned: spliced plan valid | CPU median s | failures (class: count) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    totals = collections.Counter()
    for (family, word), recs in table.items():
        n = len(recs)
        nos = sum(r.get("class") == "no support (exit 2)" for r in recs)
        solved = sum(bool(r.get("solved")) for r in recs)
        valid = sum(bool(r.get("valid")) for r in recs)
        phys = sum(r["outcome"] == "passed" for r in recs)
        cpus = sorted(r["cpu_s"] for r in recs if r.get("solved"))
        med = f"{cpus[len(cpus) // 2]:.1f}" if cpus else "-"
        classes = collections.Counter(r["class"] for r in recs if r["outcome"] != "passed" and r.get("class") != "no support (exit 2)")
        # A wall-clock time limit on a loaded machine: how much CPU the run had is part of the class.
        cpu = collections.defaultdict(list)
        for r in recs:
            if r.get("class") in classes:
                cpu[r["class"]].append(r["cpu_s"])
        fails = "; ".join(f"{c}: {k}" + (f" ({min(cpu[c]):.1f}-{max(cpu[c]):.1f} s CPU)" if "time limit" in c else "")
                          for c, k in classes.most_common()) or "-"
        rep = [r for r in recs if "spliced_valid" in r]
        spl = sum(r["spliced_valid"] for r in rep)
        print(f"| {family} | {word.replace(':', ',')} | {n} | {nos} | {solved}/{n - nos} | {valid}/{solved} | "
              f"{phys}/{valid} | {spl}/{len(rep)} | {med} | {fails} |")
        totals.update(files=n, nos=nos, solved=solved, valid=valid, phys=phys, spl=spl, rep=len(rep))
    print(f"| all | | {totals['files']} | {totals['nos']} | {totals['solved']}/{totals['files'] - totals['nos']} | "
          f"{totals['valid']}/{totals['solved']} | {totals['phys']}/{totals['valid']} | {totals['spl']}/{totals['rep']} | | |")
    spliced = collections.Counter(r["spliced_class"] for r in records if "spliced_class" in r)
    for c, k in spliced.most_common():
        print(f"spliced plan (executed_plan.json) refused by the validator: {c}: {k}")
    bad = [r for r in records if r["outcome"] == "crash" or (r["outcome"] == "input" and not r["names_file_and_field"])]
    for r in bad:
        print(f"NOT AS IT SHOULD BE: {r['name']}: {r['class']}: {r.get('message', '')[:300]}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
