"""The declared interface of each FMU against what its binary does.

- Dependencies: every output's `dependencies` is empty (no input changes an
  output before the next fmi2DoStep), and every initial unknown's lists
  exactly the knowns that change it, both measured on the binary by
  perturbing each known (the rule of controller_fmu/fmi/fmu_deps.h,
  repeated here in Python against the .so through fmpy).
- Ranges: each parameter and input accepts exactly its declared [min, max]
  (its bounds and its enumeration items) and refuses the nearest value
  outside, all derived from the modelDescription.xml the variable table
  generated.
- Long steps, metadata and the documentation shipped in the archive.
- The shipped sources build against the FMI 2.0.0 headers as well as 2.0.1+.
"""
from __future__ import annotations

import math
import shutil
import subprocess
import sys
import zipfile
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

from helpers import FMU_IDS, ROOT, fmu_path

INT32_MIN, INT32_MAX = -2**31, 2**31 - 1
DBL_MAX = sys.float_info.max
DEPS_BASES, DEPS_SEED = 8, 1  # controller_fmu/fmi/fmu_deps.h
MASK64 = (1 << 64) - 1


class Binary:
    """One FMU's description and one reusable instance of its binary."""

    def __init__(self, fmu_id: str, tmp: Path):
        self.path = fmu_path(fmu_id)
        self.md = read_model_description(str(self.path))
        self.dir = extract(str(self.path), unzipdir=str(tmp / fmu_id))
        self.vars = sorted(self.md.modelVariables, key=lambda v: v.valueReference)
        assert [v.valueReference for v in self.vars] == list(range(len(self.vars)))
        self.knowns = [v for v in self.vars if v.causality in ("parameter", "input")]
        self.outputs = [v for v in self.vars if v.causality == "output"]
        self.log: list[str] = []
        self.slave = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                               modelIdentifier=self.md.coSimulation.modelIdentifier,
                               instanceName="probe")
        self.slave.instantiate(callbacks=None)
        self.fresh = True

    def restart(self) -> None:
        if not self.fresh:
            self.slave.reset()
        self.fresh = False
        self.slave.setupExperiment(startTime=0.0)

    def set(self, v, x) -> None:
        if v.type == "Real":
            self.slave.setReal([v.valueReference], [float(x)])
        else:
            self.slave.setInteger([v.valueReference], [int(x)])

    def outputs_now(self) -> tuple:
        ints = [v.valueReference for v in self.outputs if v.type != "Real"]
        reals = [v.valueReference for v in self.outputs if v.type == "Real"]
        return tuple(self.slave.getInteger(ints)) + tuple(self.slave.getReal(reals))

    def output_order(self) -> list:
        return [v for v in self.outputs if v.type != "Real"] + [v for v in self.outputs if v.type == "Real"]

    def close(self) -> None:
        self.slave.freeInstance()


@pytest.fixture(params=FMU_IDS)
def binary(request, tmp_path):
    b = Binary(request.param, tmp_path)
    yield b
    b.close()
    shutil.rmtree(b.dir, ignore_errors=True)


def bounds(v) -> tuple[float, float]:
    integer = v.type != "Real"
    if v.type == "Enumeration":
        lo = 0 if v.min is None else int(v.min)
        hi = len(v.declaredType.items) - 1 if v.max is None else int(v.max)
        return lo, hi
    lo = float(v.min) if v.min is not None else (INT32_MIN if integer else -DBL_MAX)
    hi = float(v.max) if v.max is not None else (INT32_MAX if integer else DBL_MAX)
    return lo, hi


def start(v) -> float:
    return float(v.start)


def candidates(v) -> list[float]:
    """fmu_deps.c's candidate values of a known, in the same order."""
    lo, hi = bounds(v)
    s = start(v)
    integer = v.type != "Real"
    mid = math.floor((lo + hi) / 2) if integer else (lo + hi) / 2
    raw = [lo, hi, mid, s + 1, s - 1, s + 2] + ([] if integer else [s + 0.5])
    out: list[float] = []
    for x in raw:
        if x == s or x in out or not (lo <= x <= hi) or (integer and x != math.floor(x)):
            continue
        out.append(x)
    return out


def lcg(state: list[int]) -> int:
    state[0] = (state[0] * 6364136223846793005 + 1442695040888963407) & MASK64
    return state[0] >> 33


def initial_outputs(b: Binary, values: dict[int, float]):
    """Initial outputs with these knowns set, or None if the FMU refuses them."""
    b.restart()
    try:
        for vr, x in values.items():
            b.set(b.vars[vr], x)
        b.slave.enterInitializationMode()
        b.slave.exitInitializationMode()
    except FMICallException:
        return None
    return b.outputs_now()


def measured_initial_dependencies(b: Binary) -> dict[int, set[int]]:
    rng = [DEPS_SEED]
    deps: dict[int, set[int]] = {v.valueReference: set() for v in b.outputs}
    order = b.output_order()
    for base_no in range(DEPS_BASES + 1):
        base: dict[int, float] = {}
        if base_no > 0:
            for v in b.knowns:
                c = candidates(v)
                pick = lcg(rng) % (len(c) + 1)
                if pick:
                    base[v.valueReference] = c[pick - 1]
        ref = initial_outputs(b, base)
        if ref is None:
            continue
        for v in b.knowns:
            here = base.get(v.valueReference, start(v))
            for x in candidates(v):
                if x == here:
                    continue
                got = initial_outputs(b, {**base, v.valueReference: x})
                if got is None:
                    continue
                for out, r, g in zip(order, ref, got):
                    if r != g:
                        deps[out.valueReference].add(v.valueReference)
    return deps


def declared(b: Binary, which: str) -> dict[int, set[int]]:
    unknowns = getattr(b.md, which)
    out = {}
    for u in unknowns:
        assert u.dependencies is not None, f"{u.variable.name}: no dependencies attribute in {which}"
        out[u.variable.valueReference] = {d.valueReference for d in u.dependencies}
    return out


def test_initial_unknowns_declare_exactly_the_measured_dependencies(binary):
    measured = measured_initial_dependencies(binary)
    decl = declared(binary, "initialUnknowns")
    assert sorted(decl) == sorted(measured)
    for vr in decl:
        name = binary.vars[vr].name
        assert decl[vr] == measured[vr], (
            f"{name}: declared {sorted(binary.vars[k].name for k in decl[vr])}, measured "
            f"{sorted(binary.vars[k].name for k in measured[vr])}")
    # Not vacuous: some initial outputs do depend on knowns.
    assert any(measured.values())


def test_outputs_depend_on_no_input_before_a_step(binary):
    assert all(d == set() for d in declared(binary, "outputs").values())
    s = binary.slave
    binary.restart()
    s.enterInitializationMode()
    s.exitInitializationMode()
    h = float(binary.md.defaultExperiment.stepSize)
    t = 0.0
    for _ in range(30):
        s.doStep(t, h)
        t += h
    state = s.getFMUstate()
    inputs = [v for v in binary.knowns if v.causality == "input"]
    before = binary.outputs_now()
    s.doStep(t, h)
    after_plain = binary.outputs_now()
    changed_after_step = set()
    for v in inputs:
        # A SYNC word for an iteration ahead: the one message that acts.
        sync = [(1 << 24) | 5] if v.name.startswith("msg_in[") else []
        for x in candidates(v) + sync:
            s.setFMUstate(state)
            binary.set(v, x)
            assert binary.outputs_now() == before, f"setting {v.name} = {x} changed an output at once"
            s.doStep(t, h)
            if binary.outputs_now() != after_plain:
                changed_after_step.add(v.name)
    s.freeFMUstate(state)
    # ... but they do act through the step, so the test can fail.
    assert "reward_count" in changed_after_step
    assert any(n.startswith("msg_in[") for n in changed_after_step)


def _refused(b: Binary, v, x) -> bool:
    b.restart()
    try:
        b.set(v, x)
    except FMICallException:
        return True
    return False


def test_declared_ranges_are_exactly_what_is_accepted(binary):
    checked = 0
    for v in binary.knowns:
        lo, hi = bounds(v)
        integer = v.type != "Real"
        for x in (lo, hi):
            binary.restart()
            binary.set(v, x)  # accepted on set ...
            binary.slave.enterInitializationMode()
            binary.slave.exitInitializationMode()  # ... and by the model's own checks
        outside = []
        if integer:
            outside += [lo - 1] if lo > INT32_MIN else []
            outside += [hi + 1] if hi < INT32_MAX else []
        else:
            outside += [np.nextafter(lo, -np.inf)] if lo > -DBL_MAX else []
            outside += [np.nextafter(hi, np.inf)] if hi < DBL_MAX else []
            outside += [math.nan, math.inf, -math.inf]
        for x in outside:
            assert _refused(binary, v, x), f"{v.name} = {x!r} is outside [{lo}, {hi}] but accepted"
            checked += 1
    assert checked > len(binary.knowns)


def test_enumerations_name_every_value():
    for fmu_id in FMU_IDS:
        md = read_model_description(str(fmu_path(fmu_id)))
        enums = {v.name: v for v in md.modelVariables if v.type == "Enumeration"}
        assert "strategy" in enums
        for v in enums.values():
            items = v.declaredType.items
            assert [int(i.value) for i in items] == list(range(len(items)))
        if fmu_id == "atron_basic":
            assert [i.name for i in enums["action"].declaredType.items] == \
                ["HomeStop", "RightRotate", "LeftRotate"]
            assert [i.name for i in enums["strategy"].declaredType.items] == ["paper", "ase", "random"]
        elif "cpg" in fmu_id:
            assert [i.name for i in enums["strategy"].declaredType.items] == ["hill", "spsa"]
            assert [i.name for i in enums["drive"].declaredType.items] == ["velocity", "position"]
            assert all(v.name in enums for v in md.modelVariables if v.name.startswith("mode["))
        else:
            assert len(enums["strategy"].declaredType.items) == 4
            assert all(v.name in enums for v in md.modelVariables if v.name.startswith("mode["))


class _Elements(HTMLParser):
    """The elements left open, and the end tags that close none, of an HTML page."""
    VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source", "track", "wbr"}

    def __init__(self):
        super().__init__()
        self.open, self.stray = [], []

    def handle_starttag(self, tag, attrs):
        if tag not in self.VOID:
            self.open.append(tag)

    def handle_endtag(self, tag):
        if self.open and self.open[-1] == tag:
            self.open.pop()
        else:
            self.stray.append(tag)


def test_metadata_stop_time_units_and_documentation():
    for fmu_id in FMU_IDS:
        path = fmu_path(fmu_id)
        md = read_model_description(str(path))
        assert md.version and md.author and md.license
        de = md.defaultExperiment
        period = next(float(v.start) for v in md.modelVariables if v.name == "period")
        assert float(de.stopTime) == pytest.approx(20 * period), "20 iterations by default"
        used_units = {v.unit for v in md.modelVariables if v.unit} | \
            {v.displayUnit for v in md.modelVariables if v.displayUnit}
        declared_units = {u.name for u in md.unitDefinitions} | \
            {d.name for u in md.unitDefinitions for d in u.displayUnits}
        assert used_units == declared_units, "every declared unit and display unit is used"
        with zipfile.ZipFile(path) as z:
            html = z.read("documentation/index.html").decode()
        for v in md.modelVariables:
            base = v.name.split("[")[0]
            assert f"<code>{base}" in html, f"{base} missing from documentation/index.html"
        assert md.guid in html
        page = _Elements()
        page.feed(html)
        page.close()
        assert (page.open, page.stray) == ([], []), f"{fmu_id}: documentation/index.html is not complete HTML"
        if "gait_table" in fmu_id:
            entry = next(v for v in md.modelVariables if v.name == "entry[1,1]")
            assert "0-based" in entry.description and int(entry.min) == -1


def test_unused_gait_table_entries_read_minus_one(tmp_path):
    b = Binary("mtran_gait_table", tmp_path)
    b.restart()
    b.slave.enterInitializationMode()
    b.slave.exitInitializationMode()
    by_name = {v.name: v for v in b.vars}
    rows, acts = 5, 2
    for r in range(1, 9):
        for k in range(1, 5):
            (x,) = b.slave.getInteger([by_name[f"entry[{r},{k}]"].valueReference])
            if r <= rows and k <= acts:
                assert 0 <= x < 3
            else:
                assert x == -1, f"entry[{r},{k}] = {x}"
    b.close()


def test_a_step_longer_than_an_iteration_takes_every_boundary(tmp_path):
    b = Binary("atron_basic", tmp_path)
    b.restart()
    b.slave.enterInitializationMode()
    b.slave.exitInitializationMode()
    it = next(v for v in b.vars if v.name == "iteration").valueReference
    T = 7.0
    seen, t = [], 0.0
    for _ in range(4):
        b.slave.doStep(t, 4.3 * T)
        t += 4.3 * T
        seen.append(b.slave.getInteger([it])[0])
    # No reward: every boundary is a timeout after T * 1.2, placed at k T,
    # taken by the end of the step it falls in (4.3 T: four of them).
    assert seen == [4, 8, 12, 16], seen
    b.close()


def test_a_step_longer_than_a_gait_table_row_is_discarded(tmp_path):
    b = Binary("atron_gait_table", tmp_path)
    b.restart()
    b.slave.enterInitializationMode()
    b.slave.exitInitializationMode()
    row = 7.0 / 5
    b.slave.doStep(0.0, row)  # exactly one row is fine
    with pytest.raises(FMICallException) as e:
        b.slave.doStep(row, row * 1.01)
    assert e.value.status == 2, "fmi2Discard"
    t = b.slave.getRealStatus(2)  # fmi2LastSuccessfulTime: the long step did not happen
    assert t == pytest.approx(row)
    b.close()


def _shipped_sources(fmu_id: str, dest: Path) -> Path:
    with zipfile.ZipFile(fmu_path(fmu_id)) as z:
        for n in z.namelist():
            if n.startswith("sources/") and not n.endswith("/"):
                z.extract(n, dest)
    return dest / "sources"


@pytest.mark.parametrize("headers", ["2.0.0", "fmpy"])
@pytest.mark.parametrize("fmu_id", FMU_IDS)
def test_shipped_sources_build_against_fmi_headers(tmp_path, fmu_id, headers):
    import fmpy
    inc = (ROOT / "tests" / "fmi_headers" / "2.0.0" if headers == "2.0.0"
           else Path(fmpy.__file__).parent / "c-code")
    src = _shipped_sources(fmu_id, tmp_path)
    so = tmp_path / f"{fmu_id}.so"
    cmd = ["gcc", "-std=c99", "-Wall", "-Wextra", "-Werror", "-Wpedantic", "-fPIC", "-shared",
           "-fvisibility=hidden", f"-I{src}", f"-I{inc}", "-o", str(so),
           *sorted(str(p) for p in src.glob("*.c")), "-lm"]
    build = subprocess.run(cmd, capture_output=True, text=True)
    assert build.returncode == 0, f"{' '.join(cmd)}\n{build.stderr}"
    nm = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True, text=True, check=True)
    exported = {line.split()[-1] for line in nm.stdout.splitlines()}
    assert len({s for s in exported if s.startswith("fmi2")}) == 34
    # The binary built against these headers runs: swap it into the FMU.
    unz = Path(extract(str(fmu_path(fmu_id)), unzipdir=str(tmp_path / "fmu")))
    shutil.copy(so, unz / "binaries" / "linux64" / f"{fmu_id}.so")
    res = simulate_fmu(str(unz), stop_time=1.0)
    assert len(res) > 1
