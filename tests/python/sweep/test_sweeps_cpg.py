"""Issue 18's sweeps (cpg, links) without running trials: condition
overrides, the time-to-90 % and verdict definitions, and results, figures
and report sections from scripted trial records."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from sweep import analysis, plots, records, report, runner, spec, stats
from sweep.experiments import cpg, links



def test_conditions_override_controller_and_links():
    s = spec.load("links", quick=False)
    assert len(s.conditions) == 3 * 2 * 7
    c = next(c for c in s.conditions if c.label == "cpg-walker-m60-r00")
    assert c.experiment_doc["links"]["loss"] == 0.6 and c.experiment_doc["links"]["reward_loss"] == 0
    assert c.experiment_doc["controller"] == {"strategy": 0, "phase_every": 5, "eval_every": 5, "sigma": 0.08,
                                              "adapt": 0.2}, "the file's keys are kept"
    p = next(c for c in s.conditions if c.label == "paper-crawler-m00-r30")
    assert p.experiment_doc["links"] == {"loss": 0, "delay_steps": 0, "baud": 19200, "reward_loss": 0.3}
    cpg = spec.load("cpg", quick=True)
    spsa = next(c for c in cpg.conditions if c.label == "spsa-mtran")
    assert spsa.experiment_doc["controller"]["strategy"] == 1 and spsa.iterations == 30
    assert spsa.until_completed == 2 and spsa.max_trials == 4


@pytest.mark.parametrize("override,message", [
    ("links: {los: 0.1}", "conditions[0].links.los: unknown key (fix: use only baud, delay_steps, loss, reward_loss)"),
    ("controller: {strategy: fast}", "conditions[0].controller.strategy: 'fast' is not a number (fix: give a number)"),
    ("links: 0.3", "conditions[0].links: not a mapping of names to values (fix: write links: {name: value})"),
])
def test_bad_overrides_are_refused_with_file_and_fix(tmp_path, override, message):
    f = tmp_path / "bad.yaml"
    f.write_text("name: bad\nanalysis: links\nconditions:\n"
                 "  - {label: a, experiment: tools/experiments/cpg-crawler.yaml, robots: [robots/atron-crawler.yaml], "
                 f"trials: 1, {override}}}\n")
    with pytest.raises(spec.SpecError) as e:
        spec.load(str(f), quick=False)
    assert str(e.value) == f"{f}: {message}"


def test_time_to_90_percent_of_the_final_velocity():
    # 100 iterations, windows of 1: 0.01 m/s until 40, then 0.02 m/s.
    v = [0.01] * 40 + [0.02] * 60
    assert records.final_velocity(v) == pytest.approx(2.0)
    assert records.time_to_90(v, 7.0, 100) == 41 * 7.0
    assert records.time_to_90([0.0] * 100, 7.0, 100) is None, "no velocity: no time"
    # 300 iterations: windows of 3; the first window at >= 1.8 cm/s ends at 3 k.
    v = list(np.linspace(0, 0.02, 300))
    t = records.time_to_90(v, 1.5, 300)
    assert t == pytest.approx((np.argmax(np.convolve(v, np.ones(3) / 3, "valid")[::3] * 100 >= 0.9 *
                                          records.final_velocity(v)) + 1) * 3 * 1.5)


def test_verdicts_need_a_clear_difference():
    a = {"mean": 5.0, "std": 0.5, "n": 10}
    assert stats.versus(a, {"mean": 3.0, "std": 0.5, "n": 10}) == "better"
    assert stats.versus(a, {"mean": 4.8, "std": 0.5, "n": 10}) == "no clear difference"
    assert stats.versus(a, {"mean": 3.0, "std": 0.5, "n": 10}, higher_better=False) == "worse"
    assert stats.versus(a, {"mean": 3.0, "std": 0.5, "n": 1}) == "not enough trials"


def scripted(sweep, root: Path, level) -> list:
    """Groups with made-up records: velocity rises to `level(group)` m/s."""
    groups = runner.groups_of(sweep, root, keep_logs=True)
    for g in groups:
        n = g.cond.iterations
        limit = g.cond.max_trials if g.dynamic else g.cond.trials
        for t in range(limit):
            top = level(g) * (1 + 0.1 * t)
            g.records[t] = {"trial": t, "seed": t + 1, "outcome": "completed", "iterations": n,
                            "period_s": g.cond.experiment_doc["period"],
                            "velocity_mps": list(np.minimum(np.arange(1, n + 1) / (n / 2), 1) * top)}
    return groups


def test_links_results_figures_and_report_from_scripted_trials(tmp_path, monkeypatch):
    monkeypatch.setenv("RESULTS", str(tmp_path))
    sweep = spec.load("links", quick=True)

    def level(g):  # the paper's strategy loses velocity with message loss, the CPG less so
        links = g.cond.experiment_doc["links"]
        slope = 0.5 if g.cond.label.startswith("paper") else 0.2
        return 0.02 * (1 - slope * links["loss"] - 0.5 * links["reward_loss"])
    res = analysis.results(sweep, scripted(sweep, tmp_path, level), runner.module_names)
    rows = res["metrics"]["robots"]["walker"]["paper"]
    assert [(r["message_loss"], r["reward_loss"]) for r in rows][:5] == [(0, 0), (0.1, 0), (0.3, 0), (0.6, 0), (0.9, 0)]
    assert rows[4]["final_velocity_cms"]["mean"] < rows[0]["final_velocity_cms"]["mean"]
    (tmp_path / "links-quick").mkdir(exist_ok=True)
    (tmp_path / "links-quick" / "results.json").write_text(json.dumps(res))
    paths = plots.write(res, links.FIGURES, tmp_path / "links-quick")
    assert [p.name for p in paths] == ["links-velocity.png", "links-time.png"]
    text = "\n".join(report.extra_sections(tmp_path, quick=True))
    assert "**QUICK: reduced trials and iterations, a smoke test, not a result.**" in text
    # Trials reach 0.011 and 0.0121 m/s against 0.02 and 0.022 without loss: 55 %.
    line = next(x for x in text.splitlines() if x.startswith("| walker | paper | 90 % | 0 % |"))
    assert "(55 % of no loss; worse)" in line and line.endswith("| 0/2 | 0/0 | 2 |"), line
    assert "## cpg\n\nNot run yet (`make fig-cpg QUICK=1`)." in text
    full = "\n".join(report.extra_sections(tmp_path, quick=False))
    assert "Not run in full yet (`make fig-links`).\n\n**QUICK smoke test only** (`make fig-links QUICK=1`" in full
    assert "Not run in full yet (`make fig-cpg`).\n" in full and full.count("QUICK smoke test only") == 1


def test_cpg_results_compare_with_the_papers_trials_on_disk(tmp_path, monkeypatch):
    monkeypatch.setenv("RESULTS", str(tmp_path))
    sweep = spec.load("cpg", quick=True)
    res = analysis.results(sweep, scripted(sweep, tmp_path, lambda g: 0.03), runner.module_names)
    row = res["metrics"]["robots"]["mtran-walker"]
    assert row["paper"] is None and "hill_vs_paper" not in row, "no fig6 results in this folder"
    assert row["hill"]["completed"] == 2 and row["hill"]["t90_s"]["mean"] is not None
    fig = cpg.cpg(res)
    assert len(fig.axes) == 8
    text = "\n".join(cpg.table(res))
    assert "no paper results on disk" in text


def test_falls_are_counted_timed_and_shown_where_no_trial_completed(tmp_path, monkeypatch):
    monkeypatch.setenv("RESULTS", str(tmp_path))
    sweep = spec.load("cpg", quick=True)
    groups = scripted(sweep, tmp_path, lambda g: 0.03)
    for g in groups:  # every SPSA walker trial falls, after 10, 14, 18, 22 iterations of 1.5 s
        if g.cond.label == "spsa-mtran" and Path(g.robot).stem == "mtran-walker":
            for t, r in g.records.items():
                r.update(outcome="fell", velocity_mps=r["velocity_mps"][:10 + 4 * t])
    res = analysis.results(sweep, groups, runner.module_names)
    row = res["metrics"]["robots"]["mtran-walker"]
    assert (row["spsa"]["fell"], row["spsa"]["completed"], row["spsa"]["trials"]) == (4, 0, 4), "QUICK max_trials 4"
    assert row["spsa"]["fall_median_s"] == 16 * 1.5 and row["hill"]["fall_median_s"] is None
    line = next(x for x in cpg.table(res) if x.startswith("| mtran-walker | CPG SPSA |"))
    assert "| 4/4 (median 0.4 min) |" in line and "| 4 (0) |" in line, line
    line = next(x for x in cpg.table(res) if x.startswith("| mtran-walker | CPG hill |"))
    assert f"| 0/{row['hill']['trials']} |" in line, line
    ax = cpg.cpg(res).axes[list(res["metrics"]["robots"]).index("mtran-walker")]
    assert any("CPG, SPSA: no trial completed" in t.get_text() for t in ax.texts)


def test_links_figure_says_why_a_family_has_no_curve(tmp_path, monkeypatch):
    monkeypatch.setenv("RESULTS", str(tmp_path))
    sweep = spec.load("links", quick=True)
    groups = scripted(sweep, tmp_path, lambda g: 0.02)
    for g in groups:  # the CPG walker falls in every trial at every loss level
        if g.cond.label.startswith("cpg-walker"):
            for r in g.records.values():
                r.update(outcome="fell", velocity_mps=r["velocity_mps"][:5])
    res = analysis.results(sweep, groups, runner.module_names)
    fig = links.links_velocity(res)
    walker = list(res["metrics"]["robots"]).index("walker")
    message, reward = fig.axes[2 * walker], fig.axes[2 * walker + 1]
    assert [t.get_text() for t in message.texts] == ["CPG, hill climbing: no trial completed (10/10 fell)"]
    assert [t.get_text() for t in reward.texts] == ["CPG, hill climbing: no trial completed (6/6 fell)"]
    assert not fig.axes[0].texts, "the other robots completed"


def test_fall_rates_are_judged_by_their_counts():
    def rate(fell, trials):
        return {"fell": fell, "trials": trials}
    assert stats.versus_falls(rate(40, 40), rate(4, 14)) == "worse"
    assert stats.versus_falls(rate(0, 10), rate(0, 10)) == "no clear difference"
    assert stats.versus_falls(rate(1, 10), rate(2, 10)) == "no clear difference"
    assert stats.versus_falls(rate(0, 10), rate(8, 10)) == "better"
    assert stats.versus({"mean": None, "std": None, "n": 0}, {"mean": 2.5, "std": 0.3, "n": 10}) == \
        "no completed trial"


def test_a_cpg_trial_is_measured_by_its_incumbent_in_the_evaluation_iterations():
    """Evaluations (k % 5 == 0) at 0.01 m/s for the first 50 iterations,
    then 0.03; exploring iterations always 0.005: the final velocity is the
    incumbent's 3 cm/s, the exploring one 0.5, the climb factor 3, and the
    time to 90 % the end of the first window holding a 3 cm/s evaluation."""
    v = [(0.01 if k < 50 else 0.03) if k % 5 == 0 else 0.005 for k in range(100)]
    t = cpg.trial_numbers(v, 7.0, 100, 5)
    assert t["final_cms"] == pytest.approx(3.0) and t["explore_cms"] == pytest.approx(0.5)
    assert t["start_cms"] == pytest.approx(1.0) and t["climb"] == pytest.approx(3.0)
    assert t["t90_s"] == 51 * 7.0
    assert cpg.trial_numbers(v, 7.0, 100, 1)["final_cms"] == pytest.approx(np.mean(v[90:]) * 100), \
        "eval_every 1 (the paper's strategy): every iteration counts"
