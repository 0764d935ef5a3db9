"""Shared fixtures (the shared functions are in helpers.py), and the order
the test files are handed to pytest-xdist's workers."""
from __future__ import annotations

from pathlib import Path

import pytest

from helpers import FMU_IDS, fmu_path

# The longest test files, longest first (seconds of one file on one worker,
# measured in `make test`): started first, so the workers of `make test`
# (--dist loadfile hands out whole files in collection order) end together
# instead of one of them waiting on a long file begun last. Only the order
# changes; a file missing here runs after these, in pytest's order.
LONGEST_FIRST = (
    "fmu/test_ssp_physics.py",
    "cosim/test_portable.py",
    "sweep/test_sweeps.py",
    "sweep/test_sweep_faults.py",
    "fmu/test_synthetic_learning.py",
    "sweep/test_dask_cluster.py",
    "viewer/test_viewer_e2e.py",
    "sweep/test_sweep_inputs.py",
    "fmu/test_fmu_networks.py",
    "cosim/test_bad_inputs.py",
)


def pytest_collection_modifyitems(config, items):
    here = Path(__file__).parent
    rank = {name: i for i, name in enumerate(LONGEST_FIRST)}

    def key(item):
        name = Path(item.fspath).relative_to(here).as_posix()
        return rank.get(name, len(rank))

    items.sort(key=key)  # stable: the tests of a file keep their order


@pytest.fixture(params=FMU_IDS)
def any_fmu(request) -> Path:
    return fmu_path(request.param)
