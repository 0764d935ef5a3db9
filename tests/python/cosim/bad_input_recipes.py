"""Bad inputs made at test time from the project's real files: tampered FMU
archives (from build/fmus/atron_basic.fmu) and damaged run logs (from a real
two-iteration run).  tests/bad_inputs/manifest.toml names each recipe and the
exact error sim_host must give; nothing binary is committed."""
from __future__ import annotations

import struct
import warnings
import zipfile
from pathlib import Path

from helpers import ROOT
from lcm_log import gaitlearn
import lcm_log

SOURCE_FMU = ROOT / "build" / "fmus" / "atron_basic.fmu"
BINARY = "binaries/linux64/atron_basic.so"
DESCRIPTION = "modelDescription.xml"

# ---- FMU archives ---------------------------------------------------------


def _entries() -> list[tuple[zipfile.ZipInfo, bytes]]:
    with zipfile.ZipFile(SOURCE_FMU) as z:
        return [(i, z.read(i)) for i in z.infolist()]


def _write(path: Path, entries, extra=()) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # zipfile warns about duplicate names
        with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
            for info, data in list(entries) + list(extra):
                z.writestr(info, data)


def _special(name: str, mode: int) -> tuple[zipfile.ZipInfo, bytes]:
    info = zipfile.ZipInfo(name)
    info.create_system = 3  # Unix: the mode below is a file type
    info.external_attr = mode << 16
    return info, b"x"


def _edit(name: str, change) -> list:
    return [(i, change(d) if i.filename == name else d) for i, d in _entries()]


def _rename(old: str, new: str) -> list:
    out = []
    for info, data in _entries():
        if info.filename == old:
            info = zipfile.ZipInfo(new, info.date_time)
        out.append((info, data))
    return out


def _xml(old: str, new: str, count: int = 1):
    def change(data: bytes) -> bytes:
        assert old.encode() in data, old
        return data.replace(old.encode(), new.encode(), count)
    return _edit(DESCRIPTION, change)


def _machine(data: bytes) -> bytes:
    return data[:18] + struct.pack("<H", 183) + data[20:]  # EM_AARCH64


def _bomb(path: Path) -> None:
    _write(path, _entries())
    with zipfile.ZipFile(path, "a", zipfile.ZIP_DEFLATED) as z:
        with z.open("resources/zeros", "w", force_zip64=True) as f:
            chunk = bytes(1 << 20)
            for _ in range(257):
                f.write(chunk)


FMU_RECIPES = {
    "absolute-path": lambda p: _write(p, _entries(), [(zipfile.ZipInfo("/tmp/evil.sh"), b"x")]),
    "dotdot": lambda p: _write(p, _entries(), [(zipfile.ZipInfo("resources/../../evil.sh"), b"x")]),
    "symlink": lambda p: _write(p, _entries(), [_special("resources/passwd", 0o120777)]),
    "char-device": lambda p: _write(p, _entries(), [_special("resources/tty", 0o020644)]),
    "fifo": lambda p: _write(p, _entries(), [_special("resources/pipe", 0o010644)]),
    "duplicate-description": lambda p: _write(p, _entries(), [(zipfile.ZipInfo(DESCRIPTION), b"<x/>")]),
    "dot-slash-description": lambda p: _write(p, _entries(), [(zipfile.ZipInfo("./" + DESCRIPTION), b"<x/>")]),
    "bomb": _bomb,
    "renamed-binary": lambda p: _write(p, _rename(BINARY, "binaries/linux64/other.so")),
    "extra-binary": lambda p: _write(p, _entries(), [(zipfile.ZipInfo("binaries/linux64/evil.so"), b"x")]),
    "missing-function": lambda p: _write(p, _edit(BINARY, lambda d: d.replace(b"fmi2DoStep\0", b"fmi2DoStXp\0"))),
    "not-elf": lambda p: _write(p, _edit(BINARY, lambda d: b"#!/bin/sh\necho hello\n")),
    "wrong-machine": lambda p: _write(p, _edit(BINARY, _machine)),
    "no-binary": lambda p: _write(p, [(i, d) for i, d in _entries() if not i.filename.startswith("binaries/")]),
    "no-description": lambda p: _write(p, [(i, d) for i, d in _entries() if i.filename != DESCRIPTION]),
    "truncated-description": lambda p: _write(p, _edit(DESCRIPTION, lambda d: d[:200])),
    "fmi3": lambda p: _write(p, _xml('fmiVersion="2.0"', 'fmiVersion="3.0"')),
    "model-exchange": lambda p: _write(p, _xml("CoSimulation", "ModelExchange", -1)),
    "identifier": lambda p: _write(p, _xml('modelIdentifier="atron_basic"', 'modelIdentifier="../x"')),
    "guid-mismatch": lambda p: _write(p, _xml('guid="{', 'guid="{0')),
    "missing-variable": lambda p: _write(p, _xml('name="reward" valueReference', 'name="reward_" valueReference')),
    "truncated-archive": lambda p: p.write_bytes(SOURCE_FMU.read_bytes()[:3000]),
}

# ---- run logs ----------------------------------------------------------------

MAGIC = 0xEDA1DA01


def events(log: Path) -> list[tuple[int, int, str, bytes]]:
    """(event number, timestamp, channel, data) of a well-formed log."""
    b, i, out = log.read_bytes(), 0, []
    while i < len(b):
        _, num, ts, cl, dl = struct.unpack(">IqqII", b[i:i + 28])
        i += 28
        out.append((num, ts, b[i:i + cl].decode(), b[i + cl:i + cl + dl]))
        i += cl + dl
    return out


def pack(evs, renumber=True, reseal=True) -> bytes:
    """The events as a log; with reseal, every CHECKSUM event recomputed for
    the events as packed (as a forger could), so a recipe reaches the check
    it is for, behind the checksums."""
    out, block, first = [], [], 0
    for k, (n, t, c, d) in enumerate(evs):
        num = k if renumber else n
        if c == "CHECKSUM":
            if reseal:
                m = gaitlearn.log_check_t.decode(d)
                m.first_event, m.n_events, m.crc32 = first, len(block), block
                d = m.encode()
            block = []
        if not block:
            first = num
        block.append(lcm_log.event_crc(c, d))
        out.append(struct.pack(">IqqII", MAGIC, num, t, len(c), len(d)) + c.encode() + d)
    return b"".join(out)


def flip(raw: bytes, bit: int) -> bytes:
    return raw[:bit // 8] + bytes([raw[bit // 8] ^ 1 << bit % 8]) + raw[bit // 8 + 1:]


def _flipped(channel: str):
    """One bit flipped in the data of the first message on `channel`: the
    middle bit of its bytes after the type hash."""
    def recipe(raw, src):
        k = first(src, channel)
        data_at = offset(src, k) + 28 + len(channel)
        bit = 8 * (data_at + 8) + 4 * (len(src[k][3]) - 8)
        return flip(raw, bit), {"event": k, "byte": offset(src, k), "check": _check_of(src, k)}
    return recipe


def _check_of(src, k: int) -> int:
    """The CHECKSUM event that holds event k's CRC."""
    return next(j for j in range(k + 1, len(src)) if src[j][2] == "CHECKSUM")


def _cut_at(which: str):
    """The log cut at an event boundary: after the last whole block (right
    after a CHECKSUM) or after the event before the closing CHECKSUM."""
    def recipe(raw, src):
        checks = [k for k, e in enumerate(src) if e[2] == "CHECKSUM"]
        k = checks[-2] if which == "block" else len(src) - 2
        size = offset(src, k + 1)
        return raw[:size], {"event": k, "size": size}
    return recipe


def _dropped(raw, src):
    """Event 3 left out, the rest renumbered, the checksums kept as written:
    the next CHECKSUM covers one event more than precede it."""
    evs = src[:3] + src[4:]
    k = _check_of(evs, 3)
    return pack(evs, reseal=False), {"event": k, "byte": offset(evs, k), "first": 1,
                                      "last": k, "before": k - 1}


def _format1(raw, src):
    """The log as sim_host wrote it before checksums: no CHECKSUM events."""
    return pack([e for e in src if e[2] != "CHECKSUM"]), {}


def offset(src, k: int) -> int:
    """Byte offset of event k."""
    return len(pack(src[:k]))


def first(src, channel: str) -> int:
    return next(k for k, e in enumerate(src) if e[2] == channel)


def _replace(src, k: int, data: bytes) -> bytes:
    n, t, c, _ = src[k]
    return pack(src[:k] + [(n, t, c, data)] + src[k + 1:])


def _change(channel: str, change, every: bool = False):
    """The first (or every) message on `channel` changed; {event} is the first."""
    def recipe(raw, src):
        k = first(src, channel)
        if every:
            data = pack([(n, t, c, change(d) if c == channel else d) for n, t, c, d in src])
        else:
            data = _replace(src, k, change(src[k][3]))
        return data, {"event": k}
    return recipe


def _decoded(type_, **fields):
    def change(data: bytes) -> bytes:
        m = type_.decode(data)
        for k, v in fields.items():
            setattr(m, k, v)
        return m.encode()
    return change


def _joints_short(data: bytes) -> bytes:
    m = gaitlearn.joints_t.decode(data)
    m.angle, m.n_modules = list(m.angle[:2]), 2
    return m.encode()


def _names_count_at(data: bytes) -> int:
    """Offset of run_info_t's n_modules: the hash, four strings, 28 bytes."""
    m = gaitlearn.run_info_t.decode(data)
    return 8 + sum(4 + len(s.encode()) + 1 for s in (m.robot, m.fmu, m.guid, m.experiment)) + 28


def _count(at, n: int):
    return lambda data: data[:at(data)] + struct.pack(">i", n) + data[at(data) + 4:]


def _truncated_event(raw, src):
    """Cut 7 bytes before the end of event 2."""
    size = offset(src, 3) - 7
    return raw[:size], {"byte": offset(src, 2), "datalen": len(src[2][3]), "size": size}


def _garbage(raw, src):
    at = offset(src, 3)
    return raw[:at] + b"\xff" * 5 + raw[at:], {"byte": at}


def _time_back(raw, src):
    k = first(src, "JOINTS")
    return pack(src[:k] + [src[k][:1] + (-5,) + src[k][2:]] + src[k + 1:]), {
        "event": k, "byte": offset(src, k), "previous": src[k - 1][1]}


def _after_end(raw, src):
    """The last event (END) at a simulated time far past the run's end: replay
    goes by the time inside the messages (the event timestamps may be a
    re-recording's wall-clock times). END is the last event before the
    closing CHECKSUM."""
    k = len(src) - 2
    late = _decoded(gaitlearn.event_t, sim_utime=1 << 62)(src[k][3])
    return _replace(src, k, late), {"event": k, "channel": src[k][2]}


def _forever(raw, src):
    """RUN_INFO of 10^7 iterations of 10^4 s in 10^-4 s steps and the last
    event 10^9 s in (its sim_utime, the first field after the 8-byte type
    fingerprint, which replay keys on): within the planned run, but never
    run (2 REWARDs)."""
    info = _decoded(gaitlearn.run_info_t, iterations=10_000_000, period_s=1e4, comm_step_s=1e-4)
    k = len(src) - 1
    evs = [(n, t, c, info(d) if c == "RUN_INFO" else d) for n, t, c, d in src[:k]]
    n, t, c, d = src[k]
    return pack(evs + [(n, t, c, d[:8] + struct.pack(">q", 10**15) + d[16:])]), {}


def _header(at: int, value: int):
    return lambda raw, src: (raw[:at] + struct.pack(">I", value) + raw[at + 4:], {})


LOG_RECIPES = {
    "empty": lambda raw, src: (b"", {}),
    "text": lambda raw, src: (b"robot: robots/atron-crawler.yaml\n", {}),
    "truncated-header": lambda raw, src: (raw[:10], {}),
    "truncated-event": _truncated_event,
    "bad-magic": _header(0, 0),
    "garbage-between-events": _garbage,
    "huge-channel-length": _header(20, 0x7FFFFFF0),
    "huge-data-length": _header(24, 0x7FFFFFF0),
    "event-numbers": lambda raw, src: (pack([src[0]] + src[2:], renumber=False), {"byte": offset(src, 1)}),
    "time-goes-back": _time_back,
    "after-the-end": _after_end,
    "no-run-info": lambda raw, src: (pack(src[1:]), {"channel": src[1][2]}),
    "run-info-bad-hash": _change("RUN_INFO", lambda d: b"\xde\xad\xbe\xef" * 2 + d[8:]),
    "run-info-truncated": _change("RUN_INFO", lambda d: d[:30]),
    "run-info-zero-step": _change("RUN_INFO", _decoded(gaitlearn.run_info_t, comm_step_s=0.0)),
    "run-info-nan-period": _change("RUN_INFO", _decoded(gaitlearn.run_info_t, period_s=float("nan"))),
    "run-info-inf-step": _change("RUN_INFO", _decoded(gaitlearn.run_info_t, comm_step_s=float("inf"))),
    "run-info-forever": _forever,
    "run-info-period-not-whole": _change("RUN_INFO", _decoded(gaitlearn.run_info_t, period_s=7.01)),
    "run-info-seed-out-of-range": _change("RUN_INFO", _decoded(gaitlearn.run_info_t, seed=-1)),
    "run-info-huge-module-count": _change("RUN_INFO", _count(_names_count_at, 0x40000001)),
    "run-info-robot-tampered": _change("RUN_INFO", _decoded(gaitlearn.run_info_t, robot_text="name: other\n")),
    "run-info-missing-fmu": _change("RUN_INFO", _decoded(gaitlearn.run_info_t, fmu="build/fmus/no-such.fmu")),
    "run-info-other-fmu": _change("RUN_INFO", _decoded(gaitlearn.run_info_t, fmu="build/fmus/atron_gait_table.fmu")),
    "joints-huge-count": _change("JOINTS", _count(lambda d: 16, 0x40000001)),
    "joints-too-few": _change("JOINTS", _joints_short),
    "input-unknown-module": _change("INPUT", _decoded(gaitlearn.module_input_t, module=4000)),
    "neighbour-unknown-module": _change("NEIGHBOUR", _decoded(gaitlearn.neighbour_msg_t, sender_module=-2)),
    "learner-unknown-module": _change("LEARNER", _decoded(gaitlearn.learner_state_t, module=99)),
    "learner-truncated": _change("LEARNER", lambda d: d[:-3]),
    "joints-bit-flipped": _flipped("JOINTS"),
    "cut-after-a-block": _cut_at("block"),
    "cut-before-the-last-checksum": _cut_at("last"),
    "format-1": _format1,
    "event-dropped": _dropped,
}


# ---- YAML past its bounds (sim_host/common/sh_yaml.h) -----------------------
# Files too big to commit, written at test time; each must be refused in
# well under a second and a few MB, before the document is built.


def _nested(path: Path) -> None:
    path.write_text("name: deep\nmodules: " + "[" * 100_000 + "\n")


def _many_nodes(path: Path) -> None:
    path.write_text("name: many\nmodules: [" + "1," * 250_000 + "1]\n")


def _big_file(path: Path) -> None:
    path.write_text("name: big\nmodules: [" + "1," * 10_000_000 + "1]\n")  # 20 MB of small scalars


def _million_modules(path: Path) -> None:
    with path.open("w") as f:
        f.write("name: million\nmodules:\n")
        f.writelines(f"  - {{name: m{i}, type: atron, pos: [{i}, 0, 0]}}\n" for i in range(1_000_000))


def _fifo(path: Path) -> None:
    import os
    os.mkfifo(path)


def _directory(path: Path) -> None:
    path.mkdir()


YAML_RECIPES = {
    "nested-100000": _nested,
    "nodes-250000": _many_nodes,
    "scalars-20MB": _big_file,
    "modules-1000000": _million_modules,
    "fifo": _fifo,
    "directory": _directory,
}
