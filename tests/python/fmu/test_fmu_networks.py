"""Controller networks in other tools: modules wired connector to connector.

A ring of 2 and of 8 instances runs 100 iterations of scripted reward in
three independent importers: fmpy's SSP simulation and ecos (ecospy), both
loading the package `tools/ssp/make_ssp.py` writes, and FMI4j (JVM), wired
by hand in tests/importers/fmi4j/.../Ring.java.  In ecos and FMI4j only the
first module gets the reward: every other module can only learn the
iteration boundaries from the SYNC words that cross the wires, so they
must keep up with it within a step per hop.  Robot packages (`make ssp`)
are checked against the robot file and run in fmpy.
"""
from __future__ import annotations

import json
import math
import subprocess
import zipfile
from pathlib import Path

import pytest
import yaml

from helpers import ROOT, fmi4j_harness, fmpy_parameter_set, fmu_path
import make_ssp


ITERATIONS = 100
PERIOD = 0.5           # s: 10 ATRON or 50 M-TRAN steps per iteration
SYNC = 1


def _ssp(tmp_path: Path, fmu_id: str, n: int, top_level: bool = True) -> Path:
    out = tmp_path / f"ring{n}-{fmu_id}.ssp"
    args = ["--ring", str(n), "--fmu", str(fmu_path(fmu_id)), "--set", f"period={PERIOD}",
            "--iterations", str(ITERATIONS), "--out", str(out)]
    if not top_level:
        args.append("--no-top-level-inputs")
    assert make_ssp.main(args) == 0
    return out


def _step_size(fmu_id: str) -> float:
    return make_ssp.read_fmu(fmu_path(fmu_id)).default_step


def _scripted_reward(t: float) -> float:
    return 0.01 * math.sin(t)


def _reward_count(t: float) -> int:
    """The reward of iteration k is given from the end of iteration k on,
    with the count k + 1."""
    return int(t / PERIOD + 1e-9)


@pytest.mark.parametrize("n", [2, 8])
def test_ring_in_fmpy_ssp(tmp_path, n):
    from fmpy.ssp.simulation import simulate_ssp
    ssp = _ssp(tmp_path, "atron_basic", n)
    h = _step_size("atron_basic")
    r = simulate_ssp(str(ssp), stop_time=ITERATIONS * PERIOD + h / 2, step_size=h,
                     parameter_set=fmpy_parameter_set(ssp),
                     input={"reward": _scripted_reward, "reward_count": _reward_count})
    names = [f"m{i + 1}" for i in range(n)]
    # fmpy hands a system input to the components one step after it is
    # applied, so the reward of the last iteration, due at the stop time,
    # arrives after the last step: ITERATIONS - 1 boundaries are taken.
    last = ITERATIONS - 1
    for m in names:
        it = r[f"{m}.iteration"]
        assert it[-1] == last, f"{m} ended at iteration {it[-1]}"
        assert set(int(x) for x in r[f"{m}.action"]) <= {0, 1, 2}
    # SYNC words cross every wire: module i+1's msg_in[2] carries what
    # module i sent on msg_out[1], and it is a SYNC of the iteration begun.
    for i, m in enumerate(names):
        nxt = names[(i + 1) % n]
        sent = r[f"{m}.msg_out[1]"]
        got = r[f"{nxt}.msg_in[2]"]
        assert (sent == got).all(), "the SSP wiring did not carry msg_out[1] to the next msg_in[2]"
        words = [int(w) for w in got if w]
        assert len(words) >= last, f"{nxt}.msg_in[2] saw only {len(words)} messages"
        assert all(w >> 24 == SYNC for w in words)
        assert sorted(w & 0xFFFFFF for w in words)[-1] == last


def _run_ecos(ssp: Path, n: int, h: float, reward_all: bool):
    from ecospy import EcosSimulation
    sim = EcosSimulation(ssp_path=str(ssp), step_size=h)
    sim.init(parameter_set=make_ssp.PARAMETER_SET)
    per = round(PERIOD / h)
    names = [f"m{i + 1}" for i in range(n)]
    reached = {m: {} for m in names}
    syncs = {m: 0 for m in names}
    # The last reward reaches the farthest module n // 2 steps after m1.
    for k in range(ITERATIONS * per + 1 + n // 2):
        if k > 0 and k % per == 0:
            for m in (names if reward_all else names[:1]):
                sim.set_real(f"{m}::reward", _scripted_reward(k * h))
                sim.set_integer(f"{m}::reward_count", k // per)
        sim.step()
        for m in names:
            it = sim.get_integer(f"{m}::iteration")
            reached[m].setdefault(it, k)
            for c in (1, 2):
                syncs[m] += sim.get_integer(f"{m}::msg_in[{c}]") >> 24 == SYNC
    sim.terminate()
    return names, reached, syncs


@pytest.mark.parametrize("fmu_id", ["atron_basic", "mtran_gait_table"])
@pytest.mark.parametrize("n", [2, 8])
def test_ring_in_ecos_follows_sync_words(tmp_path, fmu_id, n):
    """Only m1 gets the reward; the rest learn each boundary by SYNC."""
    try:
        import ecospy  # noqa: F401
    except OSError as e:  # its native library needs Debian's libtbb12
        pytest.fail(f"ecospy cannot load its library ({e}): run `make deps`", pytrace=False)
    ssp = _ssp(tmp_path, fmu_id, n, top_level=False)
    h = _step_size(fmu_id)
    names, reached, syncs = _run_ecos(ssp, n, h, reward_all=False)
    hops = n // 2  # farthest module around the ring
    for m in names:
        assert max(reached[m]) == ITERATIONS, f"{m} ended at iteration {max(reached[m])}"
        assert syncs[m] >= ITERATIONS, f"{m} saw {syncs[m]} SYNC words"
        lag = max(reached[m][j] - reached["m1"][j] for j in range(1, ITERATIONS + 1))
        assert 0 <= lag <= hops, f"{m} trailed m1 by {lag} steps: not following SYNC"


@pytest.mark.parametrize("fmu_id", ["atron_basic", "mtran_gait_table"])
@pytest.mark.parametrize("n", [2, 8])
def test_ring_in_fmi4j_follows_sync_words(tmp_path, fmu_id, n):
    java, _, jar = fmi4j_harness()
    run = subprocess.run([java, f"-Djava.io.tmpdir={tmp_path}", "-cp", jar, "gaitlearning.fmi4j.Ring",
                          str(fmu_path(fmu_id)), str(n), str(PERIOD), str(ITERATIONS)],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, f"exit {run.returncode}:\n{run.stdout[-3000:]}\n{run.stderr[-3000:]}"
    rows = [json.loads(line) for line in run.stdout.splitlines() if line.startswith("{")]
    assert [r["instance"] for r in rows] == [f"m{i + 1}" for i in range(n)]
    for r in rows:
        assert r["iteration"] == ITERATIONS, r
        assert r["syncs_in"] >= ITERATIONS, r
        assert 0 <= r["max_lag_steps"] <= n // 2, r


@pytest.mark.parametrize("robot,fmu_id", [("atron-crawler", "atron_basic"),
                                           ("mtran-mini-walker", "mtran_gait_table"),
                                           ("atron-quadrupedal-gt", "atron_gait_table")])
def test_robot_package_follows_the_robot_file(tmp_path, robot, fmu_id):
    from fmpy.ssp.ssd import read_ssd
    out = tmp_path / f"{robot}.ssp"
    assert make_ssp.main(["--robot", str(ROOT / "robots" / f"{robot}.yaml"), "--out", str(out)]) == 0
    with zipfile.ZipFile(out) as z:
        assert sorted(z.namelist()) == ["SystemStructure.ssd", f"resources/{fmu_id}.fmu"]
        assert z.read(f"resources/{fmu_id}.fmu") == fmu_path(fmu_id).read_bytes()
    doc = yaml.safe_load((ROOT / "robots" / f"{robot}.yaml").read_text())
    ssd = read_ssd(str(out))  # validates against the SSP 1.0 schema
    comps = {c.name: c for c in ssd.system.elements}
    assert list(comps) == [m["name"] for m in doc["modules"]]
    for i, m in enumerate(doc["modules"]):
        params = {p.name: p.value for p in comps[m["name"]].parameterBindings[0].parameterValues[0].parameters}
        assert int(params["module_id"]) == i
        assert int(params["connectors"]) == (6 if m["type"] == "mtran" else 8)
        for k, deg in enumerate(m.get("pose", [])):
            assert math.isclose(float(params[f"pose[{k + 1}]"]), math.radians(deg))
    wires = {(c.startElement, c.startConnector, c.endElement, c.endConnector)
             for c in ssd.system.connections if c.startElement}
    expect = set()
    for a, b in doc["connections"]:
        (ma, ca), (mb, cb) = a.rsplit(".", 1), b.rsplit(".", 1)
        expect.add((ma, f"msg_out[{int(ca) + 1}]", mb, f"msg_in[{int(cb) + 1}]"))
        expect.add((mb, f"msg_out[{int(cb) + 1}]", ma, f"msg_in[{int(ca) + 1}]"))
    assert wires == expect
    top = {(c.startConnector, c.endElement) for c in ssd.system.connections if not c.startElement}
    assert top == {(s, m) for s in ("reward", "reward_count") for m in comps}


def test_crawler_package_runs_in_fmpy(tmp_path):
    from fmpy.ssp.simulation import simulate_ssp
    out = tmp_path / "crawler.ssp"
    assert make_ssp.main(["--robot", str(ROOT / "robots" / "atron-crawler.yaml"), "--out", str(out),
                          "--set", f"period={PERIOD}"]) == 0
    h = _step_size("atron_basic")
    r = simulate_ssp(str(out), stop_time=10 * PERIOD + h / 2, step_size=h,
                     parameter_set=fmpy_parameter_set(out),
                     input={"reward": _scripted_reward, "reward_count": _reward_count})
    # x1.7 is cabled to x2.4: x1's msg_out[8] arrives as x2's msg_in[5].
    got = [int(w) for w in r["x2.msg_in[5]"] if w]
    assert got and all(w >> 24 == SYNC for w in got)
    assert (r["x1.msg_out[8]"] == r["x2.msg_in[5]"]).all()
    assert all(r[f"{m}.iteration"][-1] == 9 for m in ("x1", "x2", "y4"))  # as in the ring test


def test_wrong_module_type_is_refused(tmp_path, capsys):
    rc = make_ssp.main(["--robot", str(ROOT / "robots" / "mtran-walker.yaml"),
                        "--fmu", str(fmu_path("atron_basic")), "--out", str(tmp_path / "x.ssp")])
    assert rc == 2
    err = capsys.readouterr().err
    assert "module x1 is of type mtran" in err and "drives atron" in err, err
    assert not (tmp_path / "x.ssp").exists()
