""""Did you mean ...?" for every name a user can misspell (one place, so every message reads alike)."""
from __future__ import annotations

import difflib
from typing import Iterable


def close_matches(name: str, pool: Iterable[str], n: int = 1) -> list[str]:
    return difflib.get_close_matches(name, list(pool), n=n)


def did_you_mean(name: str, pool: Iterable[str], what: str | None = None, n: int = 1) -> str | None:
    """"did you mean 'x'?" when a name of `pool` is close to `name`; otherwise, when `what`
    is given, the list of valid names ("modules: a, b" / "this circuit has no modules");
    otherwise None."""
    names = list(pool)
    close = difflib.get_close_matches(name, names, n=n)
    if close:
        return "did you mean " + " or ".join(f"'{c}'" for c in close) + "?"
    if what is None:
        return None
    return f"{what}s: {', '.join(sorted(names))}" if names else f"there are no {what}s"
