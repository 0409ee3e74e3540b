#!/usr/bin/python3
"""`tactigrasp view patches --serve PORT`: the page on 127.0.0.1, rebuilt when the watched
folder changes, its build count at /version.

    serve_test.py --cli build/bin/tactigrasp --out DIR
"""
import argparse
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import time
import urllib.request


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def get(port, path):
    with urllib.request.urlopen("http://127.0.0.1:%d%s" % (port, path), timeout=5) as r:
        return r.read().decode("utf-8")


def scene(html):
    return json.loads(re.search(r'<script id="tg-scene" type="application/json">(.*?)</script>', html, re.S).group(1))


def wait(what, f, seconds=30):
    t0 = time.time()
    while time.time() - t0 < seconds:
        try:
            v = f()
            if v:
                return v
        except OSError:
            pass
        time.sleep(0.2)
    raise AssertionError("timed out waiting for " + what)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    out = os.path.abspath(a.out)
    shutil.rmtree(out, ignore_errors=True)
    watched = os.path.join(out, "results")
    os.makedirs(watched)
    patches = os.path.join(watched, "patches.json")
    subprocess.run([a.cli, "explore", "--object", "cup", "--out", patches], check=True, stdout=subprocess.DEVNULL)
    port = free_port()
    page = os.path.join(out, "patches.html")
    server = subprocess.Popen([a.cli, "view", "patches", patches, "--out", page, "--serve", str(port)],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        assert wait("the server", lambda: get(port, "/version")) == "1"
        first = scene(get(port, "/"))
        n = len(first["figures"])
        assert n >= 2, first["figures"]
        # The results change: one patch fewer. The page is rebuilt and its count goes up.
        data = json.load(open(patches))
        data["patches"] = data["patches"][:-1]
        tmp = patches + ".part"
        json.dump(data, open(tmp, "w"))
        os.replace(tmp, patches)
        assert wait("the rebuild", lambda: get(port, "/version") == "2")
        second = scene(get(port, "/"))
        assert len(second["figures"]) == n - 1, (first["figures"], second["figures"])
        assert scene(open(page, encoding="utf-8").read())["figures"] == second["figures"]
        # Only this machine: the listening socket is bound to 127.0.0.1.
        listening = open("/proc/net/tcp").read()
        assert re.search(r"0100007F:%04X 00000000:0000 0A" % port, listening), "not bound to 127.0.0.1 only"
        try:
            urllib.request.urlopen("http://127.0.0.1:%d/other" % port, timeout=5)
            raise AssertionError("an unknown path was served")
        except urllib.error.HTTPError as e:
            assert e.code == 404
    finally:
        server.terminate()
        server.wait(timeout=10)
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
