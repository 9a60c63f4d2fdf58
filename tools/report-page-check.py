#!/usr/bin/python3
"""Opens a study report (index.html) in headless Chromium and checks it as a reader would use it:
the page loads without a console error or an uncaught exception, dragging the first A/B slider
with the mouse wipes its image, and every other slider moves its image when its value changes.
Optionally saves a screenshot. Talks to Chromium over the DevTools protocol (Debian packages
chromium and python3-websocket).

    tools/report-page-check.py REPORT/index.html [--screenshot OUT.png [--scroll SELECTOR]] [--width 1400 --height 1000]

Prints one JSON line (sliders checked, console messages) and exits 1 on any failure."""
import argparse
import base64
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.request

import websocket  # python3-websocket


class Page:
    def __init__(self, ws_url):
        self.ws = websocket.create_connection(ws_url, timeout=60)
        self.next_id = 0
        self.events = []

    def call(self, method, **params):
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == self.next_id:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})
            self.events.append(msg)

    def wait_for(self, event, seconds=60):
        deadline = time.time() + seconds
        while time.time() < deadline:
            for e in self.events:
                if e.get("method") == event:
                    return e
            self.ws.settimeout(max(0.1, deadline - time.time()))
            self.events.append(json.loads(self.ws.recv()))
        raise RuntimeError(f"no {event} within {seconds} s")

    def js(self, expression):
        r = self.call("Runtime.evaluate", expression=expression, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in r:
            raise RuntimeError(f"{expression[:60]}…: {r['exceptionDetails']}")
        return r["result"].get("value")


def start_chromium(profile):
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if not exe:
        sys.exit("error: chromium not found (Debian: apt-get install chromium)")
    proc = subprocess.Popen([exe, "--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run",
                             "--remote-debugging-port=0", f"--user-data-dir={profile}", "about:blank"],
                            stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
    for line in proc.stderr:  # "DevTools listening on ws://127.0.0.1:PORT/devtools/browser/…"
        m = re.search(r"ws://127\.0\.0\.1:(\d+)/", line)
        if m:
            return proc, int(m.group(1))
    sys.exit("error: chromium exited before it listened for DevTools")


def console_problems(events):
    out = []
    for e in events:
        p = e.get("params", {})
        if e.get("method") == "Runtime.exceptionThrown":
            out.append("exception: " + p["exceptionDetails"].get("text", "") + " " +
                       str(p["exceptionDetails"].get("exception", {}).get("description", "")))
        elif e.get("method") == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert", "warning"):
            out.append(p["type"] + ": " + " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", [])))
        elif e.get("method") == "Log.entryAdded" and p["entry"]["level"] in ("error", "warning"):
            out.append("log " + p["entry"]["level"] + ": " + p["entry"]["text"])
    return out


# Drags the first slider from its middle to a fifth of its width with the mouse; then sets every
# slider to 10 through an input event. Returns what the wiped image's clip-path was and became.
FIRST_SLIDER = """(() => { const s = document.querySelector('.ab input[type=range]'); if (!s) return null;
  const r = s.getBoundingClientRect(); s.scrollIntoView({block: 'center'}); const q = s.getBoundingClientRect();
  return {x: q.left, y: q.top + q.height / 2, w: q.width, clip: s.parentElement.querySelector('img.top').style.clipPath}; })()"""
EVERY_SLIDER = """[...document.querySelectorAll('.ab')].map(ab => { const s = ab.querySelector('input[type=range]');
  const img = ab.querySelector('img.top'); const before = getComputedStyle(img).clipPath;
  s.value = 10; s.dispatchEvent(new Event('input', {bubbles: true}));
  return [before, getComputedStyle(img).clipPath]; })"""


def check(page, html):
    page.call("Runtime.enable")
    page.call("Log.enable")
    page.call("Page.enable")
    page.call("Page.navigate", url="file://" + os.path.abspath(html))
    page.wait_for("Page.loadEventFired")
    failures = []
    first = page.js(FIRST_SLIDER)
    if first is None:
        return ["the page has no A/B slider"], 0
    for kind, x in (("mousePressed", first["x"] + first["w"] / 2), ("mouseMoved", first["x"] + first["w"] * 0.2),
                    ("mouseReleased", first["x"] + first["w"] * 0.2)):
        page.call("Input.dispatchMouseEvent", type=kind, x=x, y=first["y"], button="left",
                  buttons=0 if kind == "mouseReleased" else 1, clickCount=1)
    dragged = page.js("document.querySelector('.ab img.top').style.clipPath")
    # Dragged to 20%: the image shows left of the handle, inset 80% from the right (±5).
    m = re.match(r"inset\(0(?:px)? (\d+(?:\.\d+)?)% 0(?:px)? 0(?:px)?\)", dragged or "")
    if not m or abs(float(m.group(1)) - 80) > 5:
        failures.append(f"dragging the first slider to 20% left its image clipped as '{dragged}' (was '{first['clip']}')")
    moved = page.js(EVERY_SLIDER)
    for i, (before, after) in enumerate(moved):
        if before == after or "90%" not in after:
            failures.append(f"slider {i}: its image stayed clipped as '{before}' -> '{after}'")
    return failures, len(moved)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("html")
    ap.add_argument("--screenshot")
    ap.add_argument("--width", type=int, default=1400)
    ap.add_argument("--height", type=int, default=1000)
    ap.add_argument("--scroll", help="CSS selector of the element the screenshot starts at (default: the top)")
    a = ap.parse_args()
    if not os.path.isfile(a.html):
        sys.exit(f"error: {a.html}: no such report")
    profile = tempfile.mkdtemp(prefix="afterglow-chromium-")
    proc, port = start_chromium(profile)
    try:
        targets = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json"))
        page = Page(next(t for t in targets if t["type"] == "page")["webSocketDebuggerUrl"])
        page.call("Emulation.setDeviceMetricsOverride", width=a.width, height=a.height, deviceScaleFactor=1, mobile=False)
        failures, sliders = check(page, a.html)
        time.sleep(0.2)  # late console messages
        page.call("Runtime.evaluate", expression="0")
        problems = console_problems(page.events)
        if a.screenshot:
            page.js("window.scrollTo(0, 0)" if not a.scroll else
                    f"document.querySelector({json.dumps(a.scroll)}).scrollIntoView({{block: 'start'}})")
            shot = page.call("Page.captureScreenshot", format="png")
            with open(a.screenshot + ".tmp", "wb") as f:
                f.write(base64.b64decode(shot["data"]))
            os.replace(a.screenshot + ".tmp", a.screenshot)
    finally:
        proc.terminate()
        proc.wait(timeout=30)
        shutil.rmtree(profile, ignore_errors=True)
    print(json.dumps({"sliders": sliders, "console": problems, "failures": failures}))
    if problems or failures:
        for p in problems + failures:
            print(f"error: {a.html}: {p}", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
