"""The report's units and paper/previous/new table (tools/sweep/compare.py),
and Fig. 6's two fall rates (tools/sweep/experiments/fig6.py)."""
from __future__ import annotations

import json
import shutil

from helpers import ROOT
from sweep import compare, records, report
from sweep.experiments import fig6


def _root(tmp_path):
    for name in report.NAMES:
        (tmp_path / name).mkdir()
        shutil.copy(ROOT / "results" / name / "results.json", tmp_path / name)
    shutil.copy(ROOT / "results" / "previous.json", tmp_path)
    return tmp_path


def test_previous_json_holds_every_quantity_of_the_results(tmp_path):
    """results/previous.json is `sweep snapshot` of an earlier complete run
    (its source names the commit): the same quantities, with the same paper
    values, as the results on disk, so every row of the table has both;
    except Fig. 3, rerun since with another quadruped and fault (issue 28),
    whose claims are new quantities (the table shows '-' for the old run)."""
    prev = json.loads((ROOT / "results" / "previous.json").read_text())
    new = compare.numbers(_root(tmp_path))
    kept = {k for k in new if not k.startswith("fig3.")}
    assert "commit" in prev["source"] and kept == {k for k in prev["numbers"] if not k.startswith("fig3.")}
    assert any(k.startswith("fig3.") for k in new)
    for key, row in ((k, new[k]) for k in kept):
        old = prev["numbers"][key]
        assert (old["quantity"], old["paper"]) == (row["quantity"], row["paper"]), key
        assert old["value"] and row["value"]


def test_report_compares_the_papers_numbers_with_previous_and_new(tmp_path, monkeypatch):
    root = _root(tmp_path)
    monkeypatch.setattr(report, "estimate", lambda *args, **kw: ["(no estimate in this test)"])
    text = report.write(root, quick=False).read_text()
    assert "## Units: what the paper's \"cm/sec\" most likely is" in text
    assert "`skills/SkillQ.java:190-191`" in text and "`SkillLearner.java:179-183`" in text
    m3 = json.loads((root / "fig5" / "results.json").read_text())["metrics"]["final_velocity_cms"][
        "atron-millipede3"]["learning"]["mean"]
    value = f"{m3:.2f} cm/s = {m3 * 7:.1f} cm per iteration"
    quantity = 'Fig. 5: millipede-3, learning (paper "13.3 cm/sec")'
    prev = json.loads((root / "previous.json").read_text())["numbers"]
    before = next(r["value"] for r in prev.values() if r["quantity"] == quantity)
    assert f"| {quantity} | 13.3 | {before} | {value} |" in text
    assert "| Fig. 6: mtran-walker falls over while learning | 47 % |" in text
    assert "blind random search (ours" in text


def _group(robot, condition, trials):
    return {"robot": robot, "condition": condition, "trials": trials,
            "final_velocity_cms": {"mean": 2.0, "std": 0.5, "n": 2},
            "final_distance_cm_per_iteration": {"mean": 3.0, "std": 0.75, "n": 2}}


def _trial(outcome, tilt, authors):
    return {"outcome": outcome, "tilt_fell": tilt, "authors_fell": authors}


def test_fig6_gives_both_fall_rates():
    walker = _group("mtran-walker", "learning", [_trial("fell", True, True), _trial("completed", True, False),
                                                  _trial("completed", False, False), _trial("completed", False, False)])
    old = _group("mtran-mini-walker", "learning", [_trial("fell", True, None), _trial("completed", False, None)])
    cat = _group("mtran-caterpillar", "learning", [_trial("completed", False, None)])
    robots = fig6.metrics([walker, old, cat], None, None)["robots"]
    w = robots["mtran-walker"]["learning"]
    assert (w["fall_rate"], w["fall_rate_tilt"], w["fall_rate_authors"], w["paper_fall_rate"]) == (0.25, 0.5, 0.25, 0.47)
    o = robots["mtran-mini-walker"]["learning"]
    assert o["fall_rate_tilt"] == 0.5 and o["fall_rate_authors"] is None and o["authors_known"] == 0
    assert robots["mtran-caterpillar"]["learning"]["fall_rate_authors"] is None


def test_older_records_count_an_ended_trial_as_a_tilt_fall():
    assert records.tilt_fell({"outcome": "fell"}) is True
    assert records.tilt_fell({"outcome": "completed"}) is False
    new = {"outcome": "completed", "stop_on_fall": "authors", "tilt_fell_at_s": 12.5}
    assert records.tilt_fell(new) is True
    assert records.tilt_fell({**new, "tilt_fell_at_s": None}) is False
