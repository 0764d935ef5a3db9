"""A run log opens in the standard LCM tools: Python lcm.EventLog (through
tools/lcm_log.py), the Java types lcm-spy uses, and lcm-logplayer."""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from collections import Counter
from pathlib import Path

import lcm
import pytest

from helpers import ROOT, experiment, sim_host
import lcm_log

CHANNELS = {"RUN_INFO", "GEOMETRY", "EVENT", "REWARD", "NEIGHBOUR", "INPUT", "JOINTS", "COMMANDS", "LEARNER", "POSES",
            "CHECKSUM"}


@pytest.fixture(scope="module")
def run_log(tmp_path_factory) -> Path:
    tmp = tmp_path_factory.mktemp("lcm")
    sim_host("--experiment", experiment(tmp, iterations=5), "--out", tmp / "run", "--quiet")
    return tmp / "run" / "run.lcmlog"


def test_python_reader_decodes_every_channel(run_log):
    counts = Counter(ch for _, ch, _ in lcm_log.events(run_log))
    assert set(counts) == CHANNELS
    assert counts["REWARD"] == 5 and counts["RUN_INFO"] == 1
    info = lcm_log.table(run_log, "RUN_INFO")[0]
    assert info["n_modules"] == 8 and info["module_names[0]"] == "x1"
    stamps = [t for t, _, _ in lcm_log.events(run_log)]
    assert stamps == sorted(stamps), "timestamps are simulated time, in order"


def test_java_types_decode_every_message(run_log):
    if not shutil.which("java"):
        pytest.fail("java is missing: run `make deps`", pytrace=False)
    jar_dir = ROOT / "build" / "lcm_gen"
    lcm_jar = Path(lcm.__file__).parent.parent / "share" / "java" / "lcm.jar"
    cp = os.pathsep.join(map(str, [lcm_jar, jar_dir / "gaitlearn-types.jar", jar_dir / "java" / "classes"]))
    out = subprocess.run(["java", "-cp", cp, "DecodeLog", str(run_log)], capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    decoded = {line.split()[0]: int(line.split()[1]) for line in out.stdout.splitlines()}
    assert set(decoded) == CHANNELS
    assert decoded["REWARD"] == 5


def test_lcm_logplayer_replays_the_log_unchanged(run_log, tmp_path):
    player = Path(sys.executable).parent / "lcm-logplayer"
    played = tmp_path / "played.lcmlog"
    # -l to a file:// URL: nothing is ever sent to a network.
    r = subprocess.run([str(player), "-s", "0", "-l", f"file://{played}?mode=w", str(run_log)],
                       capture_output=True, text=True, timeout=120,
                       env=dict(os.environ, LCM_DEFAULT_URL="memq://"))
    assert r.returncode == 0, r.stderr
    original = [(e.channel, e.data) for e in lcm.EventLog(str(run_log))]
    replayed = [(e.channel, e.data) for e in lcm.EventLog(str(played))]
    assert replayed == original


def test_reader_refuses_bad_files_clearly(tmp_path):
    bad = tmp_path / "bad.lcmlog"
    bad.write_bytes(b"this is not a log")
    with pytest.raises(lcm_log.LogError, match="no events|cannot open"):
        list(lcm_log.events(bad))
    with pytest.raises(lcm_log.LogError, match="no such log file"):
        list(lcm_log.events(tmp_path / "missing.lcmlog"))


def test_lcm_spy_reads_the_log_with_the_generated_types(run_log, tmp_path):
    """lcm-spy, the wheel's (Debian's cannot start on Java 17), on a virtual X
    display, reading the log through LCM's file:// provider: it must find every
    type of lcm_types/ on its CLASSPATH and run without an exception."""
    if not shutil.which("xvfb-run"):
        pytest.fail("xvfb-run is missing: run `make deps`", pytrace=False)
    spy = Path(sys.executable).parent / "lcm-spy"
    jar = ROOT / "build" / "lcm_gen" / "gaitlearn-types.jar"
    n_types = len(list((ROOT / "lcm_types").glob("*.lcm")))
    # A fifth of real time: the 35 s log outlasts even a slow start (at its
    # end the file provider's reader thread stops with an EOFException). The
    # type scan's line (not its NoClassDefFoundError lines, which come first)
    # is awaited (up to 90 s on a loaded machine), then spy
    # must still run 2 s later.
    script = (f'"{spy}" --lcm-url="file://{run_log}?speed=0.2" > "{tmp_path}/spy.out" 2>&1 & '
              'pid=$!; for i in $(seq 90); do grep -q "Found [0-9]* LCM types" "' + str(tmp_path) + '/spy.out" && break; '
              'sleep 1; done; sleep 2; cat "' + str(tmp_path) + '/spy.out"; '
              'kill -0 $pid || exit 3; kill $pid')
    r = subprocess.run(["xvfb-run", "-a", "bash", "-c", script], capture_output=True, text=True,
                       timeout=180, env=dict(os.environ, CLASSPATH=str(jar)))
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert f"Found {n_types} LCM types" in out
    # The class scan's NoClassDefFoundError lines (optional GUI look-and-feels
    # in the bundled jars) are harmless; anything else is not.
    problems = [l for l in out.splitlines() if "Exception" in l or "Error" in l
                if "ClassDiscoverer" not in l]
    assert not problems, out


def test_reader_refuses_truncated_and_damaged_logs(run_log, tmp_path):
    data = run_log.read_bytes()
    cut = tmp_path / "cut.lcmlog"
    cut.write_bytes(data[:-5])
    with pytest.raises(lcm_log.LogError, match=r"is not a whole event: the log is truncated or corrupt"):
        list(lcm_log.events(cut))
    garbled = tmp_path / "garbled.lcmlog"
    garbled.write_bytes(b"\xff" * 4 + data[4:])  # the first event's magic: LCM skips to the second
    with pytest.raises(lcm_log.LogError, match="event 0 is missing"):
        list(lcm_log.events(garbled))
    # Only a cut-off last event is tolerated on request, never garbage.
    cuts = []
    whole = list(lcm_log.events(cut, on_cut=cuts.append))
    assert len(whole) == len(list(lcm_log.events(run_log))) - 1
    assert len(cuts) == 1 and f"cut off at byte {len(data) - 5}" in cuts[0]
    trailing = tmp_path / "trailing.lcmlog"
    trailing.write_bytes(data + b"\0" * 40)
    with pytest.raises(lcm_log.LogError, match="is not a whole event"):
        list(lcm_log.events(trailing, on_cut=cuts.append))
    # Filtering decodes less but checks as much.
    rewards = list(lcm_log.events(run_log, {"REWARD"}))
    assert rewards and {ch for _, ch, _ in rewards} == {"REWARD"}
    with pytest.raises(lcm_log.LogError, match="event 0 is missing"):
        list(lcm_log.events(garbled, {"REWARD"}))
