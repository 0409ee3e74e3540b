#!/usr/bin/env python3
"""Success-versus-evaluations curves of `tactigrasp bench planners` and the pooled
evaluation ratio of simulated annealing to each NLopt algorithm at equal success.

usage: bench/plot_success_curves.py DIR [--out docs/figures] [--name planner_success]
       [--bootstrap 2000] [--seed 1]

Reads DIR/curves.csv (success fraction and its 95 % Wilson band at each evaluation count,
per problem, algorithm and curve target, written by the benchmark) and DIR/traces.csv
(for the time to target). Writes OUT/NAME_evaluations.png (a column pooled over the
problems, then one per problem; one row per target; SA, RANDOM and the best NLopt algorithm
with their 95 % Wilson band, the others as thin lines), OUT/NAME_seconds.png (the same
against the seconds to the target) and prints a JSON report (also DIR/success_ratios.json):

  evaluations_at(A, s): the smallest evaluation count at which the success fraction of A,
      pooled over the problems (every run counts once), reaches s;
  ratio(A) = evaluations_at(SA, s*) / evaluations_at(A, s*), at s* = the lower of the two
      algorithms' final pooled success fractions (equal success: the highest level both
      reach);
  its 95 % interval: percentile bootstrap over the seeds (each problem's repeats drawn
      with replacement, the same draw for every algorithm: repeat r has the same start for
      all); "best NLopt" picks the algorithm of highest ratio inside every bootstrap draw,
      so the interval includes the choice.
"""
import argparse
import csv
import json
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


def first_hits(traces, target):
    """(problem, algorithm) -> {repeat: (evaluation, seconds)} of the first best epsilon >= target."""
    hits = defaultdict(dict)
    for t in traces:
        if t["mode"] != "cold" or float(t["best_epsilon"]) < target:
            continue
        key, rep = (t["problem"], t["algorithm"]), int(t["repeat"])
        if rep not in hits[key]:
            hits[key][rep] = (int(t["evaluation"]), float(t["seconds"]))
    return hits


def evaluations_at(first, success):
    """Smallest count at which a fraction `success` of the runs (first-hit counts, inf:
    never) has hit; inf if never."""
    f = np.sort(first)
    k = max(1, math.ceil(success * len(f) - 1e-9))
    return f[k - 1] if success > 0 else 0.0


def ratio_at_equal_success(sa, alg):
    s = min(np.mean(np.isfinite(sa)), np.mean(np.isfinite(alg)))
    if s <= 0:
        return float("nan"), 0.0
    return evaluations_at(sa, s) / evaluations_at(alg, s), s


def wilson(k, n, z=1.959963984540054):
    p, z2n = k / n, z * z / n
    c, h = (p + z2n / 2) / (1 + z2n), z / (1 + z2n) * math.sqrt(p * (1 - p) / n + z2n / (4 * n))
    return max(0.0, c - h), min(1.0, c + h)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--out", default="docs/figures")
    ap.add_argument("--name", default="planner_success")
    ap.add_argument("--bootstrap", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()

    curves = [c for c in load(os.path.join(args.dir, "curves.csv")) if c["mode"] == "cold"]
    runs = [r for r in load(os.path.join(args.dir, "runs.csv")) if r["mode"] == "cold"]
    traces = load(os.path.join(args.dir, "traces.csv"))
    problems = list(dict.fromkeys(c["problem"] for c in curves))
    algorithms = list(dict.fromkeys(c["algorithm"] for c in curves))
    targets = sorted({float(c["target_epsilon"]) for c in curves})
    repeats = sorted({int(r["repeat"]) for r in runs})
    budget = max(int(c["evaluations"]) for c in curves)
    colours = {a: plt.cm.tab10(i % 10) for i, a in enumerate(a for a in algorithms if a not in ("SA", "RANDOM"))}
    colours.update({"SA": "black", "RANDOM": plt.cm.tab10(9)})  # the baselines stand apart

    by = defaultdict(list)
    for c in curves:
        by[(c["problem"], c["algorithm"], float(c["target_epsilon"]))].append(c)
    hits = {t: first_hits(traces, t) for t in targets}
    n = len(repeats)

    # Pooled ratios with their bootstrap intervals, per target.
    rng = np.random.default_rng(args.seed)
    nlopt = [a for a in algorithms if a[:3] in ("LN_", "GN_")]
    report = {"dir": args.dir, "problems": problems, "repeats": n, "budget": budget, "bootstrap": args.bootstrap,
              "targets": []}
    for t in targets:
        # first[a][problem index, repeat index]: the first-hit evaluation, inf if never.
        first = {a: np.full((len(problems), n), np.inf) for a in algorithms}
        seconds = {a: np.full((len(problems), n), np.inf) for a in algorithms}
        for a in algorithms:
            for pi, p in enumerate(problems):
                for r, (e, s) in hits[t][(p, a)].items():
                    first[a][pi, repeats.index(r)] = e
                    seconds[a][pi, repeats.index(r)] = s
        entry = {"target_epsilon": t, "algorithms": {}}
        for a in algorithms:
            f = first[a].ravel()
            entry["algorithms"][a] = {
                "final_success": float(np.mean(np.isfinite(f))),
                "median_evaluations": float(np.median(f)) if np.median(f) < np.inf else None,
                "median_seconds": float(np.median(seconds[a].ravel())) if np.median(f) < np.inf else None,
            }
        if "SA" in algorithms and nlopt:
            draws = {a: [] for a in nlopt}
            best = []
            for _ in range(args.bootstrap):
                idx = rng.integers(0, n, size=(len(problems), n))
                pick = lambda m: np.take_along_axis(m, idx, axis=1).ravel()  # noqa: E731
                sa = pick(first["SA"])
                rs = {a: ratio_at_equal_success(sa, pick(first[a]))[0] for a in nlopt}
                for a in nlopt:
                    draws[a].append(rs[a])
                best.append(max(rs.values(), key=lambda v: -np.inf if math.isnan(v) else v))
            sa = first["SA"].ravel()
            for a in nlopt:
                r, s = ratio_at_equal_success(sa, first[a].ravel())
                d = np.array(draws[a], dtype=float)
                d = d[np.isfinite(d)]
                entry["algorithms"][a].update({
                    "sa_ratio": None if math.isnan(r) else r, "at_success": s,
                    "sa_ratio_95": [float(np.percentile(d, 2.5)), float(np.percentile(d, 97.5))] if len(d) else None})
            top = max(nlopt, key=lambda a: entry["algorithms"][a]["sa_ratio"] or -1)
            b = np.array(best, dtype=float)
            b = b[np.isfinite(b)]
            entry["best_nlopt"] = {"algorithm": top, "sa_ratio": entry["algorithms"][top]["sa_ratio"],
                                   "at_success": entry["algorithms"][top]["at_success"],
                                   "sa_ratio_95_with_choice": [float(np.percentile(b, 2.5)),
                                                               float(np.percentile(b, 97.5))] if len(b) else None}
        report["targets"].append(entry)
    # Figures: a "pooled" column, then one per problem; one row per target. SA, RANDOM and
    # the best NLopt algorithm of the row carry their 95 % band, the others are thin lines.
    def draw(name, xlabel, series):
        """series(problem or None, algorithm, target) -> (x, successes) step points."""
        cols = [None] + problems
        fig, axes = plt.subplots(len(targets), len(cols), figsize=(3.0 * len(cols), 2.7 * len(targets)),
                                 squeeze=False, sharex=True, sharey=True)
        for i, entry in enumerate(report["targets"]):
            t = entry["target_epsilon"]
            banded = {"SA", "RANDOM", entry.get("best_nlopt", {}).get("algorithm")}
            for j, p in enumerate(cols):
                ax = axes[i][j]
                runs_here = n * (len(problems) if p is None else 1)
                for a in algorithms:
                    x, k = series(p, a, t)
                    if len(x) == 0:
                        continue
                    wide = a in banded
                    ax.step(x, np.asarray(k) / runs_here, where="post", color=colours[a], lw=1.6 if wide else 0.7,
                            alpha=1.0 if wide else 0.6, label=a)
                    if wide:
                        lo, hi = zip(*(wilson(int(v), runs_here) for v in k))
                        ax.fill_between(x, lo, hi, step="post", color=colours[a], alpha=0.15, lw=0)
                ax.set_xscale("log")
                ax.set_ylim(0, 1)
                ax.set_title(f"{'pooled' if p is None else p}, eps >= {t:g}", fontsize=9)
                if i == len(targets) - 1:
                    ax.set_xlabel(xlabel)
                if j == 0:
                    ax.set_ylabel("success fraction")
        axes[0][0].legend(fontsize=6, loc="upper left")
        fig.tight_layout()
        os.makedirs(args.out, exist_ok=True)
        fig.savefig(os.path.join(args.out, f"{args.name}_{name}.png"), dpi=110)
        plt.close(fig)

    def hit_steps(p, a, t, which):
        values = sorted(v[which] for q in ([p] if p else problems) for v in hits[t][(q, a)].values())
        return values, np.arange(1, len(values) + 1)

    def curve_steps(p, a, t):
        if p is None:  # pooled from the first hits: same runs, same counts as curves.csv
            x, k = hit_steps(p, a, t, 0)
            return [1] + x + [budget], [0] + list(k) + [len(x)]
        pts = by[(p, a, t)]
        return [int(c["evaluations"]) for c in pts], [int(c["successes"]) for c in pts]

    draw("evaluations", "evaluations", curve_steps)
    draw("seconds", "seconds to target (one thread)", lambda p, a, t: hit_steps(p, a, t, 1))

    text = json.dumps(report, indent=2)
    with open(os.path.join(args.dir, "success_ratios.json"), "w") as f:
        f.write(text + "\n")
    print(text)


if __name__ == "__main__":
    main()
