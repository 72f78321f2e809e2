"""The results store: one SQLite file, one row per trial.

A row is keyed by (experiment, circuit hash, parameters, code version, seed), so a rerun
of a command finds the trials it already has and runs only the missing ones, and a
changed circuit, parameter or source file never reuses a stale result.  WAL mode and a
busy timeout let several commands write one store at once; a row is committed as soon as
its trial returns, so an interrupted sweep keeps every finished trial.
"""
from __future__ import annotations

import json
import sqlite3
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Iterable

from herbertc.errors import UserError

FORMAT = "herbertc-experiment-store"
VERSION = "1"
DEFAULT = "experiments.sqlite"

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS trials (
    experiment TEXT NOT NULL,
    circuit_hash TEXT NOT NULL,
    params TEXT NOT NULL,            -- Variant.key(): canonical JSON of -P, --kill, --disable-level, --seconds
    code_version TEXT NOT NULL,
    seed INTEGER NOT NULL,           -- the world seed
    base_seed INTEGER NOT NULL,      -- S (-1: an explicit world seed)
    trial INTEGER NOT NULL,          -- i (-1: an explicit world seed)
    success INTEGER NOT NULL,
    measures TEXT NOT NULL,          -- JSON object
    trajectory_sha256 TEXT,
    files TEXT NOT NULL,             -- JSON object: kind -> path
    backend TEXT NOT NULL,
    seconds_wall REAL NOT NULL,
    worker TEXT NOT NULL,
    finished_at TEXT NOT NULL,
    PRIMARY KEY (experiment, circuit_hash, params, code_version, seed)
);
"""

# The columns a trial's outcome determines (the rest say where and when it ran).
OUTCOME_COLUMNS = ("experiment", "circuit_hash", "params", "code_version", "seed", "base_seed", "trial", "success",
                   "measures", "trajectory_sha256")
_COLUMNS = OUTCOME_COLUMNS + ("files", "backend", "seconds_wall", "worker", "finished_at")


@dataclass(frozen=True)
class Key:
    experiment: str
    circuit_hash: str
    params: str
    code_version: str


@dataclass
class Row:
    experiment: str
    circuit_hash: str
    params: str
    code_version: str
    seed: int
    base_seed: int
    trial: int
    success: bool
    measures: dict
    trajectory_sha256: str | None
    files: dict
    backend: str
    seconds_wall: float
    worker: str
    finished_at: str


class Store:
    def __init__(self, path: str | Path):
        self.path = Path(path)
        if self.path.is_dir():
            raise _bad(self.path, "a directory, not an experiment store")
        if self.path.exists() and self.path.stat().st_size > 0:
            _check_header(self.path)
        else:
            try:
                self.path.parent.mkdir(parents=True, exist_ok=True)
            except OSError as e:
                raise UserError(str(self.path), f"cannot create the store: {e.strerror}") from None
        try:
            self.db = sqlite3.connect(self.path, timeout=60.0, isolation_level=None)
            self.db.execute("PRAGMA busy_timeout = 60000")
            # One transaction both looks and creates, so that two commands starting on one new store at once
            # do not see each other's half-made file: the second waits, then finds the first one's tables.
            # A database without any table holds nothing to overwrite; one with foreign tables is refused
            # by _check_meta before anything is written to it.
            if not self._tables():
                with self._tx():
                    if not self._tables():  # else the other command made them while this one waited
                        for stmt in filter(str.strip, _SCHEMA.split(";")):
                            self.db.execute(stmt)
                        self.db.execute("INSERT OR IGNORE INTO meta VALUES ('format', ?), ('version', ?)",
                                        (FORMAT, VERSION))
            self._check_meta()
            self.db.execute("PRAGMA journal_mode = WAL")
            self.db.execute("PRAGMA synchronous = NORMAL")
        except sqlite3.DatabaseError as e:
            raise _bad(self.path, f"not a usable experiment store ({e})") from None

    # -------------------------------------------------------------------- checks
    def _tables(self) -> set[str]:
        return {r[0] for r in self.db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}

    def _check_meta(self) -> None:
        tables = self._tables()
        if "meta" not in tables:
            raise _bad(self.path, f"a SQLite database, but not an experiment store (tables: "
                       f"{', '.join(sorted(tables)) or 'none'})")
        meta = dict(self.db.execute("SELECT key, value FROM meta"))
        if meta.get("format") != FORMAT:
            raise _bad(self.path, f"a SQLite database, but not an experiment store (format {meta.get('format')!r})")
        if meta.get("version") != VERSION:
            raise _bad(self.path, f"an experiment store of version {meta.get('version')}; this herbertc reads "
                       f"version {VERSION}")
        if "trials" not in tables:
            raise _bad(self.path, "an experiment store without its trials table (damaged)")
        ok = self.db.execute("PRAGMA quick_check").fetchone()[0]
        if ok != "ok":
            raise _bad(self.path, f"the store is damaged: {ok}")

    class _Tx:
        def __init__(self, db):
            self.db = db

        def __enter__(self):
            self.db.execute("BEGIN IMMEDIATE")

        def __exit__(self, kind, *_):
            self.db.execute("COMMIT" if kind is None else "ROLLBACK")

    def _tx(self) -> "_Tx":
        return Store._Tx(self.db)

    # -------------------------------------------------------------------- access
    def seeds(self, key: Key) -> set[int]:
        q = "SELECT seed FROM trials WHERE experiment=? AND circuit_hash=? AND params=? AND code_version=?"
        return {r[0] for r in self.db.execute(q, (key.experiment, key.circuit_hash, key.params, key.code_version))}

    def add(self, key: Key, result: dict) -> bool:
        """Store one trial's row; False when the store already had it (another command ran it)."""
        now = datetime.now(timezone.utc).isoformat(timespec="seconds")
        values = (key.experiment, key.circuit_hash, key.params, key.code_version, result["seed"],
                  result["base_seed"], result["trial"], int(result["success"]),
                  json.dumps(result["measures"], sort_keys=True), result["trajectory_sha256"],
                  json.dumps(result["files"], sort_keys=True), result["backend"], result["seconds_wall"],
                  result["worker"], now)
        with self._tx():
            cur = self.db.execute(f"INSERT OR IGNORE INTO trials ({', '.join(_COLUMNS)}) "
                                  f"VALUES ({', '.join('?' * len(_COLUMNS))})", values)
        return cur.rowcount == 1

    def delete(self, key: Key) -> int:
        with self._tx():
            cur = self.db.execute("DELETE FROM trials WHERE experiment=? AND circuit_hash=? AND params=? "
                                  "AND code_version=?", (key.experiment, key.circuit_hash, key.params,
                                                         key.code_version))
        return cur.rowcount

    def rows(self, key: Key | None = None, experiment: str | None = None) -> list[Row]:
        q = f"SELECT {', '.join(_COLUMNS)} FROM trials"
        args: tuple = ()
        if key is not None:
            q += " WHERE experiment=? AND circuit_hash=? AND params=? AND code_version=?"
            args = (key.experiment, key.circuit_hash, key.params, key.code_version)
        elif experiment is not None:
            q += " WHERE experiment=?"
            args = (experiment,)
        q += " ORDER BY experiment, params, code_version, circuit_hash, base_seed, trial, seed"
        return [_row(r) for r in self.db.execute(q, args)]

    def outcome_rows(self) -> list[tuple]:
        """Every row's outcome columns, sorted: what must be identical whoever ran the trials."""
        return sorted(self.db.execute(f"SELECT {', '.join(OUTCOME_COLUMNS)} FROM trials"))

    def keys(self) -> list[Key]:
        return [Key(*r) for r in self.db.execute(
            "SELECT DISTINCT experiment, circuit_hash, params, code_version FROM trials "
            "ORDER BY experiment, params, code_version")]

    def close(self) -> None:
        self.db.close()

    def __enter__(self) -> "Store":
        return self

    def __exit__(self, *_) -> None:
        self.close()


def _row(r: Iterable) -> Row:
    d = dict(zip(_COLUMNS, r))
    d["success"] = bool(d["success"])
    d["measures"] = json.loads(d["measures"])
    d["files"] = json.loads(d["files"])
    return Row(**d)


def _check_header(path: Path) -> None:
    with open(path, "rb") as f:
        head = f.read(16)
    if head != b"SQLite format 3\x00":
        raise _bad(path, "not an experiment store: the file is not a SQLite database")


def _bad(path: Path, why: str) -> UserError:
    return UserError(str(path), why, hint="give another --store FILE, or move this file away "
                     "(herbertc never overwrites a file it did not create)")
