"""tactigrasp: grasping under pose uncertainty with tactile feedback, from Python.

The package wraps the C++ library calls of the ``tactigrasp`` command: the same inputs and
seeds give the same figures, bit for bit. Units are SI (metres, radians, newtons, kilograms,
seconds); arrays are float64 numpy arrays. Bad input raises ValueError, a missing file
FileNotFoundError, an internal failure RuntimeError, each with the library's message.

    import tactigrasp as tg
    scene = tg.Scene(tg.load_hand("barrett_bh8_280"), tg.load_object("snapple_bottle"))
    grasp = scene.grasp(approach_dir=(1, 0, 0))
    print(grasp.status, scene.quality(grasp).epsilon)

See docs/python.md for a tour.
"""
from __future__ import annotations

import hashlib as _hashlib
import json as _json
import os as _os
import shutil as _shutil
import tempfile as _tempfile
from typing import Any, Callable, Optional, Sequence

from . import _location
from ._tactigrasp import (
    ExperienceDB,
    ExperienceQuery,
    Grasp,
    Hand,
    LiftResult,
    Object,
    PlannedGrasp,
    PlanResult,
    Quality,
    Scene,
    StabilityModel,
    _run,
    _set_data_dir,
    data_dir,
    evaluate_wrenches,
    load_hand,
    load_object,
    object_from_arrays,
)

# The shipped hands, objects and classifier: $TACTIGRASP_DATA_DIR if set, else the
# share/tactigrasp folder the build tree or the install keeps next to this package.
_set_data_dir(_os.path.normpath(_os.path.join(_os.path.dirname(__file__), _location.DATA_RELATIVE)))

_progress: Optional[Callable[[str, int, int], Any]] = None


def set_progress(callback: Optional[Callable[[str, int, int], Any]]) -> None:
    """Long calls (run) report progress to ``callback(label, done, total)`` instead of stderr.

    The callback is called with the GIL held, from whichever thread advanced, one call at a
    time, with ``done`` never decreasing, and once more at the end of each stage (for
    example "experience" while a database is built, then "run"). An exception it raises
    stops further reports and is raised when the long call returns. ``None`` restores the
    progress lines on stderr. With tqdm::

        bars = {}
        def report(label, done, total):
            bar = bars.setdefault(label, tqdm.tqdm(total=total, desc=label))
            bar.update(done - bar.n)
        tactigrasp.set_progress(report)
    """
    global _progress
    if callback is not None and not callable(callback):
        raise ValueError(f"set_progress: expected a callable or None, got {callback!r}")
    _progress = callback


def _build_id() -> str:
    """A fingerprint of the compiled module: checkpoints are reused by the same build only."""
    from . import _tactigrasp

    h = _hashlib.sha1()
    with open(_tactigrasp.__file__, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return "python-" + h.hexdigest()[:16]


def run(
    problem_path: str,
    trials: Optional[int] = None,
    seed: Optional[int] = None,
    out: Optional[str] = None,
    jobs: int = 0,
    *,
    db: Optional[str] = None,
    model: Optional[str] = None,
    sets: Sequence[str] = (),
    fresh: bool = False,
    plots: bool = False,
    quiet: bool = False,
    **problem_options: Any,
) -> dict:
    """The closed loop of the paper's Fig. 2, as ``tactigrasp run PROBLEM``; returns results.json.

    trials and seed override the problem's; out is the output folder (REPORT.md,
    results.json, trials.csv, traces.csv, the checkpoint and, without db, the experience
    database OUT/experience.sqlite, built when missing). With out=None the files go to a
    temporary folder removed afterwards (the summary is returned; give db= to avoid
    rebuilding the database every call). jobs: threads (0: all). sets: "key=value"
    overrides of the problem (``tactigrasp schema closed-loop-problem``), applied first;
    problem_options the same by keyword, a block as a dict (``max_adjustments=3,
    lift={"worm_lock": False}``); an unknown key raises ValueError. fresh ignores an
    earlier run's checkpoint; plots writes the PNG plots; quiet reports no progress.
    """
    for name, value in (("trials", trials), ("seed", seed)):
        if value is not None and (not isinstance(value, int) or value < 1):
            raise ValueError(f"{name}: expected an integer >= 1, got {value!r}")
    if not isinstance(jobs, int) or jobs < 0:
        raise ValueError(f"jobs: expected an integer >= 0 (0: all), got {jobs!r}")
    # JSON is YAML: each keyword becomes the `--set key=value` the problem file's schema reads.
    overrides = list(sets) + [f"{key}={_json.dumps(value)}" for key, value in problem_options.items()]
    folder = out if out is not None else _tempfile.mkdtemp(prefix="tactigrasp-run-")
    try:
        results = _run(_os.fspath(problem_path), _os.fspath(folder), trials, seed, jobs,
                       None if db is None else _os.fspath(db), None if model is None else _os.fspath(model),
                       overrides, fresh, plots, quiet, _build_id(), _progress)
    finally:
        if out is None:
            _shutil.rmtree(folder, ignore_errors=True)
    if out is None:
        results.pop("files", None)
    return results


__all__ = [
    "ExperienceDB",
    "ExperienceQuery",
    "Grasp",
    "Hand",
    "LiftResult",
    "Object",
    "PlannedGrasp",
    "PlanResult",
    "Quality",
    "Scene",
    "StabilityModel",
    "data_dir",
    "evaluate_wrenches",
    "load_hand",
    "load_object",
    "object_from_arrays",
    "run",
    "set_progress",
]
