"""Plan a grasp from a poor start, write its grasp file, and replay it.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/plan_and_replay.py [--object box] [--out G.yaml]

The grasp file is the one `tactigrasp quality --object box --grasp G.yaml` replays: the
replayed epsilon equals the planned one.
"""
import argparse

import tactigrasp as tg


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--object", default="box")
    parser.add_argument("--out", default="G.yaml")
    parser.add_argument("--max-evaluations", type=int, default=200)
    args = parser.parse_args()

    scene = tg.Scene(tg.load_hand("barrett_bh8_280"), tg.load_object(args.object))
    start = scene.grasp(spread=3.0)  # the fingers spread wide: no force closure
    print(f"start: {start.status}, epsilon {scene.quality(start).epsilon:.6g}")
    result = scene.plan(spread=3.0, max_evaluations=args.max_evaluations, target_epsilon=0.1)
    print(f"plan: {result.status}, {result.evaluations} evaluations in {result.seconds:.3f} s")
    if not result.best:
        raise SystemExit("no force-closure grasp found")
    best = result.best[0]
    with open(args.out, "w") as f:
        f.write(best.to_yaml())
    replay = scene.grasp(grasp_file=args.out)
    q = scene.quality(replay)
    print(f"planned epsilon {best.epsilon:.6g}, replayed from {args.out}: epsilon {q.epsilon:.6g}, "
          f"volume {q.volume:.6g}, links {', '.join(replay.links_in_contact)}")
    print(f"replay with: tactigrasp quality --object {args.object} --grasp {args.out}")


if __name__ == "__main__":
    main()
