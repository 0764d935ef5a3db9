"""The full-reproduction estimate of results/REPORT.md normalised by the
speed reference (tools/sweep/report.py): a trial time scales by the
reference measured here, under the load of the sweep's workers, against
the trial's own; old trials without one count as measured;
and the last full run is found in the sweeps' sessions.json: one
`make reproduce` session, or the sessions that ran every trial held."""
from __future__ import annotations

import json
import time

from sweep import report, runner, spec, trial



def test_the_reference_is_a_real_bench_step_of_the_fixed_robot():
    us = trial.reference_us_per_step()
    assert us is not None and 5 < us < 100_000, us
    rec = trial.reference_record()
    assert rec["robot"] == "robots/atron-millipede-L08.yaml" and rec["profile"] == "ussr-legacy"


def test_every_trial_measures_its_own_reference(tmp_path, monkeypatch):
    # A virtual machine's speed drifts within a session (2x within 30 min
    # on 2026-12-21), so the reference is measured before every trial, not
    # once per worker: two trials, two real measurements, each recorded.
    real, runs = trial.reference_command, []
    monkeypatch.setattr(trial, "reference_command", lambda: runs.append(1) or real())
    group = runner.groups_of(spec.load("fig3", quick=True), tmp_path, True)[0]
    for t in (0, 1):
        assert trial.run_trial(group.task(tmp_path, t, False))["outcome"] == "completed"
    refs = [json.loads((group.folder(tmp_path, t) / "timing.json").read_text())["reference"]["us_per_step"]
            for t in (0, 1)]
    assert len(runs) == 2 and all(5 < us < 100_000 for us in refs), (runs, refs)


def test_trial_times_scale_by_the_reference_of_their_session(tmp_path):
    slow = tmp_path / "slow.json"
    slow.write_text(json.dumps({"wall_s": 400.0, "reference": {"us_per_step": 200.0}}))
    old = tmp_path / "old.json"
    old.write_text(json.dumps({"wall_s": 300.0}))
    seen = {"normalised": 0, "raw": 0}
    # a machine twice as fast as the trial's (100 against 200 us per step)
    assert report._trial_wall(slow, 100.0, seen) == 200.0
    assert report._trial_wall(old, 100.0, seen) == 300.0
    assert seen == {"normalised": 1, "raw": 1}
    note = report._normalised_note(100.0, seen, 2)
    assert "100.0 us per step on this machine" in note and "1 trials ran before sessions" in note
    assert "2 runs at once" in note


def test_the_reference_here_runs_one_per_worker_at_once(monkeypatch):
    # A sweep's workers measure their references while the others run: the
    # report's runs overlap the same way (2 runs of 0.6 s in a round take
    # 0.6 s, not 1.2 s) and it takes the median, not the best.
    values = iter(["50", "70", "60", "90", "55", "65"])
    monkeypatch.setattr(trial, "reference_command",
                        lambda: ["sh", "-c", f"sleep 0.6; echo us_per_step {next(values)}"])
    t0 = time.monotonic()
    assert report.reference_here(2, rounds=3) == 62.5
    assert time.monotonic() - t0 < 3.0


def test_the_reference_here_is_a_real_measurement():
    us = report.reference_here(2, rounds=1)
    assert us is not None and 5 < us < 100_000, us


def test_last_full_run_is_the_latest_session_of_all_four(tmp_path):
    assert "not recorded" in report.last_full_run(tmp_path)
    four = ["fig3", "fig5", "fig6", "fig4"]
    for name in report.NAMES:
        (tmp_path / name).mkdir()
        (tmp_path / name / "sessions.json").write_text(json.dumps([
            {"elapsed_s": 7200.0, "workers": 2, "new_trials": 10, "sweeps_run_together": four,
             "started_utc": "2026-12-01T10:00:00Z"},
            {"elapsed_s": 5400.0, "workers": 2, "new_trials": 10, "sweeps_run_together": four,
             "started_utc": "2026-12-02T10:00:00Z"},
            {"elapsed_s": 60.0, "workers": 2, "new_trials": 1, "sweeps_run_together": [name],
             "started_utc": "2026-12-03T10:00:00Z"},
        ]))
    for name in report.NAMES:
        (tmp_path / name / "results.json").write_text(json.dumps({"trials_done": 10}))
    # each sweep's session record counts 10 new trials: the whole 40
    assert report.last_full_run(tmp_path) == ("Wall time of the last full run, started 2026-12-02T10:00:00Z "
                                              "on 2 workers: 1.50 h.")
    (tmp_path / "fig4" / "results.json").write_text(json.dumps({"trials_done": 90}))
    assert report.last_full_run(tmp_path) == (
        "Wall time of the last `make reproduce` session (40 of the 120 trials; a resumption, not a full run), "
        "started 2026-12-02T10:00:00Z on 2 workers: 1.50 h.")


def test_a_full_run_in_several_sessions_is_their_sum(tmp_path):
    # Every trial held was run, by sessions of one or more sweeps: their
    # wall times add up, a session shared by two sweeps counted once, and
    # an older session whose trials were since rerun not at all.
    sessions = {"fig3": [("2026-12-01T08:00:00Z", ["fig3"], 999.0, 20),
                         ("2026-12-02T09:00:00Z", ["fig3", "fig5"], 1000.0, 20)],
                "fig5": [("2026-12-02T09:00:00Z", ["fig3", "fig5"], 1000.0, 120)],
                "fig4": [("2026-12-02T10:00:00Z", ["fig4"], 3000.0, 60),
                         ("2026-12-02T12:00:00Z", ["fig4"], 5.0, 0),
                         ("2026-12-03T10:00:00Z", ["fig4"], 1500.0, 30)],
                "fig6": [("2026-12-03T12:00:00Z", ["fig6"], 1700.0, 101)]}
    for name, rows in sessions.items():
        (tmp_path / name).mkdir()
        (tmp_path / name / "sessions.json").write_text(json.dumps([
            {"started_utc": t, "sweeps_run_together": together, "elapsed_s": e, "new_trials": n, "workers": 2}
            for t, together, e, n in rows]))
        held = {"fig3": 20, "fig5": 120, "fig4": 90, "fig6": 101}[name]
        (tmp_path / name / "results.json").write_text(json.dumps({"trials_done": held}))
    line = report.last_full_run(tmp_path)
    assert "the 4 sessions that ran the 331 trials they hold took 2.00 h together" in line, line
    assert "fig3+fig5 1000 s, started 2026-12-02T09:00:00Z on 2 workers" in line and "999" not in line
    (tmp_path / "fig6" / "results.json").write_text(json.dumps({"trials_done": 102}))
    assert "not recorded" in report.last_full_run(tmp_path)
