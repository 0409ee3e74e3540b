#!/usr/bin/env python3
"""Plots of `tactigrasp experiment adjust` in the style of the paper's Figs. 13 and 14.

usage: plot_adjust.py ADJUST.json OUT_DIR
writes OUT_DIR/adjust_distance.png (Fig. 13: mean Eq. 6 distance to the nearest stable
grasp after the initial grasp and each adjustment) and OUT_DIR/adjust_stable.png
(Fig. 14: fraction of grasps with epsilon above the threshold), grouped by object.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def grouped(ax, names, series, ylabel, scale=1.0):
    steps = len(series[0])
    width = 0.8 / steps
    cmap = plt.get_cmap("viridis")
    for k in range(steps):
        xs = [i + (k - (steps - 1) / 2) * width for i in range(len(names))]
        ys = [(s[k] if s[k] is not None else float("nan")) * scale for s in series]
        label = "initial grasp" if k == 0 else f"after adjustment {k}"
        ax.bar(xs, ys, width, color=cmap(k / max(1, steps - 1)), label=label)
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels(names, rotation=15)
    ax.set_ylabel(ylabel)
    ax.grid(axis="y", alpha=0.3)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        r = json.load(f)
    out = sys.argv[2]
    names = list(r["objects"].keys()) + ["overall"]
    rows = [r["objects"][n] for n in names[:-1]] + [r["overall"]]
    n = r.get("trials_per_object", "?")

    fig, ax = plt.subplots(figsize=(9, 5))
    grouped(ax, names, [x["mean_distance"] for x in rows], "mean distance to nearest stable grasp (mm)", 1e3)
    ax.set_title(f"Distance to the nearest stable grasp (Eq. 6), {n} pose errors per object")
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=6)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "adjust_distance.png"), dpi=120)

    fig, ax = plt.subplots(figsize=(9, 5))
    grouped(ax, names, [x["fraction_stable"] for x in rows], f"fraction with epsilon > {r['stable_epsilon']}")
    ax.set_ylim(0, 1.05)
    ax.set_title(f"Stable grasps after each hand adjustment, {n} pose errors per object")
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=6)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "adjust_stable.png"), dpi=120)


if __name__ == "__main__":
    main()
