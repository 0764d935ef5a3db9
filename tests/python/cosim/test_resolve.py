"""`sim_host --resolve`: every experiment file as the host runs it, every
default filled in and its physics profile resolved, as JSON (what
tools/sweep hashes, spec.py); each profile's fields as physics/profiles.yaml
gives them through its `from` chain (read here on its own, as a check)."""
from __future__ import annotations

import json
import subprocess

import pytest
import yaml

from helpers import ROOT

SIM_HOST = ROOT / "build" / "bin" / "sim_host"
EXPERIMENTS = sorted((ROOT / "tools" / "experiments").glob("*.yaml"))
WORDS = {"solver": {"quickstep": "quickstep", "exact": "exact"}}


def profile(name: str) -> dict:
    """The profile's fields, its `from` chain applied (a per-module-type map
    names every type, so it replaces the one it inherits)."""
    data = yaml.safe_load((ROOT / "sim_host/physics/profiles.yaml").read_text())
    entries = {**data["bases"], **data["profiles"]}
    e = entries[name]
    out = profile(e["from"]) if "from" in e else {}
    return {**out, **{k: v for k, v in e.items() if k != "from"}}


def resolve(*args):
    p = subprocess.run([str(SIM_HOST), "--resolve", *map(str, args)], cwd=ROOT, capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


@pytest.mark.parametrize("path", EXPERIMENTS, ids=lambda p: p.name)
def test_every_experiment_resolves_with_its_profile_as_spec_reads_it(path):
    rc, out, err = resolve(path.relative_to(ROOT))
    assert rc == 0, err
    doc = json.loads(out)
    exp, phys = doc["experiment"], doc["physics"]
    assert exp["name"] and exp["period"] > 0 and exp["iterations"] > 0 and exp["stop_on_fall"] in ("false", "true", "authors")
    assert (ROOT / exp["robot"]).is_file() and exp["fmu"].endswith(".fmu")
    # The profile: profiles.yaml's fields through the `from` chain, field by field.
    py = profile(exp["profile"])
    for key, value in py.items():
        got = phys["robots"] if key == "robots" else phys[key]
        want = float(value) if isinstance(value, str) and key not in ("robots", "solver", "hemispheres",
                                                                       "latches", "space") else value
        if isinstance(want, dict):
            want = {k: float(v) for k, v in want.items()}
        assert got == pytest.approx(want) if isinstance(want, (int, float)) and not isinstance(want, bool) \
            else got == want, (path.name, key)
    assert set(phys) == set(py) | {"name"}, "every field of the profile, nothing else"


def test_defaults_are_filled_in_and_the_robot_picks_the_default_profile(tmp_path):
    f = tmp_path / "bare.yaml"
    f.write_text(f"name: bare\nrobot: {ROOT / 'robots' / 'mtran-walker.yaml'}\nfmu: x.fmu\n")
    rc, out, err = resolve(f)
    assert rc == 0, err
    exp = json.loads(out)["experiment"]
    assert (exp["period"], exp["comm_step"], exp["iterations"], exp["reward_distance"], exp["poses_every"]) == \
        (7.0, 0.05, 20, "horizontal", 0.5)
    assert exp["links"] == {"loss": 0.0, "delay_steps": 0, "baud": 19200.0, "reward_loss": 0.0}
    assert exp["profile"] == "ussr-mtran-asran" and exp["controller"] == {} and exp["events"] == []
    rc, out, _ = resolve(f, "--robot", "robots/atron-crawler.yaml")
    assert rc == 0 and json.loads(out)["experiment"]["profile"] == "ussr-asran", "--robot as in a run"


def test_bad_input_is_refused_with_file_and_fix(tmp_path):
    f = tmp_path / "bad.yaml"
    f.write_text("name: bad\nrobot: ../nowhere.yaml\nfmu: x.fmu\nprofile: nosuch\n")
    rc, out, err = resolve(f)
    assert rc == 1 and out == "" and "bad.yaml" in err and "fix:" in err
    f.write_text(f"name: bad\nrobot: {ROOT / 'robots' / 'atron-crawler.yaml'}\nfmu: x.fmu\nprofile: nosuch\n")
    rc, out, err = resolve(f)
    assert rc == 1 and out == "" and 'unknown physics profile "nosuch"' in err and "bad.yaml:4" in err
    rc, _, err = resolve()
    assert rc == 2 and "fix:" in err
