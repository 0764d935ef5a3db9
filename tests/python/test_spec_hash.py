"""The spec hash of a sweep trial (tools/sweep/spec.py): a finished trial
counts only while its experiment, the settings of its physics profile
(sim_host/physics/profiles.yaml, `from` resolved), its robot file and its
seed are unchanged; every trial committed in results/ counts today."""
from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
from sweep import runner, spec  # noqa: E402

EXP = "name: e\nprofile: ussr-asran\nperiod: 7.0\n"
ROBOT = "robots/atron-crawler.yaml"


def profiles_with(tmp_path, monkeypatch, old: str, new: str) -> None:
    text = spec.PROFILES.read_text()
    assert old in text
    path = tmp_path / "profiles.yaml"
    path.write_text(text.replace(old, new, 1))
    monkeypatch.setattr(spec, "PROFILES", path)


def test_a_field_the_profile_inherits_changes_the_hash(tmp_path, monkeypatch):
    before = spec.spec_hash(EXP, "ussr-asran", ROBOT, 1)
    # ussr-asran takes its iterations from the base atron-ussr, two `from`s up
    profiles_with(tmp_path, monkeypatch, "    iterations: 15\n", "    iterations: 10\n")
    assert spec.spec_hash(EXP, "ussr-asran", ROBOT, 1) != before


def test_a_per_module_map_changes_the_hash(tmp_path, monkeypatch):
    before = spec.spec_hash(EXP, "ussr-asran", ROBOT, 1)
    profiles_with(tmp_path, monkeypatch, "guard_torque: {atron: 15, atron-limited: 15, mtran: 8}\n    bang_bang",
                  "guard_torque: {atron: 15, atron-limited: 15, mtran: 9}\n    bang_bang")
    assert spec.spec_hash(EXP, "ussr-asran", ROBOT, 1) != before


def test_other_profiles_and_comments_leave_it(tmp_path, monkeypatch):
    before = spec.spec_hash(EXP, "ussr-asran", ROBOT, 1)
    profiles_with(tmp_path, monkeypatch, "  realistic-mtran:\n    from: realistic\n",
                  "  # a note\n  realistic-mtran:\n    from: realistic\n    iterations: 40\n")
    assert spec.spec_hash(EXP, "ussr-asran", ROBOT, 1) == before
    assert spec.spec_hash(EXP, "ussr-asran", ROBOT, 2) != before


def test_an_experiment_without_a_profile_hashes_the_defaults(tmp_path, monkeypatch):
    bare = "name: e\nperiod: 7.0\n"
    before = spec.spec_hash(bare, None, ROBOT, 1)
    profiles_with(tmp_path, monkeypatch, "mtran: ussr-mtran-asran}", "mtran: ussr-mtran}")
    assert spec.spec_hash(bare, None, ROBOT, 1) != before


def test_an_unknown_profile_names_the_experiment_and_the_fix(tmp_path):
    exp = tmp_path / "mine.yaml"
    exp.write_text((ROOT / "tools/experiments/fig3-learning.yaml").read_text()
                   .replace("profile: ussr-asran", "profile: ussr-nonesuch"))
    sweep = tmp_path / "mine-sweep.yaml"
    sweep.write_text(f"name: mine\nanalysis: fig3\nconditions:\n"
                     f"  - {{label: learning, experiment: {exp}, robots: [{ROBOT}], trials: 1}}\n")
    with pytest.raises(spec.SpecError) as err:
        spec.load(str(sweep), quick=False)
    assert str(err.value).startswith(f"{exp}: profile: no profile 'ussr-nonesuch' in ")
    assert "profiles.yaml (fix: name one of " in str(err.value) and "ussr-asran, " in str(err.value) and "no-quirks" not in str(err.value)


@pytest.mark.parametrize("name", ["fig3", "fig3-rebuild", "fig4", "fig5", "fig6", "cpg", "links"])
def test_every_committed_trial_counts_under_todays_spec(name):
    # A change to a profile, robot or experiment that the trials in
    # results/ ran with must rerun them (README, "The paper's experiments": Resumable).
    root = ROOT / "results"
    held = json.loads((root / name / "results.json").read_text())["trials_done"]
    counted = sum(len(g.records) for g in runner.groups_of(spec.load(name, quick=False), root, True))
    assert counted == held, f"{name}: {counted} of the {held} trials in results/ match today's spec"
