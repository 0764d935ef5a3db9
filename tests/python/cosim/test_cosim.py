"""Integration tests of the co-simulation host: real FMUs, real ODE, real
LCM logs, through the sim_host command line."""
from __future__ import annotations

import json

import pytest

import lcm_log
from helpers import ROOT, experiment, fmu_path, sim_host

@pytest.fixture(scope="module")
def crawler_run(tmp_path_factory):
    """One 120-iteration learning trial of the crawler (about 3 s)."""
    tmp = tmp_path_factory.mktemp("crawler")
    exp = experiment(tmp, iterations=120)
    sim_host("--experiment", exp, "--seed", 7, "--out", tmp / "run", "--quiet")
    return tmp, exp


def test_crawler_learns(crawler_run):
    tmp, _ = crawler_run
    v = lcm_log.velocity(tmp / "run" / "run.lcmlog")
    assert len(v) == 120
    first, last = sum(v[:20]) / 20, sum(v[-20:]) / 20
    print(f"crawler velocity: first 20 iterations {100 * first:.2f} cm/s, last 20 {100 * last:.2f} cm/s")
    assert last > 1.5 * first, (first, last)


def test_identical_runs_give_identical_logs(tmp_path):
    # Determinism is plumbing, not physics: 20 iterations (learning from
    # the 4th on) exercise every message kind a longer run logs.
    exp = experiment(tmp_path, iterations=20)
    for out in ("one", "two"):
        sim_host("--experiment", exp, "--seed", 7, "--out", tmp_path / out, "--quiet")
    for name in ("run.lcmlog", "summary.json"):
        assert (tmp_path / "one" / name).read_bytes() == (tmp_path / "two" / name).read_bytes(), name


def test_replay_matches_and_reports_a_changed_alpha(crawler_run):
    tmp, _ = crawler_run
    log = tmp / "run" / "run.lcmlog"
    ok = sim_host("--replay", log)
    assert "no divergence" in ok.stdout
    changed = sim_host("--replay", log, "--set", "alpha=0.2", check=False)
    assert changed.returncode == 1
    # Initialisation takes the first 3 iterations; the first EMA update is at 4 T = 28 s.
    assert "first divergence at t = 28.000 s" in changed.stdout and "variable q[" in changed.stdout


def test_messages_reach_exactly_the_connected_neighbour_and_nobody_after_a_disconnect(tmp_path):
    # x1.7 - x2.4 is the crawler's first link; x2.4 is the male side.
    exp = experiment(tmp_path, iterations=6, events="[{iteration: 3, disconnect: x2.4}]")
    sim_host("--experiment", exp, "--out", tmp_path / "run", "--quiet")
    log = tmp_path / "run" / "run.lcmlog"
    sent = lcm_log.table(log, "NEIGHBOUR")
    events = lcm_log.table(log, "EVENT")
    t_disc = next(e["sim_utime"] for e in events if e["kind_name"] == "DISCONNECT")
    from_x1 = [m for m in sent if (m["sender_module"], m["sender_connector"]) == (0, 7)]
    before = [m for m in from_x1 if m["sim_utime"] < t_disc]
    after = [m for m in from_x1 if m["sim_utime"] > t_disc + 2_000_000]  # the latch opens in 2 s
    assert before and after
    assert all((m["receiver_module"], m["receiver_connector"], m["delivered"]) == (1, 4, 1) for m in before)
    assert all((m["receiver_module"], m["delivered"]) == (-1, 0) for m in after)
    inputs = lcm_log.table(log, "INPUT")
    got = [i for i in inputs if i["module"] == 1 and i["msg_in[4]"] != 0]
    assert got and all(i["sim_utime"] <= t_disc + 2_100_000 for i in got), "x2.4 hears x1 only while linked"


def test_total_reward_loss_means_no_learning(tmp_path):
    exp = experiment(tmp_path, iterations=10, links="{reward_loss: 1.0}")
    sim_host("--experiment", exp, "--out", tmp_path / "run", "--quiet")
    states = lcm_log.table(tmp_path / "run" / "run.lcmlog", "LEARNER")
    assert states
    assert all(v == 0 for s in states for k, v in s.items() if k.startswith("q["))
    assert max(s["iteration"] for s in states) >= 9, "iterations go on by timeout and SYNC"


def test_a_failing_fmu_instance_does_not_stop_the_run(tmp_path):
    fmu = ROOT / "build" / "test-fmus" / "fault_injector.fmu"
    exp = experiment(tmp_path, fmu=fmu, iterations=5, controller="{fail_module: 3, fail_at: 10}")
    r = sim_host("--experiment", exp, "--out", tmp_path / "run")
    assert "1 failed modules" in r.stdout
    events = lcm_log.table(tmp_path / "run" / "run.lcmlog", "EVENT")
    failures = [e for e in events if e["kind_name"] == "FMU_FAILURE"]
    assert len(failures) == 1 and failures[0]["module"] == 3
    assert "injected failure of module 3" in failures[0]["detail"]
    assert lcm_log.velocity(tmp_path / "run" / "run.lcmlog").__len__() == 5


@pytest.mark.parametrize("args,message", [
    (["--experiment", "/nonexistent.yaml"], "/nonexistent.yaml"),
    (["--experiment", "EXP", "--seed", "-3"], "--seed -3: expected an integer"),
    (["--experiment", "EXP", "--iterations", "0"], "--iterations 0: expected an integer"),
    (["--experiment", "EXP", "--fmu", "/nonexistent.fmu"], "/nonexistent.fmu: cannot open the FMU archive"),
    (["--experiment", "EXP", "--bogus", "1"], "sim_host: unknown option --bogus (fix: "),
])
def test_bad_command_lines_are_refused_clearly(tmp_path, args, message):
    exp = experiment(tmp_path)
    args = [str(exp) if a == "EXP" else a for a in args]
    r = sim_host(*args, "--out", tmp_path / "run", check=False)
    assert r.returncode in (1, 2)
    assert message in r.stderr
    assert not (tmp_path / "run" / "summary.json").exists()


def test_a_robot_that_falls_ends_its_trial_as_fell(tmp_path):
    """stop_on_fall in a real run: a tower of two M-TRAN modules learning
    with the Fig. 6 settings (seed 3) topples in iteration 5 and the trial
    ends there (exit 3, outcome fell, log and summary kept); the walker,
    standing on its four feet (USSR's pose convention), is still standing
    after 45 iterations. (Before that convention the walker lay on its side
    and, undamped, fell in iteration 39; with it, undamped seeds 1-4 stand
    for 60 iterations.)"""
    tower = tmp_path / "tower-robot.yaml"
    tower.write_text("name: tower\nmodules:\n"
                     "  - {name: a, type: mtran, pos: [0, 0, 0], rot: [[z, 90]]}\n"
                     "  - {name: b, type: mtran, pos: [0, 2, 0], rot: [[z, 90]]}\n"
                     "connections:\n  - [b.0, a.3]\n")
    fig6 = dict(fmu=fmu_path("mtran_gait_table"), period=1.5, comm_step=0.01, iterations=45,
                poses_every=0, stop_on_fall="true", controller="{alpha: 0.0333, epsilon: 0.04}",
                profile="ussr-mtran")
    runs = {}
    for name, robot in (("tower", tower), ("walker", ROOT / "robots" / "mtran-walker.yaml")):
        exp = experiment(tmp_path, name, robot=robot, **fig6)
        r = sim_host("--experiment", exp, "--seed", 3, "--out", tmp_path / name, "--quiet", check=False)
        runs[name] = (r.returncode, json.loads((tmp_path / name / "summary.json").read_text()), r.stderr)
    code, summary, stderr = runs["tower"]
    assert code == 3 and summary["outcome"] == "fell" and summary["iterations"] == 5, (code, stderr)
    assert "ended early after 5 iterations: fell (the robot fell over)" in stderr
    assert (tmp_path / "tower" / "run.lcmlog").stat().st_size > 0
    code, summary, stderr = runs["walker"]
    assert code == 0 and summary["outcome"] == "completed" and summary["iterations"] == 45, (code, stderr)


def test_options_take_their_value_after_an_equals_sign_too(tmp_path):
    exp = experiment(tmp_path, iterations=2)
    sim_host("--experiment", exp, "--seed", 5, "--out", tmp_path / "spaced", "--quiet")
    sim_host(f"--experiment={exp}", "--seed=5", f"--out={tmp_path / 'equals'}", "--quiet")
    for name in ("run.lcmlog", "summary.json"):
        assert (tmp_path / "spaced" / name).read_bytes() == (tmp_path / "equals" / name).read_bytes(), name
    assert '"seed": 5' in (tmp_path / "equals" / "summary.json").read_text()


@pytest.mark.parametrize("mode", [[], ["--experiment", "EXP"], ["--replay", "x.lcmlog"], ["--check-fmu"],
                                  ["--check"], ["--physics-only"], ["--dump-geometry", "R"],
                                  ["--bench-step", "R", "--steps", "3"], ["--dump-geometry"], ["--experiment"],
                                  ["--physics-only", "--robot"]], ids=lambda m: " ".join(m) or "none")
def test_help_goes_to_stdout_in_every_mode(tmp_path, mode):
    """Asked for, the usage is no error: stdout, exit 0, and nothing is run;
    also where a value was due (--help is not taken for a file)."""
    args = [str(experiment(tmp_path)) if a == "EXP" else str(ROOT / "robots" / "atron-crawler.yaml")
            if a == "R" else a for a in mode]
    r = sim_host(*args, "--help")
    assert r.stdout.startswith("usage: sim_host --experiment E.yaml ") and "--physics-only" in r.stdout
    assert r.stderr == ""


def test_version_goes_to_stdout():
    r = sim_host("--version")
    assert r.stderr == "" and r.stdout.startswith("sim_host ") and len(r.stdout.split()) == 2, r.stdout


@pytest.mark.parametrize("line,message", [
    ("period: -1", "period = -1 is out of range"),
    ("comm_step: 0.033", "comm_step 0.033 s is not a whole number of physics steps"),
    ("frobnicate: 1", "frobnicate"),
    ("controller: {nonsense: 1}", "controller parameter nonsense is not a parameter"),
    ("controller: {alpha: 0}", "alpha = 0 is out of range"),
    ("links: {loss: 2}", "loss = 2 is out of range"),
])
def test_bad_experiment_files_are_refused_clearly(tmp_path, line, message):
    path = experiment(tmp_path)
    key = line.split(":")[0]
    text = "".join(l + "\n" for l in path.read_text().splitlines() if not l.startswith(key + ":"))
    path.write_text(text + line + "\n")
    r = sim_host("--experiment", path, "--out", tmp_path / "run", check=False)
    assert r.returncode == 1, r.stdout + r.stderr
    assert message in r.stderr and str(path) in r.stderr, r.stderr
    assert not (tmp_path / "run" / "summary.json").exists()


def test_reconfiguration_keeps_the_learners(tmp_path):
    exp = experiment(tmp_path, iterations=8, events=(
        f"[{{iteration: 5, reconfigure: {ROOT / 'robots' / 'atron-quadruped.yaml'}}}, "
        "{iteration: 6, fault: x3, angle_deg: 90}, {iteration: 7, reactivate: x3}]"))
    sim_host("--experiment", exp, "--out", tmp_path / "run", "--quiet")
    log = tmp_path / "run" / "run.lcmlog"
    kinds = [e["kind_name"] for e in lcm_log.table(log, "EVENT")]
    assert kinds == ["START", "RECONFIGURATION", "FAULT", "REACTIVATION", "END"]
    t_reconf = 5 * 7_000_000
    states = [s for s in lcm_log.table(log, "LEARNER") if s["module"] == 0]
    before = [s for s in states if s["sim_utime"] <= t_reconf][-1]
    after = [s for s in states if s["sim_utime"] > t_reconf][0]
    # Not reset: the estimates go on from where they were (one EMA step).
    for a in (0, 1, 2):
        q0, q1 = before[f"q[{a}]"], after[f"q[{a}]"]
        assert q1 == q0 or abs(q1 - q0) <= 0.1 * max(abs(q0), abs(q1)) + 0.01
    assert any(after[f"q[{a}]"] != 0 for a in (0, 1, 2))
    assert "no divergence" in sim_host("--replay", log).stdout


def test_reconfiguration_to_another_robot_is_refused(tmp_path):
    exp = experiment(tmp_path, events=f"[{{iteration: 2, reconfigure: {ROOT / 'robots' / 'atron-snake7.yaml'}}}]")
    r = sim_host("--experiment", exp, "--out", tmp_path / "run", check=False)
    assert r.returncode == 1
    assert "is not a reconfiguration of" in r.stderr and f"{exp}:" in r.stderr


def test_a_second_run_into_the_same_folder_keeps_the_first(tmp_path):
    exp = experiment(tmp_path, iterations=2)
    sim_host("--experiment", exp, "--out", tmp_path / "run", "--quiet")
    first = {n: (tmp_path / "run" / n).read_bytes() for n in ("run.lcmlog", "summary.json")}
    again = sim_host("--experiment", exp, "--seed", 2, "--out", tmp_path / "run", "--quiet", check=False)
    assert again.returncode == 1
    assert (f"{tmp_path / 'run'}: holds summary.json of an earlier run (fix: choose another --out, "
            "or pass --overwrite to replace it)") in again.stderr
    assert {n: (tmp_path / "run" / n).read_bytes() for n in first} == first
    sim_host("--experiment", exp, "--seed", 2, "--out", tmp_path / "run", "--overwrite", "--quiet")
    assert (tmp_path / "run" / "summary.json").read_bytes() != first["summary.json"]
