"""Pass 6: every declaration-level duration to ticks at the circuit's clock (mode
memories, refractory periods, packet rates and phases, actuator expiry), and each
actuator's idle behaviour to a command code.  Durations shorter than a tick are errors.
(held()'s duration is converted where it is type-checked; node holds by the
arbitration pass.)
"""
from __future__ import annotations

from .. import ir
from ..types import BitT, EnumT, GradedT, IntT, ThetaT, TwoWireT, VectorT
from .durations import to_dur
from .context import PassContext


def run(ctx: PassContext) -> None:
    c = ctx.circuit
    for m in c.monostables.values():
        spec = m.spec
        if spec is None:  # not from source (built by a test or tool): durations already set
            continue
        what = f"{'mode memory of ' + m.module if m.module else 'monostable ' + m.name}"
        m.duration = to_dur(ctx, spec.duration, f"duration of the {what}", m.module)
        if spec.refractory is not None:
            m.refractory = to_dur(ctx, spec.refractory, f"refractory period of the {what}", m.module)
    for mod in c.modules.values():
        d = mod.decl
        if d is None:
            continue
        if d.every is not None:
            every, phase = d.every
            mod.every = to_dur(ctx, every, f"packet period of {mod.name}", mod.name)
            if phase is not None:
                mod.phase = to_dur(ctx, phase, f"packet phase of {mod.name}", mod.name, minimum=0)
                if mod.phase.ticks >= mod.every.ticks:
                    ctx.diags.error("E0302", f"packet phase {mod.phase} of {mod.name} is not shorter than its period {mod.every}",
                                    phase.span, help="the phase is an offset within one period")
    for a in c.actuators.values():
        ad = a.decl
        if ad is None:
            continue
        if ad.expire is not None:
            a.expire = to_dur(ctx, ad.expire, f"expiry of actuator {a.name}", None)
            a.expire_explicit = True
        if ad.idle is None:
            ctx.diags.error("E0206", f"actuator '{a.name}' does not say what it does when no valid command arrives",
                            ad.name_span, help=_idle_help(a))
            continue
        label, span = ad.idle
        a.idle_text = label
        t = a.type
        if label == "last":
            a.idle = None
        elif isinstance(t, EnumT) and label in t.labels:
            a.idle = t.labels.index(label)
        elif isinstance(t, TwoWireT) and t.code(label) is not None:
            a.idle = t.code(label)
        elif isinstance(t, GradedT) and label in ("0", "1"):  # silent (strength 0), or a scalar's full strength
            if label == "1" and t.wires:
                ctx.diags.error("E0206", f"a graded bundle idles at 0 (no bundle active), not 1", span)
            a.idle = t.one if label == "1" and not t.wires else 0
        elif isinstance(t, (VectorT, ThetaT)) and label == "0":  # magnitude 0 / every heading rated 0
            a.idle = 0
        elif isinstance(t, (IntT, BitT)) and label.lstrip("-").isdigit():
            v = int(label)
            if isinstance(t, IntT) and not t.fits(v) or isinstance(t, BitT) and v not in (0, 1):
                ctx.diags.error("E0206", f"idle value {v} does not fit {t}", span)
            a.idle = v
        elif t is not None:
            ctx.diags.error("E0206", f"'{label}' is not a command of {a.name}", span, help=_idle_help(a))


def _idle_help(a: ir.Actuator) -> str:
    t = a.type
    if isinstance(t, EnumT):
        return f"add `idle LABEL` with one of {', '.join(t.labels)}, or `idle last` to keep the last command"
    if isinstance(t, TwoWireT):
        return f"add `idle stay`, `idle none` (no valid command), `idle {t.wires[0]}`, `idle {t.wires[1]}` or `idle last`"
    if isinstance(t, GradedT):
        return "add `idle 0` (strength 0: no command) or `idle last`"
    if isinstance(t, ThetaT):
        return "add `idle 0` (every heading rated 0) or `idle last`"
    if isinstance(t, VectorT):
        return "add `idle 0` (magnitude 0 at heading 0: no vector) or `idle last`"
    return "add `idle VALUE` or `idle last`"
