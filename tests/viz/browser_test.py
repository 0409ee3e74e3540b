#!/usr/bin/python3
"""The viewer's pages in a real browser: `tactigrasp view` writes a page, headless Chromium
(Debian's chromium, networking disabled) draws it from its fixed camera to a screenshot, and
the screenshot is checked: object and hand pixels where the scene puts them, the tactile
legend drawn, the page's status line logged and no error on the console.

    browser_test.py CASE --cli build/bin/tactigrasp --source SRC --out DIR

CASE is grasp, patches or trial. Exit 77 (ctest: skipped) when chromium is missing.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import matplotlib.image
import numpy as np

WIDTH, HEIGHT, PANEL = 1100, 700, 300  # the window; the side panel's width (viewer.css)
VIEW_W = WIDTH - PANEL - 1             # the 3-D view is the rest, left of the panel's border


def run(cmd, **kw):
    print("+", " ".join(cmd), flush=True)
    return subprocess.run(cmd, check=True, **kw)


def make_pages(case, cli, source, out):
    """Writes the case's page with the command line; returns its path."""
    page = os.path.join(out, case + ".html")
    if case == "grasp":
        # The bottle grasped from +x: the fixed camera looks from -y, so the hand is on the right.
        run([cli, "view", "grasp", "--object", "snapple_bottle", "--approach-dir", "1,0,0", "--out", page])
    elif case == "patches":
        scene = ["--object", "detergent_bottle", "--table", "--pose-error", "0.01", "-0.02", "10"]
        patches = os.path.join(out, "patches.json")
        run([cli, "explore"] + scene + ["--out", patches], stdout=subprocess.DEVNULL)
        run([cli, "view", "patches", patches] + scene + ["--out", page])
    elif case == "trial":
        problem = os.path.join(source, "tests", "viz", "trial.yaml")
        run_dir = os.path.join(out, "trial-run")
        shutil.rmtree(run_dir, ignore_errors=True)
        run([cli, "run", problem, "--out", run_dir, "--no-plot", "--quiet", "--fresh"], stdout=subprocess.DEVNULL)
        run([cli, "view", "trial", problem, "--run", run_dir, "--object", "box", "--trial", "0", "--out", page])
    else:
        raise SystemExit("unknown case " + case)
    return page


def check_offline(page, assets):
    """No element loads anything, and every URL in the page is one of the inlined libraries'
    own strings (namespaces and credits), not a reference of the page's."""
    html = open(page, encoding="utf-8").read()
    assert not re.search(r"<(script|link|img|iframe|source)\b[^>]*\b(src|href)\s*=", html, re.I), \
        "an element loads an external resource"
    library = ""
    for name in ("three.min.js", "OrbitControls.js"):
        library += open(os.path.join(assets, name), encoding="utf-8").read()
    urls = set(re.findall(r"https?://[^\s\"'<>)]+", html))
    foreign = sorted(u for u in urls if u not in library)
    assert not foreign, "the page references " + ", ".join(foreign)
    return len(html.encode("utf-8"))


def screenshot(page, png):
    """Chromium draws the page (WebGL through SwiftShader, all networking sent to a closed
    port); returns its log."""
    with tempfile.TemporaryDirectory() as profile:
        cmd = ["chromium", "--headless", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader",
               "--enable-unsafe-swiftshader", "--proxy-server=127.0.0.1:9", "--proxy-bypass-list=<-loopback>",
               "--no-first-run", "--user-data-dir=" + profile, "--hide-scrollbars", "--enable-logging=stderr",
               "--v=0", "--window-size=%d,%d" % (WIDTH, HEIGHT), "--screenshot=" + png, "file://" + page]
        t0 = time.time()
        r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=120)
        print("chromium: %.1f s, exit %d" % (time.time() - t0, r.returncode))
        log = r.stderr.decode("utf-8", "replace")
        assert r.returncode == 0 and os.path.exists(png), "chromium failed:\n" + log[-3000:]
        return log


def check_log(log):
    """The page's status line, and no error: the page reports every error, uncaught exception
    and warning as tgview-error; a blocked request would show as a failed load."""
    errors = [l for l in log.splitlines() if "tgview-error" in l or "Uncaught" in l or "Failed to load resource" in l]
    assert not errors, "console errors:\n" + "\n".join(errors)
    m = re.search(r'"tgview: ok (\{.*?\})"', log)
    assert m, "the page logged no status line:\n" + log[-3000:]
    import json
    return json.loads(m.group(1))


def masks(png):
    rgb = matplotlib.image.imread(png)[:, :, :3].astype(float)
    assert rgb.shape[:2] == (HEIGHT, WIDTH), rgb.shape
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    return rgb, {
        # The object's blue (opaque, or the ghost's blend with the background).
        "object": (b - r > 0.08) & (b - g > 0.04),
        # The hand's green.
        "hand": (g - r > 0.1) & (g - b > 0.06),
        # The patches' warm colours (orange, red, purple, brown: little green).
        "patch": (r - g > 0.25),
    }


def region(mask, name, min_fraction):
    """Pixels of `mask` in the 3-D view: their share and centroid (x, y)."""
    view = mask[:, :VIEW_W]
    n = int(view.sum())
    share = n / view.size
    assert share >= min_fraction, "%s: %.2f %% of the view, expected >= %.2f %%" % (name, 100 * share, 100 * min_fraction)
    ys, xs = np.nonzero(view)
    c = (xs.mean(), ys.mean())
    print("%s: %.1f %% of the view, centroid (%.0f, %.0f)" % (name, 100 * share, c[0], c[1]))
    return c


def check_legend(rgb):
    """The legend's bar in the view's bottom-left corner (viewer.css #tg-legend): the scale's
    white-to-dark-red stops."""
    box = rgb[HEIGHT - 110:HEIGHT, 0:230]
    r, g, b = box[..., 0], box[..., 1], box[..., 2]
    dark_red = ((r > 0.5) & (g < 0.3) & (b < 0.3)).sum()
    yellow = ((r > 0.9) & (g > 0.75) & (b < 0.6)).sum()
    assert dark_red > 30 and yellow > 30, "no legend bar (dark red %d, yellow %d pixels)" % (dark_red, yellow)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("--cli", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    if shutil.which("chromium") is None:
        print("SKIPPED: chromium is not installed (bash cmake/install-deps.sh installs it)")
        return 77
    os.makedirs(a.out, exist_ok=True)
    cli, out = os.path.abspath(a.cli), os.path.abspath(a.out)
    page = make_pages(a.case, cli, a.source, out)
    size = check_offline(page, os.path.join(os.path.dirname(os.path.dirname(cli)), "share", "tactigrasp", "viewer"))
    print("%s: %.1f kB" % (page, size / 1024))
    png = os.path.join(out, a.case + ".png")
    status = check_log(screenshot(page, png))
    print("status:", status)
    rgb, m = masks(png)
    if a.case in ("grasp", "trial"):
        assert status["legend"], "the page has no legend"
        check_legend(rgb)
        obj = region(m["object"], "object", 0.03)
        hand = region(m["hand"], "hand", 0.02)
        # The object is what the camera frames: near the view's centre.
        assert 0.25 * VIEW_W < obj[0] < 0.75 * VIEW_W and 0.2 * HEIGHT < obj[1] < 0.8 * HEIGHT, obj
        # The palm approached from +x, which the camera (from -y) shows on the right.
        assert hand[0] > obj[0] + 40, (hand, obj)
        if a.case == "trial":
            # execute, sense, estimate, query, adjust, sense, estimate, lift, then the lift's samples
            assert status["frames"] > 8, status
    else:
        ghost = region(m["object"], "true object (ghost)", 0.03)
        hand = region(m["hand"], "hand", 0.01)
        patch = region(m["patch"], "patches", 0.005)
        assert hand[0] > ghost[0] + 40, (hand, ghost)
        # The patches lie on the object's surface where the fingers touched it: between the
        # object's centre and the palm, left of the palm.
        assert ghost[0] - 0.15 * VIEW_W < patch[0] < hand[0], (ghost, patch, hand)
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
