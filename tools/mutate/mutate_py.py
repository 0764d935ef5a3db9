"""The Python mutation campaign (tools/mutate/README.md), with cosmic-ray.

For each target of campaign.yaml's `python:` section, cosmic-ray makes
every mutant of the module in the scratch tree (BUILD/mutate/pytree, never
the work tree); this driver keeps only the mutants inside the target's
functions (the logic: rules and analysis, not plotting or I/O), samples
them with the campaign's seed if `per_target` is set, marks the listed
equivalents, and lets cosmic-ray run the target's fast tests on each.
"""
import argparse
import ast
import json
import random
import subprocess
import sys
import time
from pathlib import Path

import yaml

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
sys.path.insert(0, str(HERE))
from mutate_c import base_key, load_config, sync_tree  # noqa: E402


ANNOTATION = "an annotation: never evaluated (the module has from __future__ import annotations)"


def function_of(tree_src: str):
    """(line -> innermost function name, (line, col) -> whether it is in an
    annotation) for a module's source."""
    spans, notes = [], []
    module = ast.parse(tree_src)
    lazy = any(isinstance(n, ast.ImportFrom) and n.module == "__future__" and
               any(a.name == "annotations" for a in n.names) for n in module.body)
    for node in ast.walk(module):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            spans.append((node.lineno, node.end_lineno, node.name))
            args = node.args.posonlyargs + node.args.args + node.args.kwonlyargs + \
                [a for a in (node.args.vararg, node.args.kwarg) if a]
            notes += [a.annotation for a in args if a.annotation] + ([node.returns] if node.returns else [])
        elif isinstance(node, ast.AnnAssign):
            notes.append(node.annotation)

    def at(line):
        inner = [s for s in spans if s[0] <= line <= s[1]]
        return min(inner, key=lambda s: s[1] - s[0])[2] if inner else None

    def in_annotation(pos):
        return lazy and any((n.lineno, n.col_offset) <= tuple(pos) < (n.end_lineno, n.end_col_offset)
                            for n in notes)
    return at, in_annotation


def run_target(name, spec, tree, work, seed, per, equivalents, venv_py):
    """Every module of a target; the sample is spread over them by their
    share of the target's mutants."""
    sizes = {m: count_in_scope(m, fns, spec, tree, work, venv_py) for m, fns in spec["modules"].items()}
    total = sum(sizes.values())
    n_all, n_chosen, results = 0, 0, []
    for m, fns in spec["modules"].items():
        share = None if per is None else max(1, round(per * sizes[m] / total))
        n, c, res = run_module(name, m, fns, spec, tree, work, seed, share, equivalents, venv_py)
        n_all, n_chosen, results = n_all + n, n_chosen + c, results + res
    return n_all, n_chosen, results


def _paths(work, module):
    stem = module.replace("/", "_").removesuffix(".py")
    return work / f"{stem}.toml", work / f"{stem}.sqlite"


def init_session(module, spec, tree, work, venv_py):
    cfg, session = _paths(work, module)
    tests = " ".join(spec["tests"])
    cfg.write_text(
        "[cosmic-ray]\n"
        f'module-path = "{module}"\n'
        f"timeout = {float(spec.get('timeout_s', 60))}\n"
        "excluded-modules = []\n"
        f'test-command = "env PYTHONPATH=tools {venv_py} -m pytest -x -q -p no:cacheprovider {tests}"\n'
        "[cosmic-ray.distributor]\n"
        'name = "local"\n')
    for stale in (session, *(session.with_name(session.name + x) for x in ("-journal", "-wal", "-shm"))):
        if stale.exists():       # a stopped run's journal would make the new session read-only
            stale.unlink()
    subprocess.run([str(Path(venv_py).parent / "cosmic-ray"), "init", str(cfg), str(session)],
                   cwd=tree, check=True)
    return cfg, session


def count_in_scope(module, functions, spec, tree, work, venv_py):
    from cosmic_ray.work_db import use_db, WorkDB
    _, session = init_session(module, spec, tree, work, venv_py)
    at, _ = function_of((tree / module).read_text())
    with use_db(str(session), WorkDB.Mode.open) as db:
        return sum(1 for it in db.work_items if at(it.mutations[0].start_pos[0]) in functions)


def run_module(name, module, functions, spec, tree, work, seed, per, equivalents, venv_py):
    from cosmic_ray.work_db import use_db, WorkDB
    from cosmic_ray.work_item import WorkResult, WorkerOutcome

    cfg, session = init_session(module, spec, tree, work, venv_py)
    src = (tree / module).read_text()
    lines = src.split("\n")
    at, in_annotation = function_of(src)
    keep, equiv, keys = [], {}, {}
    with use_db(str(session), WorkDB.Mode.open) as db:
        items = list(db.work_items)
        counts = {}
        for it in items:
            m = it.mutations[0]
            fn = at(m.start_pos[0])
            if fn not in functions:
                continue
            text = " ".join(lines[m.start_pos[0] - 1].split())
            k = (fn, m.operator_name, text)
            occ = counts.get(k, 0)
            counts[k] = occ + 1
            key = f"{module}::{fn}::{m.operator_name}::{text}#{occ}"
            keys[it.job_id] = (key, m.start_pos[0], fn)
            keep.append(it.job_id)
        rng = random.Random(f"{seed}:{module}")
        chosen = set(keep if per is None or per >= len(keep) else rng.sample(sorted(keep), per))
        for it in items:
            if it.job_id not in chosen:
                db.set_result(it.job_id, WorkResult(worker_outcome=WorkerOutcome.SKIPPED))
            elif in_annotation(it.mutations[0].start_pos):
                equiv[it.job_id] = ANNOTATION
                db.set_result(it.job_id, WorkResult(worker_outcome=WorkerOutcome.SKIPPED))
            elif base_key(keys[it.job_id][0]) in equivalents:
                equiv[it.job_id] = equivalents[base_key(keys[it.job_id][0])]
                db.set_result(it.job_id, WorkResult(worker_outcome=WorkerOutcome.SKIPPED))
    subprocess.run([str(Path(venv_py).parent / "cosmic-ray"), "exec", str(cfg), str(session)],
                   cwd=tree, check=True)
    results = []
    with use_db(str(session), WorkDB.Mode.open) as db:
        for it, res in db.completed_work_items:
            if it.job_id not in chosen:
                continue
            key, line, fn = keys[it.job_id]
            if it.job_id in equiv:
                status = "equivalent"
            elif res.worker_outcome == WorkerOutcome.NORMAL:
                status = {"killed": "killed", "survived": "survived"}.get(res.test_outcome, "timed out")
            else:
                status = "timed out" if res.worker_outcome == WorkerOutcome.ABNORMAL else "killed"
            results.append({"folder": name, "key": key, "line": line, "status": status,
                            "reason": equiv.get(it.job_id), "diff": res.diff})
    return len(keep), len(chosen), results


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--build", default="build")
    ap.add_argument("--per-target", type=int, help="mutants sampled per target")
    ap.add_argument("--all", action="store_true", help="every mutant of the targets' functions")
    a = ap.parse_args()
    cfg, equivalents = load_config()
    py = cfg["python"]
    per = None if a.all else (a.per_target if a.per_target is not None else py.get("per_target"))
    work = ROOT / a.build / "mutate"
    tree = work / "pytree"              # apart from the C campaign's tree: both may run at once
    tree.mkdir(parents=True, exist_ok=True)
    sync_tree(tree)
    venv_py = str(ROOT / ".venv" / "bin" / "python")
    t0 = time.monotonic()
    rows, allres = [], []
    for name, spec in py["targets"].items():
        n, m, res = run_target(name, spec, tree, work, cfg["seed"], per, equivalents, venv_py)
        for r in res:
            print(f"{r['status']:<10} {r['key']}  (line {r['line']}) {r['reason'] or ''}", flush=True)
        c = {st: sum(1 for r in res if r["status"] == st)
             for st in ("killed", "timed out", "survived", "equivalent", "stillborn")}
        counted = c["killed"] + c["timed out"] + c["survived"]
        rows.append({"folder": name, "sites": n, "sampled": m, **c,
                     "score": (c["killed"] + c["timed out"]) / counted if counted else None})
        allres += res
    elapsed = time.monotonic() - t0
    (work / "py-report.json").write_text(json.dumps({"elapsed_s": round(elapsed, 1), "folders": rows,
                                                      "mutants": allres}, indent=1) + "\n")
    survivors = [r for r in allres if r["status"] == "survived"]
    for r in survivors:
        print(f"survived: {base_key(r['key'])}   [line {r['line']}]\n{r['diff']}")
    print(f"Python campaign: {elapsed:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
