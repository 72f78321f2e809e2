"""What every pass receives: the diagnostics sink, the parsed files and the circuit being built."""
from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

from .. import ast as A
from ..diagnostics import DEFAULT_MAX_ERRORS, Diagnostics
from ..ir import Circuit


@dataclass
class Options:
    params: dict[str, str] = field(default_factory=dict)  # -P overrides, as written
    max_errors: int = DEFAULT_MAX_ERRORS  # errors shown; the pipeline stops once it has this many (0: no limit)


@dataclass
class PassContext:
    diags: Diagnostics
    root: str
    options: Options
    programs: list[A.Program] = field(default_factory=list)  # root last, imports first
    circuit: Circuit = field(default_factory=lambda: Circuit("circuit", Fraction(100)))
    # declarations after array expansion, in source order
    decls: list = field(default_factory=list)
    arbitrations: list[A.Arbitration] = field(default_factory=list)
    type_decls: dict[str, A.TypeDecl] = field(default_factory=dict)
    bound_decls: set[int] = field(default_factory=set)  # ids of the ConstDecls an array bound reads (not unused)
