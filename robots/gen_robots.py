#!/usr/bin/env python3
"""Writes every robot file of the paper into robots/ (and checks them).

Why a generator: ATRON connector indices depend on each module's quarter
twist about its own axis, which USSR encodes in rotation constants. We place
modules exactly as the USSR builders do (ussr-models.md section 3), then pick
each module's twist so the USSR-listed connections meet male-to-female, and
write plain YAML that sim_host reads. M-TRAN connections are found
geometrically (all facing male/female pairs that touch). The scalable
millipede (4..36 legs) comes from the same builder with N leg pairs.

Usage: gen_robots.py [--out DIR] [--check]   (--check: fail if files differ)
       gen_robots.py --connector-table       (robots/README.md's ATRON table)
       gen_robots.py --new NAME --module M:X,Y,Z:NORTH ... --link A-B ... [--type T] [--out DIR]
         a new ATRON robot (robots/README.md, "A new robot"): modules at
         lattice positions with north pointing EW, WE, NS, SN, UD or DU;
         links A-B (the connectors that meet are found) or A.i-B.j.
Pure Python standard library; no numpy needed.
"""
import argparse
import math
import os
import sys

# --- rotation helpers (degrees; matrices as row tuples) ---------------------

def rot(axis, deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    i, j = (axis + 1) % 3, (axis + 2) % 3
    m = [[1.0 if r == k else 0.0 for k in range(3)] for r in range(3)]
    m[i][i], m[i][j], m[j][i], m[j][j] = c, -s, s, c
    return m


def mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def apply(m, v):
    return [sum(m[i][k] * v[k] for k in range(3)) for i in range(3)]


AX = {"x": 0, "y": 1, "z": 2}


def rot_seq(seq):
    """World-frame rotations applied in order: first entry acts first."""
    r = rot(0, 0)
    for ax, deg in seq:
        r = mul(rot(AX[ax], deg), r)
    return r

# --- module geometry (must match sim_host/module/mt_types.c) -----------------------

AU, AS = 0.0282843, 0.04
XY = [(1, 1), (-1, 1), (-1, -1), (1, -1)]
ATRON_CONN = [((a * AU, b * AU, -AS), i % 2 == 0) for i, (a, b) in enumerate(XY)] + \
             [((a * AU, b * AU, AS), i % 2 == 0) for i, (a, b) in enumerate(XY)]
MTRAN_CONN = [((-0.07, 0, 0), (-1, 0, 0), True), ((-0.0375, 0.0325, 0), (0, 1, 0), True),
              ((-0.0375, -0.0325, 0), (0, -1, 0), True), ((0.07, 0, 0), (1, 0, 0), False),
              ((0.0375, 0.0325, 0), (0, 1, 0), False), ((0.0375, -0.0325, 0), (0, -1, 0), False)]
ATRON_UNIT, MTRAN_UNIT = 0.08, 0.07

# USSR ATRON rotation names -> where north (local -z) points; the rot list
# below turns local -z onto that direction after a 45 deg + k*90 deg twist.
NORTH = {"EW": [("y", 90)], "WE": [("y", -90)], "NS": [], "SN": [("x", 180)],
         "UD": [("x", 90)], "DU": [("x", -90)]}


def atron_seq(name, twist, extra=()):
    return [("z", 45 + 90 * twist)] + NORTH[name] + list(extra)


def conn_world(mod, c):
    r = rot_seq(mod["rot"])
    if mod["type"].startswith("atron"):
        p = apply(r, ATRON_CONN[c][0])
        unit = ATRON_UNIT
    else:
        p = apply(r, MTRAN_CONN[c][0])
        unit = MTRAN_UNIT
    return [mod["pos"][i] * unit + p[i] for i in range(3)]


def dist(a, b):
    return math.sqrt(sum((a[i] - b[i]) ** 2 for i in range(3)))

# --- ATRON builder ----------------------------------------------------------

def atron_robot(name, mtype, mods, links, extra_rot=(), transform=None):
    """mods: list of (name, pos, ussr_rotation); links: (a, ca, b, cb).
    Solves each module's twist by propagation along the links."""
    tr = transform or (lambda p: p)
    table = {n: {"name": n, "type": mtype, "pos": tr(list(p)), "ussr": r}
             for n, p, r in mods}
    order = [n for n, _, _ in mods]
    twist = {order[0]: None}

    def set_rot(n, k):
        table[n]["rot"] = atron_seq(table[n]["ussr"], k, extra_rot)

    def try_first(k0):
        twist.clear()
        twist[order[0]] = k0
        set_rot(order[0], k0)
        changed = True
        while changed:
            changed = False
            for a, ca, b, cb in links:
                for fixed, cf, free, cfree in ((a, ca, b, cb), (b, cb, a, ca)):
                    if fixed in twist and free not in twist:
                        pf = conn_world(table[fixed], cf)
                        for k in range(4):
                            set_rot(free, k)
                            if dist(pf, conn_world(table[free], cfree)) < 1e-4:
                                twist[free] = k
                                changed = True
                                break
                        else:
                            return False
        return len(twist) == len(order) and all(
            dist(conn_world(table[a], ca), conn_world(table[b], cb)) < 1e-4
            for a, ca, b, cb in links)

    if not any(try_first(k) for k in range(4)):
        raise SystemExit(f"{name}: no twist assignment meets the listed links")
    for a, ca, b, cb in links:
        if ATRON_CONN[ca][1] == ATRON_CONN[cb][1]:
            raise SystemExit(f"{name}: link {a}.{ca}-{b}.{cb} joins equal genders")
    return [table[n] for n in order], links


def atron_autolink(mods, pairs):
    """Connections for neighbour pairs: the male/female connector pair that
    meets (used where USSR gives no indices)."""
    table = {m["name"]: m for m in mods}
    out = []
    for a, b in pairs:
        found = None
        for ca in range(8):
            for cb in range(8):
                if ATRON_CONN[ca][1] != ATRON_CONN[cb][1] and dist(
                        conn_world(table[a], ca), conn_world(table[b], cb)) < 1e-4:
                    found = (a, ca, b, cb)
        if not found:
            raise SystemExit(f"no male/female pair between {a} and {b}")
        out.append(found)
    return out


CRAWLER_MODS = [("x1", (0, 0, 0), "EW"), ("x2", (1, 0, -1), "NS"), ("x3", (1, 0, 1), "SN"),
                ("x4", (2, 0, 0), "WE"), ("y1", (-1, -1, 0), "DU"), ("y2", (1, -1, -2), "DU"),
                ("y3", (1, -1, 2), "DU"), ("y4", (3, -1, 0), "DU")]
CRAWLER_LINKS = [("x1", 7, "x2", 4), ("x1", 5, "x3", 6), ("x1", 2, "y1", 7), ("x2", 6, "x4", 5),
                 ("x2", 1, "y2", 6), ("x3", 4, "x4", 7), ("x3", 1, "y3", 4), ("x4", 2, "y4", 5)]


BODY_LINKS = [l for l in CRAWLER_LINKS if l[2].startswith("x")]


def quadruped(mtype, name):
    """Crawler body with the four legs turned so their axes are horizontal
    and radial (robots/README.md explains the choice)."""
    mods, body_links = atron_robot(name, mtype, CRAWLER_MODS[:4], BODY_LINKS)
    links = list(body_links)
    legs = [("x1", "y1", (-1, -1, 0), "EW"), ("x2", "y2", (1, -1, -2), "NS"),
            ("x3", "y3", (1, -1, 2), "SN"), ("x4", "y4", (3, -1, 0), "WE")]
    for body, leg, pos, r in legs:
        m = {"name": leg, "type": mtype, "pos": list(pos), "ussr": r}
        mods.append(m)
        for k in range(4):
            m["rot"] = atron_seq(r, k)
            try:
                links += atron_autolink(mods, [(body, leg)])
                break
            except SystemExit:
                continue
        else:
            raise SystemExit(f"{name}: leg {leg} cannot attach to {body}")
    return mods, links


def snake(mtype, n):
    mods = [(f"s{i}", (i, 0, i), "EW" if i % 2 == 0 else "NS") for i in range(n)]
    links = [(f"s{i}", 5 if i % 2 == 0 else 6, f"s{i+1}", 0 if i % 2 == 0 else 3)
             for i in range(n - 1)]
    return atron_robot(f"snake{n}", mtype, mods, links)


def millipede(mtype, pairs):
    mods, links = [], []
    for i in range(pairs):
        mods += [(f"spine{i}", (0, 2 * i, 0), "UD"), (f"xleg{i}", (1, 1 + 2 * i, 0), "WE"),
                 (f"yleg{i}", (-1, 1 + 2 * i, 0), "EW"), (f"xfoot{i}", (2, 1 + 2 * i, 1), "NS"),
                 (f"yfoot{i}", (-2, 1 + 2 * i, 1), "SN")]
        links += [(f"spine{i}", 1, f"xleg{i}", 6), (f"spine{i}", 3, f"yleg{i}", 6),
                  (f"xleg{i}", 3, f"xfoot{i}", 0), (f"yleg{i}", 1, f"yfoot{i}", 4)]
        if i + 1 < pairs:
            links += [(f"xleg{i}", 4, f"spine{i+1}", 5), (f"yleg{i}", 4, f"spine{i+1}", 7)]
    # USSR builds the millipede upright and turns it +90 deg about x.
    rx = rot(0, 90)
    return atron_robot(f"millipede{pairs}", mtype, mods, links, extra_rot=[("x", 90)],
                       transform=lambda p: [round(v, 9) + 0.0 for v in apply(rx, p)])

# --- which way each ATRON connector faces -----------------------------------

def step_of(seq, c):
    """The lattice step from an ATRON module turned by seq to the neighbour
    its connector c meets (twice the connector's offset, in lattice units)."""
    return tuple(round(2 * v / ATRON_UNIT) for v in apply(rot_seq(seq), ATRON_CONN[c][0]))


def step_name(d):
    return "".join(f"{'+' if v > 0 else '-'}{'xyz'[i]}" for i, v in enumerate(d) if v)


def connector_table():
    """Markdown: for each way north points and each quarter twist k, the rot
    a robot file gives and the step to the neighbour each connector meets."""
    rows = ["| north | k | rot | " + " | ".join(f"{c}{'m' if ATRON_CONN[c][1] else 'f'}" for c in range(8)) + " |",
            "|---|---|---|" + "---|" * 8]
    for name in ("EW", "WE", "NS", "SN", "UD", "DU"):
        for k in range(4):
            seq = atron_seq(name, k)
            rot_s = "[" + ", ".join(f"[{ax}, {fmt_num(d)}]" for ax, d in seq) + "]"
            rows.append(f"| {name} | {k} | `{rot_s}` | " +
                        " | ".join(step_name(step_of(seq, c)) for c in range(8)) + " |")
    return "\n".join(rows) + "\n"


# --- a new ATRON robot (--new) ----------------------------------------------

def parse_module(text):
    """M:X,Y,Z:NORTH -> (name, pos, north)."""
    try:
        name, pos, north = text.split(":")
        xyz = tuple(float(v) for v in pos.split(","))
    except ValueError:
        raise SystemExit(f"--module {text}: not NAME:X,Y,Z:NORTH (fix: e.g. x1:0,0,0:EW)") from None
    if len(xyz) != 3 or north not in NORTH:
        raise SystemExit(f"--module {text}: needs three coordinates and north one of "
                         f"{', '.join(NORTH)} (fix: e.g. x1:0,0,0:EW)")
    return name, xyz, north


def parse_link(text):
    """A-B or A.i-B.j -> (a, i or None, b, j or None)."""
    ends = []
    for end in text.split("-"):
        n, _, c = end.partition(".")
        if not n or (c and not c.isdigit()) or (c and int(c) > 7):
            raise SystemExit(f"--link {text}: not A-B or A.i-B.j with i, j in 0..7 (fix: e.g. x1-x2)")
        ends.append((n, int(c) if c else None))
    if len(ends) != 2:
        raise SystemExit(f"--link {text}: not A-B or A.i-B.j (fix: e.g. x1-x2 or x1.7-x2.4)")
    return ends[0][0], ends[0][1], ends[1][0], ends[1][1]


def meeting(ma, ca, mb, cb):
    """The (ca, cb) male/female pairs of the two placed modules that meet,
    within the given ends (None: any)."""
    return [(i, j) for i in ([ca] if ca is not None else range(8))
            for j in ([cb] if cb is not None else range(8))
            if ATRON_CONN[i][1] != ATRON_CONN[j][1] and dist(conn_world(ma, i), conn_world(mb, j)) < 1e-4]


def atron_new(mtype, mods, links):
    """Each module's twist by propagation from the first (twist 0) along the
    links, then each link's connectors: the pair that meets."""
    table = {n: {"name": n, "type": mtype, "pos": list(p), "north": r} for n, p, r in mods}
    for a, _, b, _ in links:
        for n in (a, b):
            if n not in table:
                raise SystemExit(f"--link {a}-{b}: no --module {n} (fix: add it, or correct the name)")
    first = mods[0][0]
    table[first]["rot"] = atron_seq(table[first]["north"], 0)
    done, changed = {first}, True
    while changed:
        changed = False
        for a, ca, b, cb in links:
            for fixed, cf, free, cfree, flip in ((a, ca, b, cb, False), (b, cb, a, ca, True)):
                if fixed not in done or free in done:
                    continue
                for k in range(4):
                    table[free]["rot"] = atron_seq(table[free]["north"], k)
                    if meeting(table[fixed], cf, table[free], cfree):
                        done.add(free)
                        changed = True
                        break
                else:
                    raise SystemExit(f"--link {a}-{b}: no twist of {free} makes a male and a female "
                                     f"connector meet (fix: check the two modules' positions and north; "
                                     f"robots/README.md, \"ATRON connectors\")")
    lost = [n for n, _, _ in mods if n not in done]
    if lost:
        raise SystemExit(f"modules {', '.join(lost)} are linked to nothing reached from {first} "
                         "(fix: add a --link so the robot is one piece)")
    out = []
    for a, ca, b, cb in links:
        pairs = meeting(table[a], ca, table[b], cb)
        if not pairs:
            raise SystemExit(f"--link {a}-{b}: no male and female connector meet (fix: check the "
                             "positions, or name the connectors that face each other)")
        out.append((a, pairs[0][0], b, pairs[0][1]))
    return [table[n] for n, _, _ in mods], out


# --- M-TRAN builder ---------------------------------------------------------

# jME fromAngles(ax, ay, az) = qY qZ qX: x acts first, then z, then y.
ORI = {"ORI2": (-90, 0, 0), "ORI3": (-90, 90, 0), "ORI2Y": (270, 180, 0),
       "ORI3Y": (-90, 270, 0), "ORI2X": (180, 0, 0), "ORI3X": (180, 90, 0),
       "ORI2XY": (180, 180, 0), "ORI3XY": (180, 270, 0)}


def mtran_seq(ori):
    ax, ay, az = ORI[ori]
    return [s for s in (("x", ax), ("z", az), ("y", ay)) if s[1] != 0]


def mtran_robot(mods):
    table = [{"name": n, "type": "mtran", "pos": list(p), "rot": mtran_seq(o),
              "pose": list(pose)} for n, p, o, pose in mods]
    links = []
    for a in table:
        for b in table:
            if a is b:
                continue
            for ca in range(3):
                for cb in range(3, 6):
                    if dist(conn_world(a, ca), conn_world(b, cb)) < 0.006:
                        links.append((a["name"], ca, b["name"], cb))
    return table, links


def caterpillar():
    return mtran_robot([(f"c{k}", (2 * k, 0, 0), "ORI2", (0, 0)) for k in range(6)])


MINI = [("x1", (0, 0, 0), "ORI3"), ("y1", (1, 0, 2), "ORI3Y"),
        ("z1", (-0.5, 0, 1.5), "ORI2"), ("o1", (1.5, 0, 0.5), "ORI2Y")]


def mini_walker():
    return mtran_robot([(n, p, o, (-45, 45)) for n, p, o in MINI])


def walker():
    ring = [(n, p, o, (-30, 30)) for n, p, o in MINI]
    legs = [("x2", (0, 0, -2), "ORI3X"), ("y2", (1, 0, 4), "ORI3XY"),
            ("z2", (-2.5, 0, 1.5), "ORI2X"), ("o2", (3.5, 0, 0.5), "ORI2XY")]
    return mtran_robot(ring + [(n, p, o, (0, 0)) for n, p, o in legs])

# The authors' fall tests (MTRANLearningSimulation.java:84-104), sampled every
# 100 steps of 0.005 s: WALKER, module 6 in creation order (x1, x2, y1, y2,
# z1, z2, o1, o2, lines 183-191) is o1, fallen when its y is below -0.45 m,
# 5 cm above USSR's floor at -0.5 m; MINI, module 0 (x1) fallen when its
# jME bank angle (Quaternion.toAngles()[0]) is above 0. Counts are
# cumulative; the run exits after more than 25. The caterpillar has none.
FALLS = {
    "mtran-walker": "{module: o1, below_m: 0.05, every: 0.5, more_than: 25}",
    "mtran-mini-walker": "{module: x1, bank_above_deg: 0, every: 0.5, more_than: 25}",
}

# --- output -----------------------------------------------------------------

def fmt_num(v):
    v = round(v, 6) + 0.0
    return str(int(v)) if v == int(v) else repr(v)


GENERATED = "# GENERATED by robots/gen_robots.py - edit the generator, not this file."


def to_yaml(name, desc, mods, links, params, header=GENERATED):
    out = [header, f"name: {name}", f"description: \"{desc}\"", "modules:"]
    for m in mods:
        rot_s = ", ".join(f"[{ax}, {fmt_num(d)}]" for ax, d in m["rot"])
        pos_s = ", ".join(fmt_num(v) for v in m["pos"])
        line = f"  - {{name: {m['name']}, type: {m['type']}, pos: [{pos_s}], rot: [{rot_s}]"
        if any(m.get("pose", [])):
            line += ", pose: [" + ", ".join(fmt_num(v) for v in m["pose"]) + "]"
        out.append(line + "}")
    out.append("connections:")
    out += [f"  - [{a}.{ca}, {b}.{cb}]" for a, ca, b, cb in links]
    if params:
        out.append("parameters:")
        out += [f"  {k}: {v}" for k, v in params.items()]
    if name in FALLS:
        out.append(f"falls: {FALLS[name]}   # the authors' fall test (robots/README.md)")
    return "\n".join(out) + "\n"


def robots():
    r = {}
    m, l = atron_robot("crawler", "atron", CRAWLER_MODS, CRAWLER_LINKS)
    r["atron-crawler"] = ("ATRON crawler (USSR WALKER1 / buildCrawler), paper Fig. 1(a)", m, l, {})
    m, l = quadruped("atron", "quadruped")
    r["atron-quadruped"] = ("ATRON quadruped after self-reconfiguration, paper Fig. 1(b)", m, l, {})
    m, l = quadruped("atron-limited", "quadrupedal")
    r["atron-quadrupedal-gt"] = ("Gait-table quadrupedal, joint-limited ATRON (paper V-C)", m, l, {})
    m, l = snake("atron-limited", 7)
    r["atron-snake7"] = ("Snake, 7-module chain, joint-limited ATRON (paper V-C)", m, l, {})
    m, l = snake("atron", 7)  # the basic strategy's rotations need full-turn modules
    r["atron-snake7-basic"] = ("Snake, 7-module chain, ATRON, for the basic strategy (paper V-C: it entangles)", m, l, {})
    for n in (2, 3):
        m, l = millipede("atron-limited", n)
        r[f"atron-millipede{n}"] = (f"Millipede-{n}, {n} leg pairs, joint-limited ATRON (paper V-C)", m, l, {})
    for legs in range(4, 37, 4):
        m, l = millipede("atron", legs // 2)
        r[f"atron-millipede-L{legs:02d}"] = (
            f"Scalable millipede, {legs} legs = {legs // 2} leg pairs = {5 * legs // 2} modules (paper V-B, Fig. 1(d))",
            m, l, {})
    m, l = caterpillar()
    r["mtran-caterpillar"] = ("M-TRAN caterpillar, 6 modules (paper V-D)", m, l, {})
    m, l = mini_walker()
    r["mtran-mini-walker"] = ("M-TRAN mini walker, 4-module ring (paper V-D)", m, l, {"settle": 3.0})
    m, l = walker()
    # With USSR's pose convention the walker's ring lifts the body onto the
    # four feet; under the exact solver the closed ring takes about 7 s to
    # reach its pose (sim_host/README.md, "M-TRAN pose convention").
    r["mtran-walker"] = ("M-TRAN walker, ring plus 4 legs (paper V-D)", m, l, {"settle": 8.0})
    return r


def new_robot(a):
    """--new: one robot file from the command line, written to --out."""
    if not a.module or not a.link:
        raise SystemExit("--new needs --module and --link (fix: see robots/README.md, \"A new robot\")")
    mods, links = atron_new(a.type, [parse_module(m) for m in a.module], [parse_link(l) for l in a.link])
    command = " ".join(["robots/gen_robots.py --new", a.new] + [f"--module {m}" for m in a.module] +
                       [f"--link {l}" for l in a.link] + ([f"--type {a.type}"] if a.type != "atron" else []))
    text = to_yaml(a.new, f"{len(mods)} {a.type} modules (gen_robots.py --new)", mods, links, {},
                   header=f"# Written by: {command}")
    path = os.path.join(a.out, a.new + ".yaml")
    with open(path, "w") as f:
        f.write(text)
    print(f"wrote {path}: {len(mods)} modules, {len(links)} connections "
          f"(check it: build/bin/sim_host --check {path})")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--connector-table", action="store_true", help="print the ATRON connector table")
    ap.add_argument("--new", metavar="NAME", help="write a new ATRON robot NAME.yaml")
    ap.add_argument("--module", action="append", metavar="M:X,Y,Z:NORTH")
    ap.add_argument("--link", action="append", metavar="A-B")
    ap.add_argument("--type", default="atron", choices=["atron", "atron-limited"])
    a = ap.parse_args()
    if a.connector_table:
        sys.stdout.write(connector_table())
        return
    if a.new:
        new_robot(a)
        return
    stale = []
    for name, (desc, mods, links, params) in robots().items():
        text = to_yaml(name, desc, mods, links, params)
        path = os.path.join(a.out, name + ".yaml")
        if a.check:
            if not os.path.exists(path) or open(path).read() != text:
                stale.append(path)
            continue
        with open(path, "w") as f:
            f.write(text)
        print(f"wrote {path}: {len(mods)} modules, {len(links)} connections")
    if stale:
        sys.exit("stale robot files (run robots/gen_robots.py): " + ", ".join(stale))


if __name__ == "__main__":
    main()
