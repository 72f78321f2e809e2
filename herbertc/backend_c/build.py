"""Building generated C into a shared library, cached.

The cache lives in `$XDG_CACHE_HOME/herbertc` (default `~/.cache/herbertc`; override
with `HERBERTC_CACHE`); a library is named by the SHA-256 of the compiler's identity
(path and `--version`), the flags and every source file, so a changed circuit, flag or
compiler never reuses a stale build.  Builds happen in a private temporary directory and
are published atomically (herbertc.outputs.atomic_output), so concurrent runs are safe (the
loser's rename simply replaces an identical file).
"""
from __future__ import annotations

import functools
import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

from herbertc.errors import UserError
from herbertc.outputs import atomic_output

SIM_FLAGS = ("-std=c99", "-O2", "-fPIC", "-shared")
WARN_FLAGS = ("-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic")


def find_compiler() -> str:
    """$CC if set, else the first of cc, gcc, clang on PATH."""
    env = os.environ.get("CC")
    if env:
        exe = shutil.which(env.split()[0])
        if exe is None:
            raise UserError(None, f"no C compiler found: $CC is '{env}', which is not on PATH",
                            hint="install gcc or clang (apt-get install gcc), or point $CC at a C compiler")
        return exe
    for name in ("cc", "gcc", "clang"):
        exe = shutil.which(name)
        if exe:
            return exe
    raise UserError(None, "no C compiler found (looked for $CC, cc, gcc and clang on PATH); --backend c needs one",
                    hint="install gcc or clang (apt-get install gcc)")


def unavailable() -> str | None:
    """None when `--backend c` can build here, else why not (find_compiler's message)."""
    try:
        find_compiler()
    except UserError as e:
        return e.message
    return None


@functools.lru_cache(maxsize=None)
def compiler_identity(cc: str) -> str:
    try:
        out = subprocess.run([cc, "--version"], capture_output=True, text=True, timeout=60).stdout
    except (OSError, subprocess.SubprocessError):
        out = ""
    return f"{cc}\n{out}"


def cache_dir() -> Path:
    explicit = os.environ.get("HERBERTC_CACHE")
    if explicit:
        return Path(explicit)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "herbertc"


def build_key(files: dict[str, str], cc: str, flags: tuple[str, ...]) -> str:
    h = hashlib.sha256()
    for part in (compiler_identity(cc), "\0".join(flags)):
        h.update(part.encode())
        h.update(b"\0\0")
    for name in sorted(files):
        h.update(name.encode() + b"\0" + files[name].encode() + b"\0\0")
    return h.hexdigest()[:32]


class BuildError(Exception):
    pass


def compile_files(files: dict[str, str], out: Path, cc: str, flags: tuple[str, ...], workdir: Path) -> None:
    """Write `files` into workdir and compile every .c into `out`; BuildError with the compiler's message."""
    for name, text in files.items():
        (workdir / name).write_text(text, encoding="utf-8")
    sources = sorted(str(workdir / n) for n in files if n.endswith(".c"))
    proc = subprocess.run([cc, *flags, "-o", str(out), *sources], capture_output=True, text=True, cwd=workdir)
    if proc.returncode != 0:
        raise BuildError(f"{cc} {' '.join(flags)} failed:\n{proc.stderr[-8000:]}")


def build_shared(files: dict[str, str], flags: tuple[str, ...] = SIM_FLAGS, cc: str | None = None) -> Path:
    """Path of a shared library built from `files` (name -> text), from the cache when possible."""
    cc = cc or find_compiler()
    root = cache_dir()
    dest = root / f"{build_key(files, cc, flags)}.so"
    if dest.exists():
        return dest
    try:
        root.mkdir(parents=True, exist_ok=True)
        work = Path(tempfile.mkdtemp(prefix=".build-", dir=root))
    except OSError as e:
        raise UserError(None, f"cannot write the C build cache {root}: {e.strerror}",
                        hint="set HERBERTC_CACHE (or XDG_CACHE_HOME) to a writable directory")
    try:
        with atomic_output(dest) as tmp_lib:
            compile_files(files, tmp_lib, cc, flags, work)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return dest
