"""Headless Debian Chromium driven by Playwright, for the viewer's video
export, measurements and tests."""
from __future__ import annotations

import contextlib
import shutil
from pathlib import Path

from playwright.sync_api import sync_playwright

CHROMIUM = Path("/usr/bin/chromium")
# No network but loopback here: keep Chromium from calling home; software
# WebGL (SwiftShader) as there is no GPU.
ARGS = ["--no-sandbox", "--disable-gpu", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
        "--disable-background-networking", "--disable-component-update", "--disable-sync",
        "--no-first-run", "--disable-quic", "--disable-default-apps", "--disable-extensions"]
READY_TIMEOUT_MS = 30000


class BrowserError(RuntimeError):
    """Chromium is missing or the page did not come up; the message says why."""


@contextlib.contextmanager
def chromium():
    if not CHROMIUM.is_file() and not shutil.which("chromium"):
        raise BrowserError(f"{CHROMIUM} is missing (fix: `make deps` installs Debian's chromium)")
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM), args=ARGS, headless=True)
        try:
            yield browser
        finally:
            browser.close()


def open_viewer(browser, url: str, width: int = 1280, height: int = 800):
    """A page on the viewer at url, loaded; returns (page, console errors list)."""
    page = browser.new_page(viewport={"width": width, "height": height})
    errors: list[str] = []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(url)
    try:
        page.wait_for_function("window.viewer && (window.viewer.ready || window.viewer.error)",
                               timeout=READY_TIMEOUT_MS)
    except Exception:
        raise BrowserError(f"{url}: the viewer was not ready after {READY_TIMEOUT_MS / 1000:.0f} s; "
                           f"console: {errors}") from None
    err = page.evaluate("window.viewer.error || null")
    if err:
        raise BrowserError(f"{url}: the viewer reports: {err}")
    return page, errors
