#!/usr/bin/env python3
"""The haptic loop with and without a browser attached, side by side.

Runs `vfix run SCRIPT --seconds S --json` in rounds; each round runs every
configuration once, in turn, so that the machine's drift falls on all of
them alike:

  none          no --view
  view          --view, no client
  browser       --view and Debian's headless Chromium showing the page
                (three.js drawing the scene, uPlot the plots, 30 frames a
                second), connected before the first tick (--view-wait)
  beside        --view, no client; the same browser beside it showing the
                same scene from another process (`vfix view` replaying a
                recording of the script): the browser's load on the machine
                without its connection to the engine measured

With --pin CPU the haptic thread is pinned there (--rt-cpu) and the browser
to the other CPUs (taskset), as a lab would run it; without, everything
shares every core.

Prints one Markdown row per run: the tick's compute time (read + evaluate +
write, µs) at p50/p99/p99.9/max, the deadline misses, the rt guard's
allocations and locks on the haptic thread, and the frames the view sent
and dropped. This is a benchmark, not a test: it reports what it measured.

  python3 tests/view/view_loop_series.py --vfix build/release/bin/vfix \\
      --script scripts/demo.vfx --rounds 4 --seconds 5 [--pin 1]
"""

import argparse
import json
import os
import socket
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cdp  # noqa: E402


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def other_cpus(pinned):
    return ",".join(str(c) for c in sorted(os.sched_getaffinity(0)) if c != pinned)


def start_browser(args, browser_path, url):
    browser = cdp.Browser(browser_path)
    if args.pin is not None:
        # The browser's processes to the other cores, as a lab would.
        subprocess.run(["taskset", "-a", "-p", "-c", other_cpus(args.pin),
                        str(browser.proc.pid)], stdout=subprocess.DEVNULL, check=False)
    browser.open_page()
    deadline = time.monotonic() + 20
    while True:
        try:
            browser.navigate(url)
            return browser
        except cdp.CdpError:
            if time.monotonic() > deadline:
                browser.close()
                raise
            time.sleep(0.1)


def run_once(args, config, browser_path):
    port = free_port()
    cmd = [args.vfix, "run", args.script, "--seconds", str(args.seconds), "--json",
           "--guardian", "off"]
    if args.pin is not None:
        cmd += ["--rt-cpu", str(args.pin)]
    if config != "none":
        cmd += ["--view", f"127.0.0.1:{port}"]
    if config == "browser":
        cmd += ["--view-wait"]
    browser = None
    replay = None
    page = None
    if config == "beside":
        # The page drawing the same scene, served by another process, up
        # and drawing before the measured run starts.
        rport = free_port()
        replay = subprocess.Popen([args.vfix, "view", args.bag, "--view", f"127.0.0.1:{rport}"],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        browser = start_browser(args, browser_path, f"http://127.0.0.1:{rport}/")
        browser.wait_for("typeof vfixView !== 'undefined' && vfixView.framesReceived > 10", 20)
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        if config == "browser":
            browser = start_browser(args, browser_path, f"http://127.0.0.1:{port}/")
            page = browser.wait_for("typeof vfixView !== 'undefined' && vfixView.ended",
                                    args.seconds + 30, poll=0.25)
        elif config == "beside":
            browser.pump(args.seconds)
        out, err = proc.communicate(timeout=args.seconds + 60)
    finally:
        if browser is not None:
            browser.close()
        if replay is not None:
            replay.terminate()
            replay.wait()
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited {proc.returncode}: {err[-2000:]}")
    report = json.loads(out)
    return report, page


def row(round_no, config, report, page):
    loop = report["loop"]
    c = loop["phases"]["compute"]
    g = loop["rt_guard"]
    v = report.get("view", {})
    frames = ""
    if v:
        frames = f"{v['frames_sent']} / {v['frames_dropped']}"
    us = lambda x: f"{x * 1e6:.2f}"
    return (f"| {round_no} | {config} | {us(c['p50_s'])} | {us(c['p99_s'])} | {us(c['p999_s'])} | "
            f"{us(c['max_s'])} | {loop['deadline_misses']} | {g['allocations']} | {g['locks']} | "
            f"{frames} |" + ("" if page is not None or config != "browser" else " (page did not see the end)"))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--vfix", required=True)
    ap.add_argument("--script", required=True)
    ap.add_argument("--rounds", type=int, default=4)
    ap.add_argument("--seconds", type=float, default=5)
    ap.add_argument("--pin", type=int, default=None, help="pin the haptic thread to this CPU")
    ap.add_argument("--configs", default="none,view,browser,beside")
    ap.add_argument("--bag", help="the recording `beside` replays (default: one recorded first)")
    args = ap.parse_args()
    browser_path = cdp.find_browser()
    configs = args.configs.split(",")
    if ("browser" in configs or "beside" in configs) and browser_path is None:
        sys.exit("no Chromium found (./build.sh installs chromium-headless-shell)")
    if "beside" in configs and not args.bag:
        args.bag = os.path.join(tempfile.mkdtemp(prefix="vfix-view-series-"), "series.bag")
        subprocess.run([args.vfix, "run", args.script, "--sim-time", "--seconds",
                        str(args.seconds + 5), "--no-rt", "--guardian", "off", "--record", args.bag],
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    print(f"# {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, load average "
          f"{os.getloadavg()[0]:.1f}, {args.script}, {args.seconds} s per run"
          + (f", haptic thread on CPU {args.pin}, browser on {other_cpus(args.pin)}"
             if args.pin is not None else ", nothing pinned"))
    print("| round | view | compute p50 | p99 | p99.9 | max | misses | allocs | locks | "
          "frames sent / dropped |")
    print("|---:|---|---:|---:|---:|---:|---:|---:|---:|---|")
    for r in range(1, args.rounds + 1):
        for config in configs:
            report, page = run_once(args, config, browser_path)
            print(row(r, config, report, page), flush=True)
    print(f"# done, load average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
