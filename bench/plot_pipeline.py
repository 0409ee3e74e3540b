#!/usr/bin/env python3
"""Plots of `tactigrasp run` (the closed loop of Fig. 2).

usage: plot_pipeline.py RESULTS.json OUT_DIR
writes OUT_DIR/pipeline_scores.png (Fig. 18 style: mean lift-and-shake score per object
with and without adjustment, the paper's Table 4 scores as markers),
OUT_DIR/pipeline_adjustments.png (histogram of adjustments per trial, stacked by object)
and OUT_DIR/pipeline_timing.png (mean wall time per trial by pipeline stage).
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STATES = ["execute", "sense", "estimate", "query", "adjust", "explore", "lift", "give_up"]


def ci(x):
    return 0.0 if x is None or (isinstance(x, float) and math.isnan(x)) else x


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        r = json.load(f)
    out = sys.argv[2]
    objs = r["objects"]
    names = [o["name"] for o in objs] + ["overall"]
    rows = objs + [r["overall"]]

    fig, ax = plt.subplots(figsize=(8, 4))
    xs = range(len(names))
    w = 0.38
    ax.bar([x - w / 2 for x in xs], [o["score_with_adjustment"] for o in rows], w,
           yerr=[ci(o["ci95_with"]) for o in rows], label="with adjustment", color="tab:blue")
    ax.bar([x + w / 2 for x in xs], [o["score_without_adjustment"] for o in rows], w,
           yerr=[ci(o["ci95_without"]) for o in rows], label="without adjustment", color="tab:gray")
    px = [i for i, o in enumerate(objs) if "paper" in o]
    if px:
        ax.plot([x - w / 2 for x in px], [objs[i]["paper"]["score_with_adjustment"] for i in px], "k_",
                markersize=18, mew=2, label="paper, Table 4 (real robot)")
    ax.set_xticks(list(xs))
    ax.set_xticklabels(names, rotation=15)
    ax.set_ylim(0, 1.3)
    ax.set_ylabel("mean lift-and-shake score")
    ax.set_title(f"Scores, {r['overall']['grasps']} trials ({r['mode']} vs {r['baseline']})")
    ax.legend(loc="upper center", ncol=3, fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "pipeline_scores.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 3.5))
    bottom = [0] * len(r["overall"]["adjustment_histogram"])
    for o in objs:
        h = o["adjustment_histogram"]
        ax.bar(range(len(h)), h, bottom=bottom, label=o["name"])
        bottom = [b + v for b, v in zip(bottom, h)]
    ax.set_xlabel("adjustments in the trial")
    ax.set_ylabel("trials")
    ax.set_xticks(range(len(bottom)))
    ax.legend(fontsize=8)
    ax.set_title("Adjustments per trial")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "pipeline_adjustments.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 4))
    left = [0.0] * len(rows)
    cmap = plt.get_cmap("tab10")
    for k, s in enumerate(STATES):
        v = [o["stage_seconds"][s] for o in rows]
        ax.barh(names, v, left=left, color=cmap(k), label=s)
        left = [a + b for a, b in zip(left, v)]
    ax.set_xlabel("mean wall time per trial (s)")
    ax.invert_yaxis()
    ax.legend(fontsize=8, ncol=4, loc="lower right")
    ax.set_title("Time by stage")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "pipeline_timing.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
