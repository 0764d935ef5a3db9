"""The FMUs through fmpy: bad input is an error with a clear message, the
gait tables drive their actuators row by row, iterations stay in step
through lost rewards, and a saved state restores in a fresh process."""
from __future__ import annotations

import math
import subprocess
import sys
import textwrap

import pytest
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

from helpers import fmu_path
from fmu_instances import ControllerFmu

T = 7.0


@pytest.fixture(scope="module")
def basic():
    with ControllerFmu(fmu_path("atron_basic")) as fmu:
        yield fmu


@pytest.fixture(scope="module")
def atron_table():
    with ControllerFmu(fmu_path("atron_gait_table")) as fmu:
        yield fmu


@pytest.fixture(scope="module")
def mtran_table():
    with ControllerFmu(fmu_path("mtran_gait_table")) as fmu:
        yield fmu


def raw_slave(fmu: ControllerFmu, guid: str | None = None) -> FMU2Slave:
    s = FMU2Slave(guid=guid or fmu.md.guid, unzipDirectory=fmu.unzipdir,
                  modelIdentifier=fmu.md.coSimulation.modelIdentifier, instanceName="m")
    return s


@pytest.mark.parametrize("fmu_name,var,value,message", [
    ("basic", "alpha", 0.0, "alpha = 0 is out of range; allowed: finite numbers in [1e-06, 1]"),
    ("basic", "alpha", 1.2, "alpha = 1.2 is out of range; allowed: finite numbers in [1e-06, 1]"),
    ("basic", "epsilon", -0.1, "epsilon = -0.1 is out of range; allowed: finite numbers in [0, 1]"),
    ("basic", "epsilon", 1.5, "epsilon = 1.5 is out of range; allowed: finite numbers in [0, 1]"),
    ("basic", "period", 0.0, "period = 0 is out of range; allowed: finite numbers in [0.01, 1e+06]"),
    ("basic", "alpha", math.nan, "alpha = nan is not a finite number"),
    ("basic", "strategy", 3, "strategy = 3 is out of range; allowed: whole numbers in [0, 2]"),
    ("atron_table", "setpoints", 0, "setpoints = 0 is out of range; allowed: whole numbers in [1, 8]"),
    ("atron_table", "rows", 9, "rows = 9 is out of range; allowed: whole numbers in [1, 8]"),
    ("mtran_table", "actuators", 0, "actuators = 0 is out of range; allowed: whole numbers in [1, 4]"),
    ("mtran_table", "setpoint[2]", 4.0, "setpoint[2] = 4 is out of range; allowed: finite numbers in [-3.141592653589793, 3.141592653589793]"),
])
def test_out_of_range_parameter_is_an_error_naming_it(request, capsys, fmu_name, var, value, message):
    fmu = request.getfixturevalue(fmu_name)
    s = raw_slave(fmu)
    s.instantiate()
    s.setupExperiment(startTime=0)
    s.enterInitializationMode()
    with pytest.raises(FMICallException):
        if fmu.vars[var].type == "Real":
            s.setReal([fmu.vr(var)], [value])
        else:
            s.setInteger([fmu.vr(var)], [value])
    assert message in capsys.readouterr().out
    with pytest.raises(FMICallException):
        s.exitInitializationMode()  # the instance stays in the Error state
    s.freeInstance()


def test_nan_input_is_refused(basic, capsys):
    inst = basic.instance("m")
    with pytest.raises(FMICallException):
        inst.set("reward", math.nan)
    assert "reward = nan is not a finite number" in capsys.readouterr().out


def test_wrong_guid_is_refused(basic, capsys):
    s = raw_slave(basic, guid="{12345678-0000-0000-0000-000000000000}")
    with pytest.raises(Exception, match="Failed to instantiate"):
        s.instantiate()
    out = capsys.readouterr().out
    assert "GUID mismatch" in out and basic.md.guid in out


def test_calls_out_of_order_are_errors(basic, capsys):
    s = raw_slave(basic)
    s.instantiate()
    with pytest.raises(FMICallException):
        s.doStep(0.0, 0.1)
    assert "fmi2DoStep: illegal call sequence: not allowed in state Instantiated" in capsys.readouterr().out
    s.freeInstance()
    s = raw_slave(basic)
    s.instantiate()
    with pytest.raises(FMICallException):
        s.exitInitializationMode()
    assert "fmi2ExitInitializationMode: illegal call sequence" in capsys.readouterr().out
    s.freeInstance()


def test_gait_table_drives_each_row_for_t_over_rows(atron_table):
    inst = atron_table.instance("m", seed=3, module_id=2)
    setpoints = [inst.get(f"setpoint[{s + 1}]") for s in range(5)]
    h = 0.05
    commands = []
    for k in range(int(T / h)):
        commands.append(inst.get("command[1]"))
        assert inst.get("mode[1]") == 1
        inst.step(h)
    entries = [inst.get(f"entry[{r + 1},1]") for r in range(5)]
    for k, c in enumerate(commands):
        slot = k * h / (T / 5)
        if abs(slot - round(slot)) < 1e-6:
            continue  # exactly on a row boundary either row is right
        row = min(4, int(slot))
        assert c == pytest.approx(setpoints[entries[row]]), f"t = {k * h:.2f} s, row {row}"


def test_mtran_table_commands_two_actuators(mtran_table):
    inst = mtran_table.instance("m", seed=1, module_id=0)
    assert [inst.get(f"mode[{k}]") for k in (1, 2, 3, 4)] == [1, 1, 0, 0]
    for k in range(400):
        inst.step(0.01)
        if k % 150 == 149:
            inst.set("reward", 0.02)
            inst.set("reward_count", k // 150 + 1)
    assert inst.get("iteration") == 2
    assert {inst.get(f"entry[{r},{a}]") for r in range(1, 6) for a in (1, 2)} <= {0, 1, 2}
    for a in (1, 2):
        assert abs(inst.get(f"command[{a}]")) <= math.radians(30) + 1e-12


def chain(fmu, n=3, **params):
    return [fmu.instance(f"m{i}", module_id=i, seed=5, connectors=2, **params) for i in range(n)]


def exchange(mods):
    """Wires module i's connector 1 to module i+1's connector 2 (a chain)."""
    out = [(m.get("msg_out[1]"), m.get("msg_out[2]")) for m in mods]
    for i, m in enumerate(mods):
        m.set("msg_in[2]", out[i - 1][0] if i > 0 else 0)
        m.set("msg_in[1]", out[i + 1][1] if i + 1 < len(mods) else 0)


def test_reals_read_together_are_the_reals_read_one_by_one(basic):
    """Instance.get_reals (one fmi2GetReal call: the synthetic millipede's
    greedy action) after some learning, and an unknown name refused."""
    from fmu_instances import FmuError
    leg = basic.instance("together", module_id=0, seed=3, period=T, connectors=0)
    try:
        for k in range(6):
            leg.step(T)
            leg.set("reward", 0.01 * (k % 3))
            leg.set("reward_count", k + 1)
        names = ["q[1]", "q[2]", "q[3]"]
        together = leg.get_reals(names)
        assert together == [leg.get(n) for n in names] and len(set(together)) > 1
        with pytest.raises(FmuError, match="no variable named 'q\\[4\\]'"):
            leg.get_reals(["q[1]", "q[4]"])
    finally:
        leg.free()


def test_lost_reward_is_recovered_from_neighbours_without_learning(basic):
    """Module 1 misses every other broadcast: its neighbours' SYNC starts
    its next iteration one step later, and it does not learn from a reward
    it never saw."""
    mods = chain(basic)
    h = 0.05
    steps = int(T / h)
    q = lambda m: [m.get(f"q[{a}]") for a in (1, 2, 3)]
    lost = None
    checked = {"lost": 0, "received": 0}
    for k in range(steps * 6 + 2):
        before = q(mods[1])
        exchange(mods)
        for m in mods:
            m.step(h)
        if lost is not None and k % steps == 0:  # the step after a boundary
            changed = q(mods[1]) != before
            assert changed != lost, f"step {k}: lost={lost} but Q changed={changed}"
            checked["lost" if lost else "received"] += 1
        if (k + 1) % steps == 0 and k < steps * 6:
            it = (k + 1) // steps - 1
            lost = it % 2 == 1
            for i, m in enumerate(mods):
                if not (i == 1 and lost):
                    m.set("reward", 0.01 * (it + 1))
                    m.set("reward_count", it + 1)
        iters = [m.get("iteration") for m in mods]
        assert max(iters) - min(iters) <= 1, f"step {k}: iterations {iters}"
        if k % steps == 2:  # two steps after a boundary everyone agrees again
            assert len(set(iters)) == 1, f"step {k}: iterations {iters}"
    assert [m.get("iteration") for m in mods] == [6, 6, 6]
    assert checked == {"lost": 3, "received": 3}


def test_total_reward_loss_means_no_learning(basic):
    mods = chain(basic)
    first = [m.get("action") for m in mods]
    for k in range(int(5 * T / 0.1)):
        exchange(mods)
        for m in mods:
            m.step(0.1)
    for m, a in zip(mods, first):
        assert [m.get(f"q[{i}]") for i in (1, 2, 3)] == [0.0, 0.0, 0.0]
        assert m.get("action") == a
        assert m.get("iteration") >= 3, "iterations go on by the module's own timeout"


STATE_SCRIPT = textwrap.dedent("""
    import sys, json
    from fmu_instances import ControllerFmu
    mode, path = sys.argv[1], sys.argv[2]
    with ControllerFmu({fmu!r}) as fmu:
        inst = fmu.instance("m", seed=11 if mode == "save" else 99, module_id=4)
        start = 0
        if mode == "save":
            for k in range(30):
                inst.step(7.0); inst.set("reward", 0.001 * ((k * 13) % 7)); inst.set("reward_count", k + 1)
            s = inst.slave.getFMUstate()
            open(path, "wb").write(bytes(inst.slave.serializeFMUstate(s)))
        else:
            s = inst.slave.deSerializeFMUstate(open(path, "rb").read())
            inst.slave.setFMUstate(s)
            inst.time = 30 * 7.0
        actions = []
        for k in range(30, 60):
            inst.step(7.0); actions.append(inst.get("action"))
            inst.set("reward", 0.001 * ((k * 13) % 7)); inst.set("reward_count", k + 1)
        print(json.dumps(actions))
""")


def test_state_restores_in_a_fresh_process(tmp_path):
    script = tmp_path / "state.py"
    script.write_text(STATE_SCRIPT.format(fmu=str(fmu_path("atron_basic"))))
    blob = tmp_path / "state.bin"
    run = lambda mode: subprocess.run([sys.executable, str(script), mode, str(blob)],
                                      capture_output=True, text=True, check=True).stdout
    saved = run("save")
    restored = run("restore")
    assert saved == restored
    assert len(set(eval(saved))) > 1
