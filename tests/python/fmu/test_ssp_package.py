"""The generated SSP packages against SSP 1.0, and the crawler's package
learning in fmpy's SSP master exactly as sim_host learns.

sim_host runs a real trial (ODE, LCM, the FMUs); its log holds every
reward it broadcast and every module's action per iteration.  The same
rewards, scripted, drive the package in fmpy.ssp, and every module must
play the same action in every iteration."""
from __future__ import annotations

import math
import re
import subprocess
from pathlib import Path

import pytest
from lxml import etree

from helpers import ROOT, fmpy_parameter_set, fmu_path, ssd_of, ssd_schema
import lcm_log
import make_ssp

SIM_HOST = ROOT / "build" / "bin" / "sim_host"


# One package per shipped FMU (on a robot of its module type) and the rings.
PACKAGES = [("robot", "atron-crawler", None), ("robot", "atron-quadrupedal-gt", None),
            ("robot", "mtran-walker", None), ("robot", "atron-crawler", "atron_cpg_continuous"),
            ("robot", "atron-quadrupedal-gt", "atron_cpg_limited"), ("robot", "mtran-walker", "mtran_cpg"),
            ("ring", "3", "atron_basic"), ("ring", "2", "atron_gait_table")]


def _package(tmp_path: Path, kind: str, what: str, fmu: str | None, *extra: str) -> Path:
    out = tmp_path / f"{what}-{fmu or 'default'}.ssp"
    args = ["--out", str(out), *extra]
    args += ["--robot", str(ROOT / "robots" / f"{what}.yaml")] if kind == "robot" else ["--ring", what]
    if fmu:
        args += ["--fmu", str(fmu_path(fmu))]
    assert make_ssp.main(args) == 0
    return out


@pytest.mark.parametrize("kind,what,fmu", PACKAGES)
def test_every_package_is_valid_ssp_1_0_with_its_units_and_enumerations(tmp_path, kind, what, fmu):
    ssp = _package(tmp_path, kind, what, fmu)
    doc = etree.fromstring(ssd_of(ssp))
    schema = ssd_schema()
    assert schema.validate(doc), schema.error_log
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
          "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}
    # Every unit used is defined (SSP 1.0, 5.3.3), and nothing else.
    used = {e.get("unit") for e in doc.iterfind(".//ssc:Real", ns) if e.get("unit")}
    defined = {u.get("name") for u in doc.iterfind("ssd:Units/ssc:Unit", ns)}
    assert used and used == defined, (used, defined)
    # Every enumeration a connector names is defined, with the FMU's items.
    used_enums = {e.get("name") for e in doc.iterfind(".//ssd:Connector/ssc:Enumeration", ns)}
    enums = {e.get("name"): {i.get("name"): int(i.get("value")) for i in e.iterfind("ssc:Item", ns)}
             for e in doc.iterfind("ssd:Enumerations/ssc:Enumeration", ns)}
    assert used_enums and used_enums == set(enums)
    info = make_ssp.read_fmu(fmu_path(fmu) if fmu else make_ssp.ROOT / "build" / "fmus" /
                             f"{make_ssp.DEFAULT_FMU[_robot_type(what)]}.fmu")
    for name, items in enums.items():
        assert items == dict(info.enums[name])
    # A connector's type is the FMU variable's: Enumerations as such.
    for comp in doc.iterfind(".//ssd:Component", ns):
        for c in comp.iterfind("ssd:Connectors/ssd:Connector", ns):
            var = info.variables[c.get("name")]
            typ = etree.QName(c[0]).localname
            assert typ == next(t.tag for t in var if t.tag in ("Real", "Integer", "Enumeration")), c.get("name")
    # Names of the system and the elements are identifiers.
    names = [doc.get("name")] + [e.get("name") for e in doc.iterfind(".//ssd:System", ns)]
    names += [e.get("name") for e in doc.iterfind(".//ssd:Component", ns)]
    for n in names:
        assert re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", n), n
    # Every input starts at 0, "nothing yet": system connectors in the
    # system's startValues, component inputs in their initialValues.
    def starts(el):
        return {p.get("name"): p[0].get("value")
                for p in el.iterfind("ssd:ParameterBindings/ssd:ParameterBinding/ssd:ParameterValues/"
                                     "ssv:ParameterSet/ssv:Parameters/ssv:Parameter", ns)}
    system = doc.find("ssd:System", ns)
    assert starts(system) == {"reward": "0.0", "reward_count": "0"}
    for comp in doc.iterfind(".//ssd:Component", ns):
        values = starts(comp)
        for c in comp.iterfind("ssd:Connectors/ssd:Connector[@kind='input']", ns):
            assert float(values[c.get("name")]) == 0, c.get("name")


def _robot_type(robot: str) -> str:
    return {"atron-crawler": "atron", "atron-quadrupedal-gt": "atron-limited",
            "mtran-walker": "mtran"}[robot]


def test_names_are_mapped_to_identifiers_and_clashes_refused():
    assert make_ssp.identifier("atron-crawler") == "atron_crawler"
    assert make_ssp.identifier("3leg.x") == "_3leg_x"
    net = make_ssp.Network("r", [make_ssp.Module("a-1", "atron", 2), make_ssp.Module("a_1", "atron", 2)], [])
    with pytest.raises(make_ssp.SspError, match="both map to the SSP identifier a_1"):
        make_ssp.check_names(net, "r.yaml")


def test_an_enumeration_parameter_is_written_by_item_name(tmp_path):
    ssp = _package(tmp_path, "ring", "2", "atron_basic", "--set", "strategy=2")
    assert b'<ssv:Parameter name="strategy"><ssv:Enumeration value="random"/>' in ssd_of(ssp)
    out = tmp_path / "bad.ssp"
    assert make_ssp.main(["--ring", "2", "--fmu", str(fmu_path("atron_basic")), "--set", "strategy=7",
                          "--out", str(out)]) == 2
    assert not out.exists()


def test_a_zero_reward_count_from_fmpy_is_no_reward(tmp_path):
    """fmpy's master hands every input 0 before the first step: iteration 0
    must still be iteration 0 (it read 1 while 0 meant "iteration 0 ended")."""
    from fmpy.ssp.simulation import simulate_ssp
    ssp = _package(tmp_path, "robot", "atron-crawler", None)
    r = simulate_ssp(str(ssp), stop_time=0.1, step_size=0.05, input={"reward_count": lambda t: 0})
    assert list(r["x1.iteration"]) == [0, 0]


def _sim_host_trial(tmp_path: Path, iterations: int, seed: int) -> tuple[list[float], dict]:
    """A real crawler trial: the rewards it broadcast and each module's
    action per iteration."""
    exp = tmp_path / "exp.yaml"
    exp.write_text(f"robot: {ROOT / 'robots' / 'atron-crawler.yaml'}\n"
                   f"fmu: {fmu_path('atron_basic')}\nprofile: ussr\nperiod: 7.0\ncomm_step: 0.05\n"
                   f"iterations: {iterations}\ncontroller: {{alpha: 0.1, epsilon: 0.2}}\n")
    run = subprocess.run([str(SIM_HOST), "--experiment", str(exp), "--seed", str(seed), "--out",
                          str(tmp_path / "run"), "--quiet"], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    rewards: list[float] = []
    actions: dict[tuple[int, int], int] = {}
    for _, ch, m in lcm_log.events(tmp_path / "run" / "run.lcmlog", channels={"REWARD", "LEARNER"}):
        if ch == "REWARD":
            assert m.iteration == len(rewards) and all(m.received)
            rewards.append(m.reward)
        else:
            actions[(m.module, m.iteration)] = m.choice[0]
    return rewards, actions


def test_the_crawler_package_learns_in_fmpy_as_in_sim_host(tmp_path):
    from fmpy.ssp.simulation import simulate_ssp
    n, seed, T, h = 40, 11, 7.0, 0.05
    rewards, expected = _sim_host_trial(tmp_path, n, seed)
    ssp = _package(tmp_path, "robot", "atron-crawler", None, "--seed", str(seed))
    names = [m.name for m in make_ssp.robot_network(ROOT / "robots" / "atron-crawler.yaml", SIM_HOST).modules]

    def count(t: float) -> int:  # rewards broadcast by time t
        return min(n, math.floor(t / T + 1e-9))

    r = simulate_ssp(str(ssp), stop_time=(n + 1) * T, step_size=h, parameter_set=fmpy_parameter_set(ssp),
                     input={"reward_count": count, "reward": lambda t: rewards[count(t) - 1] if count(t) else 0.0})
    got: dict[tuple[int, int], int] = {}
    for i, name in enumerate(names):
        for it, action in zip(r[f"{make_ssp.identifier(name)}.iteration"], r[f"{make_ssp.identifier(name)}.action"]):
            got.setdefault((i, int(it)), int(action))
    keys = sorted(expected)
    assert len(keys) == len(names) * n
    mismatches = [(k, expected[k], got.get(k)) for k in keys if got.get(k) != expected[k]]
    assert not mismatches, f"{len(mismatches)} of {len(keys)} (module, iteration) differ: {mismatches[:5]}"
    # The trial did learn something to compare: more than one action played.
    assert len({expected[k] for k in keys}) > 1
