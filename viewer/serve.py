#!/usr/bin/env python3
"""Serve a converted run with the viewer page, on 127.0.0.1 only.

    viewer/serve.py runs/crawler/view --page build/viewer [--port 8765]

Copies the built page (index.html, viewer.js) into the run's folder, so the
folder is self-contained (any static server can show it), and serves it.
"""
from __future__ import annotations

import argparse
import functools
import shutil
import sys
import threading
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

HOST = "127.0.0.1"
PAGE_FILES = ("index.html", "viewer.js")


class ViewError(RuntimeError):
    """The folder or page to serve is missing; the message says why."""


class QuietHandler(SimpleHTTPRequestHandler):
    def log_message(self, *args):  # one line per request would drown the URL
        pass


def install_page(view_dir: Path, page_dir: Path) -> None:
    if not (view_dir / "run.json").is_file():
        raise ViewError(f"{view_dir}: no run.json (fix: convert the log first, viewer/convert_log.py LOG --out DIR)")
    for name in PAGE_FILES:
        if not (page_dir / name).is_file():
            raise ViewError(f"{page_dir / name} is missing (fix: build the page, `make viewer-page`)")
        shutil.copyfile(page_dir / name, view_dir / name)


def start(view_dir: Path, port: int = 0) -> tuple[ThreadingHTTPServer, str]:
    """A server for view_dir on 127.0.0.1 in a daemon thread, and its URL."""
    handler = functools.partial(QuietHandler, directory=str(view_dir))
    server = ThreadingHTTPServer((HOST, port), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server, f"http://{HOST}:{server.server_address[1]}/index.html"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("view_dir", type=Path, help="folder made by convert_log.py")
    ap.add_argument("--page", type=Path, required=True, help="folder of the built page (build/viewer)")
    ap.add_argument("--port", type=int, default=8765)
    a = ap.parse_args(argv)
    try:
        install_page(a.view_dir, a.page)
        server, url = start(a.view_dir, a.port)
    except ViewError as exc:
        print(f"serve: error: {exc}", file=sys.stderr)
        return 1
    except OSError as exc:
        print(f"serve: error: cannot listen on {HOST}:{a.port}: {exc.strerror} "
              "(fix: choose another port, make view VIEW_PORT=N)", file=sys.stderr)
        return 1
    print(f"serve: {a.view_dir} at {url} (Ctrl-C stops)", flush=True)
    try:
        threading.Event().wait()
    except KeyboardInterrupt:
        server.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
