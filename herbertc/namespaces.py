"""Namespaces: which file declared each name, and what a name written somewhere means.

Every file is a namespace named by its `circuit` declaration (or its file stem).
Devices — sensors, actuators and types — are the robot's, so they are global: one
declaration, in a file every subsystem imports.  Everything else a file declares
(constants, parameters, signals, monostables, modules, levels) belongs to that file.
An entity's name is its short name when no other file declares the same short name,
otherwise `NAMESPACE::name` (Stall's `navigation::twist` beside Swivel's
`swivel::twist`).  That name is the one in traces, VCD, diagrams, diffs and on the
command line; `NAMESPACE::name` is accepted everywhere as well.

A short name written in a file means, in this order: the file's own declaration; the
only declaration of that name among the files it imports (directly or not); on the
command line, the only declaration anywhere.  More than one candidate is ambiguous.
"""
from __future__ import annotations

from dataclasses import dataclass, field

SEP = "::"


@dataclass(frozen=True)
class Ambiguous:
    """A short name that several files declare: the qualified candidates."""
    name: str
    candidates: tuple[str, ...]

    def message(self) -> str:
        return f"'{self.name}' is ambiguous: {', '.join(self.candidates)}"


@dataclass
class Namespaces:
    ns_of_file: dict[str, str] = field(default_factory=dict)  # resolved path -> namespace
    reach: dict[str, set[str]] = field(default_factory=dict)  # path -> paths it imports, transitively
    root: str = ""
    # short name -> [(file, entity name)], for names qualified by file
    index: dict[str, list[tuple[str, str]]] = field(default_factory=dict)

    def namespace(self, file: str) -> str:
        return self.ns_of_file.get(file, "")

    def file_of_namespace(self, ns: str) -> str | None:
        return next((f for f, n in self.ns_of_file.items() if n == ns), None)

    def add(self, short: str, file: str, name: str) -> None:
        self.index.setdefault(short, []).append((file, name))

    def resolve(self, written: str, file: str | None = None) -> str | Ambiguous | None:
        """The entity name a written (short or qualified) name means in `file`
        (None: the command line, which sees every file)."""
        base, rest = _split(written)
        if SEP in base:
            ns, short = base.split(SEP, 1)
            f = self.file_of_namespace(ns)
            if f is None:
                return None
            hit = [n for fl, n in self.index.get(short, []) if fl == f]
            return hit[0] + rest if hit else None
        entries = self.index.get(base, [])
        if not entries:
            return None
        if file is not None:
            own = [n for fl, n in entries if fl == file]
            if own:
                return own[0] + rest
            seen = self.reach.get(file, set())
            entries = [(fl, n) for fl, n in entries if fl in seen]
        names = sorted({n for _, n in entries})
        if len(names) == 1:
            return names[0] + rest
        if not names:
            return None
        return Ambiguous(written, tuple(n + rest for n in names))


def _split(written: str) -> tuple[str, str]:
    """`ns::veer[3]` -> (`ns::veer`, `[3]`); `deposit.hold` -> (`deposit`, `.hold`)."""
    head = written.split(SEP)[-1]
    prefix = written[: len(written) - len(head)]
    for i, ch in enumerate(head):
        if ch in ".[":
            return prefix + head[:i], head[i:]
    return written, ""


def short(name: str) -> str:
    """The part after the namespace: `navigation::twist` -> `twist`."""
    return name.split(SEP, 1)[1] if SEP in name else name


def resolve_in(names: Namespaces, written: str, pool) -> str | Ambiguous | None:
    """A name given on the command line (`--kill`, `-P`, `--disable-level`): the entity
    name as written when `pool` has it, else what the short or qualified name means."""
    if written in pool:
        return written
    found = names.resolve(written)
    if isinstance(found, Ambiguous):
        return Ambiguous(found.name, tuple(c for c in found.candidates if c in pool)) \
            if sum(c in pool for c in found.candidates) > 1 else next(
                (c for c in found.candidates if c in pool), None)
    return found if found in pool else None
