"""`herbertc diff`: what two versions of a circuit mean differently.

Each circuit is reduced to an *outline*: entity -> attribute -> Attr(shown, canon).
`shown` is what a reviewer reads (durations as written, expressions normalised);
`canon` is what is compared (durations in ticks, time literals in seconds, types
structurally), so `1 s` -> `1000 ms` or reformatting is no change at all.
Declaration order, comments and layout are not part of the meaning.

`textconv_outline` is the per-file, compile-free variant used as a git textconv.
"""
from __future__ import annotations

from dataclasses import dataclass

from . import ast as A
from . import ir
from .exprtext import expr_text, num_text, type_text
from .nodes import KINDS

# ------------------------------------------------------------------ IR outline
@dataclass(frozen=True)
class Attr:
    shown: str
    canon: str


Outline = dict[str, dict[str, Attr]]  # "module deposit" -> {"param hold": Attr("1 s", "100")}
GROUPS = ("circuit", "type", "sensor", "const", "param", "signal", "monostable", "level", "module", "actuator", "node")


def _a(shown: str, canon: str | None = None) -> Attr:
    return Attr(shown, shown if canon is None else canon)


def _e(e: A.Expr | None) -> Attr:
    return Attr(expr_text(e), expr_text(e, canon=True))


def _dur(d: ir.Dur | None) -> Attr:
    if d is None:
        return _a("")
    if d.param is not None:
        return _a(d.param.name.split(".")[-1])
    return Attr(str(d), f"{d.ticks} ticks")


def _mono(m: ir.Monostable) -> Attr:
    parts = [(f"{m.kind} for", _dur(m.duration)), ("set when", _e(m.set_when))]
    if m.clear_when is not None:
        parts.append(("clear when", _e(m.clear_when)))
    if m.refractory is not None:
        parts.append(("refractory", _dur(m.refractory)))
    return Attr(" ".join(f"{k} {v.shown}" for k, v in parts), " ".join(f"{k} {v.canon}" for k, v in parts))


def source_name(s: ir.Source) -> str:
    return s.module.name if isinstance(s, ir.Output) else s.id


def tree_text(s: ir.Source | None) -> str:
    """An arbitration tree as text: S(excess, P.open(crush, ...))."""
    if s is None:
        return ""
    if isinstance(s, ir.Output):
        return s.module.name
    sym = _symbol(s) + (f".{s.wire}" if s.wire else "")
    hold = f"; hold {s.hold.ticks}" if s.kind != "wire" else ""
    lock = f"; lock {s.lock.ticks}" if s.lock else ""
    return f"{sym}({', '.join(tree_text(p.source) for p in s.ports)}{hold}{lock}{_oversample(s)})"


def _oversample(n: ir.Node) -> str:
    return f"; oversample {n.oversample}" if n.oversample > 1 else ""


def _symbol(n: ir.Node) -> str:
    return KINDS[n.kind].symbol if n.kind in KINDS else n.kind


def priority(s: ir.Source | None) -> list[str]:
    """Modules feeding a tree, most dominant first."""
    if s is None:
        return []
    if isinstance(s, ir.Output):
        return [s.module.name]
    return [m for p in s.ports for m in priority(p.source)]


def actuator_roots(a: ir.Actuator) -> dict[str, ir.Source]:
    """The tree(s) driving an actuator: '' for the bundle, else one per wire."""
    if a.driver is not None:
        return {"": a.driver}
    return {w: a.wire_drivers[w] for w in sorted(a.wire_drivers)}


def outline(c: ir.Circuit) -> Outline:
    o: Outline = {"circuit": {"name": _a(c.name), "clock": _a(f"{num_text(c.clock_hz)} Hz")}}
    for n, t in c.types.items():
        o[f"type {n}"] = {"is": _a(type_text(t))}
    for s in c.sensors.values():
        o[f"sensor {s.name}"] = {"type": _a(type_text(s.type)),
                                 "rate": Attr(s.rate_text, num_text(s.rate_hz) if s.rate_hz else ""),
                                 "unit": Attr(str(s.unit), f"{s.unit.dimension} {s.unit.scale}") if s.unit else _a("")}
    for k in c.consts.values():
        o[f"const {k.name}"] = {"value": _a(str(k.value)), "type": _a(type_text(k.type))}
    for p in c.params.values():
        if "." not in p.name:
            o[f"param {p.name}"] = {"value": Attr(p.source_text, f"{p.kind} {p.default}")}
    for s in c.signals.values():
        if s.module is None:
            o[f"signal {s.name}"] = {"type": _a(type_text(s.type)), "=": _e(s.expr)}
    for m in c.monostables.values():
        if m.module is None:
            o[f"monostable {m.name}"] = {"spec": _mono(m)}
    for lv, mods in c.levels.items():
        o[f"level {lv}"] = {"modules": Attr(", ".join(mods), ", ".join(sorted(mods)))}
    for m in c.modules.values():
        o[f"module {m.name}"] = _module(m)
    for node in c.nodes.values():
        o[f"node {node.id}"] = {"kind": _a(node.kind), "wire": _a(node.wire or ""),
                                "inputs": _a(", ".join(f"{p.role} {source_name(p.source)}" for p in node.ports)),
                                "hold": Attr(str(node.hold), f"{node.hold.ticks} ticks"), "lock": _dur(node.lock),
                                **({"oversample": _a(str(node.oversample))} if node.oversample > 1 else {})}
    for a in c.actuators.values():
        d = {"type": _a(type_text(a.type)), "idle": _a(a.idle_text), "expire": Attr(str(a.expire), f"{a.expire.ticks} ticks")}
        for w, root in actuator_roots(a).items():
            sfx = f" {w}" if w else ""
            d["priority" + sfx] = _a(" > ".join(priority(root)))
            d["arbitration" + sfx] = _a(tree_text(root))
        o[f"actuator {a.name}"] = d
    return o


def _module(m: ir.Module) -> dict[str, Attr]:
    d = {"level": _a(m.level or "(none)"), "drives": _a(", ".join(x.target for x in m.outputs))}
    for p in m.params:
        d[f"param {p.name.split('.')[-1]}"] = Attr(p.source_text, f"{p.kind} {p.default}")
    for s in m.lets:
        d[f"let {s.name.split('.')[-1]}"] = _e(s.expr)
    if m.mode is not None:
        d["mode"] = _mono(m.mode)
    d["when"] = _e(m.applicability) if m.applicability is not None else _a("always")
    for x in m.outputs:
        d[f"output {x.target}" if len(m.outputs) > 1 else "output"] = _e(x.expr)
    if m.every is not None or m.once:
        pk = "once" if m.once else f"every {_dur(m.every).shown}" + (f" phase {_dur(m.phase).shown}" if m.phase else "")
        pc = "once" if m.once else f"every {_dur(m.every).canon}" + (f" phase {_dur(m.phase).canon}" if m.phase else "")
        d["packets"] = Attr(pk, pc)
    return d


# ------------------------------------------------------------------ comparison
@dataclass(frozen=True)
class Change:
    op: str  # "+" added, "-" removed, "~" changed
    entity: str  # "module deposit"
    attr: str = ""
    old: str = ""
    new: str = ""

    def __str__(self) -> str:
        if self.op != "~":
            return f"{self.op} {self.entity}" + (f" ({self.new or self.old})" if (self.new or self.old) else "")
        if self.attr.startswith("priority"):
            return f"~ {self.entity}: {self.attr} changed: {self.old} → {self.new}"
        return f"~ {self.entity}: {self.attr} {self.old or '(none)'} → {self.new or '(none)'}"


def _sort_key(entity: str) -> tuple[int, str]:
    g = entity.split(" ", 1)[0]
    return (GROUPS.index(g) if g in GROUPS else len(GROUPS), entity)


def _summary(ent: str, attrs: dict[str, Attr]) -> str:
    g = ent.split(" ", 1)[0]
    if g == "module":
        return f"level {attrs['level'].shown} -> {attrs['drives'].shown}"
    if g == "node":
        return f"{attrs['kind'].shown} of {attrs['inputs'].shown}"
    first = next(iter(attrs.values()), None)
    return first.shown if first else ""


def compare(old: Outline, new: Outline) -> list[Change]:
    out: list[Change] = []
    for ent in sorted(set(old) | set(new), key=_sort_key):
        a, b = old.get(ent), new.get(ent)
        if a is None:
            out.append(Change("+", ent, new=_summary(ent, b)))  # type: ignore[arg-type]
        elif b is None:
            out.append(Change("-", ent, old=_summary(ent, a)))
        else:
            changed = [k for k in list(a) + [k for k in b if k not in a]
                       if (a.get(k) or _a("")).canon != (b.get(k) or _a("")).canon]
            if any(k.startswith("priority") for k in changed):  # the order says it; the tree would repeat it
                changed = [k for k in changed if not k.startswith("arbitration")]
            for k in changed:
                out.append(Change("~", ent, k, (a.get(k) or _a("")).shown, (b.get(k) or _a("")).shown))
    return out


def diff_circuits(old: ir.Circuit, new: ir.Circuit) -> list[Change]:
    return fold_levels(fold_rewiring(compare(outline(old), outline(new))), old, new)


def fold_levels(changes: list[Change], old: ir.Circuit, new: ir.Circuit) -> list[Change]:
    """A level added on top of or inside existing chains (subsumption by addition, `<+`)
    is one change: its modules, their params and mode memories, the nodes they dominate,
    and each chain whose only change is the level's modules appearing in it."""
    out = changes
    for lv in [ch.entity.split(" ", 1)[1] for ch in changes if ch.op == "+" and ch.entity.startswith("level ")]:
        mods = set(new.levels.get(lv, []))
        if not mods or mods & set(old.modules):
            continue
        parts: set[str] = {f"level {lv}"} | {f"module {m}" for m in mods}
        parts |= {f"monostable {m}.mode" for m in mods}
        for n in new.nodes.values():
            dom = next((p for p in n.ports if p.role in ("dominant", "blocker", "input")), None)
            if dom is not None and isinstance(dom.source, ir.Output) and dom.source.module.name in mods \
                    and n.id not in old.nodes:
                parts.add(f"node {n.id}")
        where = []
        for ch in out:
            if ch.op == "~" and ch.entity.startswith("actuator ") and ch.attr.startswith("priority"):
                before = ch.old.split(" > ")
                after = ch.new.split(" (")[0].split(" > ")
                if [m for m in after if m not in mods] == before:
                    parts.add(f"{ch.entity}|{ch.attr}")
                    idx = [i for i, m in enumerate(after) if m in mods]
                    window = after[max(idx[0] - 1, 0): idx[-1] + 2]
                    where.append(f"{ch.entity.split(' ', 1)[1]} ({' > '.join(window)})")
        kept = [ch for ch in out if ch.entity not in parts and f"{ch.entity}|{ch.attr}" not in parts
                and not (ch.op == "+" and ch.entity.startswith("param ") and ch.entity.split(" ", 1)[1].split(".")[0] in mods)]
        summary = ", ".join(sorted(mods, key=new.levels[lv].index))
        if where:
            summary += "; inserted into " + "; ".join(where)
        at = next(i for i, ch in enumerate(out) if ch.entity == f"level {lv}")
        kept.insert(min(at, len(kept)), Change("+", f"level {lv}", new=summary))
        out = kept
    return out


def fold_rewiring(changes: list[Change]) -> list[Change]:
    """A new priority order re-wires every node of that actuator's chain.  The order says
    it all, so a node of that actuator whose only change is its inputs is folded into the
    priority line (which counts them) instead of listed on its own."""
    reordered = {ch.entity.split(" ", 1)[1] for ch in changes
                 if ch.op == "~" and ch.entity.startswith("actuator ") and ch.attr.startswith("priority")}
    if not reordered:
        return changes
    by_node: dict[str, list[Change]] = {}
    for ch in changes:
        if ch.entity.startswith("node "):
            by_node.setdefault(ch.entity, []).append(ch)
    folded: dict[str, int] = {}
    drop: set[str] = set()
    for ent, chs in by_node.items():
        act = ent.split(" ", 1)[1].split(".", 1)[0]
        if act in reordered and all(c.op == "~" and c.attr == "inputs" for c in chs):
            drop.add(ent)
            folded[act] = folded.get(act, 0) + 1
    out: list[Change] = []
    for ch in changes:
        if ch.entity in drop:
            continue
        act = ch.entity.split(" ", 1)[1] if ch.entity.startswith("actuator ") else ""
        if ch.op == "~" and ch.attr.startswith("priority") and folded.get(act):
            n = folded.pop(act)
            ch = Change(ch.op, ch.entity, ch.attr, ch.old, f"{ch.new} ({n} node{'s' if n != 1 else ''} re-wired)")
        out.append(ch)
    return out


def changed_keys(changes: list[Change]) -> dict[str, str]:
    """IR graph keys touched by the changes -> op ("+", "-", "~")."""
    pref = {"sensor": "sensor:", "signal": "signal:", "module": "module:", "node": "node:",
            "actuator": "actuator:", "monostable": "mono:", "level": "level:"}
    keys: dict[str, str] = {}
    for ch in changes:
        g, _, name = ch.entity.partition(" ")
        if g in pref:
            keys[pref[g] + name] = ch.op
    return keys


def render_changes(changes: list[Change], old_name: str, new_name: str) -> str:
    if not changes:
        return f"{old_name} -> {new_name}: no semantic change (layout/comments only)\n"
    lines = [f"{old_name} -> {new_name}: {len(changes)} semantic change{'s' if len(changes) != 1 else ''}"]
    lines += [f"  {ch}" for ch in changes]
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------ textconv (per file, no compile)
def _ast_type(t: A.TypeExpr | None) -> str:
    if t is None:
        return ""
    if isinstance(t, A.TName):
        return t.name
    if isinstance(t, A.TBits):
        return f"bits[{t.width}]"
    if isinstance(t, A.TEnum):
        return f"enum {{ {', '.join(n for n, _ in t.labels)} }}"
    if isinstance(t, A.TTwoWire):
        return f"twowire {{ {', '.join(n for n, _ in t.wires)} }}"
    if isinstance(t, A.TGraded):
        res = "" if t.frac is None else f"[{t.frac}]"
        return f"graded{res}" + (f" {{ {', '.join(n for n, _ in t.wires)} }}" if t.wires else "")
    if isinstance(t, A.TVector):
        return f"vector[{t.heads}]"
    if isinstance(t, A.TTheta):
        return f"theta[{t.heads}]"
    if isinstance(t, A.TRecord):
        return f"record {{ {', '.join(f'{n} : {_ast_type(ft)}' for n, ft, _ in t.fields)} }}"
    return "?"


def _mode_text(m: A.ModeSpec) -> str:
    s = f"{m.kind} for {expr_text(m.duration)} set when {expr_text(m.set_when)}"
    if m.clear_when is not None:
        s += f" clear when {expr_text(m.clear_when)}"
    if m.refractory is not None:
        s += f" refractory {expr_text(m.refractory)}"
    return s


def arb_text(e: A.ArbExpr, nested: bool = False) -> str:
    if isinstance(e, A.ArbRef):
        sel = ""
        if e.select is not None:
            kind, v = e.select
            sel = f"[{v[0]}..{v[1]}]" if kind == "range" else f"[{', '.join(map(str, v))}]"
        return e.name + sel + (f".{e.wire}" if e.wire else "")
    if isinstance(e, A.ArbChain):
        s = " > ".join(arb_text(t, True) for t in e.terms)
        return f"({s})" if nested else s
    if isinstance(e, A.ArbCall):
        args = [arb_text(a) for a in e.args]
        args += [f"hold {expr_text(e.hold)}"] if e.hold is not None else []
        args += [f"lock {expr_text(e.lock)}"] if e.lock is not None else []
        args += [f"oversample {e.oversample[0]}"] if e.oversample is not None else []
        return f"{e.func}({', '.join(args)})"
    return "?"


def _target(t: A.Target) -> str:
    return t.actuator + (f".{t.wire}" if t.wire else "")


def _module_lines(m: A.ModuleDecl) -> list[str]:
    arr = f"[{m.array[0]} in {m.array[1]}..{m.array[2]}]" if m.array else ""
    head = f"module {m.name}{arr}"
    out = [f"{head} -> {', '.join(_target(t) for t in m.targets)}" + (f"  (level {m.level})" if m.level else "")]
    out += [f"{head}: param {p.name} = {expr_text(p.value)}" for p in m.params]
    out += [f"{head}: let {s.name} = {expr_text(s.value)}" for s in m.lets]
    if m.mode is not None:
        out.append(f"{head}: mode {_mode_text(m.mode)}")
    if m.when is not None:
        out.append(f"{head}: when {expr_text(m.when)}")
    out += [f"{head}: output " + (f"{o.target} = " if o.target else "") + expr_text(o.value) for o in m.outputs]
    if m.once:
        out.append(f"{head}: packets once")
    elif m.every is not None:
        per, ph = m.every
        out.append(f"{head}: packets every {expr_text(per)}" + (f" phase {expr_text(ph)}" if ph is not None else ""))
    return out


def _decl_lines(item) -> tuple[int, str, list[str]]:
    """(group, sort name, lines) of one top-level AST item."""
    ty = lambda t: f" : {_ast_type(t)}" if t is not None else ""  # noqa: E731
    if isinstance(item, A.CircuitDecl):
        return 0, "", [f"circuit {item.name}"]
    if isinstance(item, A.ClockDecl):
        return 0, "clock", [f"clock {expr_text(item.rate)}"]
    if isinstance(item, A.ImportDecl):
        return 1, item.path, [f'import "{item.path}"']
    if isinstance(item, A.TypeDecl):
        return 2, item.name, [f"type {item.name} = {_ast_type(item.type_expr)}"]
    if isinstance(item, A.SensorDecl):
        opts = (f" @ {expr_text(item.rate)}" if item.rate else "") + (f" unit {expr_text(item.unit)}" if item.unit else "")
        return 3, item.name, [f"sensor {item.name} : {_ast_type(item.type_expr)}{opts}"]
    if isinstance(item, A.ActuatorDecl):
        opts = (f" idle {item.idle[0]}" if item.idle else "") + (f" expire {expr_text(item.expire)}" if item.expire else "")
        return 4, item.name, [f"actuator {item.name} : {_ast_type(item.type_expr)}{opts}"]
    if isinstance(item, A.ConstDecl):
        return 5, item.name, [f"const {item.name}{ty(item.type_expr)} = {expr_text(item.value)}"]
    if isinstance(item, A.ParamDecl):
        return 6, item.name, [f"param {item.name}{ty(item.type_expr)} = {expr_text(item.value)}"]
    if isinstance(item, A.SignalDecl):
        return 7, item.name, [f"signal {item.name}{ty(item.type_expr)} = {expr_text(item.value)}"]
    if isinstance(item, A.MonostableDecl):
        return 8, item.name, [f"monostable {item.name} {_mode_text(item.mode)}"]
    if isinstance(item, A.ModuleDecl):
        return 10, item.name, _module_lines(item)
    if isinstance(item, A.Arbitration):
        hold = f" hold {expr_text(item.hold)}" if item.hold is not None else ""
        return 11, _target(item.target), [f"{_target(item.target)} <- {arb_text(item.arb)}{hold}"]
    return 12, "", [f"# unknown item {type(item).__name__}"]


def textconv_outline(prog: A.Program) -> str:
    """One line per declaration and module clause, grouped by kind and sorted by name:
    layout, comments and declaration order do not show; a changed clause is one line."""
    entries: list[tuple[int, str, list[str]]] = []
    for item in prog.items:
        if isinstance(item, A.LevelDecl):
            entries.append((9, item.name, [f"level {item.name}: {', '.join(sorted(m.name for m in item.modules))}"]))
            entries += [_decl_lines(m) for m in item.modules]
        else:
            entries.append(_decl_lines(item))
    entries.sort(key=lambda e: (e[0], e[1]))
    return TEXTCONV_HEADER + "".join(line + "\n" for _, _, lines in entries for line in lines)


TEXTCONV_HEADER = "# semantic outline (herbertc diff --textconv): no comments or layout; see git diff --no-textconv\n"
