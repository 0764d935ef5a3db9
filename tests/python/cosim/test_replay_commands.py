"""Replay checks the actuator commands it replays (sim_host/cosim/README.md,
Replay; lcm_types/commands_t.lcm): a run logs every module's commands at its
first step and at each step where one changed (COMMANDS), and a replay whose
command differs from the log's at a step is a divergence naming the time,
the module and the FMI variable, as a message divergence is.  The logs
here are real runs, altered as a forger would (checksums recomputed), so
each replay reaches the comparison.  Part of `make mutate`'s cosim suites."""
from __future__ import annotations

import re
import subprocess

import pytest

import bad_input_recipes as recipes
import lcm_log
from helpers import experiment, sim_host
gaitlearn = recipes.gaitlearn
STEP_US = 50_000  # the experiment's comm_step


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("cmds")
    exp = experiment(tmp, period=2.0, iterations=6)
    sim_host("--experiment", exp, "--seed", 4, "--out", tmp / "run", "--quiet")
    log = tmp / "run" / "run.lcmlog"
    names = lcm_log.table(log, "RUN_INFO")[0]
    return log, [names[f"module_names[{i}]"] for i in range(names["n_modules"])]


def replay(log, *args) -> subprocess.CompletedProcess:
    return sim_host("--replay", log, *args, check=False)


def divergence(r):
    """(time in us, module name, module, variable, detail) of the first divergence."""
    m = re.search(r"first divergence at t = ([0-9.]+) s, module (\S+) \((-?\d+)\), variable (\S+): (.*)",
                  r.stdout)
    assert r.returncode == 1 and m, r.stdout + r.stderr
    return round(float(m.group(1)) * 1e6), m.group(2), int(m.group(3)), m.group(4), m.group(5)


def altered(log, tmp_path, change):
    """The log with change(events) applied to its list of events, resealed."""
    evs = recipes.events(log)
    out = tmp_path / "altered.lcmlog"
    out.write_bytes(recipes.pack(change(list(evs))))
    return out


def commands(evs):
    return [(k, gaitlearn.commands_t.decode(d)) for k, (_, _, c, d) in enumerate(evs) if c == "COMMANDS"]


def test_the_log_holds_the_first_step_and_every_change(run):
    log, names = run
    cm = [m for _, m in commands(recipes.events(log))]
    assert cm[0].sim_utime == 0 and len(cm) > 5
    for a, b in zip(cm, cm[1:]):
        assert b.n_values == len(names), "one actuator per ATRON module"
        assert b.sim_utime > a.sim_utime and b.sim_utime % STEP_US == 0
        assert (list(a.mode), list(a.command)) != (list(b.mode), list(b.command)), "logged only on a change"
    assert "no divergence" in replay(log).stdout


def test_a_changed_command_is_a_divergence_at_its_time_and_module(run, tmp_path):
    log, names = run
    evs = recipes.events(log)
    k, m = commands(evs)[len(commands(evs)) // 2]
    was = m.command[2]
    m.command = list(m.command)
    m.command[2] = was + 0.5

    def change(evs):
        evs[k] = (*evs[k][:3], m.encode())
        return evs
    t, name, module, var, detail = divergence(replay(altered(log, tmp_path, change)))
    assert (t, name, module, var) == (m.sim_utime, names[2], 2, "command")
    replayed, logged = map(float, re.fullmatch(r"replay (\S+), log (\S+)", detail).groups())
    assert replayed == was and logged == was + 0.5


def test_a_changed_mode_is_named_by_its_variable(run, tmp_path):
    log, names = run
    evs = recipes.events(log)
    k, m = commands(evs)[3]
    m.mode = list(m.mode)
    m.mode[5] = 1 - m.mode[5]

    def change(evs):
        evs[k] = (*evs[k][:3], m.encode())
        return evs
    t, name, module, var, _ = divergence(replay(altered(log, tmp_path, change)))
    assert (t, name, module, var) == (m.sim_utime, names[5], 5, "mode")


def test_a_change_missing_from_the_log_is_found_at_its_step(run, tmp_path):
    """Without the event, the log says the previous commands still hold at
    that step: the first module whose command changed there diverges."""
    log, names = run
    evs = recipes.events(log)
    (_, before), (k, gone) = commands(evs)[3:5]
    first = next(i for i in range(gone.n_values)
                 if (before.mode[i], before.command[i]) != (gone.mode[i], gone.command[i]))
    t, _, module, var, _ = divergence(replay(altered(log, tmp_path, lambda e: e[:k] + e[k + 1:])))
    assert (t, module) == (gone.sim_utime, first)
    assert var == ("mode" if before.mode[first] != gone.mode[first] else "command")


def test_a_parameter_that_changes_only_commands_is_found_at_once(run):
    """The rotation speed is in no message and no learner state at t = 0;
    the first command of a rotating module shows it."""
    log, names = run
    t, _, module, var, detail = divergence(replay(log, "--set", "speed=2"))
    first = commands(recipes.events(log))[0][1]
    rotating = next(i for i in range(first.n_values) if first.mode[i] == 0 and first.command[i] != 0)
    assert (t, module, var) == (0, rotating, "command")
    assert detail == f"replay {2 if first.command[rotating] > 0 else -2}, log {first.command[rotating]:.17g}"


def test_the_joint_angles_fed_must_be_the_logged_ones(run, tmp_path):
    """The crawler's controllers read their angle (atron_basic); a module
    given angles 1 rad off from some step on commands otherwise, and a
    step without its JOINTS cannot be replayed."""
    log, names = run
    evs = recipes.events(log)
    joints = [k for k, e in enumerate(evs) if e[2] == "JOINTS"]
    from_step = joints[100]
    t_from = recipes.events(log)[from_step][1]

    def shifted(evs):
        for k in joints[100:]:
            j = gaitlearn.joints_t.decode(evs[k][3])
            j.angle = list(j.angle)
            j.angle[3] += 1.0
            evs[k] = (*evs[k][:3], j.encode())
        return evs
    t, name, module, var, _ = divergence(replay(altered(log, tmp_path, shifted)))
    assert t >= t_from and (name, module) == (names[3], 3) and var in ("command", "mode")

    k = joints[40]
    t_gone = gaitlearn.joints_t.decode(evs[k][3]).sim_utime
    t, _, module, var, detail = divergence(replay(altered(log, tmp_path, lambda e: e[:k] + e[k + 1:])))
    assert (t, module, var) == (t_gone, 0, "angle") and "has none for this step" in detail


def test_a_log_without_commands_replays_with_a_note(run, tmp_path):
    """A log written before COMMANDS existed (the same format otherwise)."""
    log, _ = run
    old = altered(log, tmp_path, lambda evs: [e for e in evs if e[2] != "COMMANDS"])
    r = replay(old)
    assert r.returncode == 0 and "no divergence" in r.stdout, r.stdout + r.stderr
    assert "replay: note: the log holds no actuator commands" in r.stdout
    assert "0 modules' commands" in r.stdout
