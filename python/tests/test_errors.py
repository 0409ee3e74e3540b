"""Bad input raises ValueError or FileNotFoundError with the library's message; nothing crashes."""
import numpy as np
import pytest

import tactigrasp as tg


def test_wrench_arrays():
    with pytest.raises(ValueError, match=r"W: expected an array of shape \(N, 6\), got \(4, 5\)"):
        tg.evaluate_wrenches(np.zeros((4, 5)))
    with pytest.raises(ValueError, match="shape"):
        tg.evaluate_wrenches(np.zeros(6))
    w = np.vstack([np.eye(6), -np.eye(6)])
    w[3, 2] = np.nan
    with pytest.raises(ValueError, match="finite"):
        tg.evaluate_wrenches(w)
    w[3, 2] = np.inf
    with pytest.raises(ValueError, match="finite"):
        tg.evaluate_wrenches(w)
    assert tg.evaluate_wrenches(np.zeros((0, 6))).status == "invalid_input"


def test_hands(tmp_path):
    with pytest.raises(FileNotFoundError, match="barrett_bh8_280"):
        tg.load_hand("no_such_hand")
    with pytest.raises(FileNotFoundError):
        tg.load_hand(str(tmp_path / "missing"))
    with pytest.raises(ValueError, match="hand.yaml"):
        tg.load_hand(str(tmp_path))  # a directory that is not a hand
    f = tmp_path / "file.txt"
    f.write_text("x")
    with pytest.raises(ValueError, match="directory"):
        tg.load_hand(str(f))


def test_objects(tmp_path):
    with pytest.raises(FileNotFoundError, match="no_such.off"):
        tg.load_object(str(tmp_path / "no_such.off"))
    with pytest.raises(ValueError, match="no_such_name"):
        tg.load_object("no_such_name")
    with pytest.raises(ValueError, match="scale_to"):
        tg.load_object("box", scale_to=-1.0)
    bad = tmp_path / "bad.off"
    bad.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")
    with pytest.raises(ValueError, match="bad.off"):
        tg.load_object(str(bad))


def test_arrays_to_objects():
    V = np.random.default_rng(1).normal(size=(8, 3))
    F = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]])
    with pytest.raises(ValueError, match="empty"):
        tg.object_from_arrays(np.zeros((0, 3)), np.zeros((0, 3), dtype=int))
    with pytest.raises(ValueError, match=r"V: expected an array of shape \(N, 3\)"):
        tg.object_from_arrays(V[:, :2], F)
    Vn = V.copy()
    Vn[2, 1] = np.nan
    with pytest.raises(ValueError, match="finite"):
        tg.object_from_arrays(Vn, F)
    with pytest.raises(ValueError, match="vertex 9"):
        tg.object_from_arrays(V, np.array([[0, 1, 9], [0, 2, 3], [0, 3, 1], [1, 3, 2]]))
    with pytest.raises(ValueError, match="vertex -1"):
        tg.object_from_arrays(V, -F)
    with pytest.raises(ValueError, match="mass"):
        tg.object_from_arrays(V, F, mass=-1.0)


def test_grasp_options(scene_of, tmp_path):
    s = scene_of("box")
    with pytest.raises(ValueError, match="non-zero"):
        s.grasp(approach_dir=(0, 0, 0))
    with pytest.raises(ValueError, match="finite"):
        s.grasp(approach_dir=(np.nan, 0, 0))
    with pytest.raises(ValueError, match="shape"):
        s.grasp(approach_dir=(1, 0))
    with pytest.raises(ValueError, match="spread"):
        s.grasp(spread=10.0)
    with pytest.raises(FileNotFoundError, match="grasp_file"):
        s.grasp(grasp_file=str(tmp_path / "none.yaml"))
    bad = tmp_path / "bad.yaml"
    bad.write_text("palm: {position: [0, 0]}\n")
    with pytest.raises(ValueError, match="bad.yaml"):
        s.grasp(grasp_file=str(bad))
    with pytest.raises(ValueError, match="approach_dirs"):
        s.grasp_batch(np.ones((3, 2)))
    with pytest.raises(ValueError, match="rolls"):
        s.grasp_batch(np.ones((3, 3)), rolls=np.zeros(2))
    with pytest.raises(ValueError, match="spread"):
        s.grasp_batch(np.ones((2, 3)), spreads=np.array([0.1, 9.0]))


def test_scene_calls(scene_of):
    s = scene_of("box")
    g = s.grasp()
    with pytest.raises(ValueError, match="contact_model"):
        s.quality(g, contact_model="sticky")
    with pytest.raises(ValueError, match="nope"):
        s.quality(g, measure="nope")
    with pytest.raises(ValueError, match="robust_epsilon.*Scene.plan"):
        s.quality(g, measure="robust_epsilon")
    with pytest.raises(ValueError, match="another scene"):
        scene_of("cup").quality(g)
    with pytest.raises(ValueError, match="mode"):
        s.plan(mode="sideways")
    with pytest.raises(ValueError, match="NOPE"):
        s.plan(algorithm="NOPE")
    with pytest.raises(ValueError, match="no table"):
        s.lift(g)
    t = scene_of("box", table=True)
    tg_ = t.grasp()
    with pytest.raises(ValueError, match="no_such_option"):
        t.lift(tg_, no_such_option=1)
    with pytest.raises(ValueError, match="mu"):
        t.lift(tg_, mu="slippery")
    with pytest.raises(ValueError, match="time_step"):
        t.lift(tg_, time_step=-1.0)


def test_models_and_databases(tmp_path, scene_of):
    with pytest.raises(FileNotFoundError):
        tg.StabilityModel.load(str(tmp_path / "none"))
    with pytest.raises(ValueError):
        tg.StabilityModel.load(str(tmp_path))  # a directory without a model
    with pytest.raises(FileNotFoundError):
        tg.ExperienceDB.open(str(tmp_path / "none.sqlite"))
    junk = tmp_path / "junk.sqlite"
    junk.write_text("not a database")
    with pytest.raises(ValueError, match="junk.sqlite"):
        tg.ExperienceDB.open(str(junk))
    with pytest.raises(ValueError, match="Grasp"):
        tg.StabilityModel.load().predict("a grasp")
