"""Writing what every wire did: CSV traces, VCD waveforms (pyvcd), timing diagrams
(matplotlib, in the style of figures 2-2 and 2-4).  All three are deterministic:
same run, same bytes.  Every actuator's column is followed by its winner
(`ACTUATOR.winner`, herbertc/winners.py): a label column in the CSV, a string in the VCD
("-" for none), a row of named bars in the diagram.
"""
from __future__ import annotations

import re
from typing import Iterable, Iterator, Sequence, TextIO, TypeVar

from herbertc.types import BitT, EnumT, TwoWireT, fmt_value
from herbertc.wires import Column, format_cell


class Rows(Sequence[tuple]):
    """A run's trace rows stored as its distinct rows plus, per tick, which one.

    Most ticks repeat an earlier tick's wires (a stimulus is piecewise constant, a
    controller settles), so a 100k-tick trace holds a few hundred distinct rows; writers
    format each distinct row once.  Behaves as a read-only sequence of row tuples.
    """

    def __init__(self, distinct: list[tuple], order: Sequence[int]):
        self.distinct = distinct
        self.order = order  # tick -> position in distinct

    @classmethod
    def of(cls, rows: Iterable[Sequence[int | None]]) -> "Rows":
        if isinstance(rows, Rows):
            return rows
        ids: dict[tuple, int] = {}
        index = [ids.setdefault(r if type(r) is tuple else tuple(r), len(ids)) for r in rows]
        return cls(list(ids), index)

    def __len__(self) -> int:
        return len(self.order)

    def __eq__(self, other: object) -> bool:
        """Equal to any sequence of the same row tuples, tick by tick."""
        if not isinstance(other, Sequence):
            return NotImplemented
        return len(self) == len(other) and all(a == tuple(b) for a, b in zip(self, other))

    __hash__ = None  # type: ignore[assignment]  # mutable-content sequence: unhashable, like list

    def __getitem__(self, k):  # type: ignore[override]
        if isinstance(k, slice):
            return [self.distinct[i] for i in self.order[k]]
        return self.distinct[self.order[k]]

    def __iter__(self) -> Iterator[tuple]:
        d = self.distinct
        return (d[i] for i in self.order)


class CsvTraceWriter:
    """Streams trace rows to a CSV file, block by block (constant memory); each distinct
    row is formatted once.  Same bytes as writing every cell with format_cell."""

    BLOCK = 1 << 16

    def __init__(self, f: TextIO, columns: Sequence[Column]):
        self.f = f
        self.types = [c.type for c in columns]
        self.tick = 0
        self._text: dict[tuple, str] = {}
        f.write("tick," + ",".join(c.name for c in columns) + "\n")

    def _fmt(self, row: tuple) -> str:
        s = self._text.get(row)
        if s is None:
            if len(self._text) > 1 << 16:  # a run whose rows never repeat: do not grow without bound
                self._text.clear()
            s = self._text[row] = ",".join(["" if v is None else fmt_value(v, t) for v, t in zip(row, self.types)])
        return s

    def write(self, rows: Iterable[Sequence[int | None]]) -> None:
        """Append rows (a Rows, or any iterable of row tuples) as the next ticks."""
        if isinstance(rows, Rows):
            texts = [self._fmt(r) for r in rows.distinct]
            index = rows.order
            for a in range(0, len(index), self.BLOCK):
                t = self.tick + a
                self.f.write("".join([f"{t + k},{texts[i]}\n" for k, i in enumerate(index[a:a + self.BLOCK])]))
            self.tick += len(index)
            return
        fmt, t, out = self._fmt, self.tick, []
        for row in rows:
            out.append(f"{t},{fmt(row if type(row) is tuple else tuple(row))}\n")
            t += 1
            if len(out) >= self.BLOCK:
                self.f.write("".join(out))
                out.clear()
        self.f.write("".join(out))
        self.tick = t


def write_csv(path: str, columns: Sequence[Column], rows: Iterable[Sequence[int | None]]) -> None:
    with open(path, "w", newline="", encoding="utf-8") as f:
        CsvTraceWriter(f, columns).write(rows)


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
                    var = w.register_var(scope, _vcd_name(c.name), "string", init="")
                elif isinstance(t, BitT):
                    var = w.register_var(scope, _vcd_name(c.name), "wire", size=1,
                                         init="z" if c.group in ("module", "node") else 0)
                else:
                    var = w.register_var(scope, _vcd_name(c.name), "wire", size=t.width,
                                         init="z" if c.group in ("module", "node") else 0)
                vars_.append(var)
            prev: list = [object()] * len(columns)
            for tick, row in enumerate(rows):
                ts = tick * tick_ns
                for i, (c, v) in enumerate(zip(columns, row)):
                    if v == prev[i] and type(v) is type(prev[i]):
                        continue
                    prev[i] = v
                    t = c.type
                    if isinstance(t, (EnumT, TwoWireT)):  # "-": silent, or no winner
                        w.change(vars_[i], ts, "-" if v is None else format_cell(v, t) or "-")
                    elif v is None:
                        w.change(vars_[i], ts, "z")
                    else:
                        w.change(vars_[i], ts, v & ((1 << t.width) - 1) if t.width > 1 or isinstance(t, BitT) else v)


V = TypeVar("V")
PLOT_PRIORITY = ("actuator", "winner", "sensor", "mono", "module", "node", "signal")
_COLORS = {"sensor": "#1f5fa8", "mono": "#7a3fa0", "module": "#222222", "node": "#b05a00", "actuator": "#157a3a",
           "winner": "#157a3a", "signal": "#555555"}
_PALETTE = ("#8dd3c7", "#fdb462", "#bebada", "#fb8072", "#80b1d3", "#b3de69", "#fccde5", "#d9d9d9", "#bc80bd",
            "#ccebc5", "#ffed6f")


def plot_rows(columns: Sequence[Column], select: Sequence[str] | None, max_rows: int) -> list[int]:
    """Which columns a timing diagram shows, in trace order: the chosen names, or (by default)
    commands and winners first, then sensors, monostables, modules and nodes, up to max_rows."""
    if select is not None:
        return [i for i, c in enumerate(columns) if c.name in select][:max_rows]
    chosen: list[int] = []
    for group in PLOT_PRIORITY[:-1]:  # signals only on request
        chosen += [i for i, c in enumerate(columns) if c.group == group][:max_rows - len(chosen)]
    return sorted(chosen)


def _runs(vals: Sequence[V]) -> list[tuple[int, int, V]]:
    """[(first tick, end tick, value)] of the maximal runs of equal values."""
    out: list[tuple[int, int, V]] = []
    for t, v in enumerate(vals):
        if out and out[-1][2] == v and type(out[-1][2]) is type(v):
            out[-1] = (out[-1][0], t + 1, v)
        else:
            out.append((t, t + 1, v))
    return out


def write_plot(path: str, columns: Sequence[Column], rows: Sequence[Sequence[int | None]], clock_hz: float,
               title: str, select: Sequence[str] | None = None, max_rows: int = 36,
               phases: Sequence[tuple[str, int]] = ()) -> None:
    """A timing diagram (figures 2-2, 2-4): one row per wire, time across.

    bits are square waves; other values are steps on a scale written at the row's right
    (lowest..highest), labelled where they change; a module's or node's row is shaded while
    it sends packets and blank while it is silent (figure 2-2's packet stream, drawn as
    runs, not a mark per tick); an actuator's winner row is a bar per run of one winner,
    named.  `phases` [(name, first tick)] are dashed lines across every row."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    idx = plot_rows(columns, select, max_rows)
    n = len(rows)
    dt = 1 / clock_hz
    end = n * dt
    fig_h = 0.42 * len(idx) + 1.4
    fig, ax = plt.subplots(figsize=(11, fig_h), dpi=100)
    min_label = end / 60  # runs narrower than this get no text (it would overlap)
    winner_color: dict[str, str] = {}
    for k, i in enumerate(reversed(idx)):
        c = columns[i]
        y0 = k
        vals = [r[i] for r in rows]
        t = c.type
        color = _COLORS.get(c.group, "#555")
        ax.hlines(y0, 0, end, color="#dddddd", linewidth=0.5)
        if c.group == "winner":
            for a, b, v in _runs(vals):
                label = format_cell(v, t)
                if not label:
                    continue
                fill = winner_color.setdefault(label, _PALETTE[len(winner_color) % len(_PALETTE)])
                ax.broken_barh([(a * dt, (b - a) * dt)], (y0 + 0.05, 0.6), facecolors=fill, edgecolors="none")
                if (b - a) * dt >= min_label:
                    ax.text(a * dt, y0 + 0.35, " " + label, fontsize=6, va="center", clip_on=True)
        else:
            packets = c.group in ("module", "node")
            if packets:  # shade the runs of ticks with a packet
                spans = [(a * dt, (b - a) * dt) for a, b, v in _runs([v is not None for v in vals]) if v]
                ax.broken_barh(spans, (y0, 0.7), facecolors=color, alpha=0.12, edgecolors="none")
            num = [v for v in vals if v is not None]
            lo, hi = min(num, default=0), max(num, default=0)
            span = (hi - lo) or 1
            levels: list[float | None] = [None if v is None else y0 + (0.7 * v if isinstance(t, BitT) else 0.1 + 0.6 * (v - lo) / span)
                      for v in vals]
            xs: list[float] = []
            ys: list[float] = []
            for a, b, y in _runs(levels):  # a step line, broken where the wire is silent
                if y is None:
                    if xs:
                        ax.plot(xs, ys, color=color, linewidth=1.0)
                    xs, ys = [], []
                    continue
                xs += [a * dt, b * dt]
                ys += [y, y]
            if xs:
                ax.plot(xs, ys, color=color, linewidth=1.0)
            if num and not isinstance(t, (BitT, EnumT, TwoWireT)):  # the scale: lowest..highest drawn
                ax.text(end * 1.005, y0 + 0.35, f"{format_cell(lo, t)}..{format_cell(hi, t)}" if lo != hi else
                        format_cell(lo, t), fontsize=5.5, va="center", color=color)
            if not isinstance(t, BitT):
                for a, b, v in _runs(vals):
                    if v is not None and (b - a) * dt >= min_label:
                        ax.text(a * dt, y0 + 0.72, format_cell(v, t), fontsize=5.5, color=color, clip_on=True)
        ax.text(-0.01 * end, y0 + 0.3, c.name, ha="right", va="center", fontsize=7)
    top = len(idx) + 0.2
    for name, start in phases:
        x = start * dt
        ax.vlines(x, -0.3, top - 0.2, color="#999999", linewidth=0.6, linestyles="dashed")
        ax.text(x, top - 0.15, " " + name, fontsize=6.5, color="#555555", va="bottom")
    ax.set_yticks([])
    ax.set_xlim(0, end if end else 1)
    ax.set_xlabel("time (s)")
    ax.set_title(title, fontsize=9, pad=14 if phases else 6)
    ax.set_ylim(-0.5, top + (0.5 if phases else 0))
    ax.spines[["left", "right", "top"]].set_visible(False)
    fig.tight_layout()
    fig.savefig(path, metadata={"Software": None})
    plt.close(fig)
