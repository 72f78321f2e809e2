"""The partition for people and scripts: `herbertc info` (its "boards" section),
`herbertc diagram --boards` (boards as clusters, serial lines as cables) and
`herbertc check --hardware` (budgets as warnings W0901)."""
from __future__ import annotations

from .. import ir
from .budget import budget
from .partition import Act, Hw, Loc, Partition, Sw, partition


def _place(lc: Loc) -> str:
    if isinstance(lc, Sw):
        return lc.board
    if isinstance(lc, Hw):
        return f"{lc.board}/{lc.node} ({lc.kind[0].upper()})"
    return f"actuator {lc.actuator}"


def describe(p: Partition) -> dict:
    """Boards, hardware nodes, lines and budgets as plain data (`info --json`'s "boards")."""
    boards = []
    for b in p.boards.values():
        bu = budget(p, b)
        boards.append({"name": b.name, "type": b.type.name, "declared": b.name in p.circuit.boards,
                       "modules": list(b.modules),
                       "software_nodes": len(b.software_nodes),
                       "hardware_nodes": [{"node": h.node, "kind": h.kind, "chain": len(h.members),
                                           "inferior": p.lines[h.inferior].name}
                                          for h in p.hardware() if h.board == b.name],
                       "budget": {"state_bytes": bu.state_bytes, "ram_bytes": b.type.ram_bytes,
                                  "ops_per_packet": bu.ops_per_packet, "ops_limit": b.type.ops_per_packet,
                                  "serial_in": bu.serial_in, "serial_out": bu.serial_out,
                                  "suppressors": bu.suppressors},
                       "over": bu.over(b)})
    lines = [{"name": ln.name, "width": ln.width, "from": _place(ln.src), "to": [_place(d) for d in ln.dests]}
             for ln in sorted(p.lines.values(), key=lambda ln: ln.name)]
    return {"boards": boards, "lines": lines, "order": p.order()}


def render(d: dict) -> str:
    declared = any(b.get("declared") for b in d["boards"])
    out = ["boards (as declared; one per other level)" if declared else "boards (one level per board, TR 1151 §2.3)"]
    for b in d["boards"]:
        bu = b["budget"]
        out.append(f"    board {b['name']:<12} {b['type']}: {len(b['modules'])} modules, "
                   f"{bu['state_bytes']}/{bu['ram_bytes']} bytes, ~{bu['ops_per_packet']}/{bu['ops_limit']} ops/packet, "
                   f"{bu['serial_in']} in / {bu['serial_out']} out, {bu['suppressors']} hardware suppressor(s)"
                   + ("  OVER: " + "; ".join(b["over"]) if b["over"] else ""))
        for h in b["hardware_nodes"]:
            out.append(f"        hardware {h['kind']} {h['node']} (a chain of {h['chain']}) <- inferior {h['inferior']}")
    out.append("serial lines")
    for ln in d["lines"]:
        out.append(f"    {ln['name']:<28} {ln['from']} -> {', '.join(ln['to'])}")
    return "\n".join(out) + "\n"


def budget_warnings(c: ir.Circuit, diags) -> None:
    """One warning per board over its limits, at its `board` declaration or its first module."""
    p = partition(c)
    for b in p.boards.values():
        over = budget(p, b).over(b)
        if over:
            spec = c.boards.get(b.name)  # a declared board: at its declaration, else at its first module
            span = spec.span if spec is not None else c.modules[b.modules[0]].span if b.modules else None
            diags.warning("W0901", f"board {b.name} ({b.type.name}) is over budget: " + "; ".join(over), span,
                          help=f"move modules to another board, or raise the limits of board type {b.type.name} "
                               f"(its `board type`, or -P board.{b.type.name}.LIMIT=N; docs/multiprocessor.md)")


CABLE = {"color": "gray30", "penwidth": "3", "style": "bold", "arrowhead": "dot"}


def board_model(c: ir.Circuit, agents: bool = False):
    """The diagram model with boards as clusters (hardware nodes drawn on their board,
    doubled) and every edge that crosses between places drawn as a cable."""
    from ..diagram import build
    from ..diagram.model import Model, Vertex, vid
    p = partition(c)
    m = build(c, agents)
    out = Model(m.name, m.title + " — on boards")
    out.clusters = {b: {"label": f"board {b} ({p.boards[b].type.name})"} for b in p.boards}

    members: dict[str, str] = {}  # a collapsed vertex (a space table) -> one entity it stands for
    for k, v in getattr(m, "aliases", {}).items():
        members.setdefault(v, k)

    def where(vid: str) -> Loc | None:
        k = ir.Key(members.get(vid, vid))
        if k.kind == "module" and k.name in c.modules:
            return Sw(p.board_of_module(k.name))
        if k.kind == "node" and k in p.loc:
            lc = p.loc[k]
            return lc if isinstance(lc, Sw) else Sw(lc.board)  # type: ignore[union-attr]
        if k.kind == "actuator":
            return Act(k.name)
        return None

    hw_heads = {h.node for h in p.hardware()}
    for v in m.vertices.values():
        lc = where(v.id)
        attrs = dict(v.attrs)
        if any(ir.Key(k).kind == "node" and ir.Key(k).name in hw_heads
               for k in [v.id] + [k for k, a in getattr(m, "aliases", {}).items() if a == v.id]):
            attrs.update(peripheries="2", tooltip="hardware suppressor node (§2.3)")
        out.add(Vertex(v.id, attrs, lc.board if isinstance(lc, Sw) else None, v.rank))
    for e in m.edges.values():
        if e.attrs.get("constraint") == "false":
            # a tap (an actuator's command read back into a module) is left off the board
            # diagram: dot's init_rank fails on such edges inside clusters.  On the boards
            # it is a cable from the actuator's driver (`info` lists it under serial lines)
            continue
        a, b = where(e.src), where(e.dst)
        cross = a is not None and b is not None and a != b
        h = p.loc.get(ir.Key(members.get(e.dst, e.dst)))
        aliases = getattr(m, "aliases", {})
        if isinstance(h, Hw) and e.src == aliases.get(vid(p.lines[h.inferior].source), vid(p.lines[h.inferior].source)):
            cross = True  # the cable into a hardware node's inferior jack
        out.connect(e.src, e.dst, **(dict(e.attrs, **CABLE) if cross else e.attrs))
    return out


def board_dot(c: ir.Circuit, agents: bool = False) -> str:
    from ..diagram import to_dot
    return to_dot(board_model(c, agents))
