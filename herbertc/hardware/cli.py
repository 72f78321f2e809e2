"""The command-line face of the hardware simulator: `simulate --hardware` and its flags
(called from herbertc/cli.py in a few lines)."""
from __future__ import annotations

import argparse
import math

from ..errors import UsageError


def _percent(text: str) -> float:
    try:
        v = float(text.strip().removesuffix("%"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a percentage") from None
    if not math.isfinite(v) or not 0 <= v < 100:
        raise argparse.ArgumentTypeError(f"{text}: give a clock skew from 0 to below 100 (percent)")
    return v


def _baud(text: str) -> float:
    if text.strip().lower() in ("inf", "infinite"):
        return math.inf
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a baud rate (a positive number, or inf)") from None
    if not v > 0 or math.isnan(v):
        raise argparse.ArgumentTypeError(f"{text}: a baud rate is positive (or inf)")
    return v


def add_flags(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("hardware (TR 1151 §2.3; docs/multiprocessor.md)")
    g.add_argument("--hardware", action="store_true",
                   help="run the levels on boards with their own clocks, joined by serial packet links")
    g.add_argument("--skew", type=_percent, default=20.0, metavar="PCT",
                   help="(--hardware) each board's clock within ±PCT%% of nominal (default 20, §2.3's limit)")
    g.add_argument("--baud", type=_baud, default=300.0, metavar="RATE",
                   help="(--hardware) the links' rate (default 300, §2.3); inf: packets take no time")
    g.add_argument("--no-phase", action="store_true", help="(--hardware) every board's clock starts at 0")


def engine(args) -> str:
    """Boards on their C firmware (--backend c) or on the reference semantics (ref, py)."""
    from .sim import engine_for
    return engine_for(args.backend)


def config(args, stimulus_seed: int = 0):
    """The run's HardwareConfig, or None without --hardware (usage errors for misuse)."""
    from .sim import HardwareConfig
    if not args.hardware:
        if args.skew != 20.0 or args.baud != 300.0 or args.no_phase:
            raise UsageError("--skew, --baud and --no-phase need --hardware")
        return None
    seed = args.seed if args.seed is not None else stimulus_seed
    return HardwareConfig(seed=seed, skew=args.skew / 100, phase=not args.no_phase, baud=args.baud)


def add_harness_flags(p: argparse.ArgumentParser) -> None:
    """`compile --per-board`: the hardware the host harness (hb_host.c) simulates."""
    g = p.add_argument_group("per-board host harness (hb_host.c; docs/multiprocessor.md)")
    g.add_argument("--seed", type=int, default=None, metavar="N",
                   help="(--per-board) the boards' clocks as `simulate --hardware --seed N` draws them (default 0)")
    g.add_argument("--skew", type=_percent, default=None, metavar="PCT", help="(--per-board) as simulate's (default 20)")
    g.add_argument("--baud", type=_baud, default=None, metavar="RATE", help="(--per-board) as simulate's (default 300)")
    g.add_argument("--no-phase", action="store_true", help="(--per-board) every board's clock starts at 0")


def harness_config(args):
    """compile's HardwareConfig for hb_host.c; UsageError for the flags without --per-board."""
    from .sim import HardwareConfig
    given = args.seed is not None or args.skew is not None or args.baud is not None or args.no_phase
    if not args.per_board:
        if given:
            raise UsageError("--seed, --skew, --baud and --no-phase (compile) need --per-board")
        return None
    return HardwareConfig(seed=args.seed or 0, skew=(20.0 if args.skew is None else args.skew) / 100,
                          phase=not args.no_phase, baud=300.0 if args.baud is None else args.baud)
