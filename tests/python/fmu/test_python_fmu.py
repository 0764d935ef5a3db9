"""A learner written in Python (controller_fmu/python, built by pythonfmu)
plugs into the same hosts as the C FMUs.

AtronBasicPy implements atron_basic's variables with a bit-exact port of
its algorithm, so under the same seed both must give the same streams:
every output at every step in fmpy, and the same log (all but the run's
header, which names the FMU and its GUID) in a sim_host trial of the
crawler, whose log then replays.  sim_host's importer refuses, naming the
FMU, the attribute and the fix, what it cannot run."""
from __future__ import annotations

import math
import os
import re
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from helpers import ROOT, fmu_path

import lcm_log

SIM_HOST = ROOT / "build" / "bin" / "sim_host"
PY_FMU = ROOT / "build" / "python-fmus" / "atron_basic_py.fmu"


@pytest.fixture(scope="module")
def py_fmu() -> Path:
    if not PY_FMU.is_file():
        pytest.fail(f"{PY_FMU} is missing: run `make python-fmu` (make test does it)")
    return PY_FMU


def _slave(path: Path, name: str, strategy: int):
    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path)),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate()
    s.setupExperiment(startTime=0)
    s.setInteger([vr["seed"], vr["module_id"], vr["connectors"], vr["strategy"]], [7, 3, 2, strategy])
    s.enterInitializationMode()
    s.exitInitializationMode()
    return s, vr


INTS = ["iteration", "action", "repeated", "mode", "msg_out[1]", "msg_out[2]"]
REALS = ["command", "q[1]", "q[2]", "q[3]"]


@pytest.mark.parametrize("strategy", [0, 1, 2], ids=["paper", "ase", "random"])
def test_the_python_learner_plays_as_atron_basic_step_by_step(py_fmu, strategy):
    mods = [_slave(fmu_path("atron_basic"), "c", strategy), _slave(py_fmu, "py", strategy)]
    per, h = 140, 0.05
    for k in range(per * 25):
        out = []
        for s, vr in mods:
            s.setReal([vr["angle"]], [0.3 * math.sin(k * 0.01)])  # a joint that moves
            s.setInteger([vr["msg_in[1]"]], [(1 << 24) | (k // 300) if k % 300 == 7 else 0])
            if k and k % per == 0:  # lost on every fifth boundary: SYNC or timeout instead
                if (k // per) % 5:
                    s.setReal([vr["reward"]], [0.01 * ((k // per * 37) % 11)])
                    s.setInteger([vr["reward_count"]], [k // per])
            s.doStep(k * h, h)
            out.append(s.getInteger([vr[n] for n in INTS]) + s.getReal([vr[n] for n in REALS]))
        assert out[0] == out[1], f"step {k}: C {out[0]}, Python {out[1]}"
    assert out[0][0] >= 20 and len({tuple(o) for o in out}) == 1
    for s, _ in mods:
        s.terminate()
        s.freeInstance()


def _trial(tmp: Path, fmu: Path, name: str, iterations: int = 12) -> Path:
    exp = tmp / f"{name}.yaml"
    exp.write_text(f"robot: {ROOT / 'robots' / 'atron-crawler.yaml'}\nfmu: {fmu}\nprofile: ussr\n"
                   f"period: 7.0\ncomm_step: 0.05\niterations: {iterations}\n"
                   "controller: {alpha: 0.1, epsilon: 0.2}\n")
    out = tmp / name
    r = subprocess.run([str(SIM_HOST), "--experiment", str(exp), "--seed", "7", "--out", str(out),
                        "--quiet"], capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stderr
    return out / "run.lcmlog"


def test_sim_host_runs_the_python_learner_as_atron_basic_and_replays_it(py_fmu, tmp_path):
    c_log = _trial(tmp_path, fmu_path("atron_basic"), "c")
    py_log = _trial(tmp_path, py_fmu, "py")
    channels = ["REWARD", "LEARNER", "JOINTS", "POSES", "INPUT", "NEIGHBOUR", "EVENT"]
    a = [(t, ch, m.encode()) for t, ch, m in lcm_log.events(c_log, channels=channels)]
    b = [(t, ch, m.encode()) for t, ch, m in lcm_log.events(py_log, channels=channels)]
    assert len(a) > 1000 and a == b
    r = subprocess.run([str(SIM_HOST), "--replay", str(py_log)], capture_output=True, text=True,
                       timeout=900)
    assert r.returncode == 0 and "no divergence" in r.stdout, r.stdout + r.stderr


def test_the_python_fmu_holds_no_path_of_this_machine_and_names_its_licence(py_fmu):
    machine = {str(ROOT), sys.prefix, sys.base_prefix, str(Path.home()), tempfile.gettempdir()}
    with zipfile.ZipFile(py_fmu) as z:
        names = z.namelist()
        for n in names:
            data = z.read(n)
            for p in machine:
                assert p.encode() not in data, f"{n} holds {p}"
        md = z.read("modelDescription.xml").decode()
        assert z.read("documentation/LICENSE.txt") == (ROOT / "LICENSE").read_bytes()
    assert 'license="BSD 2-Clause License' in md and "generationDateAndTime" not in md
    assert 'canBeInstantiatedOnlyOncePerProcess="false"' in md
    # The binary is pythonfmu's, not linked with libpython: the host provides it.
    assert "binaries/linux64/AtronBasicPy.so" in names and "resources/gait_learner.py" in names


def _edited_fmu(src: Path, out: Path, edit) -> Path:
    with zipfile.ZipFile(src) as z, zipfile.ZipFile(out, "w") as o:
        for i in z.infolist():
            data = z.read(i)
            o.writestr(i, edit(data.decode()).encode() if i.filename == "modelDescription.xml" else data)
    return out


@pytest.mark.parametrize("attribute,edit,message", [
    ("canBeInstantiatedOnlyOncePerProcess",
     lambda md: md.replace("<CoSimulation ", '<CoSimulation canBeInstantiatedOnlyOncePerProcess="true" ', 1),
     "canBeInstantiatedOnlyOncePerProcess is true, but sim_host runs one instance per module, all in "
     "one process (fix: export the FMU with canBeInstantiatedOnlyOncePerProcess=\"false\""),
    ("needsExecutionTool",
     lambda md: md.replace("<CoSimulation ", '<CoSimulation needsExecutionTool="true" ', 1),
     "needsExecutionTool is true: the FMU only talks to a tool that sim_host does not run (fix: "),
])
def test_sim_host_refuses_what_it_cannot_run(tmp_path, attribute, edit, message):
    bad = _edited_fmu(fmu_path("atron_basic"), tmp_path / f"{attribute}.fmu", edit)
    r = subprocess.run([str(SIM_HOST), "--check-fmu", str(bad)], capture_output=True, text=True)
    assert r.returncode != 0 and f"{bad}: " in r.stderr and message in r.stderr, r.stderr


def test_a_python_fmu_without_a_libpython_is_refused_clearly(py_fmu, tmp_path):
    env = {**os.environ, "SIM_HOST_LIBPYTHON": str(tmp_path / "libpython-missing.so")}
    exp = tmp_path / "x.yaml"
    exp.write_text(f"robot: {ROOT / 'robots' / 'atron-crawler.yaml'}\nfmu: {py_fmu}\nperiod: 7.0\n"
                   "comm_step: 0.05\niterations: 1\n")
    r = subprocess.run([str(SIM_HOST), "--experiment", str(exp), "--out", str(tmp_path / "run"), "--quiet"],
                       capture_output=True, text=True, env=env, timeout=300)
    assert r.returncode != 0, r.stdout
    assert re.search(r"atron_basic_py\.fmu: the FMU was made by PythonFMU and runs Python in sim_host, "
                     r"but SIM_HOST_LIBPYTHON=\S+ cannot be loaded: .*\(fix: name a shared libpython3",
                     r.stderr), r.stderr
    assert not (tmp_path / "run" / "run.lcmlog").exists()
