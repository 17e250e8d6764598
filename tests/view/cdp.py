"""A small Chrome DevTools Protocol client over --remote-debugging-pipe.

Python 3 standard library only: the browser reads commands on fd 3 and
writes replies and events on fd 4, each a JSON object followed by a NUL
byte, so no WebSocket client and no npm package is needed at test time.
One browser process; one page (target) attached with flatten=True, so the
page's commands carry its sessionId.
"""

import json
import os
import select
import shutil
import signal
import subprocess
import tempfile
import time


class CdpError(RuntimeError):
    pass


def find_browser():
    """The first headless-capable Chromium on PATH (Debian's packages), or None."""
    env = os.environ.get("VFIX_BROWSER")
    if env:
        return env if os.access(env, os.X_OK) else None
    for name in ("chromium-headless-shell", "chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    return None


class Browser:
    def __init__(self, executable, extra_args=(), width=1280, height=800):
        to_browser_r, self._to_browser_w = os.pipe()
        self._from_browser_r, from_browser_w = os.pipe()

        def child_fds():  # the browser expects the pipe on fds 3 and 4
            os.dup2(to_browser_r, 3)
            os.dup2(from_browser_w, 4)

        # a throw-away profile: nothing in ~/.config, and runs do not share state
        self._profile = tempfile.TemporaryDirectory(prefix="vfix-browser-", ignore_cleanup_errors=True)
        args = [executable, "--headless", "--remote-debugging-pipe",
                f"--user-data-dir={self._profile.name}",
                # root in a container has no user namespace for the sandbox
                "--no-sandbox",
                # WebGL without a GPU: Chromium's bundled SwiftShader
                "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                # ...for WebGL alone: compositing the page and its 2D canvases
                # (the plots) in SwiftShader too backs the GPU process up by
                # seconds on a loaded machine (a readPixels waited 4.2 s, 39 ms
                # with these two)
                "--disable-gpu-compositing", "--disable-accelerated-2d-canvas",
                "--no-first-run", "--no-default-browser-check", "--disable-extensions",
                "--disable-background-networking", "--disable-component-update",
                "--disable-features=Translate,MediaRouter",
                f"--window-size={width},{height}", *extra_args, "about:blank"]
        # its own process group: close() ends the renderer and GPU processes
        # with it (they would otherwise outlive it for a moment, writing to
        # the profile being removed)
        self.proc = subprocess.Popen(args, pass_fds=(3, 4), preexec_fn=child_fds, start_new_session=True,
                                     stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL)
        os.close(to_browser_r)
        os.close(from_browser_w)
        self._buf = b""
        self._next_id = 0
        self.events = []  # every event received, in order: dicts with method, params, sessionId
        self.session = None

    # -- transport ------------------------------------------------------------
    def _read_message(self, deadline):
        while b"\0" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0:
                raise CdpError("the browser did not answer in time")
            ready, _, _ = select.select([self._from_browser_r], [], [], left)
            if not ready:
                continue
            chunk = os.read(self._from_browser_r, 1 << 20)
            if not chunk:
                raise CdpError(f"the browser closed its pipe (exit status {self.proc.poll()})")
            self._buf += chunk
        raw, self._buf = self._buf.split(b"\0", 1)
        return json.loads(raw)

    def send(self, method, params=None, session=True):
        self._next_id += 1
        msg = {"id": self._next_id, "method": method, "params": params or {}}
        if session and self.session:
            msg["sessionId"] = self.session
        data = json.dumps(msg).encode() + b"\0"
        while data:
            n = os.write(self._to_browser_w, data)
            data = data[n:]
        return self._next_id

    def call(self, method, params=None, session=True, timeout=10.0):
        """Send a command and wait for its reply; events meanwhile go to self.events."""
        want = self.send(method, params, session)
        deadline = time.monotonic() + timeout
        while True:
            msg = self._read_message(deadline)
            if msg.get("id") == want:
                if "error" in msg:
                    raise CdpError(f"{method}: {msg['error'].get('message')} ({msg['error']})")
                return msg.get("result", {})
            if "method" in msg:
                self.events.append(msg)

    def pump(self, seconds):
        """Collect events for a while (the page runs on its own meanwhile)."""
        deadline = time.monotonic() + seconds
        try:
            while True:
                msg = self._read_message(deadline)
                if "method" in msg:
                    self.events.append(msg)
        except CdpError as e:
            if "in time" not in str(e):
                raise

    # -- the page ---------------------------------------------------------------
    def open_page(self):
        target = self.call("Target.createTarget", {"url": "about:blank"}, session=False)["targetId"]
        self.session = self.call("Target.attachToTarget", {"targetId": target, "flatten": True},
                                 session=False)["sessionId"]
        for domain in ("Runtime.enable", "Page.enable", "Log.enable"):
            self.call(domain)

    def navigate(self, url):
        result = self.call("Page.navigate", {"url": url})
        if result.get("errorText"):
            raise CdpError(f"navigating to {url}: {result['errorText']}")

    def evaluate(self, expression, timeout=10.0):
        """The value of a JavaScript expression in the page (awaited if it is a promise)."""
        r = self.call("Runtime.evaluate", {"expression": expression, "returnByValue": True,
                                           "awaitPromise": True}, timeout=timeout)
        if "exceptionDetails" in r:
            d = r["exceptionDetails"]
            text = d.get("exception", {}).get("description") or d.get("text")
            raise CdpError(f"evaluating {expression[:60]!r}: {text}")
        return r["result"].get("value")

    def wait_for(self, expression, timeout, poll=0.05):
        """Poll a JavaScript expression until it is truthy; its value, or None at the timeout."""
        deadline = time.monotonic() + timeout
        while True:
            value = self.evaluate(expression)
            if value:
                return value
            if time.monotonic() >= deadline:
                return None
            self.pump(poll)

    def problems(self, since=0):
        """Console errors, uncaught exceptions and error log entries among the events."""
        out = []
        for e in self.events[since:]:
            m, p = e.get("method"), e.get("params", {})
            if m == "Runtime.exceptionThrown":
                d = p.get("exceptionDetails", {})
                out.append("exception: " + (d.get("exception", {}).get("description") or d.get("text", "")))
            elif m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append("console.error: " + " ".join(str(a.get("value", a.get("description", "")))
                                                         for a in p.get("args", [])))
            elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
                entry = p["entry"]
                out.append(f"log ({entry.get('source')}): {entry.get('text')} {entry.get('url', '')}".rstrip())
        return out

    def close(self):
        # SIGTERM: Chromium exits at once (Browser.close takes about a second
        # to tear the profile down, which a throw-away profile does not need).
        try:
            os.killpg(self.proc.pid, signal.SIGTERM)  # the group this client started
        except ProcessLookupError:
            pass
        try:
            self.proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait()
        for fd in (self._to_browser_w, self._from_browser_r):
            try:
                os.close(fd)
            except OSError:
                pass
        # the renderer and GPU processes exit just after the browser: give
        # them a moment before the profile is removed
        for _ in range(20):
            try:
                shutil.rmtree(self._profile.name)
                break
            except FileNotFoundError:
                break
            except OSError:
                time.sleep(0.05)
        shutil.rmtree(self._profile.name, ignore_errors=True)
