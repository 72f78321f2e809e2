"""Herbert as it was built (TR 1151 §2.3): levels on processor boards, serial links,
hardware suppressor nodes, per-board clocks.  docs/multiprocessor.md.

    partition(circuit) -> Partition   which board runs what; the links between boards
    budgets(partition) -> [Budget]    per board: state bytes, operations per packet, serial ins/outs
    HardwareController                 the boards stepping on their own skewed clocks over packet links
"""
from __future__ import annotations

from .partition import BoardType, Board, Line, Partition, partition

__all__ = ["BoardType", "Board", "Line", "Partition", "partition"]
