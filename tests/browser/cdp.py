"""A small headless-Chromium driver over the DevTools protocol, standard
library only: used by coordinator/tests/it/browser.rs to load the replay and report
pages, step them, screenshot them and read what they log.

    python3 cdp.py CHROMIUM STEPS.json   # prints one JSON object

Chromium runs with --remote-debugging-pipe (commands on fd 3, answers on
fd 4, each a JSON message ended by a NUL byte), so no port is opened.
STEPS is a list of steps, run in order:
    {"viewport": [W, H]}                  window size (CSS pixels, scale 1)
    {"goto": URL}                         navigate and wait for the load event
    {"eval": JS, "name": K}               evaluate (awaiting a promise); value under K
    {"wait": JS, "timeout_ms": N}         poll until JS is truthy (fails after N ms)
    {"screenshot": PATH}                  PNG of the viewport
The output: {"values": {K: ...}, "errors": [console errors and uncaught
exceptions], "failed": null or the reason a step failed}. Every wait has
a bound; Chromium is killed at the end whatever happened.
"""

import base64
import fcntl
import json
import os
import subprocess
import sys
import tempfile
import time

TIMEOUT_S = 60


class Browser:
    def __init__(self, chromium, profile):
        # The child's fds 3 and 4; the parent's ends above 10 so that the
        # dup2 below cannot clobber one with the other.
        high = lambda fd: fcntl.fcntl(fd, fcntl.F_DUPFD_CLOEXEC, 10)
        r, w = os.pipe()
        to_child_r, self.to_child = high(r), high(w)
        r2, w2 = os.pipe()
        self.from_child, from_child_w = high(r2), high(w2)
        for fd in (r, w, r2, w2):
            os.close(fd)

        def fds():
            os.dup2(to_child_r, 3)
            os.dup2(from_child_w, 4)

        self.proc = subprocess.Popen(
            [
                chromium, "--headless", "--no-sandbox", "--disable-gpu",
                "--disable-background-networking", "--disable-component-update",
                "--disable-sync", "--no-first-run", "--no-default-browser-check",
                "--hide-scrollbars", "--mute-audio", "--remote-debugging-pipe",
                "--user-data-dir=" + profile, "about:blank",
            ],
            # Every other fd of this process closes on exec (PEP 446).
            close_fds=False, preexec_fn=fds,
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        )
        os.close(to_child_r)
        os.close(from_child_w)
        self.buf = b""
        self.next_id = 0
        self.events = []
        self.session = None

    def send(self, method, params=None, session=True, timeout=TIMEOUT_S):
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session and self.session:
            msg["sessionId"] = self.session
        os.write(self.to_child, json.dumps(msg).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            m = self.read(deadline)
            if m.get("id") == self.next_id:
                if "error" in m:
                    raise RuntimeError(method + ": " + json.dumps(m["error"]))
                return m.get("result", {})
            self.events.append(m)

    def read(self, deadline):
        import select
        while b"\0" not in self.buf:
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError("no answer from chromium")
            ready, _, _ = select.select([self.from_child], [], [], left)
            if ready:
                chunk = os.read(self.from_child, 1 << 20)
                if not chunk:
                    raise RuntimeError("chromium closed its pipe")
                self.buf += chunk
        msg, self.buf = self.buf.split(b"\0", 1)
        return json.loads(msg)

    def wait_event(self, method, timeout=TIMEOUT_S):
        deadline = time.monotonic() + timeout
        while True:
            for i, e in enumerate(self.events):
                if e.get("method") == method:
                    del self.events[i]
                    return e
            self.events.append(self.read(deadline))

    def errors(self):
        out = []
        for e in self.events:
            m, p = e.get("method"), e.get("params", {})
            if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append("console: " + " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", [])))
            elif m == "Runtime.exceptionThrown":
                d = p.get("exceptionDetails", {})
                out.append("exception: " + d.get("exception", {}).get("description", d.get("text", "")))
            elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
                out.append("log: " + p["entry"].get("text", ""))
        return out

    def close(self):
        try:
            self.proc.kill()
            self.proc.wait(timeout=10)
        except Exception:
            pass


def evaluate(b, expr):
    r = b.send("Runtime.evaluate", {"expression": expr, "awaitPromise": True, "returnByValue": True})
    if "exceptionDetails" in r:
        raise RuntimeError("evaluating " + expr + ": " + json.dumps(r["exceptionDetails"]))
    return r.get("result", {}).get("value")


def run(chromium, steps):
    values, failed = {}, None
    with tempfile.TemporaryDirectory(prefix="surveil-cdp-") as profile:
        b = Browser(chromium, profile)
        try:
            target = b.send("Target.createTarget", {"url": "about:blank"})["targetId"]
            b.session = b.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
            for m in ("Page.enable", "Runtime.enable", "Log.enable"):
                b.send(m)
            for step in steps:
                if "viewport" in step:
                    w, h = step["viewport"]
                    b.send("Emulation.setDeviceMetricsOverride",
                           {"width": w, "height": h, "deviceScaleFactor": 1, "mobile": False})
                elif "goto" in step:
                    b.send("Page.navigate", {"url": step["goto"]})
                    b.wait_event("Page.loadEventFired")
                elif "eval" in step:
                    values[step["name"]] = evaluate(b, step["eval"])
                elif "wait" in step:
                    deadline = time.monotonic() + step.get("timeout_ms", 10000) / 1000
                    while not evaluate(b, step["wait"]):
                        if time.monotonic() > deadline:
                            raise TimeoutError("waiting for " + step["wait"])
                        time.sleep(0.05)
                elif "screenshot" in step:
                    data = b.send("Page.captureScreenshot", {"format": "png"})["data"]
                    with open(step["screenshot"], "wb") as f:
                        f.write(base64.b64decode(data))
        except Exception as e:  # reported, not raised: the caller decides
            failed = type(e).__name__ + ": " + str(e)
        errors = b.errors()
        b.close()
    return {"values": values, "errors": errors, "failed": failed}


if __name__ == "__main__":
    with open(sys.argv[2]) as f:
        steps = json.load(f)
    print(json.dumps(run(sys.argv[1], steps)))
