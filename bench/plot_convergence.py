#!/usr/bin/env python3
"""Convergence plots of `tactigrasp bench planners`: best epsilon so far against
evaluations and against time, median and inter-quartile band over the seeded repeats,
one panel per problem (cold runs), one line per algorithm.

usage: bench/plot_convergence.py DIR [--out bench/figures] [--mode cold|warm]
Writes OUT/planner_convergence_<mode>_evaluations.png and ..._seconds.png.
A run that stopped (target reached or budget spent) keeps its last best value.
"""
import argparse
import csv
import math
import os
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def step_curves(traces, key, grid):
    """Best epsilon of each run at each grid value (0 before its first evaluation)."""
    out = []
    for pts in traces:
        xs = np.array([float(p[key]) for p in pts])
        ys = np.array([float(p["best_epsilon"]) for p in pts])
        idx = np.searchsorted(xs, grid, side="right") - 1
        out.append(np.where(idx >= 0, ys[np.clip(idx, 0, None)], 0.0))
    return np.array(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "figures"))
    ap.add_argument("--mode", default="cold", choices=["cold", "warm"])
    ap.add_argument("--target", type=float, default=0.1)
    a = ap.parse_args()
    rows = [r for r in load(os.path.join(a.dir, "traces.csv")) if r["mode"] == a.mode]
    runs = defaultdict(list)  # (problem, algorithm, repeat) -> trace points
    for r in rows:
        runs[(r["problem"], r["algorithm"], r["repeat"])].append(r)
    problems = list(dict.fromkeys(k[0] for k in runs))
    algorithms = list(dict.fromkeys(k[1] for k in runs))
    if not problems:
        raise SystemExit(f"no {a.mode} runs in {a.dir}/traces.csv")
    os.makedirs(a.out, exist_ok=True)
    cmap = plt.get_cmap("tab20")
    for key, label, scale in (("evaluation", "evaluations", "log"), ("seconds", "seconds", "log")):
        values = [float(r[key]) for r in rows if float(r[key]) > 0]
        lo, hi = max(min(values), 1e-4), max(values)
        grid = np.logspace(math.log10(lo), math.log10(hi), 200) if key == "seconds" else np.unique(
            np.logspace(0, math.log10(hi), 200).round())
        cols = 3
        nrows = math.ceil(len(problems) / cols)
        fig, axes = plt.subplots(nrows, cols, figsize=(5 * cols, 3.6 * nrows), squeeze=False)
        for i, prob in enumerate(problems):
            ax = axes[i // cols][i % cols]
            for j, alg in enumerate(algorithms):
                traces = [runs[k] for k in runs if k[0] == prob and k[1] == alg]
                if not traces:
                    continue
                c = step_curves(traces, key, grid)
                q1, med, q3 = np.percentile(c, [25, 50, 75], axis=0)
                color = cmap(j % 20)
                ax.plot(grid, med, color=color, label=alg, lw=1.4)
                ax.fill_between(grid, q1, q3, color=color, alpha=0.15)
            ax.axhline(a.target, color="k", ls=":", lw=0.8)
            ax.set_xscale(scale)
            ax.set_title(f"{prob} ({a.mode})")
            ax.set_xlabel(label)
            ax.set_ylabel("best epsilon so far")
        for k in range(len(problems), nrows * cols):
            axes[k // cols][k % cols].axis("off")
        axes[0][0].legend(fontsize=7, ncol=2)
        fig.tight_layout()
        path = os.path.join(a.out, f"planner_convergence_{a.mode}_{label}.png")
        fig.savefig(path, dpi=90)
        print("wrote", path)


if __name__ == "__main__":
    main()
