"""A robot's controller network as an SSP 1.0 package.

    python tools/ssp/make_ssp.py --robot robots/atron-crawler.yaml --out build/ssp/atron-crawler.ssp
    python tools/ssp/make_ssp.py --ring 8 --fmu build/fmus/atron_basic.fmu --out ring8.ssp

The package holds `SystemStructure.ssd` and the controller FMU under
`resources/`.  It has one component per module, named after the module,
with its parameters (module_id = the module's place in the robot file, as
sim_host numbers them; seed and team_seed; the connector count of its
type; for gait tables, the actuator count and the module's initial pose)
as an inline parameter set `initialValues` on the component; every
connection `[a.i, b.j]` of the robot wires `a.msg_out[i+1]` to
`b.msg_in[j+1]` and back; and the system has the reward (`reward`,
`reward_count`) as top-level inputs wired to every component
(--no-top-level-inputs leaves them out, for importers such as ecos 0.7.2
that refuse connections from system connectors: the importer then sets
each component's reward itself).

The robot file is checked by `sim_host --check` first, and the number of
connectors of each module comes from `sim_host --dump-geometry`, so the
package uses sim_host's own reading of the robot.  The FMU must declare the
robot's module type (its vendor annotation, controller_fmu/README.md).
With --ring N the modules m1..mN are instead wired in a ring (connector 0
of each to connector 1 of the next), for importer tests.

With --physics F.fmu (`make ssp WITH_PHYSICS=1`: the robot's physics FMU,
physics_fmu/) the package is the whole robot and needs no top-level input:
a component `physics` (its period the controllers' T) gives each module its
joint angle (`angle[m,1]` -> `angle`, AtronBasic) and every module the
reward (`reward`, `reward_count`), and takes each module's actuator
commands (`mode`/`command`, or `mode[k]`/`command[k]` ->
`physics.mode[m,k]`/`command[m,k]`). docs/physics-fmu.md says how it runs
and how it compares with sim_host.

SSP 1.0 rules the schema does not check are kept too: the system and
component names are identifiers (the robot's and modules' names with every
other character mapped to `_`, so OMSimulator's importer accepts them); every
unit a connector names is defined in <ssd:Units> (copied from the FMU's
UnitDefinitions); the FMU's Enumerations are exported as <ssd:Enumerations>
and their connectors as <ssc:Enumeration>; and every input, of the system
and of each component, has the start value 0, which the FMUs read as
"nothing yet" (no reward, no message), in a parameter set `startValues` on
the system and in each component's `initialValues`.

Errors go to stderr as `make_ssp: error: ...` with exit status 2.
"""
from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from xml.sax.saxutils import quoteattr

import yaml

ROOT = Path(__file__).resolve().parents[2]
TOOL = "gait-learning"
# Which shipped FMU drives a module type by default.
DEFAULT_FMU = {"atron": "atron_basic", "atron-limited": "atron_gait_table",
               "mtran": "mtran_gait_table"}
PARAMETER_SET = "initialValues"
START_SET = "startValues"
# The inputs every module has (msg_in[c] besides), wired from the system.
REWARD_INPUTS = ("reward", "reward_count")


class SspError(Exception):
    """A bad input: the message names the file and the fix."""


@dataclass
class Module:
    name: str
    type: str
    connectors: int
    pose_deg: list[float] = field(default_factory=list)


@dataclass
class Network:
    name: str
    modules: list[Module]
    # (module a, connector i, module b, connector j), connectors 0-based
    links: list[tuple[str, int, str, int]]


@dataclass
class FmuInfo:
    path: Path
    identifier: str
    types: list[str]
    actuators: int
    variables: dict[str, ET.Element]
    default_step: float
    # unit name -> BaseUnit attributes; Enumeration name -> [(item, value)]
    units: dict[str, dict[str, str]] = field(default_factory=dict)
    enums: dict[str, list[tuple[str, int]]] = field(default_factory=dict)


def read_fmu(path: Path) -> FmuInfo:
    if not path.is_file():
        raise SspError(f"{path}: no such FMU (fix: run `make fmus`, or give --fmu)")
    with zipfile.ZipFile(path) as z:
        md = ET.fromstring(z.read("modelDescription.xml"))
    module = md.find(f"VendorAnnotations/Tool[@name='{TOOL}']/Module")
    if module is None:
        raise SspError(f"{path}: the FMU does not declare the module type it drives (no "
                       f"<VendorAnnotations><Tool name=\"{TOOL}\"><Module>) (fix: use a "
                       f"controller FMU of this project)")
    variables = {sv.get("name"): sv for sv in md.iter("ScalarVariable")}
    de = md.find("DefaultExperiment")
    units = {u.get("name"): dict(u.find("BaseUnit").attrib) if u.find("BaseUnit") is not None else {}
             for u in md.iter("Unit")}
    enums = {t.get("name"): [(i.get("name"), int(i.get("value"))) for i in t.iter("Item")]
             for t in md.iter("SimpleType") if t.find("Enumeration") is not None}
    return FmuInfo(path, md.find("CoSimulation").get("modelIdentifier"),
                   module.get("types").split(), int(module.get("actuators")), variables,
                   float(de.get("stepSize")) if de is not None else 0.05, units, enums)


def read_physics(path: Path, net: Network) -> FmuInfo:
    """A physics FMU, which must be of this robot (its variable table is)."""
    phys = read_fmu(path)
    n = sum(1 for v in phys.variables if v.startswith("angle["))
    if "period" not in phys.variables or n != len(net.modules) * phys.actuators:
        raise SspError(f"{path}: not the physics FMU of robot {net.name} ({len(net.modules)} "
                       f"modules) (fix: make physics-fmu ROBOT=<its robot file>)")
    return phys


def identifier(name: str) -> str:
    """A name as an identifier: [A-Za-z_][A-Za-z0-9_]*, every other character
    mapped to `_` (atron-crawler -> atron_crawler, 3leg -> _3leg)."""
    ident = re.sub(r"[^A-Za-z0-9_]", "_", name)
    return "_" + ident if not ident or ident[0].isdigit() else ident


def _sim_host(sim_host: Path, *args: str) -> str:
    run = subprocess.run([str(sim_host), *args], capture_output=True, text=True)
    if run.returncode != 0:
        raise SspError(run.stderr.strip() or f"{sim_host} {' '.join(args)} failed")
    return run.stdout


def robot_network(robot: Path, sim_host: Path) -> Network:
    """The modules and connections of a robot file, as sim_host reads it."""
    if not sim_host.is_file():
        raise SspError(f"{sim_host}: no sim_host binary (fix: run `make sim_host`)")
    _sim_host(sim_host, "--check", str(robot))
    geometry = json.loads(_sim_host(sim_host, "--dump-geometry", str(robot)))
    n_conn: dict[str, int] = {}
    for c in geometry["connectors"]:
        n_conn[c["module"]] = n_conn.get(c["module"], 0) + 1
    doc = yaml.safe_load(robot.read_text())
    modules = [Module(m["name"], m["type"], n_conn[m["name"]], list(m.get("pose", [])))
               for m in doc["modules"]]
    links = []
    for a, b in doc.get("connections", []):
        (ma, ca), (mb, cb) = (str(a).rsplit(".", 1), str(b).rsplit(".", 1))
        links.append((ma, int(ca), mb, int(cb)))
    return Network(doc["name"], modules, links)


def ring_network(n: int, fmu: FmuInfo) -> Network:
    if n < 2:
        raise SspError(f"--ring {n}: a ring needs at least 2 modules")
    kind = fmu.types[0]
    modules = [Module(f"m{i + 1}", kind, 2) for i in range(n)]
    links = [(f"m{i + 1}", 0, f"m{(i + 1) % n + 1}", 1) for i in range(n)]
    return Network(f"ring{n}", modules, links)


def _type(var: ET.Element) -> str:
    """The SSC type element of an FMU variable: Real with its unit,
    Enumeration with its type's name, or Integer."""
    real, enum = var.find("Real"), var.find("Enumeration")
    if real is not None:
        return f"<ssc:Real unit={quoteattr(real.get('unit'))}/>" if real.get("unit") else "<ssc:Real/>"
    if enum is not None:
        return f"<ssc:Enumeration name={quoteattr(enum.get('declaredType'))}/>"
    return "<ssc:Integer/>"


def _connector(name: str, kind: str, var: ET.Element) -> str:
    return f'        <ssd:Connector name={quoteattr(name)} kind="{kind}">{_type(var)}</ssd:Connector>\n'


def _parameter(name: str, value: float | int, var: ET.Element, fmu: FmuInfo) -> str:
    if var.find("Real") is not None:
        return (f'<ssv:Parameter name={quoteattr(name)}>'
                f'<ssv:Real value="{float(value)!r}"/></ssv:Parameter>\n')
    enum = var.find("Enumeration")
    if enum is not None:
        items = dict((v, n) for n, v in fmu.enums[enum.get("declaredType")])
        if int(value) not in items:
            raise SspError(f"{name} = {value}: not an item of {enum.get('declaredType')} "
                           f"(allowed: {sorted(items)})")
        return (f'<ssv:Parameter name={quoteattr(name)}>'
                f'<ssv:Enumeration value={quoteattr(items[int(value)])}/></ssv:Parameter>\n')
    return (f'<ssv:Parameter name={quoteattr(name)}>'
            f'<ssv:Integer value="{int(value)}"/></ssv:Parameter>\n')


def _parameter_set(name: str, values: dict[str, float | int], fmu: FmuInfo, indent: str) -> list[str]:
    out = [f'{indent}<ssd:ParameterBindings>\n',
           f'{indent}  <ssd:ParameterBinding>\n',
           f'{indent}    <ssd:ParameterValues>\n',
           f'{indent}      <ssv:ParameterSet version="1.0" name="{name}">\n',
           f'{indent}        <ssv:Parameters>\n']
    out.extend(f'{indent}          ' + _parameter(n, v, fmu.variables[n], fmu)
               for n, v in values.items())
    out.extend([f'{indent}        </ssv:Parameters>\n',
                f'{indent}      </ssv:ParameterSet>\n',
                f'{indent}    </ssd:ParameterValues>\n',
                f'{indent}  </ssd:ParameterBinding>\n',
                f'{indent}</ssd:ParameterBindings>\n'])
    return out


def input_starts(fmu: FmuInfo, n_connectors: int) -> dict[str, float | int]:
    """Start values of a module's wired inputs: 0, "nothing yet"."""
    names = list(REWARD_INPUTS) + [f"msg_in[{c + 1}]" for c in range(n_connectors)]
    return {n: 0.0 if fmu.variables[n].find("Real") is not None else 0 for n in names}


def _units_used(ssd_body: str) -> list[str]:
    return sorted(set(re.findall(r'<ssc:Real unit="([^"]+)"', ssd_body)))


def _enums_used(ssd_body: str) -> list[str]:
    return sorted(set(re.findall(r'<ssc:Enumeration name="([^"]+)"', ssd_body)))


def component_parameters(net: Network, index: int, fmu: FmuInfo, seed: int,
                         extra: dict[str, float]) -> dict[str, float | int]:
    m = net.modules[index]
    params: dict[str, float | int] = {"module_id": index, "seed": seed,
                                      "connectors": m.connectors}
    if "team_seed" in fmu.variables:
        params["team_seed"] = seed
    if "actuators" in fmu.variables:
        params["actuators"] = fmu.actuators
        for k in range(fmu.actuators):
            deg = m.pose_deg[k] if k < len(m.pose_deg) else 0.0
            params[f"pose[{k + 1}]"] = deg * 3.141592653589793 / 180.0
    params.update(extra)
    for name in params:
        var = fmu.variables.get(name)
        if var is None or var.get("causality") != "parameter":
            raise SspError(f"{name} is not a parameter of {fmu.path} (fix: see "
                           f"controller_fmu/README.md for its variables)")
    return params


def check_types(net: Network, fmu: FmuInfo, where: str) -> None:
    for m in net.modules:
        if m.type not in fmu.types:
            raise SspError(f"{where}: module {m.name} is of type {m.type}, but {fmu.path} drives "
                           f"{' '.join(fmu.types)} (fix: give --fmu build/fmus/"
                           f"{DEFAULT_FMU.get(m.type, '?')}.fmu)")


PHYSICS = "physics"


def physics_wiring(net: Network, fmu: FmuInfo, phys: FmuInfo) -> list[tuple[str, str, str, str]]:
    """(start element, start connector, end element, end connector) of every
    connection between the physics component and the controllers."""
    wires = []
    for i, m in enumerate(net.modules):
        ident = identifier(m.name)
        wires += [(PHYSICS, n, ident, n) for n in REWARD_INPUTS]
        if "angle" in fmu.variables:
            wires.append((PHYSICS, f"angle[{i + 1},1]", ident, "angle"))
            wires += [(ident, "mode", PHYSICS, f"mode[{i + 1},1]"),
                      (ident, "command", PHYSICS, f"command[{i + 1},1]")]
        else:
            for k in range(fmu.actuators):
                wires += [(ident, f"mode[{k + 1}]", PHYSICS, f"mode[{i + 1},{k + 1}]"),
                          (ident, f"command[{k + 1}]", PHYSICS, f"command[{i + 1},{k + 1}]")]
    for a, b, c, d in wires:
        for fmu_of, name in ((phys if a == PHYSICS else fmu, b), (phys if c == PHYSICS else fmu, d)):
            if name not in fmu_of.variables:
                raise SspError(f"{fmu_of.path} has no variable {name} (fix: rebuild it, or use a "
                               f"physics FMU of this robot: make physics-fmu ROBOT=...)")
    return wires


def physics_component(phys: FmuInfo, period: float, wires) -> list[str]:
    used = {b for a, b, _, _ in wires if a == PHYSICS} | {d for _, _, c, d in wires if c == PHYSICS}
    inputs = [n for n in phys.variables if n in used and phys.variables[n].get("causality") == "input"]
    # Every output but the connector states (64 on the crawler: fmpy.ssp reads
    # each connector every step); the FMU still has them.
    outputs = [n for n in phys.variables if phys.variables[n].get("causality") == "output"
               and not n.startswith("conn[")]
    body = [f'      <ssd:Component name="{PHYSICS}" type="application/x-fmu-sharedlibrary" '
            f'source="resources/{phys.identifier}.fmu">\n        <ssd:Connectors>\n']
    conns = [_connector("period", "parameter", phys.variables["period"])]
    conns += [_connector(n, "input", phys.variables[n]) for n in inputs]
    conns += [_connector(n, "output", phys.variables[n]) for n in outputs]
    body.extend("  " + c for c in conns)
    body.append('        </ssd:Connectors>\n')
    body.extend(_parameter_set(PARAMETER_SET, {"period": period}, phys, "        "))
    body.append('      </ssd:Component>\n')
    return body


def ssd_text(net: Network, fmu: FmuInfo, seed: int, extra: dict[str, float],
             stop_time: float, top_level: bool = True, physics: FmuInfo | None = None,
             period: float = 7.0) -> str:
    source = f"resources/{fmu.identifier}.fmu"
    name = identifier(net.name)
    outputs = [n for n, v in fmu.variables.items()
               if v.get("causality") == "output" and not n.startswith("msg_out")]
    wires = physics_wiring(net, fmu, physics) if physics else []
    top_level = top_level and physics is None
    what = (f"the robot: its physics ({physics.identifier}) and one {fmu.identifier} per module"
            if physics else f"the controller network: one {fmu.identifier} per module")
    body = [f'  <ssd:System name={quoteattr(name)} description="{what}, messages wired along the '
            f'connections">\n']
    if top_level:
        body.append('    <ssd:Connectors>\n')
        body.extend(_connector(n, "input", fmu.variables[n])[2:] for n in REWARD_INPUTS)
        body.append('    </ssd:Connectors>\n')
        body.extend(_parameter_set(START_SET, input_starts(fmu, 0), fmu, "    "))
    body.append('    <ssd:Elements>\n')
    for i, m in enumerate(net.modules):
        params = component_parameters(net, i, fmu, seed, extra)
        starts = input_starts(fmu, m.connectors)
        body.append(f'      <ssd:Component name={quoteattr(identifier(m.name))} '
                    f'type="application/x-fmu-sharedlibrary" source="{source}">\n'
                    '        <ssd:Connectors>\n')
        conns = [_connector(n, "parameter", fmu.variables[n]) for n in params]
        conns += [_connector(n, "input", fmu.variables[n]) for n in starts]
        if physics and "angle" in fmu.variables:
            conns.append(_connector("angle", "input", fmu.variables["angle"]))
        conns += [_connector(f"msg_out[{c + 1}]", "output", fmu.variables[f"msg_out[{c + 1}]"])
                  for c in range(m.connectors)]
        conns += [_connector(n, "output", fmu.variables[n]) for n in outputs]
        body.extend("  " + c for c in conns)
        body.append('        </ssd:Connectors>\n')
        body.extend(_parameter_set(PARAMETER_SET, {**params, **starts}, fmu, "        "))
        body.append('      </ssd:Component>\n')
    if physics:
        body.extend(physics_component(physics, period, wires))
    body.append('    </ssd:Elements>\n    <ssd:Connections>\n')
    for a, b, c, d in wires:
        body.append(f'      <ssd:Connection startElement={quoteattr(a)} startConnector={quoteattr(b)} '
                    f'endElement={quoteattr(c)} endConnector={quoteattr(d)}/>\n')
    for m in net.modules if top_level else []:
        for n in REWARD_INPUTS:
            body.append(f'      <ssd:Connection startConnector="{n}" '
                        f'endElement={quoteattr(identifier(m.name))} endConnector="{n}"/>\n')
    for a, i, b, j in net.links:
        for (sa, si, sb, sj) in ((a, i, b, j), (b, j, a, i)):
            body.append(f'      <ssd:Connection startElement={quoteattr(identifier(sa))} '
                        f'startConnector="msg_out[{si + 1}]" endElement={quoteattr(identifier(sb))} '
                        f'endConnector="msg_in[{sj + 1}]"/>\n')
    body.append('    </ssd:Connections>\n  </ssd:System>\n')
    text = "".join(body)
    out = ['<?xml version="1.0" encoding="UTF-8"?>\n',
           '<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"\n'
           '  xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"\n'
           '  xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"\n'
           f'  version="1.0" name={quoteattr(name)}\n'
           f'  generationTool="gait-learning tools/ssp/make_ssp.py">\n', text]
    enums = _enums_used(text)
    if enums:
        out.append('  <ssd:Enumerations>\n')
        for e in enums:
            items = fmu.enums.get(e) or physics.enums[e]
            out.append(f'    <ssc:Enumeration name={quoteattr(e)}>\n')
            out.extend(f'      <ssc:Item name={quoteattr(n)} value="{v}"/>\n' for n, v in items)
            out.append('    </ssc:Enumeration>\n')
        out.append('  </ssd:Enumerations>\n')
    units = _units_used(text)
    if units:
        out.append('  <ssd:Units>\n')
        for u in units:
            defs = {**(physics.units if physics else {}), **fmu.units}
            if u not in defs:
                raise SspError(f"{fmu.path}: unit {u} is used but not defined in its UnitDefinitions")
            attrs = "".join(f" {k}={quoteattr(v)}" for k, v in defs[u].items())
            out.append(f'    <ssc:Unit name={quoteattr(u)}><ssc:BaseUnit{attrs}/></ssc:Unit>\n')
        out.append('  </ssd:Units>\n')
    out.append(f'  <ssd:DefaultExperiment startTime="0" stopTime="{stop_time!r}"/>\n')
    out.append('</ssd:SystemStructureDescription>\n')
    return "".join(out)


def check_names(net: Network, where: str) -> None:
    """Distinct module names must stay distinct as identifiers."""
    seen: dict[str, str] = {}
    for m in net.modules:
        ident = identifier(m.name)
        if ident in seen and seen[ident] != m.name:
            raise SspError(f"{where}: modules {seen[ident]} and {m.name} both map to the SSP "
                           f"identifier {ident} (fix: rename one of them)")
        seen[ident] = m.name


def check_links(net: Network, where: str) -> None:
    names = {m.name: m for m in net.modules}
    for a, i, b, j in net.links:
        for mod, c in ((a, i), (b, j)):
            if mod not in names or not 0 <= c < names[mod].connectors:
                raise SspError(f"{where}: connection {a}.{i}-{b}.{j} names no connector of this robot")


def write_ssp(out: Path, ssd: str, fmu: FmuInfo, physics: FmuInfo | None = None) -> None:
    """Fixed timestamps and order, so the same inputs give the same bytes."""
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".tmp")
    files = [("SystemStructure.ssd", ssd.encode()),
             (f"resources/{fmu.identifier}.fmu", fmu.path.read_bytes())]
    if physics:
        files.append((f"resources/{physics.identifier}.fmu", physics.path.read_bytes()))
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in files:
            info = zipfile.ZipInfo(name, date_time=(2000, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            z.writestr(info, data)
    tmp.replace(out)


def parse_set(items: list[str]) -> dict[str, float]:
    extra = {}
    for item in items:
        name, sep, value = item.partition("=")
        try:
            extra[name] = float(value) if sep else float("nan")
        except ValueError:
            extra[name] = float("nan")
        if not sep or extra[name] != extra[name]:
            raise SspError(f"--set {item}: expected NAME=NUMBER")
        if extra[name] == int(extra[name]) and "." not in value and "e" not in value.lower():
            extra[name] = int(extra[name])
    return extra


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument("--robot", type=Path, help="robot file (robots/*.yaml)")
    src.add_argument("--ring", type=int, metavar="N", help="N modules wired in a ring instead")
    ap.add_argument("--fmu", type=Path, help="controller FMU (default: by the robot's module type)")
    ap.add_argument("--seed", type=int, default=7, help="seed of every module (default 7)")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="another parameter for every module, e.g. period=0.5")
    ap.add_argument("--iterations", type=int, default=20, help="DefaultExperiment length in iterations")
    ap.add_argument("--no-top-level-inputs", action="store_true",
                    help="no system connectors: the importer sets each component's reward itself "
                         "(ecos 0.7.2 refuses connections from system connectors)")
    ap.add_argument("--physics", type=Path, metavar="F.fmu",
                    help="the robot's physics FMU (make physics-fmu): the whole robot, no top-level "
                         "input")
    ap.add_argument("--sim-host", type=Path, default=ROOT / "build" / "bin" / "sim_host")
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args(argv)
    try:
        if not 0 <= args.seed <= 2147483647:
            raise SspError(f"--seed {args.seed}: allowed 0..2147483647")
        extra = parse_set(args.set)
        if args.ring is not None:
            if args.fmu is None:
                raise SspError("--ring needs --fmu")
            fmu = read_fmu(args.fmu)
            net, where = ring_network(args.ring, fmu), f"--ring {args.ring}"
        else:
            if not args.robot.is_file():
                raise SspError(f"{args.robot}: no such robot file")
            net = robot_network(args.robot, args.sim_host)
            where = str(args.robot)
            kind = net.modules[0].type
            fmu = read_fmu(args.fmu or ROOT / "build" / "fmus" / f"{DEFAULT_FMU.get(kind, kind)}.fmu")
        check_types(net, fmu, where)
        check_links(net, where)
        check_names(net, where)
        period = extra.get("period", float(fmu.variables["period"].find("Real").get("start")))
        physics = read_physics(args.physics, net) if args.physics else None
        ssd = ssd_text(net, fmu, args.seed, extra, args.iterations * period,
                       top_level=not args.no_top_level_inputs, physics=physics, period=period)
        write_ssp(args.out, ssd, fmu, physics)
    except SspError as e:
        print(f"make_ssp: error: {e}", file=sys.stderr)
        return 2
    print(f"ssp: {args.out} ({len(net.modules)} modules, {len(net.links)} connections, {fmu.identifier})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
