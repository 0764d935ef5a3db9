"""Hostile sweep files (issue 31, items 1, 2, 6): each is refused before
anything runs, by `python -m sweep run FILE`, with one message that names
the file, the place and the fix, exit 1, no traceback, and nothing written
outside the results folder (or inside it, but its own folder)."""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from helpers import ROOT

CRAWLER = "robots/atron-crawler.yaml"
LEARNING = "tools/experiments/fig3-learning.yaml"


def cond(**kw) -> str:
    c = {"label": "learning", "experiment": LEARNING, "robots": f"[{CRAWLER}]", "trials": 1, **kw}
    return "{" + ", ".join(f"{k}: {v}" for k, v in c.items() if v is not None) + "}"


def sweep_text(conditions: list[str] | None = None, name: str = "hostile", quick: str = "") -> str:
    conditions = [cond()] if conditions is None else conditions
    listed = "".join(f"\n  - {c}" for c in conditions) if conditions else " []"
    return f"name: {name}\nanalysis: fig3\nconditions:{listed}\n{quick}\n"


# (case, file text or bytes, what the message must hold)
CASES = [
    ("name with ..", sweep_text(name="../../../tmp/pwned-sweep"), "name: '../../../tmp/pwned-sweep' is not a plain name"),
    ("name with /", sweep_text(name="a/b"), "name: 'a/b' is not a plain name"),
    ("name is ..", sweep_text(name='".."'), "name: '..' is not a plain name"),
    ("name with a control char", sweep_text(name='"a\\x07b"'), "is not a plain name"),
    ("label of ../ parts", sweep_text([cond(label="../../../../tmp/x")]), "conditions[0].label: '../../../../tmp/x' is not a plain name"),
    ("label with a newline", sweep_text([cond(label='"a\\nb"')]), "conditions[0].label"),
    ("a billion quick trials", sweep_text(quick="quick: {trials: 1000000000}"), "conditions[0].trials: 1000000000 is more than 1,000"),
    ("100 000 trials", sweep_text([cond(trials=100000)]), "conditions[0].trials: 100000 is more than 1,000"),
    ("50 000 conditions", sweep_text(["{label: c}"] * 50000), "conditions: 50,000 conditions, more than 200"),
    ("too many trials in all", sweep_text([cond(label=f"c{i}", trials=1000) for i in range(21)]), "21,000 trials in all"),
    ("1e12 quick iterations", sweep_text(quick="quick: {iterations: 1000000000000}"), "quick.iterations: 1000000000000 is more than 10,000,000"),
    ("quick iterations above the experiment's", sweep_text(quick="quick: {iterations: 5000}"), "5,000 is more than the 1000 iterations"),
    ("quick iterations as 1e12", sweep_text(quick="quick: {iterations: 1e12}"), "quick.iterations: '1e12' is not an integer"),
    ("max_trials below until_completed", sweep_text([cond(trials=None, until_completed=5, max_trials=2)]), "max_trials: 2 is fewer than until_completed 5"),
    ("random bytes", bytes(range(256)) * 4, "not a text file (byte 128 is not UTF-8)"),
    ("empty conditions", sweep_text([]), "conditions: not a list of conditions, or an empty one"),
    ("conditions a mapping", "name: x\nanalysis: fig3\nconditions: {a: 1}\n", "conditions: not a list"),
    ("empty robots", sweep_text([cond(robots="[]")]), "conditions[0].robots: not a list of robot files, or an empty one"),
    ("empty quick robots", sweep_text(quick="quick: {robots: []}"), "quick.robots: not a list"),
    ("robots a text", sweep_text([cond(robots=CRAWLER)]), "conditions[0].robots: not a list"),
    ("experiment /etc/passwd", sweep_text([cond(experiment="/etc/passwd")]), "/etc/passwd: not an experiment file"),
    ("experiment a robot", sweep_text([cond(experiment=CRAWLER)]), f"{CRAWLER}: not an experiment file a sweep can run"),
    ("robot /etc/passwd", sweep_text([cond(robots="[/etc/passwd]")]), "/etc/passwd: not a robot file"),
    ("robot an experiment", sweep_text([cond(robots=f"[{LEARNING}]")]), f"{LEARNING}: not a robot file"),
    ("experiment a number", sweep_text([cond(experiment="3")]), "conditions[0].experiment: 3 does not exist"),
    ("quick a list", sweep_text(quick="quick: [1]"), "quick: not a mapping"),
    ("top level a list", "- 1\n", "top level: not a mapping"),
]


@pytest.mark.parametrize("case,text,want", CASES, ids=[c[0] for c in CASES])
def test_a_hostile_sweep_file_is_refused(tmp_path, case, text, want):
    f = tmp_path / "hostile.yaml"
    f.write_bytes(text if isinstance(text, bytes) else text.encode())
    results = tmp_path / "results"
    before = set(Path("/tmp").iterdir())
    p = subprocess.run([sys.executable, "-m", "sweep", "run", str(f), "--quick"], cwd=ROOT,
                       env={**os.environ, "RESULTS": str(results)}, capture_output=True, text=True, timeout=120)
    assert p.returncode == 1, (p.returncode, p.stdout, p.stderr)
    assert "Traceback" not in p.stderr and p.stdout == "", p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and want in lines[0] and "(fix: " in lines[0], lines
    assert lines[0].startswith("sweep: ") and (str(f) in lines[0] or want.split(":")[0] in lines[0]), lines
    assert not results.exists()  # refused at load: nothing written
    assert not {p for p in set(Path("/tmp").iterdir()) - before if "pwned" in p.name or p.name == "x"}


def test_every_written_path_is_checked_inside_the_results_folder(tmp_path):
    """A symbolic link inside the results folder that leads out of it is
    refused, not followed."""
    from sweep import runner, spec
    sweep = spec.load("fig3", quick=True)
    root, outside = tmp_path / "results", tmp_path / "elsewhere"
    (root / "fig3-quick").mkdir(parents=True)
    outside.mkdir()
    (root / "fig3-quick" / "trials").symlink_to(outside)
    with pytest.raises(spec.SpecError, match="outside the results folder"):
        runner.groups_of(sweep, root, True)
    assert list(outside.iterdir()) == []


def test_the_papers_sweeps_pass():
    from sweep import spec
    for name in ("fig3", "fig3-rebuild", "fig4", "fig5", "fig6", "cpg", "links", "bench", "fig6-falls", "fig4-more"):
        for quick in (False, True):
            assert spec.load(name, quick).conditions


# ---- item 11: profiles the user can see ----------------------------------

def test_a_sweep_comparing_two_profiles_says_so(tmp_path):
    """A condition whose experiment names `profile: ussr` beside one on the
    as-ran default: the sweep notes it, naming each condition's profile."""
    exp = tmp_path / "plain-ussr.yaml"
    text = (ROOT / "tools/experiments/crawler-learning.yaml").read_text()
    exp.write_text(text.replace("profile: ussr-asran", "profile: ussr").replace(
        "robot: ../../robots/", f"robot: {ROOT}/robots/").replace("fmu: ../../build/", f"fmu: {ROOT}/build/"))
    f = tmp_path / "mixed.yaml"
    f.write_text(sweep_text([cond(label="asran", experiment="tools/experiments/crawler-learning.yaml"),
                             cond(label="plain", experiment=str(exp))], quick="quick: {iterations: 1}"))
    p = subprocess.run([sys.executable, "-m", "sweep", "run", str(f), "--quick", "--workers", "1"], cwd=ROOT,
                       env={**os.environ, "RESULTS": str(tmp_path / "results")}, capture_output=True, text=True,
                       timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    assert (f"sweep: note: {f}: on {CRAWLER} the conditions run under different physics profiles (asran: "
            "ussr-asran, plain: ussr), so their differences are partly the physics'") in p.stderr, p.stderr
    from sweep import spec
    assert all(spec.mixed_profiles(spec.load(n, False), tmp_path / "r") == []
               for n in ("fig3", "fig5", "fig6", "cpg", "links"))


@pytest.mark.parametrize("robot,profile,kg,each", [
    # USSR's M-TRAN module: blocks of 0.2 and 0.05 kg and a link left at
    # ODE's default 1 kg (docs: ussr-models.md section 7); ATRON 2 x 0.4 kg
    ("robots/mtran-walker.yaml", "ussr-mtran-asran", "10.000", "1.250"),
    ("robots/atron-crawler.yaml", "ussr-asran", "6.400", "0.800"),
])
def test_check_prints_the_profile_and_the_mass_it_simulates(robot, profile, kg, each):
    p = subprocess.run([str(ROOT / "build/bin/sim_host"), "--check", robot], cwd=ROOT, capture_output=True,
                       text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    assert f"default profile {profile}: {kg} kg simulated ({each} kg a module)" in p.stdout, p.stdout


# ---- item 7: logs that do not depend on where files are -------------------

def test_logs_name_the_sequence_and_a_sweeps_experiment_without_the_machines_paths(tmp_path):
    """The experiment given by its absolute path: the sequence is logged as
    the checkout names it; a sweep's trial with its results outside the
    checkout logs its experiment from the results folder."""
    import lcm_log
    exp = ROOT / "tools/experiments" / f"test-seq-{os.getpid()}.yaml"
    text = (ROOT / "tools/experiments/fig3-learning.yaml").read_text()
    text = re.sub(r"  - \{iteration: \d+, (fault|reactivate): .*\}\n", "", text)  # the sequence alone
    assert "fault:" not in text and "reactivate:" not in text
    exp.write_text(text.replace("iterations: 1000", "iterations: 2").replace(
        "iteration: 250, sequence", "iteration: 1, sequence"))
    try:
        p = subprocess.run([str(ROOT / "build/bin/sim_host"), "--experiment", str(exp), "--out",
                            str(tmp_path / "run"), "--quiet"], cwd=tmp_path, capture_output=True, text=True,
                           timeout=300)
    finally:
        exp.unlink()
    assert p.returncode == 0, p.stderr
    details = [m.detail for _, _, m in lcm_log.events(tmp_path / "run" / "run.lcmlog", {"EVENT"})]
    assert "robots/sequences/crawler-to-quadruped.yaml" in details, details
    assert str(ROOT).encode() not in (tmp_path / "run" / "run.lcmlog").read_bytes()
    f = tmp_path / "one.yaml"
    f.write_text(sweep_text([cond(experiment="tools/experiments/crawler-learning.yaml")],
                            quick="quick: {iterations: 1}"))
    results = tmp_path / "elsewhere" / "results"
    p = subprocess.run([sys.executable, "-m", "sweep", "run", str(f), "--quick", "--workers", "1"], cwd=ROOT,
                       env={**os.environ, "RESULTS": str(results)}, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    trial = results / "hostile-quick" / "trials" / "learning" / "atron-crawler" / "00"
    summary = (trial / "summary.json").read_text()
    assert '"experiment": "hostile-quick/experiments/learning.yaml"' in summary, summary
    for name in ("run.lcmlog", "summary.json"):
        data = (trial / name).read_bytes()
        # nothing climbs out of the results folder: the robot and FMU go
        # through its link to the checkout
        assert str(tmp_path).encode() not in data and str(ROOT).encode() not in data, name
        assert b"../../../" not in data, name
    assert b"robot: ../../.checkout/robots/atron-crawler.yaml" in (trial / "run.lcmlog").read_bytes()
