"""Scores against the size of the pose error, (a)-(d) of the robust-planning comparison.

Usage: plot_error_size.py OUT SCALE... (the folders OUT/{nominal,robust}-SCALE of
bench/error_size_sweep.sh). Writes OUT/error_size.csv (one row per scale and pipeline: mean
score over every trial, its 95 % normal interval, trials) and OUT/error_size.png.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PIPELINES = [("a", "conventional, nominal plan", "nominal", "baseline_score"),
             ("b", "conventional, robust plan", "robust", "baseline_score"),
             ("c", "tactile loop, nominal plan", "nominal", "score"),
             ("d", "tactile loop, robust plan", "robust", "score")]


def mean_ci(xs):
    n = len(xs)
    m = sum(xs) / n
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1)) if n > 1 else float("nan")
    return m, 1.96 * sd / math.sqrt(n), n


def main():
    out, scales = sys.argv[1], sys.argv[2:]
    rows = []
    for s in scales:
        trials = {db: list(csv.DictReader(open(os.path.join(out, f"{db}-{s}", "trials.csv"))))
                  for db in ("nominal", "robust")}
        for key, label, db, column in PIPELINES:
            m, ci, n = mean_ci([float(t[column]) for t in trials[db]])
            rows.append({"scale": float(s), "pipeline": key, "label": label, "score": m, "ci95": ci, "trials": n})
    with open(os.path.join(out, "error_size.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for key, label, _, _ in PIPELINES:
        r = [x for x in rows if x["pipeline"] == key]
        ax.errorbar([x["scale"] for x in r], [x["score"] for x in r], yerr=[x["ci95"] for x in r], marker="o",
                    capsize=3, label=f"({key}) {label}")
    ax.set_xlabel("pose error, times the paper's range (±30 mm, ±20°)")
    ax.set_ylabel("mean lift score (paper's five objects)")
    ax.set_ylim(0, 1.05)
    ax.grid(alpha=0.3)
    ax.legend(loc="lower left", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "error_size.png"), dpi=120)
    for x in rows:
        print(f"{x['scale']:g}\t{x['pipeline']}\t{x['score']:.3f} ± {x['ci95']:.3f}\t{x['trials']}")


if __name__ == "__main__":
    main()
