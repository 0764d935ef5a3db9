"""The examples of controller_fmu/README.md, run exactly as written.

Every ```python block of the README runs from the repository root in a
fresh interpreter; the ```text block that follows it is the last line of
output it must print.  So the examples a user pastes cannot rot.
"""
from __future__ import annotations

import re
import subprocess
import sys

import pytest

from helpers import ROOT, fmu_path

README = ROOT / "controller_fmu" / "README.md"
BLOCK = re.compile(r"```python\n(.*?)```\s*```text\n(.*?)```", re.S)
EXAMPLES = BLOCK.findall(README.read_text())


def test_the_readme_has_its_examples():
    assert len(EXAMPLES) == 5


@pytest.fixture(scope="module")
def crawler_ssp():
    fmu_path("atron_basic")
    out = ROOT / "build" / "ssp" / "atron-crawler.ssp"
    run = subprocess.run([sys.executable, "tools/ssp/make_ssp.py", "--robot", "robots/atron-crawler.yaml",
                          "--out", str(out)], cwd=ROOT, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    return out


@pytest.mark.parametrize("index", range(len(EXAMPLES)))
def test_readme_example_prints_what_the_readme_says(index, crawler_ssp, tmp_path):
    code, expected = EXAMPLES[index]
    run = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         timeout=600, env={"PATH": "/usr/bin:/bin", "TMPDIR": str(tmp_path)})
    assert run.returncode == 0, f"example {index + 1} failed:\n{run.stdout[-2000:]}\n{run.stderr[-3000:]}"
    lines = run.stdout.strip().splitlines()
    assert lines and lines[-1] == expected.strip(), f"example {index + 1} printed:\n{run.stdout[-2000:]}"
