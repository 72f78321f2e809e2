"""Writing what every wire did: CSV traces, VCD waveforms (pyvcd), timing diagrams
(matplotlib, in the style of figures 2-2 and 2-4).  All three are deterministic:
same run, same bytes.
"""
from __future__ import annotations

import re
from typing import Sequence

from herbertc.types import BitT, BitsT, EnumT, IntT, TwoWireT
from herbertc.wires import Column, format_cell


def write_csv(path: str, columns: Sequence[Column], rows: Sequence[Sequence[int | None]]) -> None:
    types = [c.type for c in columns]
    with open(path, "w", newline="", encoding="utf-8") as f:
        f.write("tick," + ",".join(c.name for c in columns) + "\n")
        for t, row in enumerate(rows):
            f.write(str(t) + "," + ",".join(format_cell(v, ty) for v, ty in zip(row, types)) + "\n")


def _vcd_name(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_:#()]", lambda m: {"[": "(", "]": ")", ".": ":"}.get(m.group(0), "_"), name)


def write_vcd(path: str, columns: Sequence[Column], rows: Sequence[Sequence[int | None]], clock_hz: float,
              circuit: str) -> None:
    from vcd import VCDWriter
    tick_ns = round(1e9 / clock_hz)
    with open(path, "w", encoding="utf-8") as f:
        with VCDWriter(f, timescale="1 ns", date="(deterministic)", version="herbertc",
                       comment=f"circuit {circuit}, one tick = {tick_ns} ns") as w:
            vars_ = []
            for c in columns:
                scope = f"{circuit}.{c.group}"
                t = c.type
                if isinstance(t, (EnumT, TwoWireT)):
                    v = w.register_var(scope, _vcd_name(c.name), "string", init="")
                elif isinstance(t, BitT):
                    v = w.register_var(scope, _vcd_name(c.name), "wire", size=1, init="z" if c.group in ("module", "node") else 0)
                else:
                    v = w.register_var(scope, _vcd_name(c.name), "wire", size=t.width,
                                       init="z" if c.group in ("module", "node") else 0)
                vars_.append(v)
            prev: list = [object()] * len(columns)
            for tick, row in enumerate(rows):
                ts = tick * tick_ns
                for i, (c, v) in enumerate(zip(columns, row)):
                    if v == prev[i] and type(v) is type(prev[i]):
                        continue
                    prev[i] = v
                    t = c.type
                    if isinstance(t, (EnumT, TwoWireT)):
                        w.change(vars_[i], ts, "-" if v is None else format_cell(v, t))
                    elif v is None:
                        w.change(vars_[i], ts, "z")
                    else:
                        w.change(vars_[i], ts, v & ((1 << t.width) - 1) if t.width > 1 or isinstance(t, BitT) else v)


def write_plot(path: str, columns: Sequence[Column], rows: Sequence[Sequence[int | None]], clock_hz: float,
               title: str, select: Sequence[str] | None = None, max_rows: int = 36) -> None:
    """A timing diagram: bits as square waves, packet streams as blips (figure 2-2),
    commands as labelled steps."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    idx = [i for i, c in enumerate(columns) if (select is None and c.group != "signal" or select is not None and c.name in select)]
    idx = idx[:max_rows]
    n = len(rows)
    fig_h = 0.42 * len(idx) + 1.2
    fig, ax = plt.subplots(figsize=(11, fig_h), dpi=100)
    xs = [t / clock_hz for t in range(n)]
    for k, i in enumerate(reversed(idx)):
        c = columns[i]
        y0 = k
        vals = [r[i] for r in rows]
        t = c.type
        color = {"sensor": "#1f5fa8", "mono": "#7a3fa0", "module": "#222222", "node": "#b05a00", "actuator": "#157a3a"}.get(c.group, "#555")
        if c.group in ("module", "node"):
            blips = [x for x, v in zip(xs, vals) if v is not None]  # one blip per packet (figure 2-2)
            if blips:
                ax.vlines(blips, y0, y0 + 0.7, color=color, linewidth=0.8)
            ax.hlines(y0, 0, xs[-1] if xs else 0, color="#bbbbbb", linewidth=0.5)
        elif isinstance(t, BitT):
            ax.step(xs, [y0 + 0.7 * (v or 0) for v in vals], where="post", color=color, linewidth=1.0)
        else:
            num = [v or 0 for v in vals]
            lo, hi = min(num, default=0), max(num, default=0)
            span = (hi - lo) or 1
            ax.step(xs, [y0 + 0.7 * (v - lo) / span for v in num], where="post", color=color, linewidth=1.0)
            if isinstance(t, (EnumT, TwoWireT)):
                last = None
                for x, v in zip(xs, vals):
                    if v != last:
                        ax.text(x, y0 + 0.75, format_cell(v, t), fontsize=6, color=color)
                        last = v
        ax.text(-0.01 * (xs[-1] if xs else 1), y0 + 0.3, c.name, ha="right", va="center", fontsize=7)
    ax.set_yticks([])
    ax.set_xlabel("time (s)")
    ax.set_title(title, fontsize=9)
    ax.set_ylim(-0.5, len(idx) + 0.2)
    ax.spines[["left", "right", "top"]].set_visible(False)
    fig.tight_layout()
    fig.savefig(path, metadata={"Software": None})
    plt.close(fig)
