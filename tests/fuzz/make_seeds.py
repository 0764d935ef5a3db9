#!/usr/bin/env python3
"""Seed corpora for the fuzz targets, made from the project's real files:

    make_seeds.py OUT LOG FMU...

OUT/<target>/ gets robot files (robots/, tests/bad_inputs/robots/), experiment
files (tools/experiments/, tests/bad_inputs/experiments/), each FMU's
modelDescription.xml, each FMU both as built and re-zipped without
compression (so that mutations reach the entries' contents), and the run log
LOG whole and cut after its first events."""
from __future__ import annotations

import shutil
import struct
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def copy(files, out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    for f in files:
        shutil.copy(f, out / f"{f.parent.name}-{f.name}")


def stored(fmu: Path, dest: Path) -> None:
    with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(dest, "w", zipfile.ZIP_STORED) as out:
        for info in src.infolist():
            out.writestr(info.filename, src.read(info))


def first_events(log: bytes, n: int) -> bytes:
    pos = 0
    for _ in range(n):
        cl, dl = struct.unpack(">II", log[pos + 20:pos + 28])
        pos += 28 + cl + dl
    return log[:pos]


def main(out: Path, log: Path, fmus: list[Path]) -> None:
    robots = sorted((ROOT / "robots").glob("*.yaml")) + sorted((ROOT / "tests/bad_inputs/robots").glob("*.yaml"))
    copy(robots, out / "fuzz_robot")
    copy(robots, out / "fuzz_robot_world")
    copy(sorted((ROOT / "tools/experiments").glob("*.yaml")) +
         sorted((ROOT / "tests/bad_inputs/experiments").glob("*.yaml")), out / "fuzz_experiment")
    for d in ("fuzz_model_description", "fuzz_fmu_archive", "fuzz_lcm_log"):
        (out / d).mkdir(parents=True, exist_ok=True)
    for fmu in fmus:
        with zipfile.ZipFile(fmu) as z:
            (out / "fuzz_model_description" / f"{fmu.stem}.xml").write_bytes(z.read("modelDescription.xml"))
        shutil.copy(fmu, out / "fuzz_fmu_archive" / fmu.name)
        stored(fmu, out / "fuzz_fmu_archive" / f"{fmu.stem}-stored.fmu")
    data = log.read_bytes()
    (out / "fuzz_lcm_log" / "run.lcmlog").write_bytes(data)
    for n in (1, 3, 12):
        (out / "fuzz_lcm_log" / f"first-{n}.lcmlog").write_bytes(first_events(data, n))


if __name__ == "__main__":
    main(Path(sys.argv[1]), Path(sys.argv[2]), [Path(p) for p in sys.argv[3:]])
