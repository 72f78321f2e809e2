"""Pass 3: collect declarations into the circuit: the clock, types, constants, parameters,
sensors, actuators, signals, monostables, modules and levels.  Devices (sensors,
actuators, types) are global; everything else is named by the file that declares it
(herbertc/namespaces.py: `twist`, or `navigation::twist` when another file has a
`twist` too); a module-local `let` or `param` is qualified by its module.  Duplicates
are errors that point at both places.
"""
from __future__ import annotations

from pathlib import Path

from .. import ast as A
from .. import ir
from ..namespaces import SEP, short
from ..source import Span
from ..theta import MAX_HEADS, MAX_PATTERN_HEADS
from ..types import (BIT, BitsT, EnumT, GradedT, IntT, MAX_WIDTH, RecordT, TwoWireT, ThetaT, Type, Unit, VectorT,
                     parse_int_type)
from ..units import dimension, si
from .context import PassContext
from .durations import duration_ticks, quantity_text

RESERVED = {"mode", "true", "false", "stay", "none", "last"}
DEVICES = (A.TypeDecl, A.SensorDecl, A.ActuatorDecl)
NAMESPACED = (A.ConstDecl, A.ParamDecl, A.SignalDecl, A.MonostableDecl, A.ModuleDecl, A.LevelDecl)


def qualify(ctx: PassContext) -> None:
    """Name every file's namespace and give each namespaced declaration its entity name:
    the short name, or `NS::name` when more than one file declares that short name."""
    ns = ctx.circuit.names
    first: dict[str, A.Program] = {}
    for prog in ctx.programs:
        decl = next((i for i in prog.items if isinstance(i, A.CircuitDecl)), None)
        from pathlib import Path
        name = decl.name if decl is not None else Path(prog.path).stem.replace("-", "_")
        if name in first:
            span = decl.name_span if decl is not None else Span(prog.path, 1, 1, 1, 2)
            d = ctx.diags.error("E0112", f"two files are both circuit '{name}': {first[name].path} and {prog.path}", span,
                                help="every file is a namespace; give each its own `circuit NAME`")
            d.notes.append(("the other file", Span(first[name].path, 1, 1, 1, 2)))
        first.setdefault(name, prog)
        ns.ns_of_file[prog.path] = name
    files: dict[str, set[str]] = {}
    for d in ctx.decls:
        if isinstance(d, A.Decl) and SEP in d.name:
            ctx.diags.error("E0110", f"'{d.name}': a declaration's name is never qualified", d.name_span,
                            help=f"write `{short(d.name)}`; the file it is in is its namespace")
            d.name = short(d.name)
    for d in ctx.decls:
        if isinstance(d, NAMESPACED):
            files.setdefault(_base(d.name), set()).add(d.span.file)
    for d in ctx.decls:
        if not isinstance(d, NAMESPACED):
            continue
        base = _base(d.name)
        if len(files[base]) > 1:
            d.name = f"{ns.namespace(d.span.file)}{SEP}{d.name}"
        if isinstance(d, A.ModuleDecl) and d.level is not None and len(files.get(d.level, ())) > 1:
            d.level = f"{ns.namespace(d.span.file)}{SEP}{d.level}"
    done: set[tuple[str, str]] = set()
    for d in ctx.decls:
        if isinstance(d, NAMESPACED) and (_base(short(d.name)), d.span.file) not in done:
            done.add((_base(short(d.name)), d.span.file))
            ns.add(_base(short(d.name)), d.span.file, _base(d.name))


def _base(name: str) -> str:
    return name.split("[")[0]


def run(ctx: PassContext) -> None:
    c = ctx.circuit
    root = ctx.programs[-1] if ctx.programs else None
    c.files = [p.path for p in ctx.programs]
    seen: dict[str, Span] = {}
    devices: dict[str, Span] = {}
    qualify(ctx)
    _clock(ctx, root)
    if root is not None:
        names = [i for i in root.items if isinstance(i, A.CircuitDecl)]
        if names:
            c.name = names[0].name
        else:
            c.name = Path(root.path).stem.replace("-", "_")

    def claim(name: str, span: Span, what: str) -> bool:
        base = short(name).split("[")[0]
        if "__" in base or base.endswith("_"):
            ctx.diags.error("E0110", f"'{name}' is reserved: names may not contain '__' or end with '_'", span,
                            help="generated code uses these to keep every name distinct")
            return False
        if name in seen or short(name) in devices and what not in ("sensor", "actuator", "type"):
            first_span = seen.get(name) or devices[short(name)]
            elsewhere = first_span.file != span.file and what in ("sensor", "actuator", "type")
            d = ctx.diags.error("E0102", f"duplicate name '{short(name)}' ({what})", span,
                                help="declare the robot's devices once, in a file every subsystem imports"
                                if elsewhere else
                                "every sensor, signal, module, actuator, constant and type needs its own name")
            d.notes.append(("first declared here", first_span))
            return False
        seen[name] = span
        if what in ("sensor", "actuator", "type"):
            devices[name] = span
        return True

    for d in ctx.decls:
        if isinstance(d, A.TypeDecl) and claim(d.name, d.name_span, "type"):
            ctx.type_decls[d.name] = d
    for name in list(ctx.type_decls):
        c.types[name] = resolve_type(ctx, ctx.type_decls[name].type_expr, name)

    for d in ctx.decls:
        if isinstance(d, A.ConstDecl) and claim(d.name, d.name_span, "constant"):
            t = resolve_type(ctx, d.type_expr, d.name) if d.type_expr else None
            c.consts[d.name] = ir.Const(d.name, d.span, t, 0)  # value set by check_types
            c.consts[d.name].decl = d
        elif isinstance(d, A.ParamDecl) and claim(d.name, d.name_span, "parameter"):
            declare_param(ctx, d, d.name)
        elif isinstance(d, A.SensorDecl) and claim(d.name, d.name_span, "sensor"):
            _sensor(ctx, d)
        elif isinstance(d, A.ActuatorDecl) and claim(d.name, d.name_span, "actuator"):
            t = resolve_type(ctx, d.type_expr, d.name)
            if isinstance(t, (RecordT, BitsT)):
                ctx.diags.error("E0201", f"actuator '{d.name}' has type {t}; a command is an enumeration, "
                                "a two-wire bundle, a bit or an integer", d.type_expr.span)
            a = ir.Actuator(d.name, d.span, t, None, "", ir.Dur(1))
            a.decl = d
            c.actuators[d.name] = a
        elif isinstance(d, A.SignalDecl) and claim(d.name, d.name_span, "signal"):
            t = resolve_type(ctx, d.type_expr, d.name) if d.type_expr else None
            c.signals[d.name] = ir.Signal(d.name, d.span, t, d.value)
        elif isinstance(d, A.MonostableDecl) and claim(d.name, d.name_span, "monostable"):
            c.monostables[d.name] = _monostable(d.name, d.mode, None)
        elif isinstance(d, A.ModuleDecl) and claim(d.name, d.name_span, "module"):
            _module(ctx, d)
        elif isinstance(d, A.LevelDecl) and claim(d.name, d.name_span, "level"):
            c.levels[d.name] = []
    # levels list their (expanded) modules in declaration order
    for m in c.modules.values():
        if m.level is not None and m.level in c.levels:
            c.levels[m.level].append(m.name)


def _clock(ctx: PassContext, root) -> None:
    clocks = [i for p in ctx.programs for i in p.items if isinstance(i, A.ClockDecl)]
    if root is not None:
        own = [i for i in root.items if isinstance(i, A.ClockDecl)]
        clocks = own or clocks
    if len([i for i in (root.items if root else []) if isinstance(i, A.ClockDecl)]) > 1:
        ctx.diags.error("E0102", "the clock is declared twice", [i for i in root.items if isinstance(i, A.ClockDecl)][1].span)
    if not clocks:
        return
    q = clocks[0].rate
    if q.unit != "Hz" or q.value <= 0 or q.value > 100000:
        ctx.diags.error("E0303", f"clock must be a positive rate in Hz up to 100 kHz, not {q.value} {q.unit}", q.span,
                        help="write e.g. clock 100 Hz")
        return
    ctx.circuit.clock_hz = q.value


def resolve_type(ctx: PassContext, te: A.TypeExpr | None, owner: str) -> Type | None:
    if te is None:
        return None
    if isinstance(te, A.TName):
        if te.name == "bit":
            return BIT
        it = parse_int_type(te.name)
        if it is not None:
            if not 1 <= it.width <= MAX_WIDTH or (it.signed and it.width < 2):
                ctx.diags.error("E0202", f"width of {te.name} is out of range (u1..u{MAX_WIDTH}, s2..s{MAX_WIDTH})", te.span)
                return IntT(it.signed, min(max(it.width, 2), MAX_WIDTH))
            return it
        if te.name in ctx.circuit.types:
            return ctx.circuit.types[te.name]
        if te.name in ctx.type_decls:
            t = resolve_type(ctx, ctx.type_decls[te.name].type_expr, te.name)
            ctx.circuit.types[te.name] = t
            return t
        ctx.diags.error("E0106", f"unknown type '{te.name}'", te.span,
                        help="types are bit, uN, sN, bits[N], or a name declared with `type`")
        return None
    if isinstance(te, A.TBits):
        if not 1 <= te.width <= MAX_WIDTH:
            ctx.diags.error("E0202", f"bits[{te.width}] is out of range (1..{MAX_WIDTH})", te.span)
            return BitsT(max(1, min(te.width, MAX_WIDTH)))
        return BitsT(te.width)
    if isinstance(te, A.TEnum):
        labels = [l for l, _ in te.labels]
        for (l, sp) in te.labels:
            if labels.count(l) > 1:
                ctx.diags.error("E0205", f"label '{l}' appears twice in the enumeration", sp)
                break
        return EnumT(owner, tuple(dict.fromkeys(labels)))
    if isinstance(te, A.TTwoWire):
        (a, sa), (b, sb) = te.wires
        if a == b or {a, b} & {"stay", "none"}:
            ctx.diags.error("E0205", "a two-wire bundle needs two distinct wire names (not 'stay' or 'none')", te.span)
        return TwoWireT(owner, (a, b))
    if isinstance(te, A.TGraded):
        n = 15 if te.frac is None else te.frac
        if not 1 <= n <= 15:
            ctx.diags.error("E0202", f"graded[{n}] is out of range: 1..15 fraction bits", te.span,
                            help="the product of two strengths must fit 31 bits (docs/semantics.md, 'Graded values')")
            n = min(max(n, 1), 15)
        if te.wires is None:
            return GradedT(n)
        (a, _), (b, _) = te.wires
        if a == b:
            ctx.diags.error("E0205", "a graded bundle needs two distinct bundle names", te.span)
        return GradedT(n, owner, (a, b))
    if isinstance(te, A.TVector):
        n = te.heads
        if not (4 <= n <= MAX_HEADS and n % 4 == 0):
            ctx.diags.error("E0202", f"vector[{n}] is out of range: a multiple of 4 headings in 4..{MAX_HEADS}", te.span,
                            help="a quarter turn must be a heading (sin is the cosine table a quarter on), and a "
                                 "theta-space node sums N headings a tick (docs/semantics.md, 'Vector fusion')")
            n = min(max(n - n % 4, 4), MAX_HEADS)
        return VectorT(n)
    if isinstance(te, A.TTheta):
        n = te.heads
        if not (4 <= n <= MAX_PATTERN_HEADS and n % 4 == 0):
            ctx.diags.error("E0202", f"theta[{n}] is out of range: a multiple of 4 headings in 4..{MAX_PATTERN_HEADS}",
                            te.span, help="a pattern's cells share one 60-bit value: 4 headings of 15 bits, 8 of 7, "
                                          "12 of 5, 16 and 20 of 3 (docs/semantics.md, 'Vector fusion')")
            n = min(max(n - n % 4, 4), MAX_PATTERN_HEADS)
        return ThetaT(n)
    if isinstance(te, A.TRecord):
        fields = []
        names = set()
        for fname, fte, fsp in te.fields:
            if fname in names:
                ctx.diags.error("E0102", f"duplicate field '{fname}'", fsp)
                continue
            names.add(fname)
            ft = resolve_type(ctx, fte, f"{owner}.{fname}")
            if isinstance(ft, RecordT):
                ctx.diags.error("E0201", "records cannot nest", fte.span)
                continue
            if ft is not None:
                fields.append((fname, ft))
        return RecordT(owner, tuple(fields))
    return None


def declare_param(ctx: PassContext, d: A.ParamDecl, qualified: str) -> ir.Param | None:
    c = ctx.circuit
    v = d.value
    text = _text(v)
    if isinstance(v, A.Unary) and v.op == "-" and isinstance(v.operand, A.QuantityLit) and dimension(v.operand.unit) == "time":
        ctx.diags.error("E0302", f"parameter {qualified} is a negative duration (-{_text(v.operand)})",
                        v.span, help="a duration is at least one tick long")
        return None
    if isinstance(v, A.QuantityLit) and dimension(v.unit) == "time":
        ticks = duration_ticks(ctx, v, f"parameter {qualified}")
        p = ir.Param(qualified, d.span, "duration", IntT(False, 32), ticks, text)
    else:
        t = resolve_type(ctx, d.type_expr, qualified) if d.type_expr else None
        val = _const_int(v)
        if t is None or not isinstance(t, (IntT, BitsT)) and t != BIT or val is None:
            ctx.diags.error("E0201", f"parameter '{qualified}' must be a duration (1 s), a typed integer or a bit vector",
                            d.value.span, help=f"write `param {d.name} = 1 s`, `param {d.name} : u8 = 20` or "
                            f"`param {d.name} : bits[16] = 0xe007`")
            return None
        if isinstance(t, IntT) and not t.fits(val) or t == BIT and val not in (0, 1) \
                or isinstance(t, BitsT) and not 0 <= val < 1 << t.width:
            ctx.diags.error("E0203", f"parameter value {val} does not fit {t}", d.value.span)
            val = 0
        p = ir.Param(qualified, d.span, "int", t, val, text)
    c.params[qualified] = p
    return p


def _const_int(e: A.Expr) -> int | None:
    if isinstance(e, A.IntLit):
        return e.value
    if isinstance(e, A.BoolLit):
        return int(e.value)
    if isinstance(e, A.Unary) and e.op == "-" and isinstance(e.operand, A.IntLit):
        return -e.operand.value
    return None


def _text(e: A.Expr) -> str:
    if isinstance(e, A.QuantityLit):
        return quantity_text(e)
    v = _const_int(e)
    return str(v) if v is not None else "?"


def _sensor(ctx: PassContext, d: A.SensorDecl) -> None:
    t = resolve_type(ctx, d.type_expr, d.name)
    if isinstance(t, (EnumT, TwoWireT, GradedT, VectorT, ThetaT)):
        ctx.diags.error("E0201", f"sensor '{d.name}' cannot have type {t}; sensors are bits, integers, bit vectors or records",
                        d.type_expr.span, help="a sensor reads counts: make a strength with frac(x, FULL_SCALE)"
                        if isinstance(t, GradedT) else "a sensor reads counts: make a command with vec(m, k) or "
                        "cosine(m, k) in a module" if isinstance(t, (VectorT, ThetaT)) else None)
    s = ir.Sensor(d.name, d.span, t)
    if d.rate is not None:
        if d.rate.unit != "Hz" or d.rate.value <= 0:
            ctx.diags.error("E0303", f"sensor rate must be a positive frequency in Hz, not {_text(d.rate)}", d.rate.span,
                            help="write e.g. sensor beam : bit @ 9.8 Hz")
        elif d.rate.value > ctx.circuit.clock_hz:
            ctx.diags.error("E0303", f"sensor rate {_text(d.rate)} is faster than the clock "
                            f"({float(ctx.circuit.clock_hz):g} Hz)", d.rate.span,
                            help="a sensor cannot update more often than the circuit ticks")
        else:
            s.rate_hz = d.rate.value
            s.rate_text = _text(d.rate)
    if d.unit is not None:
        dim = dimension(d.unit.unit)
        if dim not in ("length", "angle") or d.unit.value <= 0:
            ctx.diags.error("E0301", f"a sensor's unit is a positive length or angle per count, not {_text(d.unit)}",
                            d.unit.span, help="write e.g. sensor hand_x : s8 unit 0.25 in")
        elif not isinstance(t, IntT):
            ctx.diags.error("E0301", "only integer sensors can carry a unit", d.unit.span)
        else:
            s.unit = Unit(dim, si(d.unit.value, d.unit.unit), _text(d.unit))
            t = IntT(t.signed, t.width, s.unit)
    s.type = t
    ctx.circuit.sensors[d.name] = s


def _monostable(name: str, m: A.ModeSpec, module: str | None) -> ir.Monostable:
    mono = ir.Monostable(name, m.span, m.kind, ir.Dur(1), m.set_when, m.clear_when, None, module)
    mono.spec = m  # durations are converted by convert_durations
    return mono


def _module(ctx: PassContext, d: A.ModuleDecl) -> None:
    c = ctx.circuit
    counts: dict[str, list[Span]] = {}
    for kind, sp in d.items_span:
        counts.setdefault(kind, []).append(sp)
    for kind in ("mode", "when", "every", "once"):
        if len(counts.get(kind, [])) > 1:
            ctx.diags.error("E0109", f"module '{d.name}' has more than one `{ 'packets' if kind in ('every', 'once') else kind}` clause",
                            counts[kind][1])
    if "every" in counts and "once" in counts:
        ctx.diags.error("E0109", f"module '{d.name}' says both `packets every` and `packets once`", counts["once"][0])
    if not d.outputs:
        ctx.diags.error("E0109", f"module '{d.name}' has no `output` (its transfer function)", d.name_span,
                        help="add e.g. `output open`; a fixed action pattern is a constant output")
    m = ir.Module(d.name, d.span, d.level, d.when, None, once=d.once)
    m.decl = d
    if d.array is not None:
        m.array = d.name.split("[")[0]
        m.index = d.index
    if d.mode is not None:
        mono = _monostable(f"{d.name}.mode", d.mode, d.name)
        m.mode = mono
        c.monostables[mono.name] = mono
    local: set[str] = set()
    for item in list(d.params) + list(d.lets):
        if "__" in item.name or item.name.endswith("_"):
            ctx.diags.error("E0110", f"'{item.name}' is reserved: names may not contain '__' or end with '_'", item.name_span,
                            help="generated code uses these to keep every name distinct")
    for p in d.params:
        if p.name in local or p.name in RESERVED:
            ctx.diags.error("E0102", f"duplicate name '{p.name}' in module '{d.name}'", p.name_span)
            continue
        local.add(p.name)
        qual = f"{m.array or d.name}.{p.name}"
        if qual in c.params and m.array is not None:
            m.params.append(c.params[qual])  # array elements share their params
            continue
        prm = declare_param(ctx, p, qual)
        if prm is not None:
            m.params.append(prm)
    for let in d.lets:
        if let.name in local or let.name in RESERVED:
            ctx.diags.error("E0102", f"duplicate name '{let.name}' in module '{d.name}'", let.name_span)
            continue
        local.add(let.name)
        t = resolve_type(ctx, let.type_expr, let.name) if let.type_expr else None
        s = ir.Signal(f"{d.name}.{let.name}", let.span, t, let.value, module=d.name)
        m.lets.append(s)
        c.signals[s.name] = s
    # outputs: one per target
    targets = d.targets
    tnames = [t.actuator for t in targets]
    for t in targets:
        if tnames.count(t.actuator) > 1:
            ctx.diags.error("E0102", f"module '{d.name}' names actuator '{t.actuator}' twice", t.span)
    for o in d.outputs:
        if o.target is None:
            if len(targets) != 1:
                ctx.diags.error("E0109", f"module '{d.name}' drives {len(targets)} actuators; name the one this output is for",
                                o.span, help=f"write `output {tnames[0] if tnames else 'ACTUATOR'} = ...`")
                continue
            tgt = targets[0]
        else:
            match = [t for t in targets if t.actuator == o.target]
            if not match:
                ctx.diags.error("E0101", f"module '{d.name}' does not drive '{o.target}'", o.span,
                                help=f"it drives: {', '.join(tnames)}")
                continue
            tgt = match[0]
        if any(x.actuator == tgt.actuator for x in m.outputs):
            ctx.diags.error("E0109", f"module '{d.name}' has two outputs for '{tgt.actuator}'", o.span)
            continue
        out = ir.Output(m, tgt.actuator, tgt.wire, o.value, None, o.span)
        out.target_span = tgt.span
        m.outputs.append(out)
    for t in targets:
        if d.outputs and not any(x.actuator == t.actuator for x in m.outputs) and len(targets) > 1:
            ctx.diags.error("E0109", f"module '{d.name}' drives '{t.actuator}' but has no output for it", t.span)
    c.modules[d.name] = m
