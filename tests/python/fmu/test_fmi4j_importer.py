"""The controller FMUs under a second FMI importer: FMI4j (JVM + JNI).

fmpy is what the project itself uses, so a bug that fmpy happens to tolerate
would go unnoticed; FMI4j is an independent implementation.  The Java harness
(tests/importers/fmi4j) runs two instances of one FMU in one JVM and prints a
JSON summary per instance; this test builds it with Maven when needed and
checks the summaries.  Missing java or mvn is a failure, not a skip: CI
installs both (tools/install_deps.sh).
"""
from __future__ import annotations

import json
import math
import subprocess
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import pytest

from helpers import FMU_DIR, fmi4j_harness

STEPS = 200          # fixed in StepTwoInstances.java
REWARD_EVERY = 20    # idem
# Rewards go in before steps 20, 40, ..., 180: the one that would follow
# step 200 would never be stepped on.
REWARDS = STEPS // REWARD_EVERY - 1


def _model_description(fmu: Path) -> ET.Element:
    with zipfile.ZipFile(fmu) as z:
        return ET.fromstring(z.read("modelDescription.xml"))


def _start(md: ET.Element, name: str) -> float:
    for sv in md.iter("ScalarVariable"):
        if sv.get("name") == name:
            return float(sv[0].get("start"))
    raise KeyError(name)


@pytest.mark.parametrize("fmu_id", ["atron_basic", "atron_gait_table", "mtran_gait_table"])
def test_two_instances_step_under_fmi4j(fmu_id, tmp_path):
    harness = fmi4j_harness()
    fmu = FMU_DIR / f"{fmu_id}.fmu"
    if not fmu.is_file():
        pytest.fail(f"{fmu} is missing: run `make fmus` first", pytrace=False)
    md = _model_description(fmu)
    step_size = float(md.find("DefaultExperiment").get("stepSize"))

    # FMI4j unpacks its JNI library into java.io.tmpdir and never removes it:
    # keep that litter in pytest's tmp_path rather than /tmp.
    run = subprocess.run([*harness[:1], f"-Djava.io.tmpdir={tmp_path}", *harness[1:], str(fmu)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, (
        f"FMI4j harness failed on {fmu_id} (exit {run.returncode}):\n"
        f"stdout:\n{run.stdout[-4000:]}\nstderr:\n{run.stderr[-4000:]}")
    # FMI4j's native bridge prints the FMU's log messages to stdout as well.
    summaries = {s["instance"]: s for s in
                 (json.loads(line) for line in run.stdout.splitlines() if line.startswith("{"))}
    assert sorted(summaries) == ["a", "b"], run.stdout

    for name, seed, module_id in (("a", 1, 0), ("b", 2, 1)):
        s = summaries[name]
        assert (s["fmu"], s["seed"], s["module_id"]) == (fmu_id, seed, module_id)
        assert s["steps"] == STEPS
        assert s["step_size"] == step_size, "harness must use the DefaultExperiment stepSize"
        assert math.isclose(s["final_time"], STEPS * step_size, rel_tol=0, abs_tol=1e-9)
        assert s["independent"] is True
        assert s["rewards_fed"] == REWARDS
        # Each reward ends an iteration, and they come far more often than
        # the T * (1 + reward_timeout) after which a module moves on alone.
        assert s["iteration"] == REWARDS > 0
        seen = s["outputs_seen"]
        assert seen["iteration"] == list(range(REWARDS + 1)), "iteration must count up by one"
        if fmu_id == "atron_basic":
            assert set(seen["action"]) <= {0, 1, 2}
            commands = seen["command"]
        else:
            setpoints = int(_start(md, "setpoints"))
            assert set(seen["entry[1,1]"]) <= set(range(setpoints))
            commands = seen["command[1]"]
            # pose keeps its start 0, so a target is a set-point in [-pi, pi].
            assert all(abs(c) <= math.pi for c in commands), commands
        assert commands and all(math.isfinite(c) for c in commands), commands

    assert summaries["a"]["trace_digest"] != summaries["b"]["trace_digest"], \
        "seeds 1 and 2 gave the same outputs: were seed and module_id applied?"
