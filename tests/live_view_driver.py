#!/usr/bin/env python3
"""Headless Chromium on the live view, through chromedriver (W3C WebDriver: plain HTTP JSON).

live_view_driver.py URL_FILE WORK [--robots N] [--min-fps F] [--seconds S]
  Starts the browser, then writes WORK/browser.ready and waits for URL_FILE (Chromium takes
  seconds to start: the run begins once it is up), which holds "URL PROCESSES", opens the URL,
  waits until the page has drawn N robots, shows the run's processes and its step counter has
  risen, takes two screenshots a second apart (they must differ), then waits for the run's end
  and checks that the page says it ended and why. Prints what the page measured of itself
  (fps, draw ms, latency from publication to drawing) as one JSON line "LIVE {...}".
  --measure: no screenshots before the end (each stalls the page: bench/bench_watch.sh).
Exit 0 if every check passed, 1 otherwise (the reason on stdout)."""
import argparse
import base64
import hashlib
import json
import re
import sys
import time
import urllib.error
import urllib.request

DRIVER = "http://127.0.0.1:9515"


def call(method, path, body=None):
    req = urllib.request.Request(DRIVER + path, method=method,
                                 data=None if body is None else json.dumps(body).encode(),
                                 headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=120) as r:
        return json.load(r)["value"]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("url_file")
    p.add_argument("work")
    p.add_argument("--robots", type=int, required=True)
    p.add_argument("--min-fps", type=float, default=0)
    p.add_argument("--seconds", type=float, default=120)
    p.add_argument("--measure", action="store_true",
                   help="no screenshots before the end: each stalls the page and would be measured")
    a = p.parse_args()
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
             f"--user-data-dir={a.work}/profile", "--window-size=1200,900"]
    caps = {"capabilities": {"alwaysMatch": {"goog:chromeOptions": {
        "binary": "/usr/bin/chromium", "args": flags}}}}
    sid = call("POST", "/session", caps)["sessionId"]
    fail = []
    live = {}
    try:
        open(f"{a.work}/browser.ready", "w").close()
        deadline = time.time() + a.seconds
        url = ""
        while not url and time.time() < deadline:
            try:
                url, procs = open(a.url_file).read().split()
                a.procs = int(procs)
            except FileNotFoundError:
                time.sleep(0.05)
        call("POST", f"/session/{sid}/url", {"url": url})
        state = lambda: call("POST", f"/session/{sid}/execute/sync",
                             {"script": "return window.swarmformLive || null", "args": []}) or {}
        shot = lambda name: base64.b64decode(call("GET", f"/session/{sid}/screenshot"))
        first_step = None
        while time.time() < deadline:  # the run in full swing on the page
            live = state()
            step = live.get("step") or 0
            if first_step is None and live.get("robotsDrawn"):
                first_step = step
            if (first_step is not None and step >= first_step + 10 and
                    live.get("robotsDrawn") == a.robots and live.get("procRows") == a.procs):
                break
            time.sleep(0.1)
        else:
            fail.append(f"the page did not show {a.robots} robots, {a.procs} processes and a "
                        f"rising step within {a.seconds} s: {json.dumps(live)[:400]}")
        if not fail and not a.measure:
            one = shot("live_1.png")
            time.sleep(1.0)
            two = shot("live_2.png")
            open(f"{a.work}/live_1.png", "wb").write(one)
            open(f"{a.work}/live_2.png", "wb").write(two)
            if hashlib.sha256(one).digest() == hashlib.sha256(two).digest():
                fail.append("two screenshots a second apart are the same")
        if not fail:
            while time.time() < deadline and not state().get("ended"):
                time.sleep(0.2)
            time.sleep(1.0)  # the last frames and the banner
            live = state()
            open(f"{a.work}/live_end.png", "wb").write(shot("live_end.png"))
            banner = live.get("banner", "")
            if not live.get("ended"):
                fail.append("the page never said that the run ended")
            elif live.get("status", {}).get("formed"):
                if not re.search(r"formed at step \d+", banner):
                    fail.append(f"a formed run's banner says {banner!r}")
            elif not live.get("status", {}).get("reason") or live["status"]["reason"] not in banner:
                fail.append(f"an unformed run's banner does not say why: {banner!r}")
            if a.min_fps and (live.get("fps") or 0) < a.min_fps:
                fail.append(f"the page drew {live.get('fps')} fps < {a.min_fps}")
            # It draws only what changed: a page that kept up drew (nearly) every frame it got.
            if a.min_fps and (live.get("draws") or 0) < 0.8 * (live.get("frames") or 0):
                fail.append(f"the page drew {live.get('draws')} times for {live.get('frames')} frames")
    finally:
        call("DELETE", f"/session/{sid}")
    print("LIVE " + json.dumps({k: live.get(k) for k in
                                ("frames", "draws", "step", "robotsDrawn", "procRows", "fps",
                                 "drawMs", "latency", "transit", "banner")}))
    if fail:
        print("FAIL: " + "; ".join(fail))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
