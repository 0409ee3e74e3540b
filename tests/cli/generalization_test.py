#!/usr/bin/env python3
"""The generalization suite (problems/generalization) end to end, small: two of its objects
(a procedural one and a scanned mesh of its catalog) with a coarse experience database and
one pose error each. Checks the report's sections and rows, and the failure taxonomy of
results.json against trials.csv (its counts add up to the trials that scored below 1) and
against the rules of docs/formats.md applied here to traces.csv.

Usage: generalization_test.py CLI SOURCE_DIR OUT_DIR
"""
import csv
import json
import os
import shutil
import subprocess
import sys
from collections import Counter, defaultdict

REASONS = ["unstable_simulation", "moved_in_hand", "pads_blind", "capped", "exploration_failed", "gave_up",
           "false_stable", "false_close", "fell"]
OBJECTS = ["can_s7", "elephant"]


def reason(steps, score):
    """docs/formats.md, "Failure taxonomy", on one run's traces.csv rows."""
    if score >= 1:
        return None
    lift = [s for s in steps if s["state"] == "lift"]
    if lift and lift[-1]["note"].split(" ")[0] != "ok":
        return "unstable_simulation"
    if lift and score > 0:
        return "moved_in_hand"
    if all(int(s["pads"]) <= 0 for s in steps if s["state"] == "sense"):
        return "pads_blind"
    give_up = [s for s in steps if s["state"] == "give_up"]
    if give_up:
        note = give_up[-1]["note"]
        if note == "adjustment cap reached":
            return "capped"
        if note.startswith("exploration: ") or note == "planned start in collision":
            return "exploration_failed"
        return "gave_up"
    estimates = [s for s in steps if s["state"] == "estimate"]
    if estimates and estimates[-1]["stable"] == "1":
        return "false_stable"
    queries = [s for s in steps if s["state"] == "query"]
    explores = [s for s in steps if s["state"] == "explore"]
    if (queries and queries[-1]["decision"] == "close_enough") or (explores and explores[-1]["note"] == "kept_current"):
        return "false_close"
    return "fell"


def main():
    cli, src, out = sys.argv[1:4]
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    db = os.path.join(out, "experience.sqlite")
    spec = os.path.join(src, "problems/generalization/experience.yaml")
    problem = os.path.join(src, "problems/generalization/pipeline.yaml")
    subprocess.run([cli, "experience", "build", "--spec", spec, "--out", db, "--quiet", "--jobs", "2",
                    "--set", "objects=[%s]" % ", ".join(OBJECTS), "--set", "space.x_mm=[-20, 20, 20]",
                    "--set", "space.y_mm=[-20, 20, 20]", "--set", "space.theta_deg=[0, 0, 0]",
                    "--set", "space.spread_deg=[0, 0, 0]"], check=True, stdout=subprocess.DEVNULL)
    subprocess.run([cli, "run", problem, "--db", db, "--trials", "1", "--out", out, "--no-plot", "--quiet",
                    "--jobs", "2", "--json"], check=True, stdout=subprocess.DEVNULL)

    report = open(os.path.join(out, "REPORT.md")).read()
    for section in ["## With against without adjustment, per object", "## Why trials were lost"]:
        assert section in report, section
    tables = report.split("## With against without adjustment, per object")[1].split("## Time per trial")[0]
    for name in OBJECTS + ["overall"]:
        assert tables.count("| %s |" % name) == 2, (name, tables)  # a row in both tables

    results = json.load(open(os.path.join(out, "results.json")))
    assert [o["name"] for o in results["objects"]] == OBJECTS, results["objects"]
    trials = list(csv.DictReader(open(os.path.join(out, "trials.csv"))))
    traces = defaultdict(list)
    for row in csv.DictReader(open(os.path.join(out, "traces.csv"))):
        traces[(row["object"], row["trial"], row["mode"])].append(row)
    expected = {k: Counter() for k in ["losses", "baseline_losses"]}
    per_object = {o: {k: Counter() for k in expected} for o in OBJECTS}
    for t in trials:
        for key, mode, score in [("losses", "full", t["score"]), ("baseline_losses", "conventional", t["baseline_score"])]:
            r = reason(traces[(t["object"], t["trial"], mode)], float(score))
            if r:
                per_object[t["object"]][key][r] += 1
                expected[key][r] += 1
    for summary, want in [(o, per_object[o["name"]]) for o in results["objects"]] + [(results["overall"], expected)]:
        for key, lost in [("losses", "lost"), ("baseline_losses", "baseline_lost")]:
            assert sorted(summary[key]) == sorted(REASONS), summary[key]
            assert {r: n for r, n in summary[key].items() if n} == dict(want[key]), (summary[key], want[key])
            assert sum(summary[key].values()) == summary[lost], summary
    for key, column in [("lost", "score"), ("baseline_lost", "baseline_score")]:
        assert results["overall"][key] == sum(float(t[column]) < 1 for t in trials), (key, results["overall"])
    print("generalization: %d trials, lost %d with / %d without adjustment" %
          (len(trials), results["overall"]["lost"], results["overall"]["baseline_lost"]))


if __name__ == "__main__":
    main()
