#!/usr/bin/env python3
"""The live view in a real browser (issue 21, docs/view-page.md).

Debian's headless Chromium, driven over the DevTools protocol (cdp.py, a
stdlib client over --remote-debugging-pipe), loads the page that `vfix run
SCRIPT --view` serves and checks, with one browser process:
  1. the page loads with no console error, no uncaught exception and no
     error log entry, and the WebSocket delivers hello, scene, mesh, frames;
  2. the canvas shows the mesh: at the projected centroids of the mesh's
     triangles the drawn pixels differ from the background, and they change
     when the mesh alone is hidden;
  3. the displayed master force (#master-force) updates during the run and
     its final value matches the run's JSON report within 1 %;
  4. the page reconnects, without a reload, when the engine is started again
     on the same address, and shows the new run: with --view-allow-changes
     a gain changed from the page is refused without a unit and goes
     through with one (the engine's reload); with --warn-script the run's
     warnings show in the page's log in the report's words;
  5. a bag replays: the first run is recorded (--record), and `vfix view
     BAG` on the same address is picked up by the page (it reconnects):
     source "replay", the timeline, the mesh on the canvas, and a seek
     from the page's timeline moves the displayed time; SIGTERM ends it
     cleanly and the page sees the end.
Skipped (exit 77) only where no Chromium binary exists; ./build.sh installs
chromium-headless-shell.
"""

import argparse
import json
import os
import re
import socket
import subprocess
import sys
import time
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cdp  # noqa: E402

SKIP = 77
failures = []


T0 = time.monotonic()


def check(ok, what):
    print(f"{time.monotonic() - T0:5.2f} " + ("ok    " if ok else "FAIL  ") + what, flush=True)
    if not ok:
        failures.append(what)
    return ok


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Run:
    """One `vfix run ... --view 127.0.0.1:PORT` with its JSON report."""

    def __init__(self, args, port, tag, seconds, record=None, cmd=None, sim_time=True, extra=()):
        self.log = open(os.path.join(args.workdir, f"vfix-{tag}.stderr"), "w+")
        self.cmd = cmd or [args.vfix, "run", args.script, *(["--sim-time"] if sim_time else []),
                           "--json", "--no-rt",
                           "--guardian", "off", "--view", f"127.0.0.1:{port}", "--view-rate", "60",
                           *(["--seconds", seconds] if seconds else []),
                           *(["--record", record] if record else []), *extra, *args.view_args]
        self.proc = subprocess.Popen(self.cmd, cwd=args.workdir, stdout=subprocess.PIPE,
                                     stderr=self.log, text=True)
        self.port = port
        self.report = None
        self.stdout = ""

    def wait_serving(self, timeout):
        """Until the page is served (index.html answers 200)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                return False
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{self.port}/", timeout=0.5) as r:
                    if r.status == 200:
                        return True
            except OSError:
                time.sleep(0.03)
        return False

    def finish(self, timeout):
        try:
            self.stdout, _ = self.proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.stdout, _ = self.proc.communicate()
            return False
        try:
            self.report = json.loads(self.stdout)
        except ValueError:
            self.report = None
        return self.proc.returncode == 0 and (self.report is not None or self.cmd[1] == "view")

    def stderr(self):
        self.log.seek(0)
        return self.log.read()


# Installed before the page's own scripts: every text #master-force shows.
RECORD_FORCE = """
window.__forceTexts = [];
document.addEventListener('DOMContentLoaded', () => {
  const el = document.getElementById('master-force');
  new MutationObserver(() => window.__forceTexts.push(el.textContent))
    .observe(el, {childList: true, characterData: true, subtree: true});
});
"""

# The mesh check, run in the page with its own camera (window.vfixView.three).
MESH_PIXELS = """
(() => {
  const s = window.vfixView.three;
  const entry = [...s.models.values()].find((m) => m.kind === 'mesh' && m.obj);
  if (!entry) return {error: 'no mesh in the scene'};
  const mesh = entry.obj, cam = s.camera, gl = s.renderer.getContext();
  const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight;
  const read = () => { const px = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px); return px; };
  // What the page drew last (preserveDrawingBuffer keeps it readable).
  const shown = read();
  const pos = mesh.geometry.attributes.position.array, idx = mesh.geometry.index.array;
  const T = idx.length / 3, step = Math.max(1, Math.floor(T / 400));
  const V = mesh.position.constructor, pts = [];
  mesh.updateMatrixWorld(true);
  for (let t = 0; t < T; t += step) {
    const c = new V(0, 0, 0);
    for (let k = 0; k < 3; ++k) { const i = idx[3 * t + k];
      c.x += pos[3 * i] / 3; c.y += pos[3 * i + 1] / 3; c.z += pos[3 * i + 2] / 3; }
    c.applyMatrix4(mesh.matrixWorld).project(cam);
    if (Math.abs(c.x) > 0.98 || Math.abs(c.y) > 0.98 || c.z < -1 || c.z > 1) continue;
    pts.push([Math.floor((c.x + 1) / 2 * w), Math.floor((c.y + 1) / 2 * h)]);
  }
  // The control: the same view with the mesh (and its ghost) hidden.
  const ghost = entry.ghost; mesh.visible = false; if (ghost) ghost.visible = false;
  s.renderer.render(s.scene, cam);
  const hidden = read();
  mesh.visible = true; if (ghost) ghost.visible = s.show.ghost;
  s.renderer.render(s.scene, cam);
  const bg = [0x14, 0x17, 0x1c];
  const diff = (a, o, b) => Math.abs(a[o] - b[0]) + Math.abs(a[o + 1] - b[1]) + Math.abs(a[o + 2] - b[2]);
  let notBackground = 0, changed = 0;
  for (const [x, y] of pts) {
    const o = 4 * (y * w + x);
    if (diff(shown, o, bg) > 30) notBackground += 1;
    if (diff(shown, o, [hidden[o], hidden[o + 1], hidden[o + 2]]) > 30) changed += 1;
  }
  let cornerBg = diff(shown, 4 * (2 * w + w - 3), bg) <= 30;
  return {points: pts.length, notBackground, changed, cornerBg, w, h, triangles: T};
})()
"""


def page_state(b):
    return b.evaluate("""JSON.stringify({
      connected: vfixView.connected, frames: vfixView.framesReceived, meshes: vfixView.meshesDrawn,
      errors: vfixView.errors, reconnects: vfixView.reconnects, source: vfixView.source,
      ended: vfixView.ended, tick: vfixView.lastFrame && vfixView.lastFrame.tick,
      t: vfixView.lastFrame && vfixView.lastFrame.t,
      force: document.getElementById('master-force').textContent,
      mode: document.getElementById('mode').textContent,
      time: document.getElementById('time').textContent,
      dSurface: document.getElementById('d-surface').textContent,
      dPath: document.getElementById('d-path').textContent,
      forceTexts: window.__forceTexts || [], events: vfixView.events})""")


def report_force(report):
    """The report's final |master force| and the tick it belongs to (or None)."""
    scene = report.get("scene", {})
    if isinstance(scene.get("master_force_final_N"), (int, float)):
        return scene["master_force_final_N"], "scene.master_force_final_N", None
    last = report.get("view", {}).get("last_frame", {})
    if isinstance(last.get("master_f_N"), (int, float)):
        return last["master_f_N"], "view.last_frame.master_f_N", last.get("tick")
    return None, None, None


def has_view_command(vfix):
    r = subprocess.run([vfix, "view", "--help"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True)
    return r.returncode == 0 and "BAG" in r.stdout


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--vfix", required=True)
    ap.add_argument("--web", required=True, help="the built page (share/vfix/web)")
    ap.add_argument("--script", required=True)
    ap.add_argument("--workdir", required=True)
    ap.add_argument("--warn-script", help="the second run's script: one whose run warns "
                    "(a starved priority), so the page's log shows a warning")
    ap.add_argument("--warn-plugins", help="the plugin directory --warn-script needs")
    ap.add_argument("--view-args", nargs="*", default=["--view-wait"],
                    help="more vfix run arguments (the run waits for the page)")
    args = ap.parse_args()
    for name in ("vfix", "web", "script", "workdir", "warn_script", "warn_plugins"):
        if getattr(args, name):
            setattr(args, name, os.path.abspath(getattr(args, name)))

    browser_path = cdp.find_browser()
    if not browser_path:
        print("SKIP: no headless Chromium on PATH (chromium-headless-shell or chromium); "
              "./build.sh deps installs chromium-headless-shell")
        return SKIP
    for f in ("index.html", "app.js", "vendor/three.module.js", "vendor/uPlot.esm.js"):
        if not os.path.isfile(os.path.join(args.web, f)):
            print(f"FAIL  the page is not built: {os.path.join(args.web, f)} is missing "
                  "(build the vfix_web target; it needs `npm ci` in engine/view/web)")
            return 1
    os.makedirs(args.workdir, exist_ok=True)

    t0 = time.monotonic()
    port = free_port()
    browser = cdp.Browser(browser_path)  # starts while vfix starts
    run = run2 = replay = None
    try:
        # The whole demo (its timer stops it at 18 s of simulated time:
        # 0.6-2 s here), through the coag pedal's scan and back; 60 frames a
        # second, so that a fast machine still makes a few dozen.
        bag = os.path.join(args.workdir, "demo.bag")
        if os.path.exists(bag):
            os.remove(bag)
        run = Run(args, port, "first", None, record=bag)
        browser.open_page()
        browser.call("Emulation.setDeviceMetricsOverride",
                     {"width": 960, "height": 600, "deviceScaleFactor": 1, "mobile": False})
        browser.call("Page.addScriptToEvaluateOnNewDocument", {"source": RECORD_FORCE})
        if not check(run.wait_serving(10), f"vfix serves the page on 127.0.0.1:{port}"):
            print(run.stderr())
            return 1
        browser.navigate(f"http://127.0.0.1:{port}/")

        # 1, 3: the run goes by on the page, then ends.
        ended = browser.wait_for("window.vfixView && vfixView.ended", 15)
        ok_run = run.finish(15)
        state = json.loads(page_state(browser))
        print(f"      first run: {state['frames']} frames, last t {state['time']} s, "
              f"mode {state['mode']}, |master f| {state['force']} N")
        check(ended is not None, "the page saw the run end")
        if not check(ok_run, "the run exits 0 with a JSON report"):
            print(run.stderr())
        problems = browser.problems()
        check(not problems and not state["errors"],
              "no console error, exception or error log on the page"
              + (f": {problems + state['errors']}" if problems or state["errors"] else ""))
        check(state["frames"] >= 5, f"frames arrived ({state['frames']})")
        check(state["meshes"] >= 1, f"the mesh arrived and was drawn ({state['meshes']})")
        modes = [e["text"] for e in state["events"] if e.get("kind") == "mode"]
        check(len(modes) >= 1, f"the event list shows the modes ({modes})")
        check(state["dSurface"] != "-" and state["dPath"] != "-",
              f"the page shows the distances to surface and path ({state['dSurface']} mm, "
              f"{state['dPath']} mm)")
        # The parameters, read-only: values, no fields (no --view-allow-changes).
        ro = json.loads(browser.evaluate("""JSON.stringify({
          rows: document.querySelectorAll('#params .param').length,
          inputs: document.querySelectorAll('#params input').length,
          k: (document.querySelector('#params .param[data-param="on_surface.stiffness"] .value')
              || {}).textContent})"""))
        check(ro["rows"] > 0 and ro["inputs"] == 0 and ro["k"] == "1000 N/m",
              f"read-only: the parameters are shown without fields ({ro['rows']} rows, "
              f"{ro['inputs']} fields, on_surface.stiffness {ro['k']})")
        distinct = sorted(set(t for t in state["forceTexts"] if t not in ("", "-")))
        check(len(distinct) >= 3, f"the displayed force updates ({len(distinct)} distinct values)")

        # 2: the mesh on the canvas.
        px = browser.evaluate(MESH_PIXELS)
        print(f"      mesh pixels: {px}")
        if check("error" not in px and px["points"] >= 20, "the mesh projects onto the canvas"):
            check(px["notBackground"] >= 0.8 * px["points"],
                  f"the canvas shows the mesh ({px['notBackground']} of {px['points']} "
                  "sampled triangles are not background)")
            check(px["changed"] >= 0.8 * px["points"],
                  f"those pixels are the mesh's ({px['changed']} change when it is hidden)")
            check(px["cornerBg"], "the canvas corner is background")

        # 3: the final value against the report.
        if run.report is not None:
            expected, field, tick = report_force(run.report)
            if check(expected is not None, "the report has the final master force "
                     "(scene.master_force_final_N or view.last_frame.master_f_N)"):
                shown = float(state["force"])
                rel = abs(shown - expected) / max(abs(expected), 1e-9)
                check(rel <= 0.01, f"the page shows {shown} N, the report's {field} is "
                      f"{expected:.6g} N ({100 * rel:.3f} % apart, at most 1 %)")
                if tick is not None:
                    check(state["tick"] == tick, f"the page's last frame is the report's tick {tick}")
            # The modes: the page's mode events name modes the run entered
            # (the rules run in wall-clock time, so under --sim-time how far
            # the run got differs from run to run), and it ends on the
            # run's final mode.
            entered = [m.get("mode") for m in run.report.get("modes_entered", [])]
            named = [m.split("->")[-1].strip() for m in modes]
            check(all(n in entered for n in named), f"the page's modes {named} are the run's {entered}")
            final = run.report.get("scene", {}).get("modes", {}).get("final")
            check(state["mode"] == final, f"the page ends in the run's final mode ({state['mode']}, "
                  f"the report: {final})")

        # 4: the engine restarts on the same address; the page reconnects by itself.
        # In real time, with --view-allow-changes: the page changes a gain
        # (checked, built and swapped in by the engine), then SIGTERM ends it.
        # The engine answers in ms (a refusal) and ~120 ms (a change: the
        # models loaded, the scene built and swapped); the page, just
        # reconnected and software-rendered, takes 0.5-1.5 s per answer
        # on a loaded machine (its first draws of the new scene).
        mark = len(browser.events)
        t_restart = time.monotonic()
        # With --warn-script (issue 21's starved priority, without its stop
        # rule) the second run also warns: the page's log shows it, set apart.
        warn_cmd = None
        if args.warn_script:
            warn_cmd = [args.vfix, "run", args.warn_script, "--json", "--no-rt",
                        "--guardian", "off", "--view", f"127.0.0.1:{port}", "--view-rate", "60",
                        "--view-allow-changes",
                        *(["--plugins", args.warn_plugins] if args.warn_plugins else []),
                        *args.view_args]
        run2 = Run(args, port, "second", None, sim_time=False, extra=["--view-allow-changes"],
                   cmd=warn_cmd)
        check(run2.wait_serving(10), "the second run serves the same address")
        t_serving = time.monotonic()
        # The behaviour asked for is that the page comes back by itself, with
        # no reload; how soon depends on the machine. In a fresh-clone CI run
        # at load (release tests, 4 slots) it took 5.12 s once, so the wait
        # is 15 s and the time is printed for the record.
        back = browser.wait_for("vfixView.reconnects >= 1 && vfixView.connected", 15)
        t_back = time.monotonic()
        check(back is not None, f"the page reconnected ({t_back - t_restart:.2f} s after the restart, "
              f"{t_back - t_serving:.2f} s after the second run served the page)")
        t_change = time.monotonic()
        field = "#params form[data-param=\"on_surface.stiffness\"]"
        have = browser.wait_for(f"!!document.querySelector('{field} input')", 5)
        if check(have is not None, "with --view-allow-changes the page has an edit field for "
                 "on_surface.stiffness"):
            # Both changes in one evaluation, each awaited in the page (a
            # round trip of the DevTools protocol waits for the page's busy
            # main thread: 0.2-1 s each on a loaded machine).
            after = json.loads(browser.evaluate(f"""(async () => {{
              const form = () => document.querySelector('{field}');
              const answered = (n) => new Promise((done) => {{
                const t0 = performance.now();
                const poll = () => (vfixView.setResults.length >= n || performance.now() - t0 > 8000
                                    ? done() : setTimeout(poll, 5));
                poll(); }});
              const submit = async (v) => {{
                const n = vfixView.setResults.length + 1;
                form().querySelector('input').value = v; form().requestSubmit();
                await answered(n);
                return {{result: vfixView.setResults[n - 1] || null,
                         text: (form().querySelector('.set-result') || {{}}).textContent}};
              }};
              const bad = await submit('900');
              const good = await submit('900 N/m');
              const k = ((vfixView.scene.instances || []).find((i) => i.name === 'on_surface')
                         || {{params: []}}).params.find((p) => p.name === 'stiffness');
              return JSON.stringify({{bad, good, k, field: form().querySelector('input').value}});
            }})()""", timeout=20))
            want = ("fixture on_surface: surface_following.stiffness: 900 needs a unit: a "
                    "stiffness, e.g. 900 N/m")
            check(after["bad"]["result"] and after["bad"]["text"] == want,
                  f"a bare number is refused in place ({after['bad']['text']!r})")
            good = after["good"]
            check(good["result"] and good["result"]["ok"]
                  and good["text"].startswith("ok: fixture on_surface: stiffness = 900 N/m")
                  and after["k"] and after["k"]["value"] == 900 and after["field"] == "900 N/m",
                  f"a change from the page goes through ({time.monotonic() - t_change:.2f} s): "
                  f"{good['text']!r}, the new scene's stiffness {after['k'] and after['k']['value']}")
        if warn_cmd:
            # The starvation is warned after 1 s of the priority's ticks.
            browser.wait_for("vfixView.warnings >= 1", 10)
        run2.proc.send_signal(15)
        again = browser.wait_for("vfixView.ended && vfixView.framesReceived > %d" % state["frames"], 15)
        ok2 = run2.finish(15)
        state2 = json.loads(page_state(browser))
        check(again is not None and ok2, f"the page shows the second run ({state2['frames'] - state['frames']}"
              f" more frames, |master f| {state2['force']} N)")
        # A WebSocket that cannot connect while the engine is down logs a
        # network error: the only kind allowed after the restart.
        later = [p for p in browser.problems(mark)
                 if not ("WebSocket connection to" in p and "failed" in p)]
        check(not later and not state2["errors"][len(state["errors"]):],
              "no console error after the restart" + (f": {later}" if later else ""))
        if warn_cmd:
            shown = json.loads(browser.evaluate("""JSON.stringify({
              count: vfixView.warnings,
              texts: vfixView.events.filter((e) => e.kind === 'warning').map((e) => e.text),
              rows: document.querySelectorAll('#events li.k-warning').length,
              badge: !document.getElementById('warnings').hidden
                && document.getElementById('warnings').textContent,
              banner: !document.getElementById('warning-banner').hidden
                && document.getElementById('warning-banner').textContent})"""))
            report_lines = (run2.report or {}).get("scene", {}).get("warnings", [])
            # In the report's words; the counts are the live ones (a real-
            # time run goes on after its warning), so digits are masked.
            words = lambda t: re.sub(r"\d+(\.\d+)?", "#", t)
            check(any("was chosen on 100 % of ticks" in t for t in shown["texts"])
                  and all(words(t) in map(words, report_lines)
                          for t in shown["texts"] if t.startswith("priority(")),
                  f"the page's log shows the run's warning in the report's words ({shown['texts']})")
            check(shown["rows"] == len(shown["texts"]) >= 1 and shown["count"] == shown["rows"]
                  and shown["badge"] and shown["banner"],
                  f"warnings are set apart in the log ({shown['rows']} rows), counted "
                  f"({shown['badge']}) and shown in a banner")
        if run2.report is not None:
            reloads = run2.report.get("reloads", {})
            check(reloads.get("applied") == 1 and any(e.get("source") == "page" and e.get("applied")
                                                     for e in reloads.get("events", [])),
                  f"the report counts the page's change as a reload ({reloads})")
            expected, field, _ = report_force(run2.report)
            if expected is not None:
                rel = abs(float(state2["force"]) - expected) / max(abs(expected), 1e-9)
                check(rel <= 0.01, f"second run: the page shows {state2['force']} N, the report "
                      f"{expected:.6g} N")

        # 5: replay, on the same address: the page reconnects to it.
        if not has_view_command(args.vfix):
            check(False, "this vfix has `vfix view BAG`")
        elif check(os.path.isfile(bag), f"the first run recorded {bag}"):
            mark = len(browser.events)
            t_replay = time.monotonic()
            replay = Run(args, port, "replay", None, cmd=[
                args.vfix, "view", bag, "--view", f"127.0.0.1:{port}", "--view-rate", "60"])
            check(replay.wait_serving(10), "vfix view serves the same address")
            up = browser.wait_for("vfixView.connected && vfixView.source === 'replay' && "
                                  "vfixView.meshesDrawn >= 1 && vfixView.lastFrame && "
                                  "vfixView.lastFrame.replay", 8)
            check(up is not None, f"the page shows the replay ({time.monotonic() - t_replay:.2f} s "
                  "after it started)")
            tl = browser.evaluate("""JSON.stringify({hidden: document.getElementById('timeline').hidden,
              min: Number(document.getElementById('scrub').min),
              max: Number(document.getElementById('scrub').max),
              t: vfixView.lastFrame && vfixView.lastFrame.t})""")
            tl = json.loads(tl)
            check(not tl["hidden"] and tl["max"] > tl["min"] + 1,
                  f"the timeline is shown ({tl['min']:.3f} to {tl['max']:.3f} s)")
            # What the page draws once the replay's scene is in (a software
            # renderer draws at most every 100 ms): a drawing after now.
            since = browser.evaluate("performance.now()")
            browser.wait_for(f"vfixView.three.lastRender > {since}", 2)
            px = browser.evaluate(MESH_PIXELS)
            check("error" not in px and px["points"] >= 20
                  and px["notBackground"] >= 0.8 * px["points"]
                  and px["changed"] >= 0.8 * px["points"],
                  f"the replay's canvas shows the mesh ({px})")
            # A seek from the page: the timeline's slider let go near the end.
            target = tl["min"] + 0.8 * (tl["max"] - tl["min"])
            browser.evaluate(f"""(() => {{ const s = document.getElementById('scrub');
              s.value = String({target}); s.dispatchEvent(new Event('change')); }})()""")
            moved = browser.wait_for(
                # at 1x the playhead moves on from the target: up to 2 s later is near
                f"(() => {{ const t = Number(document.getElementById('time').textContent);"
                f" return t >= {target} - 0.05 && t < {target} + 2; }})()", 5)
            shown = json.loads(page_state(browser))
            check(moved is not None, f"a seek to {target:.3f} s from the page moves the displayed "
                  f"time (it shows {shown['time']} s; it was {tl['t']:.3f} s)")
            check(shown["dSurface"] != "-" and shown["dPath"] != "-",
                  f"the replay shows the distances ({shown['dSurface']} mm, {shown['dPath']} mm)")
            replay.proc.send_signal(15)
            ok_replay = replay.finish(5)
            check(ok_replay, "vfix view ends cleanly on SIGTERM (exit 0)"
                  + ("" if ok_replay else f": {replay.proc.returncode} {replay.stderr()}"))
            check(browser.wait_for("vfixView.ended === 'stopped'", 3) is not None,
                  "the page saw the replay end")
            later = [p for p in browser.problems(mark)
                     if not ("WebSocket connection to" in p and "failed" in p)]
            errors = shown["errors"][len(state2["errors"]):]
            check(not later and not errors, "no console error during the replay"
                  + (f": {later + errors}" if later or errors else ""))
            print(f"      replay: {time.monotonic() - t_replay:.2f} s; {replay.stdout.strip()}")
    finally:
        browser.close()
        for r in (run, run2, replay):
            if r is not None and r.proc.poll() is None:
                r.proc.kill()
                r.proc.wait()
    print(f"      {time.monotonic() - t0:.2f} s")
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
