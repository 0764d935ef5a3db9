"""The spec hash of a sweep trial (tools/sweep/spec.py): a finished trial
counts only while what `sim_host --resolve` prints for its derived
experiment (every default filled in, its physics profile resolved through
its `from` chain), its robot file and its seed are unchanged; a change
elsewhere leaves it; every trial committed in results/ counts today."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest
import yaml

from sweep import runner, spec

from helpers import ROOT

ROBOT = "robots/atron-crawler.yaml"
BASE = (ROOT / "tools/experiments/crawler-learning.yaml").read_text()


def hash_of(tmp_path, text: str, robot: str = ROBOT, seed: int = 1) -> str:
    """The hash of a trial of the experiment `text` (paths as from
    tools/experiments/), as a sweep derives it into its results folder."""
    exp = tmp_path / "exp.yaml"
    exp.write_text(text.replace("../../", f"{ROOT}/"))
    return spec.spec_hash(spec.resolved(exp, robot), robot, seed)


def test_the_hash_is_of_what_sim_host_resolves(tmp_path):
    exp = tmp_path / "exp.yaml"
    exp.write_text(BASE.replace("../../", f"{ROOT}/"))
    got = spec.resolved(exp, ROBOT)
    out = subprocess.run([str(spec.SIM_HOST), "--resolve", str(exp), "--robot", ROBOT], cwd=ROOT,
                         capture_output=True, text=True, check=True).stdout
    doc = json.loads(out)
    doc["experiment"]["fmu"] = "build/fmus/atron_basic.fmu"  # made relative to the checkout
    assert json.loads(got["text"]) == doc
    assert got["experiment"]["robot"] == ROBOT and got["physics"]["name"] == "ussr-asran"


def test_a_field_the_profile_inherits_is_covered(tmp_path, monkeypatch):
    # ussr-asran takes its quickstep iterations from the base atron-ussr,
    # two `from`s up: sim_host prints it, and the hash covers what it prints.
    profiles = yaml.safe_load((ROOT / "sim_host/physics/profiles.yaml").read_text())
    assert "iterations" not in profiles["profiles"]["ussr-asran"]
    before = hash_of(tmp_path, BASE)
    real = spec.resolved

    def edited(exp, robot):
        doc = json.loads(real(exp, robot)["text"])
        assert doc["physics"]["iterations"] == profiles["bases"]["atron-ussr"]["iterations"]
        doc["physics"]["iterations"] += 1  # as a changed profiles.yaml would print it
        return {**doc, "text": json.dumps(doc, sort_keys=True)}
    monkeypatch.setattr(spec, "resolved", edited)
    assert hash_of(tmp_path, BASE) != before


def test_the_experiment_and_its_defaults_change_it(tmp_path):
    before = hash_of(tmp_path, BASE)
    assert hash_of(tmp_path, BASE.replace("alpha: 0.1", "alpha: 0.2")) != before
    assert hash_of(tmp_path, BASE.replace("reward_distance: horizontal", "reward_distance: 3d")) != before
    # a default written out is the default: sim_host fills it in either way
    assert "stop_on_fall" not in BASE
    assert hash_of(tmp_path, BASE.replace("reward_distance: horizontal\n", "")) == before
    assert hash_of(tmp_path, BASE + "stop_on_fall: false\n") == before
    assert hash_of(tmp_path, BASE + "stop_on_fall: true\n") != before
    assert hash_of(tmp_path, BASE.replace("profile: ussr-asran", "profile: ussr-asran-hash")) != before


def test_comments_key_order_other_robots_and_seeds(tmp_path):
    before = hash_of(tmp_path, BASE)
    moved = "".join(x for x in BASE.splitlines(True) if not x.startswith("period:")) + "period: 7.0\n"
    assert moved != BASE and hash_of(tmp_path, "# a note\n" + moved) == before
    assert hash_of(tmp_path, BASE, seed=2) != before
    assert hash_of(tmp_path, BASE, robot="robots/atron-quadruped.yaml") != before


def test_the_bytes_of_the_robot_and_of_the_files_events_load_count(tmp_path):
    exp = tmp_path / "exp.yaml"
    exp.write_text(BASE.replace("../../", f"{ROOT}/"))
    r = spec.resolved(exp, ROBOT)
    same, edited = tmp_path / "same.yaml", tmp_path / "edited.yaml"
    same.write_text((ROOT / ROBOT).read_text())
    edited.write_text((ROOT / ROBOT).read_text() + "# edited\n")
    assert spec.spec_hash(r, str(same), 1) == spec.spec_hash(r, ROBOT, 1)
    assert spec.spec_hash(r, str(edited), 1) != spec.spec_hash(r, ROBOT, 1)
    # fig3-rebuild's reconfiguration loads robots/atron-quadruped.yaml
    sweep = spec.load("fig3-rebuild", quick=True)
    cond = sweep.conditions[0]
    got = spec.resolved(spec.experiment_file(sweep, cond, tmp_path / "results"), cond.robots[0])
    assert [ev["robot"] for ev in got["experiment"]["events"] if "robot" in ev] == ["robots/atron-quadruped.yaml"]
    events = [{**ev, "robot": str(edited)} if "robot" in ev else ev for ev in got["experiment"]["events"]]
    moved = {**got, "experiment": {**got["experiment"], "events": events}}
    assert spec.spec_hash(moved, cond.robots[0], 1) != spec.spec_hash(got, cond.robots[0], 1)


def test_an_unknown_profile_names_the_experiment_and_the_fix(tmp_path):
    exp = tmp_path / "mine.yaml"
    exp.write_text((ROOT / "tools/experiments/fig3-learning.yaml").read_text()
                   .replace("profile: ussr-asran", "profile: ussr-nonesuch"))
    sweep = tmp_path / "mine-sweep.yaml"
    sweep.write_text(f"name: mine\nanalysis: fig3\nconditions:\n"
                     f"  - {{label: learning, experiment: {exp}, robots: [{ROBOT}], trials: 1}}\n")
    with pytest.raises(spec.SpecError) as err:
        runner.groups_of(spec.load(str(sweep), quick=False), tmp_path / "results", True)
    text = str(err.value)
    assert "mine/experiments/learning.yaml" in text and 'unknown physics profile "ussr-nonesuch"' in text
    assert "fix:" in text and "ussr-asran" in text


def test_no_sim_host_is_refused_with_the_fix(tmp_path, monkeypatch):
    monkeypatch.setattr(spec, "SIM_HOST", tmp_path / "no-sim_host")
    with pytest.raises(spec.SpecError, match=r"sim_host is not built.*fix: run `make -j2`"):
        hash_of(tmp_path, BASE.replace("alpha: 0.1", "alpha: 0.11"))


@pytest.mark.parametrize("name", ["fig3", "fig3-rebuild", "fig4", "fig5", "fig6", "cpg", "links"])
def test_every_committed_trial_counts_under_todays_spec(name):
    # A change to a profile, robot or experiment that the trials in
    # results/ ran with must rerun them (README, "The paper's experiments": Resumable).
    root = ROOT / "results"
    held = json.loads((root / name / "results.json").read_text())["trials_done"]
    counted = sum(len(g.records) for g in runner.groups_of(spec.load(name, quick=False), root, True))
    assert counted == held, f"{name}: {counted} of the {held} trials in results/ match today's spec"


def test_a_dry_run_counts_the_committed_trials_and_runs_nothing():
    p = subprocess.run([sys.executable, "-m", "sweep", "run", "fig5", "--dry-run"], cwd=ROOT, capture_output=True,
                       text=True, timeout=300)
    held = json.loads((ROOT / "results/fig5/results.json").read_text())["trials_done"]
    assert p.returncode == 0 and p.stdout == f"fig5: {held} trials done, nothing to run (dry run: nothing ran)\n", \
        p.stdout + p.stderr


def test_the_hash_does_not_depend_on_where_the_results_are(tmp_path):
    # outside the checkout the derived experiment reaches the robot and FMU
    # through the results folder's link .checkout: the same spec
    sweep = spec.load("fig3-rebuild", quick=False)
    inside = [g.task(ROOT / "results", 0, True)["spec_hash"] for g in runner.groups_of(sweep, ROOT / "results", True)]
    outside = [g.task(tmp_path, 0, True)["spec_hash"] for g in runner.groups_of(sweep, tmp_path, True)]
    assert inside == outside and len(set(inside)) == 2
    assert "../.checkout/robots/" in (tmp_path / "fig3-rebuild/experiments/learning.yaml").read_text()
