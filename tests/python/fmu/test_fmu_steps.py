"""Each FMU alone at long communication steps reports what fine steps report.

A master may step an FMU at any size (canHandleVariableCommunicationStepSize):
at 0.05 s, T/3 or T, the iteration counter and the learning outputs read at
the iteration boundaries t = jT must be those of a run with steps of 0.01 s
given the same rewards, and so must the counter when no reward comes at all
(every boundary a timeout, taken by the end of the step it falls in).
Gait-table FMUs sample their rows once per step and refuse steps longer
than a row (fmi2Discard); for them the long steps are one row, T/5."""
from __future__ import annotations

import math

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

from helpers import FMU_IDS, fmu_path

ITERATIONS = 8
FINE = 0.01


def _reward(k: int) -> float:
    return 0.01 * ((k * 37) % 11)


def _compared(md) -> list:
    """The outputs and locals a boundary shows.  Left out: msg_out (a word
    lasts one step, so a step of T shows other words than steps of 0.01 s
    at the same instant), and what follows the joint within an iteration
    rather than the learning: command and mode (the drive at that instant,
    from the angle input and the phase) and the CPG's reference phase
    (integrated per step, so it depends on the step: Euler)."""
    skip = ("msg_out[", "command", "mode", "phase")
    return [v for v in md.modelVariables
            if v.causality in ("output", "local") and not v.name.startswith(skip)]


def _run(fmu_id: str, h: float, rewards: bool) -> list[dict[str, float]]:
    path = fmu_path(fmu_id)
    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    T = float(next(v.start for v in md.modelVariables if v.name == "period"))
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path)),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="m")
    s.instantiate()
    s.setupExperiment(startTime=0)
    s.setInteger([vr["seed"], vr["connectors"]], [5, 0])
    s.enterInitializationMode()
    s.exitInitializationMode()
    per = round(T / h)
    assert math.isclose(per * h, T)
    shown = _compared(md)
    samples = []
    for k in range(ITERATIONS * per):
        if rewards and k and k % per == 0:  # the reward of iteration k/per - 1 ends it
            s.setReal([vr["reward"]], [_reward(k // per - 1)])
            s.setInteger([vr["reward_count"]], [k // per])
        s.doStep(k * h, h)
        if (k + 1) % per == 0:
            samples.append({v.name: (s.getReal if v.type == "Real" else s.getInteger)([v.valueReference])[0]
                            for v in shown})
    s.terminate()
    s.freeInstance()
    return samples


def _long_steps(fmu_id: str) -> list[float]:
    T = 1.5 if fmu_id.startswith("mtran") else 7.0
    return [0.05, T / 5] if "gait_table" in fmu_id else [0.05, T / 3, T]


@pytest.mark.parametrize("fmu_id", FMU_IDS)
@pytest.mark.parametrize("rewards", [True, False], ids=["rewards", "no_reward"])
def test_long_steps_report_what_fine_steps_report(fmu_id, rewards):
    fine = _run(fmu_id, FINE, rewards)
    counts = [row["iteration"] for row in fine]
    # The reference itself, at t = T, 2T, ...: iteration j - 1 at jT, with
    # rewards (the reward of j - 1 comes with the next step) as without
    # (the timeout of boundary j - 2 was at (j - 2 + 1.2) T).
    assert counts == list(range(ITERATIONS))
    for h in _long_steps(fmu_id):
        got = _run(fmu_id, h, rewards)
        for j, (a, b) in enumerate(zip(fine, got)):
            assert a == b, f"h = {h:g} s, t = {j + 1} T: {[(n, a[n], b[n]) for n in a if a[n] != b[n]]}"


@pytest.mark.parametrize("fmu_id", [f for f in FMU_IDS if "gait_table" in f])
def test_gait_tables_refuse_steps_of_a_third_of_an_iteration(fmu_id):
    T = 1.5 if fmu_id.startswith("mtran") else 7.0
    with pytest.raises(FMICallException) as e:
        _run(fmu_id, T / 3, True)
    assert e.value.status == 2, "fmi2Discard"
