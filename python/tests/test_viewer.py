"""Grasp.to_html: the page `tactigrasp view grasp` writes for the same grasp."""
import json
import re

from conftest import cli


def scene_json(html):
    m = re.search(r'<script id="tg-scene" type="application/json">(.*?)</script>', html, re.S)
    assert m, "no scene in the page"
    return json.loads(m.group(1))


def test_to_html_is_the_command_lines_page(scene_of, tmp_path):
    scene = scene_of("snapple_bottle")
    g = scene.grasp(approach_dir=(1, 0, 0))
    page = tmp_path / "grasp.html"
    g.to_html(str(page))
    cli("view", "grasp", "--object", "snapple_bottle", "--approach-dir", "1,0,0", "--out", str(tmp_path / "cli.html"))
    html = page.read_text(encoding="utf-8")
    assert html == (tmp_path / "cli.html").read_text(encoding="utf-8")
    doc = scene_json(html)
    figures = dict(doc["figures"])
    assert figures["\u03b5 (epsilon)"] == "%.6f" % scene.quality(g).epsilon
    assert [l["name"] for l in doc["layers"]] == ["object", "hand", "tactile cells", "contacts", "friction cones"]
    assert len(doc["layers"][2]["items"]) == len(g.tactile)
    assert doc["legend"]["max"] == g.tactile.max()


def test_to_html_decimates_large_objects_for_display(scene_of, tmp_path):
    g = scene_of("snapple_bottle").grasp(approach_dir=(1, 0, 0))
    page = tmp_path / "coarse.html"
    g.to_html(str(page), max_triangles=1000)
    doc = scene_json(page.read_text(encoding="utf-8"))
    assert any("decimated for display: 3200 -> " in n for n in doc["notes"])
    assert len(doc["layers"][0]["items"][0]["indices"]) <= 3 * 1000
