"""Score a mesh from a file: grasp it from evenly spread directions and rank them by epsilon.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/score_mesh.py MESH [--scale-to 0.12] [--directions 16]

Without MESH it scores the shipped mug. Grasps run in parallel (Scene.grasp_batch).
"""
import argparse
import os

import numpy as np

import tactigrasp as tg


def fibonacci_directions(n: int) -> np.ndarray:
    """n unit vectors spread evenly over the upper hemisphere and the equator."""
    i = np.arange(n) + 0.5
    z = 0.8 * i / n  # up to 53 deg above the horizon: the palm stays clear of the base
    phi = i * np.pi * (3 - np.sqrt(5))
    r = np.sqrt(1 - z**2)
    return np.column_stack([r * np.cos(phi), r * np.sin(phi), z])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mesh", nargs="?", default=os.path.join(tg.data_dir(), "models", "objects", "mug.off"))
    parser.add_argument("--scale-to", type=float, default=None, help="largest bounding-box side, m")
    parser.add_argument("--directions", type=int, default=16)
    args = parser.parse_args()

    hand = tg.load_hand("barrett_bh8_280")
    obj = tg.load_object(args.mesh, scale_to=args.scale_to)
    scene = tg.Scene(hand, obj)
    dirs = fibonacci_directions(args.directions)
    grasps = scene.grasp_batch(dirs, threads=2)
    rows = []
    for d, g in zip(dirs, grasps):
        q = scene.quality(g)
        rows.append((q.epsilon, q.volume or 0.0, g.status, d, len(g.contacts)))
    rows.sort(key=lambda r: -r[0])
    print(f"{obj.name}: {len(obj.faces)} triangles, {obj.mass:.3f} kg; {len(rows)} grasps, best first")
    print(f"{'direction':>22} {'status':>8} {'contacts':>8} {'epsilon':>8} {'volume':>8}")
    for eps, vol, status, d, n in rows:
        print(f"{np.array2string(d, precision=2, suppress_small=True):>22} {status:>8} {n:8d} {eps:8.4f} {vol:8.4f}")


if __name__ == "__main__":
    main()
