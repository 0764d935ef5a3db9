"""Builds a Python learner into an FMU with pythonfmu, reproducibly.

    python controller_fmu/python/build_fmu.py --out build/python-fmus/atron_basic_py.fmu

pythonfmu (0.7.0, requirements.txt) packs the learner's class and its
modules under resources/ with its generic binary; this script then fixes
what would make the archive differ per build or per machine: the GUID
(pythonfmu draws a uuid1, which holds this machine's MAC address and the
time) becomes a hash of the sources, the generation time is dropped, the
entries get fixed timestamps and order, and the project's licence goes into
documentation/.  It refuses an archive that holds an absolute path of this
machine (the checkout, the venv, the home or temporary folder).
"""
from __future__ import annotations

import argparse
import hashlib
import os
import re
import sys
import tempfile
import uuid
import zipfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
SCRIPT = HERE / "atron_basic_py.py"
MODULES = [HERE / "gait_learner.py"]


def _documentation(folder: Path) -> None:
    (folder / "LICENSE.txt").write_bytes((ROOT / "LICENSE").read_bytes())
    (folder / "index.html").write_text(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>AtronBasicPy</title>"
        "</head>\n<body><h1>AtronBasicPy</h1>\n<p>The atron_basic controller of the gait-learning "
        "project written in Python (controller_fmu/python), exported with pythonfmu. Its variables "
        "are atron_basic's (see that FMU's documentation); strategy, action and mode are Integers "
        "here, with atron_basic's item values. It runs Python inside the importing process: the host "
        "must provide a shared libpython3 (version 3.9 or later) with its standard library.</p>\n"
        "<p>Copyright (c) 2026, the gait-learning project contributors. Licence: "
        "<a href=\"LICENSE.txt\">BSD 2-Clause License</a>.</p>\n</body></html>\n")


def machine_paths() -> list[bytes]:
    paths = {str(ROOT), sys.prefix, sys.base_prefix, str(Path.home()), tempfile.gettempdir()}
    return sorted({p.encode() for p in paths if len(p) > 1})


def rewrite(raw: Path, out: Path) -> None:
    sources = b"".join(p.read_bytes() for p in [SCRIPT, *MODULES])
    guid = "{%s}" % uuid.UUID(bytes=hashlib.sha256(sources).digest()[:16], version=5)
    with zipfile.ZipFile(raw) as z:
        entries = {i.filename: z.read(i) for i in z.infolist() if not i.is_dir()}
    md = entries["modelDescription.xml"].decode()
    md = re.sub(r'guid="[^"]*"', f'guid="{guid}"', md, count=1)
    md = re.sub(r'\s*generationDateAndTime="[^"]*"', "", md, count=1)
    entries["modelDescription.xml"] = md.encode()
    for name, data in entries.items():
        for p in machine_paths():
            if p in data:
                raise SystemExit(f"build_fmu: error: {name} in the FMU holds the path {p.decode()} of "
                                 f"this machine (fix: keep absolute paths out of the learner's files)")
    tmp = out.with_name(out.name + ".tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for name in sorted(entries):
            info = zipfile.ZipInfo(name, date_time=(2000, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = (0o755 if name.endswith(".so") else 0o644) << 16
            z.writestr(info, entries[name])
    os.replace(tmp, out)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args(argv)
    try:
        from pythonfmu import FmuBuilder
    except ImportError:
        raise SystemExit("build_fmu: error: pythonfmu is not installed (fix: run `make deps`, "
                         "which installs requirements.txt)")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="pyfmu-") as tmp:
        doc = Path(tmp) / "documentation"
        doc.mkdir()
        _documentation(doc)
        raw = FmuBuilder.build_FMU(SCRIPT, dest=Path(tmp) / "raw.fmu", project_files=MODULES,
                                   documentation_folder=doc)
        rewrite(Path(raw), args.out)
    print(f"fmu: {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
