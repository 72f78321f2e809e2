"""The LIR: the straight-line integer program lower.py builds and both backends print.

Small frozen records, one per expression shape, so a backend dispatches on the class
(`match`) and never parses a tuple or a name back:

  Const(value)                  an integer constant
  Var(name, space)              a local of the step function, or a member of the
                                state, the params or the inputs (`space`)
  Wrap(signed, width, expr)     reduce to a `width`-bit two's-complement (signed) or
                                unsigned value: the single definition of overflow
  Bin(op, a, b)                 + - * & | ^ only directly under Wrap (modular); the
                                comparisons == != < <= > >= and `and`/`or` are exact 0/1
  Un(op, a)                     `not` (0/1), or - ~ under Wrap
  Sel(cond, then, else_)        cond ? then : else_
  Call(helper, args)            a helper both backends define (div, mod, umod, sar, shl,
                                min, max, abs, bit, popcount, first, grow, erode,
                                vrotl, vrotr, vshl, vshr)

Statements: Let(name, expr, comment) binds a local; Comment(text) is printed as one.
"""
from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, TypeAlias

if TYPE_CHECKING:  # annotations only: nodes.py imports this module, and wires.py imports nodes.py
    from .types import Type
    from .winners import Labels
    from .wires import Column


@dataclass(frozen=True)
class Const:
    value: int


@dataclass(frozen=True)
class Var:
    name: str
    space: str = "local"  # "local" | "state" | "param" | "input"


@dataclass(frozen=True)
class Wrap:
    signed: bool
    width: int
    expr: Expr


@dataclass(frozen=True)
class Bin:
    op: str
    a: Expr
    b: Expr


@dataclass(frozen=True)
class Un:
    op: str
    a: Expr


@dataclass(frozen=True)
class Sel:
    cond: Expr
    then: Expr
    else_: Expr


@dataclass(frozen=True)
class Call:
    helper: str
    args: tuple[Expr, ...]


Expr: TypeAlias = "Const | Var | Wrap | Bin | Un | Sel | Call"

C0, C1 = Const(0), Const(1)


def call(helper: str, *args: Expr) -> Call:
    return Call(helper, args)


def children(x: Expr) -> tuple[Expr, ...]:
    match x:
        case Wrap(expr=e):
            return (e,)
        case Bin(a=a, b=b):
            return (a, b)
        case Un(a=a):
            return (a,)
        case Sel(cond=c, then=a, else_=b):
            return (c, a, b)
        case Call(args=args):
            return args
    return ()


def variables(x: Expr) -> Iterator[Var]:
    """Every variable `x` reads (iteratively: expressions may nest deeply)."""
    stack = [x]
    while stack:
        e = stack.pop()
        if isinstance(e, Var):
            yield e
        else:
            stack.extend(children(e))


@dataclass(frozen=True)
class Let:
    name: str  # a local
    expr: Expr
    comment: str = ""


@dataclass(frozen=True)
class Comment:
    text: str


@dataclass
class StateVar:
    name: str
    reset: int
    comment: str
    wide: bool = False  # needs 64 bits (tick counter)


@dataclass
class Program:
    name: str
    clock_hz: float
    inputs: list[tuple[str, str, Type]] = field(default_factory=list)  # (field, var, type)
    state: list[StateVar] = field(default_factory=list)
    params: list[tuple[str, str, int, str]] = field(default_factory=list)  # (hb name, var, default, comment)
    enables: list[tuple[str, str, str | None]] = field(default_factory=list)  # (module, var, level)
    body: list[Let | Comment] = field(default_factory=list)
    commit: list[tuple[str, str]] = field(default_factory=list)  # state var <- local
    outputs: list[tuple[str, str, Type]] = field(default_factory=list)  # (actuator, local, type)
    winners: list[tuple[str, str, Labels]] = field(default_factory=list)  # (actuator, local, label table)
    columns: list[Column] = field(default_factory=list)
    probes: list[tuple[str | None, str]] = field(default_factory=list)  # (present local or None, value local)
