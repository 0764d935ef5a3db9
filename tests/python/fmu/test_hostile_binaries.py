"""FMU binaries that do what a strict FMI layer never does, through the real
sim_host: an fmi2DoStep that returns a value no fmi2Status has, and
constructors that crash or call exit(0) while the loader opens the binary.
Each is the fault injector's own sources (from its FMU) linked with
tests/fmus/hostile/hostile.c, built here with the system's C compiler."""
from __future__ import annotations

import json
import os
import subprocess
import zipfile
from pathlib import Path

import fmpy
import pytest

from helpers import ROOT, SIM_HOST, experiment, sim_host
import lcm_log
FAULT_FMU = ROOT / "build" / "test-fmus" / "fault_injector.fmu"
HOSTILE_C = ROOT / "tests" / "fmus" / "hostile" / "hostile.c"
FMI_HEADERS = Path(fmpy.__file__).parent / "c-code"


def hostile_fmu(tmp_path: Path, define: str) -> Path:
    """The fault injector with hostile.c's behaviour `define` (-D...)."""
    build = tmp_path / f"build-{define.replace('=', '-')}"
    src = build / "sources"
    with zipfile.ZipFile(FAULT_FMU) as z:
        xml = z.read("modelDescription.xml")
        for name in z.namelist():
            if name.startswith("sources/") and not name.endswith("/"):
                (src / Path(name).name).parent.mkdir(parents=True, exist_ok=True)
                (src / Path(name).name).write_bytes(z.read(name))
    cc = [os.environ.get("CC", "gcc"), "-std=c99", "-D_POSIX_C_SOURCE=200809L", "-O1", "-fPIC",
          f"-I{src}", f"-I{FMI_HEADERS}"]
    objs = []
    for c in sorted(src.glob("*.c")):
        obj = build / (c.stem + ".o")
        subprocess.run(cc + ["-c", str(c), "-o", str(obj)], check=True)
        # hostile.c's fmi2DoStep wraps the real one
        subprocess.run(["objcopy", "--redefine-sym", "fmi2DoStep=real_fmi2DoStep", str(obj)],
                       check=True)
        objs.append(str(obj))
    so = build / "fault_injector.so"
    subprocess.run(cc + [f"-D{define}", "-shared", "-o", str(so), str(HOSTILE_C)] + objs + ["-lm"],
                   check=True)
    fmu = build / "fault_injector.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.writestr("modelDescription.xml", xml)
        z.write(so, "binaries/linux64/fault_injector.so")
    return fmu


@pytest.mark.parametrize("status", [42, -1])
def test_a_step_status_that_is_no_fmi2status_is_named(tmp_path, status):
    fmu = hostile_fmu(tmp_path, f"RAW_STATUS={status}")
    exp = experiment(tmp_path, fmu=fmu, iterations=4, controller="{fail_module: -1}")
    out = tmp_path / "run"
    r = sim_host("--experiment", exp, "--out", out, check=False)
    failures = [e for e in lcm_log.table(out / "run.lcmlog", "EVENT")
                if e["kind_name"] == "FMU_FAILURE"]
    assert len(failures) == 8, r.stdout + r.stderr  # every module, at t = 10 s
    assert {e["detail"] for e in failures} == {
        f"fmi2DoStep returned {status}, which is not an fmi2Status"}
    assert "Pending" not in (out / "summary.json").read_text() + r.stdout + r.stderr
    assert json.loads((out / "summary.json").read_text())["failed_modules"] == 8


@pytest.mark.parametrize("ctor,message", [
    ("crash", "the binary killed the process that loaded it (Segmentation fault)"),
    ("exit0", "the FMU ended the process (exit) during loading the binary (dlopen) (exit 5); "
              "nothing was written"),
])
def test_check_fmu_refuses_a_binary_whose_constructor_crashes_or_exits(tmp_path, ctor, message):
    fmu = hostile_fmu(tmp_path, f"CTOR={ctor}")
    r = subprocess.run([str(SIM_HOST), "--check-fmu", str(fmu), str(FAULT_FMU)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 1, r.stdout + r.stderr
    assert f"sim_host: error: {fmu}: {message} (fix: correct the FMU" in r.stderr
    # the other FMU of the same command is still checked, and is ok
    assert f"ok: {FAULT_FMU}: modelIdentifier fault_injector" in r.stdout
    assert f"ok: {fmu}" not in r.stdout
