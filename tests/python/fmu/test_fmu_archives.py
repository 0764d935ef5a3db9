"""Every FMU archive is complete, validates, rebuilds from its sources and
depends on nothing but libc/libm."""
from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from helpers import fmu_path


def test_archive_layout(any_fmu):
    md = read_model_description(str(any_fmu))
    ident = md.coSimulation.modelIdentifier
    with zipfile.ZipFile(any_fmu) as z:
        names = set(z.namelist())
    assert "modelDescription.xml" in names
    assert f"binaries/linux64/{ident}.so" in names
    sources = {n for n in names if n.startswith("sources/") and n.endswith(".c")}
    listed = {f"sources/{f}" for f in md.buildConfigurations[0].sourceFileSets[0].sourceFiles}
    assert listed == sources, "every .c file in sources/ is listed, and only those"
    assert not any(n.startswith("/") or ".." in n.split("/") for n in names)


def test_fmpy_validate_finds_no_problem(any_fmu):
    assert validate_fmu(str(any_fmu)) == []


def test_binary_exports_the_cs_api_and_links_only_libc(any_fmu, tmp_path):
    ident = read_model_description(str(any_fmu)).coSimulation.modelIdentifier
    with zipfile.ZipFile(any_fmu) as z:
        so = z.extract(f"binaries/linux64/{ident}.so", tmp_path)
    symbols = subprocess.run(["nm", "-D", "--defined-only", so], capture_output=True, text=True,
                             check=True).stdout.split()
    exported = sorted(s for s in symbols if s.startswith("fmi2"))
    assert len(exported) == 34, exported
    assert all(not s.startswith(("gl_", "fmu_")) for s in symbols), "helpers stay hidden"
    sections = subprocess.run(["size", "-A", so], capture_output=True, text=True, check=True).stdout
    writable = sum(int(line.split()[1]) for line in sections.splitlines()
                   if line.split()[:1] in ([".data"], [".bss"]))
    assert writable <= 16, f"no mutable globals: .data + .bss = {writable} bytes (the C runtime's own)"
    needed = subprocess.run(["objdump", "-p", so], capture_output=True, text=True, check=True).stdout
    libs = sorted(line.split()[1] for line in needed.splitlines() if "NEEDED" in line)
    assert set(libs) <= {"libc.so.6", "libm.so.6"}, libs


def reward_schedule(iterations: int, period: float = 7.0) -> np.ndarray:
    """Inputs for fmpy: the reward of iteration k arrives at its end."""
    rows = [(0.0, 0.0, 0)] + [((k + 1) * period, 0.01 * ((k * 37) % 11), k + 1)
                               for k in range(iterations)]
    return np.array(rows, dtype=[("time", float), ("reward", float), ("reward_count", np.int32)])


def test_fmpy_compile_rebuilds_an_equivalent_binary(tmp_path):
    """The sources/ folder alone rebuilds the FMU (fmpy compile), and the
    rebuilt binary makes the same decisions as the shipped one."""
    original = fmu_path("atron_basic")
    rebuilt = tmp_path / "atron_basic.fmu"
    with zipfile.ZipFile(original) as src, zipfile.ZipFile(rebuilt, "w") as dst:
        for item in src.infolist():
            if not item.filename.startswith("binaries/"):
                dst.writestr(item, src.read(item))
    venv_bin = str(Path(sys.executable).parent)  # fmpy's cmake lives beside python
    env = dict(os.environ, PATH=venv_bin + os.pathsep + os.environ.get("PATH", ""))
    result = subprocess.run([sys.executable, "-m", "fmpy", "compile", str(rebuilt)],
                            capture_output=True, text=True, env=env)
    assert result.returncode == 0, result.stdout + result.stderr
    runs = [simulate_fmu(str(f), stop_time=140, output_interval=0.05, output=["action", "command"],
                         start_values={"seed": 7, "module_id": 3}, input=reward_schedule(20))
            for f in (original, rebuilt)]
    assert len(set(runs[0]["action"])) > 1, "the rewards must make the learner change its action"
    assert np.array_equal(runs[0]["action"], runs[1]["action"])
    assert np.array_equal(runs[0]["command"], runs[1]["command"])


def test_archive_timestamps_are_fixed(any_fmu):
    """Zipped with fixed timestamps, so the same sources give the same bytes."""
    with zipfile.ZipFile(any_fmu) as z:
        dates = {i.date_time for i in z.infolist()}
    assert dates == {(2000, 1, 1, 0, 0, 0)}
