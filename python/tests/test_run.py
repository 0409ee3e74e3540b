"""tactigrasp.run: the closed loop as `tactigrasp run`, and progress reported to Python."""
import json

import pytest

import tactigrasp as tg
from conftest import SOURCE, cli


def untimed(x):
    """The value without its wall times (keys naming seconds), which vary with the load."""
    if isinstance(x, dict):
        return {k: untimed(v) for k, v in x.items() if "seconds" not in k}
    if isinstance(x, list):
        return [untimed(v) for v in x]
    return x


@pytest.fixture(scope="module")
def problem(small_experience, tmp_path_factory):
    """One pose error on the box, the small experience space, the shipped classifier."""
    spec, _ = small_experience
    d = tmp_path_factory.mktemp("problem")
    p = d / "problem.yaml"
    p.write_text(f"experience_spec: {spec}\nstability_model: {SOURCE / 'models' / 'stability'}\n"
                 "seed: 4\ntrials: 1\nmax_adjustments: 2\n")
    return p


def test_run_matches_the_command_line(problem, small_experience, tmp_path):
    _, db = small_experience
    seen = []
    tg.set_progress(lambda label, done, total: seen.append((label, done, total)))
    try:
        mine = tg.run(str(problem), db=str(db), out=str(tmp_path / "py"), jobs=2)
    finally:
        tg.set_progress(None)
    cli("run", str(problem), "--db", str(db), "--out", str(tmp_path / "cli"), "--no-plot", "--quiet", "--jobs", "2")
    theirs = json.loads((tmp_path / "cli" / "results.json").read_text())
    written = json.loads((tmp_path / "py" / "results.json").read_text())
    for key in ("objects", "overall", "settings", "seed", "trials_per_object"):
        assert untimed(mine[key]) == untimed(theirs[key]) == untimed(written[key]), key
    assert mine["overall"]["grasps"] == 1
    # Progress: the run's two items (with and without adjustment), counts never decreasing.
    runs = [s for s in seen if s[0] == "run"]
    assert runs and runs[-1] == ("run", 2, 2)
    assert all(a[1] <= b[1] for a, b in zip(runs, runs[1:]))


def test_run_without_out_and_a_failing_callback(problem, small_experience):
    _, db = small_experience

    def fail(label, done, total):
        raise KeyError("stop here")

    tg.set_progress(fail)
    try:
        with pytest.raises(KeyError, match="stop here"):
            tg.run(str(problem), db=str(db), seed=5)
    finally:
        tg.set_progress(None)
    r = tg.run(str(problem), db=str(db), seed=5, quiet=True, max_adjustments=1, lift={"shake_deg": 30})
    assert "files" not in r
    assert r["settings"]["max_adjustments"] == 1
    assert r["settings"]["lift"]["shake_deg"] == 30


def test_run_errors(problem, tmp_path):
    with pytest.raises(FileNotFoundError):
        tg.run(str(tmp_path / "none.yaml"))
    with pytest.raises(ValueError, match="trials"):
        tg.run(str(problem), trials=0)
    with pytest.raises(ValueError, match="no_such_key"):
        tg.run(str(problem), sets=["no_such_key=1"], out=str(tmp_path / "x"))
    with pytest.raises(ValueError, match="worm_locks"):
        tg.run(str(problem), lift={"worm_locks": True}, out=str(tmp_path / "y"))
    with pytest.raises(ValueError, match="callable"):
        tg.set_progress(3)
