"""The compiler driver: the passes, in order.  `herbertc check` runs them all and
stops there; `compile`/`simulate` hand the circuit to a backend.  The pipeline stops
at a pass boundary once errors have been reported (later passes would only repeat them),
and at any pass boundary once --max-errors errors are in (diagnostics.DEFAULT_MAX_ERRORS).
"""
from __future__ import annotations

import gc
import sys
from dataclasses import dataclass

from .diagnostics import Diagnostics
from .ir import Circuit
from .passes import (bind_taps, build_arbitration, check_causality, check_nesting, check_types, check_winners,
                     convert_durations, declare, expand_arrays, lint, load_imports, place_boards, prune_unused, resolve_names, schedule)
from .params import apply_overrides
from .passes.context import Options, PassContext
from .source import Span

# (name, module, stop after this pass if errors so far)
PASSES = [
    ("load-imports", load_imports, True),
    ("expand-arrays", expand_arrays, False),
    ("declare", declare, False),
    ("resolve-names", resolve_names, False),
    ("check-nesting", check_nesting, True),  # before the recursive passes meet a too-deep expression
    ("convert-durations", convert_durations, False),
    ("check-types", check_types, True),
    ("build-arbitration", build_arbitration, True),
    ("bind-taps", bind_taps, True),
    ("check-causality", check_causality, True),
    ("prune-unused", prune_unused, False),
    ("check-winners", check_winners, True),  # winner tables the backends can build (E0411)
    ("schedule", schedule, True),
    ("place-boards", place_boards, True),  # `board` declarations -> circuit.boards (docs/multiprocessor.md)
    ("lint", lint, False),
]


@dataclass
class Result:
    circuit: Circuit | None
    diags: Diagnostics

    @property
    def ok(self) -> bool:
        return self.circuit is not None and not self.diags.has_errors


def compile_file(path: str, options: Options | None = None, stop_after: str | None = None) -> Result:
    options = options or Options()
    diags = Diagnostics(options.max_errors)
    ctx = PassContext(diags, path, options)
    old = sys.getrecursionlimit()
    sys.setrecursionlimit(max(old, 20000))
    # The passes allocate millions of small objects and free few cycles: the cyclic
    # collector's full scans of the growing AST and IR were ~30% of a 5000-module check
    # (bench/frontend.py), so it is off while they run and back on after.
    collecting = gc.isenabled()
    gc.disable()
    try:
        for name, mod, stop in PASSES:
            mod.run(ctx)
            if name == "load-imports" and not ctx.programs:
                return Result(None, diags)
            if (stop and diags.has_errors) or diags.limit_reached:
                return Result(None, diags)
            if name == stop_after:
                break
    except RecursionError:
        diags.error("E0005", "expression nested too deeply to parse", Span(path, 1, 1, 1, 2),
                    help="give inner parts names (`let NAME = ...` in a module, or signals) and use the names")
        return Result(None, diags)
    finally:
        sys.setrecursionlimit(old)
        if collecting:
            gc.enable()
    if diags.has_errors:
        return Result(None, diags)
    apply_overrides(ctx.circuit, ctx.options.params, diags)
    return Result(None if diags.has_errors else ctx.circuit, diags)
