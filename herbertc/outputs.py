"""Every file herbertc writes goes through here.

check_output_path: one validation of an output path, done when the command line is read
(before minutes of simulation), so a missing directory, a directory given as a file, an
unwritable place or an unsupported format is a usage error naming the flag.

atomic_output / atomic_write: the file appears complete or not at all.  The writer gets a
temporary name in the destination's directory (unique per call, so concurrent runs never
collide; same suffix, so matplotlib and Pillow still infer the format) and the result is
renamed over the destination only when the writer returns.  Ctrl-C or an error removes
the temporary file, so an interrupted `--animate` never leaves a truncated GIF behind.
A destination that exists and is not a regular file (/dev/null, /dev/stdout, a FIFO) is
written directly: renaming over it would replace the device.
"""
from __future__ import annotations

import argparse
import contextlib
import os
import tempfile
from pathlib import Path
from typing import Callable, Iterator

from .errors import UsageError


def check_output_path(path: str, suffixes: tuple[str, ...] = (), flag: str | None = "-o",
                      devices: bool = False) -> Path:
    """`path` as a writable output file with one of `suffixes` (any when empty), else UsageError.
    devices: a text format that may also go to a device or FIFO (/dev/stdout, /dev/null)."""
    p = Path(path)
    where = f"{flag} {path}" if flag else path
    if p.is_dir():
        raise UsageError(f"{where}: is a directory; give a file name, e.g. {p / ('out' + (suffixes[0] if suffixes else ''))}")
    if p.exists() and not p.is_file():  # a device or FIFO: written through (atomic_output)
        if devices:
            return p
        raise UsageError(f"{where}: not a regular file; give a file name ending in {', '.join(suffixes)}")
    if suffixes and p.suffix.lower() not in suffixes:
        got = f"'{p.suffix}'" if p.suffix else "no extension"
        raise UsageError(f"{where}: unsupported format ({got}); supported: {', '.join(suffixes)}")
    _check_dir(p.parent, where)
    return p


def check_output_dir(path: str, flag: str = "-o") -> Path:
    """`path` as a directory to write into (created if missing), else UsageError."""
    p = Path(path)
    where = f"{flag} {path}"
    if p.exists() and not p.is_dir():
        raise UsageError(f"{where}: is a file, not a directory")
    existing = p
    while not existing.exists():  # the writer creates the missing part
        existing = existing.parent
    _check_dir(existing, where)
    return p


def _check_dir(d: Path, where: str) -> None:
    d = d if str(d) else Path(".")
    if not d.exists():
        raise UsageError(f"{where}: directory {d} does not exist (create it first: mkdir -p {d})")
    if not d.is_dir():
        raise UsageError(f"{where}: {d} is not a directory")
    if not os.access(d, os.W_OK | os.X_OK):
        raise UsageError(f"{where}: cannot write into {d} (permission denied)")


def output_path(*suffixes: str, devices: bool = False) -> Callable[[str], str]:
    """An argparse `type=` that validates an output path (see check_output_path)."""
    def parse(text: str) -> str:
        try:
            check_output_path(text, suffixes, flag=None, devices=devices)
        except UsageError as e:  # argparse prefixes "argument --flag: "
            raise argparse.ArgumentTypeError(str(e)) from None
        return text
    parse.__name__ = "output path"
    return parse


@contextlib.contextmanager
def atomic_output(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path next to `path`; rename it onto `path` when the block ends normally."""
    dest = Path(path)
    if dest.exists() and not dest.is_file():  # /dev/null, /dev/stdout, a FIFO: write through, never replace it
        try:
            yield dest
        except OSError as e:
            raise UsageError(f"cannot write {dest}: {e.strerror or e}") from None
        return
    try:
        fd, name = tempfile.mkstemp(prefix=f".{dest.stem}.", suffix=dest.suffix, dir=dest.parent if str(dest.parent) else ".")
        os.close(fd)
    except OSError as e:
        raise UsageError(f"cannot write {dest}: {e.strerror}") from None
    tmp = Path(name)
    try:
        try:
            yield tmp
        except OSError as e:  # the writer could not write (disk full, a vanished directory)
            raise UsageError(f"cannot write {dest}: {e.strerror or e}") from None
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the file the mode open() would
        os.replace(tmp, dest)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise


def atomic_write(path: str | Path, data: str | bytes) -> None:
    """Write text (UTF-8) or bytes to `path` atomically."""
    with atomic_output(path) as tmp:
        if isinstance(data, str):
            tmp.write_text(data, encoding="utf-8")
        else:
            tmp.write_bytes(data)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
