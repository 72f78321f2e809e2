"""`herbertc info FILE [--json]`: what a circuit is made of, for review, editors and
scripts: its name, clock and files; its levels with their modules (entity name, file,
level, resources driven, position in each chain); sensors; actuators; parameters with
their units.  The JSON form is stable (docs/reviewing.md)."""
from __future__ import annotations

import json
import re
import sys


def register(sub) -> None:
    p = sub.add_parser("info", help="a circuit's levels, modules, chains, sensors, actuators and parameters")
    p.add_argument("file", metavar="FILE")
    p.add_argument("--json", action="store_true", help="one JSON object on stdout")
    p.set_defaults(func=cmd_info)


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
            tree = a["arbitration"].get(k, "")
            plain = set(re.findall(r"([A-Z]+)(?:\.\w+)?\(", tree)) <= {"S", "W"}  # a suppressor chain: the order says it all
            out.append(f"        {k} <- {' > '.join(v)}" + ("" if plain else f"    nodes: {tree}"))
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
    d = c.info.as_dict()
    sys.stdout.write(json.dumps(d, indent=2) + "\n" if args.json else render(d))
    return 0

