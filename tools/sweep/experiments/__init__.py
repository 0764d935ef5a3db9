"""One module per experiment, each holding that experiment's paper numbers,
its analysis, its tables, its comparison rows and its figures:

    metrics(groups, objs, sweep) -> dict   the experiment's numbers in results.json
    group_metrics(records) -> dict         optional: added to each group's results
    table(res) -> list[str]                its Markdown table(s) in REPORT.md
    rows(res) -> (key, quantity, paper, value), ...
                                           the paper's numbers, for the previous/new
                                           table (the paper's experiments only)
    FIGURES = {file stem: function of res returning a matplotlib figure}

`spec.py` names a sweep's experiment in its `analysis:` key."""
from __future__ import annotations

from . import cpg, fig3, fig4, fig5, fig6, links, sensitivity

PAPER = {"fig3": fig3, "fig4": fig4, "fig5": fig5, "fig6": fig6}
# Beyond the paper (issue 18): their own section, after the paper's; the make target of each.
EXTRA = {"cpg": cpg, "links": links}
EXTRA_TARGETS = {"cpg": "fig-cpg", "links": "fig-links"}
ALL = {**PAPER, **EXTRA}
# Every sweep `sweep report` refreshes: the experiments', and the physics
# variants of some of them (sensitivity.py; each analysed as its figure).
SWEEPS = list(ALL) + sensitivity.SWEEPS
