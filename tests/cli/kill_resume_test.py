#!/usr/bin/env python3
"""Batch jobs survive SIGKILL: each command is killed at 20 random moments, resumed each
time, and the finished files must equal those of an uninterrupted run (no committed row
lost, none duplicated, no checkpoint half-read). Then a file-size limit (a full disk as
the process sees it: writes fail with EFBIG) must give a clear error naming the file, and
the same command without the limit must resume to the same result.

Usage: kill_resume_test.py TACTIGRASP SOURCE_DIR WORK_DIR [COMMAND ...]
COMMAND: dataset | experience | run | lift_batch (default: all four).
"""
import csv
import json
import os
import random
import resource
import shutil
import signal
import sqlite3
import subprocess
import sys
import time

KILLS = 20


def sqlite_content(path):
    """Every table's rows in key order, without wall-time columns or creation stamps."""
    con = sqlite3.connect(path)
    out = {}
    tables = [r[0] for r in con.execute("select name from sqlite_master where type='table' order by name")]
    for t in tables:
        cols = [r[1] for r in con.execute(f"pragma table_info({t})")]
        keep = [c for c in cols if c != "seconds"]
        rows = con.execute(f"select {', '.join(keep)} from {t} order by {', '.join(keep)}").fetchall()
        if t == "metadata":
            rows = [r for r in rows if r[0] != "created_utc"]
        # Duplicates would collapse in a set: count rows as well.
        out[t] = (len(rows), rows)
    con.close()
    return out


def csv_content(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    keep = [i for i, name in enumerate(header) if not name.endswith("seconds") and name != "wall_time"]
    return [[r[i] for i in keep] for r in rows]


def run_outputs(out):
    return {name: csv_content(os.path.join(out, name)) for name in ("trials.csv", "traces.csv")}


# Wall times, and the CSV's path (each run writes its own folder).
UNCOMPARED_KEYS = {"wall_time", "seconds", "csv"}


def without_wall_time(report):
    if isinstance(report, dict):
        return {k: without_wall_time(v) for k, v in report.items() if k not in UNCOMPARED_KEYS}
    if isinstance(report, list):
        return [without_wall_time(v) for v in report]
    return report


def lift_batch_outputs(d):
    """The JSON report (stdout) and the CSV without wall times, and the lifts committed."""
    with open(os.path.join(d, "stdout")) as f:
        report = without_wall_time(json.load(f))
    with open(os.path.join(d, "checkpoint.jsonl")) as f:
        committed = sorted(json.loads(line)["index"] for line in f.read().splitlines()[1:])
    return report, csv_content(os.path.join(d, "lifts.csv")), committed


def commands(tg, src, work):
    """name -> (argv building the output in a folder, how to read the result, the file-size
    limit in KiB that its writes overrun)."""
    spec = os.path.join(src, "problems", "stability", "dataset.yaml")
    exp_spec = os.path.join(src, "problems", "paper", "experience.yaml")
    small_db = ["--set", "objects=[box,cup]", "--set", "planner.max_evaluations=100",
                "--set", "planner.candidates=2", "--set", "space.x_mm=[-10,10,5]",
                "--set", "space.y_mm=[-10,10,5]", "--set", "space.theta_deg=[-10,10,10]",
                "--set", "batch=16"]
    db = os.path.join(work, "loop.sqlite")
    pipeline = os.path.join(work, "pipeline.yaml")
    with open(os.path.join(src, "problems", "paper", "pipeline.yaml")) as f:
        text = f.read()
    text = text.replace("experience_spec: experience.yaml", "experience_spec: " + exp_spec)
    text = text.replace("../../models/stability", os.path.join(src, "models", "stability"))
    with open(pipeline, "w") as f:
        f.write(text)
    lift_spec = os.path.join(src, "tests", "cli", "kill_resume_lift_batch.yaml")
    return {
        "dataset": (lambda d: [tg, "dataset", "generate", "--spec", spec, "--out", os.path.join(d, "out.sqlite"),
                               "--set", "objects_per_family=1", "--set", "grasps_per_object=8", "--set", "seed=3"],
                    lambda d: sqlite_content(os.path.join(d, "out.sqlite")), 48),
        "experience": (lambda d: [tg, "experience", "build", "--spec", exp_spec, "--out",
                                  os.path.join(d, "out.sqlite")] + small_db,
                       lambda d: sqlite_content(os.path.join(d, "out.sqlite")), 48),
        "run": (lambda d: [tg, "run", pipeline, "--db", db, "--trials", "1", "--set", "objects=[box]", "--no-plot",
                           "--out", os.path.join(d, "out")],
                lambda d: run_outputs(os.path.join(d, "out")), 2),
        "lift_batch": (lambda d: [tg, "lift-batch", "--spec", lift_spec, "--jobs", "2", "--csv",
                                  os.path.join(d, "lifts.csv"), "--checkpoint", os.path.join(d, "checkpoint.jsonl")],
                       lift_batch_outputs, 3),
    }, (lambda: subprocess.run([tg, "experience", "build", "--spec", exp_spec, "--out", db] + small_db,
                               check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def launch(argv_of, d, **kwargs):
    """The command's process writing in folder d, its stdout to d/stdout."""
    with open(os.path.join(d, "stdout"), "w") as out:
        return subprocess.Popen(argv_of(d), stdout=out, **kwargs)


def finish(argv_of, d, **kwargs):
    p = launch(argv_of, d, stderr=subprocess.PIPE, text=True, **kwargs)
    _, err = p.communicate()
    return p.returncode, err


def check(name, argv_of, read, limit_kib, work, rng):
    ref_dir = os.path.join(work, name + "-ref")
    os.makedirs(ref_dir)
    start = time.monotonic()
    status, err = finish(argv_of, ref_dir)
    duration = time.monotonic() - start
    if status != 0:
        fail(f"{name}: uninterrupted run failed: {err[-2000:]}")
    reference = read(ref_dir)
    # The time to start and find nothing left to do.
    start = time.monotonic()
    if finish(argv_of, ref_dir)[0] != 0:
        fail(f"{name}: resuming a finished run failed")
    startup = time.monotonic() - start
    if read(ref_dir) != reference:
        fail(f"{name}: resuming a finished run changed its files")

    # 20 kills, each at a moment drawn between the start and the start-up time plus a
    # twentieth of the work on average (so a load that slows the machine does not let the
    # job finish first), each followed by a resume; then it runs to the end.
    kill_dir = os.path.join(work, name + "-kill")
    os.makedirs(kill_dir)
    killed = finished_early = 0
    moments = []
    for _ in range(KILLS):
        p = launch(argv_of, kill_dir, stderr=subprocess.DEVNULL)
        moment = rng.uniform(0.02, startup + 2 * max(0.05, duration - startup) / KILLS)
        moments.append(round(moment, 2))
        try:
            p.wait(timeout=moment)
            finished_early += 1  # it finished before its kill point: later kills hit the resume
        except subprocess.TimeoutExpired:
            p.send_signal(signal.SIGKILL)
            p.wait()
            killed += 1
    status, err = finish(argv_of, kill_dir)
    if status != 0:
        fail(f"{name}: resume after {killed} kills failed: {err[-2000:]}")
    if read(kill_dir) != reference:
        fail(f"{name}: result after {killed} kills differs from the uninterrupted run")
    if killed < KILLS // 2:
        fail(f"{name}: only {killed} of {KILLS} kill points landed before the end ({duration:.1f} s run, "
             f"{startup:.1f} s to start; kills at {moments} s)")

    # A full disk: the process may write at most `limit_kib` per file (writes beyond fail
    # with EFBIG, SIGXFSZ ignored). It must fail cleanly, then resume to the same result.
    full_dir = os.path.join(work, name + "-full")
    os.makedirs(full_dir)

    def limit():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit_kib * 1024, limit_kib * 1024))

    status, err = finish(argv_of, full_dir, preexec_fn=limit)
    if status == 0:
        fail(f"{name}: finished within a {limit_kib} KiB file-size limit: the limit tests nothing")
    else:
        if status < 0 or status >= 128:
            fail(f"{name}: a full disk crashed the process (status {status}): {err[-1000:]}")
        last = err.strip().splitlines()[-1] if err.strip() else ""
        if "error" not in last.lower() or full_dir not in last:
            fail(f"{name}: a full disk gave no clear error naming the file: {last!r}")
        full_note = "clean error: " + last
    status, err = finish(argv_of, full_dir)
    if status != 0:
        fail(f"{name}: resume after a full disk failed: {err[-2000:]}")
    if read(full_dir) != reference:
        fail(f"{name}: result after a full disk differs from the uninterrupted run")
    print(f"{name}: {killed} kills ({finished_early} runs ended first), identical; full disk: {full_note}")


def main():
    if len(sys.argv) < 4:
        print(__doc__)
        return 2
    tg, src, work = (os.path.abspath(a) for a in sys.argv[1:4])
    wanted = sys.argv[4:] or ["dataset", "experience", "run", "lift_batch"]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    table, build_loop_db = commands(tg, src, work)
    rng = random.Random(20)
    for name in wanted:
        if name not in table:
            fail("unknown command " + name)
        if name == "run":
            build_loop_db()
        check(name, *table[name], work, rng)
    return 0


if __name__ == "__main__":
    sys.exit(main())
