"""One module per experiment, each holding that experiment's paper numbers,
its analysis, its tables, its comparison rows and its figures:

    metrics(groups, objs, sweep) -> dict   the experiment's numbers in results.json
    group_metrics(records) -> dict         optional: added to each group's results
    table(res) -> list[str]                its Markdown table(s) in REPORT.md
    rows(res) -> (key, quantity, paper, value), ...
                                           the paper's numbers, for the previous/new
                                           table (the paper's experiments only)
    FIGURES = {file stem: function of res returning a matplotlib figure}
    gaits(folder) -> list[str]             optional: the gaits learned, from
                                           folder/gaits/ (gait.py), in REPORT.md

    MAKE_TARGET = "fig-..."                 beyond the paper only: its own section
                                           in the report, run by this make target

A sweep file names its experiment in its `analysis:` key, one of
spec.ANALYSES (the one list of their names); each is the module here of
that name."""
from __future__ import annotations

import importlib

from ..spec import ANALYSES
from . import more, sensitivity

ALL = {name: importlib.import_module(f"{__name__}.{name}") for name in ANALYSES}
PAPER = {name: m for name, m in ALL.items() if not hasattr(m, "MAKE_TARGET")}
# Beyond the paper (issue 18): their own section, after the paper's.
EXTRA = {name: m for name, m in ALL.items() if hasattr(m, "MAKE_TARGET")}
EXTRA_TARGETS = {name: m.MAKE_TARGET for name, m in EXTRA.items()}
# Every sweep `sweep report` refreshes: the experiments', the physics
# variants of some of them (sensitivity.py) and their extra trials (more.py),
# each analysed as its figure.
SWEEPS = list(ALL) + sensitivity.SWEEPS + more.SWEEPS
