"""The sweep's progress bar: trials done, running and left, with an ETA
weighted by each trial's cost (modules x simulated steps)."""
from __future__ import annotations

import sys
import time


def _clock(s: float) -> str:
    s = int(round(s))
    return f"{s // 3600}h{s % 3600 // 60:02d}m" if s >= 3600 else f"{s // 60}m{s % 60:02d}s"


class Progress:
    def __init__(self, label: str, total_cost: float, n_total: int, n_before: int = 0, stream=sys.stderr):
        """n_before: trials finished in earlier sessions, shown as done."""
        self.label, self.total, self.n_total, self.stream = label, total_cost, n_total, stream
        self.n_before = n_before
        self.done_cost, self.n_done, self.t0 = 0.0, 0, time.monotonic()
        self.tty = stream.isatty()
        self.last_line = 0.0

    def grow(self, cost: float) -> None:
        """A trial added on the way (until_completed)."""
        self.total += cost
        self.n_total += 1

    def finished(self, cost: float) -> None:
        self.done_cost += cost
        self.n_done += 1

    def show(self, running: int, force: bool = False) -> None:
        now = time.monotonic()
        if not (self.tty or force or now - self.last_line > 30):
            return
        self.last_line = now
        elapsed = now - self.t0
        frac = self.done_cost / self.total if self.total else 1.0
        eta = "?" if frac <= 0 else _clock(elapsed * (1 - frac) / frac)
        width = 30
        bar = "#" * int(width * frac) + "." * (width - int(width * frac))
        left = self.n_total - self.n_done - running
        line = (f"{self.label}: [{bar}] {self.n_before + self.n_done} done, {running} running, {left} left, "
                f"{_clock(elapsed)} elapsed, ETA {eta}")
        if self.tty:
            self.stream.write("\r" + line + "\x1b[K")
        else:
            self.stream.write(line + "\n")
        self.stream.flush()

    def close(self) -> None:
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()
