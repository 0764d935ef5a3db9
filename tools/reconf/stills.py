#!/usr/bin/env python3
"""One still per phase of a Fig. 3 trial, from its log, in the viewer.

    tools/reconf/stills.py VIEW_DIR --page build/viewer --out results/fig3/stills \
        --at crawler=1680 reconfiguration=1760 quadruped=3400 fault=4200 reactivated=6300

VIEW_DIR is the folder viewer/convert_log.py made from the trial's
run.lcmlog; each --at NAME=T is a simulated time (s). Writes OUT/NAME.png
(the viewer's video layout: the 3D view with time, iteration and events,
and the reward curve), each shrunk to a small PNG palette by ffmpeg.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "viewer"))
import browser  # noqa: E402
import serve  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("view_dir", type=Path)
    ap.add_argument("--page", type=Path, required=True)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--at", nargs="+", required=True, metavar="NAME=T")
    ap.add_argument("--size", default="800x450")
    a = ap.parse_args(argv)
    w, h = (int(x) for x in a.size.split("x"))
    shots = []
    for item in a.at:
        name, _, t = item.partition("=")
        try:
            shots.append((name, float(t)))
        except ValueError:
            ap.error(f"--at {item}: give NAME=SECONDS")
    serve.install_page(a.view_dir, a.page)
    end = json.loads((a.view_dir / "run.json").read_text())["duration_s"]
    for name, t in shots:
        if not 0 <= t < end:
            ap.error(f"--at {name}={t:g} is outside the run, which lasts {end:.1f} s")
    a.out.mkdir(parents=True, exist_ok=True)
    server, url = serve.start(a.view_dir)
    try:
        with browser.chromium() as b:
            page, errors = browser.open_viewer(b, url + "?video", w, h)
            for name, t in shots:
                page.evaluate(f"window.viewer.seek({t}); window.viewer.renderNow()")
                png = page.screenshot(type="png")
                out = a.out / f"{name}.png"
                subprocess.run(["ffmpeg", "-loglevel", "error", "-y", "-f", "png_pipe", "-i", "-",
                                "-vf", "split[a][b];[a]palettegen=max_colors=64[p];[b][p]paletteuse",
                                str(out)], input=png, check=True)
                print(f"stills: {out} at {t:g} s ({out.stat().st_size // 1024} KB)")
            if errors:
                print(f"stills: error: the page reported errors: {errors}", file=sys.stderr)
                return 1
    finally:
        server.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
