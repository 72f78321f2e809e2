"""Scripted sensor input for `herbertc simulate --stimulus` (the test bench without a world).

Two formats, both piecewise constant (a sensor keeps its value until told otherwise;
everything starts at 0):
  TOML:  [[phase]] tables, each with `name`, `duration = "2 s"` (or `ticks = 20`) and
         sensor values (`beam = 1`, `tips = "0b0001"`, `can = { seen = 1, x = 3 }`).
         Phase boundaries are placed on cumulative time, each at the nearest tick.
  CSV:   a header `tick,SENSOR,...` (each column once); each row sets values from that
         tick on; an empty cell keeps the previous value, but every row has as many
         cells as the header; at least one row.
Errors point at file:line:col with the offending line.
"""
from __future__ import annotations

import csv
import io
import re
import tomllib
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Iterator

from herbertc.errors import UserError
from herbertc.suggest import did_you_mean

from .interface import CircuitInterface, PortType


@dataclass
class Phase:
    name: str
    start: int  # first tick
    ticks: int


@dataclass
class Stimulus:
    path: str
    changes: list[tuple[int, dict[str, int]]]  # (tick, {field: value}) sorted by tick
    phases: list[Phase] = field(default_factory=list)

    @property
    def length(self) -> int:
        if self.phases:
            return self.phases[-1].start + self.phases[-1].ticks
        return (self.changes[-1][0] + 1) if self.changes else 0

    def phase_at(self, tick: int) -> str | None:
        for p in self.phases:
            if p.start <= tick < p.start + p.ticks:
                return p.name
        return None

    def ticks(self, n: int) -> Iterator[dict[str, int]]:
        """The inputs of ticks 0..n-1 (one dict, updated in place)."""
        current: dict[str, int] = {}
        k = 0
        for t in range(n):
            while k < len(self.changes) and self.changes[k][0] <= t:
                current.update(self.changes[k][1])
                k += 1
            yield current


    def matrix(self, fields: list[str], n: int, start: int = 0):
        """The inputs of ticks start..start+n-1 as an (n, len(fields)) int64 array (numpy),
        columns in `fields` order; the same values `ticks` yields."""
        import numpy as np
        out: np.ndarray = np.zeros((n, len(fields)), np.int64)
        ticks = np.arange(start, start + n)
        for j, f in enumerate(fields):
            at = [(t, vals[f]) for t, vals in self.changes if f in vals]
            if not at:
                continue
            when = np.array([t for t, _ in at], np.int64)
            value = np.array([v for _, v in at], np.int64)
            k = np.searchsorted(when, ticks, side="right") - 1  # the last change at or before each tick
            out[:, j] = np.where(k >= 0, value[np.maximum(k, 0)], 0)
        return out


def fields_of(iface: CircuitInterface) -> dict[str, PortType]:
    out: dict[str, PortType] = {}
    for s in iface.sensors:
        if s.type.kind == "record":
            for n, t in s.type.fields:
                out[f"{s.name}.{n}"] = t
        else:
            out[s.name] = s.type
    return out


def _range(t: PortType) -> tuple[int, int]:
    if t.kind == "sint":
        return -(1 << (t.width - 1)), (1 << (t.width - 1)) - 1
    return 0, (1 << t.width) - 1


def _value(raw, t: PortType, where: str) -> int:
    if isinstance(raw, bool):
        v = int(raw)
    elif isinstance(raw, int):
        v = raw
    elif isinstance(raw, str):
        s = raw.strip().replace("_", "")
        try:
            v = int(s, 0) if not re.fullmatch(r"[01]+", s) or t.kind != "bits" else int(s, 2)
        except ValueError:
            raise ValueError(f"{where}: '{raw}' is not an integer (write 5, -3, 0x1f or 0b0101)")
    else:
        raise ValueError(f"{where}: expected an integer, not {type(raw).__name__}")
    lo, hi = _range(t)
    if not lo <= v <= hi:
        kind = {"bit": "a bit", "bits": f"bits[{t.width}]", "uint": f"u{t.width}", "sint": f"s{t.width}"}.get(t.kind, t.kind)
        raise ValueError(f"{where}: {v} is out of range for {kind} ({lo}..{hi})")
    return v


def _duration_seconds(raw, where: str) -> Fraction:
    from herbertc.units import dimension, parse_quantity, si
    q = parse_quantity(str(raw))
    if q is None or dimension(q[1]) != "time":
        raise ValueError(f"{where}: expected a duration such as \"2 s\" or \"150 ms\"")
    if q[0] <= 0:
        raise ValueError(f"{where}: {raw} is not positive")
    return si(*q)


def _tick_at(seconds: Fraction, clock_hz: float) -> int:
    """The tick nearest a point in time: phase boundaries sit on cumulative time, so
    15/25/14/50 ms phases at 100 Hz last 2/2/1/5 ticks (104 ms in 10 ticks, not 11)."""
    from herbertc.units import to_ticks
    return to_ticks(seconds, Fraction(clock_hz).limit_denominator(10**6))[0] if seconds > 0 else 0


def _line_of(text: str, pattern: str, start_line: int = 1) -> tuple[int | None, int | None]:
    lines = text.split("\n")
    rx = re.compile(pattern)
    for i in range(max(0, start_line - 1), len(lines)):
        m = rx.search(lines[i])
        if m:
            return i + 1, m.start() + 1
    return None, None


def load_stimulus(path: str, iface: CircuitInterface) -> Stimulus:
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise UserError(path, f"cannot read stimulus: {e.strerror}", hint="check the path given to --stimulus")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise UserError(path, "stimulus is not UTF-8 text")
    if path.endswith(".csv"):
        return _load_csv(path, text, iface)
    if path.endswith(".toml"):
        return _load_toml(path, text, iface)
    raise UserError(path, "unknown stimulus format", hint="use a .toml file ([[phase]] tables) or a .csv file (tick,SENSOR,... rows)")


def _load_toml(path: str, text: str, iface: CircuitInterface) -> Stimulus:
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        m = re.search(r"\(at line (\d+), column (\d+)\)", str(e))
        line, col = (int(m.group(1)), int(m.group(2))) if m else (None, None)
        raise UserError(path, f"TOML syntax error: {str(e).split(' (at')[0]}", line, col, text=text)
    phases_raw = doc.get("phase")
    extra = set(doc) - {"phase"}
    if extra:
        k = sorted(extra)[0]
        line, col = _line_of(text, rf"^\s*\[?{re.escape(k)}\b")
        raise UserError(path, f"unknown top-level key '{k}'", line, col, text=text,
                        hint="a stimulus is a list of [[phase]] tables")
    if not isinstance(phases_raw, list) or not phases_raw:
        raise UserError(path, "no [[phase]] tables", 1, 1, text=text,
                        hint='add e.g.\n[[phase]]\nname = "start"\nduration = "1 s"\nbeam = 0')
    return from_phases(phases_raw, iface, path, text)


def from_phases(phases_raw: list, iface: CircuitInterface, path: str = "<phases>", text: str = "") -> Stimulus:
    """A stimulus from phase tables as the TOML form has them (a list of dicts with `name`,
    `duration` or `ticks`, and sensor values): what `herbertc.Circuit.simulate` does with a
    list or dict of phases.  `text` (the TOML source, if any) places errors on a line."""
    try:
        return _phases(phases_raw, iface, path, text)
    except UserError as e:
        if not text:  # no source lines to point at
            e.line = e.col = None
        raise


def _phases(phases_raw: list, iface: CircuitInterface, path: str, text: str) -> Stimulus:
    fields = fields_of(iface)
    changes, phases = [], []
    t = 0
    elapsed = Fraction(0)  # seconds from the start to this phase's start
    clock = Fraction(iface.clock_hz).limit_denominator(10**6)
    header_line = 0
    for i, ph in enumerate(phases_raw):
        header_line = _line_of(text, r"^\s*\[\[\s*phase\s*\]\]", header_line + 1)[0] or 0
        where_line = header_line or 1
        if not isinstance(ph, dict):
            raise UserError(path, f"phase {i + 1} is not a table", where_line, 1, text=text)
        name = str(ph.get("name", f"phase{i + 1}"))
        try:
            if "ticks" in ph and "duration" in ph:
                raise ValueError("give `duration` or `ticks`, not both")
            if "ticks" in ph:
                n = ph["ticks"]
                if not isinstance(n, int) or isinstance(n, bool) or n < 1:
                    raise ValueError("`ticks` must be a positive integer")
                elapsed = Fraction(t + n) / clock
            elif "duration" in ph:
                elapsed += _duration_seconds(ph["duration"], "duration")
                n = _tick_at(elapsed, iface.clock_hz) - t
                if n < 1:
                    raise ValueError("shorter than one tick at this point of the stimulus")
            else:
                raise ValueError("missing `duration` (e.g. duration = \"2 s\") or `ticks`")
        except ValueError as e:
            line, col = _line_of(text, r"^\s*(duration|ticks)\s*=", where_line)
            raise UserError(path, f"phase '{name}': {e}", line or where_line, col or 1, text=text)
        vals: dict[str, int] = {}
        for k, v in ph.items():
            if k in ("name", "duration", "ticks"):
                continue
            items = [(f"{k}.{fk}", fv) for fk, fv in v.items()] if isinstance(v, dict) else [(k, v)]
            for fname, raw in items:
                line, col = _line_of(text, rf"^\s*\"?{re.escape(k)}\"?\s*=", where_line)
                if fname not in fields:
                    raise UserError(path, f"phase '{name}': '{fname}' is not a sensor of {iface.name}", line, col, text=text,
                                    hint=did_you_mean(fname, fields, "sensor"))
                try:
                    vals[fname] = _value(raw, fields[fname], fname)
                except ValueError as e:
                    raise UserError(path, f"phase '{name}': {e}", line, col, text=text)
        changes.append((t, vals))
        phases.append(Phase(name, t, n))
        t += n
    return Stimulus(path, changes, phases)


def from_columns(columns: dict[str, list[int]], iface: CircuitInterface, path: str = "<arrays>") -> Stimulus:
    """A stimulus from one value per tick for each named sensor field (every list as long;
    unnamed fields are 0): what `herbertc.Circuit.simulate` does with arrays or a DataFrame.
    Only changes are kept, as from a CSV stimulus."""
    fields = fields_of(iface)
    lengths = {len(v) for v in columns.values()}
    if len(lengths) > 1:
        raise UserError(path, "the sensor columns differ in length: " +
                        ", ".join(f"{k} {len(v)}" for k, v in columns.items()), hint="give every sensor one value per tick")
    for name, vals in columns.items():
        if name not in fields:
            raise UserError(path, f"'{name}' is not a sensor of {iface.name}", hint=did_you_mean(name, fields, "sensor"))
        for tick, v in enumerate(vals):
            try:
                _value(v, fields[name], name)
            except ValueError as e:
                raise UserError(path, f"tick {tick}: {e}") from None
            break  # one check of the type; the range is checked on the extremes below
        if vals:
            for v in (min(vals), max(vals)):
                try:
                    _value(v, fields[name], name)
                except ValueError as e:
                    raise UserError(path, f"tick {vals.index(v)}: {e}") from None
    changes: list[tuple[int, dict[str, int]]] = []
    prev: dict[str, int] = {}
    for tick, row in enumerate(zip(*columns.values())):
        diff = {k: int(v) for k, v in zip(columns, row) if prev.get(k) != v}
        if diff or tick == 0:
            changes.append((tick, diff))
            prev.update(diff)
    return Stimulus(path, changes)


def _load_csv(path: str, text: str, iface: CircuitInterface) -> Stimulus:
    fields = fields_of(iface)
    rows = list(csv.reader(io.StringIO(text)))
    if not rows or not rows[0]:
        raise UserError(path, "empty CSV stimulus", 1, 1, hint="the first row is a header: tick,SENSOR,...")
    header = [h.strip() for h in rows[0]]
    if header[0] != "tick":
        raise UserError(path, f"the first column must be 'tick', not '{header[0]}'", 1, 1, text=text)
    col = 1 + len(rows[0][0]) + 1
    first_col: dict[str, int] = {}
    for h, raw in zip(header[1:], rows[0][1:]):
        if h not in fields:
            raise UserError(path, f"'{h}' is not a sensor of {iface.name}", 1, col, text=text,
                            hint=did_you_mean(h, fields, "sensor"))
        if h in first_col:
            raise UserError(path, f"column '{h}' appears twice (first at column {first_col[h]})", 1, col, text=text,
                            hint="give each sensor field one column")
        first_col[h] = col
        col += len(raw) + 1
    changes = []
    last = -1
    for ln, row in enumerate(rows[1:], start=2):
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) != len(header):
            where = sum(len(c) + 1 for c in row[:len(header)]) + 1 if len(row) > len(header) else len(",".join(row)) + 1
            raise UserError(path, f"row has {len(row)} cell{'s' if len(row) != 1 else ''} but the header has {len(header)}",
                            ln, where, text=text, hint="leave a cell empty to keep the previous value, but keep its comma")
        try:
            tick = int(row[0])
        except ValueError:
            raise UserError(path, f"tick '{row[0]}' is not an integer", ln, 1, text=text)
        if tick <= last:
            raise UserError(path, f"tick {tick} is not after the previous row's tick {last}", ln, 1, text=text,
                            hint="rows are in increasing tick order")
        last = tick
        vals = {}
        pos = len(row[0]) + 2
        for h, cell in zip(header[1:], row[1:]):
            if cell.strip():
                try:
                    vals[h] = _value(cell, fields[h], h)
                except ValueError as e:
                    raise UserError(path, str(e), ln, pos, text=text)
            pos += len(cell) + 1
        changes.append((tick, vals))
    if not changes:
        raise UserError(path, "the stimulus has a header but no rows", len(rows) or 1, 1, text=text,
                        hint="add rows such as `0,1` (tick, then a value per column); a row sets values from its tick on")
    return Stimulus(path, changes)
