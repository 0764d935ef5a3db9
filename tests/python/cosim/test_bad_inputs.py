"""The bad-input corpus (tests/bad_inputs/manifest.toml): every malformed,
truncated, out-of-range or tampered robot file, experiment, run log and FMU
archive, and every bad command line, gets exactly its expected error from the
real sim_host, a non-zero exit, and leaves no result file behind."""
from __future__ import annotations

import hashlib
import random
import re
import signal
import subprocess
import time
import tomllib
import zipfile
from pathlib import Path

import pytest

from helpers import ROOT, SIM_HOST
import bad_input_recipes as recipes
import run_data

CORPUS = ROOT / "tests" / "bad_inputs"
MANIFEST = tomllib.loads((CORPUS / "manifest.toml").read_text())


def run(*args, timeout=120) -> subprocess.CompletedProcess:
    return subprocess.run([str(SIM_HOST), *map(str, args)], cwd=ROOT, capture_output=True,
                          text=True, timeout=timeout)


def expected(case: dict, **fields) -> str:
    msg = case["error"]
    for k, v in fields.items():
        msg = msg.replace("{" + k + "}", str(v))
    return msg


def guid(fmu: Path) -> str:
    xml = zipfile.ZipFile(fmu).read("modelDescription.xml").decode()
    return re.search(r'guid="([^"]+)"', xml).group(1)


def assert_refused(r, case, message, out: Path | None = None):
    assert r.returncode == case.get("exit", 1), r.stdout + r.stderr
    assert r.stderr.strip() == message
    if out is not None:
        assert not out.exists() or not any(out.iterdir()), f"results written: {list(out.iterdir())}"


def sha256_12(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()[:12]


def cosim(tmp_path: Path, robot: str, fmu: str):
    exp = tmp_path / "exp.yaml"
    exp.write_text("iterations: 2\n")  # paths in it would be relative to tmp_path
    out = tmp_path / "out"
    return run("--experiment", exp, "--robot", robot, "--fmu", fmu, "--out", out, "--quiet"), out


def ids(kind):
    return [c.get("file", c.get("recipe")) for c in MANIFEST[kind]]


def test_the_corpus_is_complete():
    committed = {str(p.relative_to(ROOT)) for p in CORPUS.glob("*/*") if p.suffix == ".yaml"}
    listed = {c["file"] for kind in ("robot", "experiment", "sequence") for c in MANIFEST[kind]}
    assert committed == listed, "every committed bad input has exactly one manifest entry"
    assert set(ids("log")) == set(recipes.LOG_RECIPES) and set(ids("fmu")) == set(recipes.FMU_RECIPES)
    assert sum(len(MANIFEST[k]) for k in ("robot", "experiment", "log", "fmu")) >= 40


@pytest.mark.parametrize("case", MANIFEST["robot"], ids=ids("robot"))
def test_bad_robot_file(tmp_path, case):
    msg = expected(case, file=case["file"])
    assert_refused(run("--check", case["file"]), case, f"sim_host: error: {msg}")
    r, out = cosim(tmp_path, case["file"], "build/fmus/atron_basic.fmu")
    assert_refused(r, case, f"sim_host: error: {msg}", out)


@pytest.mark.parametrize("case", MANIFEST["sequence"], ids=ids("sequence"))
def test_bad_sequence_file(tmp_path, case):
    # Experiment paths are relative to the experiment file: it goes in build/,
    # so the messages name the checkout-relative paths.
    exp = ROOT / "build" / f"bad-sequence-{Path(case['file']).stem}.yaml"
    exp.write_text("robot: ../robots/atron-crawler.yaml\nfmu: fmus/atron_basic.fmu\n"
                   f"iterations: 2\nevents:\n  - {{iteration: 1, sequence: ../{case['file']}}}\n")
    out = tmp_path / "out"
    try:
        r = run("--experiment", exp, "--out", out, "--quiet")
    finally:
        exp.unlink()
    r.stderr = r.stderr.replace(f"{ROOT}/", "")  # the sequence's path is resolved to an absolute one
    assert_refused(r, case, f"sim_host: error: {expected(case, file=case['file'])}", out)


@pytest.mark.parametrize("case", MANIFEST["experiment"], ids=ids("experiment"))
def test_bad_experiment_file(tmp_path, case):
    out = tmp_path / "out"
    r = run("--experiment", case["file"], "--out", out, "--quiet")
    first = r.stderr.splitlines()[0] if r.stderr else ""
    assert r.returncode == case.get("exit", 1), r.stderr
    assert first == f"sim_host: error: {expected(case, file=case['file'])}"
    assert not out.exists() or not any(out.iterdir())


@pytest.fixture(scope="module")
def base_log(tmp_path_factory) -> Path:
    """A real two-iteration crawler run: the source of the damaged logs."""
    tmp = tmp_path_factory.mktemp("base")
    exp = tmp / "exp.yaml"
    exp.write_text(f"robot: {ROOT / 'robots/atron-crawler.yaml'}\nfmu: {ROOT / 'build/fmus/atron_basic.fmu'}\n"
                   "iterations: 2\nposes_every: 0\n")
    r = run("--experiment", exp, "--out", tmp / "run", "--quiet")
    assert r.returncode == 0, r.stderr
    return tmp / "run" / "run.lcmlog"


@pytest.mark.parametrize("case", MANIFEST["log"], ids=ids("log"))
def test_bad_log(tmp_path, base_log, case):
    data, fields = recipes.LOG_RECIPES[case["recipe"]](base_log.read_bytes(), recipes.events(base_log))
    log = tmp_path / f"{case['recipe']}.lcmlog"
    log.write_bytes(data)
    fields.update(file=log, guid=guid(ROOT / "build/fmus/atron_basic.fmu"),
                  other_guid=guid(ROOT / "build/fmus/atron_gait_table.fmu"), root=ROOT,
                  sha=sha256_12(ROOT / "build/fmus/atron_basic.fmu"),
                  other_sha=sha256_12(ROOT / "build/fmus/atron_gait_table.fmu"))
    r = run("--replay", log)
    assert_refused(r, case, f"sim_host: error: {expected(case, **fields)}")
    assert [p.name for p in tmp_path.iterdir()] == [log.name], "replay wrote files"


@pytest.fixture(scope="module")
def posed_log(tmp_path_factory) -> Path:
    """A real two-iteration crawler run with POSES (every 0.5 s)."""
    tmp = tmp_path_factory.mktemp("posed")
    exp = tmp / "exp.yaml"
    exp.write_text(f"robot: {ROOT / 'robots/atron-crawler.yaml'}\nfmu: {ROOT / 'build/fmus/atron_basic.fmu'}\n"
                   "iterations: 2\nposes_every: 0.5\n")
    r = run("--experiment", exp, "--out", tmp / "run", "--quiet")
    assert r.returncode == 0, r.stderr
    return tmp / "run" / "run.lcmlog"


def readers_refuse(log: Path, message: str) -> None:
    """sim_host --replay, tools/lcm_log.py and the viewer's reader all give
    `message` for the log."""
    r = run("--replay", log)
    assert r.returncode == 1 and r.stderr.strip() == f"sim_host: error: {message}"
    with pytest.raises(recipes.lcm_log.LogError) as e:
        list(recipes.lcm_log.events(log))
    assert str(e.value) == message
    with pytest.raises(recipes.lcm_log.LogError) as e:
        run_data.read(log)
    assert str(e.value) == message


def test_every_bit_flip_in_poses_and_joints_is_found(tmp_path, posed_log):
    """Issue 31 item 8: 12 of 20 single-bit flips in POSES/JOINTS replayed as
    "no divergence" before logs had checksums. 20 flips at seeded random bits
    of those messages' bytes (their type hash included): each is named, with
    its event, byte and the CHECKSUM that caught it, by all three readers."""
    raw, src = posed_log.read_bytes(), recipes.events(posed_log)
    targets = [k for k, e in enumerate(src) if e[2] in ("POSES", "JOINTS")]
    assert {src[k][2] for k in targets} == {"POSES", "JOINTS"}
    rng = random.Random(31)
    for i in range(20):
        k = rng.choice(targets)
        at = recipes.offset(src, k)
        data_at = at + 28 + len(src[k][2])
        log = tmp_path / f"flip-{i}.lcmlog"
        log.write_bytes(recipes.flip(raw, 8 * data_at + rng.randrange(8 * len(src[k][3]))))
        readers_refuse(log, f"{log}: event {k} at byte {at} (channel {src[k][2]}) does not match its "
                            f"checksum in event {recipes._check_of(src, k)}: the log is corrupt "
                            "(fix: use an intact copy of the log, or run the experiment again)")


def test_a_log_cut_at_an_event_boundary_is_truncated_for_every_reader(tmp_path, posed_log):
    """Cut after a CHECKSUM in the middle and just before the closing one:
    truncated, not a shorter run; the viewer may still show such a log when
    asked to (on_cut), saying how many events are unchecked."""
    raw, src = posed_log.read_bytes(), recipes.events(posed_log)
    checks = [k for k, e in enumerate(src) if e[2] == "CHECKSUM"]
    for k in (checks[len(checks) // 2], len(src) - 2):
        log = tmp_path / f"cut-{k}.lcmlog"
        size = recipes.offset(src, k + 1)
        log.write_bytes(raw[:size])
        readers_refuse(log, f"{log}: the log ends after event {k} ({size} bytes) without the CHECKSUM "
                            "that closes a finished log: the log is truncated (fix: use a complete run.lcmlog)")
        cuts = []
        got = list(recipes.lcm_log.events(log, on_cut=cuts.append))
        assert len(got) == k + 1 and len(cuts) == 1 and "unchecked" in cuts[0], cuts


def test_a_log_of_format_1_is_refused_by_every_reader(tmp_path, posed_log):
    src = recipes.events(posed_log)
    log = tmp_path / "format-1.lcmlog"
    log.write_bytes(recipes.pack([e for e in src if e[2] != "CHECKSUM"]))
    readers_refuse(log, f"{log}: no CHECKSUM in the first 64 events: a log of format 1, written before "
                        "sim_host checked its logs, or not written by sim_host (fix: run the experiment "
                        "again with this sim_host, which writes format 2)")


@pytest.mark.parametrize("case", MANIFEST["fmu"], ids=ids("fmu"))
def test_tampered_fmu(tmp_path, case):
    fmu = tmp_path / f"{case['recipe']}.fmu"
    recipes.FMU_RECIPES[case["recipe"]](fmu)
    msg = f"sim_host: error: {expected(case, file=fmu, guid=guid(recipes.SOURCE_FMU))}"
    r, out = cosim(tmp_path, "robots/atron-crawler.yaml", fmu)
    assert_refused(r, case, msg, out)
    check = run("--check-fmu", fmu)
    if case.get("inspect_ok"):
        assert check.returncode == 0 and check.stdout.startswith(f"ok: {fmu}: ")
    else:
        assert_refused(check, case, msg)


@pytest.fixture(scope="module")
def usage() -> str:
    r = run("--help")
    assert r.returncode == 0 and r.stdout.startswith("usage: sim_host ") and not r.stderr
    return r.stdout


def test_a_profile_for_another_module_type_is_refused_in_physics_only():
    """An M-TRAN profile on an ATRON robot ran before (at the wrong dt and
    friction); now refused, naming both, before anything runs."""
    r = run("--physics-only", "--robot", "robots/atron-crawler.yaml", "--gait",
            "robots/gaits/hold.yaml", "--duration", "1", "--profile", "ussr-mtran")
    assert r.returncode == 1 and not r.stdout, r.stderr
    assert r.stderr == ("sim_host: error: robots/atron-crawler.yaml: --profile ussr-mtran is made for "
                        "M-TRAN robots, but atron-crawler is made of atron modules (fix: use a "
                        "profile for them, e.g. ussr-asran, or leave --profile out)\n")


@pytest.mark.parametrize("case", MANIFEST["command_line"], ids=lambda c: " ".join(c["args"]))
def test_bad_command_line(usage, case):
    """One message, then the usage, both on stderr; exit 2."""
    r = run(*case["args"])
    assert r.returncode == 2, r.stderr
    assert r.stderr == f"sim_host: {case['error']}\n{usage}" and not r.stdout


@pytest.mark.parametrize("log", sorted((ROOT / "tests/fuzz/regressions/fuzz_lcm_log").glob("*")),
                         ids=lambda p: p.name)
def test_fuzzer_findings_are_refused_cleanly(log):
    """Logs the fuzzer found a bug with (tests/fuzz/regressions): a clear error,
    and under the sanitiser build no leak or overflow."""
    r = run("--replay", log)
    assert r.returncode == 1 and r.stderr.startswith(f"sim_host: error: {log}: "), r.stderr


FAULT_FMU = ROOT / "build" / "test-fmus" / "fault_injector.fmu"


def fault_experiment(tmp_path: Path, case: dict) -> Path:
    """The crawler on the fault-injection FMU, failing as the case says."""
    robot = ROOT / "robots" / "atron-crawler.yaml"
    if case.get("rename_module"):
        text = robot.read_text().replace("x4", case["rename_module"])
        robot = tmp_path / "robot.yaml"
        robot.write_text(text)
    exp = tmp_path / "exp.yaml"
    exp.write_text(f"robot: {robot}\nfmu: {FAULT_FMU}\niterations: 4\nposes_every: 0\n"
                   f"controller: {{fail_module: 3, fail_at: 10, fail_kind: {case.get('fail_kind', 0)}}}\n")
    return exp


@pytest.mark.parametrize("case", MANIFEST["fmu_fault"], ids=lambda c: c["name"])
def test_fmu_fault(tmp_path, case):
    """An FMU that crashes, hangs or calls exit ends the run with its own
    message and exit code, never passes for a finished run, and leaves the
    log as run.lcmlog.part; a signal is honoured while a call hangs."""
    out = tmp_path / "out"
    cmd = [str(SIM_HOST), "--experiment", str(fault_experiment(tmp_path, case)), "--out", str(out), "--quiet",
           *case.get("args", [])]
    p = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if case.get("signal"):
        time.sleep(2.0)  # inside the hanging fmi2DoStep by then (t = 10 s is reached in well under 1 s)
        p.send_signal(getattr(signal, case["signal"]))
    stdout, stderr = p.communicate(timeout=60)
    lines = stderr.strip().splitlines()
    want = "sim_host: " + expected(case, fmu=FAULT_FMU, out=out)
    if "ERROR: AddressSanitizer: SEGV" in stderr:
        # The sanitiser build: after sim_host's line, ASan's own handler
        # takes the fault (the crash handler passes it on) and exits 1.
        assert p.returncode == 1 and want in lines, stderr
    else:
        assert p.returncode == case["exit"], stderr
        assert lines[-1] == want
    assert sorted(x.name for x in out.iterdir()) == ["run.lcmlog.part"]


@pytest.mark.parametrize("case", MANIFEST["yaml"], ids=lambda c: c["recipe"])
def test_yaml_bounds(tmp_path, case):
    """Past the YAML layer's bounds (depth, nodes, size) or not a file: refused
    while parsing, fast and in little memory, by --check and by a run."""
    robot = tmp_path / f"{case['recipe']}.yaml"
    recipes.YAML_RECIPES[case["recipe"]](robot)
    msg = f"sim_host: error: {expected(case, file=robot)}"
    t0 = time.monotonic()
    r = subprocess.run(["/usr/bin/time", "-f", "maxrss_kb %M", str(SIM_HOST), "--check", str(robot)],
                       cwd=ROOT, capture_output=True, text=True, timeout=60)
    took = time.monotonic() - t0
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 1 and lines[0] == msg, r.stderr
    rss_kb = int(lines[-1].split()[-1])
    assert took < 5 and rss_kb < 200_000, (took, rss_kb)
    r2, out = cosim(tmp_path, robot, "build/fmus/atron_basic.fmu")
    assert_refused(r2, case, msg, out)


@pytest.mark.parametrize("case", MANIFEST["log_file"], ids=lambda c: c["recipe"])
def test_log_that_is_no_file(tmp_path, case):
    log = tmp_path / "run.lcmlog"
    recipes.YAML_RECIPES[case["recipe"]](log)
    r = run("--replay", log, timeout=30)
    assert_refused(r, case, f"sim_host: error: {expected(case, file=log)}")
