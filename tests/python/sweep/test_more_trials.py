"""More trials of a figure (tools/sweep/experiments/more.py): the extra
sweeps' rates alone and pooled with the figure's, from their results files;
each sweep file states its plan, which the report quotes."""
from __future__ import annotations

import json

from sweep import spec
from sweep.experiments import more


def falls(tmp_path, tag, fell, run):
    (tmp_path / tag).mkdir()
    robots = {r: {"learning": {"fell": fell, "trials_run": run}} for r in ("mtran-mini-walker", "mtran-walker")}
    (tmp_path / tag / "results.json").write_text(json.dumps({"metrics": {"robots": robots}}))


def test_fall_rates_alone_and_pooled(tmp_path):
    falls(tmp_path, "fig6", 5, 15)
    assert more.fall_rows(tmp_path) == [], "before fig6-falls has run: fig6's own section says it"
    falls(tmp_path, "fig6-falls", 12, 60)
    rows = more.fall_rows(tmp_path)
    assert [r["n"] for r in rows] == [60, 75, 60, 75]
    alone, pooled = rows[0], rows[1]
    assert abs(alone["est"] - 20.0) < 1e-9 and abs(pooled["est"] - 100 * 17 / 75) < 1e-9
    assert alone["lo"] < alone["est"] < alone["hi"] and pooled["hi"] - pooled["lo"] < alone["hi"] - alone["lo"]
    assert all(r["verdict"] in ("agrees", "differs", "cannot tell") and "Fisher" in r["how"] for r in rows)


def test_fig4_sizes_pooled(tmp_path):
    def sweep(tag, per):
        (tmp_path / tag).mkdir()
        (tmp_path / tag / "results.json").write_text(json.dumps({"groups": [{"modules": 80, "per_trial": per}]}))
    conv = {"converged_s": 3000.0, "end_s": 7210.0, "divergences": 1, "exposure_h": 1.0}
    cens = {"converged_s": None, "end_s": 7210.0, "divergences": 0, "exposure_h": None}
    sweep("fig4", [conv, cens])
    sweep("fig4-more", [conv, conv, cens])
    rows = more.convergence_rows(tmp_path)
    assert rows[0].startswith("| 80 | fig4-more alone | 3 | 2 |") and rows[1].startswith("| 80 | pooled with fig4's | 5 | 3 |")
    assert "| 1.00 [" in rows[1], "3 divergences in 3 h of exposure: 1 per hour"


def test_each_extra_sweep_states_its_plan_and_continues_the_figures_seeds():
    for name, base in more.EXTENDS.items():
        text = more.plan(name)
        assert "Aim:" in text and "Cost:" in text and "h on 2 workers" in text, name
        s, b = spec.load(name, quick=False), spec.load(base, quick=False)
        assert s.analysis == b.analysis == base
        c = s.conditions[0]
        own = max(x.max_trials if x.until_completed else x.trials for x in b.conditions)
        assert c.first_seed_trial >= own, f"{name}: its seeds must start past {base}'s {own} trials"
