"""Drive the physics FMU (physics_fmu/) from Python with fmpy: load one
instance, set the actuator commands, step, read the outputs.  Used by the
tests (tests/python/fmu/test_physics_fmu.py), the agreement report
(tools/physics_fmu/agreement.py) and `make bench` (tools/physics_fmu/bench.py)."""
from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = Path(__file__).resolve().parents[2]


def fmu_path(robot: str = "atron-crawler") -> Path:
    return ROOT / "build" / "physics-fmus" / f"{robot}.fmu"


class PhysicsFmu:
    """One unpacked physics FMU; `instance()` makes as many as wanted."""

    def __init__(self, path: Path):
        self.path = Path(path)
        self.md = read_model_description(str(self.path))
        self.dir = extract(str(self.path), unzipdir=tempfile.mkdtemp(prefix="physics-fmu-"))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}

    def instance(self, name: str = "physics", period: float = 7.0) -> "Physics":
        return Physics(self, name, period)

    def close(self) -> None:
        shutil.rmtree(self.dir, ignore_errors=True)


class Physics:
    def __init__(self, fmu: PhysicsFmu, name: str, period: float):
        self.fmu, self.vr = fmu, fmu.vr
        md = fmu.md
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=fmu.dir,
                               modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.slave.instantiate()
        self.slave.setupExperiment(startTime=0.0)
        self.slave.enterInitializationMode()
        self.slave.setReal([self.vr["period"]], [period])
        self.slave.exitInitializationMode()
        self.t = 0.0

    def command(self, module: int, joint: int, mode: int, value: float) -> None:
        """module and joint 0-based; mode 0 velocity (rad/s), 1 position (rad)."""
        self.slave.setInteger([self.vr[f"mode[{module + 1},{joint + 1}]"]], [mode])
        self.slave.setReal([self.vr[f"command[{module + 1},{joint + 1}]"]], [value])

    def step(self, h: float) -> None:
        self.slave.doStep(currentCommunicationPoint=self.t, communicationStepSize=h)
        self.t = round(self.t + h, 9)

    def com(self) -> list[float]:
        return self.slave.getReal([self.vr[f"com[{k}]"] for k in (1, 2, 3)])

    def reals(self, names: list[str]) -> list[float]:
        return self.slave.getReal([self.vr[n] for n in names])

    def ints(self, names: list[str]) -> list[int]:
        return self.slave.getInteger([self.vr[n] for n in names])

    def free(self) -> None:
        self.slave.terminate()
        self.slave.freeInstance()
