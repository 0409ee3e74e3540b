#!/usr/bin/env python3
"""Pictures of `tactigrasp experiment patches` (Sec. 4.4-4.5): for each object, the explored tactile
points and the fitted quadric patch meshes on the true object (all in the start palm frame),
and the bars of the fraction of grasps with epsilon > 0.1 on the true object (no adjustment,
planned on the patches, planned on the true mesh).

    tactigrasp experiment patches --spec problems/paper/patches.yaml --out OUT --json
    python3 bench/plot_patches.py OUT bench/figures/patches
      -> bench/figures/patches_<object>.png (one per object with saved patches)
         bench/figures/patches_bars.png
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

COLOURS = ["tab:red", "tab:blue", "tab:green", "tab:orange", "tab:purple"]


def load_obj(path):
    verts, faces = [], []
    with open(path) as f:
        for line in f:
            t = line.split()
            if not t:
                continue
            if t[0] == "v":
                verts.append([float(x) for x in t[1:4]])
            elif t[0] == "f":
                faces.append([int(x.split("/")[0]) - 1 for x in t[1:4]])
    return verts, faces


def tris(verts, faces, scale=1000.0):
    return [[[c * scale for c in verts[i]] for i in f] for f in faces]


def picture(base, name, out_png):
    with open(base + ".json") as f:
        patches = json.load(f)
    ov, of = load_obj(base + "_object.obj")
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(111, projection="3d")
    ax.add_collection3d(Poly3DCollection(tris(ov, of), facecolor=(0.8, 0.8, 0.8, 0.15),
                                         edgecolor=(0.5, 0.5, 0.5, 0.08), linewidths=0.2))
    lo, hi = [1e9] * 3, [-1e9] * 3
    for k, p in enumerate(patches["patches"]):
        c = COLOURS[k % len(COLOURS)]
        pts = p["points"]
        if pts:
            xs, ys, zs = zip(*[[1000 * v for v in q] for q in pts])
            ax.scatter(xs, ys, zs, s=4, color=c, label=f'{p["name"]} ({len(pts)} pts, rms {1000 * p["rms"]:.2f} mm)')
            for i, v in enumerate((xs, ys, zs)):
                lo[i], hi[i] = min(lo[i], min(v)), max(hi[i], max(v))
        if p["status"] == "ok":
            single = {"patches": [p], "fit": patches["fit"]}
            verts, faces = patch_mesh(single)
            ax.add_collection3d(Poly3DCollection(tris(verts, faces), facecolor=c, alpha=0.35, edgecolor="none"))
    # Equal axes around the explored region.
    centre = [(a + b) / 2 for a, b in zip(lo, hi)]
    half = max(b - a for a, b in zip(lo, hi)) / 2 + 15
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_xlabel("palm x (mm)")
    ax.set_ylabel("palm y (mm)")
    ax.set_zlabel("palm z = approach (mm)")
    ax.set_title(f"{name}: explored points and fitted patches (start palm frame)")
    ax.legend(loc="upper left", fontsize=7)
    fig.tight_layout()
    fig.savefig(out_png, dpi=130)
    plt.close(fig)


def patch_mesh(set_json):
    """The patch's Eq. 8 surface over its extent plus the margin, as patch_mesh does."""
    p = set_json["patches"][0]
    fit = set_json["fit"]
    n, m = int(fit["mesh_cells"]), fit["mesh_margin"]
    x0, x1, y0, y1 = p["extent"]
    x0, x1, y0, y1 = x0 - m, x1 + m, y0 - m, y1 + m
    c = p["coefficients"]
    t = p["frame"]["position"]
    qx, qy, qz, qw = p["frame"]["orientation_xyzw"]
    r = [[1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
         [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
         [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)]]
    verts = []
    for j in range(n + 1):
        for i in range(n + 1):
            x, y = x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * j / n
            z = c["a20"] * x * x + c["a11"] * x * y + c["a02"] * y * y + c["a10"] * x + c["a01"] * y + c["a00"]
            verts.append([t[k] + r[k][0] * x + r[k][1] * y + r[k][2] * z for k in range(3)])
    faces = []
    for j in range(n):
        for i in range(n):
            v = j * (n + 1) + i
            faces += [[v, v + 1, v + n + 2], [v, v + n + 2, v + n + 1]]
    return verts, faces


def bars(summary, out_png):
    objs = summary["by_object"] + [summary["all"]]
    names = [o["object"] for o in objs]
    series = [("no adjustment", "no_adjustment", "tab:gray"), ("planned on patches", "patch_plan", "tab:blue"),
              ("planned on the true mesh", "true_mesh_plan", "tab:green")]
    fig, ax = plt.subplots(figsize=(9, 4.2))
    w = 0.27
    for k, (label, key, colour) in enumerate(series):
        xs = [i + (k - 1) * w for i in range(len(objs))]
        ax.bar(xs, [100 * o[key] for o in objs], w, label=label, color=colour)
    ax.axhline(70, color="k", lw=0.8, ls="--", label="goal (70 %)")
    ax.set_xticks(range(len(objs)))
    ax.set_xticklabels(names)
    ax.set_ylabel(f'% of trials with epsilon > {summary["epsilon_threshold"]}')
    ax.set_ylim(0, 105)
    ax.set_title(f'Planning on explored patches ({summary["trials_per_object"]} pose errors per object, seed {summary["seed"]})')
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=4)
    fig.tight_layout()
    fig.savefig(out_png, dpi=130)
    plt.close(fig)


def main(argv):
    if len(argv) != 3:
        sys.exit("usage: plot_patches.py OUT_DIR FIGURE_PREFIX")
    out_dir, prefix = argv[1], argv[2]
    with open(os.path.join(out_dir, "patches.json")) as f:
        summary = json.load(f)
    for o in summary["by_object"]:
        base = os.path.join(out_dir, "patches_" + o["object"])
        if os.path.exists(base + ".json"):
            picture(base, o["object"], f'{prefix}_{o["object"]}.png')
    bars(summary, prefix + "_bars.png")


if __name__ == "__main__":
    main(sys.argv)
