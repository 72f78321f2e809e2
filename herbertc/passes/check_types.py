"""Pass 5: types and widths of every expression (docs/semantics.md, "Arithmetic").

Bidirectional: an integer constant takes the type its context expects (and must fit);
a bare name that is not a declaration is read as a label of the expected enumeration
or two-wire type; a length/angle constant (`3 in`) is converted to the counts of the
sensor it is compared with.  Constant sub-expressions are folded (`e.folded`).
"""
from __future__ import annotations

from fractions import Fraction
from typing import TypeGuard

from .. import ast as A
from .. import ir
from ..suggest import did_you_mean
from ..evaluator import eval_pure
from .. import graded as G
from .. import theta as TH
from ..types import (BIT, BitT, BitsT, EnumT, GradedT, IntT, MAX_WIDTH, RecordT, ThetaT, TwoWireT, Type, VectorT,
                     int_type_for, parse_int_type, promote, wrap)
from ..units import dimension, round_half_up, si
from .context import PassContext
from .durations import quantity_text as _q, to_dur


class _Err(Type):
    def __str__(self) -> str:
        return "<error>"


ERR = _Err()
GRADED_CALLS = {"frac": 2, "strength": 1}  # plus a dual bundle's names as constructors: left(s)
BUILTINS = {"held": 2, "rise": 1, "fall": 1, "prev": 1, "updated": 1, "count": 1, "any": 1, "all": 1, "rotl": 2, "rotr": 2,
            "shl": 2, "shr": 2, "grow": 1, "erode": 1, "first": 1, "min": 2, "max": 2, "abs": 1}
STATEFUL = {"held", "rise", "fall", "prev"}


class Checker:
    def __init__(self, ctx: PassContext):
        self.ctx = ctx
        self.c = ctx.circuit
        self.d = ctx.diags
        self.module: str | None = None
        self.owner: str = ""
        self.state_count = 0

    def err(self, code, msg, span, help=None):
        self.d.error(code, msg, span, help)
        return ERR

    # ------------------------------------------------------------- entry point
    def check(self, e: A.Expr, expected: Type | None = None) -> Type:
        t = self._check(e, expected)
        e.ty = t
        return t

    def adapt(self, e: A.Expr, t: Type) -> Type:
        """Give an untyped constant expression the type `t` (if it fits)."""
        if isinstance(e.ty, IntT) and e.ty.literal:
            v = e.folded
            return self.check(e, t) if v is None else self._fit(e, v, t)
        return e.ty

    def _fit(self, e: A.Expr, v: int, t: Type) -> Type:
        if isinstance(t, IntT) and not t.literal:
            if not t.fits(v):
                return self.err("E0203", f"constant {v} does not fit {t} ({t.lo}..{t.hi})", e.span,
                                help=f"widen the other operand, e.g. {'s' if t.signed or v < 0 else 'u'}{min(MAX_WIDTH, t.width * 2)}(...)")
            e.ty = IntT(t.signed, t.width, t.unit)
            e.folded = v
            return e.ty
        if isinstance(t, BitT):
            if v not in (0, 1):
                return self.err("E0203", f"constant {v} is not a bit (0 or 1)", e.span)
            e.ty, e.folded = BIT, v
            return BIT
        if isinstance(t, BitsT):
            if not 0 <= v < (1 << t.width):
                return self.err("E0203", f"constant {v} does not fit {t}", e.span)
            e.ty, e.folded = t, v
            return t
        if isinstance(t, GradedT) and not t.wires:  # 0 and 1 are strengths: none and full
            if v not in (0, 1):
                return self.err("E0203", f"constant {v} is out of range for {t} (0..1)", e.span,
                                help="a strength is a fraction from 0 to 1, e.g. 0.25; frac(a, b) makes one from counts")
            e.ty, e.folded = t, v * t.one
            return t
        return e.ty

    def _check(self, e: A.Expr, exp: Type | None) -> Type:
        if isinstance(e, A.FractionLit):
            return self._fraction(e, exp)
        if isinstance(e, A.IntLit):
            e.folded = e.value
            if exp is not None and not (isinstance(exp, IntT) and exp.literal):
                if isinstance(exp, (IntT, BitT, BitsT)) or isinstance(exp, GradedT) and not exp.wires:
                    e.ty = int_type_for(e.value)
                    return self._fit(e, e.value, exp)
            return int_type_for(e.value)
        if isinstance(e, A.BoolLit):
            e.folded = int(e.value)
            return BIT
        if isinstance(e, A.QuantityLit):
            return self._quantity(e, exp)
        if isinstance(e, A.NameRef):
            return self._name(e, exp)
        if isinstance(e, A.Unary):
            return self._unary(e, exp)
        if isinstance(e, A.Binary):
            return self._binary(e, exp)
        if isinstance(e, A.IfExpr):
            if self.check(e.cond, BIT) not in (BIT, ERR):
                self.err("E0201", f"condition of `if` must be a bit, not {e.cond.ty}", e.cond.span)
            a = self.check(e.then, exp)
            b = self.check(e.else_, exp if exp is not None else (None if _lit(a) else a))
            if _lit(a) and not _lit(b):
                a = self.adapt(e.then, b)
            elif _lit(b) and not _lit(a):
                b = self.adapt(e.else_, a)
            if ERR in (a, b):
                return ERR
            if _lit(a) and _lit(b):
                return promote(a, b)  # folded per branch; the if itself is not folded
            return self._unify(a, b, e.span, "the two branches of `if`")
        if isinstance(e, A.Call):
            return self._call(e, exp)
        if isinstance(e, A.NodeTap):
            return self._node_tap(e)
        if isinstance(e, A.Index) and isinstance(getattr(e, "ref", None), (ir.Signal, ir.Monostable)):
            e.base.ty = e.index.ty = None  # an element of an array of signals or monostables
            if isinstance(e.ref, ir.Monostable):
                return self.mono_type(e.ref)
            if e.ref.type is None:
                self.signal(e.ref)
            return e.ref.type or ERR
        if isinstance(e, A.Index) and isinstance(e.base, A.NameRef) and e.base.ref is None \
                and scope_lookup_any(self.c, e.base.name, e.span.file):
            return self.err("E0204", f"'{e.base.name}' is an array; its elements are named by a constant index "
                            f"({e.base.name}[3], or {e.base.name}[i] inside an array)", e.index.span)
        if isinstance(e, A.Index) and isinstance(e.base, A.NameRef) and isinstance(e.base.ref, ir.Const) \
                and e.base.ref.decl is not None and isinstance(e.base.ref.decl.value, A.TableLit):
            return self._table(e, exp)
        if isinstance(e, A.TableLit):
            return self.err("E0201", "a table ([...]) is only the value of a constant", e.span,
                            help="write `const NAME = [a, b, c]` and index it: NAME[i]")
        if isinstance(e, A.Index):
            bt = self.check(e.base)
            it = self.check(e.index)
            if ERR in (bt, it):
                return ERR
            if not isinstance(bt, (BitsT, IntT)) or (isinstance(bt, IntT) and bt.literal):
                return self.err("E0201", f"only bit vectors and integers can be indexed, not {bt}", e.base.span)
            if not isinstance(it, IntT):
                return self.err("E0201", f"an index is an integer, not {it}", e.index.span)
            v = e.index.folded
            if v is not None and not 0 <= v < bt.width:
                return self.err("E0201", f"index {v} is out of range for {bt} (0..{bt.width - 1})", e.index.span)
            return BIT
        if isinstance(e, A.FieldAccess):
            return self._field(e, exp)
        return self.err("E0201", "unsupported expression", e.span)

    # ------------------------------------------------------------- pieces
    def _table(self, e: A.Index, exp: Type | None) -> Type:
        assert isinstance(e.base, A.NameRef)  # check() sends only NAME[i] of a table constant here
        k = e.base.ref
        if k.type is None:
            self._const(k)
        if k.type is None or k.type is ERR:
            return ERR
        it = self.check(e.index)
        if it is ERR:
            return ERR
        i = getattr(e.index, "folded", None)
        if i is None:
            return self.err("E0204", f"table {k.name} is indexed by a constant: an array index or a number", e.index.span,
                            help="in `module m[i in 0..N]`, NEAR[i] is a constant for each element")
        if not 0 <= i < len(k.value):
            return self.err("E0201", f"index {i} is out of range for table {k.name} (0..{len(k.value) - 1})", e.index.span)
        e.folded = k.value[i]
        e.base.ty = None
        if isinstance(k.type, IntT) and k.type.literal and exp is not None:
            e.ty = k.type
            return self._fit(e, e.folded, exp)
        return k.type

    def _unify(self, a: Type, b: Type, span, what: str) -> Type:
        if a == b:
            return a
        if isinstance(a, IntT) and isinstance(b, IntT):
            if a.unit and b.unit and a.unit != b.unit:
                return self.err("E0301", f"{what} have different units ({a.unit} vs {b.unit})", span)
            return promote(a, b)
        return self.err("E0201", f"type mismatch: {what} are {a} and {b}", span)

    def _quantity(self, e: A.QuantityLit, exp: Type | None) -> Type:
        if exp is ERR:  # what it meets is already an error
            return ERR
        dim = dimension(e.unit)
        if dim in ("time", "frequency"):
            return self.err("E0301", f"{_q(e)} is a {'duration' if dim == 'time' else 'rate'}, not a value", e.span,
                            help="durations belong in `for`, `hold`, `expire`, `packets every` and held(x, T)")
        if isinstance(exp, IntT) and exp.unit is not None:
            if exp.unit.dimension != dim:
                return self.err("E0301", f"{_q(e)} is a {dim} but the value it meets is a {exp.unit.dimension}", e.span)
            exact = si(e.value, e.unit) / exp.unit.scale
            counts = round_half_up(exact)
            if exact != counts and abs(exact - counts) > Fraction(1, 1000):
                self.d.warning("W0005", f"{_q(e)} is {float(exact):.4g} counts of {exp.unit}; rounded to {counts}", e.span,
                               help="counts are integers; pick a constant on the sensor's grid")
            e.folded = counts
            e.ty = IntT(exp.signed, exp.width, exp.unit)
            return self._fit(e, counts, exp)
        return self.err("E0301", f"{_q(e)} has no unit context: nothing it meets declares a unit", e.span,
                        help="compare it with a sensor declared with a unit, e.g. sensor hand_x : s8 unit 0.25 in")

    def _name(self, e: A.NameRef, exp: Type | None) -> Type:
        r = e.ref
        if isinstance(r, tuple) and r[0] in ("module", "actuator", "level"):
            if isinstance(exp, EnumT) and e.name in exp.labels or isinstance(exp, TwoWireT) and exp.code(e.name) is not None:
                r = e.ref = None  # a label that shares its name with a module or actuator
            elif r[0] == "module":
                return self.err("E0103", f"'{e.name}' is a module; modules cannot read each other's outputs", e.span,
                                help="modules communicate only through arbitration and the world; "
                                     "read the sensor the other module reacts to instead")
            elif r[0] == "actuator":
                a = r[1]
                if a.type is None:
                    return ERR
                e.ref = a  # the command on the actuator's wire this tick
                return a.type
            else:
                return self.err("E0104", f"'{e.name}' is a level of competence, not a value", e.span)
        if r is None:
            if isinstance(exp, EnumT) and e.name in exp.labels:
                e.ref = ("label", exp.labels.index(e.name))
                e.folded = exp.labels.index(e.name)
                return exp
            if isinstance(exp, TwoWireT) and exp.code(e.name) is not None:
                e.ref = ("label", exp.code(e.name))
                e.folded = exp.code(e.name)
                return exp
            for tname, other in self.c.types.items():
                if other != exp and (isinstance(other, EnumT) and e.name in other.labels
                                     or isinstance(other, TwoWireT) and other.code(e.name) is not None):
                    return self.err("E0201", f"'{e.name}' is a {tname} command, but this value is "
                                    f"{exp if exp is not None else 'not a command'}", e.span,
                                    help=_command_help(exp) if exp is not None else None)
            cands = self._names_in_scope() + (list(exp.labels) if isinstance(exp, EnumT) else [])
            if isinstance(exp, TwoWireT):
                cands += list(exp.wires) + ["stay", "none"]
            hint = did_you_mean(e.name, cands)
            if hint is None and isinstance(exp, (EnumT, TwoWireT)):
                labels = exp.labels if isinstance(exp, EnumT) else exp.wires + ("stay", "none")
                hint = f"{exp} commands are: {', '.join(labels)}"
            if hint is None and e.name == "mode":
                hint = "`mode` exists only inside a module that declares `mode ...`"
            return self.err("E0101", f"unknown name '{e.name}'", e.span, help=hint or "declare it as a sensor, signal or constant")
        if isinstance(r, tuple):
            if r[0] == "type":
                return self.err("E0104", f"'{e.name}' is a type; write {e.name}.LABEL for one of its values", e.span)
            return ERR
        if isinstance(r, ir.Const):
            if r.type is None:
                self._const(r)
            if r.type is None or r.type is ERR:
                return ERR
            e.folded = r.value
            if isinstance(r.type, IntT) and r.type.literal and exp is not None:
                e.ty = r.type
                return self._fit(e, r.value, exp)
            return r.type
        if isinstance(r, ir.Param):
            if r.kind == "duration":
                return self.err("E0201", f"'{e.name}' is a duration parameter, not a value", e.span,
                                help="use it where a duration goes, e.g. `for hold`")
            return r.type
        if isinstance(r, ir.Monostable):
            return self.mono_type(r)
        if isinstance(r, ir.Sensor):
            if isinstance(r.type, RecordT):
                return r.type  # only its fields are usable; checked where used
            return r.type or ERR
        if isinstance(r, ir.Signal):
            if r.type is None:
                self.signal(r)
            return r.type or ERR
        if isinstance(r, ir.Actuator):  # checked before (`-x` checks its operand twice): resolved above
            return r.type or ERR
        return ERR

    def _names_in_scope(self) -> list[str]:
        c = self.c
        names = list(c.sensors) + [s for s in c.signals if "." not in s] + list(c.consts) + list(c.params)
        names += [m for m in c.monostables if "." not in m]
        if self.module and self.module in c.modules:
            mod = c.modules[self.module]
            names += [s.name.split(".", 1)[1] for s in mod.lets] + [p.name.split(".")[-1] for p in mod.params]
            if mod.mode:
                names.append("mode")
        return names

    def _unary(self, e: A.Unary, exp: Type | None) -> Type:
        if e.op == "not":
            t = self.check(e.operand, BIT)
            if t not in (BIT, ERR):
                return self.err("E0201", f"`not` needs a bit, not {t}", e.operand.span)
            self._fold(e)
            return BIT
        if e.op == "-":  # fold a negative constant before fitting it (-128 fits s8; 128 does not)
            t = self.check(e.operand)
            if t is ERR:
                return ERR
            if isinstance(t, IntT) and t.literal:
                e.folded = -_folded(e.operand)
                e.ty = int_type_for(e.folded)
                if isinstance(exp, (IntT, BitT, BitsT)) and not (isinstance(exp, IntT) and exp.literal):
                    return self._fit(e, e.folded, exp)
                return e.ty
            if exp is not None and isinstance(exp, IntT) and not exp.literal:
                t = self.check(e.operand, exp)
        else:
            t = self.check(e.operand, exp if isinstance(exp, (IntT, BitsT)) else None)
        if t is ERR:
            return ERR
        if e.op == "-":
            if not isinstance(t, IntT):
                return self.err("E0201", f"`-` needs an integer, not {t}", e.operand.span)
            if t.literal:
                e.folded = -_folded(e.operand)
                return int_type_for(_folded(e))
            return t
        if not isinstance(t, (IntT, BitsT)):  # "~"
            return self.err("E0201", f"`~` needs an integer or bit vector, not {t}" +
                            ("; use `not` for a bit" if t == BIT else ""), e.operand.span)
        if isinstance(t, IntT) and t.literal:
            return self.err("E0204", "`~` of an untyped constant has no width", e.span, help="write it with a type, e.g. ~u8(5)")
        return t

    def _fraction(self, e: A.FractionLit, exp: Type | None) -> Type:
        if exp is ERR:
            return ERR
        if not isinstance(exp, GradedT) or exp.wires:
            return self.err("E0201", f"{e.text} is a graded strength, but this value is "
                            f"{exp if exp is not None else 'not graded'}", e.span,
                            help=_dual_help(exp, e.text) if isinstance(exp, GradedT) and exp.wires else
                            "fractions exist only as graded values (docs/graded.md)")
        if not 0 <= e.value <= 1:
            return self.err("E0203", f"constant {e.text} is out of range for {exp} (0..1)", e.span,
                            help="a strength is a fraction from 0 (none) to 1 (full); sums saturate at 1")
        e.folded = G.counts(e.value, exp.frac)
        return exp

    def _graded_binary(self, e: A.Binary, exp: Type | None) -> Type:
        """A binary operator on strengths: + (saturating), - (saturating at 0), * (product), comparisons."""
        want = exp if isinstance(exp, GradedT) and not exp.wires and e.op in ("+", "-", "*") else None
        if want is None and isinstance(e.left, A.FractionLit):  # `0.5 < s`: s gives the resolution
            b = self.check(e.right)
            a = self.check(e.left, b if isinstance(b, GradedT) else None)
        else:
            a = self.check(e.left, want)
            b = self.check(e.right, want or (a if isinstance(a, GradedT) else None))
            if _lit(a) and isinstance(b, GradedT):
                a = self.adapt(e.left, b)
        return self._graded_tail(e, a, b)

    def _graded_tail(self, e: A.Binary, a: Type, b: Type) -> Type:
        if ERR in (a, b):
            return ERR
        if _lit(b) and isinstance(a, GradedT):
            b = self.adapt(e.right, a)
            if b is ERR:
                return ERR
        if a != b or not isinstance(a, GradedT) or a.wires:
            return self.err("E0201", f"`{e.op}` combines two strengths of one resolution, not {a} and {b}", e.span,
                            help="a dual bundle's strengths are x.WIRE and strength(x); frac(a, b) makes a strength")
        if e.op not in ("+", "-", "*", "==", "!=", "<", "<=", ">", ">="):
            return self.err("E0201", f"`{e.op}` is not defined on graded values", e.span,
                            help="strengths have +, - (both saturating), * (the product), comparisons, min and max")
        if e.left.folded is not None and e.right.folded is not None:
            e.folded = int(G.binop(e.op, e.left.folded, e.right.folded, a.frac))
        return a if e.op in ("+", "-", "*") else BIT

    def _binary(self, e: A.Binary, exp: Type | None) -> Type:
        op = e.op
        if (isinstance(exp, GradedT) and op in ("+", "-", "*")) or isinstance(e.left, A.FractionLit):
            return self._graded_binary(e, exp)
        if op in ("and", "or"):
            for side in (e.left, e.right):
                t = self.check(side, BIT)
                if t not in (BIT, ERR):
                    self.err("E0201", f"`{op}` needs bits, not {t}", side.span,
                             help="compare an integer to get a bit, e.g. force > 200")
            self._fold(e)
            return BIT
        child_exp = exp if op in ("+", "-", "*", "/", "%", "&", "|", "^") and isinstance(exp, (IntT, BitsT)) else None
        if op in ("<<", ">>"):
            a = self.check(e.left, child_exp)
            b = self.check(e.right)
            if ERR in (a, b):
                return ERR
            if not isinstance(a, (IntT, BitsT)) or not isinstance(b, IntT):
                return self.err("E0201", f"`{op}` shifts an integer or bit vector by an integer, not {a} by {b}", e.span)
            if _lit(a) and _lit(b):
                self._fold(e)
                return int_type_for(_folded(e))
            if _lit(a):
                return self.err("E0204", f"`{op}` of an untyped constant has no width", e.left.span, help="give it a type: u8(1) << n")
            return a
        if isinstance(e.left, A.QuantityLit) and not (isinstance(child_exp, IntT) and child_exp.unit):
            # `3 in < x`: the quantity takes its unit from the other side, so that side goes first
            b = self.check(e.right, None)
            a = self.check(e.left, ERR if b is ERR else (b if isinstance(b, IntT) and not b.literal else child_exp))
        else:
            a = self.check(e.left, child_exp)
            # after an error on the left, a quantity on the right has no context to judge (no follow-on E0301)
            right_exp = ERR if a is ERR and isinstance(e.right, A.QuantityLit) else None if _lit(a) else a
            b = self.check(e.right, right_exp if not isinstance(right_exp, RecordT) else None)
        if _lit(a) and not _lit(b) and b is not ERR:
            a = self.adapt(e.left, b)
        if isinstance(a, GradedT) or isinstance(b, GradedT):
            return self._graded_tail(e, a, b)
        if ERR in (a, b):
            return ERR
        if isinstance(a, RecordT) or isinstance(b, RecordT):
            return self.err("E0201", "a record is compared field by field: use its fields (can.seen)", e.span)
        if op in ("==", "!="):
            if _lit(a) and _lit(b):
                self._fold(e)
                return BIT
            if isinstance(a, IntT) and isinstance(b, IntT):
                self._unify(a, b, e.span, "the two sides")
                return BIT
            if a != b:
                return self.err("E0201", f"cannot compare {a} with {b}", e.span)
            return BIT
        if op in ("<", "<=", ">", ">="):
            if not isinstance(a, IntT) or not isinstance(b, IntT):
                return self.err("E0201", f"`{op}` compares integers, not {a} and {b}", e.span)
            if _lit(a) and _lit(b):
                self._fold(e)
                return BIT
            self._unify(a, b, e.span, "the two sides")
            return BIT
        if op in ("&", "|", "^"):
            if a == BIT and b == BIT:
                return BIT
            if isinstance(a, BitsT) or isinstance(b, BitsT):
                if a != b:
                    return self.err("E0201", f"`{op}` needs two bit vectors of one width, not {a} and {b}", e.span)
                return a
            if isinstance(a, IntT) and isinstance(b, IntT):
                if _lit(a) and _lit(b):
                    self._fold(e)
                    return int_type_for(_folded(e))
                return promote(a, b)
            return self.err("E0201", f"`{op}` is for bit vectors, integers or bits, not {a} and {b}", e.span)
        # + - * / %
        if not isinstance(a, IntT) or not isinstance(b, IntT):
            return self.err("E0201", f"`{op}` needs integers, not {a} and {b}", e.span,
                            help="use count(v) to turn a bit vector into a number" if isinstance(a, BitsT) or isinstance(b, BitsT) else None)
        if _lit(a) and _lit(b):
            self._fold(e)
            return int_type_for(_folded(e))
        r = promote(a, b)
        if op in ("+", "-"):
            if a.unit and b.unit and a.unit != b.unit:
                return self.err("E0301", f"cannot {'add' if op == '+' else 'subtract'} {a.unit} and {b.unit}", e.span)
            return r
        unit = a.unit if _lit(b) else (b.unit if _lit(a) and op == "*" else None)
        return IntT(r.signed, r.width, unit)

    def _fold(self, e: A.Unary | A.Binary) -> None:
        """Constant-fold an expression whose operands are all folded."""
        kids = [e.operand] if isinstance(e, A.Unary) else [e.left, e.right]
        if all(k.folded is not None for k in kids):
            e.folded = eval_pure(e, {k: k.folded for k in kids})

    def _graded_call(self, e: A.Call, exp: Type | None) -> Type:
        f = e.func
        n = GRADED_CALLS.get(f, 2 if isinstance(exp, GradedT) and f == exp.name else 1)
        if len(e.args) != n:
            return self.err("E0105", f"{f}() takes {n} argument{'s' if n > 1 else ''}, not {len(e.args)}", e.span)
        if f == "frac":  # the ratio of two integers as a strength
            res = exp if isinstance(exp, GradedT) and not exp.wires else GradedT()
            ts = [self.check(a) for a in e.args]
            if ERR in ts:
                return ERR
            if not all(isinstance(t, IntT) for t in ts):
                return self.err("E0201", f"frac(a, b) divides two integers, not {ts[0]} and {ts[1]}", e.span)
            for a, t in zip(e.args, ts):
                if _lit(t):
                    a.ty = IntT(t.signed, t.width)
            fa, fb = e.args[0].folded, e.args[1].folded
            if fa is not None and fb is not None:
                e.folded = G.frac(fa, fb, res.frac)
            return res
        if f == "strength":
            t = self.check(e.args[0])
            if t is ERR:
                return ERR
            if not isinstance(t, GradedT):
                return self.err("E0201", f"strength() is a graded command's S = L + R, not defined on {t}", e.args[0].span)
            return t.strength()
        assert isinstance(exp, GradedT) and exp.wires  # a bundle's name: left(s) makes (s, 0); Steer(l, r) both
        for a in e.args:
            t = self.check(a, exp.strength())
            if t is ERR:
                return ERR
            if t != exp.strength():
                return self.err("E0201", f"{f}() takes strengths ({exp.strength()}), not {t}", a.span)
        vals = [a.folded for a in e.args if a.folded is not None]
        if len(vals) == len(e.args):
            e.folded = G.pack(vals[0], vals[1], exp.frac) if f == exp.name else G.make(exp, f, vals[0])
        return exp

    def _pattern_call(self, e: A.Call, exp: Type | None) -> Type:
        """pattern(c0, .., cN-1): a theta[N] pattern cell by cell; argmax(p), cell(p, j): its readouts."""
        f = e.func
        if f == "pattern":
            if not isinstance(exp, ThetaT):
                return self.err("E0201", f"pattern(...) makes a theta-space pattern, but this value is "
                                f"{exp if exp is not None else 'not a pattern'}", e.span,
                                help="pattern() is a module's output to a theta[N] actuator, whose N fixes the headings")
            if len(e.args) != exp.heads:
                return self.err("E0105", f"pattern() of {exp} takes {exp.heads} ratings (one a heading, from "
                                f"straight ahead counterclockwise), not {len(e.args)}", e.span)
            vals = []
            for a in e.args:
                t = self.check(a)
                if t is ERR:
                    return ERR
                if not isinstance(t, IntT):
                    return self.err("E0201", f"a heading's rating is an integer count (0..{exp.cmax}), not {t}", a.span)
                if _lit(t):
                    a.ty = IntT(t.signed, t.width)
                if a.folded is not None and not 0 <= a.folded <= exp.cmax:
                    return self.err("E0203", f"rating {a.folded} is out of range for {exp} (0..{exp.cmax})", a.span,
                                    help=f"a cell of {exp} has {exp.cell_bits} bits; fewer headings have wider cells")
                vals.append(a.folded)
            known = [v for v in vals if v is not None]
            if len(known) == len(vals):
                e.folded = TH.pack_cells(known, exp.heads)
            return exp
        n = 1 if f == "argmax" else 2
        if len(e.args) != n:
            return self.err("E0105", f"{f}() takes {n} argument{'s' if n > 1 else ''}, not {len(e.args)}", e.span)
        t = self.check(e.args[0])
        if t is ERR:
            return ERR
        if not isinstance(t, ThetaT):
            return self.err("E0201", f"{f}() reads a theta-space pattern (theta[N]), not {t}", e.args[0].span)
        if f == "argmax":
            return IntT(False, 16)
        tj = self.check(e.args[1])
        if tj is ERR:
            return ERR
        if not isinstance(tj, IntT):
            return self.err("E0201", f"cell(p, j) takes a heading index j, not {tj}", e.args[1].span)
        if _lit(tj):
            e.args[1].ty = IntT(tj.signed, tj.width)
        return IntT(False, t.cell_bits)

    def _vec_call(self, e: A.Call, exp: Type | None) -> Type:
        """vec(m, k): a vector command, magnitude m (a strength) at heading k of the context's N;
        cosine(m, k): the same vector as a theta[N] pattern (the seed's m cos(theta - alpha))."""
        f = e.func
        if len(e.args) != 2:
            return self.err("E0105", f"{f}() takes 2 arguments (magnitude, heading), not {len(e.args)}", e.span)
        want, what = (VectorT, "vector[N]") if f == "vec" else (ThetaT, "theta[N]")
        if not isinstance(exp, want):
            return self.err("E0201", f"{f}(m, k) makes a {'vector command' if f == 'vec' else 'theta-space pattern'}, "
                            f"but this value is {exp if exp is not None else 'not one'}", e.span,
                            help=f"{f}() is a module's output to a {what} actuator, whose N fixes the headings")
        tm = self.check(e.args[0], GradedT())
        tk = self.check(e.args[1])
        if ERR in (tm, tk):
            return ERR
        if tm != GradedT():
            return self.err("E0201", f"a vector's magnitude is a strength (graded), not {tm}", e.args[0].span)
        if not isinstance(tk, IntT):
            return self.err("E0201", f"a vector's heading is an integer index (0..{exp.heads - 1}), not {tk}",
                            e.args[1].span)
        if _lit(tk):
            e.args[1].ty = IntT(tk.signed, tk.width)
        m, k = e.args[0].folded, e.args[1].folded
        if k is not None and not 0 <= k < exp.heads:
            return self.err("E0203", f"heading {k} is out of range for {exp} (0..{exp.heads - 1})", e.args[1].span,
                            help=f"heading k is 360*k/{exp.heads} degrees counterclockwise from straight ahead")
        if m is not None and k is not None:
            e.folded = TH.vec(m, k, exp.heads) if f == "vec" else TH.cosine(m, k, exp.heads)
        return exp

    def _call(self, e: A.Call, exp: Type | None) -> Type:
        f = e.func
        named = self.c.types.get(f)
        if isinstance(named, GradedT) and named.wires:  # Steer(l, r): the type names its commands
            exp = named
        elif not (isinstance(exp, GradedT) and exp.wires):  # left(s) with no context: the one bundle type with a `left`
            owners = [t for t in self.c.types.values() if isinstance(t, GradedT) and t.wires and f in t.wires]
            if len(owners) == 1:
                exp = owners[0]
        if f in GRADED_CALLS or isinstance(exp, GradedT) and exp.wires and f in (*exp.wires, exp.name):
            return self._graded_call(e, exp)
        if f in ("vec", "cosine"):
            return self._vec_call(e, exp)
        if f in ("pattern", "argmax", "cell"):
            return self._pattern_call(e, exp)
        cast = parse_int_type(f)
        if cast is not None or (f.startswith("bits") and f[4:].isdigit()):
            if len(e.args) != 1:
                return self.err("E0105", f"{f}(x) takes one argument", e.span)
            t = self.check(e.args[0])
            if t is ERR:
                return ERR
            if cast is not None:
                if not 1 <= cast.width <= MAX_WIDTH or (cast.signed and cast.width < 2):
                    return self.err("E0202", f"width of {f} is out of range", e.span)
                target: Type = cast
            else:
                w = int(f[4:])
                if not 1 <= w <= MAX_WIDTH:
                    return self.err("E0202", f"width of {f} is out of range", e.span)
                target = BitsT(w)
            if not isinstance(t, (IntT, BitsT, BitT)):
                return self.err("E0201", f"cannot convert {t} to {target}", e.args[0].span)
            if _lit(t):
                e.folded = wrap(_folded(e.args[0]), target)
            if isinstance(target, IntT) and isinstance(t, IntT):
                target = IntT(target.signed, target.width, t.unit)
            return target
        if f not in BUILTINS:
            return self.err("E0105", f"unknown function '{f}'", e.span,
                            help=did_you_mean(f, BUILTINS) or "see docs/language.md, 'Built-in functions'")
        if len(e.args) != BUILTINS[f]:
            return self.err("E0105", f"{f}() takes {BUILTINS[f]} argument{'s' if BUILTINS[f] > 1 else ''}, not {len(e.args)}", e.span)
        if f in STATEFUL:
            self.state_count += 1
            e.state = f"{self.owner}${f}{self.state_count}"
        if f == "held":
            t = self.check(e.args[0], BIT)
            if t not in (BIT, ERR):
                return self.err("E0201", f"held() needs a bit, not {t}", e.args[0].span)
            e.ticks = self._duration(e.args[1], "held()'s duration")
            e.args[1].ty = None
            return BIT
        if f == "updated":  # a new sample of this sensor arrived this tick
            a = e.args[0]
            if not (isinstance(a, A.NameRef) and isinstance(a.ref, ir.Sensor)):
                return self.err("E0201", "updated() takes a sensor's name", a.span,
                                help="e.g. updated(ir_bottom): 1 on the ticks its samples arrive (its rate)")
            e.sensor = a.ref.name
            a.ty = None  # not a value here
            return BIT
        if f == "prev":  # the value on the previous tick (a register, 0 at reset), of any type
            t = self.check(e.args[0], exp)
            if t is ERR:
                return ERR
            if isinstance(t, RecordT) or isinstance(t, IntT) and t.literal:
                return self.err("E0201", f"prev() needs a typed value, not {t}", e.args[0].span,
                                help="read a field (prev(can.x)) or give the constant a type")
            return t
        if f in ("rise", "fall"):
            t = self.check(e.args[0], BIT)
            if t not in (BIT, ERR):
                return self.err("E0201", f"{f}() needs a bit, not {t}", e.args[0].span)
            return BIT
        if f in ("min", "max"):
            ta = self.check(e.args[0], exp if isinstance(exp, IntT) or isinstance(exp, GradedT) and not exp.wires else None)
            tb = self.check(e.args[1], None if _lit(ta) else ta)
            if _lit(ta) and not _lit(tb):
                ta = self.adapt(e.args[0], tb)
            if ERR in (ta, tb):
                return ERR
            if isinstance(ta, GradedT) and ta == tb and not ta.wires:
                return ta  # of two strengths: exact
            if not isinstance(ta, IntT) or not isinstance(tb, IntT):
                return self.err("E0201", f"{f}() needs integers, not {ta} and {tb}", e.span)
            return self._unify(ta, tb, e.span, f"the arguments of {f}()")
        if f == "abs":
            ta = self.check(e.args[0], exp if isinstance(exp, IntT) else None)
            if ta is ERR:
                return ERR
            if not isinstance(ta, IntT) or ta.literal:
                return self.err("E0201", f"abs() needs a typed integer, not {ta}", e.span)
            return ta
        # bit-vector functions
        v = self.check(e.args[0])
        if v is ERR:
            return ERR
        if not isinstance(v, BitsT):
            return self.err("E0201", f"{f}() works on bit vectors (bits[N]), not {v}", e.args[0].span)
        if f in ("rotl", "rotr", "shl", "shr"):
            n = self.check(e.args[1])
            if n is ERR:
                return ERR
            if not isinstance(n, IntT):
                return self.err("E0201", f"{f}()'s shift amount is an integer, not {n}", e.args[1].span)
            return v
        if f in ("grow", "erode"):
            return v
        if f in ("any", "all"):
            return BIT
        return IntT(False, max(1, v.width.bit_length()))  # count, first

    def _duration(self, e: A.Expr, what: str) -> ir.Dur:
        return to_dur(self.ctx, e, what, self.module)

    def _node_tap(self, e: A.NodeTap) -> Type:
        """`ACT@X` carries ACT's type; `ACT.WIRE@X` (a chain driving one wire) a bit."""
        a = self.c.actuators.get(e.actuator)
        if a is None or a.type is None or a.type is ERR:
            return ERR  # reported by resolve_names
        if e.wire is None:
            return a.type
        if not isinstance(a.type, TwoWireT) or e.wire not in a.type.wires:
            return self.err("E0107", f"{a.type} has no wire '{e.wire}'", e.target_span)
        return BIT

    def _field(self, e: A.FieldAccess, exp: Type | None) -> Type:
        if isinstance(e.base, A.NameRef) and isinstance(e.base.ref, tuple) and e.base.ref[0] == "type":
            t = e.base.ref[1]
            if isinstance(t, EnumT) and e.name in t.labels:
                e.folded = t.labels.index(e.name)
                return t
            if isinstance(t, TwoWireT) and t.code(e.name) is not None:
                e.folded = t.code(e.name)
                return t
            return self.err("E0107", f"type {e.base.name} has no label '{e.name}'", e.span,
                            help=f"its labels are: {', '.join(t.labels if isinstance(t, EnumT) else (*t.wires, 'stay', 'none'))}"
                            if isinstance(t, (EnumT, TwoWireT)) else None)
        bt = self.check(e.base)
        if bt is ERR:
            return ERR
        if isinstance(bt, RecordT):
            ft = bt.field(e.name)
            if ft is None:
                return self.err("E0107", f"{bt} has no field '{e.name}'", e.span,
                                help=did_you_mean(e.name, [n for n, _ in bt.fields])
                                or f"its fields are: {', '.join(n for n, _ in bt.fields)}")
            if not (isinstance(e.base, A.NameRef) and isinstance(e.base.ref, ir.Sensor)):
                return self.err("E0201", "fields are read from a record sensor by name (can.seen)", e.base.span)
            return ft
        if isinstance(bt, TwoWireT):
            if e.name not in bt.wires:
                return self.err("E0107", f"{bt} has wires {bt.wires[0]} and {bt.wires[1]}, not '{e.name}'", e.span)
            return BIT
        if isinstance(bt, VectorT):
            if e.name not in ("mag", "heading"):
                return self.err("E0107", f"{bt} has fields mag and heading, not '{e.name}'", e.span)
            return GradedT() if e.name == "mag" else IntT(False, 16)
        if isinstance(bt, GradedT) and bt.wires:
            if e.name not in bt.wires:
                return self.err("E0107", f"{bt} has bundles {bt.wires[0]} and {bt.wires[1]}, not '{e.name}'", e.span)
            return bt.strength()
        return self.err("E0107", f"{bt} has no fields", e.span)

    # ------------------------------------------------------------- declarations
    def _const(self, k: ir.Const) -> None:
        d = k.decl
        if d is None:  # not from source: its type and value are given
            return
        if k.checking:
            self.err("E0501", f"constant '{k.name}' is defined in terms of itself", d.name_span)
            k.type = ERR
            return
        k.checking = True
        saved = (self.module, self.owner)
        self.module, self.owner = None, k.name
        declared = k.type
        if isinstance(d.value, A.TableLit):
            vals, types = [], []
            for item in d.value.items:
                ti = self.check(item, declared)
                v = getattr(item, "folded", None)
                if ti is ERR or v is None:
                    if ti is not ERR:
                        self.err("E0204", f"table {k.name}'s entries must be computable at compile time", item.span)
                    self.module, self.owner = saved
                    k.type = ERR
                    return
                vals.append(v)
                types.append(ti)
            self.module, self.owner = saved
            widest = max((int_type_for(v) for v in vals), key=lambda t: t.width + (0 if t.signed else 1))
            k.type = declared or widest  # untyped: a literal, fitted where an entry is used
            k.value = tuple(vals)
            return
        t = self.check(d.value, declared)
        self.module, self.owner = saved
        v = d.value.folded
        if t is ERR:
            k.type = ERR
            return
        if v is None:
            self.err("E0204", f"constant '{k.name}' must be computable at compile time", d.value.span,
                     help="a constant may use numbers and other constants; use `signal` for values that change")
            k.type = ERR
            return
        k.type = declared or t
        k.value = v

    def mono_type(self, m: ir.Monostable) -> Type:
        """A monostable's output: a bit, or for `peak` the strength its utility is (§6.4)."""
        if m.kind != "peak":
            return BIT
        if m.value_type is None:
            m.value_type = ERR  # a peak memory whose utility reads its own output: the causality pass says so
            saved = (self.module, self.owner)
            self.module, self.owner = m.module, m.name
            t = self.check(m.set_when)
            self.module, self.owner = saved
            if t is not ERR and (not isinstance(t, GradedT) or t.wires):
                t = self.err("E0201", f"a peak mode memory follows a strength (graded), not {t}", m.set_when.span,
                             help="write the utility as a strength, e.g. `set when frac(light, 255)`; "
                                  "a bit predicate belongs to `retrig` or `pulse`")
            if m.refractory is not None and t is not ERR:
                t = self.err("E0201", "a peak mode memory has no refractory time", m.span,
                             help="it ramps down at its own rate: `mode peak for RAMP set when UTILITY`")
            m.value_type = t
        return m.value_type

    def signal(self, s: ir.Signal) -> None:
        if s.checking:
            s.type = ERR  # cycle: reported by the causality pass with the whole loop
            return
        s.checking = True
        saved = (self.module, self.owner)
        self.module, self.owner = s.module, s.name
        declared = s.type
        t = self.check(s.expr, declared)
        if declared is not None and t is not ERR:
            t = self.adapt(s.expr, declared)
            if not _assignable(t, declared):
                self.err("E0201", f"signal '{s.name.split('.')[-1]}' is declared {declared} but its value is {t}", s.expr.span,
                         help=f"convert explicitly, e.g. {declared}(...)" if isinstance(declared, IntT) else None)
        if declared is None:
            if isinstance(t, IntT) and t.literal:
                t = IntT(t.signed, t.width)
            if isinstance(t, RecordT):
                t = self.err("E0201", "a signal cannot be a whole record", s.expr.span)
            s.type = t
        self.module, self.owner = saved


def _folded(e: A.Expr) -> int:
    """The value of an expression of untyped-constant type: check_types folds every one."""
    assert e.folded is not None
    return e.folded


def _lit(t: Type) -> TypeGuard[IntT]:
    """An untyped integer constant (its type is fitted where it is used)."""
    return isinstance(t, IntT) and t.literal


def _assignable(t: Type, declared: Type) -> bool:
    if t == declared:
        return True
    if isinstance(t, IntT) and isinstance(declared, IntT):
        return True  # assignment wraps to the declared width (documented)
    return False


def scope_lookup_any(c: ir.Circuit, base: str, file: str) -> bool:
    """Is `base` an array of signals or monostables (any bounds, 1-D or 2-D)?"""
    from .resolve_names import scope_lookup
    firsts = [f"{base}[0]"] + [n for table in (c.signals, c.monostables) for n in table if n.startswith(f"{base}[")][:1]
    return any(isinstance(scope_lookup(c, None, n, file), (ir.Signal, ir.Monostable)) for n in firsts)


def run(ctx: PassContext) -> None:
    c = ctx.circuit
    ch = Checker(ctx)
    for k in c.consts.values():
        if not k.checking:  # not already checked through a reference
            ch._const(k)
    for s in list(c.signals.values()):
        if not s.checking:
            ch.signal(s)
    for m in c.monostables.values():
        ch.module, ch.owner = m.module, m.name
        if m.kind == "peak":
            ch.mono_type(m)
        for e in ((m.clear_when,) if m.kind == "peak" else (m.set_when, m.clear_when)):
            if e is None:
                continue
            t = ch.check(e, BIT)
            if t not in (BIT, ERR):
                ch.err("E0201", f"a monostable's predicate must be a bit, not {t}", e.span)
    for mod in c.modules.values():
        ch.module, ch.owner = mod.name, mod.name
        if mod.applicability is not None:
            t = ch.check(mod.applicability, BIT)
            if t not in (BIT, ERR):
                ch.err("E0201", f"an applicability predicate must be a bit, not {t}", mod.applicability.span,
                       help="compare the value, e.g. `when force > 200`")
        for o in mod.outputs:
            a = c.actuators.get(o.actuator)
            if a is None:
                ch.err("E0101", f"unknown actuator '{o.actuator}'", (o.target_span or o.span),
                       help=did_you_mean(o.actuator, c.actuators) or "declare it: actuator NAME : TYPE idle LABEL")
                o.type = ERR
                continue
            want: Type | None = a.type
            if o.wire is not None:
                if not isinstance(a.type, TwoWireT) or o.wire not in a.type.wires:
                    ch.err("E0406", f"'{o.actuator}.{o.wire}' is not a wire: {o.actuator} is {a.type}", (o.target_span or o.span),
                           help=f"{a.type} has wires {', '.join(a.type.wires)}" if isinstance(a.type, TwoWireT) else
                           "only two-wire bundles split into wires")
                    o.type = ERR
                    continue
                want = BIT
            if want is None:
                o.type = ERR
                continue
            t = ch.check(o.expr, want)
            if t is not ERR:
                t = ch.adapt(o.expr, want)
            if t is not ERR and t != want and not (isinstance(t, IntT) and isinstance(want, IntT)):
                ch.err("E0201", f"module '{mod.name}' outputs {t} but {o.target} takes {want}", o.expr.span,
                       help=_command_help(want))
                t = ERR
            o.type = want if t is not ERR else ERR


def _dual_help(t: GradedT, text: str) -> str:
    a, b = t.wires or ("left", "right")
    return f"make a {t} command with {a}({text}) or {b}({text})"


def _command_help(t: Type) -> str | None:
    if isinstance(t, EnumT):
        return f"{t} commands are: {', '.join(t.labels)}"
    if isinstance(t, TwoWireT):
        return f"{t} commands are: {t.wires[0]}, {t.wires[1]}, stay, none (or drive one wire: -> ACTUATOR.{t.wires[0]})"
    if isinstance(t, GradedT):
        return (f"{t} commands are {t.wires[0]}(s) and {t.wires[1]}(s), s a strength" if t.wires else
                "a strength is a fraction 0..1 (0.25, frac(a, b))")
    if isinstance(t, VectorT):
        return f"{t} commands are vec(m, k): magnitude m (a strength) at heading k of {t.heads}"
    if isinstance(t, ThetaT):
        return (f"{t} commands are patterns over {t.heads} headings: cosine(m, k), or pattern() of {t.heads} "
                f"ratings 0..{t.cmax}")
    return None
