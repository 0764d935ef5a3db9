"""What a short crawler run writes, checked against the docs rather than
against the host's own numbers (sim_host/cosim/README.md, lcm_types/):
a robot file without a falls: test has no authors' verdict in the summary
(null, not 0 or false); its log replays with no divergence, and a changed
parameter is found; a message word takes 60 bits at the link's baud rate
(none when the rate is 0, unlimited).  Part of `make mutate`'s cosim suites."""
from __future__ import annotations

import json

import pytest

import lcm_log

from helpers import experiment, sim_host
@pytest.fixture(scope="module")
def run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("runlog")
    exp = experiment(tmp, period=2.0, iterations=6)
    sim_host("--experiment", exp, "--seed", 4, "--out", tmp / "run", "--quiet")
    return tmp / "run"


def test_no_falls_test_means_no_authors_verdict(run):
    s = json.loads((run / "summary.json").read_text())
    assert s["authors_fall_test"] == {"kind": "none"}
    assert s["authors_fall_count"] is None and s["authors_fell"] is None and s["authors_fell_at_s"] is None
    assert s["upside_down_episodes"] == 0 and s["upside_down_s"] == 0
    # our tilt test is always on (sim_host/cosim/README.md): first time, or null
    assert "tilt_fell_at_s" in s and s["tilt_fell_at_s"] is None


def test_the_log_replays_without_divergence_and_finds_a_change(run):
    log = run / "run.lcmlog"
    assert "no divergence" in sim_host("--replay", log).stdout
    changed = sim_host("--replay", log, "--set", "epsilon=0.9", check=False)
    assert changed.returncode == 1 and "first divergence" in changed.stdout, changed.stdout


def test_a_message_takes_its_serial_time_and_none_unlimited(run, tmp_path):
    # the default link: 19200 baud, a message word of 6 bytes of 10 bits: 3125 us
    sent = lcm_log.table(run / "run.lcmlog", "NEIGHBOUR")
    assert len(sent) > 100
    assert all(m["deliver_utime"] - m["sim_utime"] == 3125 for m in sent)
    exp = experiment(tmp_path, period=2.0, iterations=3, links="{baud: 0}")
    sim_host("--experiment", exp, "--seed", 4, "--out", tmp_path / "run", "--quiet")
    sent = lcm_log.table(tmp_path / "run" / "run.lcmlog", "NEIGHBOUR")
    assert sent and all(m["deliver_utime"] == m["sim_utime"] for m in sent), "baud 0 is unlimited"


def test_a_diverging_message_is_named_by_its_fmi_variable(tmp_path):
    """A CPG controller's phase words depend on its coupling: replayed with
    another coupling, the first message that differs is named by the FMI
    variable that sent it, msg_out[c + 1] for connector c (1-based, as the
    modelDescription names them), the first the log holds at that time."""
    from helpers import fmu_path
    exp = experiment(tmp_path, fmu=fmu_path("atron_cpg_continuous"), period=2.0, iterations=3,
                     controller="{}")
    sim_host("--experiment", exp, "--seed", 3, "--out", tmp_path / "run", "--quiet")
    log = tmp_path / "run" / "run.lcmlog"
    r = sim_host("--replay", log, "--set", "coupling=0.5", check=False)
    assert r.returncode == 1, r.stdout
    import re
    m = re.search(r"first divergence at t = ([0-9.]+) s, module \S+ \((\d+)\), variable msg_out\[(\d+)\]", r.stdout)
    assert m, r.stdout
    t_us, module, name = round(float(m.group(1)) * 1e6), int(m.group(2)), int(m.group(3))
    sent = [x for x in lcm_log.table(log, "NEIGHBOUR") if x["sim_utime"] == t_us and x["sender_module"] == module]
    assert sent and name == sent[0]["sender_connector"] + 1, (name, sent[:2])


def test_a_channel_name_with_a_non_printable_byte_is_refused_at_its_event(run, tmp_path):
    """cs_log.h: every event is checked before replay; the message names
    the event and its byte offset, and no line (a log has none)."""
    import bad_input_recipes as recipes
    src = recipes.events(run / "run.lcmlog")
    k = recipes.first(src, "JOINTS")
    n, t, _, d = src[k]
    bad = tmp_path / "bad.lcmlog"
    bad.write_bytes(recipes.pack(src[:k] + [(n, t, "JOI\x01TS", d)] + src[k + 1:]))
    r = sim_host("--replay", bad, check=False)
    assert r.returncode == 1 and r.stdout == "", r.stdout
    assert r.stderr == (f"sim_host: error: {bad}: event {k} at byte {recipes.offset(src, k)}: the channel "
                        "name has a non-printable byte: the log is corrupt (fix: use an intact copy of the "
                        "log, or run the experiment again)\n")


def test_an_event_after_the_closing_checksum_is_refused_at_its_event(run, tmp_path):
    """A finished log ends with the CHECKSUM that closes it (cs_log.h);
    anything after it is refused, named by event and byte, with no line."""
    import bad_input_recipes as recipes
    src = recipes.events(run / "run.lcmlog")
    assert src[-1][2] == "CHECKSUM"
    bad = tmp_path / "bad.lcmlog"
    bad.write_bytes(recipes.pack(src + [src[-2]]))  # the last event again, in time
    r = sim_host("--replay", bad, check=False)
    assert r.returncode == 1 and r.stdout == "", r.stdout
    assert r.stderr == (f"sim_host: error: {bad}: event {len(src)} at byte {len(recipes.pack(src))} comes after "
                        "the CHECKSUM that closed the log: the log is corrupt (fix: use an intact copy of the "
                        "log, or run the experiment again)\n")
