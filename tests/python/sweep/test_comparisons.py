"""Every comparison with the paper carries our 95 % interval and a verdict
by the one rule (tools/sweep/stats.py), on the committed results, and the
report shows each of them with the rule."""
from __future__ import annotations

import json

import pytest

from helpers import ROOT
from sweep import experiments, report, stats

WITH_ROWS = [n for n, e in experiments.PAPER.items() if hasattr(e, "comparisons")]


def _res(name):
    path = ROOT / "results" / name / "results.json"
    if not path.is_file():
        pytest.skip(f"no results/{name}")
    return json.loads(path.read_text())


@pytest.mark.parametrize("name", WITH_ROWS)
def test_every_comparison_row_carries_an_interval_and_a_verdict(name):
    rows = experiments.PAPER[name].comparisons(_res(name))
    assert rows, f"{name}: no comparison with the paper"
    for r in rows:
        assert r["lo"] is not None and r["hi"] is not None, r["quantity"]
        assert r["lo"] <= r["hi"], r["quantity"]
        if r["est"] is not None:
            assert r["lo"] - 1e-9 <= r["est"] <= r["hi"] + 1e-9, r["quantity"]
        assert r["verdict"] in ("agrees", "differs", "cannot tell"), r["quantity"]
        assert r["n"], r["quantity"]
        if r["claim"] is None:  # a numeric paper value: its verdict is the rule's
            assert r["verdict"] == stats.verdict(r["paper"], r["lo"], r["hi"], r["effect"])


def test_fig4_and_fig6_state_what_the_issue_measured():
    """Fig. 4(b) per hour after convergence (0.22 at 10 modules, rising);
    the offset 359 s is inside its interval with the paper's 182 s (cannot
    tell); the walker's falls 4 of 14 against 9 of 19 (Fisher p 0.31)."""
    r4 = _res("fig4")
    rate = {g["modules"]: g["divergences_per_hour"] for g in r4["groups"]}
    assert rate[10]["rate"] == pytest.approx(0.22, abs=0.005) and rate[10]["lo"] >= 0
    rows = {r["quantity"]: r for r in experiments.fig4.comparisons(r4)}
    off = rows["Fig. 4(a): convergence time offset, fit over the converged trials, 10-60 modules"]
    assert off["lo"] < 182 < off["hi"] and off["verdict"] == "cannot tell"
    walker = next(r for r in experiments.fig6.comparisons(_res("fig6")) if "mtran-walker, share" in r["quantity"])
    assert "9 of 19" in walker["how"] and "p = 0.31" in walker["how"]


def test_the_report_states_the_rule_and_renders_each_row():
    for name in WITH_ROWS:
        res = _res(name)
        text = "\n".join(report.comparisons_table(experiments.PAPER[name], res))
        for r in experiments.PAPER[name].comparisons(res):
            assert f"| {r['quantity']} |" in text and f"**{r['verdict']}**" in text
    assert "agrees" in stats.RULE and "cannot tell" in stats.RULE and "differs" in stats.RULE
