"""What more than one test file uses: the checkout's paths, the built FMUs,
sim_host's command line and a crawler experiment, the FMI4j harness, the
SSP parameter set fmpy needs and the SSP schema, and the sweep-fault helpers.  The tools are
imported as the installed package (pyproject.toml, `make deps`); pytest puts
this folder on the path because conftest.py lives here."""
from __future__ import annotations

import functools
import os
import shutil
import signal
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import pytest

import make_ssp

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = ROOT / "build" / "fmus"
FMU_IDS = ["atron_basic", "atron_gait_table", "mtran_gait_table",
           "atron_cpg_limited", "atron_cpg_continuous", "mtran_cpg"]
# SIM_HOST=path runs the tests against another build (a sanitiser build, say).
SIM_HOST = Path(os.environ.get("SIM_HOST", ROOT / "build" / "bin" / "sim_host"))


def fmu_path(fmu_id: str) -> Path:
    path = FMU_DIR / f"{fmu_id}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `make fmus` (make test does it)")
    return path


def experiment(tmp_path: Path, name: str = "exp", fmu: Path | None = None, **extra) -> Path:
    """An experiment file for the crawler; `extra` adds or replaces keys."""
    body = {
        "robot": str(ROOT / "robots" / "atron-crawler.yaml"),
        "fmu": str(fmu or fmu_path("atron_basic")),
        "profile": "ussr",
        "period": 7.0,
        "comm_step": 0.05,
        "iterations": 20,
        "poses_every": 0.5,
        "controller": "{alpha: 0.1, epsilon: 0.2}",
    }
    body.update(extra)
    path = tmp_path / f"{name}.yaml"
    path.write_text("".join(f"{k}: {v}\n" for k, v in body.items()))
    return path


def sim_host(*args, check=True) -> subprocess.CompletedProcess:
    if not SIM_HOST.is_file():
        pytest.fail(f"{SIM_HOST} is missing: run `make sim_host`")
    r = subprocess.run([str(SIM_HOST), *map(str, args)], capture_output=True, text=True, timeout=600)
    if check and r.returncode != 0:
        pytest.fail(f"sim_host {' '.join(map(str, args))} exited {r.returncode}:\n{r.stdout}\n{r.stderr}")
    return r


# ---- The FMI4j harness (tests/importers/fmi4j): one JVM, FMUs by JNI, built
# by `make fmi4j-harness` (tests/importers/fmi4j/fmi4j.mk; make test builds it
# before pytest runs).
FMI4J_JAR = ROOT / "build" / "importers" / "fmi4j" / "fmi4j-harness.jar"


def _require(tool: str) -> str:
    path = shutil.which(tool)
    if path is None:
        pytest.fail(f"`{tool}` is not on PATH: the FMI4j importer test needs Java 17 and Maven "
                    f"(Debian: apt-get install openjdk-17-jdk-headless maven, or `make deps`)",
                    pytrace=False)
    return path


@functools.cache
def fmi4j_harness() -> tuple[str, ...]:
    """The command that runs the harness, built first if it is not current.
    Not a fixture: pytest.fail in a fixture reports an error, and a missing
    tool must show as a failed test."""
    java = _require("java")
    _require("mvn")  # make builds the harness with it when it is not current
    env = {k: v for k, v in os.environ.items() if k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL")}
    build = subprocess.run(["make", "--no-print-directory", "-C", str(ROOT), "fmi4j-harness"],
                           capture_output=True, text=True, timeout=900, env=env)
    if build.returncode != 0:
        pytest.fail(f"building the FMI4j harness failed (`make fmi4j-harness` exit {build.returncode}):\n"
                    f"{build.stdout[-4000:]}\n{build.stderr[-4000:]}", pytrace=False)
    return (java, "-jar", str(FMI4J_JAR))


def fmpy_parameter_set(ssp: Path):
    """fmpy's simulate_ssp applies only the parameter set it is given, with
    names prefixed by the component: collect the components' own sets."""
    from fmpy.ssp.ssd import Parameter, ParameterSet, read_ssd
    ps = ParameterSet(name=make_ssp.PARAMETER_SET)
    for c in read_ssd(str(ssp)).system.elements:
        for p in c.parameterBindings[0].parameterValues[0].parameters:
            ps.parameters.append(Parameter(name=f"{c.name}.{p.name}", type=p.type, value=p.value))
    return ps


def ssd_schema():
    """The SSP 1.0 SystemStructureDescription schema that fmpy ships (the
    one fmpy.ssp.ssd.read_ssd validates against)."""
    import fmpy.ssp
    from lxml import etree
    path = Path(fmpy.ssp.__file__).parent / "schema" / "SystemStructureDescription.xsd"
    return etree.XMLSchema(etree.parse(str(path)))


def ssd_of(ssp: Path) -> bytes:
    """An SSP package's SystemStructure.ssd."""
    with zipfile.ZipFile(ssp) as z:
        return z.read("SystemStructure.ssd")


# ---- Sweeps with the fault-injection FMU (tests/fmus/fault_injector).
FAULT_FMU = ROOT / "build" / "test-fmus" / "fault_injector.fmu"
FAULT_ROBOT = "robots/atron-crawler.yaml"


def sweep_file(tmp: Path, faults: list[dict]) -> Path:
    """Two learning trials of the crawler, and one trial per fault."""
    conds = [f"  - {{label: learning, experiment: tools/experiments/crawler-learning.yaml, robots: [{FAULT_ROBOT}], trials: 2}}"]
    for c in faults:
        exp = tmp / f"{c['name']}.yaml"
        exp.write_text(f"name: {c['name']}\nrobot: {ROOT / FAULT_ROBOT}\nfmu: {FAULT_FMU}\nperiod: 7.0\ncomm_step: 0.05\n"
                       f"iterations: 3\nposes_every: 0\n"
                       f"controller: {{fail_module: 3, fail_at: 10, fail_kind: {c['fail_kind']}}}\n")
        conds.append(f"  - {{label: {c['name']}, experiment: {exp}, robots: [{FAULT_ROBOT}], trials: 1}}")
    path = tmp / "faults.yaml"
    path.write_text("name: faults\nanalysis: fig5\nconditions:\n" + "\n".join(conds) + "\nquick: {iterations: 3}\n")
    return path


def sim_hosts_under(folder: Path) -> list[str]:
    """Command lines of running sim_host processes that write under folder."""
    found = []
    for d in Path("/proc").iterdir():
        try:
            cmd = (d / "cmdline").read_bytes().split(b"\0")
        except (OSError, ValueError):
            continue
        if cmd and cmd[0].endswith(b"sim_host") and str(folder).encode() in b" ".join(cmd):
            found.append(b" ".join(cmd).decode())
    return found


def interrupt_a_hanging_sweep(args: list[str], results: Path, part: Path, env: dict, start_s: float,
                              leave_s: float) -> str:
    """Runs `python -m sweep ARGS` in a session of its own until the hanging
    trial's log `part` has bytes and its fmi2DoStep hangs (from t = 10 s of
    21), then sends the session SIGINT: the sweep ends with 130, saying it was
    interrupted, and within leave_s no sim_host is left writing under
    results.  Returns the sweep's output."""
    p = subprocess.Popen([sys.executable, "-m", "sweep", *args], cwd=ROOT, env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True, start_new_session=True)
    deadline = time.monotonic() + start_s
    while not (part.is_file() and part.stat().st_size > 0):
        assert p.poll() is None and time.monotonic() < deadline, p.stdout.read() if p.poll() is not None else ""
        time.sleep(0.1)
    time.sleep(2)  # inside the hanging call by now
    assert sim_hosts_under(results)
    os.killpg(p.pid, signal.SIGINT)
    out, _ = p.communicate(timeout=120)
    assert p.returncode == 130 and "interrupted;" in out and "Traceback" not in out, out
    deadline = time.monotonic() + leave_s
    while sim_hosts_under(results) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert sim_hosts_under(results) == []
    return out
