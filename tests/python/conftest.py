"""Shared fixtures: the built FMUs and the tools folder on sys.path."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = ROOT / "build" / "fmus"
FMU_IDS = ["atron_basic", "atron_gait_table", "mtran_gait_table",
           "atron_cpg_limited", "atron_cpg_continuous", "mtran_cpg"]
sys.path.insert(0, str(ROOT / "tools"))


def fmu_path(fmu_id: str) -> Path:
    path = FMU_DIR / f"{fmu_id}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `make fmus` (make test does it)")
    return path


@pytest.fixture(params=FMU_IDS)
def any_fmu(request) -> Path:
    return fmu_path(request.param)
