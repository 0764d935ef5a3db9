"""A short co-simulation run under valgrind's memcheck frees what it
allocates: no block definitely or possibly lost (tests/leak/sim_host.supp lists the
one a library loses, not sim_host's).  Fast where `make test-leaks` and
`make test-asan` are thorough; part of `make mutate`'s cosim suites."""
from __future__ import annotations

import shutil
import subprocess

from helpers import ROOT, SIM_HOST, experiment
def test_a_run_loses_no_memory(tmp_path):
    assert shutil.which("valgrind"), "valgrind is missing: run make deps (tools/install_deps.sh installs it)"
    robot = tmp_path / "one.yaml"
    robot.write_text("name: one\nmodules:\n  - {name: a, type: atron, pos: [0, 0, 0]}\n")
    exp = experiment(tmp_path, robot=robot, period=1.0, iterations=2)
    r = subprocess.run(["valgrind", "-q", "--leak-check=full", "--errors-for-leak-kinds=definite,possible",
                        "--error-exitcode=9", f"--suppressions={ROOT / 'tests/leak/sim_host.supp'}",
                        str(SIM_HOST), "--experiment", str(exp), "--seed", "1", "--out", str(tmp_path / "run"),
                        "--quiet"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-4000:]


def test_the_model_description_generator_loses_no_memory(tmp_path):
    """fmu_xml (controller_fmu/fmi) measures the initial dependencies by
    running the model's check and setup at every candidate point
    (fmu_deps.h) and frees what that allocates."""
    tool = ROOT / "build" / "tools" / "fmu_xml_atron_basic"
    assert tool.is_file(), f"{tool} is missing: run `make fmus`"
    for args in ([], ["--html"]):
        r = subprocess.run(["valgrind", "-q", "--leak-check=full", "--errors-for-leak-kinds=definite,possible",
                            "--error-exitcode=9", str(tool), *args], capture_output=True, text=True, timeout=600)
        assert r.returncode == 0, r.stderr[-4000:]
        assert r.stdout.startswith("<?xml" if not args else "<!DOCTYPE html"), r.stdout[:200]
