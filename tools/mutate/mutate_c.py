"""The C mutation campaign (tools/mutate/README.md).

For each folder of campaign.yaml: every .c file in it is scanned for sites
(c_sites.py); a fixed-seed sample of them is mutated one at a time in a
scratch copy of the repository (BUILD/mutate/tree, never the work tree),
the folder's goals rebuilt there with make, and its fast suites run with a
time limit.  A mutant is killed (a suite failed), timed out (a suite passed
its limit), survived (every suite passed), equivalent (its key is in
equivalents.yaml: not built) or stillborn (it does not compile: not
counted).  Score = (killed + timed out) / (killed + timed out + survived).
"""
import argparse
import fnmatch
import glob
import json
import os
import random
import shlex
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
import c_sites  # noqa: E402

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent


def load_config():
    with open(HERE / "campaign.yaml") as f:
        cfg = yaml.safe_load(f)
    with open(HERE / "equivalents.yaml") as f:
        eq = yaml.safe_load(f) or []
    equivalents = {}
    for e in eq:
        if not e.get("reason"):
            sys.exit(f"tools/mutate/equivalents.yaml: the entry {e.get('key')!r} has no reason (fix: say why "
                     "the mutant cannot change what any caller sees)")
        equivalents[e["key"]] = e["reason"]
    return cfg, equivalents


def base_key(key):
    """The key without its occurrence number: an equivalent entry covers
    the same change on every identical line of its function."""
    return key.rsplit("#", 1)[0]


def equivalent_reason(key, equivalents):
    """The reason of the entry for this mutant: its key with the occurrence
    (one of several identical lines, say the success path's of two) or
    without it (every such line)."""
    return equivalents.get(key) or equivalents.get(base_key(key))


def folder_sites(folder):
    out = []
    for path in sorted(glob.glob(str(ROOT / folder / "*.c"))):
        rel = os.path.relpath(path, ROOT)
        out += c_sites.sites(rel, Path(path).read_text())
    return out


def draw_order(sites, seed, folder):
    """Every site of the folder in a seeded random order: the campaign
    takes them in turn until it has per_folder counted mutants (an
    equivalent or stillborn one is replaced by the next), so one survivor
    weighs 1/per_folder of the score."""
    sites = sorted(sites, key=lambda s: s.key)
    return random.Random(f"{seed}:{folder}").sample(sites, len(sites))


def sync_tree(tree):
    """Copies the repository's files (tracked and new, not ignored) into
    the scratch tree, rewriting only those whose bytes differ, and removes
    the files the repository no longer has."""
    files = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                           cwd=ROOT, check=True, capture_output=True).stdout.decode().split("\0")
    for rel in filter(None, files):
        src, dst = ROOT / rel, tree / rel
        if not src.is_file():
            continue
        data = src.read_bytes()
        if dst.is_file() and dst.read_bytes() == data:
            continue
        dst.parent.mkdir(parents=True, exist_ok=True)
        dst.write_bytes(data)
        shutil.copymode(src, dst)
    # Files the repository no longer has go (the build globs folders).
    keep = set(filter(None, files))
    for path in tree.rglob("*"):
        rel = path.relative_to(tree).as_posix()
        if rel.split("/", 1)[0] in ("build", ".venv") or not (path.is_file() or path.is_symlink()):
            continue
        if rel not in keep:
            path.unlink()
    venv = tree / ".venv"
    if not venv.exists():
        venv.symlink_to(ROOT / ".venv")


def expand(patterns, tree, build):
    """Goals or binaries: '{build}' substituted; a test source glob
    (tests/<dir>/test_*.c) stands for the binaries built from it; '!' drops."""
    out = []
    for p in patterns:
        drop = p.startswith("!")
        p = p.lstrip("!").replace("{build}", build)
        if " " in p:                          # a binary with its arguments
            names = [p]
        elif p.endswith(".c"):
            names = [f"{build}/tests/{Path(x).stem}" for x in sorted(glob.glob(str(tree / p)))]
        else:
            names = [p]
        if drop:
            out = [x for x in out if x not in names]
        else:
            out += [x for x in names if x not in out]
    return out


def run_limited(cmd, cwd, limit, log):
    """(return code or None on a timeout, seconds)."""
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, cwd=cwd, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        rc = p.wait(timeout=limit)
    except subprocess.TimeoutExpired:
        rc = None
    finally:                      # a timeout, or the campaign stopped (SIGTERM, Ctrl-C)
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
    return rc, time.monotonic() - t0


def make(tree, build, goals, log, jobs):
    cmd = ["make", "--no-print-directory", f"-j{jobs}", f"BUILD={build}"] + goals
    rc, _ = run_limited(cmd, tree, 900, log)
    return rc == 0


def test_cmd(run, cfg):
    """A Criterion binary with the campaign's arguments, or "pytest FILES"
    (the venv's, stopping at the first failure)."""
    words = shlex.split(run)
    if words[0] == "pytest":
        return [str(ROOT / ".venv" / "bin" / "python"), "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider"] \
            + words[1:]
    return words + cfg.get("criterion_args", [])


def short(run):
    return run.split("/tests/", 1)[-1]


def goals_of(runs):
    """A run entry's make goal: its binary (pytest entries name theirs in `make`)."""
    return [shlex.split(r)[0] for r in runs if not r.startswith("pytest ")]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--per-folder", type=int, help="mutants sampled per folder (campaign.yaml's per_folder)")
    ap.add_argument("--all", action="store_true", help="every site, no sampling")
    ap.add_argument("--seed", help="the sampling seed (campaign.yaml's seed)")
    ap.add_argument("--folder", action="append", help="only this folder (repeatable)")
    ap.add_argument("--match", action="append", help="only mutants whose key contains this text (repeatable: any)")
    ap.add_argument("--list", action="store_true", help="print the sampled keys and stop")
    ap.add_argument("--stop-at", metavar="HH:MM", help="UTC time to start no mutant after: each folder "
                    "gets an equal share of the time left, the unused share passing on")
    ap.add_argument("--jobs", type=int, default=2, help="make -j for each mutant's build")
    ap.add_argument("--build", default="build", help="the build folder whose mutate/ holds the scratch tree")
    ap.add_argument("--json", help="write the results here (default BUILD/mutate/c-report.json)")
    a = ap.parse_args()
    # SIGTERM unwinds like Ctrl-C: the running build or suite is killed and
    # the mutated file restored (run_mutant's finally).
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    cfg, equivalents = load_config()
    seed = a.seed if a.seed is not None else cfg["seed"]
    per = None if a.all else (a.per_folder if a.per_folder is not None else cfg["per_folder"])
    folders = cfg["folders"]
    if a.folder:
        unknown = [f for f in a.folder if f not in folders]
        if unknown:
            sys.exit(f"mutate: unknown folder {unknown[0]!r}; campaign.yaml has: {', '.join(folders)}")
        folders = {f: folders[f] for f in a.folder}

    plan = {}
    for folder in folders:
        all_sites = folder_sites(folder)
        order = draw_order(all_sites, seed, folder)
        if a.match:
            order = [s for s in order if any(m in s.key for m in a.match)]
        plan[folder] = (len(all_sites), order)
    if a.list:   # the first draws: equivalent ones (marked) are replaced, as stillborn ones will be
        for folder, (n, order) in plan.items():
            shown, counted = [], 0
            for s in order:
                if per is not None and counted == per:
                    break
                eq = equivalent_reason(s.key, equivalents) is not None
                counted += not eq
                shown.append(f"{s.key}   [line {s.line}]{'   (equivalent)' if eq else ''}")
            print(f"# {folder}: {counted} of {n} sites, in draw order")
            print("\n".join(shown))
        return 0

    work = ROOT / a.build / "mutate"
    tree = work / "tree"
    tree.mkdir(parents=True, exist_ok=True)
    build = "build"
    logdir = work / "logs"
    logdir.mkdir(exist_ok=True)
    t_start = time.monotonic()
    print(f"mutate: scratch copy in {os.path.relpath(tree, ROOT)}; seed {seed}, "
          f"{'all sites' if per is None else f'{per} sites per folder'}", flush=True)
    sync_tree(tree)

    # The baseline: every folder's goals built and suites green, timed.
    limits = {}
    with open(logdir / "baseline.log", "w") as log:
        goals = []
        for folder, spec in folders.items():
            goals += [g for g in expand(spec["make"], tree, build) + goals_of(expand(spec["run"], tree, build))
                      if g not in goals]
        if not make(tree, build, goals, log, a.jobs):
            sys.exit(f"mutate: the unmutated tree does not build (see {os.path.relpath(logdir, ROOT)}/baseline.log)")
        for folder, spec in folders.items():
            for b in expand(spec["run"], tree, build):
                if b in limits:
                    continue
                rc, secs = run_limited(test_cmd(b, cfg), tree, 1800, log)
                if rc != 0:
                    sys.exit(f"mutate: {b} fails on the unmutated tree (see "
                             f"{os.path.relpath(logdir, ROOT)}/baseline.log): fix the suite first")
                limits[b] = cfg["timeout_factor"] * secs + cfg["timeout_extra_s"]
                print(f"mutate: baseline {short(b)} {secs:.1f} s (limit {limits[b]:.0f} s)", flush=True)

    deadline = None
    if a.stop_at:
        h, m = map(int, a.stop_at.split(":"))
        now = time.gmtime()
        deadline = time.time() + ((h * 60 + m) - (now.tm_hour * 60 + now.tm_min)) * 60 - now.tm_sec
    short_of_time = []
    results = []
    total = sum(len(o) if per is None else min(per, len(o)) for _, o in plan.values())  # counted ones
    k = 0
    stopped = None
    try:   # a stopped campaign (SIGTERM, Ctrl-C) still reports what it ran
        for i_folder, (folder, (n_sites, order)) in enumerate(plan.items()):
            slot_end = None if deadline is None else time.time() + (deadline - time.time()) / (len(plan) - i_folder)
            spec = folders[folder]
            goals = expand(spec["make"], tree, build)
            if spec.get("build_runs", True):
                goals += goals_of(expand(spec["run"], tree, build))
            binaries = expand(spec["run"], tree, build)
            counted = 0
            for s in order:
                if per is not None and counted == per:
                    break
                if slot_end is not None and time.time() > slot_end:
                    short_of_time.append(f"{folder} ({counted} counted)")
                    break
                k += 1
                res = {"folder": folder, "key": s.key, "file": s.file, "line": s.line, "op": s.op}
                reason = equivalent_reason(s.key, equivalents)
                if reason:
                    res.update(status="equivalent", reason=reason)
                else:
                    t0 = time.monotonic()
                    res.update(run_mutant(s, tree, build, goals, binaries, limits, cfg, logdir / "mutant.log", a.jobs))
                    res["seconds"] = round(time.monotonic() - t0, 1)
                results.append(res)
                counted += res["status"] in ("killed", "timed out", "survived")
                extra = res.get("by") or res.get("reason") or ""
                took = f" {res['seconds']:.0f} s" if "seconds" in res else ""
                print(f"[{k}/{total}] {res['status']:<10} {s.key}  (line {s.line}) {extra}{took}", flush=True)
    except (KeyboardInterrupt, SystemExit) as e:
        stopped = f"stopped ({type(e).__name__}) after {k - 1} mutants"
        print(f"mutate: {stopped}; the table counts the finished ones", flush=True)
    elapsed = time.monotonic() - t_start
    if short_of_time:
        print(f"mutate: out of time (--stop-at {a.stop_at}) in {', '.join(short_of_time)}", flush=True)

    rows = table(plan, results)
    print_table(rows, elapsed)
    out = Path(a.json) if a.json else work / "c-report.json"
    out.write_text(json.dumps({"seed": seed, "per_folder": per, "elapsed_s": round(elapsed, 1), "stopped": stopped,
                               "short_of_time": short_of_time,
                               "folders": rows, "mutants": results}, indent=1) + "\n")
    survivors = [r for r in results if r["status"] == "survived"]
    if survivors:
        print("\nsurvivors (kill them with a test, or list them in tools/mutate/equivalents.yaml with a reason):")
        for r in survivors:
            print(f"  {base_key(r['key'])}   [line {r['line']}]")
    low = [r["folder"] for r in rows if r["score"] is not None and r["score"] < cfg["goal"]]
    if low:
        print(f"mutate: below the goal of {cfg['goal']:.0%}: {', '.join(low)}")
    return 1 if low or stopped else 0


def run_mutant(s, tree, build, goals, binaries, limits, cfg, logpath, jobs):
    path = tree / s.file
    original = path.read_text()
    try:
        path.write_text(s.apply(original))
        with open(logpath, "w") as log:
            if not make(tree, build, goals, log, jobs):
                return {"status": "stillborn"}
            for b in binaries:
                rc, secs = run_limited(test_cmd(b, cfg), tree, limits[b], log)
                if rc is None:
                    return {"status": "timed out", "by": short(b)}
                if rc != 0:
                    return {"status": "killed", "by": short(b)}
        return {"status": "survived"}
    finally:
        path.write_text(original)


def table(plan, results):
    rows = []
    for folder, (n_sites, _) in plan.items():
        rs = [r for r in results if r["folder"] == folder]
        c = {st: sum(1 for r in rs if r["status"] == st)
             for st in ("killed", "timed out", "survived", "equivalent", "stillborn")}
        detected = c["killed"] + c["timed out"]
        counted = detected + c["survived"]
        rows.append({"folder": folder, "sites": n_sites, "sampled": len(rs), **c,
                     "score": detected / counted if counted else None})
    return rows


def print_table(rows, elapsed, what="C campaign"):
    print(f"\n{'folder':<24} {'sites':>6} {'sampled':>7} {'killed':>6} {'timeout':>7} {'survived':>8} "
          f"{'equiv':>5} {'stillb':>6} {'score':>6}")
    for r in rows:
        score = f"{r['score']:.0%}" if r["score"] is not None else "-"
        print(f"{r['folder']:<24} {r['sites']:>6} {r['sampled']:>7} {r['killed']:>6} {r['timed out']:>7} "
              f"{r['survived']:>8} {r['equivalent']:>5} {r['stillborn']:>6} {score:>6}")
    print(f"{what}: {elapsed:.0f} s")


if __name__ == "__main__":
    sys.exit(main())
