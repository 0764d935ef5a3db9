"""Module shapes for the viewer, from the simulation's own geometry.

A run log carries it (channel GEOMETRY: the convex shapes of every part and
the connectors of each module type, in part frames, as ODE simulates them);
`from_log` turns that into what the page draws, with nothing else needed.
For another robot file (`convert_log.py --robot FILE`),
`sim_host --dump-geometry ROBOT` prints every collision shape of the built
world in world coordinates, with the pose of the part that carries it. We
move the faces back into the part's frame, so the page can place them with
the part poses of the log's POSES channel: what is drawn is what ODE
simulated. Parts of one kind (the north hemisphere of every ATRON, say) must
give the same local shape; a difference means the pose convention is broken,
and we stop rather than draw something wrong.
"""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np

# The dump prints vertices with 5 decimals (10 um); allow a few roundings.
SAME_SHAPE_TOL_M = 5e-5


class GeometryError(RuntimeError):
    """The geometry dump is missing or unusable; the message says why."""


def dump(host: Path, robot: Path) -> dict:
    """The JSON of `sim_host --dump-geometry robot` (as built, not settled)."""
    if not host.is_file():
        raise GeometryError(f"{host}: sim_host is missing (fix: run `make sim_host`)")
    r = subprocess.run([str(host), "--dump-geometry", str(robot)], capture_output=True, text=True)
    if r.returncode != 0:
        raise GeometryError(f"{robot}: sim_host --dump-geometry failed: {r.stderr.strip()}")
    try:
        return json.loads(r.stdout)
    except json.JSONDecodeError as exc:
        raise GeometryError(f"{robot}: sim_host --dump-geometry printed no JSON: {exc}") from None


def _to_local(shape: dict) -> list[np.ndarray]:
    """The shape's faces in its part's frame: p_local = R^T (p_world - pos)."""
    if "R" not in shape or "pos" not in shape:
        raise GeometryError("the geometry dump has no part poses (fix: rebuild sim_host, `make sim_host`)")
    R = np.array(shape["R"], dtype=float).reshape(3, 3)  # row-major, v' = R v
    pos = np.array(shape["pos"], dtype=float)
    return [(np.array(f, dtype=float) - pos) @ R for f in shape["faces"]]


def _same(a: list[np.ndarray], b: list[np.ndarray]) -> bool:
    return len(a) == len(b) and all(x.shape == y.shape and np.abs(x - y).max() <= SAME_SHAPE_TOL_M
                                    for x, y in zip(a, b))


def _local_shapes(geo: dict, names: list[str]) -> dict[tuple[int, int], list[list[np.ndarray]]]:
    """(module index, part) -> the part's shapes, each a list of faces, in its frame."""
    index = {n: i for i, n in enumerate(names)}
    per_part: dict[tuple[int, int], list[list[np.ndarray]]] = {}
    for s in geo["shapes"]:
        if s["module"] not in index:
            raise GeometryError(f"{geo['file']}: module {s['module']!r} is not in the log's RUN_INFO "
                                f"(fix: view the log with the robot file it was made with, --robot FILE)")
        per_part.setdefault((index[s["module"]], s["part"]), []).append(_to_local(s))
    return per_part


def _part_kinds(geo: dict, names: list[str]) -> tuple[list[list[int]], list[list[list[np.ndarray]]]]:
    """The distinct part shapes, and per module and part which one it is."""
    per_part = _local_shapes(geo, names)
    kinds: list[list[list[np.ndarray]]] = []
    table: list[list[int]] = []
    for m, name in enumerate(names):
        parts = sorted(p for (mm, p) in per_part if mm == m)
        if not parts:
            raise GeometryError(f"{geo['file']}: the geometry has no module {name!r} "
                                f"(fix: view the log with the robot file it was made with, --robot FILE)")
        row = []
        for p in parts:
            faces = _faces(per_part[(m, p)])
            k = next((i for i, kind in enumerate(kinds) if _same(_faces(kind), faces)), None)
            if k is None:
                kinds.append(per_part[(m, p)])
                k = len(kinds) - 1
            row.append(k)
        table.append(row)
    return table, kinds


def _faces(shapes: list[list[np.ndarray]]) -> list[np.ndarray]:
    return [f for s in shapes for f in s]


def _connector_parts(geo: dict, names: list[str], parts_world: dict) -> list[dict]:
    """Each connector on the part whose surface it lies on, in that part's frame."""
    index = {n: i for i, n in enumerate(names)}
    out = []
    for c in geo["connectors"]:
        m = index[c["module"]]
        p = np.array(c["pos"], dtype=float)
        best = min(parts_world[m], key=lambda part: np.linalg.norm(parts_world[m][part]["pts"] - p, axis=1).min())
        pose = parts_world[m][best]
        local = (p - pose["pos"]) @ pose["R"]
        out.append({"module": m, "part": best, "index": c["index"], "male": bool(c["male"]),
                    "pos": [round(float(v), 6) for v in local]})
    return out


def _parts_world(geo: dict, names: list[str]) -> dict:
    index = {n: i for i, n in enumerate(names)}
    parts: dict = {}
    for s in geo["shapes"]:
        entry = parts.setdefault(index[s["module"]], {}).setdefault(s["part"], {
            "pos": np.array(s["pos"], dtype=float),
            "R": np.array(s["R"], dtype=float).reshape(3, 3), "pts": []})
        entry["pts"].extend(p for f in s["faces"] for p in f)
    for mod in parts.values():
        for part in mod.values():
            part["pts"] = np.array(part["pts"], dtype=float)
    return parts


def _faces_of(shape) -> list[list[list[float]]]:
    """A GEOMETRY shape's faces as point lists (index: count, then vertices)."""
    faces, at, idx = [], 0, list(shape.index)
    while at < len(idx):
        n = idx[at]
        faces.append([[round(float(v), 6) for v in shape.point[k]] for k in idx[at + 1:at + 1 + n]])
        at += 1 + n
    return faces


def from_log(geo, names: list[str], robot_file: str) -> dict:
    """What the page draws, from a log's GEOMETRY message: one shape kind
    per (module type, part), which kind each module's parts use, and every
    module's connectors in its parts' frames."""
    if len(geo.module_type) != len(names):
        raise GeometryError(f"GEOMETRY has {len(geo.module_type)} modules but RUN_INFO {len(names)}: "
                            "the log is corrupt (fix: use an intact copy of the log)")
    kinds, first = [], []
    for t in geo.types:
        first.append(len(kinds))
        for p in range(t.n_parts):
            kinds.append([_faces_of(s) for s in t.shapes if s.part == p])
    module_parts = [[first[k] + p for p in range(geo.types[k].n_parts)] for k in geo.module_type]
    connectors = [{"module": m, "part": c.part, "index": c.index, "male": bool(c.male),
                   "pos": [round(float(v), 6) for v in c.position]}
                  for m, k in enumerate(geo.module_type) for c in geo.types[k].connectors]
    return {"robot": geo.robot, "file": robot_file, "kinds": kinds, "module_parts": module_parts,
            "connectors": connectors}


def shapes_for(geo: dict, names: list[str]) -> dict:
    """What the page draws: distinct part shapes (polygons in the part frame),
    which shape each module's parts use, and the connectors."""
    table, kinds = _part_kinds(geo, names)
    return {
        "robot": geo["robot"],
        "file": geo["file"],
        "kinds": [[[[[round(float(v), 6) for v in pt] for pt in face] for face in shape] for shape in kind]
                  for kind in kinds],
        "module_parts": table,
        "connectors": _connector_parts(geo, names, _parts_world(geo, names)),
    }
