#!/usr/bin/env python3
"""How fast the viewer handles a log: conversion time, time to open the page,
and frame times while playing, measured in headless Chromium.

    viewer/bench_viewer.py runs/mtran-2h/run.lcmlog --page build/viewer [--play 10] [--speed 10]

Open time is the page's own clock (performance.now() from navigation start
to the first drawn frame, after run.json and data.bin are fetched and the
scene is built), and the wall time of Playwright's goto until the viewer is
ready. Frame times are recorded by the page while it plays: the interval
between animation frames and the work of each (poses, colours, timeline,
panel and WebGL draw). Here WebGL is software-rendered (SwiftShader, no GPU),
so these are upper bounds for a desktop browser; --sync makes each frame's
work include its rasterising (readPixels after the draw).
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import browser
import convert_log
import serve
from run_data import ROOT, LogError


def fmt(s: dict) -> str:
    return f"mean {s['mean']:.1f} median {s['p50']:.1f} p95 {s['p95']:.1f} max {s['max']:.1f} ms"


def measure(view: Path, play_s: float, speeds: list[float], sizes: list[tuple[int, int]], sync: bool) -> None:
    server, url = serve.start(view)
    url += "?syncframes" if sync else ""
    try:
        with browser.chromium() as b:
            for size in sizes:
                t0 = time.perf_counter()
                page, errors = browser.open_viewer(b, url, *size)
                wall = time.perf_counter() - t0
                print(f"{size[0]}x{size[1]} open: {page.evaluate('window.viewer.openMs') / 1000:.2f} s in the page "
                      f"(navigation to first frame), {wall:.2f} s wall (goto to ready)")
                for speed in speeds:
                    page.evaluate(f"window.viewer.setSpeed({speed}); window.viewer.seek(0); "
                                  "window.viewer.resetStats(); window.viewer.play()")
                    page.wait_for_timeout(int(play_s * 1000))
                    s = page.evaluate("window.viewer.stats()")
                    page.evaluate("window.viewer.pause()")
                    print(f"{size[0]}x{size[1]} play {speed:g}x for {play_s:g} s{' (sync)' if sync else ''}: "
                          f"{s['frames']} frames ({s['frames'] / play_s:.1f} fps); interval {fmt(s['interval_ms'])}; "
                          f"work {fmt(s['work_ms'])}")
                if errors:
                    raise browser.BrowserError(f"the page reported errors: {errors}")
                page.close()
    finally:
        server.shutdown()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log", type=Path)
    ap.add_argument("--page", type=Path, default=ROOT / "build" / "viewer")
    ap.add_argument("--play", type=float, default=10.0, help="seconds of playing per speed")
    ap.add_argument("--speeds", default="1,10", help="comma-separated playback speeds")
    ap.add_argument("--sizes", default="640x400,1280x800", help="comma-separated window sizes")
    ap.add_argument("--sync", action="store_true",
                    help="wait for each frame's pixels, so the work includes rasterising")
    a = ap.parse_args(argv)
    try:
        sizes = [tuple(int(v) for v in s.split("x")) for s in a.sizes.split(",")]
        speeds = [float(s) for s in a.speeds.split(",")]
        if any(len(s) != 2 or min(s) < 100 for s in sizes) or any(not 0 < v <= 1000 for v in speeds):
            raise ValueError
    except ValueError:
        ap.error(f"--sizes {a.sizes!r} / --speeds {a.speeds!r}: use e.g. --sizes 640x400,1280x800 --speeds 1,10")
    print(f"bench_viewer: load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    with tempfile.TemporaryDirectory() as tmp:
        view = Path(tmp)
        try:
            t0 = time.perf_counter()
            meta = convert_log.convert(a.log, view, None, None, ROOT / "build" / "bin" / "sim_host")
            print(f"convert: {a.log} ({a.log.stat().st_size / 1e6:.0f} MB, {meta['duration_s']:.0f} s simulated) "
                  f"in {time.perf_counter() - t0:.1f} s -> {meta['frames']['frames']} frames, "
                  f"{meta['data_bytes'] / 1e6:.1f} MB data.bin")
            serve.install_page(view, a.page)
            measure(view, a.play, speeds, sizes, a.sync)
        except (LogError, serve.ViewError, browser.BrowserError) as exc:
            print(f"bench_viewer: error: {exc}", file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
