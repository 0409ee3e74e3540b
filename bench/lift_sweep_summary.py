"""Summary of a lift-batch over many meshes (bench/lift_mesh_sweep.sh): the physics guard's
counts. A lift breaks the guard unflagged when its status is `ok` and yet
  - a number in its result is not finite, or
  - the object escaped: it rose more than the palm did plus 5 cm, or slipped farther from
    the palm than its own size plus 25 cm (beyond any Barrett finger's reach), or
  - a joint pressed beyond its drive bound: peak joint effort over 1.05 x joint_limit.
Usage: lift_sweep_summary.py LIFT_JSON SPEC_YAML > summary.json
"""
import collections
import json
import math
import re
import sys


def finite(x):
    if isinstance(x, float):
        return math.isfinite(x)
    if isinstance(x, dict):
        return all(finite(v) for v in x.values())
    if isinstance(x, list):
        return all(finite(v) for v in x)
    return True


def percentile(values, q):
    if not values:
        return None
    values = sorted(values)
    return values[min(len(values) - 1, int(q * len(values)))]


def main(lift_json, spec_yaml):
    batch = json.load(open(lift_json))
    # The runs' scales and approaches, in run order, from the generated spec's flow maps.
    runs_spec = [dict(scale=float(m.group(1)), approach=m.group(2))
                 for m in re.finditer(r"scale_to: ([0-9.]+), approach_dir: \[([^\]]*)\]", open(spec_yaml).read())]
    statuses = collections.Counter()
    not_lifted = collections.Counter()
    by_case = collections.defaultdict(collections.Counter)
    unflagged = []
    finger_peaks, palm_peaks, effort_ratios, wall = [], [], [], []
    for r, s in zip(batch["runs"], runs_spec):
        case = f"{s['scale'] * 100:g} cm, [{s['approach']}]"
        lift = r["lift"]
        if not lift:
            not_lifted[r["autograsp"]["status"]] += 1
            by_case[case]["not lifted"] += 1
            continue
        statuses[lift["status"]] += 1
        by_case[case][lift["status"]] += 1
        wall.append(lift["wall_time"])
        if lift["status"] != "ok":
            continue
        problems = []
        if not finite(lift):
            problems.append("non-finite value")
        if lift["rise"] > r["options"]["lift_height"] + 0.05:
            problems.append(f"rose {lift['rise']:.3f} m")
        if lift["peak_slip_distance"] > s["scale"] + 0.25:
            problems.append(f"slipped {lift['peak_slip_distance']:.3f} m")
        for effort, limit in zip(lift["peak_joint_effort"], lift["joint_limit"]):
            effort_ratios.append(effort / limit if limit > 0 else 0.0)
            if effort > 1.05 * limit:
                problems.append(f"joint effort {effort:.3f} over its bound {limit:.3f}")
        for f in lift["forces"]:
            (palm_peaks if f["name"] == "palm" else finger_peaks).append(f["normal_peak"])
        if problems:
            unflagged.append({"index": r["index"], "object": r["object"]["file"], "case": case, "problems": problems})
    lifted = sum(statuses.values())
    return {
        "runs": len(batch["runs"]),
        "lifted": lifted,
        "not_lifted": dict(not_lifted),
        "lift_status": dict(statuses),
        "unstable_fraction": statuses["unstable_simulation"] / lifted if lifted else 0.0,
        "unflagged": unflagged,
        "peak_joint_effort_over_bound": {"max": max(effort_ratios, default=0.0),
                                         "p99": percentile(effort_ratios, 0.99)},
        "finger_link_normal_peak_N": {"max": max(finger_peaks, default=0.0), "p99": percentile(finger_peaks, 0.99)},
        "palm_normal_peak_N": {"max": max(palm_peaks, default=0.0), "p99": percentile(palm_peaks, 0.99)},
        "lift_wall_time_s": {"median": percentile(wall, 0.5), "p99": percentile(wall, 0.99)},
        "by_case": {k: dict(v) for k, v in sorted(by_case.items())},
    }


if __name__ == "__main__":
    json.dump(main(sys.argv[1], sys.argv[2]), sys.stdout, indent=1)
    print()
