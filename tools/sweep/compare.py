"""The paper's numbers next to the previous results and the new ones.

`numbers(root)` reads each sweep's results.json into one row per number the
paper states (display strings with their units, from each experiment's
rows()); `snapshot(root)` keeps them as results/previous.json, so that
after a rerun the report can show what the numbers were (`python -m sweep
snapshot`, PYTHONPATH=tools)."""
from __future__ import annotations

import json
from pathlib import Path

from .experiments import PAPER

PREVIOUS = "previous.json"


def numbers(root: Path, quick: bool = False) -> dict:
    out = {}
    for name, exp in PAPER.items():
        path = root / (f"{name}-quick" if quick else name) / "results.json"
        if path.is_file():
            res = json.loads(path.read_text())
            for key, quantity, paper, value in exp.rows(res):
                out[key] = {"quantity": quantity, "paper": paper, "value": value}
    return out


def snapshot(root: Path, source: str) -> Path:
    """results/previous.json: today's numbers, kept for the next report."""
    path = root / PREVIOUS
    path.write_text(json.dumps({"source": source, "numbers": numbers(root)}, indent=1, sort_keys=True) + "\n")
    return path


def table(root: Path, quick: bool = False) -> list[str]:
    prev_path = root / PREVIOUS
    if quick or not prev_path.is_file():
        return []
    prev = json.loads(prev_path.read_text())
    new = numbers(root)
    rows = ["## The paper's numbers: previous and new results", "",
            f"Previous: {prev['source']} (`{PREVIOUS}`); new: the results above.", "",
            "| quantity | paper | previous | new |", "|---|---|---|---|"]
    for key in list(prev["numbers"]) + [k for k in new if k not in prev["numbers"]]:
        p, n = prev["numbers"].get(key), new.get(key)
        row = n or p
        rows.append(f"| {row['quantity']} | {row['paper']} | {p['value'] if p else '-'} | {n['value'] if n else '-'} |")
    return rows + [""]
