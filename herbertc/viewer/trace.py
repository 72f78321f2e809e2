"""A trace CSV as the page stores it: per wire, run-length encoded.

A column is `{"v": [distinct values], "s": [start tick of each run], "i": [value index
of each run]}`: a wire that changes k times costs k+1 runs whatever the run's length,
so a 100k-tick run of a circuit whose wires mostly hold stays small.  Values are the
CSV cells verbatim (enum names, "" for no packet), so what the page shows is what the
trace says.
"""
from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

from herbertc.errors import UserError


@dataclass
class Table:
    header: list[str]
    columns: dict[str, list[str]]  # name -> one cell per tick

    @property
    def ticks(self) -> int:
        return len(next(iter(self.columns.values()), []))


def read_table(path: str | Path, kind: str, first: str, hint: str | None = None) -> Table:
    """A CSV whose header starts with `first` (e.g. "tick", "time_s")."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f))
    except (OSError, UnicodeDecodeError) as e:
        raise UserError(str(path), f"cannot read the {kind}: {getattr(e, 'strerror', None) or e}")
    if not rows or not rows[0] or rows[0][0] != first:
        raise UserError(str(path), f"not a {kind}: its header should start with '{first}'", 1, 1, hint)
    head, body = rows[0], rows[1:]
    for k, r in enumerate(body):
        if len(r) != len(head):
            raise UserError(str(path), f"{len(r)} cells; the header has {len(head)}", k + 2, 1)
    if not body:
        raise UserError(str(path), f"the {kind} has a header and no rows", 1, 1, hint)
    return Table(head, {h: [r[i] for r in body] for i, h in enumerate(head)})


def rle(cells: list[str]) -> dict:
    values: dict[str, int] = {}
    starts, idx = [], []
    prev = None
    for t, v in enumerate(cells):
        if v != prev:
            starts.append(t)
            idx.append(values.setdefault(v, len(values)))
            prev = v
    return {"v": list(values), "s": starts, "i": idx}


def unrle(col: dict, n: int) -> list[str]:
    """The inverse of rle (for tests and tools)."""
    out: list[str] = []
    bounds = col["s"][1:] + [n]
    for s, e, i in zip(col["s"], bounds, col["i"]):
        out += [col["v"][i]] * (e - s)
    return out
