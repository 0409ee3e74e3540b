"""The tactile frame of a grasp as an image: each pad's cells at their places, coloured by force.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/tactile_image.py [--object snapple_bottle] [--out tactile.png]
"""
import argparse

import matplotlib

matplotlib.use("Agg")  # headless: write the file, open no window
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import tactigrasp as tg  # noqa: E402


def pad_coordinates(poses: np.ndarray) -> np.ndarray:
    """Cell centres (mm) in the plane of the pad's first cell: its x and y axes."""
    R0, p0 = poses[0, :3, :3], poses[0, :3, 3]
    return 1e3 * ((poses[:, :3, 3] - p0) @ R0)[:, :2]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--object", default="snapple_bottle")
    parser.add_argument("--out", default="tactile.png")
    args = parser.parse_args()

    hand = tg.load_hand("barrett_bh8_280")
    scene = tg.Scene(hand, tg.load_object(args.object))
    grasp = scene.grasp(approach_dir=(1, 0, 0))
    forces = grasp.tactile  # one reading per cell, N
    pads, poses = hand.cell_pads, hand.cell_poses
    fig, axes = plt.subplots(1, len(hand.pads), figsize=(3 * len(hand.pads), 3.2))
    top = max(forces.max(), 1e-9)
    for p, (ax, name) in enumerate(zip(axes, hand.pads)):
        cells = np.flatnonzero(pads == p)
        xy = pad_coordinates(poses[cells])
        sc = ax.scatter(xy[:, 0], xy[:, 1], c=forces[cells], s=260, marker="s", cmap="viridis", vmin=0, vmax=top)
        ax.set_title(f"{name}: {forces[cells].sum():.2f} N")
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
    fig.colorbar(sc, ax=axes, label="cell force, N")
    fig.suptitle(f"{hand.name} on {args.object}: {grasp.status}, {grasp.pads_in_contact} pads in contact")
    fig.savefig(args.out, dpi=100)
    print(f"{grasp.pads_in_contact} pads in contact, total {forces.sum():.2f} N; wrote {args.out}")


if __name__ == "__main__":
    main()
