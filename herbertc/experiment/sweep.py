"""Parameter grids: `-P NAME=LO:HI:STEP` ranges and TOML grid files, as Variants.

`-P veer.hold=0.5s:2s:0.25s` is 0.5 s, 0.75 s, ... 2 s (HI included when the steps land
on it); `-P NAME=VALUE` is one value.  Several -P multiply out.  A grid file has one
table:

    [grid]
    "veer.hold" = ["0.5s", "1s", "1.5s"]   # a list of values
    "retrace.backup" = "0.5s:2s:0.5s"      # or a range
    hug_front = "0xe007"                   # or one value

Whether a value suits its parameter is the compiler's business (checked per grid point
before anything runs); this module only checks the grid's shape.
"""
from __future__ import annotations

import itertools
import re
import tomllib
from decimal import Decimal, InvalidOperation
from pathlib import Path

from herbertc.errors import UserError

MAX_POINTS = 10_000
_NUM = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([A-Za-z%]*)\s*$")


def _number(text: str, where: str) -> tuple[Decimal, str]:
    m = _NUM.match(text)
    if not m:
        raise UserError(None, f"{where}: '{text}' is not a number with an optional unit",
                        hint="a range is LO:HI:STEP, e.g. veer.hold=0.5s:2s:0.25s")
    try:
        return Decimal(m.group(1)), m.group(2)
    except InvalidOperation:
        raise UserError(None, f"{where}: '{text}' is not a number") from None


def expand(name: str, text: str, where: str | None = None) -> list[str]:
    """The values of one grid axis written as VALUE or LO:HI:STEP."""
    where = where or f"-P {name}={text}"
    if ":" not in text:
        if not text.strip():
            raise UserError(None, f"{where}: empty value", hint=f"e.g. -P {name}=1.5s")
        return [text.strip()]
    parts = text.split(":")
    if len(parts) != 3:
        raise UserError(None, f"{where}: a range has three parts, LO:HI:STEP (got {len(parts)})",
                        hint=f"e.g. -P {name}=0.5s:2s:0.25s")
    (lo, ulo), (hi, uhi), (step, ustep) = (_number(p, where) for p in parts)
    unit = ulo or uhi
    if (ulo and uhi and ulo != uhi) or (ustep and ustep != unit):
        raise UserError(None, f"{where}: LO, HI and STEP must share one unit (got "
                        f"'{ulo or '-'}', '{uhi or '-'}', '{ustep or '-'}')", hint="e.g. 0.5s:2s:0.25s")
    if step <= 0:
        raise UserError(None, f"{where}: STEP must be positive", hint=f"e.g. {lo}{unit}:{hi}{unit}:0.25{unit}")
    if hi < lo:
        raise UserError(None, f"{where}: HI ({hi}{unit}) is below LO ({lo}{unit})")
    n = int((hi - lo) / step) + 1
    if n > MAX_POINTS:
        raise UserError(None, f"{where}: {n} values; at most {MAX_POINTS} per axis", hint="a coarser STEP")
    return [_fmt(lo + k * step) + unit for k in range(n)]


def _fmt(d: Decimal) -> str:
    return format(d.normalize(), "f")


def numeric(text: str) -> float | None:
    """A grid value's number (its unit dropped; 0x.. integers too), for sorting and plotting."""
    m = _NUM.match(text)
    if m:
        return float(m.group(1))
    try:
        return float(int(text, 0))
    except ValueError:
        return None


def grid_from_params(items: list[str]) -> list[dict[str, str]]:
    """-P items (ranges allowed) -> every combination, as override dicts."""
    axes: dict[str, list[str]] = {}
    for item in items:
        if "=" not in item:
            raise UserError(None, f"-P {item}: expected NAME=VALUE or NAME=LO:HI:STEP",
                            hint="e.g. -P veer.hold=1.5s or -P veer.hold=0.5s:2s:0.25s")
        k, v = (s.strip() for s in item.split("=", 1))
        if not k:
            raise UserError(None, f"-P {item}: no parameter name before '='")
        if k in axes:
            raise UserError(None, f"-P {k} given twice", hint="one -P per parameter; a range covers several values")
        axes[k] = expand(k, v)
    return _product(axes)


def grid_from_file(path: str | Path) -> list[dict[str, str]]:
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as e:
        raise UserError(str(p), f"cannot read the grid file: {e.strerror}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        m = re.search(r"\(at line (\d+), column (\d+)\)", str(e))
        raise UserError(str(p), f"not valid TOML: {str(e).split(' (at line')[0]}",
                        int(m.group(1)) if m else None, int(m.group(2)) if m else None,
                        hint="a grid file is one [grid] table of NAME = [values] or NAME = \"LO:HI:STEP\"",
                        text=text) from None
    extra = set(data) - {"grid"}
    if "grid" not in data or not isinstance(data["grid"], dict) or extra:
        raise UserError(str(p), "a grid file has exactly one table, [grid]"
                        + (f" (found: {', '.join(sorted(extra))})" if extra else ""),
                        hint='[grid]\n  "veer.hold" = ["0.5s", "1s"]')
    axes: dict[str, list[str]] = {}
    for k, v in data["grid"].items():
        line = _line_of(text, k)
        where = f"{p}:{line}" if line else str(p)
        if isinstance(v, list):
            if not v or not all(isinstance(x, (str, int, float)) and not isinstance(x, bool) for x in v):
                raise UserError(str(p), f"grid.{k}: a non-empty list of values (strings or numbers)", line,
                                text=text, hint=f'"{k}" = ["0.5s", "1s"]')
            axes[k] = [str(x) for x in v]
        elif isinstance(v, (str, int, float)) and not isinstance(v, bool):
            axes[k] = expand(k, str(v), f"{where}: grid.{k}")
        else:
            raise UserError(str(p), f"grid.{k}: expected a value, a \"LO:HI:STEP\" range or a list", line,
                            text=text)
    if not axes:
        raise UserError(str(p), "the [grid] table is empty", hint='"veer.hold" = ["0.5s", "1s"]')
    return _product(axes)


def _line_of(text: str, key: str) -> int | None:
    for i, line in enumerate(text.split("\n"), 1):
        s = line.strip()
        if s.startswith((key, f'"{key}"', f"'{key}'")):
            return i
    return None


def _product(axes: dict[str, list[str]]) -> list[dict[str, str]]:
    names = list(axes)
    points = [dict(zip(names, combo)) for combo in itertools.product(*(axes[n] for n in names))]
    if len(points) > MAX_POINTS:
        raise UserError(None, f"the grid has {len(points)} points; at most {MAX_POINTS}", hint="coarser steps")
    return points
