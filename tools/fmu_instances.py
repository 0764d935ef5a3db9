"""Load and drive many instances of one controller FMU with fmpy.

Shared by the standalone tools and the Python tests: one extracted copy of
the archive, one fmpy FMU2Slave per module, variables addressed by name.
"""
from __future__ import annotations

import shutil
from pathlib import Path
from typing import Callable, NamedTuple

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave, fmi2Integer, fmi2Real, fmi2ValueReference


class FmuError(RuntimeError):
    """A call into the FMU failed; the message names the FMU and the call."""


class Slot(NamedTuple):
    """Variables of one type as fmi2Get/SetReal or -Integer take them."""
    setter: Callable
    getter: Callable
    vr: object      # ctypes array of their value references
    buf: object     # ctypes array of their values
    kind: type      # float or int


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
        self.slots = {}
        self.slave.instantiate()
        self.slave.setupExperiment(startTime=start_time)
        self.slave.enterInitializationMode()
        for key, value in params.items():
            self.set(key, value)
        self.slave.exitInitializationMode()
        self.time = start_time

    def _slot(self, names: tuple[str, ...]) -> Slot:
        """The variables' Slot, made once: fmpy's setReal and the like build
        two ctypes arrays per call, most of a step's cost when a test drives
        thousands of instances (the calls are the same fmi2SetReal and
        fmi2GetReal, status checked)."""
        slot = self.slots.get(names)
        if slot is None:
            vrs = [self.fmu.vr(n) for n in names]
            reals = {self.fmu.vars[n].type == "Real" for n in names}
            if len(reals) != 1:
                raise FmuError(f"{self.fmu.path}: {', '.join(names)} are not all of one type")
            s, real = self.slave, reals.pop()
            slot = self.slots[names] = Slot(s.fmi2SetReal if real else s.fmi2SetInteger,
                                            s.fmi2GetReal if real else s.fmi2GetInteger,
                                            (fmi2ValueReference * len(vrs))(*vrs),
                                            ((fmi2Real if real else fmi2Integer) * len(vrs))(),
                                            float if real else int)
        return slot

    def set(self, name: str, value):
        slot = self._slot((name,))
        slot.buf[0] = slot.kind(value)
        slot.setter(self.slave.component, slot.vr, 1, slot.buf)

    def get(self, name: str):
        slot = self._slot((name,))
        slot.getter(self.slave.component, slot.vr, 1, slot.buf)
        return slot.buf[0]

    def get_reals(self, names) -> list[float]:
        """Several Real variables in one fmi2GetReal call."""
        slot = self._slot(tuple(names))
        if slot.kind is not float:
            raise FmuError(f"{self.fmu.path}: {', '.join(names)} are not Real variables")
        slot.getter(self.slave.component, slot.vr, len(slot.buf), slot.buf)
        return slot.buf[:]

    def step(self, h: float):
        self.slave.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h

    def free(self):
        self.slave.terminate()
        self.slave.freeInstance()
