"""Sweep files (tools/experiments/sweeps/*.yaml): what to run, checked.

A sweep lists conditions; each names a sim_host experiment file, the robots
to run it on, and either a fixed number of trials or `until_completed` (run
trials until that many ended as "completed", bounded by `max_trials`).
QUICK shrinks trials, iterations (events scale with them) and robots.
A condition may also override the experiment's `controller` parameters and
`links` settings (keys merged into the experiment's own), so one experiment
file serves several strategies or link-fault levels, and start its seeds at
another trial number (`first_seed_trial`), so it adds trials to another
sweep's condition without repeating any.
"""
from __future__ import annotations

import functools
import hashlib
import json
import os
import re
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
SWEEPS = ROOT / "tools" / "experiments" / "sweeps"
SIM_HOST = Path(os.environ.get("SIM_HOST", ROOT / "build" / "bin" / "sim_host"))
SWEEP_KEYS = {"name", "title", "analysis", "conditions", "quick"}
CONDITION_KEYS = {"label", "experiment", "robots", "trials", "until_completed", "max_trials",
                  "controller", "links", "first_seed_trial"}
LINK_KEYS = {"loss", "delay_steps", "baud", "reward_loss"}
QUICK_KEYS = {"trials", "iterations", "robots", "until_completed", "max_trials"}
# The experiments a sweep's `analysis:` may name, in the report's order: the
# paper's, then those beyond it; each is tools/sweep/experiments/<name>.py.
ANALYSES = ("fig3", "fig4", "fig5", "fig6", "cpg", "links")
# Bounds of a sweep file, far above the paper's sweeps (at most 6
# conditions, 10 robots, 40 trials per robot), so that a typo fails at once
# instead of spinning through 10^9 empty trial slots.
MAX_CONDITIONS = 200
MAX_ROBOTS = 100
MAX_TRIALS = 1000           # per condition and robot (until_completed: max_trials)
MAX_SWEEP_TRIALS = 20000    # all conditions and robots together
MAX_ITERATIONS = 10_000_000  # sim_host's own bound (cs_experiment.c)
# A sweep's name and its conditions' labels become folder names under the
# results folder: plain names only.
PLAIN_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.+-]{0,63}")
# Every trial's log carries the part poses at least this often (s), so any
# trial of a sweep can be viewed (`make view LOG=...`); an experiment that
# samples more often keeps its rate.  Poses change no result: the spec hash
# does not cover them.
SWEEP_POSES_EVERY = 1.0


class SpecError(ValueError):
    """A sweep file that cannot run; the message names the file and the fix."""


@dataclass
class Condition:
    label: str
    experiment: str          # path relative to ROOT
    robots: list[str]
    trials: int              # fixed count, or the initial batch of until_completed
    until_completed: int = 0
    max_trials: int = 0
    iterations: int = 0      # after QUICK scaling
    experiment_doc: dict = field(default_factory=dict)  # the derived experiment
    first_seed_trial: int = 0  # trial t runs with the seed of trial first_seed_trial + t (more trials
                               # of another sweep's condition, none of them a repeat of its own)


@dataclass
class Sweep:
    name: str
    title: str
    analysis: str
    quick: bool
    conditions: list[Condition]
    path: Path

    @property
    def tag(self) -> str:
        return f"{self.name}-quick" if self.quick else self.name


def _fail(path: Path, where: str, what: str, fix: str):
    raise SpecError(f"{path}: {where}: {what} (fix: {fix})")


def _int(path, where, value, low=1, high=None):
    if not isinstance(value, int) or isinstance(value, bool) or value < low:
        _fail(path, where, f"{value!r} is not an integer >= {low}", f"give a whole number >= {low}")
    if high is not None and value > high:
        _fail(path, where, f"{value} is more than {high:,}", f"give a whole number in {low}..{high:,}")
    return value


def plain_name(path, where, value) -> str:
    """A name that is used as one folder name: letters, digits, '_', '.',
    '+', '-', no path separator, no '..', no control character."""
    if not isinstance(value, str) or not PLAIN_NAME.fullmatch(value) or ".." in value:
        _fail(path, where, f"{value!r} is not a plain name (it names a folder under the results folder)",
              "use letters, digits and _ . + - only (no '/', no '..', no control characters), at most 64")
    return value


# libyaml's parser (the one sim_host reads these files with), several times
# faster than PyYAML's own: a report reads the robot file of every group.
YAML_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def read_yaml(path: Path, what: str):
    """A YAML file's document, or a SpecError naming the file."""
    try:
        return yaml.load(path.read_bytes().decode("utf-8"), Loader=YAML_LOADER)
    except UnicodeDecodeError as exc:
        raise SpecError(f"{path}: not a text file (byte {exc.start} is not UTF-8) (fix: name {what})") from None
    except yaml.YAMLError as exc:
        raise SpecError(f"{path}: not valid YAML: {exc} (fix: correct the syntax, or name {what})") from None
    except OSError as exc:
        raise SpecError(f"{path}: cannot read it: {exc.strerror} (fix: name {what})") from None


def inside(root: Path, path: Path) -> Path:
    """path, refused unless it lies inside the results folder root (a
    symbolic link that leads out is refused too)."""
    real, top = Path(os.path.realpath(path)), Path(os.path.realpath(root))
    if real != top and top not in real.parents:
        raise SpecError(f"{path}: outside the results folder {root} (fix: plain sweep names and labels; "
                        "no symbolic link inside the results folder that leads out of it)")
    return path


def sweep_path(name: str) -> Path:
    """A sweep by name (fig3) or by path."""
    p = Path(name)
    if p.suffix in (".yaml", ".yml"):
        return p if p.is_absolute() else ROOT / p
    return SWEEPS / f"{name}.yaml"


def load(name: str, quick: bool) -> Sweep:
    path = sweep_path(name)
    if not path.is_file():
        known = ", ".join(sorted(p.stem for p in SWEEPS.glob("*.yaml")))
        raise SpecError(f"{path}: no such sweep file (fix: use one of {known})")
    doc = read_yaml(path, "a sweep file (tools/experiments/sweeps/*.yaml)")
    if not isinstance(doc, dict):
        _fail(path, "top level", "not a mapping", "write name:, analysis:, conditions:")
    for key in doc:
        if key not in SWEEP_KEYS:
            _fail(path, f"key '{key}'", "unknown key", f"use only {', '.join(sorted(map(str, SWEEP_KEYS)))}")
    for key in ("name", "analysis", "conditions"):
        if key not in doc:
            _fail(path, "top level", f"'{key}' is missing", f"add {key}:")
    plain_name(path, "name", doc["name"])
    if not isinstance(doc["analysis"], str) or doc["analysis"] not in ANALYSES:
        _fail(path, "analysis", f"unknown analysis {doc['analysis']!r}", f"use one of {', '.join(ANALYSES)}")
    if not isinstance(doc.get("title", ""), str):
        _fail(path, "title", f"{doc['title']!r} is not a text", "write title: \"...\"")
    q = doc.get("quick") or {}
    if not isinstance(q, dict):
        _fail(path, "quick", "not a mapping", "write quick: {trials: N, iterations: N}")
    for key in q:
        if key not in QUICK_KEYS:
            _fail(path, f"quick.{key}", "unknown key", f"use only {', '.join(sorted(QUICK_KEYS))}")
    cs = doc["conditions"]
    if not isinstance(cs, list) or not cs:
        _fail(path, "conditions", "not a list of conditions, or an empty one",
              "list at least one {label: ..., experiment: ..., robots: [...], trials: N}")
    if len(cs) > MAX_CONDITIONS:
        _fail(path, "conditions", f"{len(cs):,} conditions, more than {MAX_CONDITIONS}",
              "split the sweep into several files")
    conds = [_condition(path, i, c, q if quick else {}) for i, c in enumerate(cs)]
    labels = [c.label for c in conds]
    if len(set(labels)) != len(labels):
        _fail(path, "conditions", "two conditions share a label", "give each a distinct label")
    total = sum(len(c.robots) * (c.max_trials if c.until_completed else c.trials) for c in conds)
    if total > MAX_SWEEP_TRIALS:
        _fail(path, "conditions", f"{total:,} trials in all (conditions x robots x trials), more than "
              f"{MAX_SWEEP_TRIALS:,}", "fewer trials, or split the sweep into several files")
    return Sweep(doc["name"], doc.get("title", doc["name"]), doc["analysis"], quick, conds, path)


def _condition(path: Path, i: int, c, quick: dict) -> Condition:
    where = f"conditions[{i}]"
    if not isinstance(c, dict):
        _fail(path, where, "not a mapping", "write {label: ..., experiment: ..., robots: [...], trials: N}")
    for key in c:
        if key not in CONDITION_KEYS:
            _fail(path, f"{where}.{key}", "unknown key", f"use only {', '.join(sorted(CONDITION_KEYS))}")
    for key in ("label", "experiment", "robots"):
        if key not in c:
            _fail(path, where, f"'{key}' is missing", f"add {key}:")
    if ("trials" in c) == ("until_completed" in c):
        _fail(path, where, "needs exactly one of trials and until_completed", "give one of them")
    label = plain_name(path, f"{where}.label", c["label"])
    if not isinstance(c["experiment"], str) or not (ROOT / c["experiment"]).is_file():
        _fail(path, f"{where}.experiment", f"{c['experiment']!r} does not exist",
              "name an experiment file under tools/experiments/ (relative to the top of the checkout)")
    exp = ROOT / c["experiment"]
    robots = quick.get("robots", c["robots"])
    rwhere = "quick.robots" if "robots" in quick else f"{where}.robots"
    if not isinstance(robots, list) or not robots:
        _fail(path, rwhere, "not a list of robot files, or an empty one", "list at least one, e.g. [robots/atron-crawler.yaml]")
    if len(robots) > MAX_ROBOTS:
        _fail(path, rwhere, f"{len(robots):,} robots, more than {MAX_ROBOTS}", "split the condition")
    for r in robots:
        if not isinstance(r, str) or not (ROOT / r).is_file():
            _fail(path, rwhere, f"{r!r} does not exist", "name a robot file under robots/")
        plain_name(path, rwhere, Path(r).stem)
        robot_modules(ROOT / r)
    until = _int(path, f"{where}.until_completed", quick.get("until_completed", c.get("until_completed", 0)), 0,
                 MAX_TRIALS)
    max_trials = _int(path, f"{where}.max_trials", quick.get("max_trials", c.get("max_trials", 4 * until)), 0,
                      MAX_TRIALS)
    if until and max_trials < until:
        _fail(path, f"{where}.max_trials", f"{max_trials} is fewer than until_completed {until}",
              f"give max_trials >= {until}")
    trials = until if until else _int(path, f"{where}.trials", quick.get("trials", c.get("trials")), 1, MAX_TRIALS)
    doc = _experiment(exp)
    doc = _paths_from(doc, exp.parent, ROOT)
    _overrides(path, where, c, doc)
    full = _int(exp, "iterations", doc.get("iterations", 0), 1, MAX_ITERATIONS)
    iters = full
    if "iterations" in quick:
        iters = _int(path, "quick.iterations", quick["iterations"], 1, MAX_ITERATIONS)
        if iters > full:
            _fail(path, "quick.iterations", f"{iters:,} is more than the {full} iterations of {c['experiment']} "
                  "(QUICK shrinks a sweep)", f"give at most {full}")
    doc["iterations"] = iters
    if iters != full:
        for ev in doc.get("events", []):
            ev["iteration"] = max(1, round(ev["iteration"] * iters / full))
    first = _int(path, f"{where}.first_seed_trial", c.get("first_seed_trial", 0), 0, MAX_TRIALS)
    return Condition(label, c["experiment"], list(robots), trials, until, max_trials, iters, doc, first)


def _experiment(exp: Path) -> dict:
    """The experiment file's document, refused unless it is one (a mapping
    with the keys a sweep reads; sim_host checks the rest)."""
    doc = read_yaml(exp, "a sim_host experiment file (tools/experiments/*.yaml)")
    if not isinstance(doc, dict):
        raise SpecError(f"{exp}: not an experiment file: its top level is not a mapping (fix: name a sim_host "
                        "experiment file, tools/experiments/*.yaml)")
    for key, kind in (("period", (int, float)), ("comm_step", (int, float)), ("iterations", int)):
        if not isinstance(doc.get(key), kind) or isinstance(doc.get(key), bool) or doc[key] <= 0:
            raise SpecError(f"{exp}: not an experiment file a sweep can run: '{key}' is missing or not a "
                            f"positive number (fix: give {key}:, as tools/experiments/*.yaml do)")
    events = doc.get("events", [])
    if not isinstance(events, list) or not all(isinstance(e, dict) and isinstance(e.get("iteration"), int)
                                               for e in events):
        raise SpecError(f"{exp}: events: not a list of events with an iteration each (fix: write "
                        "events: [{iteration: N, ...}], as sim_host/cosim/README.md shows)")
    return doc


def robot_modules(robot: Path) -> list[str]:
    """The robot file's module names, refused unless it is one."""
    doc = read_yaml(robot, "a robot file (robots/*.yaml)")
    mods = doc.get("modules") if isinstance(doc, dict) else None
    if not isinstance(mods, list) or not mods or not all(isinstance(m, dict) and isinstance(m.get("name"), str)
                                                         for m in mods):
        raise SpecError(f"{robot}: not a robot file: no list of modules with names (fix: name a robot file, "
                        "robots/*.yaml; `build/bin/sim_host --check FILE` checks one)")
    return [m["name"] for m in mods]


def _overrides(path: Path, where: str, c: dict, doc: dict) -> None:
    """The condition's `controller` and `links` keys, merged into the
    experiment's (sim_host checks the values themselves)."""
    for key, allowed in (("controller", None), ("links", LINK_KEYS)):
        if key not in c:
            continue
        over = c[key]
        if not isinstance(over, dict) or not over:
            _fail(path, f"{where}.{key}", "not a mapping of names to values", f"write {key}: {{name: value}}")
        for name, value in over.items():
            if allowed is not None and name not in allowed:
                _fail(path, f"{where}.{key}.{name}", "unknown key", f"use only {', '.join(sorted(allowed))}")
            if not isinstance(value, (int, float)) or isinstance(value, bool):
                _fail(path, f"{where}.{key}.{name}", f"{value!r} is not a number", "give a number")
        doc[key] = {**(doc.get(key) or {}), **over}


PATH_KEYS = ("robot", "fmu")


def _paths_from(doc: dict, folder: Path, to: Path) -> dict:
    """The experiment with its paths (relative to `folder`, as sim_host reads
    them from a file there) made relative to `to`."""
    def move(p: str) -> str:
        return p if Path(p).is_absolute() else os.path.relpath(os.path.normpath(folder / p), to)
    doc = {**doc, **{k: move(doc[k]) for k in PATH_KEYS if k in doc}}
    if "events" in doc:
        doc["events"] = [{**ev, **{k: move(ev[k]) for k in ("reconfigure", "sequence") if k in ev}}
                         for ev in doc["events"]]
    return doc


def mixed_profiles(sweep: Sweep, root: Path) -> list[str]:
    """One line per robot whose conditions run under different physics
    profiles (as sim_host chooses them): a comparison between them is
    partly one of physics."""
    by_robot: dict[str, dict[str, str]] = {}
    for c in sweep.conditions:
        exp_file = experiment_file(sweep, c, root)
        for r in c.robots:
            by_robot.setdefault(r, {})[c.label] = resolved(exp_file, r)["experiment"]["profile"]
    return [f"{sweep.path}: on {r} the conditions run under different physics profiles ("
            + ", ".join(f"{label}: {p}" for label, p in labels.items())
            + "), so their differences are partly the physics' (fix: name one profile in every experiment "
            "the sweep compares, unless the physics is what it compares)"
            for r, labels in by_robot.items() if len(set(labels.values())) > 1]


def poses_every(cond: Condition) -> float:
    own = cond.experiment_doc.get("poses_every", 0) or 0
    return own if 0 < own < SWEEP_POSES_EVERY else SWEEP_POSES_EVERY


def seed_of(experiment_name: str, robot: str, trial: int) -> int:
    """The trial's seed: a hash of experiment, robot and trial number, in
    1..2^31-1 (sim_host's range), so any machine derives the same one."""
    h = hashlib.sha256(f"{experiment_name}/{Path(robot).stem}/{trial}".encode()).digest()
    return int.from_bytes(h[:8], "big") % (2**31 - 1) + 1


def derived_experiment_file(sweep: Sweep, cond: Condition, folder: Path) -> str:
    """The derived experiment as written into `folder` for sim_host: its
    paths relative to that folder, as sim_host reads them."""
    head = f"# Generated by tools/sweep from {cond.experiment}; paths are relative to this file"
    head += " (QUICK: iterations and events scaled)\n" if sweep.quick else "\n"
    folder = folder.resolve()
    if ROOT.resolve() in folder.parents:
        doc = _paths_from(cond.experiment_doc, ROOT, folder)
    else:  # through the results folder's link to the checkout: the same text wherever both are
        doc = _paths_from(cond.experiment_doc, folder.parent.parent / CHECKOUT_LINK, folder)
    return head + yaml.safe_dump(doc, sort_keys=False)


def experiment_file(sweep: Sweep, cond: Condition, root: Path) -> Path:
    """The derived experiment as sim_host runs it, written (when it is new
    or changed) to <root>/<tag>/experiments/<label>.yaml."""
    folder = inside(root, root / sweep.tag / "experiments")
    folder.mkdir(parents=True, exist_ok=True)
    mark_results(root)
    path = inside(root, folder / f"{cond.label}.yaml")
    text = derived_experiment_file(sweep, cond, folder)
    if not path.is_file() or path.read_text() != text:
        path.write_text(text)
    return path


def resolved(exp_file: Path, robot: str) -> dict:
    """The trial's spec as the binary that runs it reads it: what `sim_host
    --resolve EXPERIMENT --robot ROBOT` prints (every default filled in, the
    physics profile chosen and resolved), its paths made relative to ROOT
    (so the spec does not depend on where the checkout or the results are),
    under "text" as canonical JSON too.  One sim_host call per file text and
    robot."""
    return _resolve(str(exp_file), exp_file.read_text(), robot)


@functools.cache
def _resolve(exp_file: str, _text: str, robot: str) -> dict:
    if not SIM_HOST.is_file():
        raise SpecError(f"{SIM_HOST}: sim_host is not built, and a sweep's trials are matched by what "
                        "`sim_host --resolve` prints (fix: run `make -j2` at the top of the checkout)")
    # As a trial names it: relative to ROOT, sim_host's working directory.
    exp = os.path.relpath(exp_file, ROOT)
    p = subprocess.run([str(SIM_HOST), "--resolve", exp, "--robot", robot], cwd=ROOT, capture_output=True,
                       text=True)
    if p.returncode != 0:
        said = p.stderr.strip().removeprefix("sim_host: error: ")
        raise SpecError(f"{exp_file}: `sim_host --resolve` refuses this experiment, derived by the sweep from its "
                        f"experiment file, on {robot}: {said}")
    doc = json.loads(p.stdout)
    e = doc["experiment"]
    e.update((k, _from_root(e[k])) for k in PATH_KEYS)
    for ev in e["events"]:
        ev.update((k, _from_root(ev[k])) for k in ("robot", "sequence") if k in ev)
    return {**doc, "text": json.dumps(doc, sort_keys=True)}


def _from_root(path: str) -> str:
    """A path sim_host opens (relative to ROOT, its working directory, or
    absolute, through the results folder's link to the checkout, say) as a
    path relative to ROOT."""
    return os.path.relpath(os.path.realpath(ROOT / path), os.path.realpath(ROOT))


def spec_hash(spec: dict, robot: str, seed: int) -> str:
    """What a finished trial must match to count: the resolved experiment
    and physics (resolved()), the bytes of the robot file and of every file
    its events load (robots to reconfigure into, sequences), and the seed."""
    h = hashlib.sha256(spec["text"].encode())
    events = spec["experiment"]["events"]
    for path in [robot] + [ev[k] for ev in events for k in ("robot", "sequence") if k in ev]:
        h.update((ROOT / path).read_bytes())
    h.update(str(seed).encode())
    return h.hexdigest()[:16]


def results_root() -> Path:
    return Path(os.environ.get("RESULTS", ROOT / "results"))


MARKER = ".gaitlearn-root"  # sim_host/cosim/cs_path.h
# In a results folder outside the checkout: a symbolic link to the checkout,
# through which the derived experiments name their robot and FMU, so their
# text (which every log holds) does not depend on where either folder is.
CHECKOUT_LINK = ".checkout"


def mark_results(root: Path) -> None:
    """The results folder as a top that sim_host records paths from, so a
    trial's log names its derived experiment as <tag>/experiments/<label>.yaml
    wherever the results are (inside the checkout or not)."""
    marker = root / MARKER
    if not marker.is_file():
        root.mkdir(parents=True, exist_ok=True)
        marker.write_text("This file marks a results folder of the gait-learning sweeps (tools/sweep):\n"
                          "sim_host records the paths of files in it relative to this folder\n"
                          "(sim_host/cosim/cs_path.h), so a trial's log does not depend on where the\n"
                          "results are kept.\n")
    link, top = root / CHECKOUT_LINK, ROOT.resolve()
    if top not in root.resolve().parents and not (link.is_symlink() and link.resolve() == top):
        link.unlink(missing_ok=True)
        link.symlink_to(top, target_is_directory=True)
