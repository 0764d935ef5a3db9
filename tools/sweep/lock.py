"""One sweep at a time in a sweep's results folder.

Two sweeps writing one folder would run every trial twice, count them
twice in sessions.json and delete each other's trial.json: a sweep holds
an exclusive lock (flock) on <results>/<tag>/.sweep.lock while it runs, and
writes who it is into that file.  A second sweep says who holds the folder
and waits until it is free (then runs only what is still missing).  The
kernel drops the lock of a process that dies, however it dies.
"""
from __future__ import annotations

import contextlib
import fcntl
import os
import socket
import sys
import time
from pathlib import Path

NAME = ".sweep.lock"


@contextlib.contextmanager
def held(folders: list[Path], stream=sys.stderr):
    """Locks every folder (sorted, so two sweeps of overlapping sets cannot
    deadlock) for the duration of the block."""
    files = []
    try:
        for folder in sorted(set(folders)):
            folder.mkdir(parents=True, exist_ok=True)
            f = open(folder / NAME, "a+")
            files.append(f)
            try:
                fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                f.seek(0)
                holder = f.read().strip() or "another sweep"
                print(f"sweep: {folder} is in use by {holder}; waiting until it ends (Ctrl-C to stop "
                      "waiting; nothing of either is lost)", file=stream, flush=True)
                fcntl.flock(f, fcntl.LOCK_EX)
            f.seek(0)
            f.truncate()
            f.write(f"sweep pid {os.getpid()} on {socket.gethostname()} since "
                    f"{time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime())} "
                    f"({' '.join(['sweep'] + sys.argv[1:])})\n")
            f.flush()
        yield
    finally:
        for f in files:
            f.close()
