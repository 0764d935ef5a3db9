#!/usr/bin/env python3
"""Export a stretch of a converted run as a video (MP4) or animated GIF.

    viewer/make_video.py runs/crawler/view --page build/viewer --out runs/crawler/run.mp4 \
        [--start 0] [--duration 60] [--speed 4] [--fps 25] [--size 960x540]

Renders each frame in headless Chromium (the viewer page in its video
layout: the 3D view with time, iteration and events, and the reward curve),
seeking the run's clock frame by frame so no frame is dropped, and pipes the
screenshots to ffmpeg. `--duration` is simulated seconds; the video lasts
duration / speed seconds.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import browser
import serve

GIF_FILTER = "fps={fps},split[a][b];[a]palettegen=max_colors=128[p];[b][p]paletteuse=dither=bayer"


def ffmpeg_command(out: Path, fps: int) -> list[str]:
    head = ["ffmpeg", "-loglevel", "error", "-y", "-f", "image2pipe", "-framerate", str(fps), "-i", "-"]
    if out.suffix.lower() == ".gif":
        return head + ["-vf", GIF_FILTER.format(fps=fps), "-f", "gif", str(out)]
    return head + ["-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", "20", "-movflags", "+faststart",
                   "-f", "mp4", str(out)]


def parse_size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"--size {text!r} is not WIDTHxHEIGHT, e.g. 960x540") from None
    if not (160 <= w <= 3840 and 120 <= h <= 2160) or w % 2 or h % 2:
        raise argparse.ArgumentTypeError(f"--size {text}: use even sizes from 160x120 to 3840x2160")
    return w, h


def frame_times(start: float, duration: float, speed: float, fps: int) -> list[float]:
    n = max(1, int(round(duration / speed * fps)))
    return [start + k * speed / fps for k in range(n)]


def render(view: Path, times: list[float], size: tuple[int, int], out: Path, fps: int) -> None:
    part = out.with_name(out.name + ".part" + out.suffix)
    server, url = serve.start(view)
    ff = subprocess.Popen(ffmpeg_command(part, fps), stdin=subprocess.PIPE)
    try:
        with browser.chromium() as b:
            page, errors = browser.open_viewer(b, url + "?video", *size)
            for t in times:
                page.evaluate(f"window.viewer.seek({t}); window.viewer.renderNow()")
                ff.stdin.write(page.screenshot(type="png"))
            if errors:
                raise browser.BrowserError(f"the page reported errors: {errors}")
        ff.stdin.close()
        if ff.wait() != 0:
            raise browser.BrowserError(f"ffmpeg failed writing {out} (exit {ff.returncode})")
        os.replace(part, out)
    finally:
        if ff.poll() is None:
            ff.kill()
        server.shutdown()
        part.unlink(missing_ok=True)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("view_dir", type=Path, help="folder made by convert_log.py")
    ap.add_argument("--page", type=Path, required=True, help="folder of the built page (build/viewer)")
    ap.add_argument("--out", type=Path, required=True, help="FILE.mp4 or FILE.gif")
    ap.add_argument("--start", type=float, default=0.0, help="simulated time to start at, s")
    ap.add_argument("--duration", type=float, help="simulated seconds to show (default: 60, or to the end)")
    ap.add_argument("--speed", type=float, default=4.0, help="simulated seconds per video second")
    ap.add_argument("--fps", type=int, default=25)
    ap.add_argument("--size", type=parse_size, default=(960, 540), help="WIDTHxHEIGHT")
    a = ap.parse_args(argv)
    if a.out.suffix.lower() not in (".mp4", ".gif"):
        ap.error(f"--out {a.out}: the name must end in .mp4 or .gif")
    if not 0 < a.speed <= 1000 or not 1 <= a.fps <= 60:
        ap.error("--speed must be in (0, 1000] and --fps in 1..60")
    if shutil.which("ffmpeg") is None:
        print("make_video: error: ffmpeg is missing (fix: `make deps` installs Debian's ffmpeg)", file=sys.stderr)
        return 1
    try:
        serve.install_page(a.view_dir, a.page)
        end = json.loads((a.view_dir / "run.json").read_text())["duration_s"]
        if not 0 <= a.start < end:
            ap.error(f"--start {a.start:g} is outside the run, which lasts {end:.1f} s")
        duration = min(a.duration if a.duration is not None else 60.0, end - a.start)
        times = frame_times(a.start, duration, a.speed, a.fps)
        t0 = time.perf_counter()
        a.out.parent.mkdir(parents=True, exist_ok=True)
        render(a.view_dir, times, a.size, a.out, a.fps)
    except (serve.ViewError, browser.BrowserError) as exc:
        print(f"make_video: error: {exc}", file=sys.stderr)
        return 1
    print(f"make_video: {a.out}: {len(times)} frames, {a.start:g} to {a.start + duration:g} s at "
          f"{a.speed:g}x, {a.size[0]}x{a.size[1]}, rendered in {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
