"""A small co-simulation master for the SSP of a robot with its physics
(`make ssp WITH_PHYSICS=1`), in either stepping order:

* `jacobi`: what fmpy.ssp's simulate_ssp does (and most masters): every
  component steps on the values of the previous step, starting from 0, so a
  controller's command reaches the physics one step later than in sim_host;
* `sim_host`: sim_host's loop (sim_host/cosim/README.md, "The loop"): the
  controllers step first on the physics' outputs at t (the joint angle
  rounded to float, as sim_host hands it on and logs it), then the physics
  steps with their new commands; messages and the reward arrive one step
  after they were sent, as on sim_host's bus without delay or loss.

    PYTHONPATH=tools .venv/bin/python -m physics_fmu.master build/ssp/atron-crawler-physics.ssp \\
        --iterations 250 --seed 1 --order sim_host

prints the velocity (reward) of every iteration, one a line (%.17g).  The
SSP's own seed is replaced by --seed on every controller."""
from __future__ import annotations

import argparse
import shutil
import struct
import sys
import tempfile
import zipfile
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.ssp.ssd import read_ssd

PHYSICS = "physics"


class Component:
    def __init__(self, element, unzipped: Path, params: dict):
        fmu = str(unzipped / element.source)
        md = read_model_description(fmu, validate=False)
        self.name = element.name
        self.dir = extract(fmu, unzipdir=tempfile.mkdtemp(prefix=f"ssp-{element.name}-"))
        self.vars = {v.name: v for v in md.modelVariables}
        self.slave = FMU2Slave(guid=md.guid, unzipDirectory=self.dir,
                               modelIdentifier=md.coSimulation.modelIdentifier,
                               instanceName=element.name)
        self.slave.instantiate()
        self.slave.setupExperiment(startTime=0.0)
        for name, value in params.items():
            self.set(name, value)
        self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()

    def real(self, name: str) -> bool:
        return self.vars[name].type == "Real"

    def set(self, name: str, value) -> None:
        vr = [self.vars[name].valueReference]
        if self.real(name):
            self.slave.setReal(vr, [float(value)])
        else:
            self.slave.setInteger(vr, [int(value)])

    def get(self, name: str):
        vr = [self.vars[name].valueReference]
        return self.slave.getReal(vr)[0] if self.real(name) else self.slave.getInteger(vr)[0]

    def free(self) -> None:
        self.slave.terminate()
        self.slave.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def _f32(x: float) -> float:
    return struct.unpack("f", struct.pack("f", x))[0]


def run(ssp: Path, iterations: int, seed: int | None = None, order: str = "sim_host",
        h: float = 0.05) -> list[float]:
    """The velocity of each of `iterations` iterations (the physics' reward)."""
    ssd = read_ssd(str(ssp))
    unzipped = Path(tempfile.mkdtemp(prefix="ssp-"))
    with zipfile.ZipFile(ssp) as z:
        z.extractall(unzipped)
    comps: dict[str, Component] = {}
    try:
        for e in ssd.system.elements:
            params = {p.name: p.value for p in e.parameterBindings[0].parameterValues[0].parameters}
            if seed is not None and "seed" in params:
                params["seed"] = seed
                if "team_seed" in params:
                    params["team_seed"] = seed
            comps[e.name] = Component(e, unzipped, params)
        phys = comps[PHYSICS]
        wires = [(c.startElement, c.startConnector, c.endElement, c.endConnector)
                 for c in ssd.system.connections]
        to_phys = [w for w in wires if w[2] == PHYSICS]
        to_ctl = [w for w in wires if w[2] != PHYSICS]
        ctls = [c for n, c in comps.items() if n != PHYSICS]
        period = phys.get("period")
        # Values on the wires into the controllers: for sim_host's order the
        # physics' outputs after settling (messages: none yet); all 0 for
        # Jacobi, as fmpy.ssp starts.
        value = {(a, b): 0 for a, b, _, _ in wires}
        if order == "sim_host":
            for a, b, _, _ in to_ctl:
                if a == PHYSICS:
                    value[(a, b)] = phys.get(b)
        velocity: list[float] = []
        last = 0
        steps = round(iterations * period / h)
        for s in range(steps):
            t = s * h
            for a, b, c, d in to_ctl:
                x = value[(a, b)]
                comps[c].set(d, _f32(x) if order == "sim_host" and d == "angle" else x)
            if order == "jacobi":
                for a, b, c, d in to_phys:
                    phys.set(d, value[(a, b)])
            for c in ctls:
                c.slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            if order == "sim_host":
                for a, b, c, d in to_phys:
                    phys.set(d, comps[a].get(b))
            phys.slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            for a, b, _, _ in wires:
                value[(a, b)] = comps[a].get(b)
            count = phys.get("reward_count")
            if count != last:
                velocity.append(phys.get("reward"))
                last = count
        return velocity
    finally:
        for c in comps.values():
            c.free()
        shutil.rmtree(unzipped, ignore_errors=True)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("ssp", type=Path)
    ap.add_argument("--iterations", type=int, default=20)
    ap.add_argument("--seed", type=int)
    ap.add_argument("--order", choices=("sim_host", "jacobi"), default="sim_host")
    ap.add_argument("--step", type=float, default=0.05, help="communication step h, s")
    a = ap.parse_args(argv)
    for v in run(a.ssp, a.iterations, a.seed, a.order, a.step):
        print(f"{v:.17g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
