#!/usr/bin/env python3
"""Frame rate and CPU per stage of `tangle render` on one run folder (docs/rendering.md).

  scripts/render_speed.py RUN_DIR [--tangle build/bin/tangle] [--runs 3] [--qualities draft,default,high]
                          [--baseline OLD_TANGLE] [--fps 30] [--threads 0] [--record-ahead-mb M]
  scripts/render_speed.py RUN_DIR --sweep [--fps 5]      # one knob at a time around the default preset
  scripts/render_speed.py RUN_DIR --pictures FRAME --out docs/   # docs/render-<quality>.png, one per preset

Each render runs on a fresh copy of RUN_DIR (plan.json, scene.xml; run from the source tree so the
plan's scenario, hence its camera, is found). Figures are medians over --runs: frames/s over the
whole filmed run (physics -> mp4 written, from the render's own summary), CPU ms per frame of the
whole process plus ffmpeg (getrusage), per stage and the pipeline's stalls (DIR/render.json), and the
2-core bound (2 cores / CPU per frame). The machine's load
(1-minute average) before each run is printed: wall-clock figures mean little on a loaded machine,
CPU per frame much more. A baseline binary (an older tangle without render.json) is run with its
own settings and reported by wall time and /usr/bin/time CPU only.
"""
import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

STAGES = ["mjv_update_scene", "mjr_render", "overlay", "read_pixels", "smoothing", "png", "ffmpeg"]
# Wall ms per frame each stage spends idle or blocked (render.json "stalls_ms_per_frame").
STALLS = ["physics_blocked_on_scene_queue", "render_threads_idle", "render_threads_blocked_on_writer",
          "writer_idle", "pipe_write"]
STALL_NAMES = ["phys. blocked", "render idle", "render blocked", "writer idle", "pipe"]

# One knob at a time, the rest as the default preset (render/quality.cpp).
SWEEP = [
    ("shadow map 0 (no shadows)", ["--shadow-size", "0"]),
    ("shadow map 512", ["--shadow-size", "512"]),
    ("shadow map 1024", ["--shadow-size", "1024"]),
    ("shadow map 2048 (default)", []),
    ("shadow map 4096", ["--shadow-size", "4096"]),
    ("offsamples 2", ["--samples", "2"]),
    ("offsamples 4", ["--samples", "4"]),
    ("offsamples 8", ["--samples", "8"]),
    ("offsamples 4, no edge smoothing", ["--samples", "4", "--smooth-edges", "off"]),
    ("no edge smoothing", ["--smooth-edges", "off"]),
    ("reflection on", ["--reflection", "on"]),
]


def load1():
    return os.getloadavg()[0]


def run_once(tangle, run_dir, args, baseline=False):
    work = tempfile.mkdtemp(prefix="render_speed_")
    try:
        dst = os.path.join(work, "run")
        os.makedirs(dst)
        for name in os.listdir(run_dir):
            src = os.path.join(run_dir, name)
            if os.path.isfile(src) and name in ("plan.json", "scene.xml", "report.json"):
                shutil.copy(src, dst)
        load = load1()
        t0 = time.time()
        before = os.times()
        p = subprocess.run([tangle, "render", dst] + args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        after = os.times()
        wall = time.time() - t0
        cpu = (after.children_user - before.children_user) + (after.children_system - before.children_system)
        if p.returncode not in (0, 1):
            sys.exit(f"render_speed: {tangle} render {' '.join(args)} failed ({p.returncode}):\n{p.stdout[-2000:]}")
        out = {"load": load, "process_wall": wall, "process_cpu": cpu}
        stats_path = os.path.join(dst, "render.json")
        if not baseline and os.path.exists(stats_path):
            with open(stats_path) as f:
                out["stats"] = json.load(f)
            out["frames"] = out["stats"]["frames"]
            out["fps"] = out["stats"]["frames_per_second"]
        else:
            m = re.search(r"(\d+) frames \S+ at \S+ fps.* in ([0-9.]+) s, ([0-9.]+) frames/s", p.stdout)
            if not m:
                sys.exit(f"render_speed: no summary line in:\n{p.stdout[-2000:]}")
            out["frames"] = int(m.group(1))
            out["fps"] = float(m.group(3))
        return out
    finally:
        shutil.rmtree(work, ignore_errors=True)


def med(xs):
    return statistics.median(xs) if xs else float("nan")


def summarize(label, runs):
    frames = runs[0]["frames"]
    row = {
        "label": label,
        "frames": frames,
        "fps": med([r["fps"] for r in runs]),
        "cpu_ms": med([1e3 * r["process_cpu"] / r["frames"] for r in runs]),
        "load": med([r["load"] for r in runs]),
        "runs": len(runs),
    }
    if "stats" in runs[0]:
        for s in STAGES:
            row[s] = med([r["stats"]["cpu_ms_per_frame"][s] for r in runs])
        if "stalls_ms_per_frame" in runs[0]["stats"]:
            for s in STALLS:
                row[s] = med([r["stats"]["stalls_ms_per_frame"][s] for r in runs])
    # 2 cores / CPU per frame: the frame rate if both cores were kept busy.
    row["bound"] = 2e3 / row["cpu_ms"] if row["cpu_ms"] > 0 else float("nan")
    return row


def print_table(rows):
    print("| setting | frames | frames/s (median) | CPU ms/frame, all threads + ffmpeg | 2-core bound | " +
          " | ".join(STAGES) + " | " + " | ".join("stall: " + n for n in STALL_NAMES) + " | load | runs |")
    print("|---" * (len(STAGES) + len(STALLS) + 7) + "|")
    for r in rows:
        stages = " | ".join(f"{r[s]:.1f}" if s in r else "–" for s in STAGES + STALLS)
        print(f"| {r['label']} | {r['frames']} | {r['fps']:.1f} | {r['cpu_ms']:.1f} | {r['bound']:.0f} | {stages} | "
              f"{r['load']:.1f} | {r['runs']} |")
    sys.stdout.flush()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--tangle", default="build/bin/tangle")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--qualities", default="draft,default,high")
    ap.add_argument("--baseline", help="an older tangle binary, run with its own settings")
    ap.add_argument("--fps", default="30")
    ap.add_argument("--threads", default="0", help="--render-threads")
    ap.add_argument("--record-ahead-mb", help="--record-ahead-mb (0: physics in lockstep with the renders)")
    ap.add_argument("--sweep", action="store_true")
    ap.add_argument("--pictures", type=int, metavar="FRAME")
    ap.add_argument("--out", default="docs")
    a = ap.parse_args()

    if a.pictures is not None:
        for q in ["draft", "default", "high"]:
            png = os.path.join(a.out, f"render-{q}.png")
            subprocess.run([a.tangle, "render", a.run_dir, "--frame", str(a.pictures), "--quality", q, "--out", png],
                           check=True)
        return

    rows = []
    if a.sweep:
        for label, knobs in SWEEP:
            runs = [run_once(a.tangle, a.run_dir, ["--fps", a.fps, "--render-threads", a.threads, "--quality", "default"] + knobs)
                    for _ in range(a.runs)]
            rows.append(summarize(label, runs))
            print_table(rows[-1:])
    else:
        if a.baseline:
            runs = [run_once(a.baseline, a.run_dir, ["--fps", a.fps], baseline=True) for _ in range(a.runs)]
            rows.append(summarize("baseline (" + a.baseline + ")", runs))
            print_table(rows[-1:])
        extra = ["--record-ahead-mb", a.record_ahead_mb] if a.record_ahead_mb is not None else []
        for q in a.qualities.split(","):
            runs = [run_once(a.tangle, a.run_dir, ["--fps", a.fps, "--render-threads", a.threads, "--quality", q] + extra)
                    for _ in range(a.runs)]
            rows.append(summarize(q, runs))
            print_table(rows[-1:])
    print()
    print_table(rows)


if __name__ == "__main__":
    main()
