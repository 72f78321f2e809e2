"""Expressions, numbers and types as text, in one normal form (minimal parentheses, the
same text however the source was written): what `herbertc diff` compares and shows, and
what diagrams print in their boxes.
"""
from __future__ import annotations

from fractions import Fraction

from . import ast as A
from .types import EnumT, GradedT, RecordT, TwoWireT, Type

_BIN_PREC = {"or": 1, "and": 2, "==": 4, "!=": 4, "<": 4, "<=": 4, ">": 4, ">=": 4, "|": 5, "^": 6, "&": 7,
             "<<": 8, ">>": 8, "+": 9, "-": 9, "*": 10, "/": 10, "%": 10}
_TIME = {"ms": Fraction(1, 1000), "s": Fraction(1), "min": Fraction(60)}


def num_text(v: Fraction | int) -> str:
    v = Fraction(v)
    return str(v.numerator) if v.denominator == 1 else repr(float(v))


def _quantity(e: A.QuantityLit, canon: bool) -> str:
    if canon and e.unit in _TIME:
        return f"{num_text(e.value * _TIME[e.unit])} s"
    return f"{num_text(e.value)} {e.unit}"


def expr_text(e: A.Expr | None, canon: bool = False) -> str:
    """An expression with minimal parentheses (the same text however it was written)."""
    return "" if e is None else _ex(e, canon)[0]


def _wrap(sub: tuple[str, int], need: int) -> str:
    return sub[0] if sub[1] >= need else f"({sub[0]})"


def _ex(e: A.Expr, canon: bool) -> tuple[str, int]:
    if isinstance(e, A.IntLit):
        return str(e.value), 13
    if isinstance(e, A.QuantityLit):
        return _quantity(e, canon), 13
    if isinstance(e, A.BoolLit):
        return ("true" if e.value else "false"), 13
    if isinstance(e, A.FractionLit):
        return e.text, 13
    if isinstance(e, A.NameRef):
        return e.name, 13
    if isinstance(e, A.Call):
        return f"{e.func}({', '.join(_ex(a, canon)[0] for a in e.args)})", 13
    if isinstance(e, A.Index):
        return f"{_wrap(_ex(e.base, canon), 12)}[{_ex(e.index, canon)[0]}]", 12
    if isinstance(e, A.FieldAccess):
        return f"{_wrap(_ex(e.base, canon), 12)}.{e.name}", 12
    if isinstance(e, A.NodeTap):
        return f"{e.actuator}{'.' + e.wire if e.wire else ''}@{e.point}", 12
    if isinstance(e, A.Unary):
        if e.op == "not":
            return f"not {_wrap(_ex(e.operand, canon), 3)}", 3
        return f"{e.op}{_wrap(_ex(e.operand, canon), 11)}", 11
    if isinstance(e, A.Binary):
        p = _BIN_PREC[e.op]
        right_need = p + 1
        left_need = p + 1 if p == 4 else p  # comparisons do not chain
        return f"{_wrap(_ex(e.left, canon), left_need)} {e.op} {_wrap(_ex(e.right, canon), right_need)}", p
    if isinstance(e, A.IfExpr):
        return f"if {_ex(e.cond, canon)[0]} then {_ex(e.then, canon)[0]} else {_ex(e.else_, canon)[0]}", 0
    return f"<{type(e).__name__}>", 13


def type_text(t: Type) -> str:
    """A type's structure (a named type's definition, not just its name)."""
    if isinstance(t, EnumT):
        return f"enum {{ {', '.join(t.labels)} }}"
    if isinstance(t, TwoWireT):
        return f"twowire {{ {', '.join(t.wires)} }}"
    if isinstance(t, GradedT) and t.wires:
        return f"graded[{t.frac}] {{ {', '.join(t.wires)} }}"
    if isinstance(t, RecordT):
        return f"record {{ {', '.join(f'{n} : {type_text(ft)}' for n, ft in t.fields)} }}"
    return str(t)
