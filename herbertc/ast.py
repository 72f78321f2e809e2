"""The .hb abstract syntax tree.  Every node carries the Span it was parsed from.

Passes annotate expressions in place (`ty`, `ref`) rather than building a second tree:
the IR (ir.py) points at these annotated expressions.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Union

from .source import Span


# ---------------------------------------------------------------- expressions
@dataclass(eq=False)
class Expr:
    span: Span
    ty: Any = field(default=None, init=False, repr=False)  # types.Type, set by check_types
    folded: int | None = field(default=None, init=False, repr=False)  # its constant value, set by check_types


@dataclass(eq=False)
class IntLit(Expr):
    value: int


@dataclass(eq=False)
class QuantityLit(Expr):
    value: Fraction
    unit: str


@dataclass(eq=False)
class FractionLit(Expr):
    """A graded constant (`0.25`, §6.4): meaningful only where a graded value is expected."""
    value: Fraction
    text: str


@dataclass(eq=False)
class BoolLit(Expr):
    value: bool


@dataclass(eq=False)
class NameRef(Expr):
    name: str
    ref: Any = field(default=None, init=False, repr=False)  # ir entity or label, set by resolve


@dataclass(eq=False)
class Unary(Expr):
    op: str  # "-", "~", "not"
    operand: Expr


@dataclass(eq=False)
class Binary(Expr):
    op: str  # or and == != < <= > >= | ^ & << >> + - * / %
    left: Expr
    right: Expr


@dataclass(eq=False)
class IfExpr(Expr):
    cond: Expr
    then: Expr
    else_: Expr


@dataclass(eq=False)
class Call(Expr):
    func: str
    args: list[Expr]
    state: str | None = field(default=None, init=False)  # register name for held/rise/fall/prev
    sensor: str | None = field(default=None, init=False)  # updated(s): the sensor s, set by check_types
    ticks: Any = field(default=None, init=False, repr=False)  # ir.Dur of held(x, T), set by check_types


@dataclass(eq=False)
class TableLit(Expr):
    """`const NEAR = [3, 5, 8]`: a constant table (docs/language.md)."""
    items: list[Expr]


@dataclass(eq=False)
class Index(Expr):
    base: Expr
    index: Expr
    ref: Any = field(default=None, init=False, repr=False)  # an element of an array of signals/monostables, set by resolve


@dataclass(eq=False)
class FieldAccess(Expr):
    base: Expr
    name: str


@dataclass(eq=False)
class NodeTap(Expr):
    """`rotate@flip`: the packet leaving the arbitration node where `flip` enters the chain
    driving `rotate` (or `turn.left@l2`: one wire's chain); docs/language.md, "Reading
    wires (taps)".  `point` is a module, an array element (`hug[3]`) or a level."""
    actuator: str  # "" when the left of `@` is not an actuator (or ACTUATOR.wire): resolve reports it
    wire: str | None
    point: str
    target_span: Span
    point_span: Span
    node: Any = field(default=None, init=False, repr=False)  # the ir.Node, set by bind_taps
    reader: Any = field(default=None, init=False, repr=False)  # the reading entity's key, set by resolve
    register: bool = field(default=False, init=False, repr=False)  # read through a register (prev, a monostable)


# `[i in LO..HI]`: index variable, bounds (a number, or an expression over constants until
# expand_arrays folds it), span; a 2-D array has a list of two
ArrayDim = tuple[str, "int | Expr", "int | Expr", Span]
ArrayDims = Union[ArrayDim, list[ArrayDim]]


# ---------------------------------------------------------------- types
@dataclass(eq=False)
class TypeExpr:
    span: Span


@dataclass(eq=False)
class TName(TypeExpr):
    name: str


@dataclass(eq=False)
class TBits(TypeExpr):
    width: int


@dataclass(eq=False)
class TEnum(TypeExpr):
    labels: list[tuple[str, Span]]


@dataclass(eq=False)
class TTwoWire(TypeExpr):
    wires: list[tuple[str, Span]]


@dataclass(eq=False)
class TGraded(TypeExpr):
    frac: int | None  # graded[N]; None: the default resolution
    wires: list[tuple[str, Span]] | None  # graded {left, right}: a dual bundle


@dataclass(eq=False)
class TVector(TypeExpr):
    heads: int  # vector[N]: N headings


@dataclass(eq=False)
class TTheta(TypeExpr):
    heads: int  # theta[N]: N headings


@dataclass(eq=False)
class TRecord(TypeExpr):
    fields: list[tuple[str, TypeExpr, Span]]


# ---------------------------------------------------------------- declarations
@dataclass(eq=False)
class Decl:
    span: Span  # the whole declaration
    name: str
    name_span: Span


@dataclass(eq=False)
class CircuitDecl(Decl):
    pass


@dataclass(eq=False)
class ClockDecl:
    span: Span
    rate: QuantityLit


@dataclass(eq=False)
class ImportDecl:
    span: Span
    path: str


@dataclass(eq=False)
class ConstDecl(Decl):
    type_expr: TypeExpr | None
    value: Expr


@dataclass(eq=False)
class ParamDecl(Decl):
    type_expr: TypeExpr | None
    value: Expr
    module: str | None = None  # owning module (params are named module.param)


@dataclass(eq=False)
class TypeDecl(Decl):
    type_expr: TypeExpr


@dataclass(eq=False)
class SensorDecl(Decl):
    type_expr: TypeExpr
    rate: QuantityLit | None
    unit: QuantityLit | None


@dataclass(eq=False)
class ActuatorDecl(Decl):
    type_expr: TypeExpr
    idle: tuple[str, Span] | None
    expire: Expr | None  # duration


@dataclass(eq=False)
class SignalDecl(Decl):
    type_expr: TypeExpr | None
    value: Expr
    array: ArrayDims | None = None  # signal near[i in 0..15] = ...


@dataclass(eq=False)
class ModeSpec:
    span: Span
    kind: str  # "retrig" | "pulse"
    duration: Expr  # QuantityLit or NameRef to a duration param
    set_when: Expr
    clear_when: Expr | None
    refractory: Expr | None


@dataclass(eq=False)
class MonostableDecl(Decl):
    mode: ModeSpec
    array: ArrayDims | None = None  # monostable recent[i in 0..15] for ...


@dataclass(eq=False)
class Target:
    span: Span
    actuator: str
    wire: str | None


@dataclass(eq=False)
class OutputSpec:
    span: Span
    target: str | None  # actuator name when a module drives several
    value: Expr


@dataclass(eq=False)
class ModuleDecl(Decl):
    level: str | None
    array: ArrayDims | None
    targets: list[Target]
    params: list[ParamDecl] = field(default_factory=list)
    lets: list[SignalDecl] = field(default_factory=list)
    mode: ModeSpec | None = None
    when: Expr | None = None
    outputs: list[OutputSpec] = field(default_factory=list)
    every: tuple[Expr, Expr | None] | None = None
    once: bool = False
    items_span: list[tuple[str, Span]] = field(default_factory=list)  # for duplicate-clause checks
    index: int | None = None  # array element index after expansion


@dataclass(eq=False)
class LevelDecl(Decl):
    modules: list[ModuleDecl]


@dataclass(eq=False)
class BoardTypeDecl(Decl):
    """`board type NAME { ram = 128, serial_in = 3, ... }`: a board type's limits."""
    limits: list[tuple[str, int, Span]]


@dataclass(eq=False)
class BoardDecl(Decl):
    """`board NAME [: TYPE] { levels A, B  modules m }`: what one board runs."""
    type_name: str | None
    type_span: Span | None
    levels: list[tuple[str, Span]]
    modules: list[tuple[str, Span]]


# ---------------------------------------------------------------- arbitration
@dataclass(eq=False)
class ArbExpr:
    span: Span


@dataclass(eq=False)
class ArbRef(ArbExpr):
    name: str
    select: tuple[str, list[int]] | None  # ("range", [lo, hi]) | ("list", [...])
    wire: str | None


@dataclass(eq=False)
class ArbChain(ArbExpr):
    terms: list[ArbExpr]  # terms[0] dominates terms[1] dominates ...


@dataclass(eq=False)
class ArbCall(ArbExpr):
    func: str
    args: list[ArbExpr]
    hold: Expr | None = None
    lock: Expr | None = None
    oversample: tuple[int, Span] | None = None  # augment(..., oversample K) of graded commands (§6.4)


@dataclass(eq=False)
class Arbitration:
    span: Span
    target: Target
    arb: ArbExpr
    hold: Expr | None
    add: bool = False  # `<+`: added to an imported chain (subsumption by addition)
    place: tuple[str, str, Span] | None = None  # ("above" | "below", module or level, span)
    kind: tuple[str, Span] | None = None  # `as suppressor` / `as inhibitor`


@dataclass(eq=False)
class Program:
    """One parsed file."""

    path: str
    items: list[Any]
