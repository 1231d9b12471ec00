#!/usr/bin/env python3
"""PROFILING.md's opening plot: cost per particle-step against N, from the committed benchmark JSON.

Reads, from one results folder (default bench/results/epyc-zen5-2core_avx512/):
  neighbors.json  BM_RebuildPlusPairPassGathered: the sort plus one pass over every pair (ns per particle)
  step.json       BM_WcsphStep and BM_DfsphStep: a whole step (ns per particle-step) and the heap the
                  world holds per particle (bytes_per_particle)
and writes scaling.png (two panels, gnuplot): time per particle-step for the neighbour pass, WCSPH and
DFSPH on 1 and 2 threads, and bytes per particle for WCSPH and DFSPH. The minimum of the repetitions
(the `_min` rows) is plotted, as PROFILING.md's protocol asks.

Usage: tools/plot_scaling.py [RESULTS_DIR] [--out PNG] [--table]   (--table prints the figures as Markdown)
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile


def rows(path, pattern):
    """(name, N, threads, counters) of the _min aggregate rows whose name matches pattern."""
    with open(path) as f:
        data = json.load(f)
    out = []
    for b in data["benchmarks"]:
        name = b["name"]
        if not name.endswith("_min") or not re.match(pattern, name):
            continue
        n = int(re.search(r"N:(\d+)", name).group(1))
        t = int(re.search(r"threads:(\d+)", name).group(1))
        out.append((name.split("/")[0], n, t, b))
    return sorted(out, key=lambda r: (r[0], r[2], r[1]))


def series(results):
    """{label: [(N, ns per particle-step)]} and {label: [(N, bytes per particle)]}."""
    cost, memory = {}, {}
    for _, n, t, b in rows(os.path.join(results, "neighbors.json"), r"BM_RebuildPlusPairPassGathered/"):
        cost.setdefault(f"neighbour pass, {t} thread{'s' if t > 1 else ''}", []).append((n, b["per_particle"] * 1e9))
    for bench, n, t, b in rows(os.path.join(results, "step.json"), r"BM_(Wcsph|Dfsph)Step/"):
        solver = "WCSPH" if bench == "BM_WcsphStep" else "DFSPH"
        cost.setdefault(f"{solver} step, {t} thread{'s' if t > 1 else ''}", []).append((n, b["ns_per_particle_step"]))
        if t == 1 and "bytes_per_particle" in b:
            memory.setdefault(solver, []).append((n, b["bytes_per_particle"]))
    return cost, memory


def plot_command(tmp, prefix, curves):
    """A gnuplot `plot` of every curve ({label: [(x, y)]}), each written to a data file in tmp."""
    plots = []
    for k, (label, pts) in enumerate(sorted(curves.items())):
        path = os.path.join(tmp, f"{prefix}{k}.dat")
        with open(path, "w") as f:
            f.writelines(f"{n} {v}\n" for n, v in pts)
        plots.append(f"'{path}' using 1:2 with linespoints title '{label}'")
    return "plot " + ", ".join(plots)


def plot(cost, memory, out):
    with tempfile.TemporaryDirectory() as tmp:
        script = [
            "set terminal pngcairo size 1200,480 font ',10'",
            f"set output '{out}'",
            "set multiplot layout 1,2",
            "set logscale x",
            "set logscale y",
            "set grid",
            "set key top left",
            "set xlabel 'particles N'",
            "set ylabel 'ns per particle-step (min of repetitions)'",
            "set title 'Cost per particle-step'",
        ]
        script.append(plot_command(tmp, "c", cost))
        script += ["unset logscale y", "set yrange [0:*]", "set ylabel 'bytes per particle (heap)'",
                   "set title 'Memory per particle'"]
        if memory:
            script.append(plot_command(tmp, "m", memory))
        script.append("unset multiplot")
        subprocess.run(["gnuplot"], input="\n".join(script), text=True, check=True)


def table(cost, memory):
    ns = sorted({n for pts in cost.values() for n, _ in pts})
    print("| ns per particle-step | " + " | ".join(f"{n // 1000}k" if n < 1000000 else f"{n // 1000000}M" for n in ns) + " |")
    print("|---|" + "---:|" * len(ns))
    for label, pts in sorted(cost.items()):
        d = dict(pts)
        print(f"| {label} | " + " | ".join(f"{d[n]:.0f}" if n in d else "–" for n in ns) + " |")
    for label, pts in sorted(memory.items()):
        d = dict(pts)
        print(f"| {label}, bytes per particle | " + " | ".join(f"{d[n]:.0f}" if n in d else "–" for n in ns) + " |")


def main():
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", nargs="?", default=os.path.join(here, "bench/results/epyc-zen5-2core_avx512"))
    ap.add_argument("--out", default=None, help="PNG to write (default RESULTS/scaling.png)")
    ap.add_argument("--table", action="store_true", help="print the figures as a Markdown table")
    args = ap.parse_args()
    cost, memory = series(args.results)
    if not cost:
        print(f"{args.results}: no _min rows of the neighbour or step benchmarks", file=sys.stderr)
        return 2
    out = args.out or os.path.join(args.results, "scaling.png")
    plot(cost, memory, out)
    print(f"wrote {out}")
    if args.table:
        table(cost, memory)
    return 0


if __name__ == "__main__":
    sys.exit(main())
