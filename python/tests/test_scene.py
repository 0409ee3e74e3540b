"""Scene.grasp, grasp_batch, quality and plan: shapes, frames and invariants."""
import numpy as np
import pytest

import tactigrasp as tg


def test_hand(hand):
    assert hand.name == "barrett_bh8_280"
    assert hand.dofs[0] == "spread" and len(hand.dofs) == 4
    assert len(hand.cell_pads) == 96
    assert set(hand.cell_pads) == set(range(len(hand.pads)))


def test_object(scene_of):
    obj = scene_of("box").object
    assert obj.name == "box"
    v = obj.vertices
    assert v.shape[1] == 3 and not v.flags.writeable
    assert obj.faces.shape[1] == 3 and obj.faces.max() == len(v) - 1
    assert obj.mass > 0 and obj.center_of_mass.shape == (3,)


def test_grasp_arrays(scene_of, hand):
    g = scene_of("snapple_bottle").grasp(approach_dir=(1, 0, 0))
    assert g.status == "ok"
    assert set(g.dofs) == set(hand.dofs)
    assert g.tactile.shape == (96,) and not g.tactile.flags.writeable
    assert g.tactile.min() >= 0 and g.tactile.sum() > 0
    c = g.contacts
    assert c.ndim == 2 and c.shape[1] == 6 and len(c) > 0
    np.testing.assert_allclose(np.linalg.norm(c[:, 3:], axis=1), 1.0, rtol=1e-9)
    # Outward normals of a grasp from +x: the contacts surround the bottle's axis.
    assert c[:, 3].min() < 0 < c[:, 3].max()
    t = g.tactile_contacts
    assert t.shape[1] == 9 and len(t) > 0
    # Each activated cell's force is its reading in the frame.
    np.testing.assert_array_equal(t[:, 8], g.tactile[t[:, 0].astype(int)])
    T = g.palm_pose
    assert T.shape == (4, 4)
    np.testing.assert_allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-12)
    assert "palm" in g.links_in_contact


def test_replay_from_yaml(scene_of, tmp_path):
    s = scene_of("box")
    g = s.grasp(approach_dir=(0, 1, 0.2), roll=0.3, spread=0.5)
    f = tmp_path / "g.yaml"
    f.write_text(g.to_yaml())
    again = s.grasp(grasp_file=str(f))
    # The file holds the start pose as position and quaternion: the same grasp to rounding.
    np.testing.assert_allclose(again.start_palm_pose, g.start_palm_pose, rtol=0, atol=1e-12)
    np.testing.assert_allclose(again.palm_pose, g.palm_pose, rtol=0, atol=1e-6)
    assert again.links_in_contact == g.links_in_contact
    # A grasp object replays exactly as its file does.
    same = s.grasp(grasp_file=g)
    np.testing.assert_array_equal(same.palm_pose, again.palm_pose)
    np.testing.assert_array_equal(same.tactile, again.tactile)


def test_batch_equals_one_by_one(scene_of):
    s = scene_of("cup")
    rng = np.random.default_rng(3)
    dirs = rng.normal(size=(8, 3))
    dirs[:, 2] = np.abs(dirs[:, 2]) * 0.3
    rolls = rng.uniform(-0.5, 0.5, 8)
    spreads = rng.uniform(0.0, 1.0, 8)
    batch = s.grasp_batch(dirs, rolls, spreads, threads=2)
    assert len(batch) == 8
    for g, d, r, sp in zip(batch, dirs, rolls, spreads):
        one = s.grasp(approach_dir=d, roll=r, spread=sp)
        assert g.status == one.status
        np.testing.assert_array_equal(g.palm_pose, one.palm_pose)
        np.testing.assert_array_equal(g.dof_values, one.dof_values)
        np.testing.assert_array_equal(g.contacts, one.contacts)
        np.testing.assert_array_equal(g.tactile, one.tactile)
    single = s.grasp_batch(dirs, rolls, spreads, threads=1)
    for a, b in zip(batch, single):
        np.testing.assert_array_equal(a.tactile, b.tactile)


def test_quality_measures(scene_of):
    s = scene_of("box")
    g = s.grasp(approach_dir=(0, 1, 0))
    q = s.quality(g)
    assert q.status == "ok" and q.epsilon > 0 and q.volume > 0
    assert q.value == q.epsilon and q.mu == s.object.friction
    v = s.quality(g, measure="volume")
    assert v.value == q.volume
    both = s.quality(g, measure="graspit")
    assert both.value == pytest.approx(100 * q.epsilon + 30 * q.volume, rel=1e-12)
    # More friction: a larger friction cone, so a larger wrench space.
    assert s.quality(g, mu=1.5).epsilon > s.quality(g, mu=0.3).epsilon
    soft = s.quality(g, contact_model="soft")
    assert soft.status in ("ok", "not_force_closure")


def test_object_from_arrays(hand):
    # A 6 cm cube, outward triangles.
    V = 0.03 * np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)
    F = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                  [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
    obj = tg.object_from_arrays(V, F, mass=0.2, friction=0.7)
    assert obj.mass == pytest.approx(0.2)
    assert obj.friction == 0.7
    np.testing.assert_allclose(obj.center_of_mass, 0, atol=1e-12)
    s = tg.Scene(hand, obj)
    g = s.grasp(approach_dir=(1, 0, 0))
    assert g.status == "ok"
    assert s.quality(g).mu == 0.7


def test_plan_finds_force_closure(scene_of):
    s = scene_of("box")
    r = s.plan(spread=3.0, max_evaluations=150, target_epsilon=0.1)
    assert r.status in ("ok", "below_target")
    best = r.best[0]
    assert best.epsilon > 0
    tr = r.trace
    assert tr.shape[1] == 4 and np.all(np.diff(tr[:, 0]) > 0)
    assert r.evaluations <= 150
    # Replayed from its grasp-file text, the planned grasp has the planned quality.
    assert s.quality(s.grasp(grasp_file=best)).epsilon == best.epsilon


def test_python_threads_share_a_scene(scene_of):
    """Scene.grasp releases the GIL; calls from several Python threads on one scene are
    serialised on its collision world and give the results of one thread."""
    import threading

    s = scene_of("mug")
    dirs = [(1, 0, 0), (0, 1, 0), (-1, 0.2, 0), (1, 1, 0.3)] * 3
    expected = [s.grasp(approach_dir=d).tactile.copy() for d in dirs]
    got = [None] * len(dirs)

    def work(i):
        got[i] = s.grasp(approach_dir=dirs[i]).tactile

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(dirs))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(expected, got):
        np.testing.assert_array_equal(a, b)
