"""argparse `type=` converters shared by every subcommand, so a bad value is a usage error
naming the flag (`argument --seed: -1 is negative ...`, exit 2) before any work starts."""
from __future__ import annotations

import argparse
import math

from .outputs import output_path

__all__ = ["error_limit", "finite_float", "output_path", "positive_int", "positive_seconds", "seed"]


def _int(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not an integer") from None


def positive_int(text: str) -> int:
    v = _int(text)
    if v < 1:
        raise argparse.ArgumentTypeError(f"{v} is not positive (give 1 or more)")
    return v


def error_limit(text: str) -> int:
    """--max-errors: 0 (no limit) or more."""
    v = _int(text)
    if v < 0:
        raise argparse.ArgumentTypeError(f"{v} is negative; give the number of errors to show (0: no limit)")
    return v


def seed(text: str) -> int:
    v = _int(text)
    if v < 0:
        raise argparse.ArgumentTypeError(f"{v} is negative; a seed is an integer >= 0")
    return v


def finite_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"'{text}' is not a finite number")
    return v


def positive_seconds(text: str) -> float:
    """Seconds, `30` or `30s`: positive and finite."""
    try:
        v = float(text.strip().removesuffix("s").strip())
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number of seconds") from None
    if not math.isfinite(v) or v <= 0:
        raise argparse.ArgumentTypeError(f"{text} is not a positive, finite number of seconds")
    return v
