#!/usr/bin/env python3
"""Plans a self-reconfiguration of an ATRON robot on the lattice and writes
it as a sequence file (format: robots/sequences/README.md).

Target, "quadruped": at rest on flat ground (lattice.rest) the robot stands
on exactly four modules, none of the body modules (--body, default the
crawler's square x1..x4), so the body is off the ground; the connection
graph differs from the start by at least one new latch (a reconfiguration,
not only a new pose); the robot is one piece after every step; and every
module stays free to turn: no loop of latches runs through a module's hinge
(lattice.Robot.locked), which would lock it and the loop's other modules.

Search order: first the authors' script (SkillLearner.selfReconfigure: two
modules turn 180 deg, four turn 90 deg, every module connects all its
connectors, the two 180-deg modules release their north connectors) over
every assignment of its roles to the robot's modules and every turning
sense, the assignments keeping most of the authors' roles (module IDs in
creation order: ussr-models.md section 7) first; where the script's own
releases leave a loop that locks modules, one more release of a male
connector that opens it; then a breadth-first search over single steps
(turn by +-90/180 deg, connect all of one module, release one connector),
shortest first, ties broken by the step order below, so the result is
deterministic.  --choose picks one of the script's shapes by its change of
the connection graph (as --enumerate names it), e.g. "+y4.2-y3.1 -x4.2-y4.5".

Usage: plan.py ROBOT OUT [--check] [--choose CHANGE]
       plan.py ROBOT --enumerate   (every shape the script reaches, a table)
"""
import argparse
import itertools
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import lattice as L  # noqa: E402

SETTLE_S = 3  # s after the last step for the robot to come to rest
# The authors' roles by module ID (creation order): IDs 4, 5 turn 180 deg,
# IDs 1, 2, 6, 7 turn 90 deg (ussr-models.md, "Faults and self-reconfiguration").
AUTHORS_180 = (4, 5)
AUTHORS_90 = (1, 2, 6, 7)


def quadruped(robot, start_edges, body):
    if not robot.connected() or set(robot.edges()) <= set(start_edges):
        return None
    r = L.rest(robot)
    if r is None:
        return None
    feet, down = r
    if len(feet) != 4 or any(robot.names[f] in body for f in feet):
        return None
    if robot.locked():
        return None
    return sorted(robot.names[f] for f in feet)


def roles_kept(a, b, c):
    """How many of the script's six roles an assignment gives to the module
    the authors gave it to (180 deg: a, b; 90 deg: c)."""
    return len({a, b} & set(AUTHORS_180)) + len(set(c) & set(AUTHORS_90))


def change(r0, r):
    """The change of the connection graph, e.g. '+y4.2-y3.1 -x4.2-y4.5'."""
    e0, e1 = set(r0.edges()), set(r.edges())
    fmt = lambda e: f"{e[0]}.{e[1]}-{e[2]}.{e[3]}"  # noqa: E731
    return " ".join([f"+{fmt(e)}" for e in sorted(e1 - e0)] +
                    [f"-{fmt(e)}" for e in sorted(e0 - e1)])


def assignments(n):
    """(a, b, c) role assignments, most roles kept first, then in module
    order."""
    out = []
    for a, b in itertools.permutations(range(n), 2):
        rest = [m for m in range(n) if m not in (a, b)]
        for c in itertools.combinations(rest, 4):
            out.append((a, b, c))
    return sorted(out, key=lambda abc: -roles_kept(*abc))


def script_plans(r0, body, stats):
    """Every plan of the authors' script (with at most one release more) that
    reaches the target, in search order: yields (kept, steps, robot, feet),
    kept = roles_kept; counts in stats the assignments x senses tried and
    those forming a connection."""
    n = len(r0.names)
    start = r0.edges()
    stats.update(tried=0, joined=0)
    for a, b, c in assignments(n):
        for senses in itertools.product((1, -1), repeat=6):
            stats["tried"] += 1
            turns = [(a, 2 * senses[0]), (b, 2 * senses[1])] + \
                    [(m, s) for m, s in zip(c, senses[2:])]
            r = r0
            for m, q in turns:
                r = r.turn(m, q)
                if r is None:
                    break
            if r is None:
                continue
            steps = [("turn", dict(turns))]
            made = []
            for m in range(n):
                r, mm = r.connect_all(m)
                if mm:
                    steps.append(("connect_all", m, mm))
                made += mm
            if not made:
                continue
            stats["joined"] += 1
            for m in (a, b):
                for k in (0, 2):
                    if (m, k) in r.links:
                        nxt = r.release(m, k)
                        if nxt.connected():
                            r = nxt
                            steps.append(("release", m, k))
            kept = roles_kept(a, b, c)
            feet = quadruped(r, start, body)
            if feet:
                yield kept, steps, r, feet
                continue
            if not r.locked():
                continue
            # One more release, of a male connector in the locking loop.
            for (m, k) in sorted(r.links):
                if not L.MALE[k]:
                    continue
                nxt = r.release(m, k)
                if not nxt.connected():
                    continue
                feet = quadruped(nxt, start, body)
                if feet:
                    yield kept, steps + [("release", m, k)], nxt, feet


def script_search(r0, body, choose=None):
    """The first script plan in search order (or the first whose change is
    `choose`).  Returns (tried, forming a connection, (steps, robot, feet)
    or None)."""
    st = {}
    for kept, steps, r, feet in script_plans(r0, body, st):
        if choose is None or change(r0, r) == choose:
            return st["tried"], st["joined"], (steps, r, feet)
    return st["tried"], st["joined"], None


def enumerate_shapes(r0, body, stats):
    """Every shape the script reaches: {change: [best roles kept, plans,
    feet, first plan's steps]}."""
    shapes = {}
    for kept, steps, r, feet in script_plans(r0, body, stats):
        ch = change(r0, r)
        if ch not in shapes:
            shapes[ch] = [kept, 0, feet, steps]
        shapes[ch][1] += 1
        shapes[ch][0] = max(shapes[ch][0], kept)
    return shapes


def describe(r0, steps):
    names = r0.names
    out = []
    for s in steps:
        if s[0] == "turn":
            out.append("turn " + " ".join(f"{names[m]} {90 * q:+d}" for m, q in s[1].items()))
        elif s[0] == "connect_all":
            out.append(f"connect_all {names[s[1]]}")
        else:
            out.append(f"release {names[s[1]]}.{s[2]}")
    return "; ".join(out)


def moves(r):
    n = len(r.names)
    for m in range(n):
        for q in (1, -1, 2):
            nxt = r.turn(m, q)
            if nxt is not None:
                yield ("turn", {m: q}), nxt
    for m in range(n):
        nxt, made = r.connect_all(m)
        if made:
            yield ("connect_all", m, made), nxt
    for (m, c) in sorted(r.links):
        if L.MALE[c]:
            nxt = r.release(m, c)
            if nxt.connected():
                yield ("release", m, c), nxt


def key(r):
    return (tuple(r.centre), tuple(sorted(r.links.items())),
            tuple(tuple(r.conn_dir(m, c) for c in (0, 1, 4, 5)) for m in range(len(r.names))))


def bfs(r0, body, depth):
    start = r0.edges()
    frontier = [(r0, [])]
    seen = {key(r0)}
    for _ in range(depth):
        nxt_frontier = []
        for r, path in frontier:
            for step, nxt in moves(r):
                k = key(nxt)
                if k in seen:
                    continue
                seen.add(k)
                p = path + [step]
                feet = quadruped(nxt, start, body)
                if feet:
                    return p, nxt, feet
                nxt_frontier.append((nxt, p))
        frontier = nxt_frontier
    return None


def to_yaml(robot_path, r0, steps, final, feet, note):
    names = r0.names
    out = ["# GENERATED by tools/reconf/plan.py - edit the planner, not this file.",
           f"# {note}",
           f"name: {os.path.splitext(os.path.basename(robot_path))[0]}-to-quadruped",
           f"robot: {robot_path}"]
    named = set()
    for s in steps:
        named |= set(s[1]) if s[0] == "turn" else {s[1]}
    held = [names[m] for m in range(len(names)) if m not in named]
    if held:
        # A module turning on its own would move the others off the plan.
        out.append(f"hold: [{', '.join(held)}]")
    out.append("steps:")
    for s in steps:
        if s[0] == "turn":
            body = ", ".join(f"{names[m]}: {90 * q}" for m, q in s[1].items())
            out.append(f"  - {{turn: {{{body}}}}}")
        elif s[0] == "connect_all":
            exp = ", ".join(f"[{names[a]}.{c}, {names[b]}.{k}]" for a, c, b, k in s[2])
            out.append(f"  - {{connect_all: {names[s[1]]}, expect: [{exp}]}}")
        else:
            out.append(f"  - {{release: {names[s[1]]}.{s[2]}}}")
    # The robot comes to rest on its new feet (it may tip onto them).
    out.append(f"  - {{wait: {SETTLE_S}}}")
    out.append("target:")
    out.append("  connections:")
    for m, c, o, k in final.edges():
        out.append(f"    - [{m}.{c}, {o}.{k}]")
    out.append(f"  feet: [{', '.join(feet)}]")
    return "\n".join(out) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("robot")
    ap.add_argument("out", nargs="?")
    ap.add_argument("--body", default="x1,x2,x3,x4")
    ap.add_argument("--depth", type=int, default=4)
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--choose", help="the script shape to write, by its change")
    ap.add_argument("--enumerate", action="store_true",
                    help="print every shape the script reaches and exit")
    a = ap.parse_args()
    body = set(a.body.split(","))
    r0 = L.Robot.load(a.robot)
    if a.enumerate:
        st = {}
        shapes = enumerate_shapes(r0, body, st)
        print(f"{st['tried']} role assignments x senses, {st['joined']} form a connection, "
              f"{sum(v[1] for v in shapes.values())} plans reach {len(shapes)} shapes "
              "with every module free")
        print("| change | roles kept (of 6) | plans | feet | first plan |")
        print("|---|---|---|---|---|")
        for ch, (kept, count, feet, steps) in sorted(shapes.items(), key=lambda kv: (-kv[1][0], kv[0])):
            print(f"| `{ch}` | {kept} | {count} | {' '.join(feet)} | {describe(r0, steps)} |")
        return
    if not a.out:
        ap.error("OUT is required unless --enumerate is given")
    tried, joined, found = script_search(r0, body, a.choose)
    note = (f"authors' script: {tried} role assignments x senses tried, {joined} form a "
            f"connection, ")
    if found:
        steps, final, feet = found
        note += "this one reaches the target" + (f" ({a.choose})" if a.choose else "")
    elif a.choose:
        sys.exit(f"plan.py: error: the authors' script reaches no shape {a.choose!r} "
                 "(fix: pick one from plan.py ROBOT --enumerate)")
    else:
        note += "none reaches the target; breadth-first search over single steps"
        res = bfs(r0, body, a.depth)
        if res is None:
            sys.exit(f"plan.py: error: no sequence of at most {a.depth} steps turns "
                     f"{a.robot} into a quadruped (fix: raise --depth)")
        steps, final, feet = res
    text = to_yaml(a.robot, r0, steps, final, feet, note)
    if a.check:
        with open(a.out) as f:
            if f.read() != text:
                sys.exit(f"plan.py: error: {a.out} differs from the planner's output "
                         "(fix: run tools/reconf/plan.py without --check)")
        print(f"{a.out}: up to date")
        return
    with open(a.out, "w") as f:
        f.write(text)
    print(f"wrote {a.out}: {len(steps)} steps; {note}")


if __name__ == "__main__":
    main()
