"""Shared fixtures: the Barrett hand, scenes, and the command line the results are checked against."""
from __future__ import annotations

import json
import os
import pathlib
import subprocess

import pytest

import tactigrasp as tg

# build/bin/tactigrasp: given by ctest (TG_CLI), else next to build/python/tactigrasp.
CLI = os.environ.get("TG_CLI") or str(pathlib.Path(os.path.abspath(tg.__file__)).parents[2] / "bin" / "tactigrasp")
SOURCE = pathlib.Path(os.environ.get("TG_SOURCE_DIR") or pathlib.Path(__file__).resolve().parents[2])


def cli(*args: str) -> str:
    """Runs the command line; its stdout."""
    r = subprocess.run([CLI, *args], capture_output=True, text=True)
    assert r.returncode == 0, f"tactigrasp {' '.join(args)}: exit {r.returncode}\n{r.stderr}"
    return r.stdout


def cli_json(*args: str):
    return json.loads(cli(*args, "--json"))


@pytest.fixture(scope="session")
def hand():
    return tg.load_hand("barrett_bh8_280")


@pytest.fixture(scope="session")
def scene_of(hand):
    """scene_of(name, table=False): one scene per object and table, shared by the tests."""
    cache = {}

    def make(name: str, table: bool = False):
        if (name, table) not in cache:
            cache[name, table] = tg.Scene(hand, tg.load_object(name), table=table)
        return cache[name, table]

    return make


# A small experience space on the box: one stable grasp, 3 x 3 x 1 perturbations.
SMALL_EXPERIENCE = """\
seed: 1
objects: [box]
stable_grasps_per_object: 1
planner: {approach_dir: [1, 0, 0], algorithm: LN_BOBYQA, max_evaluations: 300, starts: 1}
space: {x_mm: [-10, 10, 10], y_mm: [0, 0, 0], theta_deg: [-5, 5, 5], spread_deg: [0, 0, 0]}
"""


@pytest.fixture(scope="session")
def small_experience(tmp_path_factory):
    """(spec path, database path) of the small box space, built by the command line."""
    d = tmp_path_factory.mktemp("experience")
    spec = d / "experience.yaml"
    spec.write_text(SMALL_EXPERIENCE)
    db = d / "box.sqlite"
    cli("experience", "build", "--spec", str(spec), "--out", str(db), "--quiet")
    return spec, db
