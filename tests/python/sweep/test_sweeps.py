"""The paper's experiments as Dask sweeps (tools/sweep): a QUICK run of all
four end to end on a real local cluster (real sim_host trials, real
figures), resumption after Ctrl-C and after killing everything, and the
same per-trial results on 1 and 2 workers."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from sweep import runner, spec
from sweep.experiments import fig3, fig4, fig5, fig6

from helpers import ROOT

TAGS = ["fig3-quick", "fig4-quick", "fig5-quick", "fig6-quick"]


def sweep_cmd(args, results: Path, **kw):
    env = dict(os.environ, RESULTS=str(results))
    return subprocess.Popen([sys.executable, "-m", "sweep", *args], cwd=ROOT, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw)


def sweep_run(args, results: Path) -> str:
    p = sweep_cmd(args, results)
    out, _ = p.communicate(timeout=600)
    assert p.returncode == 0, out
    return out


@pytest.fixture(scope="module")
def quick(tmp_path_factory) -> Path:
    results = tmp_path_factory.mktemp("quick")
    sweep_run(["run", "fig3", "fig4", "fig5", "fig6", "--quick", "--workers", "2"], results)
    return results


def load(results: Path, tag: str) -> dict:
    return json.loads((results / tag / "results.json").read_text())


def trial_files(folder: Path) -> dict:
    return {p.relative_to(folder): p.read_bytes() for p in sorted(folder.glob("trials/*/*/*/trial.json"))}


def test_quick_run_of_all_four_writes_results_figures_and_report(quick):
    for tag in TAGS:
        res = load(quick, tag)
        assert res["quick"] and res["complete"], tag
        for png in {"fig4-quick": ["fig4a", "fig4b"]}.get(tag, [tag[:4]]):
            assert (quick / tag / f"{png}.png").stat().st_size > 10_000
    assert [g["trials_done"] for g in load(quick, "fig3-quick")["groups"]] == [2, 2]
    assert [g["legs"] for g in load(quick, "fig4-quick")["groups"]] == [4, 8]
    assert len(load(quick, "fig5-quick")["groups"]) == 14  # 4 robots x 3, and the basic strategy's snake x 2
    for g in load(quick, "fig6-quick")["groups"]:  # until 2 completed, at most 4 trials
        done = [t["outcome"] for t in g["trials"]]
        assert done.count("completed") == 2 or len(done) == 4
        assert done[-1] == "completed" or len(done) == 4
    report = (quick / "REPORT-quick.md").read_text()
    assert "**QUICK RUN**" in report and report.count("Status: complete") == 4
    assert "| millipede-3, learning, cm/s (the paper's unit taken literally) | 13.3 |" in report
    assert "| millipede-3, learning, cm per 7-s iteration (hypothesis: the paper's \"cm/sec\") | 13.3 |" in report
    assert "| mtran-walker | 47 % |" in report


def test_each_trial_records_the_code_that_made_it(quick):
    version = subprocess.run([str(ROOT / "build" / "bin" / "sim_host"), "--version"], capture_output=True,
                             text=True, check=True).stdout.split()[1]
    timings = [json.loads(p.read_text()) for p in (quick / "fig3-quick").glob("trials/*/*/*/timing.json")]
    assert len(timings) == 4 and all(t["sim_host"] == version for t in timings), timings
    assert f"Code of the trials (`sim_host --version`): {version} (4)." in (quick / "REPORT-quick.md").read_text()


def test_seeds_are_derived_and_recorded(quick):
    for p in (quick / "fig5-quick").glob("trials/*/*/*/trial.json"):
        rec = json.loads(p.read_text())
        name = f"fig5-{rec['condition']}"
        assert rec["seed"] == spec.seed_of(name, rec["robot"], rec["trial"])
        summary = json.loads((p.parent / "summary.json").read_text())
        assert summary["seed"] == rec["seed"] and summary["velocity_mps"] == rec["velocity_mps"]


def labels(ax) -> list[str]:
    return ax.get_legend_handles_labels()[1]


def test_figures_hold_the_expected_series(quick):
    f3 = fig3.fig3(load(quick, "fig3-quick"))
    ax = f3.axes[0]
    assert labels(ax) == ["learning (n=2)", "random movement (n=2)"]
    assert len([ln for ln in ax.lines if ln.get_linestyle() == "--"]) == 3  # the three events
    assert "QUICK" in ax.get_title()
    r4 = load(quick, "fig4-quick")
    assert any(lb.startswith("paper: 52 s/module + 182 s") for lb in labels(fig4.fig4a(r4).axes[0]))
    assert labels(fig4.fig4b(r4).axes[0]) == ["divergences per hour"]
    f5 = fig5.fig5(load(quick, "fig5-quick"))
    assert [a.get_title() for a in f5.axes] == ["atron-snake7", "atron-millipede2", "atron-millipede3",
                                                "atron-quadrupedal-gt", "atron-snake7-basic"]
    for a in f5.axes[:4]:
        assert labels(a) == ["learning (n=2)", "random movement (n=2)", "blind random search (n=2)"]
    assert labels(f5.axes[4]) == ["basic strategy (no gait table) (n=2)", "random movement, basic controller (n=2)"]
    f6 = fig6.fig6(load(quick, "fig6-quick"))
    assert len(f6.axes) == 3 and all(labels(a)[0].startswith("learning") for a in f6.axes)


def test_fig4_trials_record_contributing_legs(quick):
    for p in (quick / "fig4-quick").glob("trials/*/*/*/trial.json"):
        rec = json.loads(p.read_text())
        legs = rec["legs"]
        assert len(legs["forward"]) == len(legs["backward"]) == rec["iterations"] + 1
        assert all(0 <= f <= 1 for f in legs["forward"] + legs["backward"])
        assert legs["forward"][0] == 0  # nothing learned before the first reward
        assert max(max(legs["forward"]), max(legs["backward"])) > 0


def test_one_and_two_workers_give_identical_trials(quick, tmp_path):
    sweep_run(["run", "fig3", "--quick", "--workers", "1"], tmp_path)
    one, two = trial_files(tmp_path / "fig3-quick"), trial_files(quick / "fig3-quick")
    assert len(one) == 4 and one == two
    assert (tmp_path / "fig3-quick/results.json").read_bytes() == (quick / "fig3-quick/results.json").read_bytes()


def wait_for_trials(folder: Path, n: int, proc, limit=120.0):
    t0 = time.monotonic()
    while len(list(folder.glob("trials/*/*/*/trial.json"))) < n:
        assert proc.poll() is None, proc.stdout.read()
        assert time.monotonic() - t0 < limit, "no trial finished in time"
        time.sleep(0.02)


def test_interrupted_and_killed_sweep_resumes_to_the_same_results(quick, tmp_path):
    from sweep import spec
    tag = "fig5-quick"
    n = sum(len(c.robots) * c.trials for c in spec.load("fig5", quick=True).conditions)  # 28 since the basic strategy
    folder = tmp_path / tag
    p = sweep_cmd(["run", "fig5", "--quick", "--workers", "2"], tmp_path, start_new_session=True)
    wait_for_trials(folder, 1, p)
    os.killpg(p.pid, signal.SIGINT)  # Ctrl-C in a terminal: the whole process group
    out, _ = p.communicate(timeout=60)
    assert p.returncode == 130, out
    assert "interrupted;" in out and "Traceback" not in out, out
    first = trial_files(folder)
    assert 1 <= len(first) < n and not (folder / "results.json").exists()
    # everything at once: driver, scheduler, workers and sim_host
    p = sweep_cmd(["run", "fig5", "--quick", "--workers", "2"], tmp_path, start_new_session=True)
    wait_for_trials(folder, len(first) + 1, p)
    os.killpg(p.pid, signal.SIGKILL)
    p.communicate(timeout=60)
    second = trial_files(folder)
    assert len(second) < n and all(second[k] == v for k, v in first.items())
    assert list(folder.glob("trials/*/*/*/*.part")) or len(second) > len(first)
    out = sweep_run(["run", "fig5", "--quick", "--workers", "2"], tmp_path)
    assert f"{len(second)} trials already done, {n - len(second)} to run" in out
    assert trial_files(folder) == trial_files(quick / tag)
    assert (folder / "results.json").read_bytes() == (quick / tag / "results.json").read_bytes()


def test_until_completed_fills_a_missing_trial_first():
    """Fig. 6 runs trials 0, 1, ... until 10 completed.  A trial that was
    interrupted while later ones finished leaves a hole in that prefix: it
    must run again, even when enough others have completed."""
    sweep = spec.load("fig6", quick=False)
    cond = sweep.conditions[0]
    g = runner.Group(sweep, cond, cond.robots[0], Path("unused.yaml"), "")
    done = {"outcome": "completed"}
    g.records = {t: done for t in range(1, 11)}  # trial 0 missing
    assert g.selected()[1] is False and g.next_trials() == [0]
    g.running = {0}
    assert g.next_trials() == []
    g.running = set()
    g.records = {0: {"outcome": "fell"}, **{t: done for t in range(1, 10)}}
    assert g.selected()[1] is False and g.next_trials() == [10]
    g.records = {0: done, 2: {"outcome": "fell"}}  # 1 missing, 2 fell
    assert g.next_trials() == [1] + list(range(3, 11))
    g.records = {t: done for t in range(10)}
    assert g.selected()[1] is True and g.next_trials() == []


def test_bad_sweep_file_is_refused_with_file_and_fix(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nanalysis: fig3\nconditions:\n"
                   "  - {label: a, experiment: tools/experiments/fig3-learning.yaml, robots: [robots/nope.yaml], trials: 1}\n")
    p = sweep_cmd(["run", str(bad)], tmp_path)
    out, _ = p.communicate(timeout=60)
    assert p.returncode == 1
    assert f"{bad}: conditions[0].robots: 'robots/nope.yaml' does not exist (fix:" in out
    assert not any(tmp_path.glob("bad/trials/**/trial.json"))


@pytest.mark.parametrize("args,message", [
    (["run", "fig3", "--quick", "--workers", "0"], "argument --workers: '0' is not a whole number >= 1 (fix: e.g. 2)"),
    (["bench", "--trials", "two"], "argument --trials: 'two' is not a whole number >= 1 (fix: e.g. 2)"),
])
def test_bad_counts_are_refused(tmp_path, args, message):
    p = sweep_cmd(args, tmp_path)
    out, _ = p.communicate(timeout=60)
    assert p.returncode == 2 and message in out, out
    assert not any(tmp_path.iterdir())


def test_bad_scheduler_address_is_refused_with_the_fix(tmp_path, monkeypatch):
    monkeypatch.setenv("SCHEDULER", "nonsense")
    p = sweep_cmd(["run", "fig3", "--quick"], tmp_path)
    out, _ = p.communicate(timeout=60)
    assert p.returncode == 1, out
    assert "sweep: SCHEDULER=nonsense: cannot reach a Dask scheduler there:" in out
    assert "(fix: set SCHEDULER=tcp://HOST:PORT of a running `dask scheduler`" in out and "Traceback" not in out
    assert not any(tmp_path.glob("**/trial.json")) and not any(tmp_path.glob("**/results.json"))


def test_contributing_legs_definition_matches_the_physics(tmp_path):
    """The Fig. 4 analysis counts xleg LeftRotate (+) with yleg RightRotate
    (-) as one walking direction and the mirror as the other: both walk,
    legs turning the same way do not."""
    host = ROOT / "build" / "bin" / "sim_host"
    speeds = {}
    for name, (x, y) in {"forward": (60, -60), "backward": (-60, 60), "same": (60, 60)}.items():
        gait = tmp_path / f"{name}.yaml"
        gait.write_text(f"name: {name}\nperiod: 7\nentries:\n  - {{modules: \"*\", position_deg: 0}}\n"
                        f"  - {{modules: \"xleg*\", velocity_dps: {x}}}\n  - {{modules: \"yleg*\", velocity_dps: {y}}}\n")
        out = subprocess.run([str(host), "--physics-only", "--robot", "robots/atron-millipede-L08.yaml",
                              "--gait", str(gait), "--duration", "42"], cwd=ROOT, capture_output=True,
                             text=True, check=True).stdout
        speeds[name] = float(out.split("com_velocity_mps ")[1].split()[0])
    assert speeds["forward"] > 0.04 and speeds["backward"] > 0.04 and speeds["same"] < 0.01, speeds


def test_existing_cluster_via_scheduler_gives_the_same_trials(quick, tmp_path, monkeypatch):
    from dask.distributed import LocalCluster
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address="127.0.0.1:0") as cluster:
        monkeypatch.setenv("SCHEDULER", cluster.scheduler_address)
        sweep_run(["run", "fig3", "--quick"], tmp_path)
        assert len(cluster.scheduler.task_prefixes["run_trial"].states) > 0  # it ran there
    assert trial_files(tmp_path / "fig3-quick") == trial_files(quick / "fig3-quick")


def test_convergence_and_divergence_definitions():
    import numpy as np
    c = np.array([0, 0.5, 0.8, 0.85, 0.9, 0.55, 0.45, 0.3, 0.6, 0.9, 0.4, 0.2])
    assert fig4.converged_at(c) == 3
    assert fig4.divergences(c) == 2          # 0.45 after 0.9, 0.4 after 0.9 again
    assert fig4.divergences(np.array([0.4, 0.3, 0.8, 0.2])) == 0  # never converged
    assert fig4.converged_at(np.array([0.84, 0.8])) is None
    f = fig4.fit([(10, 702.0), (20, 1222.0), (30, 1742.0)])
    assert f["per_module_s"] == 52.0 and f["offset_s"] == 182.0 and f["r2"] == 1.0
