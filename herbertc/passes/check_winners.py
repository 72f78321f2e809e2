"""Pass 9b (after prune-unused): every actuator's winner table stays small enough to compile.

A node that mixes its ports (`augment`, and §6.4's graded valves and clusters: the
"all" winner rule in nodes.py) labels each packet with the set of modules it comes
from, so its table is the product of its ports' tables: a chain of n mixing nodes has
up to 2**n labels, each a string in the generated code (winners.py).  Rather than let
the backends build millions of them (gigabytes, minutes), `check` reports the actuator
here, with the size, before any backend runs.  Sizes are computed without building
the tables (the same rules as winners.Tables).
"""
from __future__ import annotations

from .. import ir
from ..nodes import KINDS
from ..winners import passing
from .context import PassContext

# Winner labels per actuator, at most (each is a C string and a Python tuple entry).
MAX_WINNER_LABELS = 4096


def table_size(src: ir.Source, memo: dict[str, int]) -> int:
    got = memo.get(src.key)
    if got is not None:
        return got
    if isinstance(src, ir.Output):
        n = 2
    elif KINDS[src.kind].winner == "first":
        n = 1 + sum(table_size(p.source, memo) - 1 for _, p in passing(src))
    else:
        n = 1
        for p in src.ports:
            n *= table_size(p.source, memo)
            n = min(n, MAX_WINNER_LABELS ** 2)  # enough to know it is too many; no huge ints
    memo[src.key] = n
    return n


def run(ctx: PassContext) -> None:
    c = ctx.circuit
    memo: dict[str, int] = {}
    for a in sorted(c.actuators.values(), key=lambda a: a.name):
        sources = [a.driver] if a.driver is not None else [a.wire_drivers[w] for w in sorted(a.wire_drivers)]
        n = 1
        for s in sources:
            n *= table_size(s, memo)
        if n > MAX_WINNER_LABELS and a.decl is not None:  # an actuator has its declaration once declared
            shown = f"{n:,}" if n < MAX_WINNER_LABELS ** 2 else f"more than {MAX_WINNER_LABELS ** 2:,}"
            ctx.diags.error(
                "E0411", f"actuator '{a.name}': its arbitration mixes so many modules that the winner wire would "
                f"need {shown} labels (at most {MAX_WINNER_LABELS:,})", a.decl.name_span,
                help="each mixing node (augment, a graded valve or cluster, vsum, theta) multiplies the labels by its ports': "
                     "split the chain, or let switched suppressors pick between groups")
