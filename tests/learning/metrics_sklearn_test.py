"""`stability eval --json` against scikit-learn and SciPy on the same predictions.

Two tiny datasets (different seeds, so the evaluated objects are new to the model): train on
one, evaluate the other with --predictions, recompute every figure from the CSV with
sklearn.metrics / scipy.stats and compare. Exit 77 (skipped) without scikit-learn or SciPy.
"""
import argparse
import csv
import json
import math
import subprocess
import sys
from pathlib import Path

try:
    from scipy.stats import binomtest
    from sklearn.metrics import accuracy_score, balanced_accuracy_score, confusion_matrix, roc_auc_score
except ImportError as e:
    print(f"skipped: {e}")
    sys.exit(77)

p = argparse.ArgumentParser()
p.add_argument("--cli", required=True)
p.add_argument("--out", required=True)
a = p.parse_args()
out = Path(a.out)
out.mkdir(parents=True, exist_ok=True)


def run(*args):
    r = subprocess.run([a.cli, *args], capture_output=True, text=True)
    assert r.returncode == 0, (args, r.stdout, r.stderr)
    return r.stdout


for seed in (3, 4):
    (out / f"s{seed}.yaml").write_text(
        f"seed: {seed}\nfamilies: [cylinder, box]\nobjects_per_family: 1\ngrasps_per_object: 30\n"
        "max_attempts_per_object: 400\nmin_pads: 2\n")
    run("dataset", "generate", "--spec", str(out / f"s{seed}.yaml"), "--out", str(out / f"s{seed}.sqlite"),
        "--threads", "2", "--quiet")
run("stability", "train", "--data", str(out / "s3.sqlite"), "--out", str(out / "model"), "--all",
    "--grid-samples", "0", "--folds", "2", "--max-fpr", "1")
w = 0.48
j = json.loads(run("stability", "eval", "--model", str(out / "model"), "--data", str(out / "s4.sqlite"),
                   "--subset", "all", "--json", "--predictions", str(out / "pred.csv"), "--stable-share", str(w)))
rows = list(csv.DictReader(open(out / "pred.csv")))
assert len(rows) == j["grasps"], (len(rows), j["grasps"])


def close(x, y, what, tol=1e-9):
    assert (x is None and y is None) or abs(x - y) <= tol, f"{what}: tactigrasp {x}, reference {y}"


def wilson(k, n):
    ci = binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
    return [ci.low, ci.high]


def check(group, rs, name):
    y = [int(r["label"]) for r in rs]
    s = [float(r["decision_value"]) for r in rs]
    pr = [int(r["predicted"]) for r in rs]
    assert all((v > 0) == (q > 0) for v, q in zip(s, pr)), "predicted is the sign of the decision value"
    tn, fp, fn, tp = confusion_matrix(y, pr, labels=[-1, 1]).ravel()
    c = group["confusion"]
    assert (c["true_stable"]["predicted_stable"], c["true_stable"]["predicted_unstable"],
            c["true_unstable"]["predicted_stable"], c["true_unstable"]["predicted_unstable"]) == (tp, fn, fp, tn), name
    n = len(y)
    close(group["accuracy"], (tp + tn) / n, name + " accuracy")
    close(group["false_positives_of_all"], fp / n, name + " FP/all")
    close(group["false_negatives_of_all"], fn / n, name + " FN/all")
    iv = group["interval_95"]
    for key, k, m in (("accuracy", tp + tn, n), ("false_positives_of_all", fp, n), ("false_negatives_of_all", fn, n),
                      ("false_positive_rate", fp, fp + tn), ("false_negative_rate", fn, fn + tp)):
        if m:
            for got, ref in zip(iv[key], wilson(int(k), int(m))):
                close(got, ref, f"{name} {key} interval", 1e-9)
    if tp + fn and fp + tn:
        close(group["false_positive_rate"], fp / (fp + tn), name + " FP/neg")
        close(group["balanced_accuracy"], balanced_accuracy_score(y, pr), name + " balanced accuracy")
        close(group["roc_auc"], roc_auc_score(y, s), name + " AUC")
        tpr, tnr = tp / (tp + fn), tn / (tn + fp)
        rw = group["reweighted"]
        # sklearn's balanced accuracy with sample weights making the stable share w.
        sw = [w / (tp + fn) if t > 0 else (1 - w) / (tn + fp) for t in y]
        close(rw["accuracy"], w * tpr + (1 - w) * tnr, name + " re-weighted accuracy")
        close(rw["accuracy"], accuracy_score(y, pr, sample_weight=sw), name + " re-weighted accuracy (sklearn)")
        close(rw["false_positives_of_all"], (1 - w) * fp / (fp + tn), name + " re-weighted FP/all")
    else:
        assert group["roc_auc"] is None, name
    return n


assert check(j, rows, "all") > 0
for fam, g in j["per_family"].items():
    check(g, [r for r in rows if r["family"] == fam], fam)
assert j["operating_point"]["decision_value_threshold"] == 0
print(f"ok: {len(rows)} grasps, AUC {j['roc_auc']}, accuracy {j['accuracy']:.3f}")
