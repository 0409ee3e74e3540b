#!/usr/bin/env python3
"""Plot lift score against static grasp quality.

Reads the CSV written by `tactigrasp experiment lift-vs-quality` and writes a PNG with two
panels, score vs epsilon and score vs volume: every grasp as a point (score jittered
vertically so the three levels 0, 0.5, 1 do not overprint), plus a box per score level
and the thresholds of the static prediction (epsilon > 0.07, volume > 0.1).

    python3 bench/plot_lift_vs_quality.py bench/figures/lift_vs_quality.csv \
        bench/figures/lift_vs_quality.png
"""
import argparse
import csv
import random

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv", help="lift_vs_quality.csv")
    ap.add_argument("png", help="output PNG")
    ap.add_argument("--epsilon-threshold", type=float, default=0.07)
    ap.add_argument("--volume-threshold", type=float, default=0.1)
    ap.add_argument("--seed", type=int, default=1, help="jitter seed")
    args = ap.parse_args()

    with open(args.csv, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{args.csv}: no grasps")
    objects = sorted({r["object"] for r in rows})
    colours = dict(zip(objects, plt.get_cmap("tab10").colors))
    levels = [0.0, 0.5, 1.0]
    rng = random.Random(args.seed)

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8), constrained_layout=True)
    for ax, key, threshold, label in (
        (axes[0], "epsilon", args.epsilon_threshold, "epsilon (L1, point contacts, mu 1)"),
        (axes[1], "volume", args.volume_threshold, "GWS volume"),
    ):
        for obj in objects:
            xs = [float(r[key]) for r in rows if r["object"] == obj]
            ys = [float(r["score"]) + rng.uniform(-0.08, 0.08) for r in rows if r["object"] == obj]
            ax.scatter(xs, ys, s=10, alpha=0.55, color=colours[obj], label=obj)
        groups = [[float(r[key]) for r in rows if float(r["score"]) == s] for s in levels]
        present = [(g, s) for g, s in zip(groups, levels) if g]
        ax.boxplot([g for g, _ in present], positions=[s for _, s in present], vert=False, widths=0.12,
                   showfliers=False, manage_ticks=False,
                   medianprops={"color": "black"}, boxprops={"color": "black"})
        for g, s in present:
            ax.plot(sum(g) / len(g), s, marker="D", color="black", ms=5)
        ax.axvline(threshold, color="grey", ls="--", lw=1)
        ax.set_xlabel(label)
        ax.set_ylabel("lift score (jittered)")
        ax.set_yticks(levels)
        ax.set_ylim(-0.2, 1.2)
        counts = ", ".join(f"{s:g}: {len(g)}" for g, s in zip(groups, levels))
        ax.set_title(f"score vs {key} ({len(rows)} grasps; {counts})", fontsize=10)
    axes[0].legend(fontsize=8, loc="center right")
    fig.suptitle("Barrett grasps on the paper's five objects: dynamic lift score vs static quality "
                 "(box: quartiles, diamond: mean)", fontsize=11)
    fig.savefig(args.png, dpi=120)


if __name__ == "__main__":
    main()
