"""The intermediate representation: one `Circuit`, read by every backend, the diagram
renderer and the differ.  Documented in docs/ir.md.

Entities (dataclasses below) are TR 1151's parts: sensors (P's), derived signals,
monostables, modules (applicability + transfer), arbitration nodes, actuators (A's).
`Circuit.graph` is a networkx DiGraph over entity keys (`Key`: "sensor:beam", "module:grab",
"node:hand.S_deposit", ...) whose edges are data dependencies; an edge with
`register=True` feeds a register (monostable, hold timer) and does not order the tick.
Expressions are the annotated AST (ast.Expr with `.ty` and, on names, `.ref`).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Iterator, Union

import networkx as nx

from . import ast as A
from .namespaces import Namespaces
from .source import Span
from .types import TwoWireT, Type, Unit


class Key(str):
    """An entity's key in `Circuit.graph`: "KIND:NAME", KIND one of sensor, const, param,
    signal, mono, module, out, node, actuator.  A str, so graph ids, dumps and diagrams read
    as before; `kind` and `name` say what it is without splitting strings at every use."""

    __slots__ = ()

    @classmethod
    def of(cls, kind: str, name: str) -> "Key":
        return cls(f"{kind}:{name}")

    @property
    def kind(self) -> str:
        return self.partition(":")[0]

    @property
    def name(self) -> str:
        return self.partition(":")[2]


@dataclass(eq=False)
class Param:
    """A run-time overridable constant (params struct in generated code)."""

    name: str  # qualified: "deposit.hold" or "threshold"
    span: Span
    kind: str  # "duration" (value in ticks) | "int"
    type: Type
    default: int
    source_text: str  # as written, for diagrams and diffs ("1 s")

    @property
    def key(self) -> Key:
        return Key.of("param", self.name)


@dataclass(frozen=True)
class Dur:
    """A duration in ticks: a literal, or a parameter (overridable at run time)."""

    ticks: int
    param: Param | None = None
    text: str = ""  # as written

    def __str__(self) -> str:
        return self.text or f"{self.ticks} ticks"


@dataclass(eq=False)
class Sensor:
    name: str
    span: Span
    type: Type
    rate_hz: Fraction | None = None
    unit: Unit | None = None
    rate_text: str = ""

    @property
    def key(self) -> Key:
        return Key.of("sensor", self.name)


@dataclass(eq=False)
class Const:
    name: str
    span: Span
    type: Type
    value: int
    decl: A.ConstDecl | None = field(default=None, repr=False)
    checking: bool = field(default=False, repr=False)  # check_types has started on it (finds cycles)

    @property
    def key(self) -> Key:
        return Key.of("const", self.name)


@dataclass(eq=False)
class Signal:
    name: str  # module-local lets are "module.name"
    span: Span
    type: Type
    expr: A.Expr
    module: str | None = None
    checking: bool = field(default=False, repr=False)  # check_types has started on it (finds cycles)

    @property
    def key(self) -> Key:
        return Key.of("signal", self.name)


@dataclass(eq=False)
class Monostable:
    """Mode memory (figure 2-3, bottom; figure 2-4).

    retrig: set while `set_when` holds, stays set `duration` ticks after it last held.
    pulse:  set on `set_when` for exactly `duration` ticks; not retriggerable (TWIST).
    `clear_when` (the satisfaction predicate) resets it; `refractory` ignores new
    triggers for that long after it falls (ENGARDE).
    """

    name: str  # standalone name, or "module.mode"
    span: Span
    kind: str
    duration: Dur
    set_when: A.Expr
    clear_when: A.Expr | None
    refractory: Dur | None
    module: str | None = None
    spec: A.ModeSpec | None = field(default=None, repr=False)  # as written (durations converted later)
    value_type: Type | None = None  # `peak`: the strength it holds (check_types); otherwise its output is a bit

    @property
    def key(self) -> Key:
        return Key.of("mono", self.name)


@dataclass(eq=False)
class Output:
    """One output wire of a module: the transfer function for one target."""

    module: "Module"
    actuator: str
    wire: str | None  # set when the module drives one wire of a two-wire bundle
    expr: A.Expr
    type: Type
    span: Span
    target_span: Span | None = None  # where `-> ACTUATOR[.wire]` is written

    @property
    def target(self) -> str:
        return self.actuator + (f".{self.wire}" if self.wire else "")

    @property
    def key(self) -> Key:
        return Key.of("out", f"{self.module.name}>{self.target}")

    @property
    def label(self) -> str:  # trace column
        return self.module.name if len(self.module.outputs) == 1 else f"{self.module.name}>{self.actuator}"


@dataclass(eq=False)
class Module:
    name: str
    span: Span
    level: str | None
    applicability: A.Expr | None  # None: always applicable
    mode: Monostable | None
    outputs: list[Output] = field(default_factory=list)
    every: Dur | None = None  # packet period; None = a packet every tick
    phase: Dur | None = None
    once: bool = False  # Brooks-style: one packet when the applicability becomes true
    lets: list[Signal] = field(default_factory=list)
    params: list[Param] = field(default_factory=list)
    array: str | None = None  # array base name for generated modules (veer[3] -> "veer")
    index: int | None = None
    decl: A.ModuleDecl | None = field(default=None, repr=False)

    @property
    def key(self) -> Key:
        return Key.of("module", self.name)

    @property
    def period(self) -> int:
        return self.every.ticks if self.every else 1


Source = Union[Output, "Node"]


@dataclass(eq=False)
class Port:
    role: str  # "dominant" | "inferior" | "input"
    source: Source


@dataclass(eq=False)
class Node:
    """An arbitration node; `kind` names an entry of nodes.KINDS (S, I, P, OR, ANDNOT, ...)."""

    id: str
    span: Span
    kind: str
    target: str  # actuator or actuator.wire this node's tree drives
    type: Type
    ports: list[Port]
    hold: Dur
    lock: Dur | None = None
    wire: str | None = None  # partial suppression / wire tap: the wire concerned
    bundle: TwoWireT | None = None  # the two-wire type that `wire` belongs to
    hold_explicit: bool = False  # written in the source (else the default rule)
    origin: str = ""  # the file whose arbitration statement made this node
    oversample: int = 1  # an augmentation cluster's k (§6.4: k times the intersection points)

    @property
    def key(self) -> Key:
        return Key.of("node", self.id)

    def port(self, role: str) -> Port:
        return next(p for p in self.ports if p.role == role)


@dataclass(eq=False)
class Actuator:
    name: str
    span: Span
    type: Type
    idle: int | None  # command code; None = "idle last" (latch the last valid command)
    idle_text: str
    expire: Dur
    driver: Source | None = None  # whole-bundle driver
    wire_drivers: dict[str, Source] = field(default_factory=dict)  # per-wire drivers (split bundle)
    decl: A.ActuatorDecl | None = field(default=None, repr=False)
    expire_explicit: bool = False

    @property
    def key(self) -> Key:
        return Key.of("actuator", self.name)


Entity = Union[Sensor, Const, Param, Signal, Monostable, Module, Node, Actuator, Output]


@dataclass
class BoardSpec:
    """A `board` declaration, resolved (passes/place_boards.py): the board type's name and
    limits (BoardType field -> value; the rest default to §2.3's), and the levels and
    modules it runs (entity names)."""
    name: str
    span: Span
    type_name: str | None = None
    limits: dict[str, int] = field(default_factory=dict)
    levels: list[str] = field(default_factory=list)
    modules: list[str] = field(default_factory=list)


@dataclass(eq=False)
class Circuit:
    name: str
    clock_hz: Fraction
    files: list[str] = field(default_factory=list)
    sensors: dict[str, Sensor] = field(default_factory=dict)
    consts: dict[str, Const] = field(default_factory=dict)
    params: dict[str, Param] = field(default_factory=dict)
    signals: dict[str, Signal] = field(default_factory=dict)
    monostables: dict[str, Monostable] = field(default_factory=dict)
    modules: dict[str, Module] = field(default_factory=dict)
    nodes: dict[str, Node] = field(default_factory=dict)
    actuators: dict[str, Actuator] = field(default_factory=dict)
    levels: dict[str, list[str]] = field(default_factory=dict)  # level -> module names, in order
    graph: nx.DiGraph = field(default_factory=nx.DiGraph)
    schedule: list[Key] = field(default_factory=list)  # entity keys in evaluation order
    types: dict[str, Type] = field(default_factory=dict)
    param_values: dict[str, int] = field(default_factory=dict)  # defaults with -P overrides applied
    names: Namespaces = field(default_factory=Namespaces)  # which file declared what (namespaces.py)
    boards: dict[str, BoardSpec] = field(default_factory=dict)  # declared boards (docs/multiprocessor.md)
    board_types: dict[str, dict[str, int]] = field(default_factory=dict)  # declared `board type`s' limits
    board_limits: dict[str, dict[str, int]] = field(default_factory=dict)  # -P board.TYPE.LIMIT: type -> limits

    def outputs(self) -> Iterator[Output]:
        for m in self.modules.values():
            yield from m.outputs

    def entity(self, key: str) -> Entity:
        return self.graph.nodes[key]["entity"]
