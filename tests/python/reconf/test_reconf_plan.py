"""The reconfiguration planner's lattice model (tools/reconf): it agrees
with the robot files and with the physics, the committed crawler ->
quadruped sequence reaches its target on the lattice with every module free to
turn, and a quadruped that locks modules in a loop is no target."""
from __future__ import annotations

import itertools

import yaml

from helpers import ROOT
import lattice as L
import plan

CRAWLER = ROOT / "robots" / "atron-crawler.yaml"
SEQUENCE = ROOT / "robots" / "sequences" / "crawler-to-quadruped.yaml"
BODY = {"x1", "x2", "x3", "x4"}


def test_every_connection_of_the_robot_files_faces_on_the_lattice():
    for name in ("atron-crawler", "atron-quadruped", "atron-millipede3", "atron-snake7"):
        r = L.Robot.load(ROOT / "robots" / f"{name}.yaml")
        for (m, c), (o, k) in r.links.items():
            assert r.facing(m, c) == (o, k), f"{name}: {r.names[m]}.{c}"


def test_the_authors_module_order_forms_no_connection():
    """SkillLearner.selfReconfigure with WALKER1's creation order (IDs 4, 5
    turn 180 deg; 1, 2, 6, 7 turn 90 deg), every sense: no module then faces
    a free female connector, as the physics test
    robots::crawler_reconfiguration_script_adds_no_connection measures."""
    r0 = L.Robot.load(CRAWLER)
    for senses in itertools.product((1, -1), repeat=6):
        turns = [(4, 2 * senses[0]), (5, 2 * senses[1])] + list(zip((1, 2, 6, 7), senses[2:]))
        r = r0
        for m, q in turns:
            r = r.turn(m, q)
        assert r is not None
        assert not any(r.connect_all(m)[1] for m in range(8)), senses


def replay(seq_file):
    """Applies a sequence file's steps on the lattice; checks that the robot
    is one piece after every step and that each connect_all makes exactly
    its expected latches.  Returns the final robot."""
    doc = yaml.safe_load(seq_file.read_text())
    r = L.Robot.load(ROOT / doc["robot"])
    idx = {n: i for i, n in enumerate(r.names)}
    for step in doc["steps"]:
        if "turn" in step:
            for name, deg in step["turn"].items():
                r = r.turn(idx[name], deg // 90)
                assert r is not None, f"{name} cannot turn {deg}"
        elif "connect_all" in step:
            r, made = r.connect_all(idx[step["connect_all"]])
            got = sorted(f"{r.names[a]}.{c}-{r.names[b]}.{k}" for a, c, b, k in made)
            assert got == sorted(f"{a}-{b}" for a, b in step["expect"])
        elif "release" in step:
            m, c = step["release"].split(".")
            r = r.release(idx[m], int(c))
        assert r.connected()
    return r, doc


def test_the_committed_sequence_reaches_its_target_on_the_lattice():
    r, doc = replay(SEQUENCE)
    target = sorted(tuple(sorted(pair)) for pair in doc["target"]["connections"])
    assert sorted(tuple(sorted((f"{a}.{c}", f"{b}.{k}"))) for a, c, b, k in r.edges()) == target
    feet, _ = L.rest(r)
    assert sorted(r.names[f] for f in feet) == sorted(doc["target"]["feet"])
    assert plan.quadruped(r, L.Robot.load(CRAWLER).edges(), BODY)


def test_a_quadruped_that_locks_modules_is_not_the_target():
    """The general search's shortest plan (x1 +90, x3 -90, y3 latches to
    y1) and the authors' script without its extra release (y4 latches to y3)
    stand on four legs, but close a loop through hinges that locks four
    modules: neither is a target any more."""
    r0 = L.Robot.load(CRAWLER)
    idx = {n: i for i, n in enumerate(r0.names)}
    short = r0.turn(idx["x1"], 1).turn(idx["x3"], -1)
    short, made = short.connect_all(idx["y3"])
    assert [(short.names[a], c, short.names[b], k) for a, c, b, k in made] == [("y3", 0, "y1", 3)]
    assert sorted(short.locked()) == ["x1", "x3", "y1", "y3"]
    assert plan.quadruped(short, r0.edges(), BODY) is None
    r, doc = replay(SEQUENCE)
    before = r.copy()
    before.links[(idx["x4"], 2)] = (idx["y4"], 5)
    before.links[(idx["y4"], 5)] = (idx["x4"], 2)
    assert sorted(before.locked()) == ["x3", "x4", "y3", "y4"]
    assert plan.quadruped(before, r0.edges(), BODY) is None
    assert r.locked() == []
