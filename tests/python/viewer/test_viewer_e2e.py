"""End to end: a real crawler run with a fault, converted, served on
127.0.0.1 and shown in headless Debian Chromium (Playwright). The page loads
without console errors, the robot appears, playing advances the time,
scrubbing to the fault shows it, picking a module shows its actions and Q
values; screenshots are saved in build/test-artifacts/ and checked."""
from __future__ import annotations

import colorsys
import json
import subprocess
import sys

import pytest
from PIL import Image

from helpers import ROOT, fmu_path
import browser
import convert_log
import serve

SIM_HOST = ROOT / "build" / "bin" / "sim_host"
PAGE = ROOT / "build" / "viewer"
ARTIFACTS = ROOT / "build" / "test-artifacts"
FAULT_T = 28.0       # iteration 4 of 7 s
REACTIVATE_T = 56.0  # iteration 8
X3 = 2               # module index of x3


@pytest.fixture(scope="module")
def served(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("viewer_e2e")
    exp = tmp / "fault.yaml"
    exp.write_text(f"robot: {ROOT / 'robots' / 'atron-crawler.yaml'}\nfmu: {fmu_path('atron_basic')}\n"
                   "period: 7.0\ncomm_step: 0.05\niterations: 12\nposes_every: 0.25\n"
                   "events:\n  - {iteration: 4, fault: x3, angle_deg: 90}\n  - {iteration: 8, reactivate: x3}\n")
    subprocess.run([str(SIM_HOST), "--experiment", str(exp), "--out", str(tmp / "run"), "--quiet"],
                   check=True, timeout=300)
    view = tmp / "view"
    convert_log.convert(tmp / "run" / "run.lcmlog", view, None, None, SIM_HOST)
    serve.install_page(view, PAGE)
    server, address = serve.start(view)
    yield view, address
    server.shutdown()


@pytest.fixture(scope="module")
def viewer(served):
    with browser.chromium() as b:
        page, errors = browser.open_viewer(b, served[1], 1280, 800)
        yield page, errors


def canvas_image(page, name):
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    path = ARTIFACTS / name
    page.locator("#view").screenshot(path=str(path))
    return Image.open(path).convert("RGB")


def saturated(rgb):
    h, s, v = colorsys.rgb_to_hsv(*(c / 255 for c in rgb))
    return s > 0.35 and v > 0.25, h * 360


def count(img, box, test):
    x0, y0, x1, y1 = (int(round(v)) for v in box)
    px = img.load()
    n = 0
    for y in range(max(0, y0), min(img.height, y1), 2):
        for x in range(max(0, x0), min(img.width, x1), 2):
            n += test(px[x, y])
    return n * 4  # every second pixel in each direction


def is_robot(rgb):
    return saturated(rgb)[0]


def is_fault(rgb):
    sat, hue = saturated(rgb)
    return sat and 300 <= hue <= 335


def test_page_loads_without_console_errors(viewer):
    page, errors = viewer
    assert page.evaluate("window.viewer.ready")
    assert errors == []
    assert page.locator("#title").inner_text().startswith("atron-crawler")
    assert page.locator(".mark").count() == 3  # fault, reactivation, end


def test_robot_appears(viewer):
    page, _ = viewer
    img = canvas_image(page, "viewer-start.png")
    assert img.width > 600 and img.height > 400
    box = page.evaluate("window.viewer.robotBox()")
    assert 0 <= box["x0"] < box["x1"] <= img.width and 0 <= box["y0"] < box["y1"] <= img.height
    area = (box["x1"] - box["x0"]) * (box["y1"] - box["y0"])
    assert area > 0.03 * img.width * img.height  # big enough to see
    inside = count(img, (box["x0"], box["y0"], box["x1"], box["y1"]), is_robot)
    everywhere = count(img, (0, 0, img.width, img.height), is_robot)
    assert inside > 0.15 * area  # coloured modules fill their box
    assert everywhere - inside < 0.02 * img.width * img.height  # and nothing coloured elsewhere
    colours = {img.getpixel((x, y)) for x in range(0, img.width, 7) for y in range(0, img.height, 7)}
    assert len(colours) > 50  # a rendered scene, not a blank canvas


def test_play_advances_time(viewer):
    page, _ = viewer
    assert page.evaluate("window.viewer.time") == 0
    page.click("#play")
    page.wait_for_timeout(1500)
    t1 = page.evaluate("window.viewer.time")
    page.wait_for_timeout(500)
    t2 = page.evaluate("window.viewer.time")
    page.click("#play")  # pause
    assert 0.5 < t1 < t2
    assert page.locator("#play").inner_text() == "Play"
    t3 = page.evaluate("window.viewer.time")
    page.wait_for_timeout(300)
    assert page.evaluate("window.viewer.time") == t3
    assert page.evaluate("window.viewer.stats().frames") > 10


def test_scrubbing_to_the_fault_shows_it(viewer):
    page, _ = viewer
    page.click(".mark[data-kind=FAULT]")
    page.wait_for_timeout(200)
    assert page.evaluate("window.viewer.time") == pytest.approx(FAULT_T)
    assert "FAULT x3" in page.locator("#event").inner_text()
    assert "x3 (fault)" in page.locator("#held").inner_text()
    assert page.evaluate(f"window.viewer.moduleState({X3}).status") == "fault"
    img = canvas_image(page, "viewer-fault.png")
    box = page.evaluate("window.viewer.robotBox()")
    assert count(img, (box["x0"], box["y0"], box["x1"], box["y1"]), is_fault) > 300
    # The slider: after the reactivation the module is live again, the colour gone.
    page.locator("#time").fill(str(REACTIVATE_T + 4))
    page.wait_for_timeout(200)
    assert page.evaluate("window.viewer.time") == pytest.approx(REACTIVATE_T + 4)
    assert page.evaluate(f"window.viewer.moduleState({X3}).status") == "live"
    assert page.locator("#held").inner_text() == ""
    img = canvas_image(page, "viewer-after-reactivation.png")
    assert count(img, (0, 0, img.width, img.height), is_fault) < 50


def test_click_picks_a_module(viewer):
    page, _ = viewer
    page.evaluate(f"window.viewer.seek({FAULT_T + 3})")
    page.wait_for_timeout(100)
    canvas = page.locator("#view").bounding_box()
    hits = 0
    for m in range(8):
        p = page.evaluate(f"window.viewer.modulePoint({m})")
        page.mouse.click(canvas["x"] + p["x"], canvas["y"] + p["y"])
        page.wait_for_timeout(50)
        if page.locator("#panel .id").count() and page.locator("#panel .id").inner_text() == str(m):
            hits += 1
            name = page.evaluate(f"window.viewer.modules[{m}]")
            assert page.locator("#panel .name").inner_text() == name
            assert page.locator("#panel .action").inner_text() in ("HomeStop", "RightRotate", "LeftRotate")
            q = page.locator("#panel table tr td:nth-child(2)").all_inner_texts()
            assert len(q) == 3 and all(float(v) == float(v) for v in q)  # three numeric Q values
            assert page.locator("#panel tr.chosen").count() == 1
            if m == X3:
                assert page.locator("#panel .status").inner_text() == "fault"
    assert hits >= 4  # the others may be hidden behind a neighbour
    page.mouse.click(canvas["x"] + 5, canvas["y"] + 5)  # empty ground: nothing picked
    page.wait_for_timeout(50)
    assert page.locator("#panel .id").count() == 0


def test_a_damaged_run_is_reported_on_the_page(served, viewer, tmp_path):
    """data.bin that does not match run.json: the page says so and what to do."""
    view, _ = served
    for name in ("run.json", "index.html", "viewer.js"):
        (tmp_path / name).write_bytes((view / name).read_bytes())
    (tmp_path / "data.bin").write_bytes((view / "data.bin").read_bytes()[:1000])
    server, address = serve.start(tmp_path)
    try:
        with pytest.raises(browser.BrowserError, match="data.bin has 1000 bytes.*fix: convert again"):
            browser.open_viewer(viewer[0].context.browser, address)
    finally:
        server.shutdown()


def test_no_console_errors_after_all_that(viewer):
    _, errors = viewer
    assert errors == []


def video_cli(view, out, *args):
    """viewer/make_video.py in its own process (a second Playwright here would clash)."""
    r = subprocess.run([sys.executable, str(ROOT / "viewer" / "make_video.py"), str(view), "--page", str(PAGE),
                        "--out", str(out), *map(str, args)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert not list(out.parent.glob("*.part*"))


def test_video_export(served, tmp_path):
    """Four seconds around the fault at 2x, 5 frames a second: 10 frames, the
    held module magenta from the fault on."""
    view, _ = served
    out = tmp_path / "clip.mp4"
    video_cli(view, out, "--start", FAULT_T - 2, "--duration", 4, "--speed", 2, "--fps", 5, "--size", "640x360")
    probe = json.loads(subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-show_streams", "-of", "json",
                                       str(out)], capture_output=True, text=True, check=True).stdout)
    video = probe["streams"][0]
    assert (video["codec_name"], video["width"], video["height"]) == ("h264", 640, 360)
    assert int(video["nb_read_frames"]) == 10
    frames = []
    for k in (0, 9):  # 26 s (before the fault) and 29.6 s (held)
        png = tmp_path / f"f{k}.png"
        subprocess.run(["ffmpeg", "-loglevel", "error", "-i", str(out), "-vf", f"select=eq(n\\,{k})",
                        "-frames:v", "1", str(png)], check=True)
        img = Image.open(png).convert("RGB")
        frames.append(count(img, (0, 0, img.width, img.height), is_fault))
    assert frames[0] < 50 < 300 < frames[1]
    gif = tmp_path / "clip.gif"
    video_cli(view, gif, "--duration", 2, "--speed", 2, "--fps", 2, "--size", "320x180")
    assert Image.open(gif).n_frames == 2
