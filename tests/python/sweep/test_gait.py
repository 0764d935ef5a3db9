"""The gait a gait-table trial learned (tools/sweep/gait.py): read from a
real run's log (every entry's greedy set-point, checked against the
LEARNER messages themselves), its rerun checked against the record it must
reproduce, and the descriptions the report's rules use, on tables with
known answers.  Also: a condition's first_seed_trial gives its trials the
seeds of later trial numbers (more trials, none a repeat)."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from sweep import gait, runner, spec, trial
from sweep.experiments import fig5, fig6

from helpers import ROOT

ITER = 4


def tiny_sweep(tmp_path, robot: str, experiment: str, first: int = 0) -> Path:
    f = tmp_path / "tiny.yaml"
    extra = f", first_seed_trial: {first}" if first else ""
    f.write_text(f"name: tiny\nanalysis: fig5\nconditions:\n  - {{label: learning, experiment: {experiment}, "
                 f"robots: [{robot}], trials: 1{extra}}}\nquick: {{iterations: {ITER}}}\n")
    return f


def committed(tmp_path, robot, experiment):
    """Trial 0 of a tiny sweep, recorded as a sweep records it."""
    root = tmp_path / "results"
    sweep = spec.load(str(tiny_sweep(tmp_path, robot, experiment)), quick=True)
    g = runner.groups_of(sweep, root, True)[0]
    rec = trial.run_trial(g.task(root, 0, False))
    return sweep, root, g, rec


@pytest.mark.parametrize("robot,experiment,n_act,setpoints", [
    ("robots/atron-snake7.yaml", "tools/experiments/fig5-learning.yaml", 1, [-60, -30, 0, 30, 60]),
    ("robots/mtran-mini-walker.yaml", "tools/experiments/fig6-learning.yaml", 2, [-30, 0, 30])])
def test_the_gait_is_the_greedy_table_of_the_last_learner_messages(tmp_path, robot, experiment, n_act, setpoints):
    folder = tmp_path / "run"
    sweep = spec.load(str(tiny_sweep(tmp_path, robot, experiment)), quick=True)
    g = runner.groups_of(sweep, tmp_path / "results", True)[0]
    assert trial.run_trial({**g.task(tmp_path / "results", 0, True), "folder": str(folder)})["outcome"] == "completed"
    got = gait.read(folder / "run.lcmlog")
    names = spec.robot_modules(ROOT / robot)
    assert got["modules"] == names and got["rows"] == 5 and got["setpoints_deg"] == setpoints
    assert got["last_iteration"] == ITER - 1
    lcm_log = trial._lcm_log_module()
    last = {m.module: m for _, _, m in lcm_log.events(folder / "run.lcmlog", {"LEARNER"})}
    for i, name in enumerate(names):
        q = np.asarray(last[i].q).reshape(5, n_act, len(setpoints))
        want = [[setpoints[int(np.argmax(q[r, k]))] for k in range(n_act)] for r in range(5)]
        assert got["table_deg"][i] == want, name
    assert set(got["along_m"]) == set(names) and got["travel_m"] >= 0


def test_a_rerun_must_reproduce_its_record(tmp_path):
    sweep, root, g, rec = committed(tmp_path, "robots/atron-snake7.yaml", "tools/experiments/fig5-learning.yaml")
    out = gait.rerun(str(sweep.path), root, tmp_path / "logs", quick=True)
    kept = json.loads((root / "tiny-quick" / "gaits" / "atron-snake7.json").read_text())
    assert kept["seed"] == rec["seed"] and kept["reproduces"] == "tiny-quick/trials/learning/atron-snake7/00/trial.json"
    assert out[-1] == root / "tiny-quick" / "tiny-quick-gaits.png" and out[-1].stat().st_size > 1000
    # the rerun is kept and read again, not run again
    mtime = (tmp_path / "logs" / "tiny-quick" / "atron-snake7" / "run.lcmlog").stat().st_mtime
    gait.rerun(str(sweep.path), root, tmp_path / "logs", quick=True)
    assert (tmp_path / "logs" / "tiny-quick" / "atron-snake7" / "run.lcmlog").stat().st_mtime == mtime
    # a record the rerun does not reproduce keeps no gait
    path = g.folder(root, 0) / "trial.json"
    doc = json.loads(path.read_text())
    doc["velocity_mps"][-1] += 1e-9
    path.write_text(json.dumps(doc, indent=1, sort_keys=True) + "\n")
    (root / "tiny-quick" / "gaits" / "atron-snake7.json").unlink()
    with pytest.raises(gait.GaitError, match="does not reproduce"):
        gait.rerun(str(sweep.path), root, tmp_path / "logs", quick=True)
    assert not (root / "tiny-quick" / "gaits" / "atron-snake7.json").exists()


def table(rows: list[list[int]], names: list[str]) -> dict:
    """A gait of one-joint modules: rows[m] is module m's set-point per row."""
    return {"modules": names, "rows": len(rows[0]), "setpoints_deg": [-60, -30, 0, 30, 60],
            "table_deg": [[[v] for v in r] for r in rows]}


def test_a_travelling_wave_and_who_moves():
    base = [60, 30, 0, -30, -60]
    names = [f"s{i}" for i in range(7)]
    wave = table([list(np.roll(base, i)) for i in range(7)], names)
    assert gait.wave(wave, names) == (1, 6)
    assert gait.lag(wave, "s0", "s2") == (2, 1.0) and gait.in_step(wave, "s0", "s0") == 1.0
    assert fig5.judge_gait("atron-snake7", wave)[1].startswith("travelling wave: yes")
    still = table([base] + [[0] * 5] * 6, names)
    assert gait.moving(still) == ["s0"] and gait.wave(still, names) == (None, 0)
    assert gait.moves(still)["s0"] == [1, 2, 3, 4, 5] and gait.moves(still)["s1"] == []
    assert "no travelling wave" in fig5.judge_gait("atron-snake7", still)[1]


def test_trot_and_the_walkers_rules():
    legs = ["xleg0", "yleg0", "xleg1", "yleg1"]
    a = [60, 60, -60, -60, 0]
    b = [-x for x in a]
    # diagonal legs (opposite sides) mirrored: they move the same way; the legs of one side alternate
    trot = table([a, a, b, b], legs)
    assert gait.in_step(trot, "xleg0", "yleg1") == -1.0 and gait.in_step(trot, "xleg0", "xleg1") == -1.0
    assert "trot: yes" in fig5.judge_gait("atron-millipede2", trot)[1]
    pace = table([a, a, a, a], legs)   # each side's legs together, the sides alternating
    assert "trot: no" in fig5.judge_gait("atron-millipede2", pace)[1]
    mini = table([a, [0] * 5, b, [0] * 5], ["x1", "y1", "z1", "o1"])
    assert "two move, two hold: yes" in fig6.judge_gait("mtran-mini-walker", mini)[1]


def test_first_seed_trial_gives_later_seeds(tmp_path):
    exp = "tools/experiments/fig5-learning.yaml"
    plain = spec.load(str(tiny_sweep(tmp_path, "robots/atron-snake7.yaml", exp)), quick=True)
    later = spec.load(str(tiny_sweep(tmp_path, "robots/atron-snake7.yaml", exp, first=40)), quick=True)
    root = tmp_path / "results"
    seed = runner.groups_of(later, root, True)[0].task(root, 0, False)["seed"]
    assert seed == spec.seed_of("fig5-learning", "robots/atron-snake7.yaml", 40)
    assert seed != runner.groups_of(plain, root, True)[0].task(root, 0, False)["seed"]
    bad = tmp_path / "bad.yaml"
    bad.write_text(tiny_sweep(tmp_path, "robots/atron-snake7.yaml", exp).read_text().replace(
        "trials: 1}", "trials: 1, first_seed_trial: -1}"))
    with pytest.raises(spec.SpecError, match=r"first_seed_trial: -1 is not an integer >= 0"):
        spec.load(str(bad), quick=False)
