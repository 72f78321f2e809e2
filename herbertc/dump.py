"""`herbertc compile --dump-ir`: the IR as text, for debugging the compiler and circuits."""
from __future__ import annotations

from . import ir


def _src(s) -> str:
    return s.module.name if isinstance(s, ir.Output) else s.id


def dump_ir(c: ir.Circuit) -> str:
    L = [f"circuit {c.name}  clock {float(c.clock_hz):g} Hz", ""]
    for s in c.sensors.values():
        L.append(f"sensor {s.name} : {s.type}" + (f" @ {s.rate_text}" if s.rate_hz else "") + (f" unit {s.unit}" if s.unit else ""))
    for p in c.params.values():
        L.append(f"param {p.name} = {p.source_text} ({p.kind}, default {p.default})")
    for s in c.signals.values():
        L.append(f"signal {s.name} : {s.type}")
    for m in c.monostables.values():
        L.append(f"monostable {m.name}: {m.kind} for {m.duration.ticks} ticks" + (f", refractory {m.refractory.ticks}" if m.refractory else ""))
    for m in c.modules.values():
        outs = ", ".join(f"{o.target}:{o.type}" for o in m.outputs)
        L.append(f"module {m.name} [{m.level or '-'}] -> {outs}  period {m.period}" + (" once" if m.once else "") + (" mode" if m.mode else ""))
    for n in c.nodes.values():
        ports = ", ".join(f"{p.role}={_src(p.source)}" for p in n.ports)
        L.append(f"node {n.id}: {n.kind}({ports}) hold {n.hold.ticks}" + (f" lock {n.lock.ticks}" if n.lock else "") + (f" wire {n.wire}" if n.wire else "") + (f" oversample {n.oversample}" if n.oversample > 1 else ""))
    for a in c.actuators.values():
        drv = _src(a.driver) if a.driver is not None else ", ".join(f"{w}<-{_src(s)}" for w, s in a.wire_drivers.items())
        L.append(f"actuator {a.name} : {a.type} <- {drv}  idle {a.idle_text}  expire {a.expire.ticks}")
    L += ["", "schedule:"] + [f"  {k}" for k in c.schedule]
    return "\n".join(L) + "\n"
