#!/usr/bin/env python3
"""The project's layers, read from CMake itself: `cmake --graphviz` for the target graph and
compile_commands.json for which files each target compiles (a scratch configure, nothing built).

  scripts/layers.py check            every #include "..." of sim/ plan/ exec/ planner/ modelgen/
                                     render/ apps/ bench/ goes to a file of its own target or of a
                                     target it links (directly or not); exit 1 naming each one
                                     that does not. The link check in CMakeLists.txt catches calls,
                                     this catches headers used against the order.
  scripts/layers.py graph [--out docs/layers.png]
                                     draws the targets as floors (each above all it links), one
                                     box per target with its folders, arrows to what it uses.

Both take --source DIR (default: this script's tree) and --dot FILE --compile-commands FILE to
use an existing configure instead of a scratch one.
"""
import argparse
import collections
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

CHECKED = ["sim", "plan", "exec", "planner", "modelgen", "render", "apps", "bench"]
SKIPPED_TARGETS = re.compile(r"^layer_check_")  # the link checks themselves


def configure(cmake, source, scratch):
    """A configure-only build tree in `scratch`: its target graph and compile commands."""
    dot = os.path.join(scratch, "targets.dot")
    cmd = [cmake, "-S", source, "-B", scratch, "-DBUILD_TESTING=OFF", "--graphviz=" + dot]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        sys.exit("layers: cmake failed:\n" + r.stdout[-2000:])
    return dot, os.path.join(scratch, "compile_commands.json")


def read_graph(dot):
    """{target: set(direct dependencies)} for the project's own targets, and their kinds."""
    label, shape, edges = {}, {}, collections.defaultdict(set)
    with open(dot) as f:
        for line in f:
            m = re.match(r'\s*"(node\d+)" \[ label = "([^"]+)", shape = (\w+) \];', line)
            if m:
                label[m.group(1)] = m.group(2)
                shape[m.group(2)] = m.group(3)
                continue
            m = re.match(r'\s*"(node\d+)" -> "(node\d+)"', line)
            if m:
                edges[m.group(1)].add(m.group(2))
    ours = {n for n in label.values() if not SKIPPED_TARGETS.match(n) and
            (n.startswith("tangle") or n.startswith("bench_"))}
    graph = {t: set() for t in ours}
    for a, bs in edges.items():
        if label[a] in ours:
            graph[label[a]] |= {label[b] for b in bs if label[b] in ours}
    return graph, {t: shape[t] for t in ours}


def read_sources(compile_commands, source):
    """{source file relative to the tree: set(targets that compile it)}"""
    with open(compile_commands) as f:
        entries = json.load(f)
    out = collections.defaultdict(set)
    for e in entries:
        m = re.search(r"CMakeFiles/([^/]+)\.dir/", e.get("output", "") or e["command"])
        if not m:
            continue
        rel = os.path.relpath(os.path.join(e["directory"], e["file"]), source)
        if not rel.startswith(".."):
            out[rel].add(m.group(1))
    return out


def reachable(graph, start):
    seen, todo = set(), [start]
    while todo:
        for d in graph.get(todo.pop(), ()):
            if d not in seen:
                seen.add(d)
                todo.append(d)
    return seen


def owners(path, sources, folder_targets):
    """Targets a file belongs to: its own for a compiled file, its .cpp's for a header, else its
    folder's library (or all of the folder's targets when it has no single library)."""
    if path in sources:
        return sources[path]
    stem = os.path.splitext(path)[0] + ".cpp"
    if stem in sources:
        return sources[stem]
    return folder_targets.get(os.path.dirname(path), set())


def check(source, graph, sources):
    folder_targets = collections.defaultdict(set)
    for path, targets in sources.items():
        folder_targets[os.path.dirname(path)] |= targets
    libs = {t for t in graph if not t.startswith("bench_") and t not in ("tangle", "tangle_bench")}
    for folder, targets in folder_targets.items():
        only_libs = targets & libs
        if len(only_libs) == 1:
            folder_targets[folder] = only_libs
    bad, files = [], 0
    for top in CHECKED:
        for dirpath, _, names in os.walk(os.path.join(source, top)):
            for name in sorted(names):
                if not name.endswith((".cpp", ".hpp")):
                    continue
                path = os.path.relpath(os.path.join(dirpath, name), source)
                mine = owners(path, sources, folder_targets)
                if not mine:
                    continue  # not compiled in this configuration (e.g. the fuzz targets)
                files += 1
                allowed = set(mine)
                for t in mine:
                    allowed |= reachable(graph, t)
                with open(os.path.join(source, path)) as f:
                    for lineno, line in enumerate(f, 1):
                        m = re.match(r'\s*#include "([^"]+)"', line)
                        if not m or not os.path.exists(os.path.join(source, m.group(1))):
                            continue
                        theirs = owners(m.group(1), sources, folder_targets)
                        if theirs and not theirs & allowed:
                            bad.append(f"{path}:{lineno}: includes {m.group(1)} ({', '.join(sorted(theirs))}), "
                                       f"which {', '.join(sorted(mine))} does not link")
    for b in bad:
        print(b)
    print(f"layers: {files} files, {len(bad)} includes against the target graph")
    return 1 if bad else 0


def floors(graph):
    """Floor of each target: 0 for what links nothing of ours, else 1 + the highest below it."""
    memo = {}

    def floor(t):
        if t not in memo:
            memo[t] = 1 + max((floor(d) for d in graph[t]), default=-1)
        return memo[t]

    return {t: floor(t) for t in graph}


def reduced(graph):
    """The edges no longer path implies (what the picture draws)."""
    out = {}
    for t, deps in graph.items():
        implied = set()
        for d in deps:
            implied |= reachable(graph, d)
        out[t] = deps - implied
    return out


def split_runs(graph, kinds):
    """Edges to a program are not links (a program cannot be linked): add_dependencies of a
    program that runs it (tangle-bench runs tangle and bench_ring)."""
    links = {t: {d for d in deps if kinds[d] != "egg"} for t, deps in graph.items()}
    runs = {t: {d for d in deps if kinds[d] == "egg"} for t, deps in graph.items()}
    return links, runs


def draw(graph, kinds, sources, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import FancyBboxPatch

    graph = {t: d for t, d in graph.items() if kinds[t] != "pentagon"}  # interface bundles
    graph = {t: d & set(graph) for t, d in graph.items()}
    folders = collections.defaultdict(set)
    for path, targets in sources.items():
        for t in targets:
            folders[t].add(os.path.dirname(path) or ".")
    level = floors(graph)
    rows = collections.defaultdict(list)
    for t in sorted(graph):
        rows[level[t]].append(t)
    width = max(len(r) for r in rows.values())
    fig, ax = plt.subplots(figsize=(2.6 * width + 1, 1.5 * len(rows) + 1))
    # Bottom-up, each floor ordered by where what it links sits (fewer crossing arrows).
    pos = {}
    for y in sorted(rows):
        row = rows[y]
        if y > 0:
            def centre(t):
                xs = [pos[d][0] for d in graph[t] if d in pos]
                return sum(xs) / len(xs) if xs else 0.0
            row.sort(key=lambda t: (centre(t), t))
        for i, t in enumerate(row):
            pos[t] = ((i + 0.5) * width / len(row) * 2.6, y * 1.5)
    links, runs = split_runs(graph, kinds)
    for style, edges in (("-", reduced(links)), ("--", runs)):
        for t, deps in edges.items():
            for d in deps:
                (x0, y0), (x1, y1) = pos[t], pos[d]
                ax.annotate("", xy=(x1, y1 + 0.32), xytext=(x0, y0 - 0.32),
                            arrowprops=dict(arrowstyle="->", color="#555555", lw=0.9, ls=style, shrinkA=0,
                                            shrinkB=0))
    for t, (x, y) in pos.items():
        exe = kinds[t] == "egg"
        ax.add_patch(FancyBboxPatch((x - 1.15, y - 0.32), 2.3, 0.64, boxstyle="round,pad=0.02",
                                    fc="#fde9c9" if exe else "#d9e8f5", ec="#333333", lw=0.8))
        where = ", ".join(sorted(folders[t])) or "-"
        ax.text(x, y + 0.09, t, ha="center", va="center", fontsize=8.5, weight="bold")
        ax.text(x, y - 0.15, where if len(where) < 34 else where[:31] + "...", ha="center", va="center",
                fontsize=6.8, color="#333333")
    ax.set_xlim(-0.2, width * 2.6 + 0.2)
    ax.set_ylim(-0.7, 1.5 * (len(rows) - 1) + 0.7)
    ax.axis("off")
    ax.set_title("tangle's CMake targets by floor, from `cmake --graphviz` (scripts/layers.py graph)\n"
                 "blue: libraries, orange: programs; an arrow: links (what the target below it links is implied), dashed: runs", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"layers: {len(graph)} targets on {len(rows)} floors -> {out}")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("what", choices=["check", "graph"])
    p.add_argument("--source", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    p.add_argument("--cmake", default="cmake")
    p.add_argument("--dot")
    p.add_argument("--compile-commands")
    p.add_argument("--out", default="docs/layers.png")
    a = p.parse_args()
    source = os.path.abspath(a.source)
    scratch = None
    if not (a.dot and a.compile_commands):
        scratch = tempfile.mkdtemp(prefix="tangle-layers-")
        a.dot, a.compile_commands = configure(a.cmake, source, scratch)
    try:
        graph, kinds = read_graph(a.dot)
        sources = read_sources(a.compile_commands, source)
        if a.what == "check":
            return check(source, graph, sources)
        draw(graph, kinds, sources, a.out)
        return 0
    finally:
        if scratch:
            shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
