"""The same inputs and seed give bit-identical figures from Python and `tactigrasp ... --json`."""
import numpy as np
import pytest

import tactigrasp as tg
from conftest import cli, cli_json


def test_grasp(scene_of, hand):
    j = cli_json("grasp", "--object", "snapple_bottle", "--approach-dir", "1,0.2,0", "--roll", "0.1")
    g = scene_of("snapple_bottle").grasp(approach_dir=(1, 0.2, 0), roll=0.1)
    assert g.status == j["status"]
    assert g.dofs == j["dofs"]
    assert g.links_in_contact == j["links_in_contact"]
    assert g.palm_pose.tolist() == j["palm_pose"]["matrix"]
    assert g.start_palm_pose.tolist() == j["start_palm_pose"]["matrix"]
    # Free space: the world is the object frame, every contact is on the object; the normals
    # are the unit normals quality uses (checked bit for bit against `quality` below).
    assert g.contacts[:, :3].tolist() == [c["point"] for c in j["contacts"]]
    np.testing.assert_allclose(g.contacts[:, 3:], [c["object_normal"] for c in j["contacts"]], rtol=0, atol=1e-15)
    assert g.tactile.tolist() == j["tactile"]["frame"]
    assert [c[8] for c in g.tactile_contacts.tolist()] == [c["force"] for c in j["tactile"]["contacts"]]
    assert g.approach_travel == j["approach_travel"]


def test_quality_point_and_soft(scene_of):
    for obj, args, kwargs in [
        ("box", ["--approach-dir", "0,1,0"], {}),
        ("rock", ["--contact-model", "soft", "--mu", "0.8"], {"contact_model": "soft", "mu": 0.8}),
    ]:
        j = cli_json("quality", "--object", obj, *args)
        s = scene_of(obj)
        g = s.grasp(approach_dir=(0, 1, 0)) if "--approach-dir" in args else s.grasp()
        q = s.quality(g, **kwargs)
        assert (q.status, q.epsilon, q.volume, q.facets, q.mu) == (
            j["status"], j["epsilon"], j["volume"], j["facets"], j["mu"]), obj
        if not kwargs:  # point contacts: the grasp's contacts are the ones scored
            assert g.contacts.tolist() == [c["position"] + c["normal"] for c in j["contacts"]]


def test_plan(scene_of, tmp_path):
    out = tmp_path / "G.yaml"
    j = cli_json("plan", "--object", "box", "--spread", "3.0", "--max-evaluations", "120", "--target-epsilon", "0.1",
                 "--seed", "3", "--out", str(out))
    r = scene_of("box").plan(spread=3.0, max_evaluations=120, target_epsilon=0.1, seed=3)
    assert r.status == j["status"] and r.evaluations == j["evaluations"] and r.mode == j["mode"]
    assert [(b.epsilon, b.volume, b.energy) for b in r.best] == [
        (b["epsilon"], b["volume"], b["energy"]) for b in j["best"]]
    assert [b.dofs for b in r.best] == [b["dofs"] for b in j["best"]]
    trace = r.trace
    assert trace[:, [0, 2, 3]].tolist() == [[t[0], t[2], t[3]] for t in j["trace"]]
    assert r.best[0].to_yaml() == out.read_text()


def test_warm_plan(scene_of, tmp_path):
    s = scene_of("cup")
    start = s.grasp(approach_dir=(1, 1, 0))
    f = tmp_path / "start.yaml"
    f.write_text(start.to_yaml())
    j = cli_json("plan", "--object", "cup", "--from-grasp", str(f), "--max-evaluations", "60")
    r = s.plan(mode="warm", from_grasp=start, max_evaluations=60)
    assert j["mode"] == "warm"
    assert [b.epsilon for b in r.best] == [b["epsilon"] for b in j["best"]]
    assert r.trace[:, 3].tolist() == [t[3] for t in j["trace"]]


def test_lift(scene_of):
    j = cli_json("lift", "--object", "cup", "--approach-dir", "1,0,0", "--non-backdrivable", "--worm-lock",
                 "--seed", "2", "--set", "shake_deg=30", "--set", "link_contacts=3")
    s = scene_of("cup", table=True)
    g = s.grasp(approach_dir=(1, 0, 0))
    r = s.lift(g, seed=2, non_backdrivable=True, worm_lock=True, shake_deg=30, link_contacts=3)
    assert r.options == j["options"]
    mine, theirs = r.as_dict(), j["lift"]
    mine.pop("wall_time")
    theirs.pop("wall_time")
    assert mine == theirs
    assert (r.score, r.fell, r.peak_slip_mm, r.status) == (
        theirs["score"], theirs["fell"], theirs["peak_slip_mm"], theirs["status"])
    assert r.joint_limit.tolist() == theirs["joint_limit"]
    assert r.peak_joint_effort.tolist() == theirs["peak_joint_effort"]
    # The hand's limits hold: no joint pushes past its drive's bound (feedback is read after
    # the step, hence the tolerance the physics tests allow).
    assert len(r.joint_limit) == len(g.joints)
    assert all(e <= 1.05 * lim for e, lim in zip(r.peak_joint_effort, r.joint_limit))


def test_stability_predict(scene_of):
    j = cli_json("stability", "predict", "--object", "cup", "--approach-dir", "1,0.3,0")
    g = scene_of("cup").grasp(approach_dir=(1, 0.3, 0))
    stable, value = tg.StabilityModel.load().predict(g)
    assert (stable, value) == (j["stable"], j["decision_value"])
    assert g.tactile.tolist() == j["tactile_frame"]


def test_experience_query(small_experience, scene_of):
    _, db = small_experience
    j = cli_json("experience", "query", "--db", str(db), "--object", "box", "--approach-dir", "1,0.1,0")
    g = scene_of("box", table=True).grasp(approach_dir=(1, 0.1, 0))
    q = tg.ExperienceDB.open(str(db)).query(g)
    assert q.decision == j["decision"]
    assert q.distances.tolist() == [n["distance"] for n in j["neighbours"]]
    assert q.stable_ids == [n["stable_id"] for n in j["neighbours"]]
    if "adjustment" in j:
        assert q.selected_change.tolist() == j["adjustment"]["selected_change"]
        assert q.used == j["adjustment"]["used"]


def test_plan_from_experience(small_experience, scene_of, tmp_path):
    """Scene.plan(experience=...) re-plans from the database's neighbours as `plan --experience`."""
    _, db = small_experience
    failed = tmp_path / "failed.yaml"
    cli("plan", "--object", "box", "--table", "--approach-dir", "1,0.1,0", "--max-evaluations", "5",
        "--out", str(failed))
    common = ("--object", "box", "--table", "--from-grasp", str(failed), "--max-evaluations", "24", "--threads", "1")
    j = cli_json("plan", *common, "--experience", str(db), "--k-starts", "1")
    assert j["experience"]["k_starts"] == 1 and len(j["experience"]["neighbours"]) == 1
    assert j["starts"] == 2  # the neighbour's, then the failed grasp's
    r = scene_of("box", table=True).plan(mode="warm", from_grasp=str(failed), experience=tg.ExperienceDB.open(str(db)),
                                         k_starts=1, max_evaluations=24, threads=1)
    assert r.evaluations == j["evaluations"]
    assert [b.epsilon for b in r.best] == [b["epsilon"] for b in j["best"]]
    # Without the database: one start, the failed grasp's.
    assert cli_json("plan", *common)["starts"] == 1
    with pytest.raises(ValueError, match="k_starts"):
        scene_of("box", table=True).plan(mode="warm", from_grasp=str(failed),
                                         experience=tg.ExperienceDB.open(str(db)), k_starts=0)
