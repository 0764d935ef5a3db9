"""ATRON on its lattice: the state a reconfiguration plan moves through.

A module is a centre on the 0.08 m lattice and two hemispheres (north,
south), each with its own exact orientation (an integer rotation matrix).
A connector's direction, in lattice units, is where the centre of the module
it would latch to lies: north connectors at  north + e, south at -north + e,
for e one of the four lattice units across the axis (ussr-models.md section 1:
connectors 45 deg off the equator, 0.113 m between connected centres).

Moves (the vocabulary of the authors' SkillLearner.selfReconfigure):
turn a module's hemispheres by quarter turns, connect every free male
connector of a module that faces a free female one exactly, release a male
connector.  A turn moves the part of the robot on one side of the module's
hinge; it is impossible when the two sides are joined elsewhere (a loop).
Joint angle convention as in sim_host (physics/ph_group.c): the angle is the
south hemisphere's rotation about the module's local +z relative to the north.
"""
import os
import sys

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "robots"))
import gen_robots  # noqa: E402  (shares the module geometry with the generator)

NORTH, SOUTH = 0, 1


def _ivec(v):
    out = tuple(int(round(x)) for x in v)
    if any(abs(x - y) > 1e-4 for x, y in zip(v, out)):
        raise ValueError(f"{v} is not on the lattice")
    return out


def mat_vec(m, v):
    return tuple(sum(m[i][k] * v[k] for k in range(3)) for i in range(3))


def mat_mul(a, b):
    return tuple(tuple(sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3))
                 for i in range(3))


def quarter(axis, q):
    """Rotation by q quarter turns (right hand) about a unit lattice axis."""
    q %= 4
    r = ((1, 0, 0), (0, 1, 0), (0, 0, 1))
    x, y, z = axis
    # Rodrigues for 90 deg: R = a a^T + [a]x  (cos 0, sin 1).
    one = tuple(tuple(axis[i] * axis[j] + ((0, -z, y), (z, 0, -x), (-y, x, 0))[i][j]
                      for j in range(3)) for i in range(3))
    for _ in range(q):
        r = mat_mul(one, r)
    return r


# Local connector offsets (lattice units, before the module rotation):
# 2 * position / 0.08 m, then made exact.  Twisted by the robot files' own
# 45 deg about z, which is part of every ATRON module rotation.
def _local_dirs():
    out = []
    for (pos, male) in gen_robots.ATRON_CONN:
        out.append((tuple(2 * p / gen_robots.ATRON_UNIT for p in pos), male))
    return out


LOCAL = _local_dirs()
MALE = [m for _, m in LOCAL]


class Robot:
    """names, centre[m], hemi[m][h] (float 3x3 module rotation per hemisphere,
    exact after the 45 deg twist), links {(m, c): (o, k)} both ways."""

    def __init__(self, names, centre, rot, links):
        self.names = list(names)
        self.centre = [tuple(c) for c in centre]
        self.rot = [[r[0], r[1]] for r in rot]  # per module, per hemisphere
        self.links = dict(links)

    # ---- reading -------------------------------------------------------
    @classmethod
    def load(cls, path):
        with open(path) as f:
            doc = yaml.safe_load(f)
        names, centre, rot, links = [], [], [], {}
        for m in doc["modules"]:
            if not m["type"].startswith("atron"):
                raise SystemExit(f"{path}: module {m['name']} is {m['type']}; the planner "
                                 "knows ATRON only")
            names.append(m["name"])
            centre.append(_ivec(m["pos"]))
            r = gen_robots.rot_seq([(a, d) for a, d in m.get("rot", [])])
            rot.append((r, r))
        idx = {n: i for i, n in enumerate(names)}
        for a, b in doc["connections"]:
            (ma, ca), (mb, cb) = [(idx[s.split(".")[0]], int(s.split(".")[1])) for s in (a, b)]
            links[(ma, ca)] = (mb, cb)
            links[(mb, cb)] = (ma, ca)
        return cls(names, centre, rot, links)

    def copy(self):
        return Robot(self.names, self.centre, [list(r) for r in self.rot], self.links)

    # ---- geometry ------------------------------------------------------
    def conn_dir(self, m, c):
        hemi = NORTH if c < 4 else SOUTH
        return _ivec(mat_vec(self.rot[m][hemi], LOCAL[c][0]))

    def axis(self, m):
        """The module's local +z (south) in the world, exact."""
        return _ivec(mat_vec(self.rot[m][NORTH], (0, 0, 1)))

    def facing(self, m, c):
        """The free connector exactly facing (m, c), or None."""
        d = self.conn_dir(m, c)
        target = tuple(self.centre[m][i] + d[i] for i in range(3))
        for o, p in enumerate(self.centre):
            if p != target:
                continue
            for k in range(8):
                back = self.conn_dir(o, k)
                if all(target[i] + back[i] == self.centre[m][i] for i in range(3)):
                    return (o, k)
        return None

    # ---- graph ---------------------------------------------------------
    def side(self, m, hemi):
        """Modules reached from module m's hemisphere `hemi` without crossing
        m's hinge, and whether that walk comes back to m's other hemisphere
        (a loop through the hinge: the turn is impossible)."""
        def on_hemi(c):
            return (c < 4) == (hemi == NORTH)
        comp, loop = set(), False
        stack = [o for (mm, c), (o, _) in self.links.items() if mm == m and on_hemi(c)]
        while stack:
            o = stack.pop()
            if o in comp:
                continue
            comp.add(o)
            for (mm, _), (p, k) in self.links.items():
                if mm != o:
                    continue
                if p == m:
                    loop |= not on_hemi(k)
                else:
                    stack.append(p)
        return comp, loop

    def locked(self):
        """Modules that cannot turn: a loop of latches runs through the hinge
        (from one hemisphere back to the other), so the two sides cannot move
        apart.  A loop through one hemisphere only (the crawler's square,
        held by the body modules' south hemispheres) locks nothing."""
        out = []
        for m in range(len(self.names)):
            north, loop_n = self.side(m, NORTH)
            south, loop_s = self.side(m, SOUTH)
            if loop_n or loop_s or north & south:
                out.append(self.names[m])
        return out

    def connected(self):
        seen, stack = {0}, [0]
        while stack:
            m = stack.pop()
            for (mm, _), (o, _) in self.links.items():
                if mm == m and o not in seen:
                    seen.add(o)
                    stack.append(o)
        return len(seen) == len(self.names)

    def edges(self):
        """The connection graph as a sorted list of 'male.c-female.k'."""
        out = set()
        for (m, c), (o, k) in self.links.items():
            if MALE[c]:
                out.add((self.names[m], c, self.names[o], k))
        return sorted(out)

    # ---- moves ---------------------------------------------------------
    def turn(self, m, q):
        """Joint angle of module m += q quarter turns.  Returns the new robot
        or None (a loop through the hinge, or modules colliding)."""
        north_side, loop_n = self.side(m, NORTH)
        south_side, loop_s = self.side(m, SOUTH)
        if loop_n or loop_s or north_side & south_side:
            return None
        # The lighter side moves (the heavier one rests on the ground); the
        # resulting shape is the same either way.
        south_moves = len(south_side) <= len(north_side)
        ax = self.axis(m)
        r = quarter(ax, q if south_moves else -q)
        moving = south_side if south_moves else north_side
        new = self.copy()
        pivot = self.centre[m]
        for o in moving:
            rel = tuple(self.centre[o][i] - pivot[i] for i in range(3))
            new.centre[o] = tuple(pivot[i] + v for i, v in enumerate(mat_vec(r, rel)))
            new.rot[o] = [mat_mul(r, self.rot[o][0]), mat_mul(r, self.rot[o][1])]
        h = SOUTH if south_moves else NORTH
        new.rot[m][h] = mat_mul(r, self.rot[m][h])
        if len(set(new.centre)) != len(new.centre):
            return None
        if self._sweep_collides(m, moving, ax if south_moves else tuple(-a for a in ax), q):
            return None
        return new

    def _sweep_collides(self, m, moving, ax, q):
        """Whether a moving module passes through a still one on the way
        (sampled every 15 deg; centres closer than 0.105 m collide)."""
        import math
        pivot = self.centre[m]
        still = [o for o in range(len(self.names)) if o not in moving and o != m]
        steps = 6 * abs(q)
        for s in range(1, steps):
            a = math.radians(15 * s) * (1 if q > 0 else -1)
            c, sn = math.cos(a), math.sin(a)
            for o in moving:
                v = tuple(self.centre[o][i] - pivot[i] for i in range(3))
                kx = _cross(ax, v)
                d = sum(ax[i] * v[i] for i in range(3))
                p = tuple(pivot[i] + v[i] * c + kx[i] * sn + ax[i] * d * (1 - c)
                          for i in range(3))
                for t in still:
                    if sum((p[i] - self.centre[t][i]) ** 2 for i in range(3)) < (0.105 / 0.08) ** 2:
                        return True
        return False

    def connect_all(self, m):
        """Latches every free male connector of m that faces a free female
        one.  Returns (new robot, list of new links)."""
        new = self.copy()
        made = []
        for c in range(8):
            if not MALE[c] or (m, c) in new.links:
                continue
            f = new.facing(m, c)
            if f and not MALE[f[1]] and f not in new.links:
                new.links[(m, c)] = f
                new.links[f] = (m, c)
                made.append((m, c, f[0], f[1]))
        return new, made

    def release(self, m, c):
        if (m, c) not in self.links or not MALE[c]:
            return None
        new = self.copy()
        f = new.links.pop((m, c))
        new.links.pop(f)
        return new

    # ---- resting on the ground -----------------------------------------
    def feet(self):
        """Modules at the lowest level: what touches the ground if the robot
        rests as it is (no tipping)."""
        low = min(p[1] for p in self.centre)
        return [i for i, p in enumerate(self.centre) if p[1] == low]


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def rest(robot):
    """How the robot comes to rest on flat ground: the face of the convex
    hull of the module centres (all modules are the same sphere-like shape,
    so the hull of the spheres rests on the same faces) that holds the centre
    of mass above it, nearest to the robot's current down direction.
    Returns (feet: module indices on that face, down: the face's outward
    normal as a unit vector), or None if no face is stable."""
    import itertools
    import numpy as np
    pts = np.array(robot.centre, dtype=float)
    com = pts.mean(axis=0)
    best = None
    seen = set()
    for i, j, k in itertools.combinations(range(len(pts)), 3):
        nrm = np.cross(pts[j] - pts[i], pts[k] - pts[i])
        if np.linalg.norm(nrm) < 1e-9:
            continue
        nrm /= np.linalg.norm(nrm)
        side = (pts - pts[i]) @ nrm
        if side.max() > 1e-9:
            nrm, side = -nrm, -side
        if side.max() > 1e-9:
            continue  # not a hull face
        face = tuple(np.flatnonzero(np.abs(side) < 1e-9))
        if face in seen:
            continue
        seen.add(face)
        if not _com_over(pts[list(face)], com, nrm):
            continue
        score = -nrm[1]  # cos of the angle to straight down
        if best is None or score > best[0] + 1e-9:
            best = (score, list(face), nrm)
    return None if best is None else (best[1], tuple(best[2]))


def _com_over(face_pts, com, nrm):
    """COM projected along nrm strictly inside the face polygon (margin
    0.1 lattice units, 8 mm)."""
    import numpy as np
    u = face_pts[0] - com
    proj = com + nrm * (u @ nrm)
    # 2-D frame in the face plane.
    a = np.cross(nrm, [1.0, 0, 0] if abs(nrm[0]) < 0.9 else [0, 1.0, 0])
    a /= np.linalg.norm(a)
    b = np.cross(nrm, a)
    p2 = np.array([[(p - proj) @ a, (p - proj) @ b] for p in face_pts])
    if len(p2) < 3:
        return False
    # Convex hull (monotone chain), then inside test with margin.
    order = sorted(map(tuple, p2))
    def half(seq):
        h = []
        for p in seq:
            while len(h) >= 2 and ((h[-1][0] - h[-2][0]) * (p[1] - h[-2][1]) -
                                   (h[-1][1] - h[-2][1]) * (p[0] - h[-2][0])) <= 1e-12:
                h.pop()
            h.append(p)
        return h
    hull = half(order)[:-1] + half(order[::-1])[:-1]
    for (x0, y0), (x1, y1) in zip(hull, hull[1:] + hull[:1]):
        ex, ey = x1 - x0, y1 - y0
        dist = (ex * (0 - y0) - ey * (0 - x0)) / np.hypot(ex, ey)
        if dist < 0.1:
            return False
    return True
