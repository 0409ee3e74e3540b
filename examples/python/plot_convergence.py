"""Planner convergence: best epsilon against evaluations for a few algorithms, as a PNG.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/plot_convergence.py [--out convergence.png]
"""
import argparse

import matplotlib

matplotlib.use("Agg")  # headless: write the file, open no window
import matplotlib.pyplot as plt  # noqa: E402

import tactigrasp as tg  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--object", default="cup")
    parser.add_argument("--algorithms", default="LN_BOBYQA,LN_SBPLX,SA")
    parser.add_argument("--max-evaluations", type=int, default=150)
    parser.add_argument("--out", default="convergence.png")
    args = parser.parse_args()

    scene = tg.Scene(tg.load_hand("barrett_bh8_280"), tg.load_object(args.object))
    fig, ax = plt.subplots(figsize=(6, 4))
    for algorithm in args.algorithms.split(","):
        r = scene.plan(algorithm=algorithm, spread=2.5, max_evaluations=args.max_evaluations)
        t = r.trace  # evaluation, seconds, best energy, best epsilon
        # A step curve to the end of the budget: the best so far after each evaluation.
        x = list(t[:, 0]) + [r.evaluations]
        y = list(t[:, 3]) + [t[-1, 3] if len(t) else 0.0]
        ax.step(x, y, where="post", label=f"{algorithm} ({r.best[0].epsilon:.3f})" if r.best else algorithm)
        print(f"{algorithm}: {r.status}, {r.evaluations} evaluations, best epsilon "
              f"{r.best[0].epsilon if r.best else 0.0:.4f}")
    ax.set_xlabel("objective evaluations")
    ax.set_ylabel("best epsilon")
    ax.set_title(f"Planner convergence on the {args.object} (start: spread 2.5 rad)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
