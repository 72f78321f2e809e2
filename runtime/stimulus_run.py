"""Running a controller against a scripted stimulus (`herbertc simulate --stimulus`).

The C backend runs in blocks through NAME_run / NAME_run_traced: the stimulus is expanded
into an input matrix (Stimulus.matrix) and each block crosses into C once, instead of
one ctypes call and two dicts per tick.  Other backends step tick by tick.  Either way
the trace comes back as runtime.trace.Rows (distinct rows + per-tick index), which the
writers format once per distinct row.
"""
from __future__ import annotations

from .stimulus import Stimulus
from .trace import Rows

BLOCK = 1 << 16  # ticks per call into C: bounds the input, command and wire buffers


def run_stimulus(ctl, stim: Stimulus, n: int, trace: bool) -> tuple[dict[str, int], Rows]:
    """Run `ctl` (a runtime.backends controller, reset) for n ticks of `stim`.  Returns the
    last tick's commands {actuator: code} and, if trace, every tick's probe row (else no rows)."""
    run_arrays = getattr(ctl, "run_arrays", None)
    if run_arrays is None:
        return _run_stepwise(ctl, stim, n, trace)
    names = ctl.actuators
    ids: dict[tuple, int] = {}
    index: list[int] = []
    last = None
    for start in range(0, n, BLOCK):
        outs, rows = run_arrays(stim.matrix(ctl.fields, min(BLOCK, n - start), start), trace)
        last = outs[-1]
        if rows is not None:  # merge this block's distinct rows into the run's
            remap = [ids.setdefault(r, len(ids)) for r in rows.distinct]
            index += [remap[i] for i in rows.order]
    final = {} if last is None else dict(zip(names, (int(v) for v in last)))
    return final, Rows(list(ids), index)


def _run_stepwise(ctl, stim: Stimulus, n: int, trace: bool) -> tuple[dict[str, int], Rows]:
    outs: dict[str, int] = {}
    if not trace:
        for inputs in stim.ticks(n):
            outs = ctl.step(inputs)
        return outs, Rows([], [])
    step, probe = ctl.step, ctl.probe
    ids: dict[tuple, int] = {}
    index: list[int] = []
    for inputs in stim.ticks(n):
        outs = step(inputs)
        r = probe()
        index.append(ids.setdefault(r if type(r) is tuple else tuple(r), len(ids)))
    return outs, Rows(list(ids), index)
