"""`herbertc check --format json`: the diagnostics as one JSON array on stdout, one
object per diagnostic, for editors and CI annotations.  The shape is
docs/schema/diagnostics.schema.json (a test validates against it)."""
from __future__ import annotations

import json
import sys

from .diagnostics import Diagnostic, Diagnostics, failure_status
from .source import Span


def _where(span: Span | None) -> dict:
    if span is None:
        return {"file": None, "line": None, "column": None, "end": None}
    return {"file": span.file, "line": span.line, "column": span.col,
            "end": {"line": span.end_line, "column": span.end_col}}


def diagnostic_dict(d: Diagnostic) -> dict:
    """One diagnostic; columns are 1-based, `end` is exclusive (as in Span)."""
    out = _where(d.span)
    out.update(severity=d.severity, code=d.code, message=d.message,
               notes=[dict(_where(span), message=msg) for msg, span in d.notes],
               help=d.help)
    return out


def check_json(files: list[str], params: list[str]) -> tuple[int, list[dict]]:
    """Run the checker on every file; (exit status, diagnostics)."""
    from .driver import compile_file
    from .errors import Exit
    from .params import parse_overrides
    from .passes.context import Options
    pre = Diagnostics()
    overrides = parse_overrides(params, pre)
    if pre.has_errors:
        return Exit.USAGE, [diagnostic_dict(d) for d in pre.sorted()]
    status: int = Exit.OK
    out: list[dict] = []
    for f in files:
        res = compile_file(f, Options(params=overrides, max_errors=0))  # every error
        out += [diagnostic_dict(d) for d in res.diags.sorted()]
        if not res.ok:  # the status `check` gives
            status = max(status, failure_status(res.diags))
    return status, out


def cmd_check_json(args) -> int:
    status, items = check_json(args.files, args.params)
    sys.stdout.write(json.dumps(items, indent=1) + "\n")
    return status
