"""`herbertc check --format json`: the diagnostics as one JSON array on stdout, one
object per diagnostic, for editors and CI annotations.  Built on `herbertc.load` (the
`Problem` records it returns or raises), so the JSON, the text form and the API cannot
disagree.  The shape is docs/schema/diagnostics.schema.json (a test validates against it)."""
from __future__ import annotations

import json
import sys

from .errors import CircuitError, Exit, Note, Problem


def _where(p: Problem | Note) -> dict:
    if p.line is None:
        return {"file": p.file, "line": None, "column": None, "end": None}
    return {"file": p.file, "line": p.line, "column": p.column,
            "end": {"line": p.end_line, "column": p.end_column}}


def problem_dict(p: Problem) -> dict:
    """One diagnostic; columns are 1-based, `end` is exclusive (as in Span)."""
    out = _where(p)
    out.update(severity=p.severity, code=p.code, message=p.message,
               notes=[dict(_where(n), message=n.message) for n in p.notes], help=p.help)
    return out


def check_json(files: list[str], params: list[str], hardware: bool = False) -> tuple[int, list[dict]]:
    """Load every file (herbertc.load); (exit status, diagnostics).  `hardware`: with the
    boards' budget warnings (W0901), as `check --hardware` prints them."""
    from .api import board_warnings, load, parse_params
    try:
        overrides = parse_params(params)
    except CircuitError as e:
        return e.status, [problem_dict(p) for p in e.problems]
    status: int = Exit.OK
    out: list[dict] = []
    for f in files:
        try:
            c = load(f, params=overrides, max_errors=0)  # every error
            problems = c.warnings + (board_warnings(c)[0] if hardware else [])
        except CircuitError as e:  # the status `check` gives
            problems, status = e.problems, max(status, e.status)
        out += [problem_dict(p) for p in problems]
    return status, out


def cmd_check_json(args) -> int:
    status, items = check_json(args.files, args.params, getattr(args, "hardware", False))
    sys.stdout.write(json.dumps(items, indent=1) + "\n")
    return status
