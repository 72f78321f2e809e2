"""The C integer helpers (backend_c/cexpr.py HELPERS) against Python's integer semantics,
on edge values, built once with -fsanitize=undefined when available (no UB allowed)."""
from __future__ import annotations

import ctypes
import itertools
import os
import subprocess

import pytest

from herbertc.backend_c.build import build_shared, find_compiler
from herbertc.backend_c.cexpr import HELPERS
from strategies import HAVE_CC

pytestmark = pytest.mark.skipif(not HAVE_CC, reason="no C compiler on this machine (install gcc)")

M64 = (1 << 64) - 1
EDGES = [0, 1, -1, 2, -2, 3, 7, -7, 31, 32, 33, 63, 64, 65, 100, -100, 127, -128, 255, 256, (1 << 31) - 1, -(1 << 31),
         (1 << 32) - 1, 1 << 32, (1 << 62), (1 << 63) - 1, -(1 << 63)]
WIDTHS = [1, 2, 3, 4, 8, 16, 31, 32]


def s64(v: int) -> int:
    v &= M64
    return v - (1 << 64) if v >> 63 else v


def wrap(v: int, w: int, signed: bool) -> int:
    v &= (1 << w) - 1
    return v - (1 << w) if signed and v >> (w - 1) else v


def py_div(a, b):
    if b == 0:
        return 0
    q = abs(a) // abs(b)
    return q if (a >= 0) == (b >= 0) else -q


def py_rotl(v, n, w):
    n %= w
    return ((v << n) | (v >> (w - n))) & ((1 << w) - 1) if n else v


# name -> (C signature, Python meaning on in-range arguments)
FUNCS = {
    "hb_s64": ("int64_t", ["uint64_t"], lambda x: s64(x)),
    "hb_wu": ("int64_t", ["uint64_t", "unsigned"], lambda x, w: wrap(x, w, False)),
    "hb_ws": ("int64_t", ["uint64_t", "unsigned"], lambda x, w: wrap(x, w, True)),
    "hb_sar": ("int64_t", ["int64_t", "int64_t"], lambda a, n: a >> min(max(n, 0), 63)),
    "hb_div": ("int64_t", ["int64_t", "int64_t"], lambda a, b: s64(py_div(a, b))),
    "hb_mod": ("int64_t", ["int64_t", "int64_t"], lambda a, b: 0 if b == 0 else s64(a - b * py_div(a, b))),
    "hb_umod": ("int64_t", ["int64_t", "int64_t"], lambda a, b: 0 if b == 0 else a % b),
    "hb_umod_u": ("int64_t", ["uint64_t", "int64_t"], lambda a, b: 0 if b == 0 else a % b),
    "hb_popcount": ("int64_t", ["int64_t"], lambda v: s64(abs(v)).bit_count() if v != -(1 << 63) else 1),
    "hb_first": ("int64_t", ["int64_t", "int64_t"], lambda v, w: ((v & -v).bit_length() - 1) if v else w),
    "hb_uabs": ("uint64_t", ["int64_t"], lambda a: abs(a) & M64),
    "hb_shl": ("uint64_t", ["uint64_t", "int64_t"], lambda a, n: (a << min(max(n, 0), 63)) & M64),
}
VEC = {  # bit-vector helpers: v in 0..2**w-1
    "hb_rotl": lambda v, n, w: py_rotl(v, n, w),
    "hb_rotr": lambda v, n, w: py_rotl(v, -n % w, w),
    "hb_vshl": lambda v, n, w: (v << n) & ((1 << w) - 1) if 0 <= n < w else 0,
    "hb_vshr": lambda v, n, w: v >> n if 0 <= n < w else 0,
    "hb_bit": lambda v, n, w: (v >> n) & 1 if 0 <= n < w else 0,
    "hb_grow": lambda v, n, w: v | py_rotl(v, 1, w) | py_rotl(v, w - 1, w),
    "hb_erode": lambda v, n, w: v & py_rotl(v, 1, w) & py_rotl(v, w - 1, w),
}


@pytest.fixture(scope="module")
def lib(tmp_path_factory):
    src = ["#include <stdbool.h>\n#include <stdint.h>\n#include <string.h>", HELPERS]
    ct = {"int64_t": ctypes.c_int64, "uint64_t": ctypes.c_uint64, "unsigned": ctypes.c_uint}
    for name, (ret, args, _) in FUNCS.items():
        params = ", ".join(f"{t} a{i}" for i, t in enumerate(args))
        src.append(f"{ret} x_{name}({params}) {{ return {name}({', '.join(f'a{i}' for i in range(len(args)))}); }}")
    for name in VEC:
        two = name in ("hb_grow", "hb_erode")
        call = f"{name}(v, w)" if two else f"{name}(v, n, w)"
        src.append(f"int64_t x_{name}(int64_t v, int64_t n, int64_t w) {{ (void)n; return {call}; }}")
    files = {"helpers.c": "\n".join(src) + "\n"}
    flags = ("-std=c99", "-O2", "-fPIC", "-shared")
    d = tmp_path_factory.mktemp("ubsan")
    (d / "p.c").write_text("int x(void) { return 0; }\n")
    if subprocess.run([find_compiler(), "-fsanitize=undefined", "-fPIC", "-shared", "-o", str(d / "p.so"), str(d / "p.c")],
                      capture_output=True).returncode == 0:
        flags += ("-fsanitize=undefined", "-fno-sanitize-recover=all")
        os.environ.setdefault("UBSAN_OPTIONS", "halt_on_error=1")
    try:
        so = ctypes.CDLL(str(build_shared(files, flags)))
    except OSError:  # a UBSan runtime that cannot be loaded into this process: check without it
        so = ctypes.CDLL(str(build_shared(files, ("-std=c99", "-O2", "-fPIC", "-shared"))))
    for name, (ret, args, _) in FUNCS.items():
        f = getattr(so, f"x_{name}")
        f.restype, f.argtypes = ct[ret], [ct[a] for a in args]
    for name in VEC:
        f = getattr(so, f"x_{name}")
        f.restype, f.argtypes = ctypes.c_int64, [ctypes.c_int64] * 3
    return so


@pytest.mark.parametrize("name", list(FUNCS))
def test_scalar_helpers_match_python(lib, name):
    _, args, meaning = FUNCS[name]
    f = getattr(lib, f"x_{name}")
    pools = []
    for t in args:
        if t == "unsigned":
            pools.append([1, 2, 7, 8, 16, 31, 32, 33, 63, 64])
        elif t == "uint64_t":
            pools.append(sorted({v & M64 for v in EDGES}))
        else:
            pools.append(EDGES)
    for vals in itertools.product(*pools):
        if name in ("hb_first",) and not 1 <= vals[1] <= 64:
            continue
        want = meaning(*vals)
        if FUNCS[name][0] == "int64_t":
            want = s64(want) if name not in ("hb_umod", "hb_umod_u", "hb_sar") else want
        assert f(*vals) == want, (name, vals)


@pytest.mark.parametrize("name", list(VEC))
def test_vector_helpers_match_python(lib, name):
    f = getattr(lib, f"x_{name}")
    for w in WIDTHS:
        vals = sorted({v & ((1 << w) - 1) for v in EDGES})
        for v in vals:
            for n in [-65, -33, -w - 1, -w, -1, 0, 1, w - 1, w, w + 1, 31, 32, 33, 63, 64, 1000]:
                assert f(v, n, w) == VEC[name](v, n, w), (name, v, n, w)
