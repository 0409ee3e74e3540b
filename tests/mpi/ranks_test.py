"""A batch command under `mpirun -np N` writes what one process writes.

Runs COMMAND once as one process and once as N MPI ranks (oversubscribed: this machine may
have fewer cores), on a tiny spec, and compares the two SQLite files table by table (every
row, every column but the wall times). Then removes some committed units from the ranks'
file, as a job killed midway leaves it, re-runs the ranks (resume) and compares again. The
report (stdout) must come from rank 0 alone: one JSON document. lift-batch: its JSON report
and CSV, without the wall times, then again after cutting its checkpoint short. run (the closed loop, on a tiny
database): trials.csv and traces.csv without the wall times, then again after cutting the
checkpoint short as a killed job leaves it.
"""
import argparse
import json
import os
import shutil
import sqlite3
import subprocess
import sys
from pathlib import Path

p = argparse.ArgumentParser()
p.add_argument("command", choices=["dataset", "experience", "lift-batch", "run"])
p.add_argument("--cli", required=True)
p.add_argument("--mpirun", required=True)
p.add_argument("--np", type=int, required=True)
p.add_argument("--source", required=True)
p.add_argument("--out", required=True)
a = p.parse_args()
out = Path(a.out) / f"{a.command}_np{a.np}"
shutil.rmtree(out, ignore_errors=True)
out.mkdir(parents=True)

if a.command == "dataset":
    spec = Path(a.source) / "problems/stability/dataset.yaml"
    # 7 objects: uneven over 2 and 3 ranks.
    sets = ["families=[cylinder, box, cup, cone, ellipsoid, can, prism]", "objects_per_family=1",
            "grasps_per_object=3", "max_attempts_per_object=12"]
    args = ["dataset", "generate", "--spec", str(spec), "--quiet", "--threads", "1"]
    # A killed job leaves whole objects: drop two of them and their grasps.
    unfinish = ["DELETE FROM grasps WHERE object_id IN (1, 4)", "DELETE FROM objects WHERE id IN (1, 4)"]
elif a.command in ("experience", "run"):
    spec = Path(a.source) / "problems/paper/experience.yaml"
    # 3 objects (rounds of planning uneven over 2 ranks), 27 perturbations each, batches of
    # 10 (batch starts not a multiple of the rank count).
    sets = ["objects=[box, cup, rock]", "planner.max_evaluations=120", "planner.candidates=2",
            "space.x_mm=[-10, 10, 10]", "space.y_mm=[-10, 10, 10]", "space.theta_deg=[-10, 10, 10]",
            "space.spread_deg=[0, 0, 5]", "batch=10"]
    args = ["experience", "build", "--spec", str(spec), "--quiet", "--jobs", "1"]
    # A killed job leaves whole batches and whole objects' plans: drop the last batches and
    # the last object's stable grasp.
    unfinish = ["DELETE FROM experience WHERE stable_id = (SELECT MAX(id) FROM stable_grasps)",
                "DELETE FROM stable_grasps WHERE id = (SELECT MAX(id) FROM stable_grasps)",
                "DELETE FROM experience WHERE stable_id = (SELECT MIN(id) FROM stable_grasps) AND idx >= 20"]
else:
    # 6 runs, 3 of them lifted (the others' grasps cannot be executed).
    sets = []
    args = ["lift-batch", "--spec", str(Path(a.source) / "tests/physics/lift_batch_example.yaml"), "--jobs", "1"]
for s in sets:
    args += ["--set", s]

env = dict(os.environ, OMP_NUM_THREADS="1",
           # Open MPI refuses root without these (CI runs as root).
           OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           # One machine, no network: shared memory between the ranks.
           OMPI_MCA_btl="self,vader", OMPI_MCA_btl_vader_single_copy_mechanism="none")


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=300)
    assert r.returncode == 0, (cmd, r.stdout, r.stderr)
    return r.stdout


def run_ranks(file):
    report = run([a.mpirun, "-np", str(a.np), "--oversubscribe", a.cli, *args, "--out", str(file)])
    json.loads(report)  # one document: rank 0's


WALL_TIME = {"seconds"}


def dump(file):
    """Every table's rows, sorted, without wall-time columns or the creation time."""
    db = sqlite3.connect(file)
    tables = [r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name")]
    d = {}
    for t in tables:
        cols = [c[1] for c in db.execute(f"PRAGMA table_info({t})") if c[1] not in WALL_TIME]
        rows = db.execute(f"SELECT {', '.join(cols)} FROM {t} ORDER BY {', '.join(cols)}").fetchall()
        if t == "metadata":
            rows = [r for r in rows if r[0] != "created_utc"]
        d[t] = rows
    db.close()
    return d


def compare(ref, got, what):
    for t in ref:
        assert t in got, f"{what}: table {t} missing"
        assert len(ref[t]) == len(got[t]), f"{what}: {t}: {len(got[t])} rows, one process wrote {len(ref[t])}"
        for i, (x, y) in enumerate(zip(ref[t], got[t])):
            assert x == y, f"{what}: {t}: row {i} differs:\n one process {x}\n {a.np} ranks   {y}"
    assert set(got) == set(ref), f"{what}: tables {sorted(got)} vs {sorted(ref)}"


WALL_TIME_KEYS = {"wall_time", "seconds", "contact_seconds"}


def without_wall_time(report):
    if isinstance(report, dict):
        return {k: without_wall_time(v) for k, v in report.items() if k not in WALL_TIME_KEYS | {"csv"}}
    if isinstance(report, list):
        return [without_wall_time(v) for v in report]
    return report


def csv_without(file, columns):
    lines = [line.split(",") for line in file.read_text().splitlines()]
    keep = [i for i, c in enumerate(lines[0]) if c not in columns]
    return [[line[i] for i in keep] for line in lines]


if a.command == "run":
    db = out / "experience.sqlite"
    run([a.cli, *args, "--out", str(db)])
    # 3 objects, one trial each: 6 runs of the closed loop.
    loop = [a.cli, "run", str(Path(a.source) / "problems/paper/pipeline.yaml"), "--db", str(db), "--trials", "1",
            "--jobs", "1", "--no-plot", "--quiet", "--json"]

    def files(folder):
        return (csv_without(folder / "trials.csv", {"seconds", "baseline_seconds"}),
                csv_without(folder / "traces.csv", {"seconds"}))

    run([*loop, "--fresh", "--out", str(out / "one")])
    ref = files(out / "one")
    json.loads(run([a.mpirun, "-np", str(a.np), "--oversubscribe", *loop, "--fresh", "--out", str(out / "ranks")]))
    assert files(out / "ranks") == ref, f"{a.np} ranks: trials.csv or traces.csv differ from one process's"
    checkpoint = out / "ranks" / "checkpoint.jsonl"
    lines = checkpoint.read_text().splitlines()
    assert len(lines) == 7, f"checkpoint: {len(lines)} lines, expected the settings and 6 runs"
    checkpoint.write_text("\n".join(lines[:3]) + "\n" + lines[3][:20])  # two runs kept, a third cut off
    json.loads(run([a.mpirun, "-np", str(a.np), "--oversubscribe", *loop, "--out", str(out / "ranks")]))
    assert files(out / "ranks") == ref, f"{a.np} ranks, resumed: trials.csv or traces.csv differ"
    assert len(checkpoint.read_text().splitlines()) == 7
    print(f"run: {a.np} ranks wrote what one process wrote ({len(ref[1]) - 1} trace rows), also after resuming")
    sys.exit(0)

if a.command == "lift-batch":
    one = without_wall_time(json.loads(run([a.cli, *args, "--csv", str(out / "one.csv")])))
    assert one["lifted"] > 0, one
    checkpoint = out / "ranks.jsonl"
    ranks = [a.mpirun, "-np", str(a.np), "--oversubscribe", a.cli, *args, "--csv", str(out / "ranks.csv"),
             "--checkpoint", str(checkpoint)]
    got = json.loads(run(ranks))
    assert without_wall_time(got) == one, f"{a.np} ranks: the report differs from one process's"
    assert csv_without(out / "ranks.csv", {"wall_time"}) == csv_without(out / "one.csv", {"wall_time"})
    lines = checkpoint.read_text().splitlines()
    assert len(lines) == 1 + one["lifted"], f"checkpoint: {len(lines)} lines, expected the settings and each lift"
    checkpoint.write_text(lines[0] + "\n" + lines[1] + "\n" + lines[2][:20])  # one lift kept, a second cut off
    got = json.loads(run(ranks))
    assert without_wall_time(got) == one, f"{a.np} ranks, resumed: the report differs from one process's"
    assert len(checkpoint.read_text().splitlines()) == len(lines)
    print(f"lift-batch: {a.np} ranks reported what one process reported ({len(one['runs'])} runs), "
          "also after resuming")
    sys.exit(0)

one = out / "one.sqlite"
run([a.cli, *args, "--out", str(one)])
ref = dump(one)
assert all(ref[t] for t in ref), f"one process wrote an empty table: { {t: len(r) for t, r in ref.items()} }"

ranks = out / "ranks.sqlite"
run_ranks(ranks)
compare(ref, dump(ranks), f"{a.np} ranks")

db = sqlite3.connect(ranks)
for q in unfinish:
    db.execute(q)
db.commit()
db.close()
assert dump(ranks) != ref
run_ranks(ranks)
compare(ref, dump(ranks), f"{a.np} ranks, resumed")
print(f"{a.command}: {a.np} ranks wrote what one process wrote ({sum(len(r) for r in ref.values())} rows), "
      "also after resuming")
