"""fmi2DoStep and a defined stopTime (FMI 2.0, 4.2.2: the step must not
pass it), with the FMU's tolerance on times, 1e-9 (1 + |t|) s, taken as
inclusive on both ends as for the communication point: a step that ends at
stopTime + tolerance is taken, one that ends a double later is refused
with fmi2Error.  On the real atron_basic binary, through fmpy.  Part of
`make mutate`'s FMI suites."""
from __future__ import annotations

import math

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

from helpers import fmu_path

STOP = 1.0


@pytest.fixture
def slave(tmp_path):
    path = fmu_path("atron_basic")
    md = read_model_description(str(path))
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path), unzipdir=str(tmp_path / "fmu")),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="stop")
    s.instantiate(callbacks=None)
    s.setupExperiment(startTime=0.0, stopTime=STOP)
    s.enterInitializationMode()
    s.exitInitializationMode()
    yield s
    s.freeInstance()


def test_a_step_to_the_stop_time_plus_its_tolerance_is_taken(slave):
    edge = STOP + 1e-9 * (1.0 + 0.0)  # the FMU is at t = 0
    slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=edge)


def test_a_step_one_double_past_that_is_refused(slave):
    past = math.nextafter(STOP + 1e-9, 2.0)
    with pytest.raises(FMICallException):
        slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=past)


def test_steps_up_to_the_stop_time_are_taken_and_the_next_is_refused(slave):
    t, h = 0.0, 0.25
    for _ in range(4):
        slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t += h
    assert t == STOP
    with pytest.raises(FMICallException):
        slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
