"""The whole robot as an SSP (`make ssp WITH_PHYSICS=1`): the physics FMU
and one controller per module, every input wired, no top-level input.  In
sim_host's stepping order it is sim_host to the bit; in fmpy.ssp's own
(Jacobi) order it learns as sim_host does (docs/physics-fmu.md)."""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
from lxml import etree

from helpers import ROOT, fmu_path, ssd_of, ssd_schema
from physics_fmu import fmu_path as physics_path
from physics_fmu.agreement import fmpy_ssp, sim_host, tenths
from physics_fmu.master import run as run_master
import make_ssp

SEEDS = (1, 2, 3)


@pytest.fixture(scope="module")
def ssp(tmp_path_factory) -> Path:
    physics = physics_path("atron-crawler")
    if not physics.is_file():
        pytest.fail(f"{physics} is missing: run `make physics-fmu` (make test does it)")
    out = tmp_path_factory.mktemp("ssp") / "atron-crawler-physics.ssp"
    assert make_ssp.main(["--robot", str(ROOT / "robots" / "atron-crawler.yaml"), "--fmu",
                          str(fmu_path("atron_basic")), "--physics", str(physics), "--seed", "1",
                          "--out", str(out)]) == 0
    return out


def test_every_input_is_wired_and_there_is_no_top_level_input(ssp):
    doc = etree.fromstring(ssd_of(ssp))
    assert ssd_schema().validate(doc), ssd_schema().error_log
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}
    system = doc.find("ssd:System", ns)
    assert system.find("ssd:Connectors", ns) is None
    ends = {(c.get("endElement"), c.get("endConnector")) for c in system.iterfind(".//ssd:Connection", ns)}
    starts = {(c.get("startElement"), c.get("startConnector"))
              for c in system.iterfind(".//ssd:Connection", ns)}
    assert None not in {e for e, _ in ends | starts}
    for comp in system.iterfind("ssd:Elements/ssd:Component", ns):
        name = comp.get("name")
        inputs = [c.get("name") for c in comp.iterfind("ssd:Connectors/ssd:Connector", ns)
                  if c.get("kind") == "input"]
        # msg_in of a connector no neighbour is latched to stays 0.
        wired = [i for i in inputs if not i.startswith("msg_in")]
        assert wired and all((name, i) in ends for i in wired), name
    assert ("physics", "mode[8,1]") in ends and ("y4", "angle") in ends
    assert ("physics", "reward_count") in starts


def test_in_sim_hosts_order_it_is_sim_host_to_the_bit(ssp):
    for seed in (1, 5):
        assert run_master(ssp, 20, seed, "sim_host") == sim_host(seed, 20)


def test_in_fmpy_ssp_the_crawler_learns_as_in_sim_host(ssp, capsys):
    """250 iterations in plain fmpy.ssp per seed: the last tenth's mean
    velocity above the first tenth's, over the seeds (their mean) and for
    sim_host the same, printed side by side."""
    rows = []
    for seed in SEEDS:
        v_ssp, v_host = fmpy_ssp(ssp, seed, 250), sim_host(seed, 250)
        assert len(v_ssp) == len(v_host) == 250
        rows.append((seed, *tenths(v_ssp), *tenths(v_host)))
    with capsys.disabled():
        for seed, f, l, hf, hl in rows:
            print(f"\nseed {seed}: fmpy.ssp first/last tenth {100 * f:.2f}/{100 * l:.2f} cm/s, "
                  f"sim_host {100 * hf:.2f}/{100 * hl:.2f} cm/s")
    a = np.array(rows)
    assert a[:, 2].mean() > a[:, 1].mean(), "fmpy.ssp: no learning over the seeds"
    assert a[:, 4].mean() > a[:, 3].mean(), "sim_host: no learning over the seeds"


def test_the_docs_example_prints_what_the_docs_say(tmp_path):
    """docs/physics-fmu.md's fmpy example, run as written on the package
    `make ssp WITH_PHYSICS=1` writes (seed 7)."""
    import re
    import subprocess
    text = (ROOT / "docs" / "physics-fmu.md").read_text()
    examples = re.findall(r"```python\n(.*?)```\s*```text\n(.*?)```", text, re.S)
    assert len(examples) == 1
    code, expected = examples[0]
    out = ROOT / "build" / "ssp" / "atron-crawler-physics.ssp"
    assert make_ssp.main(["--robot", str(ROOT / "robots" / "atron-crawler.yaml"), "--physics",
                          str(physics_path("atron-crawler")), "--out", str(out)]) == 0
    run = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         timeout=600, env={"PATH": "/usr/bin:/bin", "TMPDIR": str(tmp_path)})
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip().splitlines()[-1] == expected.strip()
