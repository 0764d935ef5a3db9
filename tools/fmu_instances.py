"""Load and drive many instances of one controller FMU with fmpy.

Shared by the standalone tools and the Python tests: one extracted copy of
the archive, one fmpy FMU2Slave per module, variables addressed by name.
"""
from __future__ import annotations

import shutil
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


class FmuError(RuntimeError):
    """A call into the FMU failed; the message names the FMU and the call."""


class ControllerFmu:
    """One FMU archive, extracted once, with its variables by name."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        if not self.path.is_file():
            raise FmuError(f"{self.path}: no such FMU; build it with `make fmus`")
        self.md = read_model_description(str(self.path))
        self.unzipdir = extract(str(self.path))
        self.vars = {v.name: v for v in self.md.modelVariables}

    def vr(self, name: str) -> int:
        try:
            return self.vars[name].valueReference
        except KeyError:
            raise FmuError(f"{self.path}: no variable named {name!r}") from None

    def instance(self, name: str, **params) -> "Instance":
        return Instance(self, name, params)

    def close(self):
        shutil.rmtree(self.unzipdir, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class Instance:
    """A started instance: parameters are set and initialisation is done."""

    def __init__(self, fmu: ControllerFmu, name: str, params: dict, start_time: float = 0.0):
        self.fmu = fmu
        self.slave = FMU2Slave(guid=fmu.md.guid, unzipDirectory=fmu.unzipdir,
                               modelIdentifier=fmu.md.coSimulation.modelIdentifier,
                               instanceName=name)
        self.slave.instantiate()
        self.slave.setupExperiment(startTime=start_time)
        self.slave.enterInitializationMode()
        for key, value in params.items():
            self.set(key, value)
        self.slave.exitInitializationMode()
        self.time = start_time

    def set(self, name: str, value):
        var = self.fmu.vars.get(name)
        if var is None:
            raise FmuError(f"{self.fmu.path}: no variable named {name!r}")
        if var.type == "Real":
            self.slave.setReal([var.valueReference], [float(value)])
        else:
            self.slave.setInteger([var.valueReference], [int(value)])

    def get(self, name: str):
        var = self.fmu.vars[name]
        if var.type == "Real":
            return self.slave.getReal([var.valueReference])[0]
        return self.slave.getInteger([var.valueReference])[0]

    def get_reals(self, names) -> list[float]:
        """Several Real variables in one fmi2GetReal call."""
        return self.slave.getReal([self.fmu.vr(n) for n in names])

    def step(self, h: float):
        self.slave.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h

    def free(self):
        self.slave.terminate()
        self.slave.freeInstance()
