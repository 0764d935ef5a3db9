#!/usr/bin/env python3
"""Renders each robot's built geometry to PNG (make robot-images).

sim_host --dump-geometry writes every shape's faces in world coordinates
(y up); we draw them with matplotlib from two views (3-D and top) so a person
can compare the robot with the paper's Fig. 1. Colours: ATRON north
hemisphere blue, south red (USSR colours); M-TRAN blocks grey, links black;
male connectors as dark dots, female as white dots.
"""
import argparse
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

COLOURS = {2: ["#3050d0", "#d03030"], 3: ["#909090", "#202020", "#b0b0b0"]}


def load(host, robot, settled):
    cmd = [host, "--dump-geometry", robot] + (["--settled"] if settled else [])
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def to_view(p):
    # World y is up; matplotlib's 3-D z is up: (x, y, z) -> (x, -z, y).
    return (p[0], -p[2], p[1])


def part_counts(geo):
    parts = {}
    for s in geo["shapes"]:
        parts.setdefault(s["module"], set()).add(s["part"])
    return {m: len(p) for m, p in parts.items()}


def draw(geo, path, labels=False):
    counts = part_counts(geo)
    fig = plt.figure(figsize=(11, 5.2))
    ax3 = fig.add_subplot(1, 2, 1, projection="3d")
    ax2 = fig.add_subplot(1, 2, 2)
    pts = []
    for s in geo["shapes"]:
        colour = COLOURS[3 if counts[s["module"]] == 3 else 2][s["part"]]
        faces = [[to_view(p) for p in f] for f in s["faces"]]
        pts += [p for f in faces for p in f]
        ax3.add_collection3d(Poly3DCollection(faces, facecolor=colour, edgecolor="k",
                                              linewidths=0.1, alpha=0.2 if labels else 0.85))
        for f in s["faces"]:
            ax2.fill([p[0] for p in f], [p[2] for p in f], color=colour, alpha=0.25, lw=0)
    centre = {}  # of each module's connectors, to push the labels outwards from
    for c in geo["connectors"]:
        centre.setdefault(c["module"], []).append(to_view(c["pos"]))
    centre = {m: [sum(p[i] for p in ps) / len(ps) for i in range(3)] for m, ps in centre.items()}
    for c in geo["connectors"]:
        v = to_view(c["pos"])
        ax3.scatter([v[0]], [v[1]], [v[2]], s=6, c="k" if c["male"] else "w",
                    edgecolors="k", linewidths=0.3)
        if labels:  # the index, pushed out from the module's centre to stay readable
            o = centre[c["module"]]
            name = f"{c['index']}{'m' if c['male'] else 'f'}"
            ax3.text(*[o[i] + 1.4 * (v[i] - o[i]) for i in range(3)], name, fontsize=10,
                     ha="center", va="center", zorder=10)
            ax2.annotate(name, (c["pos"][0], c["pos"][2]), fontsize=9, ha="center", va="center",
                         xytext=(0, 8 if c["pos"][1] > o[2] else -8), textcoords="offset points")
            ax2.plot([c["pos"][0]], [c["pos"][2]], "o", ms=3, mfc="k" if c["male"] else "w", mec="k")
    lo = [min(p[i] for p in pts) for i in range(3)]
    hi = [max(p[i] for p in pts) for i in range(3)]
    span = max(hi[i] - lo[i] for i in range(3)) / 2
    mid = [(hi[i] + lo[i]) / 2 for i in range(3)]
    ax3.set_xlim(mid[0] - span, mid[0] + span)
    ax3.set_ylim(mid[1] - span, mid[1] + span)
    ax3.set_zlim(0, 2 * span)
    ax3.set_box_aspect((1, 1, 1))
    ax3.set_xlabel("x (m)")
    ax3.set_ylabel("-z (m)")
    ax3.set_zlabel("y up (m)")
    ax2.set_aspect("equal")
    ax2.set_xlabel("x (m)")
    ax2.set_ylabel("z (m)")
    ax2.set_title("top view")
    fig.suptitle(f"{geo['robot']}  ({geo['file']})")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--host", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--settled", action="store_true",
                    help="draw after the robot's settle time (pose reached)")
    ap.add_argument("--labels", action="store_true",
                    help="write each connector's index (m male, f female) beside it")
    ap.add_argument("robots", nargs="+")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    for r in a.robots:
        geo = load(a.host, r, a.settled)
        path = os.path.join(a.out, os.path.splitext(os.path.basename(r))[0] + ".png")
        draw(geo, path, a.labels)
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
