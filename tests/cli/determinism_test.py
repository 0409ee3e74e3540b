#!/usr/bin/env python3
"""A batch, benchmark or experiment command writes the same files whatever runs it.

Runs COMMAND twice on a small input into the same output folder (so that paths written in
its files are equal), moving the folder aside after each run, and compares every file of
the two folders and the JSON reports on stdout, bit for bit except the fields the table
below declares as wall times (and, between thread counts, the thread count the command
echoes). The two runs:
  default      1 and 2 threads (the command's --jobs or --threads);
  --ranks N    one process and `mpirun -np N` (oversubscribed: this machine may have fewer
               cores), both at 1 thread; stdout must then be rank 0's report alone.

Usage: determinism_test.py COMMAND --cli TACTIGRASP --source SOURCE_DIR --out WORK_DIR
                           [--ranks N --mpirun MPIRUN]
"""
import argparse
import csv
import io
import json
import os
import re
import shutil
import sqlite3
import subprocess
import sys
from pathlib import Path

# A tiny experience database (2 objects, 27 perturbations each), built or read, and a tiny
# stability dataset to generate (4 objects, 3 grasps each).
SMALL_DATABASE = ["--set", "objects=[box, cup]", "--set", "planner.max_evaluations=120", "--set",
                  "planner.candidates=2", "--set", "space.x_mm=[-10, 10, 10]", "--set", "space.y_mm=[-10, 10, 10]",
                  "--set", "space.theta_deg=[-10, 10, 10]", "--set", "batch=10"]
SMALL_DATASET = ["--set", "families=[cylinder, box, cup, cone]", "--set", "objects_per_family=1", "--set",
                 "grasps_per_object=3", "--set", "max_attempts_per_object=12"]


def inputs(src, file):
    """What builds each input a command may read, into `file`."""
    return {
        "experience": ["experience", "build", "--spec", src / "problems/paper/experience.yaml", "--out", file,
                       *SMALL_DATABASE, "--quiet", "--jobs", "2"],
        # The whole catalog of families (17 objects, 6 grasps each): enough for a held-out split.
        "dataset": ["dataset", "generate", "--spec", src / "problems/stability/dataset.yaml", "--out", file,
                    "--set", "objects_per_family=1", "--set", "grasps_per_object=6", "--quiet", "--threads", "2"],
    }


def command_table(src, out, given):
    """name -> (argv writing into `out`, its thread option, the input it reads from `given`
    (see inputs) or None, the names of its wall-time fields: CSV columns, JSON keys, SQLite
    columns and files alike). A command prints a JSON report or nothing."""
    problems = src / "problems"
    return {
        # 4 objects, uneven over 2 and 3 ranks and threads.
        "dataset": ([
            "dataset", "generate", "--spec", problems / "stability/dataset.yaml", "--out", out / "dataset.sqlite",
            *SMALL_DATASET, "--quiet"], "--threads", None,
            {"seconds", "attempt_seconds_per_attempt", "plan_seconds", "created_utc"}),
        "experience": ([
            "experience", "build", "--spec", problems / "paper/experience.yaml", "--out", out / "experience.sqlite",
            *SMALL_DATABASE, "--quiet"], "--jobs", None,
            {"seconds", "plan_seconds", "experience_seconds", "created_utc"}),
        # 6 runs, 3 of them lifted.
        "lift-batch": ([
            "lift-batch", "--spec", src / "tests/physics/lift_batch_example.yaml", "--csv", out / "lifts.csv"],
            "--jobs", None, {"wall_time", "seconds", "contact_seconds"}),
        # One trial of one object: 2 runs of the closed loop (with and without adjustment).
        "run": ([
            "run", problems / "paper/pipeline.yaml", "--db", given, "--trials", "1", "--set", "objects=[box]",
            "--no-plot", "--quiet", "--json", "--out", out], "--jobs", "experience",
            {"seconds", "baseline_seconds", "mean_seconds", "baseline_mean_seconds", "stage_seconds",
             # REPORT.md's: a sentence, a column and a section.
             "Wall time", "s / trial", "Time per trial by stage",
             # The resume log: the runs of trials.csv and traces.csv in the order they
             # finished, each state's wall time in its trace arrays.
             "checkpoint.jsonl"}),
        # 2 problems x (2 cold + 1 warm algorithms) x 3 repeats: 18 runs.
        "bench-planners": ([
            "bench", "planners", "--spec", problems / "planning/convergence.yaml", "--out", out, "--repeats", "3",
            "--set", "problems=[{name: box, object: box, approach_dir: [1, 0, 0.2]}, "
                     "{name: cup, object: cup, approach_dir: [1, 0, 0.3]}]",
            "--set", "algorithms=[LN_SBPLX, SA]", "--set", "max_evaluations=150", "--set", "warm.algorithms=[SA]",
            "--set", "warm.reference_max_evaluations=100", "--set", "warm.max_evaluations=60", "--quiet"], "--jobs",
            None, {"seconds", "first_target_seconds", "evaluations_per_second", "median_seconds_to_target",
                    "single_thread_evaluations_per_second"}),
        # 2 objects x 3 pose errors, 5 adjustments each.
        "adjust": ([
            "experiment", "adjust", "--spec", problems / "paper/simulation.yaml", "--db", given, "--trials", "3",
            "--out", out, "--no-plot", "--quiet", "--json"], "--jobs", "experience", {"seconds"}),
        # 2 objects x 2 pose errors on a coarse exploration grid.
        "patches": ([
            "experiment", "patches", "--spec", problems / "paper/patches.yaml", "--trials", "2", "--set",
            "objects=[box, cup]", "--set", "exploration.step=0.0125", "--set", "planner.max_evaluations=100",
            "--out", out, "--json"], "--jobs", None,
            {"explore_s", "fit_s", "plan_s", "true_plan_s", "mean_explore_fit_plan_s", "max_explore_fit_plan_s",
             "mean_true_plan_s"}),
        # 7 grasps round robin over the five objects.
        "lift-vs-quality": (["experiment", "lift-vs-quality", "--grasps", "7", "--out", out], "--jobs", None,
                            set()),
        # Gradient-boosted trees on the object-disjoint split (the SVM has no threads).
        "stability-train": (["stability", "train", "--data", given, "--out", out, "--classifier", "gbt", "--trees",
                             "20"], "--threads", "dataset", {"seconds"}),
    }


p = argparse.ArgumentParser()
p.add_argument("command")
p.add_argument("--cli", required=True)
p.add_argument("--source", required=True)
p.add_argument("--out", required=True)
p.add_argument("--ranks", type=int, default=0, help="compare one process with N MPI ranks (default: 1 and 2 threads)")
p.add_argument("--mpirun")
a = p.parse_args()
work = Path(a.out) / (f"{a.command}_np{a.ranks}" if a.ranks else a.command)
shutil.rmtree(work, ignore_errors=True)
work.mkdir(parents=True)
out, given = work / "out", work / "input.sqlite"
table = command_table(Path(a.source), out, given)
if a.command not in table:
    sys.exit(f"unknown command {a.command}; known: {', '.join(table)}")
args, thread_option, reads, wall_time = table[a.command]
if a.ranks and not a.mpirun:
    sys.exit("--ranks needs --mpirun")

env = dict(os.environ, OMP_NUM_THREADS="1", OMP_WAIT_POLICY="passive",  # idle threads sleep on a busy machine
           # Open MPI refuses root without these (CI runs as root).
           OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           # One machine, no network: shared memory between the ranks.
           OMPI_MCA_btl="self,vader", OMPI_MCA_btl_vader_single_copy_mechanism="none")


def run(argv):
    r = subprocess.run([str(x) for x in argv], capture_output=True, text=True, env=env, timeout=300)
    assert r.returncode == 0, (argv, r.stdout[-3000:], r.stderr[-3000:])
    return r.stdout


if reads:
    run([a.cli, *inputs(Path(a.source), given)[reads]])


def without(value, names):
    """A JSON value without the keys in `names`, at any depth."""
    if isinstance(value, dict):
        return {k: without(v, names) for k, v in value.items() if k not in names}
    if isinstance(value, list):
        return [without(v, names) for v in value]
    return value


def sqlite_rows(file, names):
    """Every table's rows in key order, without the columns in `names` (nor metadata rows so named)."""
    con = sqlite3.connect(file)
    rows = {}
    for (t,) in con.execute("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name"):
        cols = [c[1] for c in con.execute(f"PRAGMA table_info({t})") if c[1] not in names]
        rows[t] = [r for r in con.execute(f"SELECT {', '.join(cols)} FROM {t} ORDER BY {', '.join(cols)}")
                   if not (t == "metadata" and r[0] in names)]
    con.close()
    return rows


def markdown_without(text, names):
    """A report without the sentences ("NAME 1.5 s."), table columns and sections (from a
    heading to the next) named in `names`."""
    out, skipping, drop = [], False, []
    for line in text.splitlines():
        if line.startswith("#"):
            skipping = any(line.lstrip("# ").startswith(n) for n in names)
        if skipping:
            continue
        if line.startswith("|"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            if not set(cells) <= set("-:") | {""} and not drop and any(c in names for c in cells):
                drop = [i for i, c in enumerate(cells) if c in names]
            line = "|".join(c for i, c in enumerate(cells) if i not in drop)
        else:
            drop = []
            for n in names:
                line = re.sub(re.escape(n) + r" [0-9.eE+-]+ s\.", "", line)
        out.append(line)
    return out


def content(file, names):
    """What of a file must be equal: a CSV without the named columns, JSON without the named
    keys, SQLite rows without the named columns, a Markdown report without the named
    sentences, columns and sections, any other file whole."""
    if file.suffix == ".csv":
        rows = list(csv.reader(io.StringIO(file.read_text())))
        keep = [i for i, c in enumerate(rows[0]) if c not in names] if rows else []
        return [[r[i] for i in keep] for r in rows]
    if file.suffix == ".json":
        return without(json.loads(file.read_text()), names)
    if file.suffix == ".md":
        return markdown_without(file.read_text(), names)
    if file.suffix == ".sqlite":
        return sqlite_rows(file, names)
    return file.read_bytes()


def outputs(folder, report, names):
    files = {str(f.relative_to(folder)): f for f in sorted(folder.rglob("*")) if f.is_file()}
    got = {k: content(f, names) for k, f in files.items() if k not in names}
    # A JSON report is one document: rank 0's alone.
    got["stdout"] = without(json.loads(report), names) if report.strip() else report
    return got


def first_difference(x, y, at="") -> str:
    if isinstance(x, dict) and isinstance(y, dict):
        for k in sorted(set(x) | set(y), key=str):
            if k not in x or k not in y:
                return f"{at}/{k}: only in {'the first' if k in x else 'the second'}"
            if x[k] != y[k]:
                return first_difference(x[k], y[k], f"{at}/{k}")
    if isinstance(x, list) and isinstance(y, list):
        if len(x) != len(y):
            return f"{at}: {len(x)} against {len(y)} items"
        for i, (u, v) in enumerate(zip(x, y)):
            if u != v:
                return first_difference(u, v, f"{at}[{i}]")
    return f"{at}: {str(x)[:300]} against {str(y)[:300]}"


if a.ranks:
    layouts = [("one process", [], "1"), (f"{a.ranks} ranks", [a.mpirun, "-np", str(a.ranks), "--oversubscribe"], "1")]
    ignored = wall_time
else:
    layouts = [("1 thread", [], "1"), ("2 threads", [], "2")]
    ignored = wall_time | {"jobs", "threads"}  # the thread count, as the command echoes it

results = []
for name, launcher, threads in layouts:
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir()
    report = run([*launcher, a.cli, *args, thread_option, threads])
    kept = work / name.replace(" ", "_")
    out.rename(kept)
    results.append(outputs(kept, report, ignored))

ref, got = results
assert ref.keys() == got.keys(), f"{layouts[1][0]} wrote {sorted(got)}, {layouts[0][0]} {sorted(ref)}"
for f in ref:
    assert ref[f] == got[f], f"{a.command}: {f} differs, {layouts[0][0]} against {layouts[1][0]}: " + \
        first_difference(ref[f], got[f])
assert len(ref) > 1, f"{a.command} wrote no file"
print(f"{a.command}: {layouts[1][0]} wrote what {layouts[0][0]} wrote: {', '.join(sorted(ref))}"
      f" (ignoring {', '.join(sorted(ignored)) or 'nothing'})")
