"""`make mutate`: the C campaign (mutate_c.py) and the Python one
(mutate_py.py) at once, then one table of both, per folder.  Exit status 1 when a
folder's score is under campaign.yaml's goal.  Options after `--` go to the
C driver (e.g. `-- --folder sim_host/cosim`); --all runs every site of both."""
import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
sys.path.insert(0, str(HERE))
from mutate_c import load_config, print_table  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--build", default="build")
    ap.add_argument("--all", action="store_true")
    ap.add_argument("--only", choices=("c", "python"))
    ap.add_argument("c_args", nargs="*")
    a = ap.parse_args()
    cfg, _ = load_config()
    t0 = time.monotonic()
    work = ROOT / a.build / "mutate"
    extra = ["--all"] if a.all else []
    rc = 0
    py = None
    work.mkdir(parents=True, exist_ok=True)
    if a.only != "c":   # at once with the C campaign (trees of their own); its output in py.log
        py_log = open(work / "py.log", "w")
        py = subprocess.Popen([sys.executable, str(HERE / "mutate_py.py"), "--build", a.build, *extra],
                              stdout=py_log, stderr=subprocess.STDOUT)
    if a.only != "python":
        rc |= subprocess.run([sys.executable, str(HERE / "mutate_c.py"), "--build", a.build, *extra,
                              *a.c_args]).returncode
    if py:
        rc |= py.wait()
        py_log.close()
        print(f"\n-- the Python campaign ({os.path.relpath(work / 'py.log', ROOT)}):")
        print((work / "py.log").read_text(), end="")
    rows = []
    for name, ran in (("c-report.json", a.only != "python"), ("py-report.json", a.only != "c")):
        if ran and (work / name).is_file():
            rows += json.loads((work / name).read_text())["folders"]
    print(f"\n== make mutate, {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}: seed {cfg['seed']}, "
          f"goal {cfg['goal']:.0%} of the non-equivalent mutants killed per folder")
    print_table(rows, time.monotonic() - t0, "make mutate")
    low = [r["folder"] for r in rows if r["score"] is not None and r["score"] < cfg["goal"]]
    if low:
        print(f"below the goal: {', '.join(low)}")
    return 1 if low or rc else 0


if __name__ == "__main__":
    sys.exit(main())
