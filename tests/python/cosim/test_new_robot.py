"""A new robot (robots/README.md, "ATRON connectors" and "A new robot"): the
connector table is the generator's and true of every committed ATRON robot,
and a new robot written by hand or by `gen_robots.py --new` passes
`sim_host --check`."""
from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import yaml

from helpers import ROOT, sim_host
import gen_robots

README = (ROOT / "robots" / "README.md").read_text()
TEE = ROOT / "robots" / "examples" / "atron-tee.yaml"


def test_the_readme_table_is_the_generators():
    table = re.search(r"<!-- connector table: .*? -->\n(.*?)<!-- end of connector table -->", README, re.S)
    assert table and table.group(1) == gen_robots.connector_table()


def test_the_table_holds_for_every_connection_of_the_atron_robots():
    """Each connection's two connectors face the step between the modules'
    positions and its opposite (584 connections of the 16 files)."""
    n = 0
    for f in sorted((ROOT / "robots").glob("atron-*.yaml")):
        robot = yaml.safe_load(f.read_text())
        mods = {m["name"]: m for m in robot["modules"]}
        for a, b in robot["connections"]:
            (ma, ca), (mb, cb) = [(e.split(".")[0], int(e.split(".")[1])) for e in (a, b)]
            step = tuple(round(mods[mb]["pos"][i] - mods[ma]["pos"][i], 6) for i in range(3))
            assert gen_robots.step_of([tuple(r) for r in mods[ma]["rot"]], ca) == step, (f.name, a, b)
            assert gen_robots.step_of([tuple(r) for r in mods[mb]["rot"]], cb) == tuple(-v for v in step)
            n += 1
    assert n == 584


def test_the_hand_written_robot_of_the_readme_passes_check():
    block = re.search(r"```yaml\n(name: atron-tee\n.*?)```", README, re.S).group(1)
    assert block == "".join(l + "\n" for l in TEE.read_text().splitlines() if not l.startswith("#"))
    r = sim_host("--check", TEE)
    assert r.stdout.startswith(f"ok: {TEE}: robot 'atron-tee', 4 modules, 3 connections"), r.stdout


def test_the_generators_new_robot_is_the_readmes_and_passes_check(tmp_path):
    """The README's command, run as written but into tmp_path, writes the
    example file byte for byte."""
    command = re.search(r"```\n(python3 robots/gen_robots.py --new .*?)\nbuild/bin", README, re.S).group(1)
    args = shlex.split(command.replace("\\\n", " "))
    args[args.index("--out") + 1] = str(tmp_path)
    r = subprocess.run([sys.executable, *args[1:]], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "atron-tee.yaml"
    assert out.read_text() == TEE.read_text()
    assert sim_host("--check", out).stdout.startswith(f"ok: {out}: robot 'atron-tee', 4 modules")


def test_the_generator_says_why_a_new_robot_cannot_be_made(tmp_path):
    def new(*args):
        return subprocess.run([sys.executable, ROOT / "robots/gen_robots.py", "--new", "x", "--out",
                               tmp_path, *args], capture_output=True, text=True)
    r = new("--module", "a:0,0,0:EW", "--module", "b:2,0,-1:NS", "--link", "a-b")
    assert r.returncode == 1 and r.stderr.startswith("--link a-b: no twist of b makes a male and a female")
    r = new("--module", "a:0,0,0:EW", "--module", "b:1,0,-1:NS", "--module", "c:5,5,5:UD", "--link", "a-b")
    assert r.returncode == 1 and r.stderr.startswith("modules c are linked to nothing reached from a")
    r = new("--module", "a:0,0:EW", "--link", "a-b")
    assert r.returncode == 1 and r.stderr.startswith("--module a:0,0:EW: needs three coordinates")
    assert not list(tmp_path.iterdir())
