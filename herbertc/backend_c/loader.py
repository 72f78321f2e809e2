"""Load generated C with ctypes: the `c` controller of runtime/backends.py.

`CController(circuit, params, disabled)` has the face of the other controllers
(`reset()`, `step(inputs)`, `probe()`, `columns`) plus `run_many(inputs)`, which crosses
into C once for a whole stimulus (NAME_run / NAME_run_traced).  Libraries are built by
build.py (cached); `load_programs` builds several circuits into one library, which the
differential tests use to keep compiler start-up out of the loop.
"""
from __future__ import annotations

import ctypes
import operator
import struct
from array import array
from typing import Callable, Iterable, Mapping, Sequence

from ..lower import Program, lower
from ..wires import trace_columns
from .build import SIM_FLAGS, build_shared
from .emit import generate
from .layout import Layout, layout_of

_I64, _U64, _BOOL = ctypes.c_int64, ctypes.c_uint64, ctypes.c_bool
_loaded: dict[str, ctypes.CDLL] = {}
# one CTypes per (library, prefix): a library's function objects are shared, so a second
# mirror would set their argtypes to its own struct classes and break the first's calls
_mirrors: dict[tuple[str, str], "CTypes"] = {}


def _struct(name: str, fields: list[tuple[str, object]], filler=_I64) -> type[ctypes.Structure]:
    return type(name, (ctypes.Structure,), {"_fields_": fields or [("unused_", filler)]})


class CTypes:
    """ctypes mirrors of one circuit's structs and functions in a loaded library."""

    def __init__(self, lib: ctypes.CDLL, L: Layout):
        self.L = L
        self.Inputs = _struct("Inputs", [(m, _I64) for _, m in L.inputs])
        self.Outputs = _struct("Outputs", [(m, _I64) for _, m in L.outputs])
        self.Params = _struct("Params", [(m, _I64) for _, m, _ in L.params] + [(m, _BOOL) for _, m, _ in L.enables], _BOOL)
        self.Wires = _struct("Wires", [(m, _I64) for m in L.wire_values] + [(m, _BOOL) for _, m in L.wire_present])
        self.State = _struct("State", [("params", self.Params)] + [(m, _U64 if wide else _I64) for _, m, wide in L.state]
                             + [("wires", self.Wires)])
        X = L.prefix
        P = ctypes.POINTER
        self.params_default = getattr(lib, f"{X}_params_default")
        self.params_default.argtypes, self.params_default.restype = [P(self.Params)], None
        self.reset_with = getattr(lib, f"{X}_reset_with")
        self.reset_with.argtypes, self.reset_with.restype = [P(self.State), P(self.Params)], None
        self.step = getattr(lib, f"{X}_step")
        self.step.argtypes, self.step.restype = [P(self.State), P(self.Inputs), P(self.Outputs)], None
        self.run = getattr(lib, f"{X}_run")
        self.run.argtypes, self.run.restype = [P(self.State), ctypes.c_uint32, ctypes.c_void_p, ctypes.c_void_p], None
        self.run_traced = getattr(lib, f"{X}_run_traced")
        self.run_traced.argtypes = [P(self.State), ctypes.c_uint32, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]
        self.run_traced.restype = None
        # sanity: our mirror of the layout must match what the C compiler did
        for ty in (self.Inputs, self.Outputs, self.Wires):
            if ctypes.sizeof(ty) % 8:
                raise AssertionError("unexpected struct padding")


def load_programs(progs: Sequence[Program], sources: Sequence[str] = (), flags: tuple[str, ...] = SIM_FLAGS) -> list[CTypes]:
    """Build (or fetch from the cache) one library holding every program; their prefixes must differ."""
    files: dict[str, str] = {}
    layouts = []
    for prog in progs:
        gen = generate(prog, list(sources))
        if any(n in files for n in gen):
            raise ValueError(f"two circuits share the C prefix of {prog.name!r}")
        files.update(gen)
        layouts.append(layout_of(prog))
    path = str(build_shared(files, flags))
    lib = _loaded.get(path)
    if lib is None:
        lib = _loaded[path] = ctypes.CDLL(path)
    out = []
    for L in layouts:
        t = _mirrors.get((path, L.prefix))
        if t is None:
            t = _mirrors[(path, L.prefix)] = CTypes(lib, L)
        out.append(t)
    return out


class CController:
    def __init__(self, circuit, params: Mapping[str, int] | None = None, disabled=(), *,
                 prog: Program | None = None, ctypes_: CTypes | None = None):
        self.prog = prog or lower(circuit)
        self.columns = trace_columns(circuit)
        self.t = ctypes_ or load_programs([self.prog], circuit.files[-1:])[0]
        L = self.t.L
        params = dict(params or {})
        unknown = set(params) - {n for n, _, _ in L.params}
        if unknown:
            raise KeyError(f"unknown parameters: {sorted(unknown)}")
        disabled = set(disabled)
        bad = disabled - {m for m, _, _ in L.enables} - {lv for _, _, lv in L.enables if lv}
        if bad:
            raise KeyError(f"unknown modules or levels: {sorted(bad)}")
        self.params = self.t.Params()
        self.t.params_default(ctypes.byref(self.params))
        for name, member, _ in L.params:
            if name in params:
                setattr(self.params, member, int(params[name]))
        for mod, member, level in L.enables:
            setattr(self.params, member, not (mod in disabled or (level is not None and level in disabled)))
        self.state = self.t.State()
        self._in, self._out = self.t.Inputs(), self.t.Outputs()
        self._fields = [(f, m) for f, m in L.inputs]
        self._acts = [(a, m) for a, m in L.outputs]
        self._actuators = tuple(a for a, _ in L.outputs)
        self._wire_fmt = struct.Struct("@" + "q" * len(L.wire_values) + "?" * len(L.wire_present))
        n = len(L.wire_values)
        self._silent = [(i, n + k) for k, (i, _) in enumerate(L.wire_present)]  # (column, its flag's slot)
        # the per-tick path packs and unpacks the structs' bytes in one call each (no setattr/getattr)
        self._pack_in = struct.Struct("@" + "q" * len(L.inputs)).pack_into
        self._unpack_out = struct.Struct("@" + "q" * len(L.outputs)).unpack_from
        self._wires_at = self.t.State.wires.offset
        self._refs = (ctypes.byref(self.state), ctypes.byref(self._in), ctypes.byref(self._out))
        self._step = self.t.step
        self._probe_fmt = struct.Struct("@" + "q" * len(L.wire_values) + f"{len(L.wire_present)}s")
        self._pickers: dict[bytes, Callable[[tuple], tuple]] = {}
        self.reset()

    def reset(self) -> None:
        self.t.reset_with(ctypes.byref(self.state), ctypes.byref(self.params))

    def step(self, inputs: Mapping[str, int]) -> dict[str, int]:
        """One tick: {sensor field: int} -> {actuator: command code}."""
        get = inputs.get
        if self._fields:
            self._pack_in(self._in, 0, *[get(f, 0) for f, _ in self._fields])
        self._step(*self._refs)
        return dict(zip(self.actuators, self._unpack_out(self._out)))

    def _row(self, raw: tuple) -> tuple:
        row = list(raw[:len(self.t.L.wire_values)])
        for i, k in self._silent:
            if not raw[k]:
                row[i] = None
        return tuple(row)

    def probe(self) -> tuple:
        """Every traced wire of the last tick, in column order (None: no packet)."""
        raw = self._probe_fmt.unpack_from(self.state, self._wires_at)
        pick = self._pickers.get(raw[-1])  # by the has* flags' bytes: which columns are silent
        if pick is None:
            pick = self._picker(raw[-1])
        return pick(raw)

    def _picker(self, flags: bytes):
        """A function taking the raw probe (values..., flag bytes, None) to the row tuple."""
        n = len(self.t.L.wire_values)
        idx = list(range(n))
        for k, (i, _) in enumerate(self.t.L.wire_present):
            if not flags[k]:
                idx[i] = n + 1  # the None appended below
        get = operator.itemgetter(*idx) if n > 1 else (lambda r: tuple(r[j] for j in idx))
        if len(self._pickers) > 4096:  # patterns of silence are few; never grow without bound
            self._pickers.clear()
        pick = self._pickers[flags] = lambda raw: get(raw + (None,))
        return pick

    def _pack_inputs(self, inputs: Iterable[Mapping[str, int]]) -> tuple[array, int]:
        """Input dicts -> one flat int64 array laid out as NAME_inputs[n] (missing fields: 0)."""
        fields = [f for f, _ in self._fields]
        if not fields:
            flat = array("q", [0] * sum(1 for _ in inputs))
            return flat, len(flat)
        flat = array("q")
        getter = operator.itemgetter(*fields)
        single = len(fields) == 1
        n = 0
        for d in inputs:
            try:
                vals = getter(d)
            except KeyError:
                vals = tuple(d.get(f, 0) for f in fields)
            if single and not isinstance(vals, tuple):
                flat.append(vals)
            else:
                flat.extend(vals)
            n += 1
        return flat, n

    @property
    def fields(self) -> list[str]:
        """Sensor fields in NAME_inputs order (the columns of run_arrays' input matrix)."""
        return [f for f, _ in self._fields]

    @property
    def actuators(self) -> tuple[str, ...]:
        """Actuators in NAME_outputs order (the columns of run_arrays' commands)."""
        return self._actuators

    def run_arrays(self, inputs, trace: bool = True):
        """n ticks in one call into C: inputs an (n, len(fields)) int64 array (numpy).
        Returns (commands, rows): an (n, actuators) int64 array and, if trace, the probe
        rows as runtime.trace.Rows (each distinct row decoded once), else None."""
        import numpy as np
        from herbertc.runtime.trace import Rows
        n = len(inputs)
        flat = np.ascontiguousarray(inputs, dtype=np.int64).reshape(n, -1)
        if not self._fields:
            flat = np.zeros((n, 1), np.int64)
        outs: np.ndarray = np.zeros((n, max(len(self._acts), 1)), np.int64)
        st = ctypes.byref(self.state)
        in_ptr = flat.ctypes.data if n else None
        out_ptr = outs.ctypes.data if n else None
        if not trace:
            self.t.run(st, n, in_ptr, out_ptr)
            return outs[:, :len(self._acts)], None
        size = ctypes.sizeof(self.t.Wires)
        buf: np.ndarray = np.zeros(n * size, np.uint8)
        self.t.run_traced(st, n, in_ptr, out_ptr, buf.ctypes.data if n else None)
        width = self._wire_fmt.size  # the members, without the struct's tail padding
        recs = np.ndarray((n,), dtype=f"V{width}" if width else "V1", buffer=buf, strides=(size,))
        distinct, index = np.unique(recs, return_inverse=True)
        fmt, row = self._wire_fmt, self._row
        rows = [row(fmt.unpack(bytes(r))) for r in distinct] if width else [()] * len(distinct)
        return outs[:, :len(self._acts)], Rows(rows, index.reshape(-1).tolist())

    def run_many(self, inputs: Iterable[Mapping[str, int]], trace: bool = True):
        """Run one tick per input dict in a single call into C.  Returns (outputs, rows):
        the command dicts and (if trace) the probe rows of every tick."""
        flat, n = self._pack_inputs(inputs)
        n_act = max(len(self._acts), 1)
        outs = array("q", bytes(8 * n_act * n))
        in_ptr, _ = flat.buffer_info()
        out_ptr, _ = outs.buffer_info()
        rows: list[tuple] = []
        st = ctypes.byref(self.state)
        if trace:
            size = ctypes.sizeof(self.t.Wires)
            buf = (ctypes.c_char * (size * n))()
            self.t.run_traced(st, n, in_ptr if n else None, out_ptr if n else None, buf)
            raw = bytes(buf)
            fmt, row = self._wire_fmt, self._row
            rows = [row(fmt.unpack_from(raw, k * size)) for k in range(n)]
        else:
            self.t.run(st, n, in_ptr if n else None, out_ptr if n else None)
        names = [a for a, _ in self._acts]
        vals = outs.tolist()
        outputs = [dict(zip(names, vals[k * n_act:(k + 1) * n_act])) for k in range(n)]
        return outputs, rows
