"""`herbertc info FILE [--json]`: what a circuit is made of, for review, editors and
scripts: its name, clock and files; its levels with their modules (entity name, file,
level, resources driven, position in each chain); sensors; actuators; parameters with
their units.  The JSON form is stable (docs/reviewing.md)."""
from __future__ import annotations

import json
import os
import sys


def register(sub) -> None:
    p = sub.add_parser("info", help="a circuit's levels, modules, chains, sensors, actuators and parameters")
    p.add_argument("file", metavar="FILE")
    p.add_argument("--json", action="store_true", help="one JSON object on stdout")
    p.set_defaults(func=cmd_info)


def _rel(path: str) -> str:
    try:
        return os.path.relpath(path)
    except ValueError:
        return path


def describe(c) -> dict:
    """The circuit as plain data (what --json prints)."""
    from .semdiff import actuator_roots, priority
    chains: dict[str, list[str]] = {}
    for a in sorted(c.actuators.values(), key=lambda a: a.name):
        for w, root in actuator_roots(a).items():
            chains[a.name + (f".{w}" if w else "")] = priority(root)

    def module(m) -> dict:
        return {"name": m.name, "file": _rel(m.span.file), "level": m.level,
                "drives": [o.target for o in m.outputs],
                "chains": {k: v.index(m.name) + 1 for k, v in chains.items() if m.name in v},
                "packets": "once" if m.once else (f"every {m.every.ticks} ticks" if m.every else "every tick"),
                "mode": None if m.mode is None else f"{m.mode.kind} for {m.mode.duration.ticks} ticks"}

    levels = []
    for lv, mods in c.levels.items():
        file = c.modules[mods[0]].span.file if mods else ""
        levels.append({"name": lv, "file": _rel(file), "modules": [module(c.modules[m]) for m in mods]})
    loose = [module(m) for m in c.modules.values() if m.level is None]
    sensors = [{"name": s.name, "type": str(s.type), "file": _rel(s.span.file),
                "rate_hz": float(s.rate_hz) if s.rate_hz else None,
                "unit": str(s.unit) if s.unit else None} for s in sorted(c.sensors.values(), key=lambda s: s.name)]
    actuators = []
    for a in sorted(c.actuators.values(), key=lambda a: a.name):
        actuators.append({"name": a.name, "type": str(a.type), "file": _rel(a.span.file),
                          "idle": a.idle_text, "expire_ticks": a.expire.ticks,
                          "chains": {k: v for k, v in chains.items() if k == a.name or k.startswith(a.name + ".")}})
    params = []
    for p in sorted(c.params.values(), key=lambda p: p.name):
        params.append({"name": p.name, "file": _rel(p.span.file), "kind": p.kind, "written": p.source_text,
                       "unit": "ticks" if p.kind == "duration" else str(p.type),
                       "value": c.param_values.get(p.name, p.default)})
    from .hardware.partition import partition
    from .hardware.report import describe as describe_boards
    return {"boards": describe_boards(partition(c)), "circuit": c.name, "clock_hz": float(c.clock_hz), "files": [_rel(f) for f in c.files],
            "namespaces": {_rel(f): ns for f, ns in c.names.ns_of_file.items()},
            "levels": levels, "modules_outside_levels": loose,
            "sensors": sensors, "actuators": actuators, "params": params}


def render(d: dict) -> str:
    out = [f"circuit {d['circuit']}  clock {d['clock_hz']:g} Hz",
           "files: " + ", ".join(f"{f} ({d['namespaces'].get(f, '?')})" for f in d["files"]), ""]

    def mod_line(m: dict) -> str:
        pos = ", ".join(f"{k} #{i}" for k, i in m["chains"].items())
        return f"    {m['name']:<16} -> {', '.join(m['drives']):<12} {pos:<24} {m['file']}"
    for lv in d["levels"]:
        out.append(f"level {lv['name']} ({lv['file']})")
        out += [mod_line(m) for m in lv["modules"]]
    if d["modules_outside_levels"]:
        out.append("modules outside any level")
        out += [mod_line(m) for m in d["modules_outside_levels"]]
    out.append("")
    out.append("sensors")
    for s in d["sensors"]:
        extra = (f" @ {s['rate_hz']:g} Hz" if s["rate_hz"] else "") + (f" unit {s['unit']}" if s["unit"] else "")
        out.append(f"    {s['name']:<16} {s['type']}{extra}")
    out.append("actuators")
    for a in d["actuators"]:
        out.append(f"    {a['name']:<16} {a['type']}  idle {a['idle']}")
        for k, v in a["chains"].items():
            out.append(f"        {k} <- {' > '.join(v)}")
    if d["params"]:
        out.append("params")
        for p in d["params"]:
            out.append(f"    {p['name']:<24} = {p['written']:<10} ({p['value']} {p['unit']})")
    from .hardware.report import render as render_boards
    return "\n".join(out) + "\n" + render_boards(d["boards"])


def cmd_info(args) -> int:
    from .cli_review import _compile
    c = _compile(args.file, warnings=False)
    if c is None:
        return 1
    d = describe(c)
    sys.stdout.write(json.dumps(d, indent=2) + "\n" if args.json else render(d))
    return 0

