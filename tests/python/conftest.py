"""Shared fixtures (the shared functions are in helpers.py)."""
from __future__ import annotations

from pathlib import Path

import pytest

from helpers import FMU_IDS, fmu_path


@pytest.fixture(params=FMU_IDS)
def any_fmu(request) -> Path:
    return fmu_path(request.param)
