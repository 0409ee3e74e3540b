"""The scripts in examples/python run, with small budgets, and write what they say."""
import os
import re
import subprocess
import sys

import tactigrasp as tg
from conftest import SOURCE

EXAMPLES = SOURCE / "examples" / "python"


def run_example(name, *args, cwd):
    # The package this test imported, wherever the script runs.
    env = dict(os.environ, PYTHONPATH=os.path.dirname(os.path.dirname(os.path.abspath(tg.__file__))))
    r = subprocess.run([sys.executable, str(EXAMPLES / name), *args], capture_output=True, text=True, cwd=cwd, env=env)
    assert r.returncode == 0, f"{name}: exit {r.returncode}\n{r.stdout}\n{r.stderr}"
    return r.stdout


def is_png(path):
    with open(path, "rb") as f:
        return f.read(8) == b"\x89PNG\r\n\x1a\n"


def test_score_mesh(tmp_path):
    out = run_example("score_mesh.py", str(SOURCE / "models" / "objects" / "rock.off"), "--scale-to", "0.1",
                      "--directions", "6", cwd=tmp_path)
    rows = [line for line in out.splitlines() if re.search(r"\]\s+\w+\s+\d+\s+[\d.]+\s+[\d.]+$", line)]
    assert len(rows) == 6
    eps = [float(r.split()[-2]) for r in rows]
    assert eps == sorted(eps, reverse=True) and eps[0] > 0


def test_plan_and_replay(tmp_path):
    out = run_example("plan_and_replay.py", "--max-evaluations", "120", cwd=tmp_path)
    m = re.search(r"planned epsilon (\S+), replayed from G.yaml: epsilon (\S+),", out)
    assert m and m.group(1) == m.group(2) and float(m.group(1)) > 0
    assert (tmp_path / "G.yaml").exists()


def test_plot_convergence(tmp_path):
    out = run_example("plot_convergence.py", "--max-evaluations", "60", "--algorithms", "LN_BOBYQA,RANDOM",
                      cwd=tmp_path)
    assert "LN_BOBYQA:" in out and "RANDOM:" in out
    assert is_png(tmp_path / "convergence.png")


def test_tactile_image(tmp_path):
    out = run_example("tactile_image.py", "--out", "t.png", cwd=tmp_path)
    assert re.search(r"4 pads in contact, total [\d.]+ N", out)
    assert is_png(tmp_path / "t.png")
