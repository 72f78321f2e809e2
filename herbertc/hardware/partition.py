"""The partition of a circuit onto processor boards (TR 1151 §2.3).

Herbert's 41 behaviours ran on 13 boards, "grouping together related behaviors into
'levels of competence' and assigning one of these per processor"; so by default each
level is one board (modules outside every level share one board, `UNLEVELLED`).  From
the modules' placement everything else follows:

* an arbitration node whose inputs all come from one board's software is simulated in
  that board's software ("we internally simulate all the suppression interactions
  between modules within a small task-oriented group");
* where a chain of suppressors takes its dominant inputs from one board and its
  weakest input from elsewhere, the board's software arbitrates its own modules (the
  chain with that input cut) and the result is the dominant input of one *hardware*
  suppressor on that board, whose inferior input is the cable from elsewhere: "The
  output of this arbitration then goes to the hardware suppression node to be combined
  with commands from other clumps of behaviors" (an inhibitor likewise, alone);
* any other node kind fed from several boards runs in the software of the board of its
  first input, reading the others over serial links (a board has no hardware for it);
* every wire whose source and consumer are in different places (a board's software, a
  hardware node, an actuator's driver) is a serial *line*: 24-bit packets with a strobe;
* a board whose modules read an actuator's command (a tap) listens on the cables into
  that actuator's motor controller (one more destination of those lines) and applies the
  actuator's own rules (expiry, idle, two-wire) to what it hears;
* a board whose modules read an arbitration node's packets (a node tap, `rotate@flip`)
  computed elsewhere -- another board's software, or a hardware node's output -- listens
  on that node's cable (a line from it, made if nothing else needed one).  A node inside
  a hardware node's chain has no cable of its own (the chain is one hardware node):
  `node_tap_errors` says so, at the tap.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Mapping, Union

from .. import ir

UNLEVELLED = "unlevelled"
HARDWARE_KINDS = ("suppress", "inhibit")  # what a board's hardware node can do (§2.3)


@dataclass(frozen=True)
class BoardType:
    """A processor board's limits, defaults from §2.3 (Hitachi HD63P01M1, a CMOS 6800)."""

    name: str = "6301"
    ram_bytes: int = 128  # "128 bytes of RAM"
    serial_in: int = 3  # "3 simultaneous serial inputs and 3 serial outputs"
    serial_out: int = 3
    ops_per_packet: int = 6000  # "over 6000 operations per packet" at 10 packets a second
    packet_hz: float = 10.0  # "there are 10 packets a second"
    suppressors: int = 1  # one hardware suppressor node on a standard board
    packet_bits: int = 24  # "24 bit packets"


# a board type's limits as `board type` declares them -> BoardType fields
LIMITS = {"ram": "ram_bytes", "serial_in": "serial_in", "serial_out": "serial_out", "ops": "ops_per_packet",
          "packet_hz": "packet_hz", "suppressors": "suppressors"}


@dataclass(frozen=True)
class Sw:
    """A board's software."""
    board: str


@dataclass(frozen=True)
class Hw:
    """A hardware suppressor/inhibitor node on `board`: it stands for the chain of IR
    nodes `members` (weakest first; the last is the head, whose output it drives), the
    board's software giving its dominant input, `inferior` its inferior input."""
    node: str  # the head's id
    board: str
    kind: str = "suppress"
    members: tuple[str, ...] = ()
    inferior: ir.Key = ir.Key("")

    @property
    def dominant(self) -> ir.Key:
        """The key of the line from the board's software into this node."""
        return ir.Key.of("hwdom", self.node)


@dataclass(frozen=True)
class Act:
    """An actuator's driver (the motor controller end of a cable)."""
    actuator: str


Loc = Union[Sw, Hw, Act]


@dataclass
class Line:
    """A serial line: one source's packet stream, and where it goes."""

    name: str  # the source's name: a module output's label or a node id
    source: ir.Source
    src: Loc
    dests: list[Loc]  # the places that read it (each a cable, daisy-chained on paired jacks)
    own_key: ir.Key | None = None  # a hardware node's dominant input: the chain's software output

    @property
    def key(self) -> ir.Key:
        return self.own_key or self.source.key

    @property
    def width(self) -> int:
        return self.source.type.width


@dataclass
class Board:
    name: str
    modules: list[str] = field(default_factory=list)
    software_nodes: list[str] = field(default_factory=list)
    hardware_nodes: list[str] = field(default_factory=list)
    inputs: list[Line] = field(default_factory=list)  # lines its software reads
    outputs: list[Line] = field(default_factory=list)  # lines its software sends
    type: BoardType = BoardType()


READ_KINDS = ("sensor", "const", "param", "signal", "mono", "module")


def board_reads(c: ir.Circuit, modules: list[str]) -> tuple[set[ir.Key], list[str]]:
    """What a board's modules read: the sensors, constants, parameters, signals and
    monostables it must compute itself (and the modules), and the actuators whose
    commands they read (taps: those come over the actuator's cables, as packets)."""
    keep: set[ir.Key] = set()
    taps: set[str] = set()
    todo = [c.modules[m].key for m in modules]
    while todo:
        k = todo.pop()
        if k in keep:
            continue
        keep.add(k)
        for pred in c.graph.predecessors(k):
            pk = ir.Key(pred)
            if pk.kind == "actuator":
                taps.add(pk.name)
            elif pk.kind in READ_KINDS:
                todo.append(pk)
    return keep, sorted(taps)


def node_taps(c: ir.Circuit, keep: set[ir.Key]) -> list[ir.Node]:
    """The arbitration nodes whose packets the entities `keep` read (node taps)."""
    ids = {ir.Key(pred).name for k in keep if k.kind in ("signal", "mono", "module")
           for pred in c.graph.predecessors(k) if ir.Key(pred).kind == "node"}
    return [c.nodes[i] for i in sorted(ids)]


def drivers(a: ir.Actuator) -> list[ir.Source]:
    """What drives an actuator: its driver, or each wire's (a two-wire bundle split)."""
    return ([a.driver] if a.driver is not None else []) + [a.wire_drivers[w] for w in sorted(a.wire_drivers)]


@dataclass
class Partition:
    circuit: ir.Circuit
    boards: dict[str, Board]
    loc: dict[ir.Key, Loc]  # every module output and node: where it is computed
    lines: dict[ir.Key, Line]  # by source key

    def board_of_module(self, name: str) -> str:
        return self.loc[self.circuit.modules[name].outputs[0].key].board  # type: ignore[union-attr]

    def hardware(self) -> list[Hw]:
        """The hardware nodes, one per chain (by head id)."""
        return sorted({h.node: h for h in self.loc.values() if isinstance(h, Hw)}.values(), key=lambda h: h.node)

    def order(self) -> list[str]:
        """Boards in an order that lets same-instant packets flow (a board after the boards
        whose software feeds its inputs), ties by name; boards in a cycle by name."""
        import networkx as nx
        g = nx.DiGraph()
        g.add_nodes_from(self.boards)
        for b in self.boards.values():
            for line in b.inputs:
                for src in self.feeders(line):
                    if src != b.name:
                        g.add_edge(src, b.name)
        cond = nx.condensation(g)
        order: list[str] = []
        for comp in nx.lexicographical_topological_sort(cond, key=lambda n: min(cond.nodes[n]["members"])):
            order += sorted(cond.nodes[comp]["members"])
        return order

    def feeders(self, line: Line) -> set[str]:
        """The boards whose software puts packets on `line` (through hardware nodes)."""
        if isinstance(line.src, Sw):
            return {line.src.board}
        h: Hw = line.src  # type: ignore[assignment]
        return {h.board} | self.feeders(self.lines[h.inferior])


def level_boards(c: ir.Circuit) -> dict[str, str]:
    """module -> board: the circuit's `board` declarations, and for every level they do
    not name the seed's rule, one board per level.  A module a board names runs there,
    whichever board its level is on."""
    out = {m: lv for lv, mods in c.levels.items() for m in mods}
    for m in c.modules.values():
        out.setdefault(m.name, m.level or UNLEVELLED)
    for spec in c.boards.values():
        for lv in spec.levels:
            out.update({m: spec.name for m in c.levels[lv]})
    for spec in c.boards.values():
        out.update({m: spec.name for m in spec.modules})
    return out


def board_type_of(c: ir.Circuit, name: str, declared: Mapping[str, int], default: BoardType = BoardType()) -> BoardType:
    """Board type `name`: `default` with the `declared` limits, then the circuit's
    `-P board.NAME.LIMIT=N` overrides (params.py) on top."""
    return replace(default, name=name, **{**declared, **c.board_limits.get(name, {})})


def board_types(c: ir.Circuit, default: BoardType = BoardType()) -> dict[str, BoardType]:
    """The declared boards' types (a board no declaration names has `default`)."""
    return {name: board_type_of(c, spec.type_name or default.name, spec.limits, default)
            for name, spec in c.boards.items()}


def partition(c: ir.Circuit, assign: Mapping[str, str] | None = None,
              board_type: BoardType = BoardType()) -> Partition:
    """Place circuit `c` on boards: its `board` declarations, one board per level they do
    not name; `assign` maps module names to boards over both (a board with no module is
    left out)."""
    where = dict(level_boards(c))
    where.update(assign or {})
    declared = board_types(c, board_type)
    standard = board_type_of(c, board_type.name, {}, board_type)  # the boards no declaration types
    boards = {b: Board(b, type=declared.get(b, standard)) for b in sorted(set(where.values()))}
    loc: dict[ir.Key, Loc] = {}
    for m in c.modules.values():
        boards[where[m.name]].modules.append(m.name)
        for o in m.outputs:
            loc[o.key] = Sw(where[m.name])

    def host(lc: Loc) -> str:
        assert not isinstance(lc, Act)
        return lc.board

    fanout: dict[ir.Key, int] = {}
    for nd in c.nodes.values():
        for port in nd.ports:
            fanout[port.source.key] = fanout.get(port.source.key, 0) + 1
    for a in c.actuators.values():
        for drv in ([a.driver] if a.driver is not None else []) + list(a.wire_drivers.values()):
            fanout[drv.key] = fanout.get(drv.key, 0) + 1
    for key in c.schedule:
        if key.kind != "node":
            continue
        n: ir.Node = c.entity(key)  # type: ignore[assignment]
        srcs = [loc[p.source.key] for p in n.ports]
        hw_able = n.kind in HARDWARE_KINDS and n.wire is None and n.lock is None
        if len(set(srcs)) == 1 and isinstance(srcs[0], Sw):
            loc[n.key] = srcs[0]
            boards[srcs[0].board].software_nodes.append(n.id)
        elif hw_able and isinstance(dom := loc[n.port("dominant").source.key], Sw):
            inf_src = n.port("inferior").source
            below = loc[inf_src.key]
            b = dom.board
            if (n.kind == "suppress" and isinstance(below, Hw) and below.board == b and below.kind == "suppress"
                    and fanout.get(inf_src.key, 0) == 1):
                group = Hw(n.id, b, n.kind, below.members + (n.id,), below.inferior)
                boards[b].hardware_nodes.remove(below.node)
                for member in below.members:
                    loc[c.nodes[member].key] = group
            else:
                group = Hw(n.id, b, n.kind, (n.id,), inf_src.key)
            loc[n.key] = group
            boards[b].hardware_nodes.append(n.id)
        else:
            b = host(srcs[0])
            loc[n.key] = Sw(b)
            boards[b].software_nodes.append(n.id)
    groups = {h.node: h for h in loc.values() if isinstance(h, Hw)}
    for h in groups.values():  # the chain's arbitration is the board's software
        boards[h.board].software_nodes += list(h.members)
    consumers: dict[ir.Key, list[Loc]] = {}
    for n in c.nodes.values():
        for p in n.ports:
            where_n = loc[n.key]
            if isinstance(where_n, Hw):
                if p.role == "dominant":
                    where_n = Sw(where_n.board)
                elif p.source.key != where_n.inferior:
                    continue  # inside the chain
            consumers.setdefault(p.source.key, []).append(where_n)
    sources: dict[ir.Key, ir.Source] = {o.key: o for o in c.outputs()}
    sources.update({n.key: n for n in c.nodes.values()})
    for a in c.actuators.values():
        for s in drivers(a):
            consumers.setdefault(s.key, []).append(Act(a.name))
    lines: dict[ir.Key, Line] = {}
    for key, src in sources.items():
        dests = [d for d in dict.fromkeys(consumers.get(key, [])) if d != loc[key]]
        if dests:
            name = src.label if isinstance(src, ir.Output) else src.id
            lines[key] = Line(name, src, loc[key], dests)
    for h in groups.values():
        head = c.nodes[h.node]
        lines[h.dominant] = Line(f"{h.node}.dominant", head, Sw(h.board), [h], h.dominant)
    for brd in boards.values():  # a tap: the board listens on the tapped actuator's cables too
        for act in board_reads(c, brd.modules)[1]:
            for drv in drivers(c.actuators[act]):
                if loc[drv.key] != Sw(brd.name) and Sw(brd.name) not in lines[drv.key].dests:
                    lines[drv.key].dests.append(Sw(brd.name))
    for brd in boards.values():  # a node tap: the board listens on the node's cable
        for nd in node_taps(c, board_reads(c, brd.modules)[0]):
            lc, here = loc[nd.key], Sw(brd.name)
            if lc == here or isinstance(lc, Hw) and lc.node != nd.id:
                continue  # its own software's node; or inside a hardware chain (node_tap_errors)
            line = lines.setdefault(nd.key, Line(nd.id, nd, lc, []))
            if here not in line.dests:
                line.dests.append(here)
    for line in lines.values():
        if isinstance(line.src, Sw):
            boards[line.src.board].outputs.append(line)
        for d in line.dests:
            if isinstance(d, Sw):
                boards[d.board].inputs.append(line)
    return Partition(c, boards, loc, lines)


def node_tap_errors(p: Partition, firmware: bool = False) -> list[tuple[str, ir.Key, ir.Node, str]]:
    """(board, reading entity, node, why) for each node tap the boards cannot carry: a
    node inside a hardware node's chain (only the chain's head has a cable); with
    `firmware`, every node tap (the per-board C cannot read a node's packets yet)."""
    c = p.circuit
    out = []
    for brd in p.boards.values():
        keep = board_reads(c, brd.modules)[0]
        for nd in node_taps(c, keep):
            lc = p.loc[nd.key]
            if firmware:
                why = "per-board firmware cannot read a node's packets yet (simulate --hardware can)"
            elif isinstance(lc, Hw) and lc.node != nd.id:
                why = (f"{nd.id} is inside the hardware suppressor of board {lc.board}, whose chain is one "
                       f"hardware node: only its output ({lc.node}) is on a cable")
            else:
                continue
            for k in sorted(keep):
                if k.kind in ("signal", "mono", "module") and c.graph.has_edge(nd.key, k):
                    out.append((brd.name, k, nd, why))
    return out


def refuse_node_taps(p: Partition, firmware: bool = False) -> None:
    """UserError at the first tap node_tap_errors finds: file:line:col of the `ACT@X`,
    the line, a caret, a hint."""
    from pathlib import Path
    from ..errors import UserError
    from ..passes.bind_taps import tap_text
    from ..passes.walk import entity_exprs, subexprs
    from .. import ast as A
    errors = node_tap_errors(p, firmware)
    if not errors:
        return
    board, reader, nd, why = errors[0]
    c = p.circuit
    span, written = None, nd.id
    for ent, module, expr, _ in entity_exprs(c):
        owner = c.modules[module].key if module is not None and module in c.modules else ent.key
        if owner != reader and ent.key != reader:
            continue
        for e in subexprs(expr):
            if isinstance(e, A.NodeTap) and e.node is nd:
                span, written = e.span, tap_text(e)
                break
        if span is not None:
            break
    try:
        text = Path(span.file).read_text(encoding="utf-8") if span is not None else None
    except OSError:
        text = None
    hint = ("compile the whole circuit (`--backend c` without --per-board), or simulate it on the "
            "reference boards (`simulate --hardware --backend ref`)" if firmware else
            f"tap the hardware node's output ({_head_tap(c, p.loc[nd.key])}), or declare boards that keep "
            "this part of the chain in one board's software (`board NAME { levels ... modules ... }`)")
    raise UserError(span.file if span else None,
                    f"board {board}: {ir.Key(reader).name} reads {written} (node {nd.id}): {why}",
                    span.line if span else None, span.col if span else None, hint=hint, text=text)


def _head_tap(c: ir.Circuit, lc: Loc) -> str:
    """How to tap a hardware node's output: `ACT@M`, M the module of its dominant input."""
    if not isinstance(lc, Hw):
        return "its head"
    head = c.nodes[lc.node]
    dom = head.port("dominant").source
    return f"{head.target}@{dom.module.name}" if isinstance(dom, ir.Output) else head.id
