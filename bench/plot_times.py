#!/usr/bin/env python3
"""Box plots of total plan time per problem and strategy, from tangle-bench's results.csv.

    python3 bench/plot_times.py DIR/results.csv DIR/times    -> DIR/times.png, DIR/times.svg

Solved runs make the boxes (each run is also drawn as a dot); failed runs are counted in the
labels. One box per group (the csv's `group`: a built-in problem's key, or the family of scenario
files, i.e. their folder's name) and strategy; its SVG group has the id "box-<group>-<strategy>". Exit 3 when matplotlib is
missing (tangle-bench reports that and carries on).
"""
import csv
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:  # pragma: no cover - depends on the machine
    sys.stderr.write("plot_times.py: matplotlib is not installed (Debian: python3-matplotlib): %s\n" % e)
    sys.exit(3)

NAMES = {"takeout": "TakeOut", "flipreinsert": "FlipReinsert", "changehole": "ChangeHole", "centerhook": "CenterHook"}
COLOURS = {"lazy": "#4c72b0", "eager": "#dd8452"}


def main(csv_path, prefix):
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.stderr.write("plot_times.py: %s has no runs\n" % csv_path)
        return 1
    for r in rows:  # results.csv of older versions has no group column: one box per problem
        r["problem"] = r.get("group") or r["problem"]
    problems, strategies = [], []
    for r in rows:
        if r["problem"] not in problems:
            problems.append(r["problem"])
        if r["strategy"] not in strategies:
            strategies.append(r["strategy"])
    width = 0.8 / len(strategies)
    fig, ax = plt.subplots(figsize=(max(5.0, 2.2 * len(problems) * len(strategies) ** 0.5), 4.2))
    times_all = []
    for si, s in enumerate(strategies):
        for pi, p in enumerate(problems):
            mine = [r for r in rows if r["problem"] == p and r["strategy"] == s]
            if not mine:
                continue
            ok = [float(r["time_total"]) for r in mine if r["success"] == "1"]
            x = pi + (si - (len(strategies) - 1) / 2) * width
            if ok:
                times_all += ok
                b = ax.boxplot([ok], positions=[x], widths=width * 0.8, patch_artist=True, whis=(0, 100),
                               medianprops={"color": "black"})
                for part in b["boxes"]:
                    part.set_facecolor(COLOURS.get(s, "#999999"))
                    part.set_alpha(0.8)
                    part.set_gid("box-%s-%s" % (p, s))
                ax.plot([x] * len(ok), ok, ".", color="black", markersize=3, alpha=0.6)
            failed = len(mine) - len(ok)
            if failed:
                ax.annotate("%d failed" % failed, (x, 0), xycoords=("data", "axes fraction"),
                            xytext=(0, 3), textcoords="offset points", ha="center", fontsize=7, color="red")
    if times_all and max(times_all) / max(min(times_all), 1e-9) > 30:
        ax.set_yscale("log")
    ax.set_xticks(range(len(problems)))
    ax.set_xticklabels([NAMES.get(p, p) for p in problems])
    ax.set_xlim(-0.6, len(problems) - 0.4)
    ax.set_ylabel("total plan time (s)")
    runs = max(sum(1 for r in rows if r["problem"] == p and r["strategy"] == s) for p in problems for s in strategies)
    ax.set_title("tangle solve: total plan time, %d run(s) per box (solved runs)" % runs, fontsize=10)
    handles = [matplotlib.patches.Patch(facecolor=COLOURS.get(s, "#999999"), alpha=0.8, label=s) for s in strategies]
    ax.legend(handles=handles, title="strategy", fontsize=8, title_fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    plt.rcParams["svg.hashsalt"] = "tangle-bench"  # stable ids: the same data gives the same SVG
    fig.savefig(prefix + ".png", dpi=130)
    fig.savefig(prefix + ".svg", metadata={"Date": None})
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.stderr.write("usage: plot_times.py RESULTS.csv OUT_PREFIX\n")
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2]))
