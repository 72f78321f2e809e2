"""What a circuit is made of, as dataclasses: `Circuit.info` in the Python API and, through
`as_dict()`, what `herbertc info --json` prints (the JSON keys are the field names; the
form is stable, docs/reviewing.md).  Paths are relative to the current directory."""
from __future__ import annotations

import os
from dataclasses import asdict, dataclass, field


@dataclass(frozen=True)
class ModuleInfo:
    """A module: its level, the resources it drives and its place in each priority chain
    (1 = the dominant), how often it sends packets and its mode memory, if any."""

    name: str
    file: str
    level: str | None
    drives: list[str]
    chains: dict[str, int]
    packets: str
    mode: str | None


@dataclass(frozen=True)
class LevelInfo:
    """A level of competence and its modules, in source order."""

    name: str
    file: str
    modules: list[ModuleInfo]


@dataclass(frozen=True)
class SensorInfo:
    name: str
    type: str
    file: str
    rate_hz: float | None
    unit: str | None


@dataclass(frozen=True)
class ActuatorInfo:
    """An actuator: its type, idle behaviour, command expiry, and its priority chains
    (one per wire of a split two-wire bundle), the dominant first; `arbitration` is each
    chain's node tree (S(a, I(b, c); hold 1)): the order alone does not say which node
    joins two modules."""

    name: str
    type: str
    file: str
    idle: str
    expire_ticks: int
    chains: dict[str, list[str]]
    arbitration: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class ParamInfo:
    """A parameter as written in the source and its value in the compiled circuit
    (durations in ticks)."""

    name: str
    file: str
    kind: str
    written: str
    unit: str
    value: int


@dataclass(frozen=True)
class CircuitInfo:
    circuit: str
    clock_hz: float
    files: list[str]
    namespaces: dict[str, str]
    levels: list[LevelInfo]
    modules_outside_levels: list[ModuleInfo]
    sensors: list[SensorInfo]
    actuators: list[ActuatorInfo]
    params: list[ParamInfo] = field(default_factory=list)
    boards: dict = field(default_factory=dict)  # the default partition onto processor boards (herbertc/hardware)

    @property
    def modules(self) -> list[ModuleInfo]:
        """Every module, level by level, then those outside any level."""
        return [m for lv in self.levels for m in lv.modules] + list(self.modules_outside_levels)

    def as_dict(self) -> dict:
        """Plain data: what `herbertc info --json` prints."""
        return asdict(self)


def _rel(path: str) -> str:
    try:
        return os.path.relpath(path)
    except ValueError:
        return path


def describe(c) -> CircuitInfo:
    """The info of a compiled circuit (herbertc.ir.Circuit)."""
    from .semdiff import actuator_roots, priority, tree_text
    chains: dict[str, list[str]] = {}
    trees: dict[str, str] = {}
    for a in sorted(c.actuators.values(), key=lambda a: a.name):
        for w, root in actuator_roots(a).items():
            chains[a.name + (f".{w}" if w else "")] = priority(root)
            trees[a.name + (f".{w}" if w else "")] = tree_text(root)

    def module(m) -> ModuleInfo:
        return ModuleInfo(m.name, _rel(m.span.file), m.level, [o.target for o in m.outputs],
                          {k: v.index(m.name) + 1 for k, v in chains.items() if m.name in v},
                          "once" if m.once else (f"every {m.every.ticks} ticks" if m.every else "every tick"),
                          None if m.mode is None else f"{m.mode.kind} for {m.mode.duration.ticks} ticks")

    levels = []
    for lv, mods in c.levels.items():
        file = c.modules[mods[0]].span.file if mods else ""
        levels.append(LevelInfo(lv, _rel(file), [module(c.modules[m]) for m in mods]))
    loose = [module(m) for m in c.modules.values() if m.level is None]
    sensors = [SensorInfo(s.name, str(s.type), _rel(s.span.file), float(s.rate_hz) if s.rate_hz else None,
                          str(s.unit) if s.unit else None) for s in sorted(c.sensors.values(), key=lambda s: s.name)]
    actuators = [ActuatorInfo(a.name, str(a.type), _rel(a.span.file), a.idle_text, a.expire.ticks,
                              {k: v for k, v in chains.items() if k == a.name or k.startswith(a.name + ".")},
                              {k: v for k, v in trees.items() if k == a.name or k.startswith(a.name + ".")})
                 for a in sorted(c.actuators.values(), key=lambda a: a.name)]
    params = [ParamInfo(p.name, _rel(p.span.file), p.kind, p.source_text,
                        "ticks" if p.kind == "duration" else str(p.type), c.param_values.get(p.name, p.default))
              for p in sorted(c.params.values(), key=lambda p: p.name)]
    from .hardware.partition import partition
    from .hardware.report import describe as describe_boards
    return CircuitInfo(c.name, float(c.clock_hz), [_rel(f) for f in c.files],
                       {_rel(f): ns for f, ns in c.names.ns_of_file.items()}, levels, loose, sensors, actuators, params,
                       describe_boards(partition(c)))
