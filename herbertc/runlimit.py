"""The longest run `herbertc simulate` accepts unless `--max-ticks` says otherwise: a guard
against a mistyped length (`--ticks 10000000000`), derived from what the run would cost.

Time: beyond TIME_LIMIT ticks (27.8 h at 10 Hz) a length is a typo rather than a plan, and
a world run costs real time per simulated second.  Memory: a run that writes a trace
(stimulus runs with --trace/--vcd/--plot/--html; every world run) keeps one row per tick,
a tuple of one cell per trace column.  Measured with tracemalloc over 20,000 ticks of
circuits/stimuli (tests/test_runlimit.py re-measures it against the bound): 10.1 bytes a
cell for hand.hb (23 columns), 8.9 for navigation.hb (119 columns), because most cells
are CPython's cached small ints.  The bound used here is the worst case — every cell a
distinct int object (8-byte slot + 32-byte int) plus the tuple's header — so a run
within the limit fits in SHARE of the memory available when it starts.
"""
from __future__ import annotations

from dataclasses import dataclass

TIME_LIMIT = 1_000_000
ROW_BYTES = 56  # a tuple's header and its slot in the list of rows
CELL_BYTES = 40  # worst case: 8-byte slot + an int object that is not a cached small int
SHARE = 0.5  # of MemAvailable: the writers, the plot and the world need the rest


@dataclass(frozen=True)
class RunLimit:
    ticks: int
    reason: str  # why this many: for the error message


def available_memory() -> int | None:
    """Bytes the kernel says a new allocation can get without swapping (Linux MemAvailable);
    None where that is unknown (then only the time limit applies)."""
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        return None
    return None


def row_bytes(columns: int) -> int:
    return ROW_BYTES + CELL_BYTES * columns


def default_limit(columns: int, keeps_rows: bool, available: int | None = None) -> RunLimit:
    """The default --max-ticks for a run with `columns` trace columns; `available` defaults
    to available_memory()."""
    if keeps_rows:
        avail = available_memory() if available is None else available
        if avail is not None:
            fit = int(avail * SHARE) // row_bytes(columns)
            if fit < TIME_LIMIT:
                return RunLimit(max(fit, 1), f"its trace ({columns} columns, up to {row_bytes(columns):,} bytes a tick) "
                                             f"must fit in half of the {avail / 2**30:.1f} GiB of memory available")
    return RunLimit(TIME_LIMIT, "")
