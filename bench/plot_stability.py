#!/usr/bin/env python3
"""Per-family accuracy and false-positive rate of the stability classifier (like Fig. 7 of
Dang & Allen 2014), from the JSON of `tactigrasp stability eval --json`.

    tactigrasp stability eval --model models/stability --data D.sqlite --json > eval.json
    python3 bench/plot_stability.py eval.json bench/figures/stability_by_family.png
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    if len(argv) != 3:
        sys.exit("usage: plot_stability.py EVAL.json OUT.png")
    with open(argv[1]) as f:
        ev = json.load(f)
    fams = sorted(ev["per_family"])
    acc = [100 * ev["per_family"][k]["accuracy"] for k in fams]
    fpr = [100 * ev["per_family"][k]["false_positive_rate"] for k in fams]
    fams.append("all")
    acc.append(100 * ev["accuracy"])
    fpr.append(100 * ev["false_positive_rate"])
    x = range(len(fams))
    fig, ax = plt.subplots(figsize=(max(8, 0.55 * len(fams)), 4.2))
    w = 0.4
    ax.bar([i - w / 2 for i in x], acc, w, label="accuracy", color="#4477aa")
    ax.bar([i + w / 2 for i in x], fpr, w, label="false-positive rate", color="#ee6677")
    ax.axhline(81.0, color="#4477aa", ls="--", lw=0.8, label="paper: accuracy 81.0 %")
    ax.axhline(8.6, color="#ee6677", ls="--", lw=0.8, label="paper: FPR 8.6 %")
    ax.set_xticks(list(x))
    ax.set_xticklabels(fams, rotation=45, ha="right")
    ax.set_ylabel("%")
    ax.set_ylim(0, 115)
    split = ev.get("split") or {}
    ax.set_title("Grasp stability by object family (%s, %s split, %d grasps)"
                 % (ev.get("subset", ""), split.get("kind", "?"), ev["grasps"]))
    ax.legend(loc="upper center", ncol=4, fontsize=8)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=120)


if __name__ == "__main__":
    main(sys.argv)
